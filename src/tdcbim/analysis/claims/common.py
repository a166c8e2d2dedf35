"""What the claims' rows share: the conditions' short names and how a row names its commands."""

SHORT = {"reinforcers": "R", "experts": "E", "experts_selector": "E+S"}


def command(*jobs: str) -> str:
    """The `command` column: the jobs that made a row's numbers, in order."""
    return " -> ".join(jobs)

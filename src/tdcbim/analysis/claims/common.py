"""What the claims' rows share: the conditions' short names and how a row names its commands."""

SHORT = {"reinforcers": "R", "experts": "E", "experts_selector": "E+S"}


def command(*jobs: str) -> str:
    """The `command` column: the jobs that made a row's numbers, in order."""
    return " -> ".join(jobs)


CONTROL = "handmade"  # the positive control: hand-made reinforcers, not evolved


def label(condition: str) -> str:
    """The suffix of a claim's id and the note on its claim for `condition`: nothing for
    the evolved reinforcers, "control" for the hand-made ones."""
    return "" if condition != CONTROL else " control"


def control_note(condition: str) -> str:
    return "" if condition != CONTROL else " (positive control: hand-made reinforcers, not evolved)"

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


# The columns of the metrics file (`tdcbim summarize --metrics`): one row per headline
# number of a claim. bound: ">=" where the value is a lower bound (C2), else "".
METRIC_COLUMNS = ["claim", "metric", "value", "lo", "hi", "n", "verdict", "bound"]
NAN = float("nan")


def metric(claim: str, name: str, value, n: int, verdict: str, lo=NAN, hi=NAN, bound: str = "") -> dict:
    """One row of the metrics file: a number the claim's row already reads, with its 95%
    CI (NaN where the claim has none), its sample size and the row's verdict."""
    return {
        "claim": claim,
        "metric": name,
        "value": float(value),
        "lo": float(lo),
        "hi": float(hi),
        "n": int(n),
        "verdict": verdict,
        "bound": bound,
    }


def estimate_metric(claim: str, name: str, est, verdict: str, bound: str = "") -> dict:
    """`metric` of an Estimate: its value, CI and N."""
    return metric(claim, name, est.value, est.n, verdict, est.lo, est.hi, bound)

"""C5, adult sub-tasks: each adult sub-task is solved, by switching experts at colour
junctions.

Success rate: the share of the trials ending in the last window of a learning test that
reached the target, per sub-task, for the reinforcers. Switch ratio: P(the picked expert
changes | the dominant colour in view changed within 2 steps) / P(it changes | it did
not), in the traced last steps of each sub-task.

Verdict (fixed before any result was seen; documented in docs/model.md, "Claims and how
each verdict is decided"):
    yes     mean last-window success >= 0.8 on all six sub-tasks and switches concentrate
            at colour changes (ratio > 2) on at least four traced sub-tasks
    partly  either success >= 0.8 on at least three sub-tasks or that switching pattern
    no      neither
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from tdcbim.analysis.claims.common import command
from tdcbim.constants import N_TASKS, TASK_IDS

NEEDS = ("learning", "traces")
PAPER = {"finding": "all six solved", "figure": "4c-h"}
CONDITION = "reinforcers"  # the learner whose sub-tasks are scored
JUNCTION_WINDOW = 2  # steps either side of a colour change that count as "at the junction"


def paper_text() -> str:
    """The table's paper column."""
    return f"{PAPER['finding']} (Figure {PAPER['figure']})"


def success_rates(learning: pd.DataFrame, condition: str) -> np.ndarray:
    """(units, N_TASKS) share of the trials of the last window that reached the target."""
    sub = learning[learning.condition == condition]
    last = sub[sub.window == sub.window.max()]
    t = last.groupby(["run", "test", "task"])[["rewards", "trials"]].sum()
    rate = (t.rewards / t.trials.where(t.trials > 0)).fillna(0.0)
    return rate.unstack("task").to_numpy()


def junction_switching(traces: pd.DataFrame, window: int = JUNCTION_WINDOW) -> dict[str, float]:
    """Per adult task trace: P(expert switch | the colour in view changed within `window`
    steps) / P(switch | it did not). Above 1: switches happen at junctions; inf when all
    switches are near colour changes; NaN when there is no switch at all."""
    out = {}
    for seg, d in traces[traces.segment.str.startswith("task_")].groupby("segment"):
        switch = np.diff(d.expert.to_numpy()) != 0
        change = np.diff(d.view.to_numpy()) != 0
        near = np.convolve(change.astype(float), np.ones(2 * window + 1), mode="same") > 0
        if not switch.any() or not near.any() or near.all():
            out[seg] = float("nan")
            continue
        p_near, p_far = switch[near].mean(), switch[~near].mean()
        out[seg] = float("inf") if p_far == 0 else float(p_near / p_far)
    return out


def compute(tables: Mapping[str, pd.DataFrame], seed: int = 0) -> dict:
    """The success rates (units, N_TASKS) of CONDITION and the switch ratio of each traced
    sub-task. No bootstrap: `seed` is unused."""
    return {
        "condition": CONDITION,
        "rates": success_rates(tables["learning"], CONDITION),
        "switching": junction_switching(tables["traces"]),
    }


def verdict(result: dict) -> str:
    """yes / partly / no by the rule in the module docstring."""
    rates, switching = result["rates"], result["switching"]
    solved = int((np.nanmean(rates, axis=0) >= 0.8).sum()) if rates.size else 0
    at_junctions = sum(1 for v in switching.values() if v > 2) >= 4  # NaN > 2 is False; inf > 2
    if solved == N_TASKS and at_junctions:
        return "yes"
    return "partly" if solved >= 3 or at_junctions else "no"


def _mean(rates: np.ndarray) -> np.ndarray:
    return np.nanmean(rates, axis=0) if rates.size else np.full(N_TASKS, np.nan)


def rows(result: dict) -> list[dict]:
    rates, switching = result["rates"], result["switching"]
    sw = ", ".join(f"{k[-1]}: {v:.1f}" for k, v in sorted(switching.items()))
    return [
        {
            "id": "C5",
            "claim": "each adult sub-task is solved, by switching experts at colour junctions",
            "paper": paper_text(),
            "ours": f"{result['condition']} last-window success rate per sub-task "
            + ", ".join(f"{v:.2f}" for v in _mean(rates))
            + f"; switch ratio at colour changes per traced sub-task {sw}",
            "N": f"{len(rates)} learning tests; 1 trace",
            "reproduced": verdict(result),
            "command": command("tdcbim learn", "tdcbim trace", "tdcbim summarize"),
        }
    ]


def details(result: dict) -> str:
    mean, switching = _mean(result["rates"]), result["switching"]
    return "\n".join(
        [
            "### C5: adult sub-tasks",
            "",
            "Success rate: share of the trials ending in the last window of a learning test that reached the "
            "target (the rest timed out). Switch ratio: P(the picked expert changes | the dominant colour in view "
            f"changed within {JUNCTION_WINDOW} steps) / P(it changes | it did not), in the traced last steps of each "
            "sub-task (inf: every switch is at a colour change; nan: no switch).",
            "",
            "| sub-task | success rate (mean over tests) | switch ratio |",
            "|---|---|---|",
        ]
        + [f"| {t} | {mean[t - 1]:.3f} | {switching.get(f'task_{t}', float('nan')):.2f} |" for t in TASK_IDS]
    )

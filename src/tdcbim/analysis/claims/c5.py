"""C5, adult sub-tasks: each adult sub-task is solved, by switching experts at colour
junctions.

Success rate: the share of the trials ending in the last window of a learning test that
reached the target, per sub-task, for the reinforcers. Switch ratio: P(the picked expert
changes | the dominant colour in view changed within 2 steps) / P(it changes | it did
not), in the traced last steps of each sub-task. The steps where a trial restarts are left
out of both (`restarts`): the robot jumps back to the start, so the view changes, and the
new trial's first pick may differ, with no junction met.

Verdict (fixed before any result was seen; documented in docs/model.md, "Claims and how
each verdict is decided"):
    yes     mean last-window success >= 0.8 on all six sub-tasks and switches concentrate
            at colour changes (ratio > 2) on at least four traced sub-tasks
    partly  either success >= 0.8 on at least three sub-tasks or that switching pattern
    no      neither

The switch ratio of the verdict is read from the sampled picks (the traces' `expert`),
which the selector draws afresh every step. The same ratio is also read from the
selector's preferred expert (the argmax of its probabilities prob_1..prob_E; the lowest
index on ties), which sampling noise does not dilute, and reported beside the sampled one
in the row and the details: a view, not part of the verdict.
"""

from __future__ import annotations

import re
from collections.abc import Mapping

import numpy as np
import pandas as pd

from tdcbim.analysis import composition
from tdcbim.analysis.claims.common import command, control_note, label, metric
from tdcbim.constants import N_TASKS, TASK_IDS

NEEDS = ("learning", "traces")
PAPER = {"finding": "all six solved", "figure": "4c-h"}
CONDITION = "reinforcers"  # the learner whose sub-tasks are scored, unless told otherwise (the control: handmade)
JUNCTION_WINDOW = 2  # steps either side of a colour change that count as "at the junction"
SOLVED = 0.8  # a sub-task is solved at this mean last-window success rate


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


def preferred_experts(traces: pd.DataFrame) -> np.ndarray:
    """The selector's preferred expert at each traced step: the argmax of its
    probabilities prob_1..prob_E (the lowest index on ties), numbered from 0 as the
    sampled `expert` column is."""
    cols = sorted((c for c in traces.columns if re.fullmatch(r"prob_\d+", c)), key=lambda c: int(c[5:]))
    return np.argmax(traces[cols].to_numpy(), axis=1)


def restarts(d: pd.DataFrame) -> np.ndarray:
    """For each transition from one traced step to the next of one segment (len(d) - 1):
    whether a trial restarts there. The row of the step that reaches the target shows the
    start pose (reward > 0); a timed-out trial shows as a jump of the pose longer than any
    step (more than 2.5 x the segment's median step, which is at least the speed floor's
    share of top speed, 0.5, so above any step)."""
    step = np.diff(d[["x", "y"]].to_numpy(), axis=0)
    jump = np.sqrt((step * step).sum(axis=1))
    median = np.median(jump) if len(jump) else 0.0
    return (d.reward.to_numpy()[1:] > 0) | (jump > 2.5 * median)


def junction_switching(
    traces: pd.DataFrame, window: int = JUNCTION_WINDOW, preferred: bool = False
) -> dict[str, float]:
    """Per adult task trace: P(expert switch | the colour in view changed within `window`
    steps) / P(switch | it did not). Above 1: switches happen at junctions; inf when all
    switches are near colour changes; NaN when there is no switch at all. The expert is
    the sampled pick (column `expert`; the verdict's read-out), or with `preferred` the
    selector's preferred expert (`preferred_experts`; a view only)."""
    out = {}
    for seg, d in traces[traces.segment.str.startswith("task_")].groupby("segment"):
        experts = preferred_experts(d) if preferred else d.expert.to_numpy()
        kept = ~restarts(d)  # the transitions within a trial
        switch = (np.diff(experts) != 0)[kept]
        change = (np.diff(d.view.to_numpy()) != 0) & kept
        near = (np.convolve(change.astype(float), np.ones(2 * window + 1), mode="same") > 0)[kept]
        if not switch.any() or not near.any() or near.all():
            out[seg] = float("nan")
            continue
        p_near, p_far = switch[near].mean(), switch[~near].mean()
        out[seg] = float("inf") if p_far == 0 else float(p_near / p_far)
    return out


def compute(tables: Mapping[str, pd.DataFrame], seed: int = 0, condition: str = CONDITION) -> dict:
    """The success rates (units, N_TASKS) of `condition` and the switch ratio of each of its
    traced sub-tasks, from the sampled picks ("switching", which the verdict reads) and
    from the preferred expert ("switching_preferred", a view only). No bootstrap: `seed`
    is unused."""
    traces = tables["traces"]
    traces = traces[traces.condition == condition]
    main = condition == CONDITION  # the layout's follower table: once, with the evolved reinforcers
    return {
        "condition": condition,
        "rates": success_rates(tables["learning"], condition),
        "switching": junction_switching(traces),
        "switching_preferred": junction_switching(traces, preferred=True),
        "composition": composition.task_details(tables["composition"], condition) if "composition" in tables else [],
        "followers": composition.follower_details(tables["followers"]) if "followers" in tables and main else [],
    }


def verdict(result: dict) -> str:
    """yes / partly / no by the rule in the module docstring (the sampled switch ratio only)."""
    switching = result["switching"]
    solved = tasks_solved(result)
    at_junctions = sum(1 for v in switching.values() if v > 2) >= 4  # NaN > 2 is False; inf > 2
    if solved == N_TASKS and at_junctions:
        return "yes"
    return "partly" if solved >= 3 or at_junctions else "no"


def tasks_solved(result: dict) -> int:
    """How many sub-tasks have a mean last-window success rate >= SOLVED (the verdict's count)."""
    rates = result["rates"]
    return int((np.nanmean(rates, axis=0) >= SOLVED).sum()) if rates.size else 0


def _mean(rates: np.ndarray) -> np.ndarray:
    return np.nanmean(rates, axis=0) if rates.size else np.full(N_TASKS, np.nan)


def _ratios(switching: dict[str, float]) -> str:
    return ", ".join(f"{k[-1]}: {v:.1f}" for k, v in sorted(switching.items()))


def rows(result: dict) -> list[dict]:
    rates, who = result["rates"], result["condition"]
    return [
        {
            "id": "C5" + label(who),
            "claim": "each adult sub-task is solved, by switching experts at colour junctions" + control_note(who),
            "paper": paper_text(),
            "ours": f"{result['condition']} last-window success rate per sub-task "
            + ", ".join(f"{v:.2f}" for v in _mean(rates))
            + f"; switch ratio at colour changes per traced sub-task {_ratios(result['switching'])}"
            + f"; preferred-expert ratio {_ratios(result['switching_preferred'])}",
            "N": f"{len(rates)} learning tests; 1 trace",
            "reproduced": verdict(result),
            "command": command(f"tdcbim learn --condition {who}", f"tdcbim trace --learner {who}", "tdcbim summarize"),
        }
    ]


def metrics(result: dict) -> list[dict]:
    """C5's headline numbers (the metrics file), as its row and details read them:
    success_<task> (the mean over learning tests of the last-window success rate; N tests,
    no CI), success_min (the lowest of them), tasks_solved (how many are >= SOLVED, the
    verdict's count), and per sub-task switch_<task> and switch_preferred_<task>, the
    switch ratio of the sampled picks (the verdict's) and of the preferred expert (one
    trace; NaN where the sub-task was not traced or nothing switched, inf where every
    switch is at a colour change)."""
    rates, v = result["rates"], verdict(result)
    claim, n = "C5" + label(result["condition"]), len(rates)
    mean = _mean(rates)
    nan = float("nan")
    return [
        *(metric(claim, f"success_{t}", mean[t - 1], n, v) for t in TASK_IDS),
        metric(claim, "success_min", np.min(mean), n, v),
        metric(claim, "tasks_solved", tasks_solved(result), n, v),
        *(metric(claim, f"switch_{t}", result["switching"].get(f"task_{t}", nan), 1, v) for t in TASK_IDS),
        *(
            metric(claim, f"switch_preferred_{t}", result["switching_preferred"].get(f"task_{t}", nan), 1, v)
            for t in TASK_IDS
        ),
    ]


def details(result: dict) -> str:
    mean, switching, preferred = _mean(result["rates"]), result["switching"], result["switching_preferred"]
    nan = float("nan")
    return "\n".join(
        [
            f"### C5{label(result['condition'])}: adult sub-tasks{control_note(result['condition'])}",
            "",
            "Success rate: share of the trials ending in the last window of a learning test that reached the "
            "target (the rest timed out). Switch ratio: P(the picked expert changes | the dominant colour in view "
            f"changed within {JUNCTION_WINDOW} steps) / P(it changes | it did not), in the traced last steps of each "
            "sub-task (inf: every switch is at a colour change; nan: no switch).",
            "",
            "The switch ratio (the verdict's) reads the sampled picks, drawn afresh every step; the preferred-expert "
            "ratio reads the selector's most probable expert (argmax of its probabilities; the lowest on ties) "
            "instead, a view that the sampling noise does not dilute and that the verdict does not read.",
            "",
            "| sub-task | success rate (mean over tests) | switch ratio | switch ratio (preferred expert) |",
            "|---|---|---|---|",
        ]
        + [
            f"| {t} | {mean[t - 1]:.3f} | {switching.get(f'task_{t}', nan):.2f} | "
            f"{preferred.get(f'task_{t}', nan):.2f} |"
            for t in TASK_IDS
        ]
        + result.get("composition", [])
        + result.get("followers", [])
    )

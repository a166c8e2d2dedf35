"""Composition gain: does an elite's hierarchy beat its best expert alone? From the
composition table (data/composition.py) only.

Per run of a condition (its final elite), over its lives (re-evaluation seeds):
    hierarchy      mean fitness of the hierarchy as evolved
    alone_<j>      mean fitness of expert j alone (forced every step)
    best_single    the best of them: the fitness of the best single expert
    best_per_task  the mean over sub-tasks of the best expert alone on each: what one
                   fixed expert per sub-task would earn, without switching inside one
    gain           hierarchy / best_single, the composition gain (> 1: composing pays)
    best_map       mean fitness of the best colour map per sub-task (a fixed colour ->
                   expert rule; experiments/composition.py): what these skills could earn
                   composed without learning time
    map_gain       best_map / best_single, a reference for the composition gain (not a
                   ceiling: a learned selector, whose pick follows more than the colour
                   in view, can beat every colour map)
Per condition: the mean of each over runs, with a 95% bootstrap CI (stats.estimate); the
last two only where the table has colour_map rows.
Per sub-task (task_means): the same means over lives and runs, for the figure.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from tdcbim.analysis.stats import ORDER, Estimate, estimate
from tdcbim.constants import TASK_IDS

HIERARCHY = "hierarchy"
COLOUR_MAP = "colour_map"
PERF = [f"perf_{k}" for k in TASK_IDS]
MEASURES = ("hierarchy", "best_single", "best_per_task", "gain", "best_map", "map_gain")


def _experts(index) -> list[str]:
    """The actors of `index` that are an expert alone (expert_1, expert_2, ...)."""
    return [a for a in index if a.startswith("expert_")]


def per_run(df: pd.DataFrame) -> pd.DataFrame:
    """One row per (condition, run): the measures of the module docstring."""
    means = df.groupby(["condition", "run", "actor"])[["fitness", *PERF]].mean()
    rows = []
    for (condition, run), sub in means.groupby(level=["condition", "run"]):
        sub = sub.droplevel(["condition", "run"])
        alone = sub.loc[_experts(sub.index)]
        hierarchy, best = float(sub.loc[HIERARCHY, "fitness"]), float(alone.fitness.max())
        best_map = float(sub.loc[COLOUR_MAP, "fitness"]) if COLOUR_MAP in sub.index else float("nan")
        rows.append(
            {
                "condition": condition,
                "run": run,
                "hierarchy": hierarchy,
                "best_single": best,
                "best_per_task": float(alone[PERF].max().mean()),
                "gain": hierarchy / best if best > 0 else float("nan"),
                "best_map": best_map,
                "map_gain": best_map / best if best > 0 else float("nan"),
            }
        )
    return pd.DataFrame(rows, columns=["condition", "run", *MEASURES])


def estimates(df: pd.DataFrame, seed: int = 0) -> dict[str, dict[str, Estimate]]:
    """condition -> measure -> mean over runs with its CI, the conditions in ORDER (the
    colour map's two measures only where the table has them, drawn after every other)."""
    runs = per_run(df)
    rng = np.random.default_rng(seed)
    conds = [c for c in ORDER if c in set(runs.condition)]
    out = {c: {} for c in conds}
    for group in (MEASURES[:4], MEASURES[4:]):  # the colour map's after the others: their CIs stay as they were
        for c in conds:
            for m in (m for m in group if runs[m].notna().any()):
                out[c][m] = estimate(runs[runs.condition == c][m].to_numpy(), rng)
    return out


def task_means(df: pd.DataFrame, condition: str) -> pd.DataFrame:
    """actor (hierarchy, expert_1, ..., colour_map where present, best_single) -> mean
    performance per sub-task (columns perf_1..perf_6) over the condition's lives and runs;
    best_single is the best expert alone on each sub-task, per run, then averaged."""
    sub = df[df.condition == condition]
    means = sub.groupby(["run", "actor"])[PERF].mean()
    table = means.groupby(level="actor").mean()
    alone = means[means.index.get_level_values("actor").str.startswith("expert_")]
    table.loc["best_single"] = alone.groupby(level="run").max().mean()
    return table


def details(est: dict[str, dict[str, Estimate]], conditions=ORDER) -> list[str]:
    """Markdown lines: the composition read-outs of `conditions` (those in `est`)."""
    conds = [c for c in conditions if c in est]
    if not conds:
        return []
    maps = all("best_map" in est[c] for c in conds)
    lines = [
        "",
        "Composition (each run's final elite on its re-evaluation seeds, one childhood per seed): the hierarchy "
        "as evolved against each expert alone, forced to act every step (tdcbim composition). Gain: hierarchy / "
        "best single expert; above 1, composing pays.",
    ]
    if maps:
        lines[-1] += (
            " Best colour map: per sub-task the best fixed rule giving each colour in view to one expert, with no "
            "learning time; its gain is a reference for the composition gain, not a ceiling (a learned selector "
            "can beat it)."
        )
    head = "| condition | hierarchy | best single expert | best expert per sub-task | composition gain |"
    lines += ["", head + (" best colour map | its gain |" if maps else ""), "|---|---|---|---|---|" + "---|---|" * maps]
    for c in conds:
        e = est[c]
        row = (
            f"| {c} | {e['hierarchy'].text(3)} | {e['best_single'].text(3)} | {e['best_per_task'].text(3)} | "
            f"{e['gain'].text(2)} |"
        )
        lines.append(row + (f" {e['best_map'].text(3)} | {e['map_gain'].text(2)} |" if maps else ""))
    return lines


def task_details(df: pd.DataFrame, condition: str) -> list[str]:
    """Markdown lines: per sub-task, the hierarchy of `condition` against its best expert
    alone on that sub-task, and its best colour map where the table has it (none if the
    table holds no such condition)."""
    if condition not in set(df.condition):
        return []
    means = task_means(df, condition)
    maps = COLOUR_MAP in means.index
    lines = [
        "",
        f"Composition per sub-task ({condition}' final elites; tdcbim composition): mean performance of the "
        "hierarchy and of the best expert alone on that sub-task, over lives and runs"
        + (", and of the sub-task's best colour map." if maps else "."),
        "",
        "| sub-task | hierarchy | best expert alone | hierarchy / best alone |"
        + (" best colour map |" if maps else ""),
        "|---|---|---|---|" + "---|" * maps,
    ]
    for k, col in zip(TASK_IDS, PERF):
        h, b = float(means.loc[HIERARCHY, col]), float(means.loc["best_single", col])
        ratio = f"{h / b:.2f}" if b > 0 else "n/a"
        lines.append(
            f"| {k} | {h:.3f} | {b:.3f} | {ratio} |" + (f" {means.loc[COLOUR_MAP, col]:.3f} |" if maps else "")
        )
    return lines


def follower_details(followers: pd.DataFrame) -> list[str]:
    """Markdown lines: per sub-task, the oracle's trial length and the single followers
    (colour, hand) that reach its target, from the followers table."""
    lines = [
        "",
        "Single followers (the oracle's table for this layout): the followers of one colour and one hand that "
        "reach each sub-task's target, with their trial lengths. A sub-task none reaches needs a switch.",
        "",
        "| sub-task | colours | oracle steps | single followers that reach it |",
        "|---|---|---|---|",
    ]
    for task, sub in followers.groupby("task"):
        reach = sub[sub.steps >= 0]
        who = ", ".join(f"{r.colour} {r.hand} ({r.steps})" for r in reach.itertuples()) or "none"
        lines.append(f"| {task} | {sub.sequence.iloc[0]} | {sub.oracle_steps.iloc[0]} | {who} |")
    return lines

"""The adult sweep's read-out (a study beyond the paper), from its table only
(data/adult_sweep.py).

Per run of a condition (its final elite) and cell (the adult selector's mode, actor rate
and critic rate), over its lives (re-evaluation seeds, one childhood each):
    hierarchy    mean fitness of the hierarchy in that cell
    best_single  the best of the experts' mean fitnesses alone (the same in every cell)
    gain         hierarchy / best_single, the composition gain as analysis/composition.py
                 takes it (> 1: composing pays); in the config's own cell it is that
                 module's gain of the same lives
Per condition and cell: the mean of each over runs with a 95% bootstrap CI
(stats.estimate), and `above_one`, the share of runs whose gain is above 1. The cells
are compared by their gains; the one whose rates are the config's is marked.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from tdcbim.analysis.figures import pyplot, save
from tdcbim.analysis.stats import ORDER, Estimate, estimate

HIERARCHY = "hierarchy"
CELL = ["selector", "actor_lr", "critic_lr"]
SUMMARY_COLUMNS = [
    "condition",
    "cell",
    *CELL,
    "runs",
    "gain",
    "gain_lo",
    "gain_hi",
    "above_one",
    "hierarchy",
    "best_single",
]


def per_run(df: pd.DataFrame) -> pd.DataFrame:
    """One row per (condition, run, cell): hierarchy, best_single and gain."""
    alone = df[df.actor != HIERARCHY].groupby(["condition", "run", "actor"]).fitness.mean()
    best = alone.groupby(level=["condition", "run"]).max()
    cells = df[df.actor == HIERARCHY].groupby(["condition", "run", "cell", *CELL]).fitness.mean().reset_index()
    cells = cells.rename(columns={"fitness": "hierarchy"})
    cells["best_single"] = [float(best.loc[(c, r)]) for c, r in zip(cells.condition, cells.run)]
    cells["gain"] = cells.hierarchy / cells.best_single.where(cells.best_single > 0)  # NaN: no expert earns
    return cells


def estimates(df: pd.DataFrame, seed: int = 0) -> pd.DataFrame:
    """One row per (condition, cell), the conditions in ORDER and the cells in the table's
    order: SUMMARY_COLUMNS (gain's CI as gain_lo, gain_hi)."""
    runs = per_run(df)
    rng = np.random.default_rng(seed)
    rows = []
    for c in (c for c in ORDER if c in set(runs.condition)):
        for cell, sub in runs[runs.condition == c].groupby("cell", sort=True):
            gain: Estimate = estimate(sub.gain.to_numpy(), rng)
            defined = sub.gain.dropna()
            rows.append(
                {
                    "condition": c,
                    "cell": int(cell),
                    **{k: sub[k].iloc[0] for k in CELL},
                    "runs": gain.n,
                    "gain": gain.value,
                    "gain_lo": gain.lo,
                    "gain_hi": gain.hi,
                    "above_one": float((defined > 1).mean()) if len(defined) else float("nan"),
                    "hierarchy": float(sub.hierarchy.mean()),
                    "best_single": float(sub.best_single.mean()),
                }
            )
    return pd.DataFrame(rows, columns=SUMMARY_COLUMNS)


def markdown(summary: pd.DataFrame, own: dict, scale: str = "") -> str:
    """The read-out as Markdown: per condition, one row per cell; `own`, the config's cell
    (selector, actor_lr, critic_lr), is marked."""
    lines = [
        "# The adult sweep (a study beyond the paper)",
        "",
        "Each run's final elite lives its adult phase again under each cell: the adult selector's mode, actor "
        "rate and critic rate, after the same childhood (one per re-evaluation seed). The gain is the hierarchy's "
        "mean fitness over the best expert alone's (forced to act every step): above 1, composing skills pays. "
        "Means over runs with 95% bootstrap CIs; `runs > 1` is the share of runs whose gain is above 1.",
    ]
    if scale:
        lines += ["", scale]
    for condition, sub in summary.groupby("condition", sort=False):
        best = sub.loc[sub.gain.idxmax()] if sub.gain.notna().any() else None
        lines += [
            "",
            f"## {condition}",
            "",
            "| mode | actor rate | critic rate | gain | runs > 1 | hierarchy | best expert alone |",
            "|---|---|---|---|---|---|---|",
        ]
        for _, r in sub.iterrows():
            mark = " (the config's)" if all(r[k] == own[k] for k in CELL) else ""
            ci = f" ({r.gain_lo:.2f}-{r.gain_hi:.2f}, N={r.runs})" if np.isfinite(r.gain_lo) else f" (N={r.runs})"
            gain = f"{r.gain:.2f}{ci}" if np.isfinite(r.gain) else "n/a"
            above = f"{r.above_one:.0%}" if np.isfinite(r.above_one) else "n/a"
            lines.append(
                f"| {r.selector}{mark} | {r.actor_lr:g} | {r.critic_lr:g} | {gain} | {above} | "
                f"{r.hierarchy:.3f} | {r.best_single:.3f} |"
            )
        if best is not None:
            lines += [
                "",
                f"Highest mean gain: {best.gain:.2f}, {best.selector} mode, actor rate {best.actor_lr:g}, critic rate "
                f"{best.critic_lr:g}.",
            ]
    return "\n".join(lines) + "\n"


def figure(summary: pd.DataFrame, stem, own: dict, scale: str = "", also=None) -> list:
    """One panel per condition and mode: the mean gain per actor rate (rows) and critic
    rate (columns), written in each cell, coloured from 0 (red) through 1 (white) to 2
    and above (blue); the config's cell framed. Written with the files
    `also` names (figures.save): all or none."""
    plt = pyplot()
    panels = list(summary.groupby(["condition", "selector"], sort=False))
    fig, axes = plt.subplots(1, len(panels), figsize=(3.0 * len(panels), 2.9), squeeze=False)
    for ax, ((condition, selector), sub) in zip(axes[0], panels):
        actors, critics = sorted(sub.actor_lr.unique()), sorted(sub.critic_lr.unique())
        grid = np.full((len(actors), len(critics)), np.nan)
        for _, r in sub.iterrows():
            grid[actors.index(r.actor_lr), critics.index(r.critic_lr)] = r.gain
        image = ax.imshow(grid, cmap="RdBu", vmin=0.0, vmax=2.0, origin="lower")  # white: a gain of 1
        for i, j in np.ndindex(grid.shape):
            g = grid[i, j]
            text, colour = ("n/a", "black") if np.isnan(g) else (f"{g:.2f}", "white" if abs(g - 1) > 0.6 else "black")
            ax.text(j, i, text, ha="center", va="center", fontsize=8, color=colour)
            if selector == own["selector"] and actors[i] == own["actor_lr"] and critics[j] == own["critic_lr"]:
                ax.add_patch(plt.Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, lw=2, ec="black"))
        ax.set_xticks(range(len(critics)), [f"{c:g}" for c in critics])
        ax.set_yticks(range(len(actors)), [f"{a:g}" for a in actors])
        ax.set_xlabel("adult critic rate")
        ax.set_title(f"{condition}, {selector} mode", fontsize=8)
    axes[0][0].set_ylabel("adult actor rate")
    fig.colorbar(image, ax=axes[0].tolist(), shrink=0.8, label="composition gain")
    fig.suptitle("Adult sweep: composition gain" + (f" ({scale})" if scale else ""), fontsize=9, y=1.04)
    paths = save(fig, stem, also)
    plt.close(fig)
    return paths

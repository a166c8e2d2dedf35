"""One figure of every claim, from the claims table (summary.csv) only: a panel per claim
C1-C5, each headline number as a dot with its 95% CI, the positive control's beside it,
and the paper's value where the paper gives one as a number.

The paper's numbers come from the claim modules (their PAPER): C1 the generations to high
fitness of each condition, C2 the speed-up ~4x. C3's "one expert per colour" is drawn as a
share of 1 of the childhoods with three colours on three experts. C4's finding has no
number. C5's "all six solved" is drawn as the verdict's bar (a sub-task is solved at a
success rate of c5.SOLVED); the claims table gives its success rates without a CI.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pandas as pd

from tdcbim.analysis.claims import c1, c2, c5
from tdcbim.analysis.claims.common import SHORT
from tdcbim.analysis.figures import pyplot, save
from tdcbim.constants import TASK_IDS

FLAT_NAMES = {"flat": "matched flat", "flat_tuned": "tuned flat"}
# claim -> (x label, x scale, [(metric, row label, the paper's value or None)])
PANELS = {
    "C1": (
        f"generations to 90% of own final (the paper's: of {c1.PAPER_GENERATIONS})",
        "linear",
        [(f"g90_{c}", SHORT[c], g) for c, g in c1.PAPER.items()],
    ),
    "C2": (
        "speed-up over the flat learner (x, log scale)",
        "log",
        [
            (f"speedup{int(frac * 100)}_{h}_{f}", f"{SHORT[h]} vs {FLAT_NAMES[f]}, {frac:.0%}", c2.PAPER["speed_up"])
            for h in c2.HIERARCHICAL
            for f in c2.FLAT
            for frac in c2.LEVELS
        ],
    ),
    "C3": (
        "NMI(colour; expert), share of childhoods",
        "linear",
        [
            ("nmi_start", "NMI, start", None),
            ("nmi_end", "NMI, end", None),
            ("distinct", "3 colours to 3 experts", 1.0),
        ],
    ),
    "C4": (
        "share of steps, autocorrelation peak",
        "linear",
        [
            ("track_start", "track in view, start", None),
            ("track_end", "track in view, end", None),
            ("period_start", "periodicity, start", None),
            ("period_end", "periodicity, end", None),
        ],
    ),
    "C5": (
        "last-window success rate (no CI in the claims table)",
        "linear",
        [(f"success_{k}", f"sub-task {k}", None) for k in TASK_IDS],
    ),
}
SERIES = (("", "black", "o", -0.15, "ours"), (" control", "0.5", "s", 0.15, "ours, positive control (hand-made)"))
PAPER_STYLE = {"marker": "D", "s": 36, "facecolor": "none", "edgecolor": "tab:red", "lw": 1.2, "zorder": 4}


def _panel(plt, ax, summary: pd.DataFrame, claim: str) -> None:
    xlabel, scale, rows = PANELS[claim]
    ax.set_xscale(scale)
    if scale == "log":  # ticks at the doublings, written plainly
        ax.xaxis.set_major_locator(plt.FixedLocator([0.5, 1, 2, 4, 8, 16, 32, 64, 128]))
        ax.xaxis.set_major_formatter(lambda v, _: f"{v:g}x")
        ax.xaxis.set_minor_formatter(plt.NullFormatter())
    for y, (name, _, paper) in enumerate(rows):
        if paper is not None:
            ax.scatter([paper], [y], label="the paper", **PAPER_STYLE)
        for suffix, colour, marker, dy, label in SERIES:
            row = summary[(summary.id == claim + suffix) & (summary.metric == name)]
            if row.empty:
                continue
            r = row.iloc[0]
            if not np.isfinite(r.estimate):
                ax.annotate("not reached", (0.7, y + dy), xycoords=("axes fraction", "data"), fontsize=6, va="center")
                continue
            if np.isfinite(r.ci_low) and np.isfinite(r.ci_high):
                ax.plot([r.ci_low, r.ci_high], [y + dy, y + dy], color=colour, lw=1.4)
            lower = r.bound == ">="
            ax.scatter(
                [r.estimate],
                [y + dy],
                color=colour,
                marker=">" if lower else marker,
                s=22,
                zorder=3,
                label="lower bound (>=)" if lower else label,
            )
    if claim == "C5":
        ax.axvline(c5.SOLVED, color="tab:red", ls="--", lw=1, label=f"solved (>= {c5.SOLVED:g}; the paper: all six)")
    if scale == "linear":  # generations, shares and rates: from 0
        ax.set_xlim(left=0)
    ax.set_yticks(range(len(rows)), [label for _, label, _ in rows], fontsize=7)
    ax.set_ylim(len(rows) - 0.5, -0.5)
    ax.set_xlabel(xlabel, fontsize=7)
    ax.tick_params(axis="x", labelsize=7)
    ax.set_title(_title(summary, claim), fontsize=7, loc="left")


def _title(summary: pd.DataFrame, claim: str) -> str:
    """The claim's id, its verdicts and the paper's value in words."""
    rows = summary[summary.id == claim]
    if rows.empty:
        return f"{claim}: not in the claims table"
    control = summary[summary.id == claim + " control"]
    verdict = rows.verdict.iloc[0] + (f", control {control.verdict.iloc[0]}" if len(control) else "")
    text = f"{claim} ({verdict}): {rows.claim.iloc[0]}. The paper: {rows.paper.iloc[0]}"
    return "\n".join(textwrap.wrap(text, 62))


def figure(summary: pd.DataFrame, stem: str | Path, scale: str = "") -> list[Path]:
    """A panel per claim C1-C5 (see the module docstring); the legend in the sixth."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 3, figsize=(12, 7.8))
    for ax, claim in zip(axes.ravel(), PANELS):
        _panel(plt, ax, summary, claim)
    legend = {}
    for ax in axes.ravel()[: len(PANELS)]:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            legend.setdefault(label, handle)
    last = axes.ravel()[-1]
    last.set_axis_off()
    last.legend(list(legend.values()), list(legend), loc="center", frameon=False, fontsize=8)
    title = "The claims: our value (95% CI) against the paper's"
    fig.suptitle(f"{title} ({scale})" if scale else title, fontsize=9)
    fig.tight_layout()
    paths = save(fig, stem)
    plt.close(fig)
    return paths

"""The childhood's specialisation over time, from the childhood table only: for each
colour in view, the share of picks per expert in each record window (claim C3's picture).

Experts have no fixed role: expert 1 of one childhood may be expert 3 of another. So each
childhood's experts are renumbered before the childhoods are pooled (`renumbered`): 1 is
the expert picked most with red in view at the end of childhood (its last tenth, as C3
reads it), 2 the one picked most with green of those left, 3 the same for blue, then the
rest in their order. Renumbering only permutes a childhood's experts, so the shares stay
true. Where one colour has its own expert, its panel ends with that expert's band wide;
where colours share one, the same band is wide in several panels.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from tdcbim.analysis.claims.c3_c4 import childhood_arrays, edge_windows
from tdcbim.analysis.figures import pyplot, save
from tdcbim.constants import BLACK, BLUE, COLOUR_NAMES, GREEN, RED

ROWS = {"reinforcers": "evolved reinforcers", "handmade": "hand-made reinforcers (control)"}
PANEL_COLOURS = (RED, GREEN, BLUE, BLACK)  # the track colours, then black (no track in view)
# the experts' bands: none of them a track colour
EXPERT_COLOURS = ("0.15", "tab:orange", "tab:purple", "0.55", "tab:olive", "tab:brown", "tab:pink", "tab:cyan", "0.8")


def renumbered(picks: np.ndarray) -> np.ndarray:
    """One childhood's picks, (windows, 4 colours, experts), its experts reordered as the
    module docstring says."""
    end = picks[edge_windows(picks.shape[0])[1]].sum(axis=0)  # (4 colours, experts)
    order: list[int] = []
    for colour in (RED, GREEN, BLUE):
        order += [int(e) for e in np.argsort(-end[colour], kind="stable") if e not in order][:1]
    order += [e for e in range(picks.shape[2]) if e not in order]
    return picks[:, :, order]


def shares(childhood: pd.DataFrame, condition: str) -> tuple[np.ndarray, int]:
    """(windows, 4 colours, experts) share of each colour's picks per renumbered expert,
    pooled over `condition`'s childhoods (0 where a colour was not in view), and their
    number."""
    units = childhood_arrays(childhood[childhood.condition == condition])
    pooled = sum(renumbered(u) for u in units)
    total = pooled.sum(axis=2, keepdims=True)
    return np.divide(pooled, total, out=np.zeros_like(pooled, dtype=float), where=total > 0), len(units)


LEGEND = ("red's at the end", "green's", "blue's")  # what renumbered experts 1-3 are


def figure(childhood: pd.DataFrame, stem: str | Path, window: int, steps: int, scale: str = "") -> list[Path]:
    """A row per learner with a childhood, a panel per colour in view: the shares of
    `shares` stacked per window of `window` steps, over the `steps` of childhood."""
    plt = pyplot()
    conditions = [c for c in ROWS if c in set(childhood.condition)]
    fig, axes = plt.subplots(len(conditions), 4, figsize=(10, 2.3 * len(conditions) + 0.9), squeeze=False)
    for row, condition in zip(axes, conditions):
        share, n = shares(childhood, condition)
        ends = np.minimum((np.arange(share.shape[0]) + 1) * window, steps)
        E = share.shape[2]
        labels = [f"expert {e + 1}" + (f" ({LEGEND[e]})" if e < len(LEGEND) else "") for e in range(E)]
        colours = [EXPERT_COLOURS[e % len(EXPERT_COLOURS)] for e in range(E)]
        for ax, colour in zip(row, PANEL_COLOURS):
            ax.stackplot(ends, share[:, colour, :].T, labels=labels, colors=colours, lw=0)
            ax.set_ylim(0, 1)
            ax.set_xlim(ends[0], ends[-1])
            ax.xaxis.set_major_formatter(lambda v, _: f"{v / 1e3:g}k" if v else "0")
        row[0].set_ylabel(f"{ROWS[condition]}\n(N={n}): share of picks", fontsize=8)
    for ax, colour in zip(axes[0], PANEL_COLOURS):
        ax.set_title(f"{COLOUR_NAMES[colour]} in view" + (" (no track)" if colour == BLACK else ""), fontsize=9)
    for ax in axes[-1]:
        ax.set_xlabel("childhood steps (window ends)")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 5), frameon=False)
    title = "Childhood: each colour's picks per expert, by window, pooled over childhoods (experts renumbered)"
    fig.suptitle(f"{title}; {scale}" if scale else title, fontsize=9)
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    paths = save(fig, stem)
    plt.close(fig)
    return paths

"""Figures, drawn from the saved tables only (never by re-simulating).

    fig3a   best fitness per generation, mean +/- sd over runs, the three conditions
            (the paper's Figure 3a)

PNG and PDF are written atomically and without time stamps, so the same table gives the
same files.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from .files import atomic_path
from .stats import ORDER, best_curves

LABELS = {"reinforcers": "evolved reinforcers", "experts": "evolved experts",
          "experts_selector": "evolved experts + selector"}
STYLES = {"reinforcers": ("black", "-"), "experts": ("0.35", "--"), "experts_selector": ("0.6", ":")}


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update({"font.size": 9, "axes.spines.top": False, "axes.spines.right": False,
                         "svg.hashsalt": "tdcbim", "pdf.compression": 6})
    return plt


def save(fig, stem: str | Path) -> list[Path]:
    """`stem`.png and `stem`.pdf, without creation dates."""
    stem = Path(stem)
    paths = []
    for ext, meta in ((".png", {"Software": None}), (".pdf", {"CreationDate": None, "Creator": None,
                                                               "Producer": None})):
        path = stem.with_suffix(ext)
        with atomic_path(path) as tmp:
            fig.savefig(tmp, format=ext[1:], dpi=200, metadata=meta, bbox_inches="tight")
        paths.append(path)
    return paths


def fig3a(evo: pd.DataFrame, stem: str | Path, scale: str = "") -> list[Path]:
    """Best fitness per generation, mean +/- sd over runs, per condition."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(4.6, 3.2))
    for c in ORDER:
        if c not in set(evo.condition):
            continue
        runs = best_curves(evo, c)
        mean, sd = runs.mean(axis=0), runs.std(axis=0)
        g = np.arange(1, runs.shape[1] + 1)
        colour, ls = STYLES[c]
        ax.plot(g, mean, color=colour, ls=ls, lw=1.6, label=f"{LABELS[c]} (N={len(runs)})")
        ax.fill_between(g, mean - sd, mean + sd, color=colour, alpha=0.15, lw=0)
    ax.set_xlabel("generation")
    ax.set_ylabel("best fitness (normalised rewards)")
    ax.set_xlim(1, max(2, int(evo.generation.max()) + 1))
    ax.set_ylim(bottom=0)
    ax.legend(frameon=False, loc="lower right")
    if scale:
        ax.set_title(f"Figure 3a ({scale}): mean +/- sd over runs", fontsize=9)
    paths = save(fig, stem)
    plt.close(fig)
    return paths

"""The figures of the studies beyond the paper, one per study, from the study modules'
results (so from the tables only). Dots are means over learning tests, bars their 95%
bootstrap CIs; a filled dot differs from its reference arm (stats.Diff), an open one
does not.

    ablation     one row per reinforcers (hand-made, evolved), one panel per metric, the
                 four childhood signals side by side
    unlearnable  the replaced expert's share of the picks over the childhood, per signal
                 (noise, impossible goal, and blue's unchanged expert); the learnable
                 experts' and the followed expert's mean TD error by the colour in view
                 under td; the other experts' reward at the end
    experts      the metrics against the number of experts, hand-made and random
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tdcbim.analysis.figures import pyplot, save
from tdcbim.analysis.studies.common import LABELS
from tdcbim.constants import SIGNALS

SIGNAL_COLOURS = {"td": "black", "abs_td": "tab:orange", "reward": "tab:blue", "random": "0.6"}


def _dot(ax, x, e, colour, filled: bool, label=None):
    ax.errorbar(
        [x],
        [e.value],
        yerr=[[e.value - e.lo], [e.hi - e.value]] if np.isfinite(e.lo) else None,
        fmt="o",
        color=colour,
        mfc=colour if filled else "white",
        capsize=3,
        label=label,
    )


def _finish(plt, fig, stem, title: str) -> list[Path]:
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    out = save(fig, stem)
    plt.close(fig)
    return out


def _differs(result: dict, arm: str, metric: str, key: str = "ref") -> bool:
    d = result["diff"].get((arm, key))
    return d is None or d[metric].differs  # a reference arm is drawn filled


def ablation(result: dict, stem: str | Path) -> list[Path]:
    plt = pyplot()
    metrics = ("nmi_end", "distinct", "track_end", "fitness", "steps90")
    kinds = [k for k in ("handmade", "evolved") if any(a.startswith(k + "_") for a in result["arms"])]
    fig, axes = plt.subplots(len(kinds), len(metrics), figsize=(2.3 * len(metrics), 2.4 * len(kinds)), squeeze=False)
    for row, kind in zip(axes, kinds):
        for ax, m in zip(row, metrics):
            for i, s in enumerate(SIGNALS):
                arm = f"{kind}_{s}"
                if arm in result["est"]:
                    _dot(ax, i, result["est"][arm][m], SIGNAL_COLOURS[s], _differs(result, arm, m))
            ax.set_xticks(range(len(SIGNALS)), SIGNALS, rotation=30)
            ax.set_title(LABELS[m] if m != "steps90" else "steps to 90% of final", fontsize=8)
        row[0].set_ylabel({"handmade": "hand-made reinforcers", "evolved": "evolved elites"}[kind])
    return _finish(plt, fig, stem, "Childhood signal ablation (filled: differs from td; bars: 95% CI)")


def unlearnable(result: dict, stem: str | Path) -> list[Path]:
    plt = pyplot()
    fig, axes = plt.subplots(1, 5, figsize=(15, 2.9))
    for ax, kind in zip(axes[:3], ("noise", "zero", "handmade")):
        for s in SIGNALS:
            arm = f"{kind}_{s}"
            if arm not in result["values"]:
                continue
            curve = result["values"][arm]["share_curve"]
            ax.plot(np.arange(curve.shape[1]) + 1, curve.mean(axis=0), color=SIGNAL_COLOURS[s], label=s)
        ax.axhline(1 / 3, color="0.8", lw=0.8, zorder=0)
        ax.set_ylim(0, 1)
        ax.set_xlabel("childhood window")
        ax.set_title(
            {"noise": "noise expert", "zero": "impossible-goal expert", "handmade": "blue's expert, unchanged"}[kind],
            fontsize=8,
        )
    axes[0].set_ylabel("share of the picks")
    axes[0].legend(frameon=False, fontsize=7)
    ax = axes[3]
    parts = ("td_own", "td_other", "td_black", "td_u")
    for j, kind in enumerate(("noise", "zero", "handmade")):
        arm = f"{kind}_td"
        if arm in result["est"]:
            for i, m in enumerate(parts):
                _dot(
                    ax,
                    i + 0.2 * (j - 1),
                    result["est"][arm][m],
                    ("tab:red", "tab:purple", "black")[j],
                    True,
                    label=arm if i == 0 else None,
                )
    ax.axhline(0, color="0.8", lw=0.8, zorder=0)
    ax.set_xticks(range(len(parts)), ["own colour", "other colour", "black", "followed"], rotation=30)
    ax.set_title("mean TD per learning step (td)", fontsize=8)
    ax.legend(frameon=False, fontsize=7)
    ax = axes[4]
    for j, kind in enumerate(("noise", "zero", "handmade")):
        for i, s in enumerate(SIGNALS):
            arm = f"{kind}_{s}"
            if arm in result["est"]:
                filled = _differs(result, arm, "others_reward_end", "base") if kind != "handmade" else True
                _dot(
                    ax,
                    i + 0.2 * (j - 1),
                    result["est"][arm]["others_reward_end"],
                    ("tab:red", "tab:purple", "black")[j],
                    filled,
                )
    ax.set_xticks(range(len(SIGNALS)), SIGNALS, rotation=30)
    ax.set_title("other experts' reward per step, end", fontsize=8)
    title = "An unlearnable skill (red: noise, purple: impossible goal, black: unchanged; open: no difference)"
    return _finish(plt, fig, stem, title)


def experts(result: dict, stem: str | Path) -> list[Path]:
    plt = pyplot()
    metrics = ("nmi_end", "entropy_end", "match_end", "fitness", "steps90")
    fig, axes = plt.subplots(1, len(metrics), figsize=(2.6 * len(metrics), 2.6))
    for kind, colour in (("handmade", "black"), ("random", "tab:green")):
        arms = [a for a in result["arms"] if a.startswith(kind + "_")]
        counts = [int(a.rsplit("_", 1)[1]) if a.rsplit("_", 1)[1].isdigit() else 3 for a in arms]
        for ax, m in zip(axes, metrics):
            xs = np.log2(counts)
            ax.plot(xs, [result["est"][a][m].value for a in arms], color=colour, lw=0.8)
            for x, a in zip(xs, arms):
                _dot(ax, x, result["est"][a][m], colour, _differs(result, a, m), label=kind if a == arms[0] else None)
    for ax, m in zip(axes, metrics):
        ax.set_xticks(np.log2([3, 6, 12]), ["3", "6", "12"])
        ax.set_xlabel("experts")
        ax.set_title(LABELS[m] if m != "steps90" else "steps to 90% of final", fontsize=8)
    axes[1].plot(np.log2([3, 6, 12]), np.log2([3, 6, 12]), color="0.8", lw=0.8, zorder=0)  # uniform picks
    axes[0].legend(frameon=False, fontsize=7)
    return _finish(plt, fig, stem, "Many experts, td (filled: differs from 3 experts; grey line: uniform picks)")


FIGURES = {"ablation": ablation, "unlearnable": unlearnable, "experts": experts}

"""Figures, drawn from the saved tables only (never by re-simulating).

    fig3a        best fitness per generation, mean +/- sd over runs, the three conditions
                 (the paper's Figure 3a)
    fig3b        learning curves, mean over the six sub-tasks (the paper's Figure 3b)
    fig3b_tasks  the same curves, one panel per sub-task
    composition  per condition and sub-task: the hierarchy, each expert alone and the
                 best expert alone (not in the paper; analysis/composition.py)
    fig4         behaviour traces on the drawn arena (the paper's Figure 4)

The childhood's specialisation and the claims figure are in specialisation.py and
claims_figure.py.

PNG and PDF are written atomically and without time stamps, so the same table gives the
same files.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pandas as pd

from tdcbim.analysis import composition as comp
from tdcbim.analysis.stats import ORDER, best_curves, learning_units
from tdcbim.config import ArenaConfig
from tdcbim.constants import TASK_IDS, TRACK_RGB
from tdcbim.data.files import write_all

LABELS = {
    "reinforcers": "evolved reinforcers",
    "experts": "evolved experts",
    "experts_selector": "evolved experts + selector",
}
STYLES = {"reinforcers": ("black", "-"), "experts": ("0.35", "--"), "experts_selector": ("0.6", ":")}


def pyplot():
    """matplotlib's pyplot on the Agg backend, in the project's figure style (every figure
    module draws with it)."""
    import matplotlib  # imported when a figure is drawn: the CLI and the tables start without it

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # after matplotlib.use

    plt.rcParams.update(
        {
            "font.size": 9,
            "axes.spines.top": False,
            "axes.spines.right": False,
            "svg.hashsalt": "tdcbim",
            "pdf.compression": 6,
        }
    )
    return plt


def save(fig, stem: str | Path, also: dict[Path, bytes] | None = None) -> list[Path]:
    """`stem`.png and `stem`.pdf, without creation dates, and the files `also` names
    (path -> bytes), all written or, a write failing, none."""
    stem = Path(stem)
    files = {}
    for ext, meta in (
        (".png", {"Software": None}),
        (".pdf", {"CreationDate": None, "Creator": None, "Producer": None}),
    ):
        buf = io.BytesIO()
        fig.savefig(buf, format=ext[1:], dpi=200, metadata=meta, bbox_inches="tight")
        files[stem.with_suffix(ext)] = buf.getvalue()
    files.update(also or {})
    write_all(files)  # all or, a write failing, none
    return list(files)


def fig3a(evo: pd.DataFrame, stem: str | Path, scale: str = "") -> list[Path]:
    """Best fitness per generation, mean +/- sd over runs, per condition."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(4.6, 3.2))
    for c in ORDER:
        if c not in set(evo.condition):
            continue
        runs = best_curves(evo, c)
        mean, sd = runs.mean(axis=0), runs.std(axis=0)
        g = np.arange(runs.shape[1])  # generation 0: the random first generation
        colour, ls = STYLES[c]
        ax.plot(g, mean, color=colour, ls=ls, lw=1.6, label=f"{LABELS[c]} (N={len(runs)})")
        ax.fill_between(g, mean - sd, mean + sd, color=colour, alpha=0.15, lw=0)
    ax.set_xlabel("generation (0: random genes)")
    ax.set_ylabel("best fitness (normalised rewards)")
    ax.set_xlim(0, max(1, int(evo.generation.max())))
    ax.set_ylim(bottom=0)
    ax.legend(frameon=False, loc="lower right")
    if scale:
        ax.set_title(f"Figure 3a ({scale}): mean +/- sd over runs", fontsize=9)
    paths = save(fig, stem)
    plt.close(fig)
    return paths


LEARNER_LABELS = {
    "reinforcers": "evolved reinforcers (childhood, then adult)",
    "experts": "evolved experts + learning selector",
    "flat": "flat learner, rates matched",
    "flat_tuned": "flat learner, tuned rates",
    "handmade": "hand-made reinforcers (control)",
    "ppo": "PPO, stable-baselines3 (flat)",  # only where `snakemake baselines` made its logs
}
LEARNER_STYLES = {
    "reinforcers": ("black", "-"),
    "experts": ("0.4", "--"),
    "flat": ("tab:red", ":"),
    "flat_tuned": ("tab:orange", "-."),
    "handmade": ("tab:green", "-"),
    "ppo": ("tab:blue", (0, (5, 1.5, 1, 1.5, 1, 1.5))),  # dash-dot-dot: apart from the flat learners' styles
}


def _curves(ax, learning: pd.DataFrame, task: int | None = None) -> None:
    """Each learner's mean curve with a band of +/- sd over learning tests: the mean over
    the six sub-tasks, or sub-task `task` alone."""
    if task is not None:
        learning = learning[learning.task == task]
    for c in LEARNER_LABELS:
        if c not in set(learning.condition):
            continue
        units, steps = learning_units(learning, c)
        mean, sd = units.mean(axis=0), units.std(axis=0)
        colour, ls = LEARNER_STYLES[c]
        ax.plot(steps, mean, color=colour, ls=ls, lw=1.5, label=f"{LEARNER_LABELS[c]} (N={len(units)})")
        ax.fill_between(steps, mean - sd, mean + sd, color=colour, alpha=0.12, lw=0)
    ax.xaxis.set_major_formatter(lambda v, _: f"{v / 1e6:g}M" if v >= 1e6 else f"{v / 1e3:g}k" if v else "0")


def fig3b(learning: pd.DataFrame, stem: str | Path, scale: str = "") -> list[Path]:
    """Mean normalised performance (over the 6 sub-tasks) vs adult learning steps, with a
    band of +/- sd over learning tests."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(4.6, 4.4))
    fig.subplots_adjust(bottom=0.38)
    _curves(ax, learning)
    ax.set_ylim(bottom=0)
    ax.set_xlabel("adult learning steps per sub-task")
    ax.set_ylabel("performance (normalised rewards)")
    # one column below the axes, no wider than they are, in the axes' own font size, so the
    # legend reads as well as the axes at any print size
    ax.legend(frameon=False, loc="upper left", bbox_to_anchor=(-0.02, -0.16), ncol=1, handlelength=2.6)
    if scale:
        ax.set_title(f"Figure 3b ({scale}): mean +/- sd over tests", fontsize=9)
    paths = save(fig, stem)
    plt.close(fig)
    return paths


def fig3b_tasks(learning: pd.DataFrame, stem: str | Path, scale: str = "") -> list[Path]:
    """Figure 3b's curves, one panel per sub-task (the mean of Figure 3b hides a weak
    sub-task), on one y scale; band +/- sd over learning tests."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 3, figsize=(9.2, 5.6), sharex=True, sharey=True)
    for ax, k in zip(axes.ravel(), TASK_IDS):
        _curves(ax, learning, task=k)
        ax.set_title(f"sub-task {k}", fontsize=9)
    axes[0, 0].set_ylim(0, 1.02 * max(ax.dataLim.y1 for ax in axes.ravel()))  # shared by all six
    for ax in axes[-1]:
        ax.set_xlabel("adult learning steps")
    for ax in axes[:, 0]:
        ax.set_ylabel("performance (normalised)")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, frameon=False, bbox_to_anchor=(0.5, -0.06))
    title = "Learning curves per sub-task: mean +/- sd over tests"
    fig.suptitle(f"{title} ({scale})" if scale else title, fontsize=9)
    paths = save(fig, stem)
    plt.close(fig)
    return paths


def _scale_bar(ax, side: float) -> None:
    """A bar of a round length (about a fifth of the arena's side) in the lower left
    corner inside the walls, labelled with its length."""
    from matplotlib.patches import Rectangle  # matplotlib only where a figure is drawn (pyplot)

    length = float(f"{side / 5:.0g}")
    x0, y0 = 0.05 * side, 0.05 * side
    ax.add_patch(
        Rectangle((x0 - 0.02 * side, y0 - 0.03 * side), length + 0.04 * side, 0.12 * side, color="white", zorder=6)
    )
    ax.plot([x0, x0 + length], [y0, y0], color="black", lw=2.0, solid_capstyle="butt", zorder=7)
    label = f"{length * 100:g} cm" if length < 1 else f"{length:g} m"
    ax.text(x0 + length / 2, y0 + 0.015 * side, label, ha="center", va="bottom", fontsize=7, zorder=7)


PANELS = {
    "childhood_start": "(a) start of childhood",
    "childhood_end": "(b) end of childhood",
    **{f"task_{k}": f"({'cdefgh'[k - 1]}) sub-task {k}" for k in TASK_IDS},
}
MARKERS = ("o", "s", "^", "D", "v", "P")


def fig4(
    traces: pd.DataFrame,
    floor,
    tasks,
    stem: str | Path,
    arena: ArenaConfig,
    mark_every: int,
) -> list[Path]:
    """Eight panels: each traced path on the drawn arena inside its walls, the selected
    expert marked every `mark_every` steps with one marker style per expert; adult panels
    show the start (triangle) and the target (circle of the target radius); panel (a) has
    a scale bar."""
    line_width, side, target_radius = arena.line_width, arena.side, arena.target_radius
    plt = pyplot()
    fig, axes = plt.subplots(2, 4, figsize=(10, 5.4))
    lw_pt = line_width / side * 5.4 / 2 * 72 * 0.9  # track width in points, roughly to scale
    for ax, (seg, title) in zip(axes.ravel(), PANELS.items()):
        for a, b, colour in floor.segments():
            ax.plot([a[0], b[0]], [a[1], b[1]], color=TRACK_RGB[colour], lw=lw_pt, alpha=0.35, solid_capstyle="round")
        d = traces[traces.segment == seg]
        if len(d):
            x, y = d.x.to_numpy(), d.y.to_numpy()
            breaks = np.flatnonzero(np.hypot(np.diff(x), np.diff(y)) > 0.05) + 1  # trial restarts
            for part in np.split(np.arange(len(x)), breaks):
                ax.plot(x[part], y[part], color="0.25", lw=0.5)
            m = d.iloc[::mark_every]
            for e in sorted(set(d.expert)):
                pts = m[m.expert == e]
                ax.scatter(
                    pts.x,
                    pts.y,
                    s=9,
                    marker=MARKERS[e % len(MARKERS)],
                    facecolor="white",
                    edgecolor="black",
                    lw=0.6,
                    label=f"expert {e + 1}",
                    zorder=3,
                )
        if seg.startswith("task_"):
            t = tasks[int(seg[-1]) - 1]
            ax.scatter(
                [t.start[0]], [t.start[1]], marker=(3, 0, np.degrees(t.start[2]) - 90), s=60, color="black", zorder=4
            )
            ax.add_patch(plt.Circle(t.target, target_radius, fill=False, lw=1.2, color="black", zorder=4))
        ax.set_title(title, fontsize=8)
        pad = 0.02 * side
        ax.set_xlim(-pad, side + pad)
        ax.set_ylim(-pad, side + pad)
        ax.set_aspect("equal")
        ax.set_axis_off()
        ax.add_patch(plt.Rectangle((0, 0), side, side, fill=False, lw=2.0, color="0.3", zorder=5))  # the walls
    _scale_bar(axes.ravel()[0], side)
    handles, labels = axes.ravel()[1].get_legend_handles_labels()
    if handles:
        fig.legend(handles, labels, loc="lower center", ncol=len(handles), frameon=False, fontsize=8)
    paths = save(fig, stem)
    plt.close(fig)
    return paths


def composition(df: pd.DataFrame, stem: str | Path, scale: str = "", seed: int = 0) -> list[Path]:
    """One panel per condition: mean performance per sub-task of the hierarchy, of each
    expert alone, of the best expert alone on that sub-task and, where the table has it,
    of the sub-task's best colour map (no learning time: a reference); the composition gain
    (hierarchy / best single expert, mean over runs) in the panel's title, its CI drawn
    from `seed` as the claims table draws it (experiment.seed), so the two agree."""
    plt = pyplot()
    conds = [c for c in ORDER if c in set(df.condition)]
    est = comp.estimates(df, seed)
    fig, axes = plt.subplots(1, len(conds), figsize=(3.4 * len(conds), 3.2), sharey=True, squeeze=False)
    for ax, c in zip(axes[0], conds):
        means = comp.task_means(df, c)
        experts = sorted((a for a in means.index if a.startswith("expert_")), key=lambda a: int(a.split("_")[1]))
        actors = [
            comp.HIERARCHY,
            *experts,
            "best_single",
            *([comp.COLOUR_MAP] if comp.COLOUR_MAP in means.index else []),
        ]
        width = 0.8 / len(actors)
        x = np.arange(len(TASK_IDS))
        for i, a in enumerate(actors):
            colour = {comp.HIERARCHY: "black", "best_single": "tab:red", comp.COLOUR_MAP: "tab:blue"}.get(
                a, str(0.3 + 0.55 * i / len(actors))
            )
            label = {"best_single": "best expert alone", comp.COLOUR_MAP: "best colour map"}.get(
                a, a.replace("_", " ") + (" alone" if a in experts else "")
            )
            ax.bar(x + (i - (len(actors) - 1) / 2) * width, means.loc[a, comp.PERF], width, color=colour, label=label)
        ax.set_xticks(x, [str(k) for k in TASK_IDS])
        ax.set_xlabel("sub-task")
        ax.set_title(f"{LABELS[c]}\ngain {est[c]['gain'].text(2)}", fontsize=8)
    axes[0][0].set_ylabel("performance (normalised rewards)")
    handles, labels = axes[0][-1].get_legend_handles_labels()
    fig.legend(handles, labels, frameon=False, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=len(labels))
    if scale:
        fig.suptitle(f"Composition ({scale})", fontsize=9, y=1.08)
    paths = save(fig, stem)
    plt.close(fig)
    return paths

"""The claims across the points of a sweep, from each point's metrics file only.

A sweep runs the whole workflow once per setting (a "point"); `tdcbim summarize
--metrics` writes each point's claims as numbers (the claim modules' `metrics`, columns
METRIC_COLUMNS). Here they are put side by side:
    read_points   the points' metrics files as one table: point, then METRIC_COLUMNS,
                  one row per point and metric, the points in the order given
    figure        one dot-and-CI panel per key metric (KEY_METRICS), the points side by
                  side, the baseline highlighted, each point's verdict of the claim beside
                  its dot; STEM.png and STEM.pdf, as the other figures are saved
No number is recomputed: the values, CIs and verdicts are the metrics files' own.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from tdcbim.analysis.claims.common import METRIC_COLUMNS
from tdcbim.analysis.figures import pyplot, save

REQUIRED = [c for c in METRIC_COLUMNS if c != "bound"]  # bound may be absent (then "")
NUMERIC = ("value", "lo", "hi", "n")
COLUMNS = ["point", *METRIC_COLUMNS]

# (claim, metric): the panels of the figure, in this order.
KEY_METRICS = (
    ("C1", "elite_reinforcers"),
    ("C1", "elite_experts"),
    ("C1", "g90_reinforcers"),
    ("C1", "g90_experts"),
    ("C1", "gain_reinforcers"),
    ("C1", "gain_experts"),
    ("C2", "speedup90_reinforcers_flat"),
    ("C3", "nmi_end"),
    ("C3", "distinct"),
    ("C3 control", "nmi_end"),
    ("C3 control", "distinct"),
    ("C4", "track_end"),
    ("C4", "period_end"),
    ("C5", "tasks_solved"),
    ("C5", "success_min"),
    ("C5 control", "tasks_solved"),
)
COLUMNS_PER_ROW = 4
BASELINE_COLOUR, OTHER_COLOUR = "tab:red", "black"


class PointError(ValueError):
    """A point that cannot be read; the message starts with the point's name."""


def read_point(name: str, path: str | Path) -> pd.DataFrame:
    """One point's metrics file, checked: the columns METRIC_COLUMNS (bound optional),
    numeric values and one row per claim and metric."""
    path = Path(path)
    if not path.is_file():
        raise PointError(f"{name}: no such file: {path}")
    try:
        df = pd.read_csv(path, dtype={"claim": str, "metric": str, "verdict": str, "bound": str})
    except (ValueError, OSError) as exc:  # pandas' parser errors are ValueErrors
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise PointError(f"{name}: cannot read {path}: {reason}") from None
    missing = [c for c in REQUIRED if c not in df.columns]
    if missing:
        raise PointError(f"{name}: {path} is not a metrics file (it lacks {', '.join(missing)})")
    if "bound" not in df.columns:
        df["bound"] = ""
    for c in NUMERIC:
        values = pd.to_numeric(df[c], errors="coerce")
        if (values.isna() & df[c].notna()).any():
            raise PointError(f"{name}: {path}: column {c} holds a value that is not a number")
        df[c] = values
    df[["verdict", "bound"]] = df[["verdict", "bound"]].fillna("")
    if df[["claim", "metric"]].isna().any().any():
        raise PointError(f"{name}: {path}: a row without claim or metric")
    dup = df.duplicated(["claim", "metric"])
    if dup.any():
        c, m = df.loc[dup, ["claim", "metric"]].iloc[0]
        raise PointError(f"{name}: {path}: metric {m} of {c} appears more than once")
    return df[METRIC_COLUMNS]


def read_points(points: list[tuple[str, str | Path]]) -> pd.DataFrame:
    """The points' metrics files as one table (COLUMNS), the points in the order given;
    a point named twice, missing or not a metrics file is a PointError naming it."""
    seen, frames = set(), []
    for name, path in points:
        if name in seen:
            raise PointError(f"{name}: the point is named twice")
        seen.add(name)
        df = read_point(name, path)
        df.insert(0, "point", name)
        frames.append(df)
    return pd.concat(frames, ignore_index=True)[COLUMNS]


def _word(verdict: str) -> str:
    """The verdict's first word (yes / partly / no), without a reason in brackets."""
    return verdict.split(" ", 1)[0] if verdict else ""


def figure(
    table: pd.DataFrame, stem: str | Path, baseline: str | None = None, also: dict[Path, bytes] | None = None
) -> list[Path]:
    """One panel per KEY_METRICS entry: each point's value (dot; a triangle where it is a
    lower bound) and 95% CI (bar), the baseline in colour, the verdict beside the dot;
    "n/a" where a point lacks the metric or its value is undefined. Written with the
    files `also` names (path -> bytes): all or none."""
    points = list(dict.fromkeys(table.point))
    baseline = points[0] if baseline is None else baseline
    by_key = {key: d.set_index("point") for key, d in table.groupby(["claim", "metric"], sort=False)}
    plt = pyplot()
    n_rows = -(-len(KEY_METRICS) // COLUMNS_PER_ROW)
    width = max(2.3, 0.5 * len(points) + 1.1)
    fig, axes = plt.subplots(n_rows, COLUMNS_PER_ROW, figsize=(width * COLUMNS_PER_ROW, 2.1 * n_rows), squeeze=False)
    for ax in axes.ravel()[len(KEY_METRICS) :]:
        ax.set_visible(False)
    x = np.arange(len(points))
    for ax, (claim, name) in zip(axes.ravel(), KEY_METRICS):
        d = by_key.get((claim, name))
        if baseline in points:
            ax.axvspan(points.index(baseline) - 0.4, points.index(baseline) + 0.4, color=BASELINE_COLOUR, alpha=0.08)
        for i, p in enumerate(points):
            colour = BASELINE_COLOUR if p == baseline else OTHER_COLOUR
            row = None if d is None or p not in d.index else d.loc[p]
            if row is None or not np.isfinite(row.value):
                what = "absent" if row is None else "inf" if np.isinf(row.value) else "n/a"
                label = what if row is None else f"{what} {_word(row.verdict)}"
                ax.text(
                    i,
                    0.5,
                    label,
                    transform=ax.get_xaxis_transform(),
                    ha="center",
                    va="center",
                    fontsize=6,
                    color="0.5" if p != baseline else colour,
                    rotation=90,
                )
                continue
            if np.isfinite(row.lo) and np.isfinite(row.hi):
                ax.vlines(i, row.lo, row.hi, color=colour, lw=1.2)
            marker = "^" if row.bound == ">=" else "o"
            ax.plot([i], [row.value], marker=marker, ms=5 if p == baseline else 4, color=colour, ls="none")
            ax.annotate(
                _word(row.verdict),
                (i, row.value),
                xytext=(4, 0),
                textcoords="offset points",
                ha="left",
                va="center",
                fontsize=6,
                color=colour,
            )
        ax.set_title(f"{claim}: {name}", fontsize=7.5)
        ax.set_xticks(x)
        ax.set_xticklabels(
            points, rotation=30 if len(points) > 2 else 0, ha="right" if len(points) > 2 else "center", fontsize=6
        )
        ax.set_xlim(-0.6, len(points) - 0.2)
        ax.tick_params(axis="y", labelsize=6)
        ax.margins(y=0.15)
    fig.suptitle(
        f"Claims across the sweep: dot = value, bar = 95% CI, triangle = lower bound; baseline {baseline} in red",
        fontsize=8,
    )
    fig.tight_layout()
    paths = save(fig, stem, also)
    plt.close(fig)
    return paths

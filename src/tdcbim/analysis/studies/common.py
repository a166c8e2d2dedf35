"""What the studies share: every arm's per-unit values, the paired comparison of an arm
with its references, and the words and columns of their rows.

Per unit (start, end: the first and the last tenth of the childhood's windows, as claims
C3 and C4 read them; c3_c4.childhood_values computes those):
    nmi_start, nmi_end, nmi_gain, distinct, track_start, track_end   C3's and C4's values
    fitness       adult performance over the whole of each sub-task's learning, the mean
                  over the six (the GA's fitness, over the learning test's steps)
    final         the mean of the last tenth of the windows of the six sub-tasks' mean curve
    steps90       the step where that curve first reaches 90% of its own final value
                  (learning speed; fewer is faster)
A study adds its own values (experts.choice, unlearnable.follow).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

import numpy as np
import pandas as pd

from tdcbim.analysis.claims.c3_c4 import childhood_arrays, childhood_values
from tdcbim.analysis.stats import Estimate, estimate, final_value, paired, steps_to
from tdcbim.constants import SIGNALS

LEVEL = 0.9  # learning speed: steps to this share of the own final level
UNITS = ["run", "test"]
LABELS = {
    "nmi_start": "NMI start",
    "nmi_end": "NMI end",
    "nmi_gain": "NMI gain",
    "distinct": "three colours to three experts",
    "track_start": "track in view start",
    "track_end": "track in view end",
    "entropy_end": "entropy of picks per colour (bits)",
    "match_end": "picks of a colour to an expert of that colour",
    "fitness": "adult fitness",
    "final": "final adult performance",
    "steps90": "steps to 90% of own final",
    "share": "share of picks, whole childhood",
    "share_start": "share of picks, first tenth",
    "share_end": "share of picks, last tenth",
    "others_reward_end": "other experts' reward per learning step, end",
    "others_match_end": "R, G picks to their own expert, end",
    "td_own": "learnable experts' mean TD on their colour",
    "td_other": "learnable experts' mean TD on another colour",
    "td_black": "learnable experts' mean TD on black",
    "td_u": "followed expert's mean TD",
}
COLUMNS = ["id", "question", "found", "N", "answer"]  # the claims-style table
METRIC_COLUMNS = [
    "study",
    "arm",
    "metric",
    "value",
    "lo",
    "hi",
    "n",
    "against",
    "ref",
    "diff",
    "diff_lo",
    "diff_hi",
    "pairs",
    "p",
    "differs",
]

# ---------------------------------------------------------------- per-unit values


def ratio(num, den) -> np.ndarray:
    """num / den, NaN where den is 0 (a share of nothing is undefined)."""
    den = np.asarray(den, float)
    return np.asarray(num, float) / np.where(den != 0, den, np.nan)


def _cube(childhood: pd.DataFrame, column: str) -> np.ndarray:
    """(units, windows, 4 colours, experts) of one column of the childhood table."""
    keys = ["run", "test", "window", "colour", "expert"]
    return childhood_arrays(childhood[[*keys, column]].rename(columns={column: "picks"}))


def specialisation(picks: np.ndarray) -> dict[str, np.ndarray]:
    """C3's and C4's values of each unit (module docstring); picks: (units, windows, 4, E)."""
    values = [childhood_values(p) for p in picks]
    out = {k: np.array([v[k] for v in values], dtype=float) for k in ("nmi_start", "nmi_end", "track_start")}
    out["track_end"] = np.array([v["track_end"] for v in values])
    out["nmi_gain"] = out["nmi_end"] - out["nmi_start"]
    out["distinct"] = np.array([float(v["distinct_end"]) for v in values])
    return out


def adult(learning: pd.DataFrame, arm: str) -> dict[str, np.ndarray]:
    """fitness, final and steps90 of each unit (module docstring), units sorted by run, test."""
    sub = learning[learning.condition == arm]
    curves = sub.groupby([*UNITS, "window"]).performance.mean().unstack("window").to_numpy()
    steps = sub.groupby("window").step_end.first().to_numpy()
    sizes = np.diff(steps, prepend=0)
    final = np.array([final_value(c) for c in curves])
    weighted = np.array([math.fsum(row) for row in (curves * sizes).tolist()])  # not a BLAS product: every CPU's bits
    return {
        "fitness": weighted / sizes.sum(),
        "final": final,
        "steps90": np.array([steps_to(c, steps, LEVEL * f) for c, f in zip(curves, final)]),
    }


# a study's own values of each unit: extra(picks, td, r, colours), the cubes of `_cube`
# and the colour each expert's reinforcer rewards (-1 where none)
Extra = Callable[[np.ndarray, np.ndarray, np.ndarray, np.ndarray], dict]


def unit_values(tables: Mapping[str, pd.DataFrame], arm: str, extra: Extra | None = None) -> dict:
    """Every per-unit value of an arm (module docstring): "units" (run, test) pairs, and
    each metric an array over them; `extra`: the study's own values too."""
    spec = tables["beyond_arms"]
    spec = spec[spec.arm == arm].sort_values("expert")
    if spec.empty:
        raise ValueError(f"no arm {arm!r} in the arms table")
    ch = tables["beyond_childhood"]
    ch = ch[ch.condition == arm]
    units = ch[UNITS].drop_duplicates().sort_values(UNITS).itertuples(index=False, name=None)
    picks, td, r = (_cube(ch, c) for c in ("picks", "td", "r"))
    out = {"units": list(units), **specialisation(picks), **adult(tables["learning"], arm)}
    return out | (extra(picks, td, r, spec.colour.to_numpy()) if extra else {})


# ---------------------------------------------------------------- arms against their references


def signal_pairs(kinds) -> list[tuple[str, str | None]]:
    """(arm, reference) of each reinforcers kind under each signal: td is the reference."""
    return [(f"{kind}_{s}", None if s == "td" else f"{kind}_td") for kind in kinds for s in SIGNALS]


def present(pairs, arms: pd.DataFrame) -> list[tuple[str, str | None]]:
    """The pairs whose arm and reference the arms table holds."""
    have = set(arms.arm)
    return [(a, ref) for a, ref in pairs if a in have and (ref is None or ref in have)]


def compare(tables, study: str, metrics, pairs, seed: int, extra: Extra | None = None, base=None) -> dict:
    """A study's result: per arm its reference, its per-unit values, an Estimate per
    metric, and a Diff per metric against the reference ("ref") and against base(arm)
    where that is an arm of the study ("base"). Bootstraps seeded by `seed`."""
    rng = np.random.default_rng(seed)
    values = {a: unit_values(tables, a, extra) for a, _ in pairs}
    out = {"study": study, "metrics": metrics, "arms": [a for a, _ in pairs], "ref": dict(pairs), "values": values}
    out["est"] = {a: {m: estimate(values[a][m], rng) for m in metrics} for a, _ in pairs}
    out["diff"] = {}
    for a, ref in pairs:
        refs = {"ref": ref} if ref else {}
        b = base(a) if base else None
        if b in values:
            refs["base"] = b
        for key, b in refs.items():
            if values[a]["units"] != values[b]["units"]:
                raise ValueError(f"{a} and {b} hold different learning tests: they cannot be paired")
            out["diff"][(a, key)] = {m: paired(values[a][m], values[b][m], b, rng) for m in metrics}
    return out


# ---------------------------------------------------------------- the rows in words


def digits(metric: str) -> int:
    return 0 if metric == "steps90" else 3 if metric.startswith("td_") else 2


def value_text(e: Estimate, metric: str) -> str:
    """A mean and its 95% CI, e.g. "0.31 [0.28, 0.33]"; "n/a" where no unit defines it."""
    if not e.n:
        return "n/a"
    fmt = ",.0f" if metric == "steps90" else f".{digits(metric)}f"
    ci = f" [{e.lo:{fmt}}, {e.hi:{fmt}}]" if np.isfinite(e.lo) else ""
    return f"{e.value:{fmt}}{ci}"


def signal_name(arm: str) -> str:
    """An arm as its rows name it by default: its signal, e.g. abs_td of handmade_abs_td."""
    return arm.split("_", 1)[1]


def found(result: dict, arms: list[str], metrics, key: str = "ref", name=None) -> str:
    """Each metric: every arm's value and, where it has one, its difference from the reference."""
    name = name or signal_name
    parts = []
    for m in metrics:
        items = []
        for a in arms:
            e, d = result["est"][a][m], result["diff"].get((a, key), {}).get(m)
            n = f" (N={e.n})" if e.n != len(result["values"][a]["units"]) else ""
            items.append(f"{name(a)} {value_text(e, m)}{n}" + (f" ({d.text(digits(m))})" if d else ""))
        parts.append(f"{LABELS[m]}: " + "; ".join(items))
    return ". ".join(parts)


def answer(result: dict, arms: list[str], metrics, key: str = "ref", name=None) -> str:
    """Per metric: which arms differ from their reference (higher or lower) and which do not."""
    name = name or signal_name
    parts = []
    for m in metrics:
        diffs = [(a, result["diff"][(a, key)][m]) for a in arms if (a, key) in result["diff"]]
        if not diffs:
            continue
        moved = [f"{name(a)} {'higher' if d.est.value > 0 else 'lower'}" for a, d in diffs if d.differs]
        same = [name(a) for a, d in diffs if not d.differs]
        text = ", ".join(moved) + (f" (no difference: {', '.join(same)})" if same else "") if moved else "no difference"
        parts.append(f"{LABELS[m]}: {text}")
    return "; ".join(parts)


def row(result: dict, rid: str, question: str, group: list[str], metrics, key="ref", name=None, text=None) -> list:
    """The row (COLUMNS) of a question on the arms of `group`, none if the group is empty;
    the answer is `text`, or else which arms differ (`answer`)."""
    if not group:
        return []
    ns = sorted({len(result["values"][a]["units"]) for a in group})
    return [
        {
            "id": rid,
            "question": question,
            "found": found(result, group, metrics, key, name),
            "N": f"{'/'.join(map(str, ns))} learning tests per arm",
            "answer": text or answer(result, group, metrics, key, name),
        }
    ]


def metrics(result: dict) -> list[dict]:
    """The study's numbers as data (METRIC_COLUMNS): a row per arm and metric, with its
    difference from each of its references ("against": ref or base; none: no reference)."""
    out = []
    for a in result["arms"]:
        for m in result["metrics"]:
            e = result["est"][a][m]
            head = {"study": result["study"], "arm": a, "metric": m, "value": e.value, "lo": e.lo, "hi": e.hi, "n": e.n}
            against = [(k, result["diff"][(a, k)][m]) for k in ("ref", "base") if (a, k) in result["diff"]]
            if not against:
                out.append(head | dict.fromkeys(METRIC_COLUMNS[7:], "") | {"against": "none"})
            for k, d in against:
                diff = {"diff": d.est.value, "diff_lo": d.est.lo, "diff_hi": d.est.hi, "pairs": d.est.n}
                out.append(head | {"against": k, "ref": d.ref, **diff, "p": d.p, "differs": d.differs})
    return out


def details(result: dict) -> str:
    """The study's section of summary.md: every arm's value of every metric."""
    ms = result["metrics"]
    lines = [
        f"### {result['study']}",
        "",
        "| arm | " + " | ".join(LABELS[m] for m in ms) + " |",
        "|---|" + "---|" * len(ms),
    ]
    for a in result["arms"]:
        lines.append(f"| {a} | " + " | ".join(value_text(result["est"][a][m], m) for m in ms) + " |")
    return "\n".join(lines)

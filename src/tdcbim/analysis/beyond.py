"""The studies beyond the paper (experiments/beyond.py), from their tables only.

Every number is per learning test (a unit: one run's test, N = runs x tests per arm),
then a mean with a 95% percentile bootstrap CI over units (analysis/stats.py, seeded by
experiment.seed). Arms live on the same seeds, so an arm is compared with its reference
arm unit by unit: the mean of the paired differences with its bootstrap CI, and a
two-sided Wilcoxon signed-rank p. The rule, fixed before any result was seen: an arm
*differs* from its reference in a metric when the CI of the paired difference excludes 0
and p < 0.05 (no correction for the several comparisons: each is reported); otherwise
"no difference" at this N.

    study        arms                              reference arm
    ablation     handmade_S, evolved_S, S a signal  the same reinforcers under td
    unlearnable  noise_S, zero_S, handmade_S        noise_td, zero_td, handmade_td; and
                                                    each under S against handmade_S, its
                                                    reinforcers unchanged
    experts      handmade_td_E, random_td_E         the same reinforcers with 3 experts

Per unit (start, end: the first and the last tenth of the childhood's windows, as claims
C3 and C4 read them; c3_c4.childhood_values computes those):
    nmi_start, nmi_end, nmi_gain, distinct, track_start, track_end   C3's and C4's values
    entropy_end   the mean over R, G, B of the entropy (bits) of the picked expert given
                  that colour in view, at the end (0: one expert per colour)
    match_end     (hand-made reinforcers) the share of the R, G, B picks at the end that go
                  to an expert whose reinforcer rewards the colour in view
    fitness       adult performance over the whole of each sub-task's learning, the mean
                  over the six (the GA's fitness, over the learning test's steps)
    final         the mean of the last tenth of the windows of the six sub-tasks' mean curve
    steps90       the step where that curve first reaches 90% of its own final value
                  (learning speed; fewer is faster)
The unlearnable study also follows one expert u (the replaced one; in the unchanged
hand-made arms, the same expert, blue's):
    share, share_start, share_end   u's share of the picks: over the whole childhood, its
                  first and its last tenth. An expert learns in the step after it acted,
                  and only then, so its share of the learning steps is its share of the
                  picks (one step later; they differ by at most one step of a window)
    others_reward_end   the other experts' mean reinforcer reward per learning step at the
                  end (how well they do what their reinforcers ask)
    others_match_end    the share of their colours' (R, G) picks at the end going to the
                  expert of that colour
    td_own, td_other, td_black   the learnable experts' mean TD error per learning step
                  over the childhood, by the colour in view when they acted: their own
                  colour, another track colour, black
    td_u          u's mean TD error per learning step over the childhood
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pandas as pd

from tdcbim.analysis.claims.c3_c4 import childhood_arrays, childhood_values, edge_windows
from tdcbim.analysis.stats import Estimate, bootstrap_ci, final_value, steps_to

STUDIES = ("ablation", "unlearnable", "experts")
SIGNALS = ("td", "abs_td", "reward", "random")
LEVEL = 0.9  # learning speed: steps to this share of the own final level
NEEDS = ("beyond_arms", "learning", "beyond_childhood")
PROTOTYPE = {"td": 0.78, "abs_td": 0.13}  # an earlier prototype's share of picks on a noise expert
# the metrics of each study, in the order the metrics file and the figures list them
METRICS = {
    "ablation": ("nmi_end", "distinct", "track_end", "fitness", "steps90", "nmi_start", "track_start", "final"),
    "unlearnable": (
        "share",
        "share_start",
        "share_end",
        "others_reward_end",
        "others_match_end",
        "td_own",
        "td_other",
        "td_black",
        "td_u",
        "fitness",
        "nmi_end",
        "distinct",
    ),
    "experts": ("nmi_end", "entropy_end", "match_end", "distinct", "track_end", "fitness", "steps90", "final"),
}
UNITS = ["run", "test"]


def _cube(childhood: pd.DataFrame, column: str) -> np.ndarray:
    """(units, windows, 4 colours, experts) of one column of the childhood table."""
    keys = ["run", "test", "window", "colour", "expert"]
    return childhood_arrays(childhood[[*keys, column]].rename(columns={column: "picks"}))


def _ratio(num, den) -> np.ndarray:
    """num / den, NaN where den is 0 (a share of nothing is undefined)."""
    den = np.asarray(den, float)
    return np.asarray(num, float) / np.where(den != 0, den, np.nan)


def _entropy_bits(counts: np.ndarray) -> float:
    p = counts[counts > 0] / counts.sum() if counts.sum() > 0 else np.zeros(0)
    return float(-(p * np.log2(p)).sum())


def specialisation(picks: np.ndarray, colours: np.ndarray) -> dict[str, np.ndarray]:
    """C3's and C4's values of each unit, with entropy_end and match_end (module docstring).
    picks: (units, windows, 4, E); colours: (E,) the colour each expert's reinforcer
    rewards, -1 where none."""
    values = [childhood_values(p) for p in picks]
    out = {k: np.array([v[k] for v in values], dtype=float) for k in ("nmi_start", "nmi_end", "track_start")}
    out["track_end"] = np.array([v["track_end"] for v in values])
    out["nmi_gain"] = out["nmi_end"] - out["nmi_start"]
    out["distinct"] = np.array([float(v["distinct_end"]) for v in values])
    _, last = edge_windows(picks.shape[1])
    end = picks[:, last, 1:, :].sum(axis=1)  # (units, R G B, E)
    out["entropy_end"] = np.array([np.mean([_entropy_bits(c) for c in u]) for u in end])
    own = colours[None, None, :] == np.arange(1, 4)[None, :, None]
    total = end.sum(axis=(1, 2))
    out["match_end"] = _ratio((end * own).sum(axis=(1, 2)), total)
    if not (colours > 0).any():
        out["match_end"][:] = np.nan
    return out


def adult(learning: pd.DataFrame, arm: str) -> dict[str, np.ndarray]:
    """fitness, final and steps90 of each unit (module docstring), units sorted by run, test."""
    sub = learning[learning.condition == arm]
    curves = sub.groupby([*UNITS, "window"]).performance.mean().unstack("window").to_numpy()
    steps = sub.groupby("window").step_end.first().to_numpy()
    sizes = np.diff(steps, prepend=0)
    final = np.array([final_value(c) for c in curves])
    return {
        "fitness": curves @ sizes / sizes.sum(),
        "final": final,
        "steps90": np.array([steps_to(c, steps, LEVEL * f) for c, f in zip(curves, final)]),
    }


def follow(picks: np.ndarray, td: np.ndarray, r: np.ndarray, colours: np.ndarray, u: int) -> dict[str, np.ndarray]:
    """The unlearnable study's values of each unit for expert u (module docstring); the
    learnable experts are the others whose reinforcer rewards a colour."""
    first, last = edge_windows(picks.shape[1])
    share = lambda sl: _ratio(picks[:, sl, :, u].sum(axis=(1, 2)), picks[:, sl].sum(axis=(1, 2, 3)))  # noqa: E731
    others = [e for e in range(picks.shape[3]) if e != u and colours[e] > 0]
    p_end, r_end = picks[:, last][..., others].sum(axis=1), r[:, last][..., others].sum(axis=1)  # (units, 4, k)
    own = np.array([[colours[e] == c for e in others] for c in range(4)])  # (4 colours, k)
    track = [c for c in (1, 2, 3) if c in colours[others]]  # the others' colours
    on_track = picks[:, last].sum(axis=1)[:, track].sum(axis=(1, 2))  # every pick with one of them in view

    def mean_td(mask):  # the learnable experts' TD per learning step where mask (4, k) holds
        return _ratio((td[..., others] * mask).sum(axis=(1, 2, 3)), (picks[..., others] * mask).sum(axis=(1, 2, 3)))

    black = np.zeros_like(own)
    black[0] = True
    return {
        "share": share(slice(None)),
        "share_start": share(first),
        "share_end": share(last),
        "share_curve": _ratio(picks[..., u].sum(axis=2), picks.sum(axis=(2, 3))),  # (units, windows), for the figure
        "others_reward_end": _ratio(r_end.sum(axis=(1, 2)), p_end.sum(axis=(1, 2))),
        "others_match_end": _ratio((p_end * own).sum(axis=(1, 2)), on_track),
        "td_own": mean_td(own),
        "td_other": mean_td(~own & ~black),
        "td_black": mean_td(black),
        "td_u": _ratio(td[..., u].sum(axis=(1, 2)), picks[..., u].sum(axis=(1, 2))),
    }


@dataclass
class Diff:
    """An arm against its reference, unit by unit: the mean paired difference (CI, N of
    the pairs where both are defined), the Wilcoxon p, and the verdict."""

    ref: str
    est: Estimate
    p: float

    @property
    def differs(self) -> bool:
        return bool(np.isfinite(self.est.lo) and (self.est.lo > 0 or self.est.hi < 0) and self.p < 0.05)

    def text(self, digits: int = 2) -> str:
        """The difference, its CI and p, e.g. "Δ -0.26 [-0.30, -0.21] p 2e-06"."""
        e = self.est
        if not np.isfinite(e.value):
            return "Δ n/a"
        ci = f" [{e.lo:+.{digits}f}, {e.hi:+.{digits}f}]" if np.isfinite(e.lo) else ""
        return f"Δ {e.value:+.{digits}f}{ci} p {self.p:.2g}"


def estimate(v: np.ndarray, rng: np.random.Generator) -> Estimate:
    """Mean and 95% bootstrap CI over the units where v is defined."""
    v = np.asarray(v, float)
    v = v[np.isfinite(v)]
    if not v.size:
        return Estimate(float("nan"), float("nan"), float("nan"), 0)
    return Estimate(float(v.mean()), *bootstrap_ci(v, np.mean, rng), len(v))


def wilcoxon(d: np.ndarray) -> float:
    """Two-sided Wilcoxon signed-rank p of paired differences (1 where all are 0)."""
    from scipy.stats import wilcoxon as test

    d = d[np.isfinite(d)]
    if not d.size or not d.any():
        return 1.0 if d.size else float("nan")
    return float(test(d).pvalue)


def paired(a: np.ndarray, b: np.ndarray, ref: str, rng: np.random.Generator) -> Diff:
    d = np.asarray(a, float) - np.asarray(b, float)
    return Diff(ref, estimate(d, rng), wilcoxon(d))


def _arm_frame(arms: pd.DataFrame, arm: str) -> pd.DataFrame:
    sub = arms[arms.arm == arm].sort_values("expert")
    if sub.empty:
        raise ValueError(f"no arm {arm!r} in the arms table")
    return sub


def unit_values(tables: Mapping[str, pd.DataFrame], arm: str, follow_expert: int | None = None) -> dict:
    """Every per-unit value of an arm (module docstring): "units" (run, test) pairs, and
    each metric an array over them; `follow_expert`: also `follow` that expert."""
    spec = _arm_frame(tables["beyond_arms"], arm)
    colours = spec.colour.to_numpy()
    ch = tables["beyond_childhood"]
    ch = ch[ch.condition == arm]
    units = ch[UNITS].drop_duplicates().sort_values(UNITS).itertuples(index=False, name=None)
    picks, td, r = (_cube(ch, c) for c in ("picks", "td", "r"))
    out = {"units": list(units), **specialisation(picks, colours), **adult(tables["learning"], arm)}
    if follow_expert is not None:
        out |= follow(picks, td, r, colours, follow_expert)
    return out


def _pairs(study: str, arms: pd.DataFrame) -> list[tuple[str, str | None]]:
    """(arm, its reference arm or None) of the study, for the arms the tables hold."""
    have = set(arms.arm)
    spec = arms.drop_duplicates("arm").set_index("arm")
    out = []
    if study == "ablation":
        for kind in ("handmade", "evolved"):
            out += [(f"{kind}_{s}", None if s == "td" else f"{kind}_td") for s in SIGNALS]
    elif study == "unlearnable":
        for kind in ("noise", "zero", "handmade"):
            out += [(f"{kind}_{s}", None if s == "td" else f"{kind}_td") for s in SIGNALS]
    else:
        for kind in ("handmade", "random"):
            plain = spec[(spec.reinforcers == kind) & (spec.signal == "td") & (spec.unlearnable == "none")]
            counts = sorted(plain.experts)
            names = {n: f"{kind}_td" + ("" if n == 3 else f"_{n}") for n in counts}
            out += [(names[n], None if n == 3 else names[3]) for n in counts if 3 in names]
    return [(a, ref) for a, ref in out if a in have and (ref is None or ref in have)]


def compute(tables: Mapping[str, pd.DataFrame], study: str, seed: int = 0) -> dict:
    """One study: per arm its reference, its per-unit values, an Estimate per metric, and
    a Diff per metric against the reference (and, in the unlearnable study, against the
    unchanged hand-made reinforcers under the same signal: "base")."""
    if study not in STUDIES:
        raise ValueError(f"unknown study {study!r} (allowed: {', '.join(STUDIES)})")
    rng = np.random.default_rng(seed)
    arms = tables["beyond_arms"]
    pairs = _pairs(study, arms)
    u = None
    if study == "unlearnable":
        held = arms[arms.unlearnable_expert >= 0].unlearnable_expert
        u = int(held.iloc[0]) if len(held) else 2
    values = {a: unit_values(tables, a, u) for a, _ in pairs}
    out = {"study": study, "arms": [a for a, _ in pairs], "ref": dict(pairs), "values": values, "follow": u}
    out["est"] = {a: {m: estimate(values[a][m], rng) for m in METRICS[study]} for a, _ in pairs}
    out["diff"] = {}
    for a, ref in pairs:
        refs = {"ref": ref} if ref else {}
        base = "handmade_" + a.split("_", 1)[1]
        if study == "unlearnable" and not a.startswith("handmade") and base in values:
            refs["base"] = base
        for key, b in refs.items():
            if values[a]["units"] != values[b]["units"]:
                raise ValueError(f"{a} and {b} hold different learning tests: they cannot be paired")
            out["diff"][(a, key)] = {m: paired(values[a][m], values[b][m], b, rng) for m in METRICS[study]}
    return out


# ---------------------------------------------------------------- the claims-style table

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
COLUMNS = ["id", "question", "found", "N", "answer"]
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


def _digits(metric: str) -> int:
    return 0 if metric == "steps90" else 3 if metric.startswith("td_") else 2


def _value(e: Estimate, metric: str) -> str:
    """A mean and its 95% CI, e.g. "0.31 [0.28, 0.33]"; N where it is not every unit's."""
    if not e.n:
        return "n/a"
    fmt = ",.0f" if metric == "steps90" else f".{_digits(metric)}f"
    ci = f" [{e.lo:{fmt}}, {e.hi:{fmt}}]" if np.isfinite(e.lo) else ""
    return f"{e.value:{fmt}}{ci}"


def _short(arm: str) -> str:
    """An arm of the many-experts study as its rows name it: by its number of experts."""
    last = arm.rsplit("_", 1)[-1]
    return f"{last} experts" if last.isdigit() else "3 experts"


def _found(result: dict, arms: list[str], metrics, key: str = "ref", name=None) -> str:
    """Each metric: every arm's value and, where it has one, its difference from the reference."""
    name = name or (lambda a: a.split("_", 1)[1])
    parts = []
    for m in metrics:
        items = []
        for a in arms:
            e, d = result["est"][a][m], result["diff"].get((a, key), {}).get(m)
            n = f" (N={e.n})" if e.n != len(result["values"][a]["units"]) else ""
            items.append(f"{name(a)} {_value(e, m)}{n}" + (f" ({d.text(_digits(m))})" if d else ""))
        parts.append(f"{LABELS[m]}: " + "; ".join(items))
    return ". ".join(parts)


def _answer(result: dict, arms: list[str], metrics, key: str = "ref", name=None) -> str:
    """Per metric: which arms differ from their reference (higher or lower) and which do not."""
    name = name or (lambda a: a.split("_", 1)[1])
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


def _n(result: dict, arms: list[str]) -> str:
    ns = sorted({len(result["values"][a]["units"]) for a in arms})
    return f"{'/'.join(map(str, ns))} learning tests per arm"


def _prototype(result: dict) -> str:
    """The prototype's finding (a noise expert kept 78% of the picks under td, 13% under
    |TD|) by the rule fixed beforehand: confirmed if, at the end of childhood, td's CI lies
    above 1/2 and abs_td's below 1/3; refuted if neither; partly if one."""
    est = result["est"]
    if "noise_td" not in est or "noise_abs_td" not in est:
        return ""
    td, ab = est["noise_td"]["share_end"], est["noise_abs_td"]["share_end"]
    held = (td.lo > 0.5) + (ab.hi < 1 / 3)
    verdict = ("refuted", "partly confirmed", "confirmed")[held]
    return (
        f"the prototype's finding (td {PROTOTYPE['td']:.0%}, abs_td {PROTOTYPE['abs_td']:.0%} of the picks on the "
        f"noise expert) is {verdict}: here td {td.value:.0%}, abs_td {ab.value:.0%} at the end of childhood"
    )


def rows(result: dict) -> list[dict]:
    """The study's rows of the claims-style table."""
    study, arms = result["study"], result["arms"]
    out = []

    def row(rid, question, group, metrics, key="ref", name=None, answer=None):
        if not group:
            return
        out.append(
            {
                "id": rid,
                "question": question,
                "found": _found(result, group, metrics, key, name),
                "N": _n(result, group),
                "answer": answer or _answer(result, group, metrics, key, name),
            }
        )

    if study == "ablation":
        for i, kind in enumerate(("handmade", "evolved")):
            group = [a for a in arms if a.startswith(kind + "_")]
            who = {"handmade": "hand-made reinforcers", "evolved": "evolved elites"}[kind]
            row(
                f"A{3 * i + 1}",
                f"{who}: does the childhood signal change one expert per colour (C3)?",
                group,
                ("nmi_end", "distinct"),
            )
            row(f"A{3 * i + 2}", f"{who}: does it change the exploration of the track (C4)?", group, ("track_end",))
            row(
                f"A{3 * i + 3}",
                f"{who}: does it change adult fitness and learning speed?",
                group,
                ("fitness", "steps90"),
            )
    elif study == "unlearnable":
        for i, kind in enumerate(("noise", "zero")):
            group = [a for a in arms if a.startswith(kind + "_")]
            if not group:
                continue
            what = {
                "noise": "a noise reinforcer (a fresh U[-1, 1] reward every step)",
                "zero": "an impossible goal (all genes zero: r = 0 always)",
            }[kind]
            proto = _prototype(result) if kind == "noise" else ""
            base = _answer(result, group, ("share_end",), "base")
            row(
                f"U{i + 1}",
                f"how much of the childhood goes to the expert of {what}, beside the unchanged blue expert?",
                group + [a for a in arms if a.startswith("handmade_")],
                ("share", "share_end"),
                "base",
                name=lambda a: a,
                answer=(proto + "; " if proto else "")
                + "against the unchanged blue expert under the same signal: "
                + base,
            )
        group = [a for a in arms if not a.startswith("handmade_")]
        row(
            "U3",
            "what do the other two experts learn meanwhile (against the unchanged reinforcers, same signal)?",
            group,
            ("others_reward_end", "others_match_end", "fitness"),
            "base",
            name=lambda a: a,
        )
        tds = [a for a in arms if a.endswith("_td") and not a.endswith("abs_td")]
        row(
            "U4",
            "the mechanism under td: the sign of the experts' TD error by the colour in view",
            tds,
            ("td_own", "td_other", "td_black", "td_u"),
            "none",
            name=lambda a: a,
            answer=_mechanism(result, tds),
        )
    else:
        for i, kind in enumerate(("handmade", "random")):
            group = [a for a in arms if a.startswith(kind + "_")]
            who = {"handmade": "hand-made reinforcers repeated", "random": "random reinforcers"}[kind]
            spec = (
                ("nmi_end", "entropy_end", "match_end", "distinct")
                if kind == "handmade"
                else ("nmi_end", "entropy_end", "distinct")
            )
            row(
                f"M{2 * i + 1}",
                f"{who}: does the selector still specialise with more experts?",
                group,
                spec,
                name=_short,
            )
            row(
                f"M{2 * i + 2}",
                f"{who}: adult fitness and learning speed with more experts",
                group,
                ("fitness", "steps90"),
                name=_short,
            )
    return out


def _sign(e: Estimate) -> str:
    if not np.isfinite(e.lo):
        return "undefined"
    return "negative" if e.hi < 0 else "positive" if e.lo > 0 else "not different from 0"


def _mechanism(result: dict, arms: list[str]) -> str:
    """In words: the sign (CI) of each TD mean of the U4 row."""
    parts = []
    for a in arms:
        e = result["est"][a]
        followed = (
            "the noise expert"
            if a.startswith("noise")
            else "the zero expert"
            if a.startswith("zero")
            else "blue's expert"
        )
        parts.append(
            f"{a}: learnable experts' TD on their colour {_sign(e['td_own'])}, "
            f"on another colour {_sign(e['td_other'])}, on black {_sign(e['td_black'])}; "
            f"{followed}'s {_sign(e['td_u'])}"
        )
    return "; ".join(parts)


def metrics(result: dict) -> list[dict]:
    """The study's numbers as data (METRIC_COLUMNS): a row per arm and metric, with its
    difference from each of its references ("against": ref or base; none: no reference)."""
    out = []
    for a in result["arms"]:
        for m in METRICS[result["study"]]:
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
    ms = METRICS[result["study"]]
    lines = [
        f"### {result['study']}",
        "",
        "| arm | " + " | ".join(LABELS[m] for m in ms) + " |",
        "|---|" + "---|" * len(ms),
    ]
    for a in result["arms"]:
        lines.append(f"| {a} | " + " | ".join(_value(result["est"][a][m], m) for m in ms) + " |")
    return "\n".join(lines)


def scale_text(cfg) -> str:
    """The scale of the studies: learning tests per arm and their lengths."""
    lt, life, ev = cfg.learning_test, cfg.life, cfg.evolution
    return (
        f"{cfg.experiment.runs} runs x {lt.repeats} learning tests per arm, each a childhood of "
        f"{life.childhood_steps:,} steps and 6 x {lt.steps:,} adult steps (windows of {lt.window:,}); evolved elites "
        f"of {cfg.experiment.runs} GA runs x {ev.generations} generations, population {ev.population}; "
        f"seed {cfg.experiment.seed}"
    )


def write(
    tables: Mapping[str, pd.DataFrame], studies, seed: int, scale: str, md_path, csv_path, metrics_path
) -> list[dict]:
    """The claims-style summary (Markdown and CSV) and the metrics file of `studies`."""
    from tdcbim.data.files import write_text
    from tdcbim.data.tables import to_csv

    results = [compute(tables, s, seed) for s in studies]
    table = [r for res in results for r in rows(res)]
    head = [
        "# Beyond the paper: signal ablation, an unlearnable skill, many experts",
        "",
        f"Scale: {scale}.",
        "",
        "Each arm lives the same learning tests (seeds); an arm differs from its reference when the 95% "
        "bootstrap CI of the paired difference excludes 0 and the Wilcoxon signed-rank p < 0.05 "
        "(uncorrected); otherwise: no difference.",
        "",
        "| " + " | ".join(COLUMNS) + " |",
        "|" + "---|" * len(COLUMNS),
    ]
    body = ["| " + " | ".join(str(r[k]).replace("|", "/") for k in COLUMNS) + " |" for r in table]
    text = "\n".join(head + body + ["", "## Details", ""] + ["\n\n".join(details(r) for r in results), ""])
    write_text(md_path, text)
    write_text(csv_path, to_csv(pd.DataFrame(table, columns=COLUMNS)))
    write_text(metrics_path, to_csv(pd.DataFrame([m for r in results for m in metrics(r)], columns=METRIC_COLUMNS)))
    return table

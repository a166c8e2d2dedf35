"""C2, adult learning speed: adult sub-tasks are learned faster by the hierarchy than by a
flat learner.

Speed-up of hierarchical over flat learning: steps for the flat learner to reach a
fraction (50%, 90%) of its own final performance, divided by the hierarchy's steps to
reach the same level (> 1: the hierarchy is faster). Bootstrap over learning tests, each
condition resampled on its own. Undefined (NaN) where the hierarchy never gets there; a
lower bound (listed in "first_window") where it is there in its first window. Each
learner's final performance is also given against the upper bound of any policy
(finals_upper, from the table's performance_upper, where it holds it), and its steps to
90% of its own final level (own90, drawn last; a view that the verdict does not read).

Verdict (fixed before any result was seen; documented in docs/model.md, "Claims and how
each verdict is decided"):
    yes     every hierarchical condition is faster (CI of the 90% ratio above 1) than both
            flat baselines, and at least 2x faster than the rate-matched one
    partly  some hierarchical condition is faster than some baseline
    no      none is

A flat baseline of another library (BASELINES: PPO, `snakemake baselines`) gets a row of
its own, "C2 vs PPO", only when its logs are in the learning table; the rows above do not
change. Its speed-ups are read as above, with PPO as the flat learner. Its verdict:
    yes     every hierarchical condition is faster than it (CI of the 90% ratio above 1)
    partly  some hierarchical condition is
    no      none is
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from tdcbim.analysis.claims.common import SHORT, command, estimate_metric
from tdcbim.analysis.stats import BOOTSTRAP, Estimate, bootstrap_ci, final_value, learning_units, steps_to
from tdcbim.constants import BASELINES

NEEDS = ("learning",)
PAPER = {"speed_up": 4}  # the hierarchy learns the adult sub-tasks ~4x faster than a flat learner
HIERARCHICAL = ("reinforcers", "experts")
FLAT = ("flat", "flat_tuned")  # rate-matched, tuned
BASELINE_NAMES = {"ppo": "PPO"}  # constants.BASELINES, flat learners of other libraries: a row each, "C2 vs PPO"
LEVELS = (0.5, 0.9)


def paper_text() -> str:
    """The table's paper column."""
    return f"~{PAPER['speed_up']}x faster"


def _speed_up(fu, steps, hu, hsteps, frac: float, rng) -> tuple[Estimate, bool]:
    """The speed-up of hierarchy units `hu` over flat units `fu` to `frac` of the flat
    learner's final level, its bootstrap CI, and whether the hierarchy is there at once."""

    def ratio(f_idx, h_idx):
        fc, hc = fu[f_idx].mean(axis=0), hu[h_idx].mean(axis=0)
        level = frac * final_value(fc)
        s_flat, s_hier = steps_to(fc, steps, level), steps_to(hc, hsteps, level)
        return s_flat / s_hier if np.isfinite(s_hier) and s_hier > 0 else float("nan")

    value = ratio(np.arange(len(fu)), np.arange(len(hu)))
    at_once = hu.mean(axis=0)[0] >= frac * final_value(fu.mean(axis=0))  # the ratio is a lower bound
    draws = np.array(
        [ratio(rng.integers(0, len(fu), len(fu)), rng.integers(0, len(hu), len(hu))) for _ in range(BOOTSTRAP)]
    )
    ok = draws[np.isfinite(draws)]
    lo, hi = np.percentile(ok, [2.5, 97.5]) if ok.size >= BOOTSTRAP / 2 else (np.nan, np.nan)
    return Estimate(value, float(lo), float(hi), min(len(fu), len(hu))), bool(at_once)


def _ratios(units: dict, flats, rng) -> tuple[dict, set]:
    """Every (hierarchy, flat, level) speed-up among `units`, drawn from `rng` in that order."""
    out, at_once = {}, set()
    for flat in (f for f in flats if f in units):
        for hier in (h for h in HIERARCHICAL if h in units):
            for frac in LEVELS:
                out[(hier, flat, frac)], there = _speed_up(*units[flat], *units[hier], frac, rng)
                if there:
                    at_once.add((hier, flat, frac))
    return out, at_once


def _final(u: np.ndarray, rng) -> Estimate:
    return Estimate(final_value(u.mean(axis=0)), *bootstrap_ci(u, lambda r: final_value(r.mean(axis=0)), rng), len(u))


def compute(tables: Mapping[str, pd.DataFrame], seed: int = 0) -> dict:
    """Every number of C2 (see the module docstring), from the learning table. A baseline
    (BASELINES) draws from a stream of its own, so the other numbers are the same with it or without."""
    learning = tables["learning"]
    rng = np.random.default_rng(seed)
    present = sorted(set(learning.condition))  # sorted: the bootstrap draws in a fixed order
    units = {c: learning_units(learning, c) for c in present if c not in BASELINES}
    out, at_once = _ratios(units, FLAT, rng)
    finals = {c: _final(u, rng) for c, (u, _) in units.items()}
    baselines_upper = {}
    for b in (b for b in BASELINES if b in present):
        brng = np.random.default_rng([seed, 1 + BASELINES.index(b)])
        theirs, there = _ratios(units | {b: learning_units(learning, b)}, (b,), brng)
        out |= theirs
        at_once |= there
        finals[b] = _final(learning_units(learning, b)[0], brng)
        baselines_upper |= _finals_upper(learning, [b], brng)
    finals_upper = _finals_upper(learning, sorted(units), rng)  # rng's draws after those: the others stay
    own90 = {c: _own90(*u, rng) for c, u in sorted(units.items())}  # and these last
    return {
        "own90": own90,
        "ratios": out,
        "first_window": at_once,
        "finals": dict(sorted(finals.items())),
        "finals_upper": finals_upper,
        "baselines_upper": baselines_upper,  # a baseline's, from its own stream: C2's own numbers leave it out
    }


def _own90(u: np.ndarray, steps: np.ndarray, rng) -> Estimate:
    """Steps for a learner's mean curve to reach 90% of its own final level (NaN: never),
    with its bootstrap CI over learning tests: how fast each learner gets to where it ends,
    whatever that level (beside the speed-ups, which measure against the flat learner's)."""

    def own(r):
        curve = r.mean(axis=0)
        return steps_to(curve, steps, 0.9 * final_value(curve))

    return Estimate(own(u), *bootstrap_ci(u, own, rng), len(u))


def _finals_upper(learning: pd.DataFrame, learners: list[str], rng: np.random.Generator) -> dict:
    """Each learner's final performance against the upper bound of any policy; {} without the column."""
    if "performance_upper" not in learning:
        return {}
    out = {}
    for c in learners:
        u, _ = learning_units(learning, c, "performance_upper")
        out[c] = Estimate(
            final_value(u.mean(axis=0)), *bootstrap_ci(u, lambda r: final_value(r.mean(axis=0)), rng), len(u)
        )
    return out


def _faster(e: Estimate | None) -> bool:
    return e is not None and np.isfinite(e.lo) and e.lo > 1.0


def verdict(result: dict) -> str:
    """yes / partly / no by the rule in the module docstring."""
    ratios = result["ratios"]
    if not ratios:
        return "no (no learning tests)"
    pairs = [(h, f) for h in HIERARCHICAL for f in FLAT]
    faster = {p: _faster(ratios.get((*p, 0.9))) for p in pairs}
    if all(faster.values()) and all(ratios[(h, "flat", 0.9)].value >= 2 for h in HIERARCHICAL):
        return "yes"
    return "partly" if any(faster.values()) else "no"


def verdict_vs(result: dict, baseline: str) -> str:
    """yes / partly / no against a baseline, by the rule in the module docstring."""
    faster = [_faster(result["ratios"].get((h, baseline, 0.9))) for h in HIERARCHICAL]
    return "yes" if all(faster) else "partly" if any(faster) else "no"


def _ratio(result: dict, key) -> str:
    return (">= " if key in result["first_window"] else "") + result["ratios"][key].text(2)


def rows(result: dict) -> list[dict]:
    r = result["ratios"]
    short = {"flat": "matched", "flat_tuned": "tuned"}
    ours = "; ".join(
        f"{SHORT[h]} vs {short[f]} flat: {_ratio(result, (h, f, 0.9))}"
        for h in HIERARCHICAL
        for f in FLAT
        if (h, f, 0.9) in r
    )
    n = max((e.n for (_, f, _), e in r.items() if f in FLAT), default=0)
    return [
        {
            "id": "C2",
            "claim": "adult sub-tasks are learned faster by the hierarchy than by a flat learner",
            "paper": paper_text(),
            "ours": f"speed-up to 90% of the flat learner's final level: {ours}",
            "N": f"{n} learning tests per condition",
            "reproduced": verdict(result),
            "command": command("tdcbim learn (per learner and run)", "tdcbim aggregate", "tdcbim summarize"),
        }
    ] + [_baseline_row(result, b) for b in BASELINES if _has(result, b)]


def _has(result: dict, baseline: str) -> bool:
    return any(f == baseline for _, f, _ in result["ratios"])


def _baseline_row(result: dict, b: str) -> dict:
    """The row "C2 vs PPO": the hierarchy's speed-ups over a baseline, like C2's."""
    r, name = result["ratios"], BASELINE_NAMES[b]
    ours = "; ".join(f"{SHORT[h]} vs {name}: {_ratio(result, (h, b, 0.9))}" for h in HIERARCHICAL if (h, b, 0.9) in r)
    n = max((e.n for (_, f, _), e in r.items() if f == b), default=0)
    return {
        "id": f"C2 vs {name}",
        "claim": f"adult sub-tasks are learned faster by the hierarchy than by {name} (stable-baselines3)",
        "paper": f"not in the paper (its C2: {paper_text()} than its own flat learner)",
        "ours": f"speed-up to 90% of {name}'s final level: {ours}",
        "N": f"{n} learning tests per condition",
        "reproduced": verdict_vs(result, b),
        "command": command("tdcbim learn, tdcbim baseline (per run)", "tdcbim aggregate", "tdcbim summarize"),
    }


def metrics(result: dict) -> list[dict]:
    """C2's headline numbers (the metrics file), as its row and details read them:
    speedup<level>_<hierarchy>_<flat> for each pair and level (50, 90), with bound ">="
    where the ratio is a lower bound (the hierarchy there in its first window), and
    final_<learner>, each learner's final performance, then final_upper_<learner>, the
    same against the upper bound of any policy, then own90_<learner>, its steps to 90% of
    its own final level."""
    r, v = result["ratios"], verdict(result)
    out = [
        estimate_metric(
            "C2",
            f"speedup{round(frac * 100)}_{h}_{f}",
            r[(h, f, frac)],
            v,
            ">=" if (h, f, frac) in result["first_window"] else "",
        )
        for h in HIERARCHICAL
        for f in FLAT
        for frac in LEVELS
        if (h, f, frac) in r
    ]
    finals = [
        estimate_metric("C2", f"final_{c}", e, v) for c, e in sorted(result["finals"].items()) if c not in BASELINES
    ]
    finals += [estimate_metric("C2", f"final_upper_{c}", e, v) for c, e in sorted(result["finals_upper"].items())]
    finals += [estimate_metric("C2", f"own90_{c}", e, v) for c, e in result.get("own90", {}).items()]
    return out + finals + [m for b in BASELINES if _has(result, b) for m in _baseline_metrics(result, b)]


def _baseline_metrics(result: dict, b: str) -> list[dict]:
    """The row "C2 vs PPO"'s numbers, named as C2's: speedup<level>_<hierarchy>_<baseline>, final_<baseline>
    and, where the table has the upper-bound scale, final_upper_<baseline>."""
    r, v, claim = result["ratios"], verdict_vs(result, b), f"C2 vs {BASELINE_NAMES[b]}"
    out = [
        estimate_metric(
            claim,
            f"speedup{round(frac * 100)}_{h}_{b}",
            r[(h, b, frac)],
            v,
            ">=" if (h, b, frac) in result["first_window"] else "",
        )
        for h in HIERARCHICAL
        for frac in LEVELS
        if (h, b, frac) in r
    ]
    upper = result["baselines_upper"]
    out.append(estimate_metric(claim, f"final_{b}", result["finals"][b], v))
    return out + ([estimate_metric(claim, f"final_upper_{b}", upper[b], v)] if b in upper else [])


def details(result: dict) -> str:
    r = result["ratios"]
    lines = [
        "### C2: adult learning speed",
        "",
        "Speed-up = steps the flat learner needs to reach a fraction of its own final "
        'performance / steps the hierarchy needs to reach that level (> 1: faster). ">=": the '
        "hierarchy was at that level in its first window, so the ratio is a lower bound.",
        "",
        "| hierarchy | flat baseline | 50% level | 90% level |",
        "|---|---|---|---|",
    ]
    for h in HIERARCHICAL:
        for f in (*FLAT, *BASELINES):
            if (h, f, 0.5) in r:
                lines.append(f"| {h} | {f} | {_ratio(result, (h, f, 0.5))} | {_ratio(result, (h, f, 0.9))} |")
    lines += ["", "Final performance (mean of the last tenth of the windows):", ""]
    upper = result["finals_upper"] | result["baselines_upper"]  # every learner's, or {} without the scale
    if upper:
        lines += ["| learner | final | against the upper bound of any policy |", "|---|---|---|"]
        lines += [f"| {c} | {e.text(3)} | {upper[c].text(3)} |" for c, e in sorted(result["finals"].items())]
    else:
        lines += ["| learner | final |", "|---|---|"]
        lines += [f"| {c} | {e.text(3)} |" for c, e in sorted(result["finals"].items())]
    own = result.get("own90", {})
    if own:
        lines += [
            "",
            "Steps to 90% of the learner's own final level (how fast each gets to where it ends; the speed-ups "
            "above measure against the flat learner's level):",
            "",
            "| learner | steps |",
            "|---|---|",
        ]
        lines += [f"| {c} | {e.text(0)} |" for c, e in own.items()]
    return "\n".join(lines)

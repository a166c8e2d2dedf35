"""Statistics of the claims, computed from the saved tables only.

C1 (evolution speed). For each condition, the best fitness of each generation is
averaged over runs (the curve of Figure 3a). Its *final value* is the mean of that curve
over the last tenth of the generations (at least one), which smooths the noise of a
single generation's best. Reported per condition:
    g90_own     first generation where the mean curve reaches 90% of its own final value
    g_common    first generation where it reaches a common absolute level: 90% of the
                lowest of the three final values (so every condition can reach it)
    final       the final value
    elite       the mean fitness of the final elites re-evaluated on fresh seeds
Each with a 95% percentile bootstrap CI over runs (runs resampled with replacement, the
curve and the statistic recomputed; a seeded Generator, so the CI is reproducible).
Pairwise two-sided Mann-Whitney U tests compare the conditions on per-run values (the
generation at which each run's own best curve reaches 90% of that run's final value,
and each run's re-evaluated elite).

Verdict for C1 (fixed before any result was seen): the paper orders the conditions
reinforcers < experts < experts_selector in generations to high fitness.
    yes     the g90_own and the g_common point estimates are both in that order, and
            both adjacent pairs differ with p < 0.05 (Mann-Whitney U on per-run g90)
    partly  at least one of g90_own and g_common is in that order, but not all of the
            above holds
    no      neither g90_own nor g_common is in that order
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

ORDER = ("reinforcers", "experts", "experts_selector")
PAPER_C1 = {"reinforcers": 5, "experts": 40, "experts_selector": 80}  # generations, of 100
BOOTSTRAP = 2000
ALPHA = 0.05


def best_curves(evo: pd.DataFrame, condition: str) -> np.ndarray:
    """(runs, generations): the best fitness of each generation of each run."""
    sub = evo[evo.condition == condition]
    table = sub.groupby(["run", "generation"]).fitness.max().unstack("generation")
    if table.isna().any().any():
        raise ValueError(f"{condition}: runs differ in their number of generations")
    return table.to_numpy()


def final_value(curve: np.ndarray) -> float:
    n = max(1, len(curve) // 10)
    return float(np.mean(curve[-n:]))


def first_reaching(curve: np.ndarray, level: float) -> float:
    """First generation (0-based) where `curve` >= level; NaN if never."""
    hit = np.flatnonzero(curve >= level)
    return float(hit[0]) if hit.size else float("nan")


def bootstrap_ci(runs: np.ndarray, statistic, rng: np.random.Generator, n: int = BOOTSTRAP):
    """95% percentile CI of statistic(runs[idx]) over runs resampled with replacement."""
    k = len(runs)
    values = np.array([statistic(runs[rng.integers(0, k, k)]) for _ in range(n)], dtype=float)
    values = values[np.isfinite(values)]
    if values.size < n * 0.5:  # mostly undefined (e.g. a level not reached)
        return float("nan"), float("nan")
    lo, hi = np.percentile(values, [2.5, 97.5])
    return float(lo), float(hi)


@dataclass
class Estimate:
    value: float
    lo: float
    hi: float
    n: int

    def text(self, digits: int = 2) -> str:
        if not np.isfinite(self.value):
            return f"not reached (N={self.n})"
        ci = "CI n/a" if not np.isfinite(self.lo) else f"95% CI {self.lo:.{digits}f}-{self.hi:.{digits}f}"
        return f"{self.value:.{digits}f} ({ci}, N={self.n})"


def mann_whitney(a, b) -> float:
    """Two-sided Mann-Whitney U p-value (exact for small samples without ties); NaN if undefined."""
    from scipy.stats import mannwhitneyu

    a = np.asarray(a, float)[np.isfinite(a)]
    b = np.asarray(b, float)[np.isfinite(b)]
    if len(a) == 0 or len(b) == 0 or (np.all(a == a[0]) and np.all(b == a[0])):
        return float("nan")
    return float(mannwhitneyu(a, b, alternative="two-sided").pvalue)


def c1(evo: pd.DataFrame, elites: pd.DataFrame, seed: int = 0) -> dict:
    """Every number of claim C1 (see the module docstring)."""
    conds = [c for c in ORDER if c in set(evo.condition)]
    curves = {c: best_curves(evo, c) for c in conds}
    finals = {c: final_value(curves[c].mean(axis=0)) for c in conds}
    common = 0.9 * min(finals.values())
    rng = np.random.default_rng(seed)
    per = {}
    for c in conds:
        runs = curves[c]
        n = len(runs)
        g90 = lambda r: first_reaching(r.mean(axis=0), 0.9 * final_value(r.mean(axis=0)))  # noqa: E731
        gcom = lambda r: first_reaching(r.mean(axis=0), common)  # noqa: E731
        fin = lambda r: final_value(r.mean(axis=0))  # noqa: E731
        el = elites[elites.condition == c].groupby("run").fitness.mean().to_numpy()
        per[c] = {
            "g90_own": Estimate(g90(runs), *bootstrap_ci(runs, g90, rng), n),
            "g_common": Estimate(gcom(runs), *bootstrap_ci(runs, gcom, rng), n),
            "final": Estimate(fin(runs), *bootstrap_ci(runs, fin, rng), n),
            "elite": Estimate(float(el.mean()), *bootstrap_ci(el, np.mean, rng), len(el)),
            "run_g90": [first_reaching(r, 0.9 * final_value(r)) for r in runs],
            "run_elite": el.tolist(),
            "generations": runs.shape[1],
        }
    tests = {}
    for i, a in enumerate(conds):
        for b in conds[i + 1:]:
            tests[(a, b)] = {"g90": mann_whitney(per[a]["run_g90"], per[b]["run_g90"]),
                             "elite": mann_whitney(per[a]["run_elite"], per[b]["run_elite"])}
    return {"conditions": conds, "common_level": common, "per": per, "tests": tests,
            "verdict": c1_verdict(conds, per, tests)}


def _in_order(values: list[float]) -> bool:
    return all(np.isfinite(values)) and all(a < b for a, b in zip(values, values[1:]))


def c1_verdict(conds, per, tests) -> str:
    if tuple(conds) != ORDER:
        return "no (not all three conditions were run)"
    own = _in_order([per[c]["g90_own"].value for c in conds])
    com = _in_order([per[c]["g_common"].value for c in conds])
    significant = all(tests[(a, b)]["g90"] < ALPHA for a, b in zip(conds, conds[1:]))
    if own and com and significant:
        return "yes"
    if own or com:
        return "partly"
    return "no"

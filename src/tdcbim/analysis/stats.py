"""Generic estimators the claims are computed with, from the saved tables only.

The claims themselves (what each computes, its verdict rule and its row) live in
`tdcbim.analysis.claims`, one module per claim; the rules are documented in docs/model.md
("Claims and how each verdict is decided"). What is here knows no claim:
    best_curves, learning_units   the tables reshaped to (runs or tests, generations or windows)
    final_value, first_reaching, steps_to   where a curve ends and when it gets somewhere
    bootstrap_ci, Estimate        a 95% percentile bootstrap CI over units resampled with
                                  replacement (a seeded Generator, so it is reproducible);
                                  bootstrap_mean_ci, the same for the mean, at once
    estimate                      the mean and that CI over the units where a value is defined
    mann_whitney                  a two-sided Mann-Whitney U p-value
    wilcoxon, paired, Diff        paired units: a two-sided Wilcoxon signed-rank p, and the
                                  mean difference with its CI, p and whether they differ
    nmi, entropy, periodicity     normalised mutual information; entropy; how strongly a path repeats
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

ORDER = ("reinforcers", "experts", "experts_selector")  # the evolved conditions, fastest first in the paper
BOOTSTRAP = 2000


def best_curves(evo: pd.DataFrame, condition: str, column: str = "fitness", how: str = "max") -> np.ndarray:
    """(runs, generations): the best fitness (or `column`) of each generation of each run;
    with how="median", the population's median instead."""
    sub = evo[evo.condition == condition]
    table = sub.groupby(["run", "generation"])[column].agg(how).unstack("generation")
    if table.isna().any().any():
        raise ValueError(f"{condition}: runs differ in their number of generations")
    return table.to_numpy()


def final_value(curve: np.ndarray) -> float:
    """The mean of the curve's last tenth (at least one point)."""
    n = max(1, len(curve) // 10)
    return float(np.mean(curve[-n:]))


def first_reaching(curve: np.ndarray, level: float) -> float:
    """First generation (0-based) where `curve` >= level; NaN if never."""
    hit = np.flatnonzero(curve >= level)
    return float(hit[0]) if hit.size else float("nan")


def bootstrap_ci(runs: np.ndarray, statistic, rng: np.random.Generator, n: int = BOOTSTRAP):
    """95% percentile CI of statistic(runs[idx]) over runs resampled with replacement."""
    values = np.array([statistic(runs[idx]) for idx in _resamples(len(runs), rng, n)], dtype=float)
    return _percentile_ci(values, n)


def bootstrap_mean_ci(v: np.ndarray, rng: np.random.Generator, n: int = BOOTSTRAP):
    """bootstrap_ci(v, np.mean, rng, n) for a 1-D v, the same bits: the same resamples,
    and each one's mean taken by one reduction along the rows."""
    return _percentile_ci(v[_resamples(len(v), rng, n)].mean(axis=1), n)


def _resamples(k: int, rng: np.random.Generator, n: int) -> np.ndarray:
    """(n, k) indices into k units, row i the i-th resample: the same draws as n calls of
    rng.integers(0, k, k), one after another (the bit generator keeps any half-used
    word between calls; tests/test_stats.py checks it), in one call."""
    return rng.integers(0, k, (n, k))


def _percentile_ci(values: np.ndarray, n: int):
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


def estimate(v: np.ndarray, rng: np.random.Generator) -> Estimate:
    """Mean and 95% bootstrap CI over the units where v is defined."""
    v = np.asarray(v, float)
    v = v[np.isfinite(v)]
    if not v.size:
        return Estimate(float("nan"), float("nan"), float("nan"), 0)
    return Estimate(float(v.mean()), *bootstrap_mean_ci(v, rng), len(v))


def mann_whitney(a, b) -> float:
    """Two-sided Mann-Whitney U p-value (exact for small samples without ties); NaN if undefined."""
    from scipy.stats import mannwhitneyu  # scipy.stats (about 1 s) only for a test: the figures import this module

    a = np.asarray(a, float)[np.isfinite(a)]
    b = np.asarray(b, float)[np.isfinite(b)]
    if len(a) == 0 or len(b) == 0 or (np.all(a == a[0]) and np.all(b == a[0])):
        return float("nan")
    return float(mannwhitneyu(a, b, alternative="two-sided").pvalue)


def wilcoxon(d: np.ndarray) -> float:
    """Two-sided Wilcoxon signed-rank p of paired differences (1 where all are 0)."""
    from scipy.stats import wilcoxon as test  # scipy.stats only for a test (mann_whitney)

    d = d[np.isfinite(d)]
    if not d.size or not d.any():
        return 1.0 if d.size else float("nan")
    return float(test(d).pvalue)


@dataclass
class Diff:
    """An arm against its reference, unit by unit: the mean paired difference (CI, N of
    the pairs where both are defined), the Wilcoxon p, and the verdict. The two *differ*
    when the CI excludes 0 and p < 0.05."""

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


def paired(a: np.ndarray, b: np.ndarray, ref: str, rng: np.random.Generator) -> Diff:
    """a against b (named `ref`), unit by unit: a - b where both are defined."""
    d = np.asarray(a, float) - np.asarray(b, float)
    return Diff(ref, estimate(d, rng), wilcoxon(d))


def learning_units(
    learning: pd.DataFrame, condition: str, column: str = "performance"
) -> tuple[np.ndarray, np.ndarray]:
    """(units, windows) performance (or `column`) averaged over the six sub-tasks, and the
    step at the end of each window; a unit is one learning test of one run."""
    sub = learning[learning.condition == condition]
    table = sub.groupby(["run", "test", "window"])[column].mean().unstack("window")
    steps = sub.groupby("window").step_end.first().to_numpy()
    return table.to_numpy(), steps


def steps_to(curve: np.ndarray, steps: np.ndarray, level: float) -> float:
    """The step at the end of the first window where `curve` >= level; NaN if never."""
    g = first_reaching(curve, level)
    return float(steps[int(g)]) if np.isfinite(g) else float("nan")


def nmi(counts: np.ndarray) -> float:
    """Normalised mutual information I(C; E) / mean(H(C), H(E)) of a contingency table.
    Its logarithms are the C library's (math.log) and its sums exactly rounded: numpy's
    vectorised log gives other last bits on CPUs with AVX-512."""
    p = counts / counts.sum() if counts.sum() > 0 else counts
    pc, pe = p.sum(axis=1), p.sum(axis=0)
    nz = p > 0
    mi = math.fsum(a * math.log(a / b) for a, b in zip(p[nz].tolist(), np.outer(pc, pe)[nz].tolist()))
    denom = (entropy(pc) + entropy(pe)) / 2
    return mi / denom if denom > 0 else 0.0


def entropy(q: np.ndarray, base: float = math.e) -> float:
    """-sum q log q over the nonzero entries of q (the C library's log, an exactly rounded sum)."""
    return -math.fsum(v * math.log(v, base) for v in q[q > 0].tolist())


def periodicity(x: np.ndarray, y: np.ndarray) -> tuple[float, int]:
    """How strongly the path repeats itself: the highest autocorrelation of the position
    (mean over x and y) after the autocorrelation has first fallen below zero, and its
    lag (the period, in steps). Near 1 for a path that cycles; (0, 0) when it never
    comes back (the autocorrelation of a drifting path stays positive).

    Its sums are exactly rounded (math.fsum), so every CPU gets the same bits: a BLAS dot
    product's order of summation depends on the CPU's vector unit (and on alignment)."""
    n = len(x)
    ac = np.zeros(n // 2)
    for s in (x, y):
        s = np.asarray(s, float) - np.mean(s)
        var = math.fsum((s * s).tolist())
        if var > 1e-12:
            ac += np.array([math.fsum((s[: n - k] * s[k:]).tolist()) / var for k in range(n // 2)]) / 2
    below = np.flatnonzero(ac < 0)
    if not below.size:
        return 0.0, 0
    lag = int(below[0] + np.argmax(ac[below[0] :]))
    return (float(ac[lag]), lag) if ac[lag] > 0 else (0.0, 0)

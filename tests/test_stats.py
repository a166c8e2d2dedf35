"""The generic estimators of analysis/stats.py, by hand (the claims built on them: test_claims.py)."""

import numpy as np
import pytest

from tdcbim.analysis import stats


def test_first_reaching_and_final_value_by_hand():
    """A curve's final value is the mean of its last tenth; first_reaching is 0-based, NaN if never."""
    curve = np.array([0.1, 0.5, 0.85, 0.9, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.8])
    assert stats.final_value(curve) == 0.8  # last tenth: one generation
    assert stats.first_reaching(curve, 0.72) == 2.0
    assert np.isnan(stats.first_reaching(curve, 2.0))


def test_mann_whitney_of_equal_samples_and_of_an_empty_one():
    """Equal samples give p = 1; an empty sample gives NaN."""
    assert stats.mann_whitney([1, 2, 3], [1, 2, 3]) == pytest.approx(1.0)
    assert np.isnan(stats.mann_whitney([], [1.0]))


def test_nmi_by_hand():
    """A one-to-one table has NMI 1, a uniform one 0."""
    assert stats.nmi(np.eye(3) * 10) == pytest.approx(1.0)
    assert stats.nmi(np.ones((3, 3))) == pytest.approx(0.0)


def test_periodicity_of_a_circle_by_hand():
    """A path that goes round a circle every 150 steps has period 150 and a peak near 1."""
    t = np.arange(1200)
    value, lag = stats.periodicity(np.cos(2 * np.pi * t / 150), np.sin(2 * np.pi * t / 150))
    assert value == pytest.approx(1 - 150 / 1200, abs=0.01) and abs(lag - 150) <= 1  # biased: (n - lag) / n


def test_periodicity_sums_are_exactly_rounded_so_every_cpu_gets_the_same_bits():
    """Each autocorrelation sum is the exact sum of the products, rounded once (as a
    Fraction sum gives it), not a BLAS dot product, whose rounding depends on the CPU: the
    peak is that of the exact sums, bit for bit, wherever the path lies in memory (with
    BLAS, most of these paths' peaks differ in their last bits)."""
    from fractions import Fraction

    def exact(s, k):
        return float(sum((Fraction(a) * Fraction(b) for a, b in zip(s[: len(s) - k], s[k:])), Fraction(0)))

    for seed in range(6):
        rng = np.random.default_rng(seed)
        x, y = np.cumsum(rng.standard_normal((2, 301)), axis=1) + 1e3 * np.sin(np.arange(301) / 9)
        n, ac = len(x), np.zeros(len(x) // 2)
        for s in (x, y):
            s = s - np.mean(s)
            ac += np.array([exact(s, k) / exact(s, 0) for k in range(n // 2)]) / 2
        below = np.flatnonzero(ac < 0)[0]
        lag = int(below + np.argmax(ac[below:]))
        assert stats.periodicity(x, y) == (float(ac[lag]), lag), seed
        shifted = np.frombuffer(np.concatenate([[0.0], x]).tobytes(), offset=8)  # another alignment
        assert stats.periodicity(shifted, y) == stats.periodicity(x, y)


def test_nmi_and_entropy_take_the_c_library_s_log_and_exact_sums():
    """nmi and entropy are what math.log and an exactly rounded sum give, bit for bit
    (numpy's vectorised log differs in the last bits on CPUs with AVX-512)."""
    import math

    counts = np.array([[40.0, 3.0, 1.0], [2.0, 55.0, 7.0], [0.0, 4.0, 61.0]])
    p = counts / counts.sum()
    pc, pe = p.sum(axis=1), p.sum(axis=0)
    mi = math.fsum(p[i, j] * math.log(p[i, j] / (pc[i] * pe[j])) for i in range(3) for j in range(3) if p[i, j] > 0)
    h = [-math.fsum(v * math.log(v) for v in q) for q in (pc, pe)]
    assert stats.nmi(counts) == mi / ((h[0] + h[1]) / 2)
    assert stats.entropy(pc) == h[0] and stats.entropy(np.array([0.5, 0.5, 0.0]), base=2) == 1.0


def _bootstrap_one_at_a_time(runs, statistic, rng, n=stats.BOOTSTRAP):
    """The bootstrap as written before its resamples were drawn in one call: one draw of
    k indices per resample, the statistic of each, the 2.5th and 97.5th percentiles."""
    k = len(runs)
    values = np.array([statistic(runs[rng.integers(0, k, k)]) for _ in range(n)], dtype=float)
    values = values[np.isfinite(values)]
    if values.size < n * 0.5:
        return float("nan"), float("nan")
    lo, hi = np.percentile(values, [2.5, 97.5])
    return float(lo), float(hi)


@pytest.mark.parametrize("k", [1, 2, 3, 5, 10, 17, 20, 33, 50, 129])
def test_the_bootstrap_draws_its_resamples_at_once_and_gets_the_same_bits(k):
    """bootstrap_ci (a statistic of 2-D units, with NaN) and bootstrap_mean_ci give exactly
    what one draw per resample gives, and leave the generator where it would be: the
    published claims tables do not change (test_published rebuilds them)."""
    data = np.random.default_rng(k)
    runs = data.normal(size=(k, 7)) * 10.0 ** data.integers(-3, 4)
    v = np.round(runs[:, 0], 1)  # ties too

    def statistic(r):
        return stats.first_reaching(r.mean(axis=0), 0.0)  # NaN where never reached

    pairs = (
        (lambda g: stats.bootstrap_ci(runs, statistic, g), lambda g: _bootstrap_one_at_a_time(runs, statistic, g)),
        (lambda g: stats.bootstrap_mean_ci(v, g), lambda g: _bootstrap_one_at_a_time(v, np.mean, g)),
    )
    for seed in range(3):
        for mine, reference in pairs:
            a, b = np.random.default_rng(seed), np.random.default_rng(seed)
            got, want = mine(a), reference(b)
            assert np.array_equal(got, want, equal_nan=True), (seed, got, want)
            assert a.bit_generator.state == b.bit_generator.state


def test_the_percentile_bootstrap_is_scipys_on_the_same_generator():
    """stats.py's bootstrap is scipy.stats.bootstrap's percentile method, resample for
    resample on the same generator, equal to the last bits (docs/contributing.md: why the
    project keeps its own)."""
    from scipy.stats import bootstrap

    for seed in range(5):
        v = np.random.default_rng(seed).random(4 + 3 * seed)
        ours = stats.bootstrap_mean_ci(v, np.random.default_rng(seed + 100))
        theirs = bootstrap(
            (v,), np.mean, n_resamples=stats.BOOTSTRAP, method="percentile", rng=np.random.default_rng(seed + 100)
        )
        assert np.allclose(ours, tuple(theirs.confidence_interval), rtol=0, atol=1e-12)

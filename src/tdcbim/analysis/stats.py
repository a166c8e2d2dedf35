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
        for b in conds[i + 1 :]:
            tests[(a, b)] = {
                "g90": mann_whitney(per[a]["run_g90"], per[b]["run_g90"]),
                "elite": mann_whitney(per[a]["run_elite"], per[b]["run_elite"]),
            }
    return {
        "conditions": conds,
        "common_level": common,
        "per": per,
        "tests": tests,
        "verdict": c1_verdict(conds, per, tests),
    }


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


# ---------------------------------------------------------------- C2: adult learning speed
C2_HIERARCHICAL = ("reinforcers", "experts")
C2_FLAT = ("flat", "flat_tuned")
C2_LEVELS = (0.5, 0.9)


def learning_units(learning: pd.DataFrame, condition: str) -> tuple[np.ndarray, np.ndarray]:
    """(units, windows) performance averaged over the six sub-tasks, and the step at the
    end of each window; a unit is one learning test of one run."""
    sub = learning[learning.condition == condition]
    table = sub.groupby(["run", "test", "window"]).performance.mean().unstack("window")
    steps = sub.groupby("window").step_end.first().to_numpy()
    return table.to_numpy(), steps


def steps_to(curve: np.ndarray, steps: np.ndarray, level: float) -> float:
    g = first_reaching(curve, level)
    return float(steps[int(g)]) if np.isfinite(g) else float("nan")


def c2(learning: pd.DataFrame, seed: int = 0) -> dict:
    """Speed-up of hierarchical over flat learning: steps for the flat learner to reach
    a fraction of its own final performance, divided by the hierarchy's steps to reach
    the same level (> 1: the hierarchy is faster). Bootstrap over learning tests, each
    condition resampled on its own. Undefined (NaN) where the hierarchy never gets there;
    a lower bound (listed in "first_window") where it is there in its first window."""
    rng = np.random.default_rng(seed)
    units = {
        c: learning_units(learning, c) for c in sorted(set(learning.condition))
    }  # sorted: the bootstrap draws in a fixed order
    out, at_once = {}, set()
    for flat in (f for f in C2_FLAT if f in units):
        fu, steps = units[flat]
        for hier in (h for h in C2_HIERARCHICAL if h in units):
            hu, hsteps = units[hier]
            for frac in C2_LEVELS:

                def ratio(f_idx, h_idx, fu=fu, hu=hu, steps=steps, hsteps=hsteps, frac=frac):
                    fc, hc = fu[f_idx].mean(axis=0), hu[h_idx].mean(axis=0)
                    level = frac * final_value(fc)
                    s_flat, s_hier = steps_to(fc, steps, level), steps_to(hc, hsteps, level)
                    return s_flat / s_hier if np.isfinite(s_hier) and s_hier > 0 else float("nan")

                value = ratio(np.arange(len(fu)), np.arange(len(hu)))
                level = frac * final_value(fu.mean(axis=0))
                if hu.mean(axis=0)[0] >= level:  # there in the first window: the ratio is a lower bound
                    at_once.add((hier, flat, frac))
                draws = np.array(
                    [
                        ratio(rng.integers(0, len(fu), len(fu)), rng.integers(0, len(hu), len(hu)))
                        for _ in range(BOOTSTRAP)
                    ]
                )
                ok = draws[np.isfinite(draws)]
                lo, hi = np.percentile(ok, [2.5, 97.5]) if ok.size >= BOOTSTRAP / 2 else (np.nan, np.nan)
                out[(hier, flat, frac)] = Estimate(value, float(lo), float(hi), min(len(fu), len(hu)))
    return {
        "ratios": out,
        "verdict": c2_verdict(out),
        "first_window": at_once,
        "finals": {
            c: Estimate(
                final_value(u.mean(axis=0)), *bootstrap_ci(u, lambda r: final_value(r.mean(axis=0)), rng), len(u)
            )
            for c, (u, _) in units.items()
        },
    }


def _faster(e: Estimate | None) -> bool:
    return e is not None and np.isfinite(e.lo) and e.lo > 1.0


def c2_verdict(ratios: dict) -> str:
    """yes: every hierarchical condition is faster (CI of the 90% ratio above 1) than both
    flat baselines, and at least 2x faster than the rate-matched one; partly: some
    hierarchical condition is faster than some baseline; no: none is."""
    if not ratios:
        return "no (no learning tests)"
    pairs = [(h, f) for h in C2_HIERARCHICAL for f in C2_FLAT]
    faster = {p: _faster(ratios.get((*p, 0.9))) for p in pairs}
    if all(faster.values()) and all(ratios[(h, "flat", 0.9)].value >= 2 for h in C2_HIERARCHICAL):
        return "yes"
    return "partly" if any(faster.values()) else "no"


# ---------------------------------------------------------------- C3, C4: childhood
def edge_windows(n_windows: int) -> tuple[slice, slice]:
    """The first and the last tenth of a childhood's windows (at least one each)."""
    k = max(1, n_windows // 10)
    return slice(0, k), slice(n_windows - k, n_windows)


def nmi(counts: np.ndarray) -> float:
    """Normalised mutual information I(C; E) / mean(H(C), H(E)) of a contingency table."""
    p = counts / counts.sum() if counts.sum() > 0 else counts
    pc, pe = p.sum(axis=1), p.sum(axis=0)
    nz = p > 0
    mi = float((p[nz] * np.log(p[nz] / np.outer(pc, pe)[nz])).sum())
    h = lambda q: float(-(q[q > 0] * np.log(q[q > 0])).sum())  # noqa: E731
    denom = (h(pc) + h(pe)) / 2
    return mi / denom if denom > 0 else 0.0


def childhood_arrays(childhood: pd.DataFrame) -> np.ndarray:
    """(units, windows, 4 colours, experts) pick counts."""
    t = childhood.set_index(["run", "test", "window", "colour", "expert"]).picks.sort_index()
    shape = [len(t.index.levels[i]) for i in range(5)]
    units = t.index.droplevel([2, 3, 4]).unique()
    arr = t.to_numpy().reshape(len(units), shape[2], shape[3], shape[4])
    return arr


def c3_c4(childhood: pd.DataFrame, seed: int = 0) -> dict:
    """C3: NMI between the track colour in view (R, G, B) and the picked expert; C4: the
    fraction of steps with track in view; each over the first and the last tenth of
    childhood, per learning test."""
    rng = np.random.default_rng(seed)
    arr = childhood_arrays(childhood)
    first, last = edge_windows(arr.shape[1])
    start = np.array([nmi(u[first, 1:, :].sum(axis=0)) for u in arr])
    end = np.array([nmi(u[last, 1:, :].sum(axis=0)) for u in arr])
    distinct = np.array([len(set(np.argmax(u[last, 1:, :].sum(axis=0), axis=1))) == 3 for u in arr])
    on = lambda sl: np.array([1 - u[sl, 0, :].sum() / max(1, u[sl].sum()) for u in arr])  # noqa: E731
    track0, track1 = on(first), on(last)

    def est(v):
        return Estimate(float(np.mean(v)), *bootstrap_ci(v, np.mean, rng), len(v))

    return {
        "nmi_start": est(start),
        "nmi_end": est(end),
        "nmi_gain": est(end - start),
        "distinct": float(distinct.mean()),
        "n": len(arr),
        "track_start": est(track0),
        "track_end": est(track1),
        "track_gain": est(track1 - track0),
    }


def c3_verdict(r: dict) -> str:
    """yes: NMI rises (CI of the paired gain above 0) and, at the end, the three colours
    go to three different experts in at least half of the childhoods; partly: one of
    the two; no: neither."""
    rises = r["nmi_gain"].lo > 0
    split = r["distinct"] >= 0.5
    return "yes" if rises and split else "partly" if rises or split else "no"


def periodicity(x: np.ndarray, y: np.ndarray) -> tuple[float, int]:
    """How strongly the path repeats itself: the highest autocorrelation of the position
    (mean over x and y) after the autocorrelation has first fallen below zero, and its
    lag (the period, in steps). Near 1 for a path that cycles; (0, 0) when it never
    comes back (the autocorrelation of a drifting path stays positive)."""
    n = len(x)
    ac = np.zeros(n // 2)
    for s in (x, y):
        s = np.asarray(s, float) - np.mean(s)
        var = float(s @ s)
        if var > 1e-12:
            ac += np.array([float(s[: n - k] @ s[k:]) / var for k in range(n // 2)]) / 2
    below = np.flatnonzero(ac < 0)
    if not below.size:
        return 0.0, 0
    lag = int(below[0] + np.argmax(ac[below[0] :]))
    return (float(ac[lag]), lag) if ac[lag] > 0 else (0.0, 0)


def c4_verdict(r: dict, period_start: float, period_end: float) -> str:
    """yes: time on track rises (CI of the paired gain above 0) and the end-of-childhood
    path is more periodic than the start's; partly: one of the two; no: neither."""
    rises = r["track_gain"].lo > 0
    cyclic = np.isfinite(period_end) and period_end > period_start
    return "yes" if rises and cyclic else "partly" if rises or cyclic else "no"


# ---------------------------------------------------------------- C5: adult sub-tasks
def success_rates(learning: pd.DataFrame, condition: str) -> np.ndarray:
    """(units, 6) share of the trials of the last window that reached the target."""
    sub = learning[learning.condition == condition]
    last = sub[sub.window == sub.window.max()]
    t = last.groupby(["run", "test", "task"])[["rewards", "trials"]].sum()
    rate = (t.rewards / t.trials.where(t.trials > 0)).fillna(0.0)
    return rate.unstack("task").to_numpy()


def junction_switching(traces: pd.DataFrame, window: int = 2) -> dict[str, float]:
    """Per adult task trace: P(expert switch | the colour in view changed within `window`
    steps) / P(switch | it did not). Above 1: switches happen at junctions; inf when all
    switches are near colour changes; NaN when there is no switch at all."""
    out = {}
    for seg, d in traces[traces.segment.str.startswith("task_")].groupby("segment"):
        switch = np.diff(d.expert.to_numpy()) != 0
        change = np.diff(d.view.to_numpy()) != 0
        near = np.convolve(change.astype(float), np.ones(2 * window + 1), mode="same") > 0
        if not switch.any() or not near.any() or near.all():
            out[seg] = float("nan")
            continue
        p_near, p_far = switch[near].mean(), switch[~near].mean()
        out[seg] = float("inf") if p_far == 0 else float(p_near / p_far)
    return out


def c5_verdict(rates: np.ndarray, switching: dict[str, float]) -> str:
    """yes: mean last-window success >= 0.8 on all six sub-tasks and switches concentrate
    at colour changes (ratio > 2) on at least four traced sub-tasks; partly: either
    success >= 0.8 on at least three sub-tasks or that switching pattern; no: neither."""
    solved = int((np.nanmean(rates, axis=0) >= 0.8).sum()) if rates.size else 0
    at_junctions = sum(1 for v in switching.values() if v > 2) >= 4  # NaN > 2 is False; inf > 2
    if solved == 6 and at_junctions:
        return "yes"
    return "partly" if solved >= 3 or at_junctions else "no"

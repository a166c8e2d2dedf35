"""C1, evolution speed: evolved reinforcers reach high fitness in fewer generations than
evolved experts, which need fewer than experts + selector.

For each condition, the best fitness of each generation is averaged over runs (the curve
of Figure 3a). Its *final value* is the mean of that curve over the last tenth of the
generations (at least one), which smooths the noise of a single generation's best.
Reported per condition:
    g90_own     first generation where the mean curve reaches 90% of its own final value
    g_common    first generation where it reaches a common absolute level: 90% of the
                lowest of the three final values (so every condition can reach it)
    final       the final value
    elite       the mean fitness of the final elites re-evaluated on fresh seeds
    final_upper, elite_upper   final and elite against the upper bound of any policy
                (the tables' fitness_upper; docs/model.md, "Two performance scales"),
                where the tables hold it; their CIs are drawn after all the others
Each with a 95% percentile bootstrap CI over runs (runs resampled with replacement, the
curve and the statistic recomputed; a seeded Generator, so the CI is reproducible).
Pairwise two-sided Mann-Whitney U tests compare the conditions on per-run values (the
generation at which each run's own best curve reaches 90% of that run's final value,
and each run's re-evaluated elite).

A generation's best is the best of `population` noisy evaluations, so it sits above what
that genome really scores (the winner's curse: at the paper scale the reinforcers' last
bests were 0.747, the same elites re-evaluated 0.641). The verdict therefore reads the
population's median fitness of each generation (the curve of medians, averaged over
runs), which no single lucky evaluation lifts, and judges the level on the re-evaluated
elites, which are measured on fresh seeds:
    g90_median, g_common_median   as g90_own and g_common, on the median curve (its
                common level: 90% of the lowest final value of the three median curves)
    comparable  the reinforcers' re-evaluated elite is at least 90% of each other
                condition's: "a performance comparable to" theirs (the paper's words)
The best-curve numbers above stay in the details, as the read-out of Figure 3a.

Where the best_curve table is given (the best curve without the winner's curse: each
generation's best genome lived again on fresh seeds, jobs.reevaluate), its curve is the
mean of each re-evaluated generation's lives, averaged over runs, and the details and the
row give beside the rest (a view: the verdict below does not read it):
    g90_reeval, g_common_reeval   as g90_own and g_common, on that curve, in generations
                (those re-evaluated: every best_curve.every-th and the last); its common
                level is 90% of the lowest final value of the three re-evaluated curves
    final_reeval  its final value (the mean of the last tenth of its points)
    comparable_reeval  the reinforcers' final_reeval is at least 90% of each other's
Their CIs are drawn after every other, so the numbers above stay as they were.

Verdict (the rule of issue 34, written before the runs under it were read; docs/model.md,
"Claims and how each verdict is decided"): the paper orders the conditions reinforcers <
experts < experts_selector in generations to high fitness, at comparable levels.
    yes     g90_median and g_common_median are both in that order, both adjacent pairs
            differ with p < 0.05 (Mann-Whitney U on each run's own median-curve g90), and
            the levels are comparable
    partly  at least one of g90_median and g_common_median is in that order, but not
            all of the above holds
    no      neither is in that order
(Until 2026-12-25 the verdict read the same rule on the best curve, with no level.)
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from tdcbim.analysis import composition
from tdcbim.analysis.claims.common import SHORT, command, estimate_metric
from tdcbim.analysis.stats import ORDER, Estimate, best_curves, bootstrap_ci, final_value, first_reaching, mann_whitney

NEEDS = ("evolution", "elites")
PAPER = {"reinforcers": 5, "experts": 40, "experts_selector": 80}  # generations to high fitness, Figure 3a
PAPER_GENERATIONS, PAPER_RUNS = 100, 10  # the paper's evolution: generations per run, runs per condition
ALPHA = 0.05  # adjacent conditions must differ with p below this


def paper_text() -> str:
    """The table's paper column."""
    values = ", ".join(f"{SHORT[c]} ~{g}" for c, g in PAPER.items())
    return f"{values} generations (of {PAPER_GENERATIONS})"


def compute(tables: Mapping[str, pd.DataFrame], seed: int = 0) -> dict:
    """Every number of C1 (see the module docstring), from the evolution and elites tables."""
    evo, elites = tables["evolution"], tables["elites"]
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
    if "fitness_upper" in evo and "fitness_upper" in elites:
        for c in conds:  # after every other draw, so the numbers on the oracle's scale stay as they were
            runs = best_curves(evo, c, "fitness_upper")
            el = elites[elites.condition == c].groupby("run").fitness_upper.mean().to_numpy()
            per[c]["final_upper"] = Estimate(_final(runs), *bootstrap_ci(runs, _final, rng), len(runs))
            per[c]["elite_upper"] = Estimate(float(el.mean()), *bootstrap_ci(el, np.mean, rng), len(el))
    # the median curve: after every draw above, so those numbers stay as they were
    medians = {c: best_curves(evo, c, how="median") for c in conds}
    common_median = 0.9 * min(final_value(m.mean(axis=0)) for m in medians.values())
    for c in conds:
        runs = medians[c]
        g90 = lambda r: first_reaching(r.mean(axis=0), 0.9 * final_value(r.mean(axis=0)))  # noqa: E731
        gcom = lambda r: first_reaching(r.mean(axis=0), common_median)  # noqa: E731
        per[c]["g90_median"] = Estimate(g90(runs), *bootstrap_ci(runs, g90, rng), len(runs))
        per[c]["g_common_median"] = Estimate(gcom(runs), *bootstrap_ci(runs, gcom, rng), len(runs))
        per[c]["final_median"] = Estimate(_final(runs), *bootstrap_ci(runs, _final, rng), len(runs))
        per[c]["run_g90_median"] = [first_reaching(r, 0.9 * final_value(r)) for r in runs]
    for i, a in enumerate(conds):
        for b in conds[i + 1 :]:
            tests[(a, b)]["g90_median"] = mann_whitney(per[a]["run_g90_median"], per[b]["run_g90_median"])
    comp = composition.estimates(tables["composition"], seed) if "composition" in tables else {}  # a view only
    out = {
        "conditions": conds,
        "common_level": common,
        "common_median": common_median,
        "per": per,
        "tests": tests,
        "composition": comp,
    }
    if "best_curve" in tables:  # after every draw above, so those numbers stay as they were
        out["reeval"] = _reevaluated(tables["best_curve"], conds, rng)
    return out


def _reevaluated(table: pd.DataFrame, conds: list[str], rng: np.random.Generator) -> dict:
    """The re-evaluated best curve's numbers (module docstring) of the conditions the
    best_curve table holds: common (its common level), per (condition -> g90_reeval,
    g_common_reeval, final_reeval), generations (condition -> the re-evaluated ones)."""
    held = [c for c in conds if c in set(table.condition)]
    curves = {c: best_curves(table, c, how="mean") for c in held}  # (runs, generations): each one's mean life
    gens = {c: np.sort(table[table.condition == c].generation.unique()) for c in held}
    common = 0.9 * min(_final(curves[c]) for c in held) if held else float("nan")
    per = {}
    for c in held:
        runs, at = curves[c], gens[c]
        g90 = lambda r, at=at: _generation(at, r.mean(axis=0), 0.9 * _final(r))  # noqa: E731
        gcom = lambda r, at=at: _generation(at, r.mean(axis=0), common)  # noqa: E731
        per[c] = {
            "g90_reeval": Estimate(g90(runs), *bootstrap_ci(runs, g90, rng), len(runs)),
            "g_common_reeval": Estimate(gcom(runs), *bootstrap_ci(runs, gcom, rng), len(runs)),
            "final_reeval": Estimate(_final(runs), *bootstrap_ci(runs, _final, rng), len(runs)),
        }
    return {"conditions": held, "common": common, "per": per, "generations": {c: len(gens[c]) for c in held}}


def _generation(generations: np.ndarray, curve: np.ndarray, level: float) -> float:
    """The first of `generations` (the curve's, in order) where `curve` reaches `level`; NaN if none."""
    i = first_reaching(curve, level)
    return float(generations[int(i)]) if np.isfinite(i) else float("nan")


def _final(runs: np.ndarray) -> float:
    return final_value(runs.mean(axis=0))


def _in_order(values: list[float]) -> bool:
    return all(np.isfinite(values)) and all(a < b for a, b in zip(values, values[1:]))


COMPARABLE = 0.9  # the reinforcers' re-evaluated elite, at least this share of each other's


def comparable(result: dict) -> bool:
    """Whether the reinforcers' re-evaluated elite is at least COMPARABLE x each other's."""
    per = result["per"]
    if "reinforcers" not in per:
        return False
    r = per["reinforcers"]["elite"].value
    return all(r >= COMPARABLE * per[c]["elite"].value for c in result["conditions"] if c != "reinforcers")


def comparable_reeval(result: dict) -> bool:
    """Whether the reinforcers' final re-evaluated level is at least COMPARABLE x each other's."""
    reeval = result["reeval"]
    if "reinforcers" not in reeval["per"]:
        return False
    r = reeval["per"]["reinforcers"]["final_reeval"].value
    return all(r >= COMPARABLE * p["final_reeval"].value for c, p in reeval["per"].items() if c != "reinforcers")


def reeval_order(result: dict) -> str:
    """Whether the re-evaluated curve's generations are in the paper's order, in words."""
    reeval = result["reeval"]
    if tuple(reeval["conditions"]) != ORDER:
        return "not all three conditions re-evaluated"
    per = reeval["per"]
    own = _in_order([per[c]["g90_reeval"].value for c in ORDER])
    com = _in_order([per[c]["g_common_reeval"].value for c in ORDER])
    if own and com:
        return "in the paper's order on both"
    if own or com:
        return f"in the paper's order on {'g90' if own else 'the common level'} only"
    return "in the paper's order on neither"


def verdict(result: dict) -> str:
    """yes / partly / no by the rule in the module docstring (the median curve)."""
    conds, per, tests = result["conditions"], result["per"], result["tests"]
    if tuple(conds) != ORDER:
        return "no (not all three conditions were run)"
    own = _in_order([per[c]["g90_median"].value for c in conds])
    com = _in_order([per[c]["g_common_median"].value for c in conds])
    significant = all(tests[(a, b)]["g90_median"] < ALPHA for a, b in zip(conds, conds[1:]))
    if own and com and significant and comparable(result):
        return "yes"
    if own or com:
        return "partly"
    return "no"


def rows(result: dict) -> list[dict]:
    per = result["per"]
    conds = result["conditions"]
    own = "; ".join(f"{SHORT[c]} {per[c]['g90_median'].text(0)}" for c in conds)
    com = "; ".join(f"{SHORT[c]} {per[c]['g_common_median'].text(0)}" for c in conds)
    elite = "; ".join(f"{SHORT[c]} {per[c]['elite'].text(2)}" for c in conds)
    n = ", ".join(f"{SHORT[c]} {per[c]['g90_own'].n}" for c in conds)
    level = "comparable" if comparable(result) else "not comparable"
    ours = (
        f"population median, generation of 90% of own final: {own}; of a common level "
        f"({result['common_median']:.2f}): {com}. Re-evaluated elites ({level}): {elite}"
    )
    if "reeval" in result:
        reeval, held = result["reeval"], result["reeval"]["conditions"]
        rev = "; ".join(f"{SHORT[c]} {reeval['per'][c]['g90_reeval'].text(0)}" for c in held)
        fin = "; ".join(f"{SHORT[c]} {reeval['per'][c]['final_reeval'].text(2)}" for c in held)
        again = "comparable" if comparable_reeval(result) else "not comparable"
        ours += (
            f". Best genomes re-evaluated: generation of 90% of own final: {rev} ({reeval_order(result)}); "
            f"final ({again}): {fin}"
        )
    return [
        {
            "id": "C1",
            "claim": "evolved reinforcers reach high fitness in fewer generations than evolved experts, "
            "which need fewer than experts + selector",
            "paper": paper_text(),
            "ours": ours,
            "N": n,
            "reproduced": verdict(result),
            "command": command("tdcbim evolve (one job per condition and run)", "tdcbim aggregate", "tdcbim summarize"),
        }
    ]


def metrics(result: dict) -> list[dict]:
    """C1's headline numbers (the metrics file), as its row and details read them: per
    condition g90_<condition> (generation of 90% of its own final value), gcommon_<condition>
    (generation of the common level), final_<condition> and elite_<condition> (the
    re-evaluated elites), each with its CI and N; then final_upper_<condition> and
    elite_upper_<condition>, the same two against the upper bound of any policy; then, where
    the composition table is in, gain_<condition> (the composition gain: hierarchy over its
    best single expert, a view that the verdict does not read), then map_gain_<condition>
    (the best colour map over the best single expert: a reference for the gain, not a
    ceiling, since a learned selector can beat a fixed map; a view too)."""
    per, v = result["per"], verdict(result)
    out = []
    for name, key in (("g90", "g90_own"), ("gcommon", "g_common"), ("final", "final"), ("elite", "elite")):
        out += [estimate_metric("C1", f"{name}_{c}", per[c][key], v) for c in result["conditions"]]
    for key in ("final_upper", "elite_upper"):
        out += [estimate_metric("C1", f"{key}_{c}", per[c][key], v) for c in result["conditions"] if key in per[c]]
    for name, key in (
        ("g90_median", "g90_median"),
        ("gcommon_median", "g_common_median"),
        ("final_median", "final_median"),
    ):
        out += [estimate_metric("C1", f"{name}_{c}", per[c][key], v) for c in result["conditions"]]
    reeval = result.get("reeval", {"conditions": [], "per": {}})
    for name, key in (
        ("g90_reeval", "g90_reeval"),
        ("gcommon_reeval", "g_common_reeval"),
        ("final_reeval", "final_reeval"),
    ):
        out += [estimate_metric("C1", f"{name}_{c}", reeval["per"][c][key], v) for c in reeval["conditions"]]
    comp = result.get("composition", {})
    out += [estimate_metric("C1", f"gain_{c}", comp[c]["gain"], v) for c in result["conditions"] if c in comp]
    out += [
        estimate_metric("C1", f"map_gain_{c}", comp[c]["map_gain"], v)
        for c in result["conditions"]
        if "map_gain" in comp.get(c, {})
    ]
    return out


def details(result: dict) -> str:
    per, conds = result["per"], result["conditions"]
    lines = [
        "### C1: evolution speed",
        "",
        "The verdict reads the population's median fitness of each generation (mean over runs), "
        f"and its common level {result['common_median']:.3f} (90% of the lowest final median):",
        "",
        "| condition | final median | g90 (own) | g to common level | re-evaluated elite |",
        "|---|---|---|---|---|",
    ]
    for c in conds:
        p = per[c]
        lines.append(
            f"| {c} | {p['final_median'].text(3)} | {p['g90_median'].text(0)} | "
            f"{p['g_common_median'].text(0)} | {p['elite'].text(3)} |"
        )
    lines += [
        "",
        f"Levels {'' if comparable(result) else 'not '}comparable: the reinforcers' re-evaluated elite is "
        + (
            f"at least {COMPARABLE:.0%} of each other condition's."
            if comparable(result)
            else f"below {COMPARABLE:.0%} of another condition's."
        ),
        "",
        "The best fitness of each generation (Figure 3a; a best of noisy evaluations, above what the genome "
        f"scores again). Common absolute level: {result['common_level']:.3f} (90% of the lowest final value).",
        "",
        "| condition | generations | final value | g90 (own) | g to common level | re-evaluated elite |",
        "|---|---|---|---|---|---|",
    ]
    for c in conds:
        p = per[c]
        lines.append(
            f"| {c} | {p['generations']} | {p['final'].text(3)} | {p['g90_own'].text(0)} | "
            f"{p['g_common'].text(0)} | {p['elite'].text(3)} |"
        )
    lines += [
        "",
        "Pairwise two-sided Mann-Whitney U p-values (per-run values):",
        "",
        "| pair | g90 of each run's own median curve | g90 of each run's own best curve | re-evaluated elite |",
        "|---|---|---|---|",
    ]
    for (a, b), t in result["tests"].items():
        lines.append(f"| {a} vs {b} | {_p(t['g90_median'])} | {_p(t['g90'])} | {_p(t['elite'])} |")
    if all("elite_upper" in per[c] for c in conds):
        lines += [
            "",
            "Against the upper bound of any policy (the straight line at top speed; the oracle bounds only "
            "ideal followers):",
            "",
            "| condition | final value | re-evaluated elite |",
            "|---|---|---|",
        ]
        lines += [f"| {c} | {per[c]['final_upper'].text(3)} | {per[c]['elite_upper'].text(3)} |" for c in conds]
    if "reeval" in result:
        lines += _reeval_details(result)
    lines += [
        "",
        "Generations are counted from 0. The paper's numbers are read off its Figure 3a "
        f"({PAPER_GENERATIONS} generations, {PAPER_RUNS} runs); at a smaller scale only the order and the ratios "
        "compare.",
    ]
    lines += composition.details(result.get("composition", {}), conds)
    return "\n".join(lines)


def _reeval_details(result: dict) -> list[str]:
    reeval = result["reeval"]
    lines = [
        "",
        "Each generation's best genome lived again on fresh seeds (the best_curve table: no winner's curse; "
        f"a view, the verdict does not read it). Common level: {reeval['common']:.3f} (90% of the lowest final "
        f"value); the generations, {reeval_order(result)}:",
        "",
        "| condition | generations re-evaluated | final value | g90 (own) | g to common level |",
        "|---|---|---|---|---|",
    ]
    for c in reeval["conditions"]:
        p = reeval["per"][c]
        lines.append(
            f"| {c} | {reeval['generations'][c]} | {p['final_reeval'].text(3)} | {p['g90_reeval'].text(0)} | "
            f"{p['g_common_reeval'].text(0)} |"
        )
    ok = comparable_reeval(result)
    lines += [
        "",
        f"Re-evaluated levels {'' if ok else 'not '}comparable: the reinforcers' final re-evaluated value is "
        + (f"at least {COMPARABLE:.0%} of each other condition's." if ok else f"below {COMPARABLE:.0%} of another's."),
    ]
    return lines


def _p(p: float) -> str:
    return "n/a" if not np.isfinite(p) else f"{p:.3g}"

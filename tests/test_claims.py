"""Claims C1-C5 (analysis/claims/): each claim's numbers, verdict and row on made-up
tables whose answer is known by construction."""

import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from helpers import learning_table as _learning
from tdcbim.analysis.claims import METRIC_COLUMNS, c1, c2, c3_c4, c5, markdown, write
from tdcbim.analysis.claims.common import SHORT
from tdcbim.analysis.stats import Estimate
from tdcbim.config import Config
from tdcbim.data.tables import read_csv


# ---------------------------------------------------------------- C1: evolution speed
def _tables(rise: dict, runs=6, generations=40, pop=3, seed=0):
    """Best fitness climbs linearly from 0.1 to a plateau of 0.8 at generation rise[c]."""
    rng = np.random.default_rng(seed)
    rows, elites = [], []
    for c, g_top in rise.items():
        for r in range(runs):
            top = g_top + rng.integers(-1, 2)
            for g in range(generations):
                best = 0.1 + 0.7 * min(1.0, g / top) + rng.normal(0, 0.005)
                for i in range(pop):
                    rows.append([c, r, g, i, best - 0.05 * i])
            elites += [[c, r, k, 0.7 + 0.01 * r] for k in range(2)]
    evo = pd.DataFrame(rows, columns=["condition", "run", "generation", "individual", "fitness"])
    return {"evolution": evo, "elites": pd.DataFrame(elites, columns=["condition", "run", "rep", "fitness"])}


def test_c1_paper_order_gives_yes_and_the_numbers_sit_where_they_were_built():
    """C1 finds the built-in generations to 90%, a significant difference, and says yes."""
    res = c1.compute(_tables({"reinforcers": 4, "experts": 15, "experts_selector": 30}))
    per = res["per"]
    # 90% of the plateau, 0.72, is reached where 0.1 + 0.7 g / top = 0.72: g = 0.886 top
    for c, top in (("reinforcers", 4), ("experts", 15), ("experts_selector", 30)):
        est = per[c]["g90_own"]
        assert est.value == pytest.approx((0.72 - 0.1) / 0.7 * top, abs=2)
        assert est.lo <= est.value <= est.hi and est.n == 6
        assert per[c]["final"].value == pytest.approx(0.8, abs=0.01)
    assert res["tests"][("reinforcers", "experts")]["g90"] < 0.05
    assert c1.verdict(res) == "yes"


def test_c1_reversed_order_gives_no_and_equal_speeds_are_not_a_yes():
    """C1 says no to the reversed order and never yes to equal speeds."""
    assert c1.verdict(c1.compute(_tables({"reinforcers": 30, "experts": 15, "experts_selector": 4}))) == "no"
    assert c1.verdict(c1.compute(_tables({"reinforcers": 10, "experts": 10, "experts_selector": 10}))) in (
        "no",
        "partly",
    )


def test_c1_bootstrap_is_seeded_and_a_missing_condition_is_a_no():
    """C1's CIs repeat under one seed, and without all three conditions the verdict is no."""
    tables = _tables({"reinforcers": 4, "experts": 15, "experts_selector": 30})
    a = c1.compute(tables, seed=3)["per"]["experts"]["g90_own"]
    b = c1.compute(tables, seed=3)["per"]["experts"]["g90_own"]
    assert (a.lo, a.hi) == (b.lo, b.hi)
    evo = tables["evolution"]
    sub = dict(tables, evolution=evo[evo.condition != "experts_selector"])
    assert c1.verdict(c1.compute(sub)).startswith("no")


def test_c1_row_has_paper_and_ours_side_by_side():
    """C1's row in the Markdown table shows the paper's generations beside ours with CI and N."""
    res = c1.compute(_tables({"reinforcers": 4, "experts": 15, "experts_selector": 30}))
    rows = c1.rows(res)
    text = markdown(rows, [c1.details(res)], Config())
    assert "| C1 |" in text and "R ~5, E ~40, E+S ~80" in text and "| yes |" in text
    assert "95% CI" in rows[0]["ours"] and "N=6" in rows[0]["ours"]


# ---------------------------------------------------------------- C2: adult learning speed
def test_c2_finds_a_built_in_fourfold_speed_up():
    """C2 measures a built-in fourfold speed-up and says yes; no speed-up is a no."""
    result = c2.compute({"learning": _learning({"reinforcers": 2, "experts": 2, "flat": 8, "flat_tuned": 8})})
    r = result["ratios"][("reinforcers", "flat", 0.9)]
    assert r.value == pytest.approx(8 * 0.9 / (2 * 0.9), rel=0.35) and r.lo > 1
    assert c2.verdict(result) == "yes"
    same = c2.compute({"learning": _learning({"reinforcers": 8, "experts": 8, "flat": 8, "flat_tuned": 8})})
    assert c2.verdict(same) == "no"


@pytest.mark.slow
def test_c2_numbers_do_not_depend_on_the_process_hash_seed(tmp_path):
    """The bootstrap draws in a fixed order: two processes with different PYTHONHASHSEED
    give the same CIs (set iteration order must not leak into the numbers)."""
    import os

    table = tmp_path / "learning.csv"
    _learning({"reinforcers": 2, "experts": 3, "flat": 8, "flat_tuned": 6}).to_csv(table, index=False)
    code = (
        "import sys; from tdcbim.analysis.claims import c2; from tdcbim.data.tables import read_csv\n"
        "r = c2.compute({'learning': read_csv(sys.argv[1])})\n"
        "print(sorted((k, v.text(6)) for k, v in r['finals'].items()),\n"
        "      sorted((k, v.text(6)) for k, v in r['ratios'].items()))"
    )
    procs = [  # the four at once
        subprocess.Popen(
            [sys.executable, "-c", code, str(table)],
            stdout=subprocess.PIPE,
            text=True,
            env=dict(os.environ, PYTHONHASHSEED=str(h)),
        )
        for h in (1, 2, 3, 4)
    ]
    outs = {proc.communicate()[0] for proc in procs}
    assert [proc.returncode for proc in procs] == [0] * 4
    assert len(outs) == 1


# ---------------------------------------------------------------- C3, C4: childhood
def _childhood(end_map: bool, units=4, windows=20):
    """Picks by colour in view; at the end each colour goes to its own expert if end_map."""
    rows = []
    for u in range(units):
        for w in range(windows):
            for colour in range(4):
                for e in range(3):
                    mapped = end_map and w >= windows - 2 and colour > 0
                    n = (30 if e == colour - 1 else 0) if mapped else 10
                    rows.append(["reinforcers", u, 0, w, colour, e, float(n if colour else (5 if w > 10 else 20))])
    return pd.DataFrame(rows, columns=["condition", "run", "test", "window", "colour", "expert", "picks"])


def test_c3_reports_the_traced_and_the_best_run_beside_the_share_of_all_childhoods():
    """Runs 0 and 1 (two childhoods each): run 1's both split the colours, run 0's do not.
    All childhoods: 50%; the traced run 1 (Figure 4's): 100%; the verdict reads the 50%."""
    split, mixed = _childhood(True, units=2), _childhood(False, units=2)
    child = pd.concat([mixed.assign(run=0, test=mixed.run), split.assign(run=1, test=split.run)])
    traces = pd.DataFrame(
        {
            "condition": "reinforcers",
            "segment": ["childhood_start", "childhood_end"],
            "run": 1,
            "x": [0.5, 0.5],
            "y": [0.5, 0.5],
        }
    )
    result = c3_c4.compute({"childhood": child, "traces": traces})
    assert result["distinct"] == 0.5 and result["distinct_by_run"] == {0: (0.0, 2), 1: (1.0, 2)}
    row = c3_c4.rows(result)[0]
    assert "in 50% of childhoods; traced run (1, Figure 4) 100%; best run (1) 100%" in row["ours"]
    got = {m["metric"]: (m["value"], m["n"]) for m in c3_c4.metrics(result) if m["claim"] == "C3"}
    assert got["distinct"] == (0.5, 4) and got["distinct_run1"] == (1.0, 2)


def _periods(start: float, end: float) -> dict:
    """The traced path's periodicity at the start and at the end of childhood (lags unused)."""
    return {"periods": {"childhood_start": (start, 0), "childhood_end": (end, 0)}}


def test_c3_c4_verdicts_on_a_built_in_colour_to_expert_map():
    """A built-in colour-to-expert map and rising track time give C3 yes and C4 yes / partly
    by the path's periodicity; no map gives C3 no."""
    mapped = c3_c4.childhood_statistics(_childhood(True))
    assert mapped["nmi_end"].value == pytest.approx(1.0) and mapped["distinct"] == 1.0
    assert c3_c4.verdict_c3(mapped) == "yes"
    assert mapped["track_gain"].value > 0 and c3_c4.verdict_c4({**mapped, **_periods(0.1, 0.9)}) == "yes"
    assert c3_c4.verdict_c4({**mapped, **_periods(0.9, 0.1)}) == "partly"
    assert c3_c4.verdict_c3(c3_c4.childhood_statistics(_childhood(False))) == "no"


def test_childhood_values_by_hand():
    """The docstring's worked example (10 windows, so start = window 0, end = window 9),
    then three experts each taking one colour at the end."""
    picks = np.zeros((10, 4, 2))
    picks[0] = [[2, 0], [1, 1], [1, 1], [1, 1]]  # black, red, green, blue x experts 0, 1
    picks[9] = [[0, 0], [2, 0], [0, 2], [2, 0]]
    v = c3_c4.childhood_values(picks)
    h = -(2 / 3 * np.log(2 / 3) + 1 / 3 * np.log(1 / 3))  # H(expert) at the end = I(colour; expert)
    assert v["nmi_start"] == 0.0
    assert v["nmi_end"] == pytest.approx(h / ((np.log(3) + h) / 2)) and v["nmi_end"] == pytest.approx(0.7337, abs=1e-4)
    assert v["experts_end"] == [0, 1, 0] and v["distinct_end"] is False
    assert (v["track_start"], v["track_end"]) == (0.75, 1.0)
    picks = np.ones((3, 4, 3))  # 3 windows: start window 0, end window 2
    picks[2, 1:] = 4 * np.eye(3)  # red -> 0, green -> 1, blue -> 2; black 1 each (3 of 15)
    v = c3_c4.childhood_values(picks)
    assert v["nmi_start"] == 0.0 and v["nmi_end"] == pytest.approx(1.0)
    assert v["experts_end"] == [0, 1, 2] and v["distinct_end"] is True
    assert v["track_start"] == pytest.approx(1 - 3 / 12) and v["track_end"] == pytest.approx(1 - 3 / 15)


# ---------------------------------------------------------------- C5: adult sub-tasks
def _along(n):
    """A trace's pose and reward columns for n steps straight ahead at 0.01 m a step, no reward."""
    return {"x": 0.1 + 0.01 * np.arange(n), "y": np.full(n, 0.5), "reward": np.zeros(n)}


def test_c5_leaves_out_the_steps_where_a_trial_restarts():
    """60 traced steps, 0.01 m apart: trial 1 is rows 0-28; row 29, the step that reaches
    the target, shows the start pose again (reward 1) and trial 2 goes on from there. In
    each trial the view is 1 for 15 steps, then 2, and the expert is view - 1. So the view
    changes at transitions 14 and 43 (junctions) and 28 (the restart: 2 -> 1), each with a
    switch. Then expert 1 at row 5 adds two switches far from any change (transitions 4, 5).
    Left out, the restart is no colour change: near = transitions 12-16 and 41-45 (10),
    2 switches; far 48, 2 switches: ratio (2/10) / (2/48) = 4.8. Counted, it would add 26-30
    to near with its switch: (3/15) / (2/44) = 4.4. A timed-out trial (the same jump, no
    reward) is a restart too."""
    k = np.r_[np.arange(29), np.arange(31)]  # each row's step within its trial
    view = np.where(k < 15, 1, 2)
    reward = np.zeros(60)
    reward[29] = 1.0
    tr = pd.DataFrame({"segment": "task_1", "t": np.arange(60), "view": view, "expert": view - 1})
    tr = tr.assign(x=0.1 + 0.01 * k, y=0.5, reward=reward)
    assert list(np.flatnonzero(c5.restarts(tr))) == [28]
    assert list(np.flatnonzero(c5.restarts(tr.assign(reward=0.0)))) == [28]
    assert c5.junction_switching(tr)["task_1"] == float("inf")
    tr.loc[5, "expert"] = 1
    assert c5.junction_switching(tr)["task_1"] == pytest.approx(4.8)


def test_c5_junction_switching_by_hand_and_verdicts():
    """Switches exactly at colour changes give an infinite ratio, random ones about 1; all
    sub-tasks solved with switches at junctions is a yes, nothing solved nor switched a no."""
    view = np.repeat([1, 2, 3, 1, 2, 3], 50)
    expert = view - 1  # switches exactly where the colour changes
    tr = pd.DataFrame({"segment": "task_1", "t": np.arange(300), "view": view, "expert": expert, **_along(300)})
    assert c5.junction_switching(tr)["task_1"] == float("inf")
    rng = np.random.default_rng(0)
    tr["expert"] = rng.integers(0, 3, 300)  # switches everywhere
    assert c5.junction_switching(tr)["task_1"] == pytest.approx(1.0, abs=0.5)
    rates = np.ones((3, 6))
    assert c5.verdict({"rates": rates, "switching": {f"task_{k}": float("inf") for k in range(1, 7)}}) == "yes"
    assert c5.verdict({"rates": rates * 0, "switching": {}}) == "no"


def test_c5_preferred_expert_switches_only_at_colour_changes_while_the_picks_flicker():
    """40 steps, the colour in view 1 for steps 0-19 and 2 for steps 20-39 (one change,
    between steps 19 and 20). The selector prefers expert 0 (p = 0.6, 0.3, 0.1) on colour
    1 and expert 1 (p = 0.3, 0.6, 0.1) on colour 2, but the sampled picks flicker: expert
    0 / 2 alternating on colour 1, 1 / 2 on colour 2. Step pairs (39 of them) near the
    change (within 2 steps): those ending at steps 18-22 (diff indices 17-21), 5 pairs;
    the other 34 are far.
    Preferred: one switch, at the change: P(near) = 1/5, P(far) = 0, ratio inf.
    Sampled: every one of the 39 pairs switches: 1 / 1 = 1.0 (picks 19 -> 20: 2 -> 1).
    A tie in the probabilities goes to the lowest expert."""
    view = np.repeat([1, 2], 20)
    prob = np.where(view[:, None] == 1, [0.6, 0.3, 0.1], [0.3, 0.6, 0.1])
    expert = np.where(np.arange(40) % 2 == 0, np.where(view == 1, 0, 1), 2)
    tr = pd.DataFrame({"segment": "task_1", "t": np.arange(40), "view": view, "expert": expert, **_along(40)})
    for e in range(3):
        tr[f"prob_{e + 1}"] = prob[:, e]
    assert c5.preferred_experts(tr).tolist() == [0] * 20 + [1] * 20
    assert c5.junction_switching(tr, preferred=True)["task_1"] == float("inf")
    assert c5.junction_switching(tr)["task_1"] == pytest.approx(1.0)
    tr.loc[25:, ["prob_1", "prob_2", "prob_3"]] = 1 / 3  # a tie from step 25: expert 0, a far switch
    assert c5.preferred_experts(tr).tolist() == [0] * 20 + [1] * 5 + [0] * 15
    assert c5.junction_switching(tr, preferred=True)["task_1"] == pytest.approx((1 / 5) / (1 / 34))
    result = {"condition": "reinforcers", "rates": np.ones((2, 6)), "switching": {"task_1": 1.0}}
    result["switching_preferred"] = {"task_1": float("inf")}
    (row,) = c5.rows(result)
    assert row["ours"].endswith(
        "switch ratio at colour changes per traced sub-task 1: 1.0; preferred-expert ratio 1: inf"
    )
    assert "| 1 | 1.000 | 1.00 | inf |" in c5.details(result)
    assert c5.verdict(result) == c5.verdict({**result, "switching_preferred": {}})  # the verdict reads the sampled


# ---------------------------------------------------------------- the table
def test_a_claim_whose_tables_are_missing_is_left_out(tmp_path):
    """Given only the learning table, the summary has C2 alone, in both files."""
    rows = write(
        {"learning": _learning({"reinforcers": 2, "flat": 8})}, Config(), tmp_path / "s.md", tmp_path / "s.csv"
    )
    assert [r["id"] for r in rows] == ["C2"] == list(read_csv(tmp_path / "s.csv").id.unique())
    assert "| C2 |" in (tmp_path / "s.md").read_text() and "| C1 |" not in (tmp_path / "s.md").read_text()


# ---------------------------------------------------------------- the metrics: the rows' numbers as data
def _estimate(m: dict) -> Estimate:
    return Estimate(m["value"], m["lo"], m["hi"], m["n"])


def _by_name(metrics: list[dict]) -> dict:
    assert set(metrics[0]) == set(METRIC_COLUMNS)
    names = [(m["claim"], m["metric"]) for m in metrics]
    assert len(names) == len(set(names))
    return {m["metric"]: m for m in metrics}


def test_c1_metrics_are_the_numbers_of_its_row_and_details():
    """C1's metrics, printed as the row prints them, are the row's and the details' text;
    claim and verdict are the row's."""
    res = c1.compute(_tables({"reinforcers": 4, "experts": 15, "experts_selector": 30}))
    (row,) = c1.rows(res)
    details = c1.details(res)
    ms = _by_name(c1.metrics(res))
    assert {m["claim"] for m in ms.values()} == {row["id"]} and {m["verdict"] for m in ms.values()} == {"yes"}
    assert row["reproduced"] == "yes"
    for c in ("reinforcers", "experts", "experts_selector"):
        short = SHORT[c]
        assert f"{short} {_estimate(ms[f'g90_median_{c}']).text(0)}" in row["ours"]
        assert f"{short} {_estimate(ms[f'gcommon_median_{c}']).text(0)}" in row["ours"]
        assert f"{short} {_estimate(ms[f'elite_{c}']).text(2)}" in row["ours"]
        assert f"{_estimate(ms[f'gcommon_{c}']).text(0)} | {_estimate(ms[f'elite_{c}']).text(3)} |" in details
        assert f"{_estimate(ms[f'gcommon_median_{c}']).text(0)} | {_estimate(ms[f'elite_{c}']).text(3)} |" in details
        assert f"| {_estimate(ms[f'final_{c}']).text(3)} |" in details
        assert f"| {_estimate(ms[f'final_median_{c}']).text(3)} |" in details
        assert ms[f"g90_{c}"]["n"] == 6 and ms[f"g90_{c}"]["lo"] <= ms[f"g90_{c}"]["value"] <= ms[f"g90_{c}"]["hi"]
    kinds = ("g90", "gcommon", "final", "elite", "g90_median", "gcommon_median", "final_median")
    assert set(ms) == {f"{k}_{c}" for k in kinds for c in res["conditions"]}


def test_c1_reads_the_median_and_asks_for_comparable_levels():
    """The best curve in the paper's order is not enough: with the reinforcers' median
    curve as slow as the others' the verdict is not yes; with their re-evaluated elite
    below 90% of the experts', neither (the winner's curse: a best of noisy lives)."""
    tables = _tables({"reinforcers": 4, "experts": 15, "experts_selector": 30})
    assert c1.verdict(c1.compute(tables)) == "yes"
    evo = tables["evolution"]
    slow = evo.copy()
    late = (slow.condition == "reinforcers") & (slow.individual > 0)
    slow.loc[late, "fitness"] = 0.1 + 0.7 * (slow.loc[late, "generation"] / 39)  # the population lags
    res = c1.compute({**tables, "evolution": slow})
    assert res["per"]["reinforcers"]["g90_own"].value < res["per"]["experts"]["g90_own"].value
    assert res["per"]["reinforcers"]["g90_median"].value > res["per"]["experts"]["g90_median"].value
    assert c1.verdict(res) != "yes"
    low = tables["elites"].copy()
    low.loc[low.condition == "reinforcers", "fitness"] = 0.5
    res = c1.compute({**tables, "elites": low})
    assert not c1.comparable(res) and c1.verdict(res) == "partly"


def _best_curve(rise: dict, plateau: dict, runs=6, generations=40, every=4):
    """Each generation's best re-evaluated: its two lives 0.1 + (plateau[c] - 0.1) min(1,
    g / rise[c]), plus and minus 0.01, for generations 0, every, 2 every, ... and the last."""
    rows = []
    for c, top in rise.items():
        for r in range(runs):
            for g in sorted({*range(0, generations, every), generations - 1}):
                mean = 0.1 + (plateau[c] - 0.1) * min(1.0, g / top)
                rows += [[c, r, g, rep, 0, 0, mean + (0.01 if rep else -0.01)] for rep in range(2)]
    return pd.DataFrame(rows, columns=["condition", "run", "generation", "rep", "individual", "seed", "fitness"])


def test_c1_reads_the_re_evaluated_best_curve_beside_and_moves_nothing_else():
    """On the re-evaluated curve (every 4th generation and the last): the reinforcers'
    plateau 0.6, the others' 0.7, so the common level is 0.54 and the levels are not
    comparable. By hand: g90 (own 90%: 0.54, 0.63, 0.63) is reached at generations 4, 16
    (0.1 + 0.6 g / 15 >= 0.63: g >= 13.25) and 28 (g >= 26.5); the common level at 4, 12
    (g >= 11) and 24 (g >= 22). Every number of C1 without the table stays as it was, and
    so does the verdict."""
    rise = {"reinforcers": 4, "experts": 15, "experts_selector": 30}
    tables = _tables(rise)
    plain = c1.compute(tables)
    curve = _best_curve(rise, {"reinforcers": 0.6, "experts": 0.7, "experts_selector": 0.7})
    res = c1.compute({**tables, "best_curve": curve})
    reeval = res["reeval"]
    assert reeval["common"] == pytest.approx(0.54) and reeval["generations"]["experts"] == 11
    for c, g90, gcom, final in (
        ("reinforcers", 4, 4, 0.6),
        ("experts", 16, 12, 0.7),
        ("experts_selector", 28, 24, 0.7),
    ):
        p = reeval["per"][c]
        assert (p["g90_reeval"].value, p["g_common_reeval"].value) == (g90, gcom), c
        assert p["final_reeval"].value == pytest.approx(final) and p["g90_reeval"].n == 6
        assert p["g90_reeval"].lo <= g90 <= p["g90_reeval"].hi
    assert not c1.comparable_reeval(res) and c1.comparable(res)
    assert c1.reeval_order(res) == "in the paper's order on both"
    assert c1.verdict(res) == c1.verdict(plain) == "yes"  # the verdict does not read it
    for c in res["conditions"]:
        for key, est in plain["per"][c].items():
            assert res["per"][c][key] == est, (c, key)
    (row,), (before,) = c1.rows(res), c1.rows(plain)
    assert row["ours"].startswith(before["ours"] + ". Best genomes re-evaluated: generation of 90% of own final: R ")
    assert "(in the paper's order on both); final (not comparable): R 0.60 (" in row["ours"]
    details = c1.details(res)
    assert "| experts | 11 | 0.700 (95% CI 0.700-0.700, N=6) | 16 (95% CI 16-16, N=6) | 12 (" in details
    assert "Re-evaluated levels not comparable" in details and c1.details(plain) in details.replace(
        details[details.index("\n\nEach generation's best genome") : details.index("\n\nGenerations are counted")], ""
    )
    ms, old = c1.metrics(res), c1.metrics(plain)
    added = [m for m in ms if m not in old]
    assert [m for m in ms if m in old] == old
    kinds = ("g90_reeval", "gcommon_reeval", "final_reeval")
    assert {m["metric"] for m in added} == {f"{k}_{c}" for k in kinds for c in res["conditions"]}
    assert next(m for m in added if m["metric"] == "gcommon_reeval_experts_selector")["value"] == 24
    slow = curve.copy()
    late = curve.condition == "experts_selector"
    slow.loc[slow.condition == "reinforcers", "fitness"] = curve.loc[late, "fitness"].to_numpy()
    assert c1.reeval_order(c1.compute({**tables, "best_curve": slow})) == "in the paper's order on neither"


@pytest.mark.parametrize("condition", ["reinforcers", "handmade"])
def test_c3_c4_metrics_are_the_numbers_of_their_rows(condition):
    """C3's and C4's metrics, printed as the rows print them, are the rows' text; each
    metric's claim is its row's id (with " control" for the hand-made learner) and its
    verdict the row's."""
    child = _childhood(True).assign(condition=condition)
    res = {**c3_c4.childhood_statistics(child, seed=1), **_periods(0.1, 0.9), "condition": condition}
    res["periods"] = {"childhood_start": (0.123, 7), "childhood_end": (0.877, 3)}
    r3, r4 = c3_c4.rows(res)
    metrics = c3_c4.metrics(res)
    assert [m["claim"] for m in metrics] == [r3["id"]] * (4 + len(res["distinct_by_run"])) + [r4["id"]] * 5
    m3 = _by_name([m for m in metrics if m["claim"] == r3["id"]])
    m4 = _by_name([m for m in metrics if m["claim"] == r4["id"]])
    assert {m["verdict"] for m in m3.values()} == {r3["reproduced"]} == {"yes"}
    assert {m["verdict"] for m in m4.values()} == {r4["reproduced"]}
    assert f"start {_estimate(m3['nmi_start']).text(2)}, end {_estimate(m3['nmi_end']).text(2)};" in r3["ours"]
    assert f"in {m3['distinct']['value']:.0%} of childhoods" in r3["ours"]
    assert m3["distinct"]["n"] == 4 and np.isnan(m3["distinct"]["lo"]) and np.isnan(m3["distinct"]["hi"])
    assert f"gain (end - start, paired): {_estimate(m3['nmi_gain']).text(3)}" in c3_c4.details(res)
    assert f"start {_estimate(m4['track_start']).text(2)}, end {_estimate(m4['track_end']).text(2)};" in r4["ours"]
    assert f"in view, gain: {_estimate(m4['track_gain']).text(3)}" in c3_c4.details(res)
    p0, p1 = m4["period_start"], m4["period_end"]
    assert f"start {p0['value']:.2f} (lag 7), end {p1['value']:.2f} (lag 3)" in r4["ours"]
    assert p0["n"] == p1["n"] == 1


def test_c2_metrics_are_the_numbers_of_its_details_and_mark_the_lower_bounds():
    """C2's speed-ups at 50% and 90%, printed as the details print them (">= " before a
    lower bound), are the details' text; bound is ">=" exactly where the row says ">=" (the details likewise)."""
    result = c2.compute({"learning": _learning({"reinforcers": 1, "experts": 3, "flat": 8, "flat_tuned": 6}, units=3)})
    ms = _by_name(c2.metrics(result))
    details = c2.details(result)
    for h in c2.HIERARCHICAL:
        for f in c2.FLAT:
            cells = []
            for level in (50, 90):
                m = ms[f"speedup{level}_{h}_{f}"]
                assert m["bound"] == (">=" if (h, f, level / 100) in result["first_window"] else "")
                cells.append((">= " if m["bound"] else "") + _estimate(m).text(2))
            assert f"| {h} | {f} | {cells[0]} | {cells[1]} |" in details
    assert ms["speedup90_reinforcers_flat"]["bound"] == ">="  # there in its first window by construction
    assert {m["verdict"] for m in ms.values()} == {c2.rows(result)[0]["reproduced"]}


def test_c5_metrics_are_the_numbers_of_its_row():
    """C5's success rates and switch ratios, printed as its row prints them, are the row's
    text; tasks_solved is the verdict's count and success_min the lowest rate."""
    rates = np.array([[1.0, 0.5, 0.9, 0.8, 0.1, 0.85], [1.0, 0.7, 0.8, 0.9, 0.3, 0.75]])
    result = {
        "condition": "handmade",
        "rates": rates,
        "switching": {"task_1": 3.0, "task_2": float("inf"), "task_4": 2.5},
        "switching_preferred": {"task_1": 4.0},
    }
    (row,) = c5.rows(result)
    ms = _by_name(c5.metrics(result))
    assert {m["claim"] for m in ms.values()} == {"C5 control"} == {row["id"]}
    assert {m["verdict"] for m in ms.values()} == {row["reproduced"]} == {"partly"}
    success = ", ".join(f"{ms[f'success_{t}']['value']:.2f}" for t in range(1, 7))
    assert f"success rate per sub-task {success};" in row["ours"]
    assert ms["success_min"]["value"] == pytest.approx(0.2) and ms["tasks_solved"]["value"] == 4  # 1, 3, 4, 6
    assert ms["success_1"]["n"] == 2 and ms["switch_1"]["n"] == 1
    assert (
        f"1: {ms['switch_1']['value']:.1f}, 2: {ms['switch_2']['value']:.1f}, 4: {ms['switch_4']['value']:.1f}"
        in (row["ours"])
    )
    assert np.isnan(ms["switch_3"]["value"]) and np.isnan(ms["switch_preferred_2"]["value"])
    assert ms["switch_preferred_1"]["value"] == 4.0


def test_the_metrics_file_holds_the_claims_of_the_summary_and_leaves_the_summary_as_it_was(tmp_path):
    """write() with a metrics path writes the same summary files as without, and one metric
    row at least for each claim of the summary, with the row's verdict."""
    tables = _tables({"reinforcers": 4, "experts": 15, "experts_selector": 30})
    tables["learning"] = _learning({"reinforcers": 2, "experts": 2, "flat": 8, "flat_tuned": 8}, units=3)
    rows = write(tables, Config(), tmp_path / "a.md", tmp_path / "a.csv")
    again = write(tables, Config(), tmp_path / "b.md", tmp_path / "b.csv", metrics_path=tmp_path / "m.csv")
    assert rows == again
    assert (tmp_path / "a.md").read_bytes() == (tmp_path / "b.md").read_bytes()
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()
    metrics = read_csv(tmp_path / "m.csv")
    assert list(metrics.columns) == METRIC_COLUMNS
    assert list(dict.fromkeys(metrics.claim)) == [r["id"] for r in rows] == ["C1", "C2"]
    verdicts = {r["id"]: r["reproduced"] for r in rows}
    assert all(verdicts[c] == v for c, v in zip(metrics.claim, metrics.verdict))
    g90 = metrics.set_index("metric").loc["g90_reinforcers"]
    assert f"R {Estimate(g90.value, g90.lo, g90.hi, int(g90.n)).text(0)}" in rows[0]["ours"]

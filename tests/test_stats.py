"""C1 statistics on made-up tables whose answer is known by construction."""

import numpy as np
import pandas as pd
import pytest

from tdcbim.analysis import stats
from tdcbim.analysis.claims import c1_details, c1_row, markdown
from tdcbim.config import Config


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
    return evo, pd.DataFrame(elites, columns=["condition", "run", "rep", "fitness"])


def test_first_reaching_and_final_value_by_hand():
    curve = np.array([0.1, 0.5, 0.85, 0.9, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.8])
    assert stats.final_value(curve) == 0.8  # last tenth: one generation
    assert stats.first_reaching(curve, 0.72) == 2.0
    assert np.isnan(stats.first_reaching(curve, 2.0))


def test_paper_order_gives_yes_and_the_numbers_sit_where_they_were_built():
    evo, elites = _tables({"reinforcers": 4, "experts": 15, "experts_selector": 30})
    res = stats.c1(evo, elites)
    per = res["per"]
    # 90% of the plateau, 0.72, is reached where 0.1 + 0.7 g / top = 0.72: g = 0.886 top
    for c, top in (("reinforcers", 4), ("experts", 15), ("experts_selector", 30)):
        est = per[c]["g90_own"]
        assert est.value == pytest.approx((0.72 - 0.1) / 0.7 * top, abs=2)
        assert est.lo <= est.value <= est.hi and est.n == 6
        assert per[c]["final"].value == pytest.approx(0.8, abs=0.01)
    assert res["tests"][("reinforcers", "experts")]["g90"] < 0.05
    assert res["verdict"] == "yes"


def test_reversed_order_gives_no_and_equal_speeds_are_not_a_yes():
    evo, elites = _tables({"reinforcers": 30, "experts": 15, "experts_selector": 4})
    assert stats.c1(evo, elites)["verdict"] == "no"
    evo, elites = _tables({"reinforcers": 10, "experts": 10, "experts_selector": 10})
    assert stats.c1(evo, elites)["verdict"] in ("no", "partly")


def test_bootstrap_is_seeded_and_a_missing_condition_is_a_no():
    evo, elites = _tables({"reinforcers": 4, "experts": 15, "experts_selector": 30})
    a = stats.c1(evo, elites, seed=3)["per"]["experts"]["g90_own"]
    b = stats.c1(evo, elites, seed=3)["per"]["experts"]["g90_own"]
    assert (a.lo, a.hi) == (b.lo, b.hi)
    sub = evo[evo.condition != "experts_selector"]
    assert stats.c1(sub, elites)["verdict"].startswith("no")


def test_summary_row_has_paper_and_ours_side_by_side():
    evo, elites = _tables({"reinforcers": 4, "experts": 15, "experts_selector": 30})
    res = stats.c1(evo, elites)
    row = c1_row(res)
    text = markdown([row], [c1_details(res)], Config())
    assert "| C1 |" in text and "R ~5, E ~40, E+S ~80" in text and "| yes |" in text
    assert "95% CI" in row["ours"] and "N=6" in row["ours"]
    assert stats.mann_whitney([1, 2, 3], [1, 2, 3]) == pytest.approx(1.0)
    assert np.isnan(stats.mann_whitney([], [1.0]))

"""The figures beyond the paper's: Figure 3b per sub-task, the childhood's specialisation
and the claims against the paper. Each is a valid PNG, the same bytes when drawn again,
and drawn from the tables alone (test_workflow.py: the tiny run's, its logs gone)."""

import shutil

import numpy as np
import pandas as pd
import pytest

from helpers import ROOT, learning_table, run_cli, valid_png
from tdcbim.analysis import claims_figure, figures, specialisation
from tdcbim.constants import BLUE, GREEN, RED


def test_renumbering_puts_each_colour_s_expert_first_and_keeps_the_counts():
    """Red's most-picked expert at the end becomes 1, green's 2, blue's 3; a childhood's
    picks are only permuted, so every colour's total stays."""
    picks = np.zeros((10, 4, 4))
    picks[:, RED, 2], picks[:, GREEN, 0], picks[:, BLUE, 3] = 5, 4, 3
    picks[:, :, 1] = 1
    out = specialisation.renumbered(picks)
    assert out[-1, RED].argmax() == 0 and out[-1, GREEN].argmax() == 1 and out[-1, BLUE].argmax() == 2
    assert np.array_equal(out.sum(axis=2), picks.sum(axis=2))
    shared = np.zeros((10, 4, 3))
    shared[:, RED, 1] = shared[:, GREEN, 1] = 6  # two colours, one expert: both panels show expert 1
    shared[:, GREEN, 2] = 1
    out = specialisation.renumbered(shared)
    assert out[-1, RED].argmax() == 0 and out[-1, GREEN].argmax() == 0


def test_shares_pool_the_renumbered_childhoods_and_sum_to_one():
    rows = []
    for test, expert in enumerate((0, 2)):  # two childhoods, red on a different expert in each
        for window in range(4):
            for colour in range(4):
                for e in range(3):
                    rows.append(["handmade", 0, test, window, colour, e, 3.0 if e == expert else 0.0])
    table = pd.DataFrame(rows, columns=["condition", "run", "test", "window", "colour", "expert", "picks"])
    share, n = specialisation.shares(table, "handmade")
    assert n == 2 and share.shape == (4, 4, 3)
    assert np.allclose(share.sum(axis=2), 1.0)
    assert np.allclose(share[:, RED, 0], 1.0)  # without renumbering: 0.5 and 0.5


@pytest.mark.slow
def test_each_figure_is_a_png_and_the_same_bytes_drawn_twice(tmp_path):
    """From a learning table made here, the published run's claims table and a childhood
    table made here; PNG and PDF both written."""
    learning = learning_table({"reinforcers": 4, "flat": 15}, units=3, windows=8)
    rows = [
        ["reinforcers", 0, t, w, c, e, float((w + c + e + t) % 4)]
        for t in range(2)
        for w in range(6)
        for c in range(4)
        for e in range(3)
    ]
    childhood = pd.DataFrame(rows, columns=["condition", "run", "test", "window", "colour", "expert", "picks"])
    summary = pd.read_csv(ROOT / "docs/results/default/summary.csv")
    draw = {
        "fig3b_tasks": lambda stem: figures.fig3b_tasks(learning, stem, scale="3 tests"),
        "specialisation": lambda stem: specialisation.figure(childhood, stem, window=500, steps=3000),
        "claims": lambda stem: claims_figure.figure(summary, stem),
    }
    for name, make in draw.items():
        first = make(tmp_path / "a" / name)
        second = make(tmp_path / "b" / name)
        assert [p.suffix for p in first] == [".png", ".pdf"]
        for a, b in zip(first, second):
            assert a.read_bytes() == b.read_bytes(), a.name
        valid_png(first[0])


def test_the_claims_figure_refuses_a_file_that_is_not_a_claims_table(tmp_path):
    bad = tmp_path / "metrics.csv"
    shutil.copyfile(ROOT / "docs/results/default/metrics.csv", bad)
    out = run_cli("figure", "claims", "--summary", bad, "--out", tmp_path / "f")
    assert out.returncode != 0 and "not a claims table" in out.stderr and "Traceback" not in out.stderr
    assert not (tmp_path / "f.png").exists()

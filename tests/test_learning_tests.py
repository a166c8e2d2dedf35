"""Learning tests (Figure 3b) and the statistics of claims C2-C5, on cases whose answer
is known by construction."""

import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
import yaml

from conftest import TINY, kill_after_checkpoint
from tdcbim.analysis import stats
from tdcbim.config import Config
from tdcbim.data.logs import read_messages
from tdcbim.data.tables import learning_table
from tdcbim.experiments import learning_tests as learning
from tdcbim.experiments.jobs import checkpoint_path, evolve, learn
from tdcbim.experiments.seeds import learning_seed
from tdcbim.model.life import World


@pytest.fixture(scope="module")
def cfg():
    return Config.from_dict(TINY)


def test_curve_is_rewards_over_oracle_rewards_per_window(cfg):
    _, curves = learning.run_test(cfg, "flat", None, 0, 0)
    world = World.build(learning.learning_config(cfg, "flat"))
    lt = cfg.learning_test
    assert len(curves) == 6 and all(len(c.performance) == lt.steps // lt.window for c in curves)
    for c in curves:
        assert np.array_equal(c.performance, c.rewards / (world.rates[c.task] * lt.window))


def test_both_flat_learners_share_seeds_but_not_rates(cfg):
    assert learning_seed(cfg, "flat", 1, 0) == learning_seed(cfg, "flat_tuned", 1, 0)
    tuned = learning.learning_config(cfg, "flat_tuned").learning
    assert (tuned.flat_actor_lr, tuned.flat_critic_lr) == (0.5, 0.1)
    assert learning.learning_config(cfg, "flat").learning.flat_actor_lr == 0.02


def test_learn_job_needs_an_evolution_log_exactly_for_evolved_learners(cfg, tmp_path):
    with pytest.raises(ValueError, match="needs --evolution"):
        learn(cfg, "experts", 0, tmp_path / "x.mcap", None, progress=None)
    with pytest.raises(ValueError, match="takes no evolution log"):
        learn(cfg, "flat", 0, tmp_path / "x.mcap", tmp_path / "e.mcap", progress=None)


def test_killed_learning_job_resumes_to_the_same_log(tmp_path):
    raw = dict(TINY, learning_test=dict(TINY["learning_test"], repeats=4))
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(raw))
    cfg = Config.from_dict(raw)
    ev = evolve(cfg, "reinforcers", 0, tmp_path / "ev.mcap", progress=None)
    whole = learn(cfg, "reinforcers", 0, tmp_path / "whole.mcap", ev, progress=None)
    out = tmp_path / "resumed.mcap"
    cmd = [
        sys.executable,
        "-m",
        "tdcbim",
        "learn",
        "--config",
        str(path),
        "--condition",
        "reinforcers",
        "--run",
        "0",
        "--evolution",
        str(ev),
        "--out",
        str(out),
    ]
    kill_after_checkpoint(cmd, checkpoint_path(out), "done", 2)
    assert not out.exists() and checkpoint_path(out).exists()
    done = subprocess.run(cmd, capture_output=True, text=True)
    assert done.returncode == 0 and "resuming after test" in done.stderr, done.stderr
    assert out.read_bytes() == whole.read_bytes()
    table = learning_table([out])
    assert sorted(set(table.test)) == [0, 1, 2, 3] and len(list(read_messages(out, ["/learning/childhood"]))) == 4


def _learning(speed: dict, units=5, windows=20, seed=0):
    """Performance of learner c rises linearly to 1.0 at window speed[c], then stays."""
    rng = np.random.default_rng(seed)
    rows = []
    for c, top in speed.items():
        for u in range(units):
            for task in range(1, 7):
                for w in range(windows):
                    perf = min(1.0, (w + 1) / top) + rng.normal(0, 0.01)
                    rows.append([c, u, 0, task, w, (w + 1) * 100, perf, 1.0, perf])
    return pd.DataFrame(
        rows, columns=["condition", "run", "test", "task", "window", "step_end", "rewards", "trials", "performance"]
    )


def test_c2_finds_a_built_in_fourfold_speed_up():
    result = stats.c2(_learning({"reinforcers": 2, "experts": 2, "flat": 8, "flat_tuned": 8}))
    r = result["ratios"][("reinforcers", "flat", 0.9)]
    assert r.value == pytest.approx(8 * 0.9 / (2 * 0.9), rel=0.35) and r.lo > 1
    assert result["verdict"] == "yes"
    same = stats.c2(_learning({"reinforcers": 8, "experts": 8, "flat": 8, "flat_tuned": 8}))
    assert same["verdict"] == "no"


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


def test_nmi_by_hand_and_c3_c4_verdicts():
    assert stats.nmi(np.eye(3) * 10) == pytest.approx(1.0)
    assert stats.nmi(np.ones((3, 3))) == pytest.approx(0.0)
    mapped = stats.c3_c4(_childhood(True))
    assert mapped["nmi_end"].value == pytest.approx(1.0) and mapped["distinct"] == 1.0
    assert stats.c3_verdict(mapped) == "yes"
    assert mapped["track_gain"].value > 0 and stats.c4_verdict(mapped, 0.1, 0.9) == "yes"
    assert stats.c4_verdict(mapped, 0.9, 0.1) == "partly"
    assert stats.c3_verdict(stats.c3_c4(_childhood(False))) == "no"


def test_periodicity_and_junction_switching_by_hand():
    t = np.arange(1200)
    value, lag = stats.periodicity(np.cos(2 * np.pi * t / 150), np.sin(2 * np.pi * t / 150))
    assert value == pytest.approx(1 - 150 / 1200, abs=0.01) and abs(lag - 150) <= 1  # biased: (n - lag) / n
    view = np.repeat([1, 2, 3, 1, 2, 3], 50)
    expert = view - 1  # switches exactly where the colour changes
    tr = pd.DataFrame({"segment": "task_1", "t": np.arange(300), "view": view, "expert": expert})
    assert stats.junction_switching(tr)["task_1"] == float("inf")
    rng = np.random.default_rng(0)
    tr["expert"] = rng.integers(0, 3, 300)  # switches everywhere
    assert stats.junction_switching(tr)["task_1"] == pytest.approx(1.0, abs=0.5)
    rates = np.ones((3, 6))
    assert stats.c5_verdict(rates, {f"task_{k}": float("inf") for k in range(1, 7)}) == "yes"
    assert stats.c5_verdict(rates * 0, {}) == "no"


def test_c2_numbers_do_not_depend_on_the_process_hash_seed(tmp_path):
    """The bootstrap draws in a fixed order: two processes with different PYTHONHASHSEED
    give the same CIs (set iteration order must not leak into the numbers)."""
    import os

    table = tmp_path / "learning.csv"
    _learning({"reinforcers": 2, "experts": 3, "flat": 8, "flat_tuned": 6}).to_csv(table, index=False)
    code = (
        "import sys; from tdcbim.analysis import stats; from tdcbim.data.tables import read_csv\n"
        "r = stats.c2(read_csv(sys.argv[1]))\n"
        "print(sorted((k, v.text(6)) for k, v in r['finals'].items()),\n"
        "      sorted((k, v.text(6)) for k, v in r['ratios'].items()))"
    )
    outs = {
        subprocess.run(
            [sys.executable, "-c", code, str(table)],
            capture_output=True,
            text=True,
            check=True,
            env=dict(os.environ, PYTHONHASHSEED=str(h)),
        ).stdout
        for h in (1, 2, 3, 4)
    }
    assert len(outs) == 1

"""The flat baseline of another library (src/tdcbim/baselines.py, `tdcbim baseline`): PPO
from stable-baselines3 on tdcbim/HexArena-v1. Its env checker passes; a sub-task's
training is the same twice; the command writes a learning-test log that the audit
passes and the learning table reads as learner ppo; C2 and Figure 3b take it as one more
learner and change nothing else; without the extra the command says what to install.
The tests that train need the `baselines` extra: they skip, saying so, where it is not
installed."""

import importlib.util
import re
import subprocess
import sys
import tempfile
import warnings
from pathlib import Path

import numpy as np
import pytest
import yaml

import tdcbim
from helpers import TINY, copy_workflow, learning_table, run_cli
from tdcbim.analysis.claims import c2
from tdcbim.config import Config
from tdcbim.constants import BASELINES
from tdcbim.data.logs import read_messages
from tdcbim.data.tables import read_csv
from tdcbim.experiments.learning_tests import learner_seed

NO_SB3 = importlib.util.find_spec("stable_baselines3") is None or importlib.util.find_spec("torch") is None
needs_sb3 = pytest.mark.skipif(
    NO_SB3, reason="stable-baselines3 and torch are not installed (the baselines extra: environment-baselines.lock)"
)
# a learning test's budget small enough to train in seconds (PPO still runs one rollout of 2048 steps)
SMALL = TINY | {"learning_test": {"repeats": 1, "steps": 600, "window": 300}, "experiment": {"runs": 1, "seed": 11}}


@needs_sb3
def test_stable_baselines3s_env_checker_passes_without_a_warning():
    import gymnasium as gym
    from stable_baselines3.common.env_checker import check_env

    from tdcbim.env import ENV_ID_V1

    for task in (None, 4):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            check_env(gym.make(ENV_ID_V1, task=task), warn=True)


@needs_sb3
@pytest.mark.slow
def test_a_sub_tasks_training_is_the_same_twice_and_counts_every_window():
    """Two trainings of one sub-task on one seed give the same curve; its windows hold
    600 steps' trials (one trial ends at most every step), and performance is rewards
    over the oracle's rate times the window's steps. They leave no SB3 log folder."""
    from tdcbim import baselines
    from tdcbim.experiments.learning_tests import learning_config
    from tdcbim.model.world import World

    cfg = Config.from_dict(SMALL)
    tcfg = learning_config(cfg, "flat")
    world = World.build(tcfg)
    seed = learner_seed(cfg, "ppo", 0, 0)
    before = set(Path(tempfile.gettempdir()).glob("SB3-*"))
    a, b = (baselines.train(tcfg, world, 2, seed) for _ in range(2))
    assert set(Path(tempfile.gettempdir()).glob("SB3-*")) == before  # no log folder left behind
    assert a.task == 2 and a.rewards.shape == (2,)
    for field in ("rewards", "trials", "performance"):
        assert np.array_equal(getattr(a, field), getattr(b, field))
    assert 1 <= a.trials.sum() <= 600
    assert np.allclose(a.performance, a.rewards / (world.rates[2] * 300))


@needs_sb3
@pytest.mark.slow
def test_the_command_writes_a_log_that_the_audit_and_the_learning_table_take(tmp_path):
    config = tmp_path / "small.yaml"
    config.write_text(yaml.safe_dump(SMALL))
    log = tmp_path / "ppo.mcap"
    out = run_cli("baseline", "--config", config, "--run", "0", "--out", log, "--quiet")
    assert out.returncode == 0, out.stderr
    curves = [m.payload for m in read_messages(log, ["/learning/curve"])]
    assert [c["task"] for c in curves] == [1, 2, 3, 4, 5, 6]
    assert {c["condition"] for c in curves} == {"ppo"}
    assert {c["seed"] for c in curves} == {learner_seed(Config.from_dict(SMALL), "flat", 0, 0)}
    assert run_cli("audit", log, "--config", config).returncode == 0
    table = tmp_path / "learning.csv"
    out = run_cli("aggregate", log, "--config", config, "--out", f"learning={table}")
    assert out.returncode == 0, out.stderr
    learning = read_csv(table)
    assert set(learning.condition) == {"ppo"} and len(learning) == 6 * 2


def test_without_the_extra_the_command_names_it(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "stable_baselines3", None)  # import stable_baselines3 now fails
    monkeypatch.delitem(sys.modules, "tdcbim.baselines", raising=False)
    monkeypatch.delattr(tdcbim, "baselines", raising=False)  # else `from tdcbim import baselines` finds it
    out = run_cli("baseline", "--run", "0", "--out", tmp_path / "ppo.mcap")
    assert out.returncode == 2 and len(out.stderr.splitlines()) == 1
    assert "stable_baselines3 is not installed" in out.stderr and "environment-baselines.lock" in out.stderr
    assert not (tmp_path / "ppo.mcap").exists()


def test_c2_gets_a_row_vs_ppo_and_the_other_numbers_stay_the_same():
    """With a PPO learner in the table, C2's own row and numbers are unchanged, and a row
    "C2 vs PPO" says the hierarchy (2 windows) is about 4x faster than PPO (8 windows)."""
    speeds = {"reinforcers": 2, "experts": 2, "flat": 8, "flat_tuned": 8}
    without = c2.compute({"learning": learning_table(speeds)})
    table = learning_table(speeds | {"ppo": 8})
    result = c2.compute({"learning": table})
    assert c2.rows(result)[0] == c2.rows(without)[0] and c2.details(result) != c2.details(without)
    assert c2.metrics(result)[: len(c2.metrics(without))] == c2.metrics(without)
    row = c2.rows(result)[1]
    assert row["id"] == "C2 vs PPO" and row["reproduced"] == "yes"
    ratio = result["ratios"][("reinforcers", "ppo", 0.9)]
    assert ratio.value == pytest.approx(4, rel=0.35) and ratio.lo > 1 and ratio.n == 5
    names = [m["metric"] for m in c2.metrics(result) if m["claim"] == "C2 vs PPO"]
    assert "speedup90_experts_ppo" in names and "final_ppo" in names
    slow = c2.compute({"learning": learning_table(speeds | {"ppo": 1})})
    assert c2.rows(slow)[1]["reproduced"] == "no"


def test_ppo_has_its_final_on_the_upper_bound_scale_too_and_c2_s_own_numbers_stay():
    """With the table's upper-bound scale (performance_upper), PPO's final on it is in
    C2's details and in the row "C2 vs PPO"'s metrics; C2's own metrics are those without PPO."""
    speeds = {"reinforcers": 2, "experts": 2, "flat": 8, "flat_tuned": 8}

    def table(s):
        t = learning_table(s)
        return t.assign(performance_upper=t.performance * 0.8)

    without, result = c2.compute({"learning": table(speeds)}), c2.compute({"learning": table(speeds | {"ppo": 8})})
    assert c2.metrics(result)[: len(c2.metrics(without))] == c2.metrics(without)
    upper = {m["metric"]: m for m in c2.metrics(result) if m["claim"] == "C2 vs PPO"}["final_upper_ppo"]
    assert upper["value"] == pytest.approx(0.8 * result["finals"]["ppo"].value, rel=0.02)
    assert "| ppo |" in c2.details(result) and "final_upper_ppo" not in [m["metric"] for m in c2.metrics(without)]


def test_figure_3b_draws_ppo_as_one_more_line(tmp_path):
    from tdcbim.analysis import figures

    speeds = {"reinforcers": 2, "flat": 8}
    figures.fig3b(learning_table(speeds), tmp_path / "without")
    figures.fig3b(learning_table(speeds | {"ppo": 4}), tmp_path / "with")
    assert set(BASELINES) <= set(figures.LEARNER_LABELS) and set(BASELINES) <= set(figures.LEARNER_STYLES)
    assert (tmp_path / "with.png").read_bytes() != (tmp_path / "without.png").read_bytes()


@pytest.mark.slow
def test_the_baselines_target_plans_ppo_and_the_default_target_does_not(tmp_path):
    """A dry run at the tiny scale: `baselines` runs one PPO job per run and aggregates
    them; the default target plans none, so its tables are what they were."""
    copy_workflow(tmp_path)

    def plan(*target):
        cmd = [sys.executable, "-m", "snakemake", *target, "-n", "--configfile", "config/tiny.yaml"]
        out = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True)
        assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-2000:]
        return dict(re.findall(r"^(\w+)\s+(\d+)$", out.stdout, re.M)), out.stdout

    counts, text = plan("baselines")
    assert counts["baseline"] == "2" and counts["aggregate_learning"] == "1"
    assert "results/learning/ppo/run1.mcap" in text.split("rule aggregate_learning:", 1)[1].split("output:", 1)[0]
    counts, _ = plan()
    assert "baseline" not in counts and counts["learn"] == "10"


@needs_sb3
def test_a_baseline_killed_after_a_sub_task_resumes_to_the_whole_log(tmp_path, monkeypatch):
    """The job checkpoints after every sub-task (resumable.py) and, started again, goes on
    from there: the log of a run never stopped. PPO is replaced by a curve made from the
    seed and sub-task, so that only the job's own bookkeeping is under test."""
    from tdcbim import baselines
    from tdcbim.experiments import resumable
    from tdcbim.experiments.learning_tests import Curve

    trained = []

    def fake_train(tcfg, world, k, seed):
        trained.append(k)
        x = np.random.default_rng([seed, k]).random(2)
        return Curve(k, x, x.round(), x / world.rates[k])

    monkeypatch.setattr(baselines, "train", fake_train)
    cfg = Config.from_dict(SMALL)
    whole = baselines.baseline(cfg, 0, tmp_path / "whole.mcap", progress=None)
    save = resumable.save_checkpoint

    def save_then_stop(ckpt, state):
        save(ckpt, state)
        if state["done"] == 2:
            raise KeyboardInterrupt

    trained.clear()
    out = tmp_path / "resumed.mcap"
    with monkeypatch.context() as m:
        m.setattr(resumable, "save_checkpoint", save_then_stop)
        with pytest.raises(KeyboardInterrupt):
            baselines.baseline(cfg, 0, out, progress=None)
    assert not out.exists() and resumable.checkpoint_path(out).exists() and trained == [0, 1]
    baselines.baseline(cfg, 0, out, progress=None)
    assert trained == [0, 1, 2, 3, 4, 5]  # sub-tasks 1 and 2 were not trained again
    assert out.read_bytes() == whole.read_bytes() and not resumable.checkpoint_path(out).exists()

"""Learning tests (Figure 3b): curves, seeds, the learn job. Claims C2-C5 on their
tables: test_claims.py."""

import numpy as np
import pytest

from helpers import TINY
from tdcbim.config import Config
from tdcbim.experiments import learning_tests as learning
from tdcbim.experiments.jobs import learn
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
    assert learning.learner_seed(cfg, "flat", 1, 0) == learning.learner_seed(cfg, "flat_tuned", 1, 0)
    tuned = learning.learning_config(cfg, "flat_tuned").learning
    assert (tuned.flat_actor_lr, tuned.flat_critic_lr) == (0.5, 0.1)
    assert learning.learning_config(cfg, "flat").learning.flat_actor_lr == 0.02


def test_learn_job_needs_an_evolution_log_exactly_for_evolved_learners(cfg, tmp_path):
    with pytest.raises(ValueError, match="needs --evolution"):
        learn(cfg, "experts", 0, tmp_path / "x.mcap", None, progress=None)
    with pytest.raises(ValueError, match="takes no evolution log"):
        learn(cfg, "flat", 0, tmp_path / "x.mcap", tmp_path / "e.mcap", progress=None)

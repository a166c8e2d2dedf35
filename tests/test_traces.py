"""Tracing records every step of the chosen segments without changing the life."""

import numpy as np
import pytest

from tdcbim.config import Config
from tdcbim.experiments.traces import SEGMENTS, trace_life
from tdcbim.model.life import live, random_genome


@pytest.fixture(scope="module")
def cfg():
    from helpers import TINY

    return Config.from_dict(TINY)


def test_tracing_does_not_change_the_life(cfg):
    genome = random_genome("reinforcers", cfg, np.random.default_rng(3))
    plain = live("reinforcers", genome, 5, cfg)
    seen = []
    traced = live(
        "reinforcers",
        genome,
        5,
        cfg,
        trace_child=([(0, 200), (2800, 3000)], lambda *a: seen.append(a[0])),
        trace_task=lambda k: ([(400, 600)], lambda *a: None),
    )
    assert seen == list(range(200)) + list(range(2800, 3000))
    assert traced.fitness == pytest.approx(plain.fitness, abs=1e-12)
    assert np.abs(traced.brain.Wa - plain.brain.Wa).max() < 1e-9
    assert np.array_equal(traced.child.picks, plain.child.picks)


def test_segments_hold_the_steps_the_config_names(cfg):
    genome = random_genome("reinforcers", cfg, np.random.default_rng(4))
    tr = trace_life(cfg, genome, 0)
    assert tuple(tr) == SEGMENTS
    n, m = cfg.trace.childhood_steps, cfg.trace.adult_steps
    C, S = cfg.life.childhood_steps, cfg.learning_test.steps
    assert list(tr["childhood_start"]["t"]) == list(range(n))
    assert list(tr["childhood_end"]["t"]) == list(range(C - n, C))
    for k in range(1, 7):
        seg = tr[f"task_{k}"]
        assert list(seg["t"]) == list(range(S - m, S))
        assert seg["prob"].shape == (m, 3) and np.allclose(seg["prob"].sum(axis=1), 1)
        assert np.all(np.isnan(seg["td_expert"]))  # experts do not learn in adulthood
        assert set(np.unique(seg["reward"][np.isfinite(seg["reward"])])) <= {0.0, 1.0}
    start = tr["childhood_start"]
    assert np.isnan(start["td_expert"][0]) and np.all(np.isfinite(start["td_expert"][1:]))
    assert np.all(np.abs(start["reinforcer"]) <= 1) and set(np.unique(start["floor"])) <= {0, 1, 2, 3}
    # childhood TD-CB-IM: the selector's reward is the acting expert's TD error (eq. 3)
    assert np.array_equal(start["reward"][1:], start["td_expert"][1:])

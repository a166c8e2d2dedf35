"""The hand-made reinforcers (the positive control): each rewards its own track colour,
and a childhood with them gives each colour its own expert in most seeds."""

import numpy as np
import pytest

from helpers import TINY
from tdcbim.config import Config
from tdcbim.constants import N_INPUTS
from tdcbim.data.logs import read_messages, read_metadata
from tdcbim.experiments.handmade import handmade_genome
from tdcbim.experiments.jobs import trace
from tdcbim.model import actor_critic as ac
from tdcbim.model.life import World, run_childhood
from tdcbim.model.state import Brain

CENTRAL = [3 * (6 * row + col) for row in (0, 1) for col in (2, 3)]  # the red input of each central cell


def test_each_reinforcer_rewards_its_own_colour_under_the_central_cells():
    """Expert e's colour filling the four central cells: tanh(4 x 0.75 - 1) = tanh(2) = 0.964;
    another colour there: tanh(4 x -0.375 - 1) = tanh(-2.5) = -0.987; black: tanh(-1) = -0.762."""
    G = handmade_genome(3).reshape(3, N_INPUTS)
    for colour in range(3):
        x = np.zeros(N_INPUTS)
        x[-1] = 1.0
        x[[i + colour for i in CENTRAL]] = 1.0
        rewards = [ac.reinforcer_reward(g, x) for g in G]
        assert np.allclose(rewards, [np.tanh(2.0) if e == colour else np.tanh(-2.5) for e in range(3)])
    black = np.zeros(N_INPUTS)
    black[-1] = 1.0
    assert np.allclose([ac.reinforcer_reward(g, black) for g in G], np.tanh(-1.0))


@pytest.mark.parametrize(
    "rule",
    [
        "picked",
        pytest.param(
            "onehot",
            marks=pytest.mark.xfail(
                strict=True,
                reason="under the one-hot rule (the paper's reading) the hand-made reinforcers split the three "
                "colours over three experts in 5 of 10 seeds: the mirror image of the picked rule, which splits "
                "them but loses the preference for the learning expert (test_learning.py)",
            ),
        ),
    ],
)
def test_most_childhoods_give_each_colour_its_own_expert(rule):
    """A 100k-step childhood with the hand-made reinforcers ends with the three track colours
    picked mostly by three different experts in at least 8 of 10 seeds (the picked rule)."""
    cfg = Config.from_dict({"life": {"window": 10_000}, "learning": {"selector_rule": rule}})
    world = World.build(cfg)
    G = handmade_genome(3).reshape(3, N_INPUTS)
    distinct = 0
    for seed in range(10):
        rng = np.random.default_rng(seed)
        brain = Brain.random(3, cfg.learning.init_weight, rng)
        brain.G[:] = G
        rec, _ = run_childhood(world, brain, rng, 100_000)
        end = rec.picks[-1, 1:, :]  # (red, green, blue) x experts, the last window
        distinct += len(set(end.argmax(axis=1))) == 3
    assert distinct >= 8, f"{distinct} of 10"


def test_hand_made_trace_needs_no_evolution_log(tmp_path):
    """`trace --learner handmade` traces run 0 of the hand-made reinforcers and records whose trace it is."""
    out = trace(Config.from_dict(TINY), [], tmp_path / "h.mcap", progress=None, learner="handmade")
    assert read_metadata(out)["run"]["condition"] == "handmade"
    assert {m.payload["condition"] for m in read_messages(out, ["/trace/step"])} == {"handmade"}

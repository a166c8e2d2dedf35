"""The learning works: an expert learns its reinforcer's skill; TD-CB-IM picks the
expert that is learning."""

import numpy as np
import pytest

from tdcbim.config import Config
from tdcbim.model.life import World, run_childhood
from tdcbim.model.state import Brain


def red_ahead():
    """Reinforcer genes: +1 per red channel, bias -0.3 (reward < 0 with no red in view)."""
    g = np.zeros(37)
    g[0:36:3] = 1.0
    g[36] = -0.3
    return g


def red_share(rec, windows):
    picks = rec.picks[windows]
    return picks[:, 1, :].sum() / picks.sum()


@pytest.mark.parametrize("seed", range(3))
def test_expert_learns_to_keep_red_in_view(seed):
    """Within 100k steps, red dominates the view in > 80% of the last 20k steps, against
    < 15% for the same expert with a frozen actor (a random controller)."""
    cfg = Config().replace(life__n_experts=1, life__window=10_000)
    shares = {}
    for lr in (0.02, 0.0):
        world = World.build(cfg.replace(learning__expert_actor_lr=lr))
        rng = np.random.default_rng(seed)
        brain = Brain.random(1, 0.1, rng)
        brain.G[0] = red_ahead()
        rec, _ = run_childhood(world, brain, rng, 100_000)
        shares[lr] = red_share(rec, slice(-2, None))
    assert shares[0.0] < 0.15
    assert shares[0.02] > 0.8


@pytest.mark.parametrize(
    "rule",
    [
        "onehot",
        pytest.param(
            "picked",
            marks=pytest.mark.xfail(
                strict=True,
                reason="under the picked rule expert 0 keeps ~15-35% of the picks and its skill "
                "does not take off (0 of 10 seeds; docs/model.md, Networks and learning)",
            ),
        ),
    ],
)
@pytest.mark.parametrize("seed", range(3))
def test_td_cb_im_prefers_the_expert_that_learns(seed, rule):
    """Expert 0 is rewarded for red ahead, expert 1's reinforcer is constant (0).
    With TD-CB-IM the selector gives expert 0 most picks while it improves: > 65% of
    the picks in the 20k steps after its skill takes off (red dominates > 30% of a 1k
    window), where a random selector gives 50%. Once it has learned, the reward the
    selector gets from it (its TD error) averages ~0: |mean| < 0.01 over 20k steps, from
    40k steps after the take-off, against |mean| > 0.02 in the first 5k steps. (Whether the preference then
    decays is measured by the experiments, not asserted here.) This holds with the
    one-hot selector rule; with the default `picked` rule it fails (marked xfail)."""
    cfg = Config().replace(life__n_experts=2, life__window=1_000, learning__selector_rule=rule)
    world = World.build(cfg)
    rng = np.random.default_rng(seed)
    brain = Brain.random(2, 0.1, rng)
    brain.G[0], brain.G[1] = red_ahead(), 0.0
    rec, _ = run_childhood(world, brain, rng, 150_000)
    red = rec.picks[:, 1, :].sum(axis=1) / rec.picks.sum(axis=(1, 2))
    onset = int(np.argmax(red > 0.3))
    assert red[onset] > 0.3 and onset < 90, "expert 0 never learned its skill"
    picks = rec.picks.sum(axis=1)  # (window, expert)
    improving = slice(onset, onset + 20)
    assert picks[improving, 0].sum() / picks[improving].sum() > 0.65
    learned = slice(onset + 40, onset + 60)
    assert red[learned].mean() > 0.8
    td0_late = rec.td_sum[learned, 0].sum() / picks[learned, 0].sum()
    td0_early = rec.td_sum[:5, 0].sum() / picks[:5, 0].sum()
    assert abs(td0_late) < 0.01
    assert abs(td0_early) > 0.02


def test_random_selector_splits_picks_evenly():
    """The random-selector ablation picks each of 2 experts ~50% of the time."""
    cfg = Config().replace(life__n_experts=2, life__childhood_signal="random")
    world = World.build(cfg)
    rng = np.random.default_rng(0)
    brain = Brain.random(2, 0.1, rng)
    brain.G[0] = red_ahead()
    ws = brain.Ws.copy()
    rec, _ = run_childhood(world, brain, rng, 50_000)
    share0 = rec.picks[:, :, 0].sum() / rec.picks.sum()
    assert abs(share0 - 0.5) < 0.02
    np.testing.assert_array_equal(brain.Ws, ws)  # it did not learn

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


def _preference(rule: str, seed: int) -> dict:
    """One 150k-step childhood of two experts (expert 0 rewarded for red ahead, expert 1's
    reinforcer constant 0) under `rule`: the onset of expert 0's skill (the first 1k window
    where red dominates > 30% of the view), expert 0's share of the picks in the 20k steps
    after it, the red share 40k-60k steps after it, and expert 0's mean TD error there and
    in the first 5k steps."""
    cfg = Config().replace(life__n_experts=2, life__window=1_000, learning__selector_rule=rule)
    world = World.build(cfg)
    rng = np.random.default_rng(seed)
    brain = Brain.random(2, 0.1, rng)
    brain.G[0], brain.G[1] = red_ahead(), 0.0
    rec, _ = run_childhood(world, brain, rng, 150_000)
    red = rec.picks[:, 1, :].sum(axis=1) / rec.picks.sum(axis=(1, 2))
    onset = int(np.argmax(red > 0.3))
    picks = rec.picks.sum(axis=1)  # (window, expert)
    improving, learned = slice(onset, onset + 20), slice(onset + 40, onset + 60)
    return {
        "onset": onset if red[onset] > 0.3 else None,
        "share": picks[improving, 0].sum() / picks[improving].sum(),
        "red_learned": red[learned].mean(),
        "td_late": rec.td_sum[learned, 0].sum() / picks[learned, 0].sum(),
        "td_early": rec.td_sum[:5, 0].sum() / picks[:5, 0].sum(),
    }


@pytest.mark.parametrize(
    "rule",
    [
        "onehot",
        pytest.param(
            "picked",
            marks=pytest.mark.xfail(
                strict=True,
                reason="under the picked rule expert 0 keeps ~15-25% of the picks while its skill "
                "takes off (10 of 10 seeds; docs/model.md, Networks and learning)",
            ),
        ),
    ],
)
def test_td_cb_im_prefers_the_expert_that_learns(rule):
    """Over 10 seeds: expert 0's skill takes off within 90k steps in each; while it
    improves (the 20k steps after the take-off) the selector gives it > 65% of the picks on
    average over the seeds, where a random selector gives 50%. Once it has learned (40k-60k
    steps after), red dominates > 80% of the view and the reward the selector gets from
    it, its TD error, averages ~0 (|mean| < 0.01, against > 0.02 in the first 5k steps).
    The preference is an average, not a law of every life: under `onehot` one seed in ten
    gives expert 0 fewer than half the picks (with model/normal.py's draws: shares
    0.39-0.88, mean 0.72; with NumPy's own normals each of seeds 0-2 was above 0.65, with
    these seed 0 gives 0.63). Whether the preference then decays is measured by the
    experiments, not asserted here. With `picked` it fails (marked xfail)."""
    runs = [_preference(rule, seed) for seed in range(10)]
    assert all(r["onset"] is not None and r["onset"] < 90 for r in runs), "expert 0 never learned its skill"
    assert np.mean([r["share"] for r in runs]) > 0.65, [round(r["share"], 3) for r in runs]
    for r in runs:
        assert r["red_learned"] > 0.8
        assert abs(r["td_late"]) < 0.01 < 0.02 < abs(r["td_early"])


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

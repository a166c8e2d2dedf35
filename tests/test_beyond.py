"""Beyond the paper: the noise and zero reinforcers in both implementations."""

import copy

import numpy as np
import pytest

from tdcbim.config import Config
from tdcbim.constants import N_INPUTS
from tdcbim.experiments.handmade import handmade_genome
from tdcbim.model import kernel, reference
from tdcbim.model.life import World, child_params, live
from tdcbim.model.selector import SIGNALS
from tdcbim.model.state import Brain, Carry, ChildRecord

STEPS, WINDOW, NOISE, ZERO = 1200, 200, 2, 1


@pytest.fixture(scope="module")
def world():
    return World.build(Config())


def _childhood(world, signal, q, noise=NOISE):
    """The same childhood in the reference and in the kernel: expert ZERO's genes are
    zero (r = 0 always), expert NOISE's reinforcer is noise (its genes would give r near
    1 if they were read); returns the two (brain, carry, record)."""
    rng = np.random.default_rng(3)
    brain = Brain.random(3, 0.1, rng)
    brain.G[:] = rng.uniform(-1, 1, brain.G.shape)
    brain.G[ZERO] = 0.0
    brain.G[NOISE, -1] = 20.0  # bias: tanh(g . x) ~ 1 everywhere, were it used
    u, z = rng.random(STEPS), rng.standard_normal((STEPS, 2))
    p = child_params(world.cfg, signal)._replace(window=WINDOW, noise=noise)
    runs = []
    for impl in (reference, kernel):
        b, c, rec = copy.deepcopy(brain), Carry.start((0.5, 0.22, 0.3), 3), ChildRecord.empty(STEPS // WINDOW, 3)
        for t0 in (0, STEPS // 2):  # two calls: the colour at t - 1 carries across them
            sl = slice(t0, t0 + STEPS // 2)
            impl.childhood(world, b, c, rec, p, u[sl], z[sl], t0, q=None if q is None else q[sl])
        runs.append((b, c, rec))
    return runs


@pytest.mark.parametrize("signal", SIGNALS)
def test_noise_and_zero_reinforcers_agree_in_kernel_and_reference(world, signal):
    q = np.random.default_rng(9).uniform(-1, 1, STEPS)
    (b0, c0, r0), (b1, c1, r1) = _childhood(world, signal, q)
    for x, y in ((b0, b1), (c0, c1), (r0, r1)):
        for name, a in vars(x).items():
            if a.dtype.kind in "iu" or name == "picks":
                np.testing.assert_array_equal(a, getattr(y, name), err_msg=name)
            else:
                np.testing.assert_allclose(a, getattr(y, name), rtol=0, atol=1e-9, err_msg=name)
    # the noise expert's and the zero expert's rewards are the same numbers, bit for bit
    for name in ("r_sum", "r_colour"):
        np.testing.assert_array_equal(getattr(r0, name)[..., NOISE], getattr(r1, name)[..., NOISE])
        assert not getattr(r0, name)[..., ZERO].any()
    steps = r0.picks[..., NOISE].sum()
    assert steps > 100 and abs(r0.r_sum[:, NOISE].sum()) / steps < 0.2  # U[-1, 1], not tanh(20) ~ 1
    # the colour split sums to the totals
    np.testing.assert_allclose(r0.td_colour.sum(axis=1), r0.td_sum, atol=1e-9)
    np.testing.assert_allclose(r0.r_colour.sum(axis=1), r0.r_sum, atol=1e-9)


def test_without_a_noise_expert_q_is_never_read(world):
    """p.noise = -1: each implementation gives the same bits with or without q."""
    with_q = _childhood(world, "td", np.full(STEPS, 5.0), noise=-1)
    without = _childhood(world, "td", None, noise=-1)
    for (_, _, a), (_, _, b) in zip(with_q, without):
        for name, arr in vars(a).items():
            np.testing.assert_array_equal(arr, getattr(b, name), err_msg=name)


def test_a_noise_life_is_reproducible_and_its_noise_is_apart(tiny_cfg):
    """Two lives with a noise reinforcer are the same; its rewards are U[-1, 1]; and the
    noise comes from a stream of its own: the same life with that expert's genes zero
    starts from the same weights and pose (the first steps, before it acts, agree)."""
    genes = handmade_genome(3)
    a = live("reinforcers", genes, 5, tiny_cfg, noise_expert=2)
    b = live("reinforcers", genes, 5, tiny_cfg, noise_expert=2)
    np.testing.assert_array_equal(a.child.r_colour, b.child.r_colour)
    np.testing.assert_array_equal(a.brain.Wc, b.brain.Wc)
    mean = a.child.r_sum[:, 2].sum() / a.child.picks[..., 2].sum()
    assert -0.1 < mean < 0.1
    zero = live("reinforcers", np.concatenate([genes[: 2 * N_INPUTS], np.zeros(N_INPUTS)]), 5, tiny_cfg)
    assert a.child.picks[0].sum() == zero.child.picks[0].sum()
    with pytest.raises(ValueError, match="noise_expert"):
        live("experts", np.zeros(3 * 2 * N_INPUTS), 5, tiny_cfg, noise_expert=0)

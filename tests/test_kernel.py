"""The numba kernels compute the same steps as the plain reference (same seeds, 1e-9)."""

import math

import numpy as np
import pytest
from numba import njit

from tdcbim.config import Config
from tdcbim.constants import N_INPUTS
from tdcbim.model import kernel, reference
from tdcbim.model.life import World, adult_params
from tdcbim.model.selector import SIGNALS
from tdcbim.model.state import AdultRecord, Brain, Carry, ChildParams, ChildRecord

STEPS = 1500


@pytest.fixture(scope="module")
def world():
    return World.build(Config())


def _brain(world, seed):
    rng = np.random.default_rng(seed)
    brain = Brain.random(3, 0.1, rng)
    brain.G[:] = rng.uniform(-1, 1, brain.G.shape)
    return brain, rng


def _assert_same(a, b):
    for name in ("pose", "x_prev", "y_prev", "a_prev", "s_prev"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=0, atol=1e-9, err_msg=name)
    np.testing.assert_array_equal(a.ints, b.ints)


@pytest.mark.parametrize("signal", SIGNALS)
def test_childhood_kernel_equals_reference(world, signal):
    """>= 1,000 childhood steps: same poses, picks, weights and records, to 1e-9."""
    brain, rng = _brain(world, 7)
    u, z = rng.random(STEPS), rng.standard_normal((STEPS, 2))
    L = world.cfg.learning
    p = ChildParams(
        L.gamma,
        L.expert_critic_lr,
        L.expert_actor_lr,
        L.expert_noise_child,
        L.selector_critic_lr,
        L.selector_actor_lr_child,
        L.uniform_mix,
        SIGNALS.index(signal),
        100,
    )
    runs = []
    for impl in ("reference", "kernel"):
        b, c = brain.copy(), Carry.start((0.5, 0.22, 0.3), 3)
        rec = ChildRecord.empty(STEPS // 100, 3)
        # two blocks, to check the one-step memory carries across calls
        for t0 in (0, STEPS // 2):
            sl = slice(t0, t0 + STEPS // 2)
            if impl == "reference":
                reference.childhood(world.body, world.geo.floor, b, c, rec, p, u[sl], z[sl], t0)
            else:
                kernel.childhood(
                    world.geo,
                    world.motion,
                    b.Wa,
                    b.Wc,
                    b.G,
                    b.Ws,
                    b.Vs,
                    c.pose,
                    c.x_prev,
                    c.y_prev,
                    c.a_prev,
                    c.s_prev,
                    c.ints,
                    rec.picks,
                    rec.td_sum,
                    rec.r_sum,
                    rec.rho_sum,
                    p,
                    u[sl],
                    z[sl],
                    t0,
                )
        runs.append((b, c, rec))
    (b1, c1, r1), (b2, c2, r2) = runs
    _assert_same(c1, c2)
    for name in ("Wa", "Wc", "Ws", "Vs"):
        np.testing.assert_allclose(getattr(b1, name), getattr(b2, name), rtol=0, atol=1e-9, err_msg=name)
    np.testing.assert_array_equal(r1.picks, r2.picks)
    np.testing.assert_allclose(r1.td_sum, r2.td_sum, atol=1e-9)
    assert r1.picks.sum() == STEPS
    assert not np.allclose(b1.Wc, brain.Wc), "the experts did not learn at all"


@pytest.mark.parametrize("k", range(6))
def test_adulthood_kernel_equals_reference(world, k):
    """Adult steps with a learning selector: same poses, rewards and weights."""
    brain, rng = _brain(world, 11 + k)
    u, z = rng.random(STEPS), rng.standard_normal((STEPS, 2))
    p = adult_params(world, k, 0.05, 1.0, 0.3)
    start = np.array(world.tasks[k].start)
    runs = []
    for impl in ("reference", "kernel"):
        b, c = brain.copy(), Carry.start(start, 3)
        rec = AdultRecord.empty(STEPS // 100, 3)
        if impl == "reference":
            reference.adulthood(world.body, world.geo.floor, b, c, rec, p, start, u, z, 0)
        else:
            kernel.adulthood(
                world.geo,
                world.motion,
                b.Wa,
                b.Ws,
                b.Vs,
                c.pose,
                c.x_prev,
                c.y_prev,
                c.a_prev,
                c.s_prev,
                c.ints,
                rec.rewards,
                rec.trials,
                rec.picks,
                p,
                start,
                u,
                z,
                0,
            )
        runs.append((b, c, rec))
    (b1, c1, r1), (b2, c2, r2) = runs
    _assert_same(c1, c2)
    np.testing.assert_allclose(b1.Ws, b2.Ws, atol=1e-9)
    np.testing.assert_array_equal(r1.rewards, r2.rewards)
    np.testing.assert_array_equal(r1.trials, r2.trials)
    assert r1.trials.sum() >= 2, "no trial ended: the test did not exercise the resets"


def test_flat_kernel_equals_reference(world):
    """The flat learner's steps agree too."""
    rng = np.random.default_rng(3)
    Wa, Wc = rng.uniform(-0.1, 0.1, (2, 37)), rng.uniform(-0.1, 0.1, 37)
    z = rng.standard_normal((STEPS, 2))
    p = adult_params(world, 2, 0.1, 0.5, 0.2)
    start = np.array(world.tasks[2].start)
    out = []
    for impl in ("reference", "kernel"):
        a, c, carry = Wa.copy(), Wc.copy(), Carry.start(start, 1)
        rec = AdultRecord.empty(STEPS // 100, 1)
        if impl == "reference":
            reference.flat(world.body, world.geo.floor, a, c, carry, rec, p, start, z, 0)
        else:
            kernel.flat(
                world.geo,
                world.motion,
                a,
                c,
                carry.pose,
                carry.x_prev,
                carry.y_prev,
                carry.a_prev,
                carry.ints,
                rec.rewards,
                rec.trials,
                rec.picks,
                p,
                start,
                z,
                0,
            )
        out.append((a, c, carry, rec))
    np.testing.assert_allclose(out[0][0], out[1][0], atol=1e-9)
    np.testing.assert_allclose(out[0][1], out[1][1], atol=1e-9)
    _assert_same(out[0][2], out[1][2])
    np.testing.assert_array_equal(out[0][3].trials, out[1][3].trials)


@njit
def _see_sparse(geo, pose, x, nz):
    idx = np.empty(geo.fwd.shape[0], dtype=np.uint32)
    ct, st = math.cos(pose[2]), math.sin(pose[2])
    return kernel._see(geo, pose, ct, st, x, nz, idx)[1]


@njit
def _sparse_dot(w, x, nz, n):
    return kernel._dot(w, x, nz, n)


def test_sparse_inputs_and_dots_are_exact(world):
    """The camera's list of non-zero inputs is exactly np.flatnonzero(x), and a dot
    product over it gives, bit for bit, the plain left-to-right sum over all 37 inputs."""
    rng = np.random.default_rng(5)
    side, m = world.cfg.arena.side, world.cfg.arena.wall_margin
    x = np.empty(N_INPUTS)
    nz = np.empty(N_INPUTS + 1, dtype=np.int64)
    counts = []
    for _ in range(2000):
        pose = np.array([*rng.uniform(m, side - m, 2), rng.uniform(-np.pi, np.pi)])
        n = _see_sparse(world.geo, pose, x, nz)
        np.testing.assert_array_equal(nz[:n], np.flatnonzero(x))
        w = rng.uniform(-1, 1, N_INPUTS)
        dense = 0.0
        for j in range(N_INPUTS):
            dense += float(w[j]) * float(x[j])
        assert _sparse_dot(w, x, nz, n) == dense
        counts.append(n)
    assert 1 < np.mean(counts) < N_INPUTS  # some colour is seen, and the inputs are sparse

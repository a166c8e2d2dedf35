"""The numba kernels compute the same steps as the plain reference (same seeds, 1e-9)."""

import ast
import copy
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from numba import njit

from helpers import ROOT, assert_same_bits
from tdcbim.config import Config, LearningConfig
from tdcbim.constants import CREDITS, N_INPUTS, N_TASKS, SIGNALS
from tdcbim.model import kernel, reference, state
from tdcbim.model.life import World, adult_params, child_params
from tdcbim.model.normal import standard_normal
from tdcbim.model.selector import SELECTOR_RULES
from tdcbim.model.state import HAS_PREV, PREV_EXPERT, AdultRecord, Brain, Carry, ChildRecord

STEPS = 1500
WINDOW = 100
COUNTS = ("picks", "rewards", "trials")  # counts of events: equal exactly


@pytest.fixture(scope="module")
def world():
    return World.build(Config())


def _brain(seed):
    rng = np.random.default_rng(seed)
    brain = Brain.random(3, 0.1, rng)
    brain.G[:] = rng.uniform(-1, 1, brain.G.shape)
    return brain, rng


def _both(step, *state):
    """Runs step(impl, *state) for impl = reference, then kernel, each on its own copy of
    the state; returns the two copies."""
    runs = []
    for impl in (reference, kernel):
        mine = copy.deepcopy(state)
        step(impl, *mine)
        runs.append(mine)
    return runs


def _assert_all_same(runs):
    """The two runs' state, bit for bit (helpers.assert_same_bits): the two implementations
    do the same IEEE operations in the same order (until 2026-12-25 the weights agreed only
    to 1e-9: the reference multiplied lr TD by the outer product, the kernel lr TD delta by x)."""
    for a, b in zip(*runs):
        assert_same_bits(a, b)


@pytest.mark.parametrize("rule", SELECTOR_RULES)
@pytest.mark.parametrize("signal", SIGNALS)
def test_childhood_kernel_equals_reference(world, signal, rule):
    """>= 1,000 childhood steps: same poses, picks, weights and records, to 1e-9, with
    either selector rule."""
    brain, rng = _brain(7)
    u, z = rng.random(STEPS), rng.standard_normal((STEPS, 2))
    p = child_params(world.cfg, signal)._replace(window=WINDOW, rule=SELECTOR_RULES.index(rule))

    def step(impl, b, c, rec):
        for t0 in (0, STEPS // 2):  # two blocks, to check the one-step memory carries across calls
            sl = slice(t0, t0 + STEPS // 2)
            impl.childhood(world, b, c, rec, p, u[sl], z[sl], t0)

    runs = _both(step, brain, Carry.start((0.5, 0.22, 0.3), 3), ChildRecord.empty(STEPS // WINDOW, 3))
    _assert_all_same(runs)
    b, _, rec = runs[0]
    assert rec.picks.sum() == STEPS
    assert not np.allclose(b.Wc, brain.Wc), "the experts did not learn at all"


def test_credit_per_distance_scales_the_reward_by_the_last_step_s_speed_share(world):
    """life.reinforcer_credit distance (RECON): the reward of expert e at step t is
    tanh(g_e . x_t) times f + (1 - f) a0_{t-1} (f the speed floor), in both implementations,
    which agree over a childhood; view (the default) leaves it as it was."""
    brain, rng = _brain(11)
    u, z = rng.random(STEPS), rng.standard_normal((STEPS, 2))
    view = child_params(world.cfg, "td")._replace(window=WINDOW)
    distance = view._replace(credit=CREDITS.index("distance"))
    pose = np.array([0.5, 0.22, 0.3])
    x = world.body.see(pose, world.geo.floor)
    f = world.cfg.robot.speed_floor
    for impl in (reference, kernel):
        for p, share in ((view, 1.0), (distance, f + (1 - f) * 0.3)):
            b, c, rec = copy.deepcopy(brain), Carry.start(pose, 3), ChildRecord.empty(1, 3)
            c.ints[HAS_PREV], c.ints[PREV_EXPERT], c.a_prev[:] = 1, 1, (0.3, 0.5)
            impl.childhood(world, b, c, rec, p, u[:1], z[:1], 0)
            assert rec.r_sum[0, 1] == pytest.approx(math.tanh(brain.G[1] @ x) * share, abs=1e-12), impl.__name__

    def step(impl, b, c, rec):
        impl.childhood(world, b, c, rec, distance, u, z, 0)

    runs = _both(step, brain, Carry.start((0.5, 0.22, 0.3), 3), ChildRecord.empty(STEPS // WINDOW, 3))
    _assert_all_same(runs)


@pytest.mark.parametrize("rule", SELECTOR_RULES)
@pytest.mark.parametrize("k", range(N_TASKS))
def test_adulthood_kernel_equals_reference(world, k, rule):
    """Adult steps with a learning selector (either rule): same poses, rewards, records
    and weights."""
    brain, rng = _brain(11 + k)
    u, z = rng.random(STEPS), rng.standard_normal((STEPS, 2))
    p = adult_params(world, k, 0.05, 1.0, 0.3)._replace(window=WINDOW, rule=SELECTOR_RULES.index(rule))
    start = np.array(world.tasks[k].start)

    def step(impl, b, c, rec):
        impl.adulthood(world, b, c, rec, p, start, u, z, 0)

    runs = _both(step, brain, Carry.start(start, 3), AdultRecord.empty(STEPS // WINDOW, 3))
    _assert_all_same(runs)
    assert runs[0][2].trials.sum() >= 2, "no trial ended: the test did not exercise the resets"


@pytest.mark.parametrize("j", range(3))
def test_forced_expert_kernel_equals_reference(world, j):
    """Adult steps with expert j forced (p.forced, the selector not learning): the two
    agree, j is picked at every step, and the selector's weights do not move."""
    k = 4
    brain, rng = _brain(23 + j)
    u, z = rng.random(STEPS), rng.standard_normal((STEPS, 2))
    p = adult_params(world, k, 0.0, 0.0, 0.3)._replace(window=WINDOW, forced=j)
    start = np.array(world.tasks[k].start)

    def step(impl, b, c, rec):
        impl.adulthood(world, b, c, rec, p, start, u, z, 0)

    runs = _both(step, brain, Carry.start(start, 3), AdultRecord.empty(STEPS // WINDOW, 3))
    _assert_all_same(runs)
    b, _, rec = runs[0]
    picks = rec.picks.sum(axis=(0, 1))
    assert picks[j] == STEPS and picks.sum() == STEPS
    np.testing.assert_array_equal(b.Ws, brain.Ws)


def test_greedy_pick_kernel_equals_reference(world):
    """Adult steps with p.greedy (a read-out): the two agree, and the largest output acts
    at every step, where a roulette would pick each expert about a third of the time."""
    k = 2
    brain, rng = _brain(31)
    brain = brain._replace(Ws=np.zeros_like(brain.Ws))
    brain.Ws[1, -1] = 0.01  # the bias input: expert 2's output 0.5025, the others' 0.5
    u, z = rng.random(STEPS), rng.standard_normal((STEPS, 2))
    p = adult_params(world, k, 0.0, 0.0, 0.3)._replace(window=WINDOW, greedy=1)
    start = np.array(world.tasks[k].start)

    def step(impl, b, c, rec):
        impl.adulthood(world, b, c, rec, p, start, u, z, 0)

    runs = _both(step, brain, Carry.start(start, 3), AdultRecord.empty(STEPS // WINDOW, 3))
    _assert_all_same(runs)
    picks = runs[0][2].picks.sum(axis=(0, 1))
    assert picks[1] == STEPS and picks.sum() == STEPS


def test_selector_rule_comes_from_the_config():
    """learning.selector_rule reaches both parameter tuples as its SELECTOR_RULES code,
    and the config's choices are SELECTOR_RULES."""
    for rule in SELECTOR_RULES:
        w = World.build(Config().replace(learning__selector_rule=rule))
        assert child_params(w.cfg, "td").rule == adult_params(w, 0, 0.1, 0.1, 0.0).rule == SELECTOR_RULES.index(rule)
    meta = next(f for f in dataclasses.fields(LearningConfig) if f.name == "selector_rule").metadata
    assert tuple(meta["choices"]) == SELECTOR_RULES


@pytest.mark.parametrize("rule", SELECTOR_RULES)
def test_picked_rule_leaves_the_other_selector_rows_alone(world, rule):
    """A short kernel childhood, one step per call: under `picked` each step's update
    changes only the row of the expert picked at t - 1 (and does change it); under
    `onehot` the other rows change too."""
    brain, rng = _brain(5)
    n = 400
    u, z = rng.random(n), rng.standard_normal((n, 2))
    p = child_params(world.cfg, "td")._replace(window=WINDOW, rule=SELECTOR_RULES.index(rule))
    carry, rec = Carry.start((0.5, 0.22, 0.3), 3), ChildRecord.empty(n // WINDOW, 3)
    picked_moved = others_moved = 0
    for i in range(n):
        before, e = brain.Ws.copy(), int(carry.ints[PREV_EXPERT])
        learns = bool(carry.ints[HAS_PREV])
        kernel.childhood(world, brain, carry, rec, p, u[i : i + 1], z[i : i + 1], i)
        changed = np.any(brain.Ws != before, axis=1)
        assert learns or not changed.any()
        picked_moved += bool(changed[e])
        others_moved += int(np.delete(changed, e).sum())
    assert picked_moved > n // 2
    if rule == "picked":
        assert others_moved == 0
    else:
        assert others_moved > n // 2


def test_flat_kernel_equals_reference(world):
    """The flat learner's steps agree too."""
    rng = np.random.default_rng(3)
    Wa, Wc = rng.uniform(-0.1, 0.1, (2, N_INPUTS)), rng.uniform(-0.1, 0.1, N_INPUTS)
    z = rng.standard_normal((STEPS, 2))
    p = adult_params(world, 2, 0.1, 0.5, 0.2)._replace(window=WINDOW)
    start = np.array(world.tasks[2].start)

    def step(impl, a, c, carry, rec):
        impl.flat(world, a, c, carry, rec, p, start, z, 0)

    runs = _both(step, Wa, Wc, Carry.start(start, 1), AdultRecord.empty(STEPS // WINDOW, 1))
    _assert_all_same(runs)
    assert runs[0][3].trials.sum() >= 1, "no trial ended: the test did not exercise the resets"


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


def test_an_evolved_speed_factor_of_0_or_1_is_the_reward_per_view_or_per_distance():
    """life.reinforcer_credit evolved: r x ((1 - f) + f x the speed share). With f = 0 for
    every reinforcer a childhood gives the very bits of the reward per view, with f = 1
    those of the reward per distance; with f mixed, the kernel and the reference agree."""
    cfg = Config().replace(life__childhood_steps=3_000)
    out = {}
    for credit, f in (("view", None), ("distance", None), ("evolved", 0.0), ("evolved", 1.0), ("evolved", "mixed")):
        world = World.build(cfg.replace(life__reinforcer_credit=credit))
        speed = None if f is None else (np.array([0.2, 0.9, 0.5]) if f == "mixed" else np.full(3, f))
        for impl in (kernel, reference):
            rng = np.random.default_rng(5)
            brain = Brain.random(3, 0.1, rng)
            brain.G[:] = rng.uniform(-1, 1, brain.G.shape)
            carry = Carry.start((0.5, 0.3, 0.0), 3)
            rec = ChildRecord.empty(3, 3)  # 3,000 steps in windows of 1,000
            p = child_params(world.cfg, "td")
            u, z = rng.random(3_000), standard_normal(rng, (3_000, 2))
            impl.childhood(world, brain, carry, rec, p, u, z, 0, speed=speed)
            out[credit, f, impl.__name__] = np.concatenate([rec.r_sum.ravel(), brain.Wa.ravel(), carry.pose])
    for f, same in ((0.0, "view"), (1.0, "distance")):
        for impl in ("tdcbim.model.kernel", "tdcbim.model.reference"):
            assert np.array_equal(out["evolved", f, impl], out[same, None, impl])
    assert np.array_equal(
        out["evolved", "mixed", "tdcbim.model.kernel"], out["evolved", "mixed", "tdcbim.model.reference"]
    )
    assert not np.array_equal(out["evolved", "mixed", "tdcbim.model.kernel"], out["view", None, "tdcbim.model.kernel"])


def test_the_kernel_reads_parameters_and_state_by_name_and_src_builds_them_by_keyword():
    """No field order matters (issue 36): kernel.py neither unpacks a parameter or state
    tuple nor indexes one by position (it reads p.gamma, geo.scale, mo.lo), and src builds
    every state.py NamedTuple by keyword (or copies one field by field, in its own order)."""
    names = {n for n, v in vars(state).items() if isinstance(v, type) and issubclass(v, tuple)}
    tuples = {"p", "geo", "mo", "brain", "carry", "rec"}  # the kernel's names for them
    tree = ast.parse(Path(kernel.__file__).read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.Assign) and isinstance(node.value, ast.Name) and node.value.id in tuples:
            assert not isinstance(node.targets[0], ast.Tuple), f"kernel.py:{node.lineno} unpacks {node.value.id}"
        if isinstance(node, ast.Subscript) and isinstance(node.value, ast.Name) and node.value.id in tuples:
            raise AssertionError(f"kernel.py:{node.lineno} indexes {node.value.id} by position")
    for path in sorted((ROOT / "src/tdcbim").rglob("*.py")):
        builders = names | ({"cls"} if path.name == "state.py" else set())  # its classmethods' cls(...)
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) in builders:
                plain = [a for a in node.args if not isinstance(a, ast.Starred)]
                assert not plain, f"{path.relative_to(ROOT)}:{node.lineno} builds {node.func.id} by position"

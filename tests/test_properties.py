"""Property tests (hypothesis): what test_kernel and test_traces check at one seed and one
pose, over random seeds, poses, block sizes and signals. The kernel, its steps cut into
random blocks and its state pickled and unpickled between them (as a checkpoint would),
gives the reference's bits; and a life cut at random steps, a random span of it run by
the reference, equals the whole life.

Deterministic: derandomize=True draws the same examples on every run and machine, and
no example database is kept. deadline=None: the first example may load the numba cache.
"""

import math
import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from helpers import TINY, assert_same_bits
from tdcbim.config import Config
from tdcbim.constants import ADULT_SELECTORS, CREDITS, N_INPUTS, N_TASKS, SIGNALS
from tdcbim.model import kernel, reference
from tdcbim.model.life import adult_params, child_params, live, random_genome
from tdcbim.model.normal import standard_normal
from tdcbim.model.selector import SELECTOR_RULES
from tdcbim.model.state import AdultRecord, Brain, Carry, ChildRecord
from tdcbim.model.world import World

E = 3  # experts
WINDOW = 100
PROPERTY = settings(max_examples=60, deadline=None, derandomize=True, database=None)

seeds = st.integers(0, 2**32 - 1)
# a pose as fractions of the walls' span and a heading: any pose the robot can take
poses = st.tuples(st.floats(0.0, 1.0), st.floats(0.0, 1.0), st.floats(-math.pi, math.pi))
# where a run of n steps is cut into blocks: fractions of n (repeats and 0 give empty blocks)
cuts = st.lists(st.floats(0.0, 1.0), max_size=4)


@pytest.fixture(scope="module")
def world():
    return World.build(Config())


def _pose(world, frac):
    lo, hi = world.motion.lo, world.motion.hi
    return np.array([lo + frac[0] * (hi - lo), lo + frac[1] * (hi - lo), frac[2]])


def _blocks(n, fracs):
    """[0, n) cut at the fractions `fracs` of n: (a, b) pairs, back to back."""
    edges = [0, *sorted(round(f * n) for f in fracs), n]
    return list(zip(edges, edges[1:]))


def _both(step, n, fracs, *state):
    """The reference's run of n steps in one call, and the kernel's cut into blocks at
    `fracs`, the state pickled and unpickled between blocks: step(impl, a, b, *state)
    runs steps [a, b) in place. Returns the two final states."""
    ref = pickle.loads(pickle.dumps(state))
    step(reference, 0, n, *ref)
    mine = state
    for a, b in _blocks(n, fracs):
        mine = pickle.loads(pickle.dumps(mine))  # all a call hands the next: these objects
        step(kernel, a, b, *mine)
    return ref, mine


def _assert_same(runs):
    for a, b in zip(*runs):
        assert_same_bits(a, b)


def _brain(rng):
    brain = Brain.random(E, 0.1, rng)
    brain.G[:] = rng.uniform(-1, 1, brain.G.shape)
    return brain


@PROPERTY
@given(
    seed=seeds,
    pose=poses,
    n=st.integers(1, 600),
    fracs=cuts,
    signal=st.sampled_from(SIGNALS),
    rule=st.sampled_from(SELECTOR_RULES),
    credit=st.sampled_from(CREDITS),
    noise=st.integers(-1, E - 1),
)
def test_childhood_kernel_in_any_blocks_equals_the_reference(world, seed, pose, n, fracs, signal, rule, credit, noise):
    """Any seed, pose, blocks, selector signal and rule, reinforcer credit and noise
    reinforcer: the same weights, one-step memory and records, bit for bit."""
    rng = np.random.default_rng(seed)
    brain = _brain(rng)
    u, z, q = rng.random(n), standard_normal(rng, (n, 2)), rng.uniform(-1.0, 1.0, n)
    speed = rng.uniform(0.0, 1.0, E) if credit == "evolved" else None
    p = child_params(world.cfg, signal)._replace(
        window=WINDOW, rule=SELECTOR_RULES.index(rule), credit=CREDITS.index(credit), noise=noise
    )

    def step(impl, a, b, brain, carry, rec):
        impl.childhood(world, brain, carry, rec, p, u[a:b], z[a:b], a, q=q[a:b], speed=speed)

    windows = math.ceil(n / WINDOW)
    _assert_same(_both(step, n, fracs, brain, Carry.start(_pose(world, pose), E), ChildRecord.empty(windows, E)))


@PROPERTY
@given(
    seed=seeds,
    pose=poses,
    k=st.integers(0, N_TASKS - 1),
    n=st.integers(1, 800),
    fracs=cuts,
    rule=st.sampled_from(SELECTOR_RULES),
    forced=st.integers(-1, E - 1),
    greedy=st.integers(0, 1),
    learns=st.booleans(),
    mode=st.sampled_from(ADULT_SELECTORS),
)
def test_adulthood_kernel_in_any_blocks_equals_the_reference(
    world, seed, pose, k, n, fracs, rule, forced, greedy, learns, mode
):
    """Any seed, first pose, sub-task, blocks, selector rule, forced expert, greedy or
    roulette pick, learning or frozen selector, a pick every step or held as an option
    (its decision's memory and running discount carried across the blocks): the same bits."""
    rng = np.random.default_rng(seed)
    brain = _brain(rng)
    u, z = rng.random(n), standard_normal(rng, (n, 2))
    lr_c, lr_a = (0.05, 1.0) if learns else (0.0, 0.0)
    p = adult_params(world, k, lr_c, lr_a, 0.3)._replace(
        window=WINDOW,
        rule=SELECTOR_RULES.index(rule),
        forced=forced,
        greedy=greedy,
        selector_mode=ADULT_SELECTORS.index(mode),
    )
    start = np.array(world.tasks[k].start)

    def step(impl, a, b, brain, carry, rec):
        impl.adulthood(world, brain, carry, rec, p, start, u[a:b], z[a:b], a)

    windows = math.ceil(n / WINDOW)
    _assert_same(_both(step, n, fracs, brain, Carry.start(_pose(world, pose), E), AdultRecord.empty(windows, E)))


@PROPERTY
@given(seed=seeds, pose=poses, k=st.integers(0, N_TASKS - 1), n=st.integers(1, 800), fracs=cuts)
def test_flat_kernel_in_any_blocks_equals_the_reference(world, seed, pose, k, n, fracs):
    """The flat learner, from any seed, first pose and sub-task, in any blocks: the same bits."""
    rng = np.random.default_rng(seed)
    Wa, Wc = rng.uniform(-0.1, 0.1, (2, N_INPUTS)), rng.uniform(-0.1, 0.1, N_INPUTS)
    z = standard_normal(rng, (n, 2))
    p = adult_params(world, k, 0.1, 0.5, 0.2)._replace(window=WINDOW)
    start = np.array(world.tasks[k].start)

    def step(impl, a, b, Wa, Wc, carry, rec):
        impl.flat(world, Wa, Wc, carry, rec, p, start, z[a:b], a)

    windows = math.ceil(n / WINDOW)
    _assert_same(_both(step, n, fracs, Wa, Wc, Carry.start(_pose(world, pose), 1), AdultRecord.empty(windows, 1)))


LIFE = Config.from_dict({"life": TINY["life"]})  # 3,000 childhood steps, 6 x 600 adult steps


def _assert_same_life(a, b):
    assert a.fitness == b.fitness
    assert_same_bits(a.performance, b.performance)
    assert_same_bits(a.brain, b.brain)
    if a.child is not None:
        assert_same_bits(a.child, b.child)
    for ra, rb in zip(a.adult, b.adult, strict=True):
        assert_same_bits(ra, rb)


def _span(steps, at, length):
    """A span of `length` steps (maybe 0: a cut, no step traced) from fraction `at` of `steps`."""
    lo = round(at * steps)
    return [(lo, min(steps, lo + length))]


@PROPERTY
@given(
    condition=st.sampled_from(("reinforcers", "experts", "experts_selector")),
    seed=st.integers(0, 2**16),
    at=st.floats(0.0, 1.0),
    length=st.integers(0, 150),
    tasks=st.lists(st.tuples(st.floats(0.0, 1.0), st.integers(0, 60)), min_size=N_TASKS, max_size=N_TASKS),
    mode=st.sampled_from(ADULT_SELECTORS),
)
def test_a_life_cut_and_resumed_at_random_steps_equals_the_whole_life(condition, seed, at, length, tasks, mode):
    """A life whose childhood and each adult sub-task stop at a random step and resume
    from the state they leave, a random span of each run by the reference (the traced
    steps), is the whole life: fitness, records and weights, bit for bit, with either
    adult selector (learning.adult_selector)."""
    cfg = LIFE.replace(learning__adult_selector=mode)
    genome = random_genome(condition, cfg, np.random.default_rng(seed))
    whole = live(condition, genome, seed, cfg)
    seen = []

    def callback(t, *_):
        seen.append(t)

    child = (_span(LIFE.life.childhood_steps, at, length), callback)
    spans = [_span(LIFE.life.adult_steps, f, m) for f, m in tasks]
    cut = live(condition, genome, seed, cfg, trace_child=child, trace_task=lambda k: (spans[k], callback))
    _assert_same_life(whole, cut)
    childhood = sum(b - a for a, b in child[0]) if condition == "reinforcers" else 0  # the others have none
    traced = childhood + sum(b - a for span in spans for a, b in span)
    assert len(seen) == traced, "the spans did not run in the reference"

"""The option-style adult selector (learning.adult_selector option; RECON, beyond the paper):
it keeps its pick until the colour in view changes or the trial ends, and learns once an
option, by the SMDP TD error over the option's steps (reference.adulthood)."""

import copy
import math

import numpy as np
import pytest

from helpers import TINY, assert_same_bits
from tdcbim.config import Config
from tdcbim.constants import ADULT_SELECTORS, N_TASKS
from tdcbim.model import kernel, reference
from tdcbim.model.life import World, adult_params, live, random_genome
from tdcbim.model.ordered import dot
from tdcbim.model.selector import SELECTOR_RULES
from tdcbim.model.state import PREV_COLOUR, AdultRecord, Brain, Carry

STEPS = 1500
WINDOW = 100
STEP, OPTION = ADULT_SELECTORS.index("step"), ADULT_SELECTORS.index("option")


@pytest.fixture(scope="module")
def world():
    return World.build(Config())


def _setup(world, k, seed, **params):
    """A brain with random weights, the random numbers of STEPS steps, sub-task k's
    parameters (a learning selector, `params` replaced) and its start."""
    rng = np.random.default_rng(seed)
    brain = Brain.random(3, 0.1, rng)
    u, z = rng.random(STEPS), rng.standard_normal((STEPS, 2))
    p = adult_params(world, k, 0.05, 1.0, 0.3)._replace(**{"window": WINDOW, **params})
    return brain, u, z, p, np.array(world.tasks[k].start)


def _run(impl, world, brain, p, start, u, z, per_step=False, windows=STEPS // WINDOW, before=None):
    """impl.adulthood over all the steps, in one call or one call a step (calling
    before(i, carry) ahead of step i); returns (brain, carry, rec), copies of their own."""
    brain, carry, rec = copy.deepcopy(brain), Carry.start(start, brain.n_experts), AdultRecord.empty(windows, 3)
    for a, b in [(i, i + 1) for i in range(len(u))] if per_step else [(0, len(u))]:
        if before is not None:
            before(a, carry)
        impl.adulthood(world, brain, carry, rec, p, start, u[a:b], z[a:b], a)
    return brain, carry, rec


@pytest.mark.parametrize("rule", SELECTOR_RULES)
@pytest.mark.parametrize("k", range(N_TASKS))
def test_option_kernel_equals_reference(world, k, rule):
    """Option-style adult steps (either selector rule): the kernel's bits are the
    reference's, weights, one-step memory and records; trials end, and options are held."""
    brain, u, z, p, start = _setup(world, k, 41 + k, rule=SELECTOR_RULES.index(rule), selector_mode=OPTION)
    ref, mine = (_run(impl, world, brain, p, start, u, z) for impl in (reference, kernel))
    for a, b in zip(ref, mine):
        assert_same_bits(a, b)
    assert ref[2].trials.sum() >= 2, "no trial ended: the test did not exercise the resets"
    step = _run(kernel, world, brain, p._replace(selector_mode=STEP), start, u, z)
    assert not np.array_equal(step[0].Ws, ref[0].Ws), "option and step mode gave the same selector"


def test_the_executed_expert_changes_only_at_a_colour_change_or_a_trial_restart(world):
    """One kernel step a call, one record window a step: the expert that acts (the record's
    pick) changes only where the colour in view is not the one of the option's decision,
    or a trial has restarted; the selector learns at exactly those steps (the first aside)."""
    brain, u, z, p, start = _setup(world, 3, 5, selector_mode=OPTION, window=1)
    carry, rec = Carry.start(start, 3), AdultRecord.empty(STEPS, 3)
    weights = [brain.Ws.copy()]
    for i in range(STEPS):
        kernel.adulthood(world, brain, carry, rec, p, start, u[i : i + 1], z[i : i + 1], i)
        weights.append(brain.Ws.copy())
    colour, held, decisions, switches = None, None, 0, 0
    for t in range(STEPS):
        (dom, k), ended = np.argwhere(rec.picks[t])[0], rec.trials[t] > 0  # dom: the view after a restart
        decision = t == 0 or ended or dom != colour
        learned = not np.array_equal(weights[t], weights[t + 1])
        assert learned == (decision and t > 0), f"step {t}: learned {learned}, a decision {decision}"
        if decision:
            decisions += 1
            switches += held is not None and k != held
            colour, held = dom, k
        assert k == held, f"step {t}: the expert changed within an option"
    assert rec.trials.sum() >= 2 and switches >= 5, "no trial restart, or the pick never changed at a decision"
    assert decisions < STEPS // 4, f"{decisions} decisions in {STEPS} steps: the options were not held"


def test_an_option_that_ends_every_step_is_the_step_rule(world):
    """Where the colour in view differs at every step from the decision's (the carry's
    PREV_COLOUR set to -1, no colour, before each step), every option lasts one step: its
    SMDP update is eq. 2's and its pick the step rule's, bit for bit, in both
    implementations (PREV_COLOUR aside, which the step rule leaves at 0)."""
    brain, u, z, p, start = _setup(world, 2, 17)

    def forget(i, carry):
        carry.ints[PREV_COLOUR] = -1

    for impl in (kernel, reference):
        step = _run(impl, world, brain, p, start, u, z, per_step=True)
        option = _run(impl, world, brain, p._replace(selector_mode=OPTION), start, u, z, per_step=True, before=forget)
        option[1].ints[PREV_COLOUR] = 0  # the last decision's colour; the step rule's 0
        for a, b in zip(step, option):
            assert_same_bits(a, b)
        assert step[2].trials.sum() >= 2 and step[2].rewards.sum() >= 1, "no trial reached or timed out"


def test_an_option_s_update_is_the_smdp_td_error_over_its_steps(world):
    """The reference, one step a call with its trace: each option's TD error is
    (gamma^(tau-1) rho + gamma^tau V(x_t)) - V(x_decision), with V's weights before the
    step, tau the option's steps and V(x_t) = 0 at a reached target; computed here with
    Python's powers (to 1e-12). Options of several steps end at a colour change, at a
    timeout and at the target."""
    brain, u, z, p, start = _setup(world, 3, 5, selector_mode=OPTION, timeout=150)
    carry, rec = Carry.start(start, 3), AdultRecord.empty(STEPS // WINDOW, 3)
    seen, kinds, decision = [], set(), None  # decision: (step, inputs) of the held option
    for i in range(STEPS):
        Vs, view = brain.Vs.copy(), world.body.see(carry.pose, world.geo.floor)  # before a restart
        trials, rewards = rec.trials.sum(), rec.rewards.sum()
        reference.adulthood(
            world, brain, carry, rec, p, start, u[i : i + 1], z[i : i + 1], i, trace=lambda *a: seen.append(a)
        )
        x, td, rho = seen[-1][4], seen[-1][6], seen[-1][7]
        if not math.isnan(td):  # an option ends
            tau, reached = i - decision[0], rec.rewards.sum() > rewards
            v_now = 0.0 if reached else dot(Vs, view)
            expected = (p.gamma ** (tau - 1) * rho + p.gamma**tau * v_now) - dot(Vs, decision[1])
            assert td == pytest.approx(expected, rel=1e-12, abs=1e-15), f"step {i}, tau {tau}"
            if tau > 1:
                kinds.add("target" if reached else ("timeout" if rec.trials.sum() > trials else "colour"))
        if i == 0 or not math.isnan(td):  # a decision
            decision = (i, x.copy())
    assert kinds == {"colour", "timeout", "target"}, kinds


def test_a_forced_expert_acts_as_under_the_step_rule(world):
    """With an expert forced (the composition read-outs' lives), the option mode changes
    nothing: the very bits of the step rule, in both implementations."""
    brain, u, z, p, start = _setup(world, 4, 29, forced=1)
    for impl in (kernel, reference):
        step = _run(impl, world, brain, p, start, u, z)
        option = _run(impl, world, brain, p._replace(selector_mode=OPTION), start, u, z)
        for a, b in zip(step, option):
            assert_same_bits(a, b)


def test_the_config_key_reaches_the_hierarchy_and_not_the_flat_learner():
    """learning.adult_selector option: a life's adulthood differs from the step rule's (its
    childhood does not); the flat learner and a forced expert are as they were."""
    step = Config.from_dict({"life": TINY["life"]})
    option = step.replace(learning__adult_selector="option")
    genome = random_genome("reinforcers", step, np.random.default_rng(3))
    a, b = live("reinforcers", genome, 3, step), live("reinforcers", genome, 3, option)
    assert_same_bits(a.child, b.child)
    assert not all(np.array_equal(ra.picks, rb.picks) for ra, rb in zip(a.adult, b.adult))
    for ra, rb in zip(live("flat", None, 3, step).adult, live("flat", None, 3, option).adult):
        assert_same_bits(ra, rb)
    forced = [live("reinforcers", genome, 3, cfg, forced_expert=2) for cfg in (step, option)]
    assert forced[0].fitness == forced[1].fitness
    for ra, rb in zip(forced[0].adult, forced[1].adult):
        assert_same_bits(ra, rb)

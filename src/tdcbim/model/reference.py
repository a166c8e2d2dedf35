"""The plain, readable step loops: childhood, adulthood and the flat learner.

This is the model's truth: every line mirrors an equation of actor_critic.py or
selector.py. The numba kernels in kernel.py compute the same steps, fast, and take the
same arguments (the world, the state objects of state.py, the parameters, the random
numbers), so either module can run any piece of a life; tests run both from the same
state and random numbers and compare. Random numbers are drawn outside (u: a uniform per
step for the pick, z: two normals per step for exploration), so the two consume the very
same stream. Only the reference takes a `trace` callback. Its sums run left to right
(ordered.py) and its exp and tanh are elementary.py's, as the kernel's: no BLAS, no
NumPy function whose bits depend on the CPU.

Step t (childhood):  see x_t; learn from the transition (x_{t-1}, a_{t-1}) -> x_t for
the expert e picked at t-1 (eq. 1) and for the selector (eq. 3); pick e_t from x_t;
the picked expert acts; the body moves.
"""

from __future__ import annotations

import math

import numpy as np

from tdcbim import elementary as el
from tdcbim.constants import ADULT_SELECTORS, CREDITS, SIGNALS
from tdcbim.model import actor_critic as ac
from tdcbim.model import selector as sel
from tdcbim.model.body import dominant_colour
from tdcbim.model.ordered import dot, total
from tdcbim.model.state import (
    HAS_PREV,
    PREV_COLOUR,
    PREV_EXPERT,
    TRIAL_STEPS,
    AdultParams,
    AdultRecord,
    Brain,
    Carry,
    ChildParams,
    ChildRecord,
)
from tdcbim.model.world import World


def childhood(
    world: World,
    brain: Brain,
    carry: Carry,
    rec: ChildRecord,
    p: ChildParams,
    u: np.ndarray,
    z: np.ndarray,
    t0: int,
    trace=None,
    q: np.ndarray | None = None,
    speed: np.ndarray | None = None,
) -> None:
    """len(u) childhood steps from global step t0; updates brain, carry and rec in place.

    `trace`, if given, is called once a step as trace(t, pose, k, prob, x, td_e, td, rho)
    before the body moves (td_e, td, rho: NaN at the very first step, which has no t - 1).
    `q`: with p.noise >= 0, the noise reinforcer's reward at each step (len(u) numbers);
    that expert's reward is q[i] instead of tanh(g . x).
    `speed`: with the credit `evolved`, each reinforcer's speed factor f (E,): its reward is
    multiplied by (1 - f) + f x the speed share of the step that led here.
    """
    body, floor = world.body, world.geo.floor
    per_cell = body.camera.samples**2
    signal = SIGNALS[p.signal]
    rule = sel.SELECTOR_RULES[p.rule]
    for i in range(len(u)):
        w = (t0 + i) // p.window
        x = body.see(carry.pose, floor)
        td_e = td = rho = math.nan
        if carry.ints[HAS_PREV]:
            e = int(carry.ints[PREV_EXPERT])
            r = float(q[i]) if e == p.noise else ac.reinforcer_reward(brain.G[e], x)
            if CREDITS[p.credit] == "distance" and e != p.noise:  # times the speed share of the last step
                floor_ = body.robot.speed_floor
                r *= floor_ + (1.0 - floor_) * float(carry.a_prev[0])
            elif CREDITS[p.credit] == "evolved" and e != p.noise:  # 1 - f + f x that share, f evolved
                floor_, f = body.robot.speed_floor, float(speed[e])
                r *= (1.0 - f) + f * (floor_ + (1.0 - floor_) * float(carry.a_prev[0]))
            td_e = ac.td_error(r, dot(brain.Wc[e], x), dot(brain.Wc[e], carry.x_prev), p.gamma)  # eq. 1
            ac.critic_update(brain.Wc[e], carry.x_prev, td_e, p.lr_ec)
            ac.actor_update(brain.Wa[e], carry.x_prev, carry.y_prev, carry.a_prev, td_e, p.lr_ea)
            rho = sel.intrinsic_reward(signal, td_e, r)  # eq. 3: reward = expert's TD error
            if signal != "random":
                td = ac.td_error(rho, dot(brain.Vs, x), dot(brain.Vs, carry.x_prev), p.gamma)  # eq. 3
                ac.critic_update(brain.Vs, carry.x_prev, td, p.lr_sc)
                sel.actor_update(brain.Ws, carry.x_prev, carry.s_prev, e, td, p.lr_sa, rule)
            rec.td_sum[w, e] += td_e
            rec.r_sum[w, e] += r
            rec.rho_sum[w] += rho
            c = int(carry.ints[PREV_COLOUR])  # the colour in view when e acted
            rec.td_colour[w, c, e] += td_e
            rec.r_colour[w, c, e] += r
        mix = 1.0 if signal == "random" else p.mix
        s, prob = sel.probabilities(brain.Ws, x, mix)
        k = sel.pick(prob, u[i])
        dom = dominant_colour(x, per_cell)
        rec.picks[w, dom, k] += 1
        if trace is not None:
            trace(t0 + i, carry.pose, k, prob, x, td_e, td, rho)
        y, a = ac.act(brain.Wa[k], x, p.sd, z[i])
        carry.pose[:] = body.move(carry.pose, a[0], a[1])
        carry.x_prev[:], carry.y_prev[:], carry.a_prev[:], carry.s_prev[:] = x, y, a, s
        carry.ints[PREV_EXPERT], carry.ints[HAS_PREV], carry.ints[PREV_COLOUR] = k, 1, dom


def _end_trial(world: World, carry: Carry, rec: AdultRecord, w: int, r: float, start: np.ndarray) -> np.ndarray:
    """A trial ends (target reached or timed out): count it in window w with its reward r,
    go back to the sub-task's start; the next step has no t - 1. Returns the view there."""
    rec.rewards[w] += r
    rec.trials[w] += 1
    carry.pose[:] = start
    carry.ints[HAS_PREV], carry.ints[TRIAL_STEPS] = 0, 0
    return world.body.see(carry.pose, world.geo.floor)


def adulthood(
    world: World,
    brain: Brain,
    carry: Carry,
    rec: AdultRecord,
    p: AdultParams,
    start: np.ndarray,
    u: np.ndarray,
    z: np.ndarray,
    t0: int,
    trace=None,
) -> None:
    """len(u) steps of one adult sub-task: frozen experts, selector learning from eq. 2.

    With p.lr_a = p.lr_c = 0 the selector does not learn (the evolved-selector condition).
    With p.forced = j >= 0, expert j acts every step; the pick's uniform u is drawn but unused.
    With p.greedy = 1 (and no expert forced), the selector's largest output acts (the first
    of a tie), as in a read-out of what it has learned; u is drawn but unused.
    `trace`: as for childhood, with td_e NaN (experts do not learn) and rho the extrinsic
    reward received at this step.

    p.selector_mode `option` (learning.adult_selector; RECON, beyond the paper; no expert
    forced): the selector decides only at a trial's first step and where the colour in
    view is not the one of its decision. It picks then, and the expert it picked acts until
    the next decision; between them it neither picks (u unused) nor learns (td NaN in the
    trace, and prob the held pick's probabilities). The option ends at the next decision or
    at the trial's end. Then the selector learns once from the decision's inputs, outputs
    and pick, by the SMDP TD error over the option's tau steps:
        TD = (gamma^(tau-1) rho + gamma^tau V(x_t)) - V(x_decision)
    (rho is 1 only at the step that reaches the target, which ends the trial and V(x_t) is 0
    there, as in eq. 2). gamma^(tau-1) is carry.discount, a running product. With tau = 1
    it is 1 and the update is eq. 2's, bit for bit.
    """
    body, floor = world.body, world.geo.floor
    per_cell = body.camera.samples**2
    rule = sel.SELECTOR_RULES[p.rule]
    option = ADULT_SELECTORS[p.selector_mode] == "option" and p.forced < 0  # forced: the step rule's path
    for i in range(len(u)):
        w = (t0 + i) // p.window
        x = body.see(carry.pose, floor)
        dom = dominant_colour(x, per_cell)
        td = rho = math.nan
        decide = True  # the step rule decides at every step
        if carry.ints[HAS_PREV]:
            e = int(carry.ints[PREV_EXPERT])
            reached = el.hypot(carry.pose[0] - p.tx, carry.pose[1] - p.ty) < p.radius
            rho = 1.0 if reached else 0.0  # eq. 2: extrinsic reward of the sub-task
            ends = reached or carry.ints[TRIAL_STEPS] >= p.timeout
            if option:
                decide = ends or dom != carry.ints[PREV_COLOUR]  # the option ends
            if decide:
                v_now = 0.0 if reached else dot(brain.Vs, x)  # a reached target ends the trial
                r, gamma = rho, p.gamma
                if option:  # over the option's tau steps: carry.discount is gamma^(tau - 1)
                    g = float(carry.discount[0])
                    r, gamma = g * rho, g * p.gamma
                td = ac.td_error(r, v_now, dot(brain.Vs, carry.x_prev), gamma)  # eq. 2
                ac.critic_update(brain.Vs, carry.x_prev, td, p.lr_c)
                sel.actor_update(brain.Ws, carry.x_prev, carry.s_prev, e, td, p.lr_a, rule)
            if ends:
                x = _end_trial(world, carry, rec, w, rho, start)
                dom = dominant_colour(x, per_cell)
        if decide:
            s, prob = sel.probabilities(brain.Ws, x, 0.0)
            k = p.forced if p.forced >= 0 else (int(np.argmax(s)) if p.greedy else sel.pick(prob, u[i]))
        else:  # the option goes on: its pick acts
            k, prob = int(carry.ints[PREV_EXPERT]), carry.s_prev / total(carry.s_prev)
        rec.picks[w, dom, k] += 1
        if trace is not None:
            trace(t0 + i, carry.pose, k, prob, x, math.nan, td, rho)
        y, a = ac.act(brain.Wa[k], x, p.sd, z[i])
        carry.pose[:] = body.move(carry.pose, a[0], a[1])
        if decide:
            carry.x_prev[:], carry.y_prev[:], carry.a_prev[:], carry.s_prev[:] = x, y, a, s
            carry.ints[PREV_EXPERT], carry.ints[HAS_PREV] = k, 1
            if option:
                carry.ints[PREV_COLOUR], carry.discount[0] = dom, 1.0
        else:
            carry.discount[0] *= p.gamma  # the next step's gamma^(tau - 1): one multiplication a step
        carry.ints[TRIAL_STEPS] += 1


def flat(
    world: World,
    Wa: np.ndarray,
    Wc: np.ndarray,
    carry: Carry,
    rec: AdultRecord,
    p: AdultParams,
    start: np.ndarray,
    z: np.ndarray,
    t0: int,
) -> None:
    """len(z) steps of the flat learner: one actor-critic learning a sub-task (eqs. 1, 2)."""
    body, floor = world.body, world.geo.floor
    per_cell = body.camera.samples**2
    for i in range(len(z)):
        w = (t0 + i) // p.window
        x = body.see(carry.pose, floor)
        if carry.ints[HAS_PREV]:
            reached = el.hypot(carry.pose[0] - p.tx, carry.pose[1] - p.ty) < p.radius
            r = 1.0 if reached else 0.0
            v_now = 0.0 if reached else dot(Wc, x)
            td = ac.td_error(r, v_now, dot(Wc, carry.x_prev), p.gamma)
            ac.critic_update(Wc, carry.x_prev, td, p.lr_c)
            ac.actor_update(Wa, carry.x_prev, carry.y_prev, carry.a_prev, td, p.lr_a)
            if reached or carry.ints[TRIAL_STEPS] >= p.timeout:
                x = _end_trial(world, carry, rec, w, r, start)
        rec.picks[w, dominant_colour(x, per_cell), 0] += 1
        y, a = ac.act(Wa, x, p.sd, z[i])
        carry.pose[:] = body.move(carry.pose, a[0], a[1])
        carry.x_prev[:], carry.y_prev[:], carry.a_prev[:] = x, y, a
        carry.ints[HAS_PREV] = 1
        carry.ints[TRIAL_STEPS] += 1

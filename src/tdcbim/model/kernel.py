"""The numba step loops: the same steps as reference.py, compiled.

childhood, adulthood and flat take the same arguments as their namesakes in reference.py
(the world, the state objects of state.py, the parameters, the random numbers), so either
module can run any piece of a life. They hand the world's geometry and motion and the
state objects, whole, to the compiled loops _childhood, _adulthood and _flat. Each loop
mirrors its namesake in reference.py (same order of operations, same random numbers),
with the numpy calls written out as loops so that nothing is allocated inside the step
loop. Two things differ in form, not in result: the camera keeps a list of its non-zero
inputs, and every dot product and update loops over that list only (see _dot); and the
camera computes every sample's raster offset before it looks any up. Compiled with
cache=True: the first call in a fresh environment compiles (a few seconds), later ones
load. The loops release the GIL (nogil) and share nothing between calls: each allocates
its own work arrays, and the world's arrays are read-only. So lives run on several
threads at once, each on its own state objects.

The elementary functions are the project's own (elementary.py: exp, tanh, sin, cos,
hypot, compiled by elementary_jit.py), inlined, and every sum runs in one order over the
inputs, as the reference's do: the same bits on any CPU (docs/checks.md, Same numbers
everywhere).

The module-level integers the loops read (sizes, Carry.ints slots, signal, rule, mode codes)
are frozen into the compiled code, and numba's cache is keyed on this file and the
argument types only. A new state field changes the types, so it recompiles. But after
changing one of those integers where it is defined (constants.py, state.py, selector.py),
changing elementary.py or elementary_jit.py (their functions are inlined here), or
renaming or reordering state fields (a NamedTuple's numba type is its class and its
fields' types, not their names), delete the cache (__pycache__/kernel.*.nbi and .nbc)
or touch this file.

The loops read every parameter and state field by name (p.gamma, geo.scale, carry.pose),
and state.py's NamedTuples are built by keyword, so no field's order matters in the code
(test_kernel checks both).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from tdcbim.constants import ADULT_SELECTORS, CREDITS, N_INPUTS, N_PIXELS, SIGNALS
from tdcbim.model import elementary_jit as el
from tdcbim.model.selector import SELECTOR_RULES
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

INC = np.array([0, 1, 1 << 8, 1 << 16], dtype=np.int64)  # black, red, green, blue

# ChildParams.signal, the selector's childhood reward: an index into constants.SIGNALS
SIG_TD = SIGNALS.index("td")
SIG_ABS_TD = SIGNALS.index("abs_td")
SIG_REWARD = SIGNALS.index("reward")
SIG_RANDOM = SIGNALS.index("random")
# ChildParams.credit, what an expert's reward is credited for: an index into constants.CREDITS
CREDIT_DISTANCE = CREDITS.index("distance")
CREDIT_EVOLVED = CREDITS.index("evolved")

# ChildParams.rule and AdultParams.rule, the selector's actor update: an index into
# selector.SELECTOR_RULES
RULE_PICKED = SELECTOR_RULES.index("picked")
RULE_ONEHOT = SELECTOR_RULES.index("onehot")
# AdultParams.selector_mode, how the adult selector picks and learns: an index into
# constants.ADULT_SELECTORS
MODE_OPTION = ADULT_SELECTORS.index("option")

# error_model="numpy": no zero-division checks in the step loops (none of their divisors,
# 1 + exp(-v), a sum of sigmoids, 2 pi, per_cell, the window, can vanish). nogil: a loop
# releases the GIL, so lives on other threads step at the same time (experiments/workers.py).
_helper = njit(cache=True, inline="always", error_model="numpy")
_loop = njit(cache=True, error_model="numpy", nogil=True)

# ---------------------------------------------------------------- body and camera


@_helper
def _clip01(v):
    return 0.0 if v < 0.0 else (1.0 if v > 1.0 else v)


@_helper
def _sigmoid(v):
    return 1.0 / (1.0 + el.exp(-v))


@_helper
def _cells(padded, idx, x, nz, n_cells, per_cell):
    """Colour fractions of each cell into x and the indices of x's non-zero entries into
    nz (ascending, the bias last); returns the red, green and blue totals and len(nz).

    One integer per cell counts its red, green and blue samples in bytes 0, 1 and 2
    (INC maps a colour index to its increment): no data-dependent branch, no scattered
    store. Inlined with a literal per_cell, the inner loop is unrolled.
    """
    inv = 1.0 / per_cell
    tr = 0
    tg = 0
    tb = 0
    n = 0
    for c in range(n_cells):
        acc = 0
        for q in range(per_cell):
            acc += INC[padded[idx[c * per_cell + q]]]
        r = acc & 255
        g = (acc >> 8) & 255
        b = acc >> 16
        tr += r
        tg += g
        tb += b
        x[3 * c] = r * inv
        x[3 * c + 1] = g * inv
        x[3 * c + 2] = b * inv
        nz[n] = 3 * c  # appended always, kept only if non-zero: no branch
        n += r > 0
        nz[n] = 3 * c + 1
        n += g > 0
        nz[n] = 3 * c + 2
        n += b > 0
    nz[n] = N_PIXELS
    return tr, tg, tb, n + 1


@_helper
def _see(geo, pose, ct, st, x, nz, idx):
    """Camera inputs from `pose` (heading cosine ct, sine st) into x (37,) and the indices
    of its non-zero entries into nz (N_INPUTS + 1,); returns the dominant colour in view and
    the number of non-zero entries. idx is scratch for the samples' raster offsets.

    First every sample's offset in the flattened, bordered raster (a loop the compiler
    vectorises: the bordered raster needs no bounds check, and unsigned offsets need no
    negative-index wraparound), then the lookups cell by cell.
    """
    scale, fwd, left, per_cell = geo.scale, geo.fwd, geo.left, geo.per_cell
    padded, pad, stride = geo.padded, geo.pad, geo.stride
    cs = ct * scale
    ss = st * scale
    pu = pose[0] * scale + pad
    pv = pose[1] * scale + pad
    for j in range(fwd.shape[0]):
        u = pu + (fwd[j] * cs - left[j] * ss)
        v = pv + (fwd[j] * ss + left[j] * cs)
        idx[j] = np.uint32(int(v) * stride + int(u))
    n_cells = fwd.shape[0] // per_cell
    if per_cell == 9:  # the default 3 x 3 samples: a literal trip count
        tr, tg, tb, n = _cells(padded, idx, x, nz, n_cells, 9)
    else:
        tr, tg, tb, n = _cells(padded, idx, x, nz, n_cells, per_cell)
    x[N_PIXELS] = 1.0
    best = tr
    dom = 1
    if tg > best:
        best = tg
        dom = 2
    if tb > best:
        best = tb
        dom = 3
    return (dom if best > 0 else 0), n


@_loop
def see(geo, pose, x):
    """Camera inputs from `pose` into x (37,); returns the dominant colour in view."""
    idx = np.empty(geo.fwd.shape[0], dtype=np.uint32)
    nz = np.empty(N_INPUTS + 1, dtype=np.int64)
    ct, st = _heading(pose)
    return _see(geo, pose, ct, st, x, nz, idx)[0]


@_helper
def move(mo, pose, a0, a1):
    """Turn, then move along the new heading; clip to the walls (body.Body.move).

    Returns the new heading's cosine and sine, which the next step's camera reuses."""
    max_t, floor_, max_r, lo, hi = mo.max_translation, mo.speed_floor, mo.max_rotation, mo.lo, mo.hi
    a0 = _clip01(a0)
    a1 = _clip01(a1)
    th = pose[2] + (a1 - 0.5) * 2.0 * max_r
    th = th - 2.0 * math.pi * math.floor((th + math.pi) / (2.0 * math.pi))
    d = max_t * (floor_ + (1.0 - floor_) * a0)
    ct = el.cos(th)
    st = el.sin(th)
    x = pose[0] + d * ct
    y = pose[1] + d * st
    pose[0] = min(hi, max(lo, x))
    pose[1] = min(hi, max(lo, y))
    pose[2] = th
    return ct, st


@_helper
def _heading(pose):
    return el.cos(pose[2]), el.sin(pose[2])


# The inputs are sparse: most of the floor is black, so a step's 37 inputs have ~5 non-zero
# entries on average (the bias among them). Every dot product and delta-rule update below
# runs over the non-zero entries only, in ascending order. That is the same arithmetic,
# bit for bit, as the loop over all 37: a sum that starts at +0.0 and adds w * 0.0 = +-0.0
# is unchanged by it, and so is a weight updated by g * 0.0 (finite weights assumed).


@_helper
def _dot(w, x, nz, n):
    s = 0.0
    for m in range(n):
        j = nz[m]
        s += w[j] * x[j]
    return s


@_helper
def _nonzero(x, nz):
    """Indices of x's non-zero entries into nz, ascending; returns their number."""
    n = 0
    for j in range(x.shape[0]):
        if x[j] != 0.0:
            nz[n] = j
            n += 1
    return n


@_helper
def _pick(s, mix, u):
    """Normalise sigmoid outputs into probabilities, mix in uniform, roulette pick."""
    E = s.shape[0]
    tot = 0.0
    for k in range(E):
        tot += s[k]
    c = 0.0
    for k in range(E - 1):
        c += (1.0 - mix) * (s[k] / tot) + mix / E
        if u < c:
            return k
    return E - 1


@_helper
def _act(W, x, nz, n, sd, z0, z1, y, a):
    y[0] = _sigmoid(_dot(W[0], x, nz, n))
    y[1] = _sigmoid(_dot(W[1], x, nz, n))
    a[0] = _clip01(y[0] + sd * z0)
    a[1] = _clip01(y[1] + sd * z1)


@_helper
def _actor_update(W, x_prev, nz, n, y_prev, a_prev, td, lr):
    for o in range(2):
        g = lr * td * ((a_prev[o] - y_prev[o]) * y_prev[o] * (1.0 - y_prev[o]))
        for m in range(n):
            j = nz[m]
            W[o, j] += g * x_prev[j]


@_helper
def _critic_update(w, x_prev, nz, n, td, lr):
    g = lr * td
    for m in range(n):
        j = nz[m]
        w[j] += g * x_prev[j]


@_helper
def _selector_update(Ws, x_prev, nz, n, s_prev, k_prev, td, lr, rule):
    """selector.actor_update: RULE_ONEHOT updates every row towards one-hot(k_prev);
    RULE_PICKED only row k_prev, with the same arithmetic as onehot's row k_prev
    (target 1)."""
    lo, hi = (k_prev, k_prev + 1) if rule == RULE_PICKED else (0, Ws.shape[0])
    for k in range(lo, hi):
        target = 1.0 if k == k_prev else 0.0
        g = lr * td * ((target - s_prev[k]) * s_prev[k] * (1.0 - s_prev[k]))
        for m in range(n):
            j = nz[m]
            Ws[k, j] += g * x_prev[j]


@_helper
def _selector_outputs(Ws, x, nz, n, s):
    for k in range(Ws.shape[0]):
        s[k] = _sigmoid(_dot(Ws[k], x, nz, n))


@_helper
def _scratch(geo, carry):
    """A loop's work arrays: inputs x and their non-zero indices nz, actor outputs y,
    command a, selector outputs s, the camera samples' raster offsets idx, and the
    previous step's non-zero indices nz_prev with their number (from carry.x_prev)."""
    nz_prev = np.empty(N_INPUTS + 1, dtype=np.int64)
    n_prev = _nonzero(carry.x_prev, nz_prev)
    x = np.empty(N_INPUTS)
    nz = np.empty(N_INPUTS + 1, dtype=np.int64)
    idx = np.empty(geo.fwd.shape[0], dtype=np.uint32)
    return x, nz, np.empty(2), np.empty(2), np.empty(carry.s_prev.shape[0]), idx, nz_prev, n_prev


@_helper
def _remember(x, nz, n, y, a, carry, nz_prev):
    """Keep this step's inputs (and their non-zero indices), actor outputs and command for
    the next step's update; returns the number of non-zero inputs."""
    for j in range(x.shape[0]):
        carry.x_prev[j] = x[j]
    for m in range(n):
        nz_prev[m] = nz[m]
    carry.y_prev[0] = y[0]
    carry.y_prev[1] = y[1]
    carry.a_prev[0] = a[0]
    carry.a_prev[1] = a[1]
    return n


@_helper
def _end_trial(geo, carry, rec, w, r, start, x, nz, idx):
    """A trial ends (target reached or timed out): count it, go back to the sub-task's
    start and see from there; the next step has no previous state to learn from.
    Returns the heading's cosine and sine, the dominant colour and len(nz)."""
    rec.rewards[w] += r
    rec.trials[w] += 1.0
    carry.pose[0] = start[0]
    carry.pose[1] = start[1]
    carry.pose[2] = start[2]
    carry.ints[HAS_PREV] = 0
    carry.ints[TRIAL_STEPS] = 0
    ct, st = _heading(carry.pose)
    dom, n = _see(geo, carry.pose, ct, st, x, nz, idx)
    return ct, st, dom, n


# ---------------------------------------------------------------- childhood


NO_NOISE = np.empty(0)  # q where no reinforcer is noise (p.noise = -1): never read
NO_SPEED = np.empty(0)  # speed where the credit is not `evolved`: never read


def childhood(
    world: World,
    brain: Brain,
    carry: Carry,
    rec: ChildRecord,
    p: ChildParams,
    u: np.ndarray,
    z: np.ndarray,
    t0: int,
    q: np.ndarray | None = None,
    speed: np.ndarray | None = None,
) -> None:
    """len(u) childhood steps from global step t0, in place on brain, carry and rec (reference.childhood;
    q: the noise reinforcer's rewards, speed: the reinforcers' speed factors, as there)."""
    q = NO_NOISE if q is None else q
    _childhood(world.geo, world.motion, brain, carry, rec, p, u, z, q, NO_SPEED if speed is None else speed, t0)


# The loops read carry and rec by attribute, as the reference does, but bind the brain's
# arrays to locals before the step loop: with brain.Wc[e] and the like inside it, numba's
# childhood ran ~8% slower (measured; not a matter of reference counts). They bind the
# parameters they read (p, and geo and mo in _see and move) to locals the same way, by
# name, so no field's order matters: with p.gamma and the like inside the step loop,
# the three loops ran about 15% slower (measured 2026-12-25, issue 36).
@_loop
def _childhood(geo, mo, brain, carry, rec, p, u, z, q, speed, t0):
    """The childhood loop (childhood), on the world's geometry and motion."""
    gamma, sd, window, signal, rule, noise, credit = p.gamma, p.sd, p.window, p.signal, p.rule, p.noise, p.credit
    lr_ec, lr_ea, lr_sc, lr_sa = p.lr_ec, p.lr_ea, p.lr_sc, p.lr_sa
    floor_ = mo.speed_floor  # the speed floor: a step's translation is max * (floor + (1 - floor) a0)
    Wa, Wc, G, Ws, Vs = brain.Wa, brain.Wc, brain.G, brain.Ws, brain.Vs  # locals: see the note above
    x, nz, y, a, s, idx, nz_prev, n_prev = _scratch(geo, carry)
    ct, st = _heading(carry.pose)
    mix = 1.0 if signal == SIG_RANDOM else p.mix  # a random selector: uniform picks, no learning
    for i in range(u.shape[0]):
        w = (t0 + i) // window
        dom, n = _see(geo, carry.pose, ct, st, x, nz, idx)
        if carry.ints[HAS_PREV]:
            e = carry.ints[PREV_EXPERT]
            r = q[i] if e == noise else el.tanh(_dot(G[e], x, nz, n))
            if credit == CREDIT_DISTANCE and e != noise:
                r *= floor_ + (1.0 - floor_) * carry.a_prev[0]  # the speed share of the step that led here
            elif credit == CREDIT_EVOLVED and e != noise:  # 1 - f + f x that share, f evolved
                r *= (1.0 - speed[e]) + speed[e] * (floor_ + (1.0 - floor_) * carry.a_prev[0])
            td_e = (r + gamma * _dot(Wc[e], x, nz, n)) - _dot(Wc[e], carry.x_prev, nz_prev, n_prev)  # eq. 1
            _critic_update(Wc[e], carry.x_prev, nz_prev, n_prev, td_e, lr_ec)
            _actor_update(Wa[e], carry.x_prev, nz_prev, n_prev, carry.y_prev, carry.a_prev, td_e, lr_ea)
            if signal == SIG_TD:
                rho = td_e  # eq. 3: the selector is rewarded by the expert's TD error
            elif signal == SIG_ABS_TD:
                rho = abs(td_e)
            elif signal == SIG_REWARD:
                rho = r
            else:
                rho = 0.0
            if signal != SIG_RANDOM:
                td = (rho + gamma * _dot(Vs, x, nz, n)) - _dot(Vs, carry.x_prev, nz_prev, n_prev)  # eq. 3
                _critic_update(Vs, carry.x_prev, nz_prev, n_prev, td, lr_sc)
                _selector_update(Ws, carry.x_prev, nz_prev, n_prev, carry.s_prev, e, td, lr_sa, rule)
            rec.td_sum[w, e] += td_e
            rec.r_sum[w, e] += r
            rec.rho_sum[w] += rho
            c = carry.ints[PREV_COLOUR]  # the colour in view when e acted
            rec.td_colour[w, c, e] += td_e
            rec.r_colour[w, c, e] += r
        _selector_outputs(Ws, x, nz, n, s)
        k = _pick(s, mix, u[i])
        rec.picks[w, dom, k] += 1.0
        _act(Wa[k], x, nz, n, sd, z[i, 0], z[i, 1], y, a)
        ct, st = move(mo, carry.pose, a[0], a[1])
        n_prev = _remember(x, nz, n, y, a, carry, nz_prev)
        for k2 in range(s.shape[0]):
            carry.s_prev[k2] = s[k2]
        carry.ints[PREV_EXPERT] = k
        carry.ints[HAS_PREV] = 1
        carry.ints[PREV_COLOUR] = dom


# ---------------------------------------------------------------- adulthood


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
) -> None:
    """len(u) steps of one adult sub-task, in place on brain.Ws, brain.Vs, carry and rec (reference.adulthood)."""
    _adulthood(world.geo, world.motion, brain, carry, rec, p, start, u, z, t0)


@_loop
def _adulthood(geo, mo, brain, carry, rec, p, start, u, z, t0):
    """The adult sub-task loop (adulthood), on the world's geometry and motion. `option`
    (reference.adulthood): a decision where the colour in view changes or a trial starts,
    and one SMDP update when an option ends; the step rule's path is the same without it."""
    gamma, lr_c, lr_a, sd, window, rule = p.gamma, p.lr_c, p.lr_a, p.sd, p.window, p.rule
    tx, ty, radius, timeout, forced, greedy = p.tx, p.ty, p.radius, p.timeout, p.forced, p.greedy
    option = p.selector_mode == MODE_OPTION and forced < 0  # forced: the step rule's path
    Wa, Ws, Vs = brain.Wa, brain.Ws, brain.Vs  # locals: see the note above
    x, nz, y, a, s, idx, nz_prev, n_prev = _scratch(geo, carry)
    ct, st = _heading(carry.pose)
    for i in range(u.shape[0]):
        w = (t0 + i) // window
        dom, n = _see(geo, carry.pose, ct, st, x, nz, idx)
        decide = True  # the step rule decides at every step
        if carry.ints[HAS_PREV]:
            e = carry.ints[PREV_EXPERT]
            reached = el.hypot(carry.pose[0] - tx, carry.pose[1] - ty) < radius
            rho = 1.0 if reached else 0.0  # eq. 2
            ends = reached or carry.ints[TRIAL_STEPS] >= timeout
            if option:
                decide = ends or dom != carry.ints[PREV_COLOUR]  # the option ends
            if decide:
                v_now = 0.0 if reached else _dot(Vs, x, nz, n)
                r, g = rho, gamma
                if option:  # over the option's tau steps: carry.discount is gamma^(tau - 1)
                    r, g = carry.discount[0] * rho, carry.discount[0] * gamma
                td = (r + g * v_now) - _dot(Vs, carry.x_prev, nz_prev, n_prev)  # eq. 2
                _critic_update(Vs, carry.x_prev, nz_prev, n_prev, td, lr_c)
                _selector_update(Ws, carry.x_prev, nz_prev, n_prev, carry.s_prev, e, td, lr_a, rule)
            if ends:
                ct, st, dom, n = _end_trial(geo, carry, rec, w, rho, start, x, nz, idx)
        if decide:
            _selector_outputs(Ws, x, nz, n, s)
            k = forced if forced >= 0 else (np.argmax(s) if greedy else _pick(s, 0.0, u[i]))
        else:  # the option goes on: its pick acts
            k = carry.ints[PREV_EXPERT]
        rec.picks[w, dom, k] += 1.0
        _act(Wa[k], x, nz, n, sd, z[i, 0], z[i, 1], y, a)
        ct, st = move(mo, carry.pose, a[0], a[1])
        if decide:
            n_prev = _remember(x, nz, n, y, a, carry, nz_prev)
            for k2 in range(s.shape[0]):
                carry.s_prev[k2] = s[k2]
            carry.ints[PREV_EXPERT] = k
            carry.ints[HAS_PREV] = 1
            if option:
                carry.ints[PREV_COLOUR] = dom
                carry.discount[0] = 1.0
        else:
            carry.discount[0] *= gamma  # the next step's gamma^(tau - 1): one multiplication a step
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
    """len(z) steps of the flat learner on one sub-task, in place on Wa, Wc, carry and rec (reference.flat)."""
    _flat(world.geo, world.motion, Wa, Wc, carry, rec, p, start, z, t0)


@_loop
def _flat(geo, mo, Wa, Wc, carry, rec, p, start, z, t0):
    """The flat learner's loop (flat), on the world's geometry and motion; it has no
    selector, so p's rule, forced and greedy go unread."""
    gamma, lr_c, lr_a, sd, window = p.gamma, p.lr_c, p.lr_a, p.sd, p.window
    tx, ty, radius, timeout = p.tx, p.ty, p.radius, p.timeout
    x, nz, y, a, _, idx, nz_prev, n_prev = _scratch(geo, carry)
    ct, st = _heading(carry.pose)
    for i in range(z.shape[0]):
        w = (t0 + i) // window
        dom, n = _see(geo, carry.pose, ct, st, x, nz, idx)
        if carry.ints[HAS_PREV]:
            reached = el.hypot(carry.pose[0] - tx, carry.pose[1] - ty) < radius
            r = 1.0 if reached else 0.0
            v_now = 0.0 if reached else _dot(Wc, x, nz, n)
            td = (r + gamma * v_now) - _dot(Wc, carry.x_prev, nz_prev, n_prev)
            _critic_update(Wc, carry.x_prev, nz_prev, n_prev, td, lr_c)
            _actor_update(Wa, carry.x_prev, nz_prev, n_prev, carry.y_prev, carry.a_prev, td, lr_a)
            if reached or carry.ints[TRIAL_STEPS] >= timeout:
                ct, st, dom, n = _end_trial(geo, carry, rec, w, r, start, x, nz, idx)
        rec.picks[w, dom, 0] += 1.0
        _act(Wa, x, nz, n, sd, z[i, 0], z[i, 1], y, a)
        ct, st = move(mo, carry.pose, a[0], a[1])
        n_prev = _remember(x, nz, n, y, a, carry, nz_prev)
        carry.ints[HAS_PREV] = 1
        carry.ints[TRIAL_STEPS] += 1

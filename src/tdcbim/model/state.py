"""What a life carries from step to step: weights, the one-step memory, and records.

Both step implementations (the numpy reference and the numba kernel) read and write
exactly these arrays, so a test can run one, then the other, from the same state. Each
object is a NamedTuple of arrays, which numba takes whole: a new field is one edit here.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from tdcbim.constants import N_COLOURS, N_INPUTS


class Brain(NamedTuple):
    """All weights: E experts (actor, critic, reinforcer) and the selector."""

    Wa: np.ndarray  # (E, 2, 37) expert actors
    Wc: np.ndarray  # (E, 37) expert critics
    G: np.ndarray  # (E, 37) reinforcers (evolved, never learned)
    Ws: np.ndarray  # (E, 37) selector actor
    Vs: np.ndarray  # (37,) selector critic

    @property
    def n_experts(self) -> int:
        return self.Wa.shape[0]

    @classmethod
    def random(cls, n_experts: int, w: float, rng: np.random.Generator) -> Brain:
        """Learners from U[-w, w]; reinforcers zero until a genome sets them."""
        E, n = n_experts, N_INPUTS
        return cls(
            Wa=rng.uniform(-w, w, (E, 2, n)),
            Wc=rng.uniform(-w, w, (E, n)),
            G=np.zeros((E, n)),
            Ws=rng.uniform(-w, w, (E, n)),
            Vs=rng.uniform(-w, w, n),
        )

    def copy(self) -> Brain:
        return Brain(*(a.copy() for a in self))


# The slots of Carry.ints, named once for both implementations (the kernel's compiled
# loops read them as constants).
PREV_EXPERT = 0  # the expert picked at t - 1
HAS_PREV = 1  # 1 if there is a t - 1 to learn from (0 at a life's or a trial's first step)
TRIAL_STEPS = 2  # steps in the current trial (adulthood)
PREV_COLOUR = 3  # the colour that dominated the view at t - 1 (childhood, adult options; 0 at a life's start)
N_INTS = 4


class Carry(NamedTuple):
    """The one-step memory: what was seen, picked and done at t - 1.

    The option-style adult selector (learning.adult_selector option, AdultParams.selector_mode)
    keeps a pick until the colour in view changes. There "t - 1" is the step of the option's
    decision: x_prev, y_prev, a_prev, s_prev, PREV_EXPERT and PREV_COLOUR are that step's,
    HAS_PREV is 1 while an option is held, and `discount` is its running discount. The
    experts do not learn in adulthood, so nothing reads the last step's y and a there."""

    pose: np.ndarray  # (3,) x, y (m), heading (rad)
    x_prev: np.ndarray  # (37,) inputs at t - 1
    y_prev: np.ndarray  # (2,) actor outputs at t - 1
    a_prev: np.ndarray  # (2,) executed command at t - 1
    s_prev: np.ndarray  # (E,) selector sigmoid outputs at t - 1
    ints: np.ndarray  # (N_INTS,) int64: PREV_EXPERT, HAS_PREV (0/1), TRIAL_STEPS, PREV_COLOUR
    discount: np.ndarray  # (1,) the held option's gamma^(tau - 1), tau its steps from the decision to the next step

    @classmethod
    def start(cls, pose, n_experts: int) -> Carry:
        return cls(
            pose=np.asarray(pose, dtype=np.float64).copy(),
            x_prev=np.zeros(N_INPUTS),
            y_prev=np.zeros(2),
            a_prev=np.zeros(2),
            s_prev=np.zeros(n_experts),
            ints=np.zeros(N_INTS, dtype=np.int64),
            discount=np.ones(1),
        )

    def copy(self) -> Carry:
        return Carry(*(a.copy() for a in self))


class ChildRecord(NamedTuple):
    """Per window of childhood: who was picked on which colour, TD errors, rewards.

    A learning step of expert e is the step after e acted: its transition's TD error and
    reward are summed into the window of that step; td_colour and r_colour split the same
    sums by the colour that dominated the view when e acted (at t - 1)."""

    picks: np.ndarray  # (W, 4, E) picks of each expert by dominant colour in view
    td_sum: np.ndarray  # (W, E) sum of each expert's TD error (eq. 1) when it acted
    r_sum: np.ndarray  # (W, E) sum of each expert's reinforcer reward when it acted
    rho_sum: np.ndarray  # (W,) sum of the selector's reward (eq. 3)
    td_colour: np.ndarray  # (W, 4, E) td_sum split by the colour in view when the expert acted
    r_colour: np.ndarray  # (W, 4, E) r_sum split the same way

    @classmethod
    def empty(cls, n_windows: int, n_experts: int) -> ChildRecord:
        W, E = n_windows, n_experts
        by_colour = (W, N_COLOURS, E)
        return cls(
            picks=np.zeros(by_colour),
            td_sum=np.zeros((W, E)),
            r_sum=np.zeros((W, E)),
            rho_sum=np.zeros(W),
            td_colour=np.zeros(by_colour),
            r_colour=np.zeros(by_colour),
        )


class AdultRecord(NamedTuple):
    """Per window of one adult sub-task: rewards, ended trials and picks by colour."""

    rewards: np.ndarray  # (W,) targets reached
    trials: np.ndarray  # (W,) trials ended (reached or timed out)
    picks: np.ndarray  # (W, 4, E)

    @classmethod
    def empty(cls, n_windows: int, n_experts: int) -> AdultRecord:
        W = n_windows
        return cls(rewards=np.zeros(W), trials=np.zeros(W), picks=np.zeros((W, N_COLOURS, n_experts)))


class Geometry(NamedTuple):
    """Floor raster and camera samples, as plain arrays for the kernels.

    The kernel looks the floor up in `padded`: the raster with a black border of `pad`
    pixels, wide enough that no camera sample of a robot inside the walls falls off it,
    so the lookup needs no bounds check.
    """

    floor: np.ndarray  # (n, n) uint8 colour indices (row = y, column = x)
    scale: float  # raster pixels per metre
    fwd: np.ndarray  # (S,) sample forward offsets (m), cell by cell
    left: np.ndarray  # (S,) sample left offsets (m)
    cell: np.ndarray  # (S,) int64 camera cell of each sample
    per_cell: int  # samples per cell
    padded: np.ndarray  # ((n + 2 pad)^2,) uint8, the bordered raster, flattened
    pad: int  # border width (pixels)
    stride: int  # n + 2 pad


class Motion(NamedTuple):
    """Kinematic constants (see body.py)."""

    max_translation: float  # m per step
    speed_floor: float  # fraction of max translation at a0 = 0
    max_rotation: float  # rad per step
    lo: float  # lowest coordinate of the robot centre (m)
    hi: float  # highest coordinate of the robot centre (m)


class ChildParams(NamedTuple):
    gamma: float
    lr_ec: float  # expert critic
    lr_ea: float  # expert actor
    sd: float  # expert exploration noise
    lr_sc: float  # selector critic
    lr_sa: float  # selector actor
    mix: float  # uniform share of the pick
    signal: int  # index into constants.SIGNALS
    window: int
    rule: int  # selector actor rule: index into selector.SELECTOR_RULES
    noise: int = -1  # the expert whose reinforcer is noise (reward q_t, drawn apart; see life.py), -1: none
    credit: int = 0  # index into constants.CREDITS: 1 scales a reinforcer's reward by the last step's speed share


class AdultParams(NamedTuple):
    gamma: float
    lr_c: float  # critic (selector, or the flat learner's)
    lr_a: float  # actor (selector, or the flat learner's)
    sd: float  # exploration noise of the acting actor
    tx: float  # target centre (m)
    ty: float
    radius: float  # target radius (m)
    timeout: int  # steps per trial before it is cut
    window: int
    rule: int  # selector actor rule: index into selector.SELECTOR_RULES (the flat learner ignores it)
    forced: int = -1  # the expert that acts every step, whatever the selector says (life.py), -1: the selector picks
    greedy: int = 0  # 1: the selector's largest output acts (ties: the first), its u unused; 0: a roulette pick
    selector_mode: int = 0  # learning.adult_selector: an index into constants.ADULT_SELECTORS (flat: unread)

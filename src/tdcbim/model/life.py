"""One life: a childhood (experts and selector learn, TD-CB-IM) and an adulthood of six
sub-tasks (experts frozen, the selector re-learns each from random weights), and its
fitness, for each genome kind, plus the flat-learner baseline.

Conditions (what the genome holds; genes are plain weights):
    reinforcers       the E reinforcers (E x 37): childhood, then adult learning
    experts           the E expert actors (E x 2 x 37): no childhood; selector learns
    experts_selector  the expert actors and one selector actor per sub-task
                      (E x 2 x 37 + 6 x E x 37): nothing learns (RECON: one selector per
                      sub-task, as one memoryless selector cannot serve six tasks)
    flat              no genome: one expert-like actor-critic learns each sub-task
                      from scratch with the extrinsic reward (Figure 3b's baseline)

Fitness: the mean over the six sub-tasks of the normalised number of rewards received
during the adult learning time: rewards / (oracle rewards per step * steps).

Randomness: SeedSequence(seed) spawns one stream for the initial weights, one for the
childhood and one per sub-task; each stream is drawn in blocks of BLOCK steps (a uniform
for the pick, then two normals for exploration), so a life is the same for a seed
whatever runs it. A life with a noise reinforcer (`noise_expert`, not in the paper: the
unlearnable skill of docs/model.md) draws that expert's reward, a fresh U[-1, 1] number
every childhood step, from a stream of its own (spawn key NOISE_STREAM, after the others),
so every other random number of the life is the one it would be without it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from tdcbim.config import Config
from tdcbim.constants import ADULT_SELECTORS, CREDITS, N_INPUTS, N_TASKS, SIGNALS
from tdcbim.model import kernel, reference
from tdcbim.model.normal import standard_normal
from tdcbim.model.selector import SELECTOR_RULES
from tdcbim.model.state import AdultParams, AdultRecord, Brain, Carry, ChildParams, ChildRecord
from tdcbim.model.world import World

CONDITIONS = ("reinforcers", "experts", "experts_selector", "flat")
BLOCK = 1 << 16  # steps of random numbers drawn at a time
NOISE_STREAM = 2 + N_TASKS  # spawn key of a noise reinforcer's rewards: the child after the life's own streams


def genome_size(condition: str, n_experts: int, credit: str = "view") -> int:
    """Genes of a `condition` genome; with life.reinforcer_credit `evolved`, a reinforcers
    genome has one more gene per reinforcer, its speed factor (speed_factors)."""
    E, n = n_experts, N_INPUTS
    speed = E if condition == "reinforcers" and credit == "evolved" else 0
    return {
        "reinforcers": E * n + speed,
        "experts": E * 2 * n,
        "experts_selector": E * 2 * n + N_TASKS * E * n,
        "flat": 0,
    }[condition]


def genes(condition: str, cfg: Config) -> int:
    """genome_size for cfg's experts and reinforcer credit."""
    return genome_size(condition, cfg.life.n_experts, cfg.life.reinforcer_credit)


def speed_factors(genes: np.ndarray) -> np.ndarray:
    """Each reinforcer's speed factor f = clip(0.5 + 0.5 gene, 0, 1) from its speed gene
    (RECON): genes U[-1, 1] give f U[0, 1]; f = 0 is the reward per view, 1 per distance."""
    return np.clip(0.5 + 0.5 * np.asarray(genes, dtype=np.float64), 0.0, 1.0)


@dataclass
class LifeResult:
    condition: str
    seed: int
    fitness: float
    performance: np.ndarray  # (6,) normalised rewards per sub-task
    child: ChildRecord | None
    adult: list[AdultRecord]
    brain: Brain | None = field(default=None, repr=False)  # weights at the end of childhood

    def to_json(self) -> dict:
        return {
            "condition": self.condition,
            "seed": self.seed,
            "fitness": self.fitness,
            "performance": [float(v) for v in self.performance],
        }


def _blocks(rng: np.random.Generator, n: int):
    """(t0, u, z) blocks of random numbers for n steps."""
    for t0 in range(0, n, BLOCK):
        m = min(BLOCK, n - t0)
        yield t0, rng.random(m), standard_normal(rng, (m, 2))


def _pieces(t0: int, n: int, spans):
    """Cut steps [t0, t0 + n) at the edges of the traced `spans` ((lo, hi) pairs):
    yields (a, b, traced) offsets into the block."""
    cuts = sorted({0, n, *(min(max(e - t0, 0), n) for span in spans for e in span)})
    for a, b in zip(cuts, cuts[1:]):
        if b > a:
            yield a, b, any(lo <= t0 + a < hi for lo, hi in spans)


def n_windows(steps: int, window: int) -> int:
    return max(1, math.ceil(steps / window))


def _impl(traced: bool, callback):
    """The implementation and its keywords for a piece of steps: the reference (calling
    `callback` every step) for traced steps, the kernel for the rest."""
    return (reference, {"trace": callback}) if traced else (kernel, {})


def child_params(cfg: Config, signal: str) -> ChildParams:
    """Childhood parameters from cfg, with the selector rewarded by `signal` (one of SIGNALS)."""
    L = cfg.learning
    return ChildParams(
        gamma=L.gamma,
        lr_ec=L.expert_critic_lr,
        lr_ea=L.expert_actor_lr,
        sd=L.expert_noise_child,
        lr_sc=L.selector_critic_lr,
        lr_sa=L.selector_actor_lr_child,
        mix=L.uniform_mix,
        signal=SIGNALS.index(signal),
        window=cfg.life.window,
        rule=SELECTOR_RULES.index(L.selector_rule),
        credit=CREDITS.index(cfg.life.reinforcer_credit),
    )


def adult_params(world: World, k: int, lr_c: float, lr_a: float, sd: float) -> AdultParams:
    """Sub-task k's parameters, with the acting learner's rates and exploration noise."""
    cfg = world.cfg
    tx, ty = world.tasks[k].target
    return AdultParams(
        gamma=cfg.learning.gamma,
        lr_c=lr_c,
        lr_a=lr_a,
        sd=sd,
        tx=tx,
        ty=ty,
        radius=cfg.arena.target_radius,
        timeout=cfg.life.trial_timeout,
        window=cfg.life.window,
        rule=SELECTOR_RULES.index(cfg.learning.selector_rule),
    )


def run_childhood(
    world: World, brain: Brain, rng: np.random.Generator, steps: int, pose=None, trace=None, noise=None, speed=None
) -> tuple[ChildRecord, Carry]:
    """A childhood of `steps` steps from a random pose (in place on brain).

    `trace` = (spans, callback): the steps in the spans ((lo, hi) pairs) run in the
    reference implementation, which calls callback every step (see reference.py); the
    rest run in the kernel. The random numbers are the same either way.
    `noise` = (expert, generator): that expert's reinforcer is noise, its reward at each
    step a fresh U[-1, 1] number from the generator (drawn block by block, after u and z).
    `speed`: with life.reinforcer_credit `evolved`, each reinforcer's speed factor (E,)."""
    cfg = world.cfg
    if pose is None:
        lo, hi = world.motion.lo, world.motion.hi
        pose = (rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(-math.pi, math.pi))
    carry = Carry.start(pose, brain.n_experts)
    rec = ChildRecord.empty(n_windows(steps, cfg.life.window), brain.n_experts)
    p = child_params(cfg, cfg.life.childhood_signal)
    if noise is not None:
        p = p._replace(noise=noise[0])
    spans, callback = trace or ((), None)
    for t0, u, z in _blocks(rng, steps):
        q = None if noise is None else noise[1].uniform(-1.0, 1.0, len(u))
        for a, b, traced in _pieces(t0, len(u), spans):
            impl, kw = _impl(traced, callback)
            impl.childhood(
                world, brain, carry, rec, p, u[a:b], z[a:b], t0 + a, q=None if q is None else q[a:b], speed=speed, **kw
            )
    return rec, carry


def run_subtask(
    world: World,
    brain: Brain,
    k: int,
    rng: np.random.Generator,
    steps: int,
    learn: bool = True,
    selector: np.ndarray | None = None,
    trace=None,
    forced: int | None = None,
    greedy: bool = False,
    keep: np.ndarray | None = None,
) -> AdultRecord:
    """Adult sub-task k with frozen experts. The selector restarts from random weights
    and learns (eq. 2), or, given `selector` weights, acts without learning.
    `forced` = j: expert j acts every step and the selector does not learn; its weights
    and the exploration noise are drawn as without it, so only the pick differs.
    `greedy`: the selector's largest output acts instead of a roulette pick (a read-out,
    not the paper's pick). `keep`: an (E, N_INPUTS) array that gets the selector's weights
    as they are at the end. `trace`: as for run_childhood. learning.adult_selector sets
    how the selector picks and learns (every step, or `option`: reference.adulthood),
    whether it learns or not; a forced expert acts every step either way."""
    cfg = world.cfg
    L = cfg.learning
    E = brain.n_experts
    w = L.init_weight
    Ws = rng.uniform(-w, w, (E, N_INPUTS)) if selector is None else np.array(selector, dtype=float)
    Vs = rng.uniform(-w, w, N_INPUTS)
    learns = learn and forced is None
    lr_c, lr_a = (L.selector_critic_lr_adult, L.selector_actor_lr_adult) if learns else (0.0, 0.0)
    p = adult_params(world, k, lr_c, lr_a, L.expert_noise_adult)
    p = p._replace(selector_mode=ADULT_SELECTORS.index(L.adult_selector))  # the hierarchy's only
    if forced is not None:
        p = p._replace(forced=forced)
    if greedy:
        p = p._replace(greedy=1)
    start = np.array(world.tasks[k].start, dtype=float)
    carry = Carry.start(start, E)
    rec = AdultRecord.empty(n_windows(steps, cfg.life.window), E)
    spans, callback = trace or ((), None)
    adult_brain = brain._replace(Ws=Ws, Vs=Vs)  # this sub-task's selector, the frozen experts
    for t0, u, z in _blocks(rng, steps):
        for a, b, traced in _pieces(t0, len(u), spans):
            impl, kw = _impl(traced, callback)
            impl.adulthood(world, adult_brain, carry, rec, p, start, u[a:b], z[a:b], t0 + a, **kw)
    if keep is not None:
        keep[:] = adult_brain.Ws
    return rec


def run_flat(world: World, k: int, rng: np.random.Generator, steps: int) -> AdultRecord:
    """The flat learner on sub-task k, from random weights."""
    cfg = world.cfg
    L = cfg.learning
    w = L.init_weight
    Wa = rng.uniform(-w, w, (2, N_INPUTS))
    Wc = rng.uniform(-w, w, N_INPUTS)
    p = adult_params(world, k, L.flat_critic_lr, L.flat_actor_lr, L.flat_noise)
    start = np.array(world.tasks[k].start, dtype=float)
    carry = Carry.start(start, 1)
    rec = AdultRecord.empty(n_windows(steps, cfg.life.window), 1)
    for t0, _, z in _blocks(rng, steps):
        kernel.flat(world, Wa, Wc, carry, rec, p, start, z, t0)
    return rec


def random_genome(condition: str, cfg: Config, rng: np.random.Generator) -> np.ndarray:
    """Genes drawn from U[-1, 1] (RECON), as a first GA generation does."""
    return rng.uniform(-1.0, 1.0, genes(condition, cfg))


def live(
    condition: str,
    genome: np.ndarray | None,
    seed: int,
    cfg: Config,
    trace_child=None,
    trace_task=None,
    noise_expert: int | None = None,
    forced_expert: int | None = None,
) -> LifeResult:
    """One whole life of `condition` with `genome`, from `seed`; returns its fitness.

    Tracing (traces.py): trace_child = (spans, callback) for the childhood, trace_task =
    a function k -> (spans, callback) for sub-task k; see run_childhood. `noise_expert`
    (reinforcers only): that expert's reinforcer is noise instead of its genes, a fresh
    U[-1, 1] reward every childhood step from the life's NOISE_STREAM. `forced_expert` = j
    (not flat): expert j alone acts in every sub-task (run_subtask's `forced`)."""
    if forced_expert is not None and not (condition != "flat" and 0 <= forced_expert < cfg.life.n_experts):
        raise ValueError(f"forced_expert {forced_expert}: the expert forced is one of the life's experts (not flat)")
    return _adulthood(_grow(condition, genome, seed, cfg, trace_child, noise_expert), forced_expert, trace_task)


def live_alone(
    condition: str, genome: np.ndarray, seed: int, cfg: Config, selectors=(), steps: int = 0
) -> tuple[LifeResult, list[LifeResult], np.ndarray]:
    """The life of `live` and, after the same childhood, its adulthood with each expert
    alone (forced_expert j = 0..E-1), then each fixed selector of `selectors` (weights
    (E, N_INPUTS); it picks and never learns) on every sub-task for `steps` steps, on the
    sub-task's own random stream: (the hierarchy's life, one life per expert, the fixed
    selectors' performance, shape (len(selectors), 6))."""
    if condition == "flat":
        raise ValueError("flat: has no experts to force")
    young = _grow(condition, genome, seed, cfg)
    whole, alone = _adulthood(young), [_adulthood(young, j) for j in range(cfg.life.n_experts)]
    fixed = np.array([[_fixed(young, k, W, steps) for k in range(N_TASKS)] for W in selectors]).reshape(-1, N_TASKS)
    return whole, alone, fixed


def live_readout(
    condition: str, genome: np.ndarray, seed: int, cfg: Config, steps: int
) -> tuple[LifeResult, np.ndarray]:
    """The life of `live` and a read-out of what its adult selectors learned: per sub-task,
    the selector's weights at the end of the sub-task, frozen, acting `steps` steps on the
    sub-task's own random stream (as live_alone's fixed selectors), first with the paper's
    roulette pick, then greedily (its largest output acts): (the life, performance of
    shape (2, 6), row 0 roulette, row 1 greedy)."""
    if condition not in ("reinforcers", "experts"):
        raise ValueError(f"{condition}: only a selector that learns in adulthood has a read-out (reinforcers, experts)")
    young = _grow(condition, genome, seed, cfg)
    learned = [np.empty((cfg.life.n_experts, N_INPUTS)) for _ in range(N_TASKS)]
    whole = _adulthood(young, keep=learned)
    out = np.array([[_fixed(young, k, W, steps, greedy) for k, W in enumerate(learned)] for greedy in (False, True)])
    return whole, out


def live_cells(
    condition: str, genome: np.ndarray, seed: int, cfg: Config, cells: list[World]
) -> tuple[list[LifeResult], list[LifeResult]]:
    """After the childhood of `live`, the adult phase in each world of `cells` (built once
    by the caller from cfg with only the adult selector's keys changed), then each expert
    alone (forced to act every step, as live_alone): (one life per cell, one life per
    expert)."""
    if condition not in ("reinforcers", "experts"):
        raise ValueError(f"{condition}: only a selector that learns in adulthood has cells (reinforcers, experts)")
    young = _grow(condition, genome, seed, cfg)
    lives = [_adulthood(dataclasses.replace(young, world=world)) for world in cells]
    return lives, [_adulthood(young, j) for j in range(cfg.life.n_experts)]


def _fixed(young: _Young, k: int, selector: np.ndarray, steps: int, greedy: bool = False) -> float:
    """Performance on sub-task k of a grown life's experts under a fixed `selector`
    (`greedy`: its largest output acts, else a roulette pick)."""
    rng = np.random.default_rng(young.streams[k])
    rec = run_subtask(young.world, young.brain, k, rng, steps, learn=False, selector=selector, greedy=greedy)
    return float(rec.rewards.sum() / (young.world.rates[k] * steps))


@dataclass
class _Young:
    """A life at the end of its childhood: what its adulthood starts from."""

    condition: str
    seed: int
    world: World
    brain: Brain
    child: ChildRecord | None
    selectors: list  # per sub-task: the evolved selector's weights, or None (it learns)
    streams: list  # per sub-task: its SeedSequence


def _grow(condition, genome, seed, cfg, trace_child=None, noise_expert=None) -> _Young:
    """A life up to its adulthood: the initial weights, the genome and the childhood."""
    if condition not in CONDITIONS:
        raise ValueError(f"unknown condition {condition!r} (allowed: {', '.join(CONDITIONS)})")
    if noise_expert is not None and not (condition == "reinforcers" and 0 <= noise_expert < cfg.life.n_experts):
        raise ValueError(f"noise_expert {noise_expert}: a noise reinforcer is one of the reinforcers' experts")
    world = World.build(cfg)
    E = cfg.life.n_experts
    genome = np.zeros(0) if genome is None else np.asarray(genome, dtype=np.float64)
    if genome.shape != (genes(condition, cfg),):
        raise ValueError(f"a {condition} genome has {genes(condition, cfg)} genes, got shape {genome.shape}")
    s_init, s_child, *s_tasks = np.random.SeedSequence(seed).spawn(2 + N_TASKS)
    brain = Brain.random(E, cfg.learning.init_weight, np.random.default_rng(s_init))
    n_actor = E * 2 * N_INPUTS
    child = None
    selectors = [None] * N_TASKS
    if condition == "reinforcers":
        brain.G[:] = genome[: E * N_INPUTS].reshape(E, N_INPUTS)
        speed = speed_factors(genome[E * N_INPUTS :]) if cfg.life.reinforcer_credit == "evolved" else None
        noise = None
        if noise_expert is not None:
            stream = np.random.SeedSequence(seed, spawn_key=(NOISE_STREAM,))
            noise = (noise_expert, np.random.default_rng(stream))
        child, _ = run_childhood(
            world,
            brain,
            np.random.default_rng(s_child),
            cfg.life.childhood_steps,
            trace=trace_child,
            noise=noise,
            speed=speed,
        )
    elif condition in ("experts", "experts_selector"):
        brain.Wa[:] = genome[:n_actor].reshape(E, 2, N_INPUTS)
        if condition == "experts_selector":
            selectors = list(genome[n_actor:].reshape(N_TASKS, E, N_INPUTS))
    return _Young(condition, seed, world, brain, child, selectors, s_tasks)


def _adulthood(young: _Young, forced: int | None = None, trace_task=None, keep=None) -> LifeResult:
    """The six adult sub-tasks of a life grown by _grow (`forced`: run_subtask's; `keep`:
    six arrays for run_subtask's `keep`, one per sub-task); the brain is left as it was
    (the adult phase writes only its own selector)."""
    world, brain, condition = young.world, young.brain, young.condition
    steps = world.cfg.life.adult_steps
    adult = []
    for k in range(N_TASKS):
        rng = np.random.default_rng(young.streams[k])
        if condition == "flat":
            adult.append(run_flat(world, k, rng, steps))
        else:
            learn = condition != "experts_selector"
            adult.append(
                run_subtask(
                    world,
                    brain,
                    k,
                    rng,
                    steps,
                    learn=learn,
                    selector=young.selectors[k],
                    trace=trace_task(k) if trace_task else None,
                    forced=forced,
                    keep=None if keep is None else keep[k],
                )
            )
    perf = np.array([rec.rewards.sum() / (world.rates[k] * steps) for k, rec in enumerate(adult)])
    return LifeResult(condition, young.seed, float(perf.mean()), perf, young.child, adult, brain)

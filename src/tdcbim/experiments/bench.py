"""`tdcbim bench`: the numba kernel against the numpy reference on one childhood workload,
whole lives, lives on N threads against one, and (`--profile`) where a paper-scale GA
generation's time goes.

Workload: a childhood (selector pick, expert act with exploration, reinforcer reward,
camera, kinematics, the expert's and the selector's updates) of a 3-expert brain whose
reinforcers are random genes, from the default config. Both run in this process, one
after the other, on one core; the kernel is compiled (and warmed) before it is timed.
Random numbers are drawn before the clock starts, so only the step loop is timed. The
parallel speedup times the same lives of a paper-scale reinforcers generation on one
thread and on N, alternating, in this process (see `parallel`).
"""

from __future__ import annotations

import inspect
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from tdcbim.config import Config
from tdcbim.experiments import evolution as ga
from tdcbim.experiments import jobs, plan
from tdcbim.model import kernel, life, reference
from tdcbim.model.life import child_params, genes, live, n_windows
from tdcbim.model.normal import standard_normal
from tdcbim.model.state import Brain, Carry, ChildRecord
from tdcbim.model.world import World


def _setup(world: World, steps: int, seed: int, n_experts: int | None = None):
    cfg = world.cfg
    rng = np.random.default_rng(seed)
    brain = Brain.random(n_experts or cfg.life.n_experts, cfg.learning.init_weight, rng)
    brain.G[:] = rng.uniform(-1, 1, brain.G.shape)
    carry = Carry.start((0.5, 0.3, 0.0), brain.n_experts)
    rec = ChildRecord.empty(n_windows(steps, cfg.life.window), brain.n_experts)
    p = child_params(cfg, "td")
    return brain, carry, rec, p, rng.random(steps), standard_normal(rng, (steps, 2))


def time_kernel(world: World, steps: int, seed: int = 0, n_experts: int | None = None) -> float:
    brain, carry, rec, p, u, z = _setup(world, steps, seed, n_experts)
    kernel.childhood(world, brain, carry, rec, p, u[:1000], z[:1000], 0)  # compile or load, and warm the caches
    t = time.perf_counter()
    kernel.childhood(world, brain, carry, rec, p, u, z, 0)
    return steps / (time.perf_counter() - t)


def time_reference(world: World, steps: int, seed: int = 0) -> float:
    brain, carry, rec, p, u, z = _setup(world, steps, seed)
    t = time.perf_counter()
    reference.childhood(world, brain, carry, rec, p, u, z, 0)
    return steps / (time.perf_counter() - t)


def run(
    kernel_steps: int = 2_000_000,
    reference_steps: int = 5_000,
    repeats: int = 3,
    lives: int = 5,
    threads: int = 2,
    parallel_lives: int = 8,
) -> dict:
    world = World.build(Config())
    runs = [time_kernel(world, kernel_steps, seed=i) for i in range(repeats)]
    k = max(runs)
    r = time_reference(world, reference_steps)
    life_rate = time_lives(world.cfg, "reinforcers", lives)
    return {
        "life_steps_per_s": round(life_rate),
        "kernel_steps_per_s": round(k),
        "kernel_runs_steps_per_s": [round(v) for v in runs],  # all runs: how noisy the hour is
        "reference_steps_per_s": round(r),
        "ratio": round(k / r, 1),
        "workload": (
            f"childhood, {world.cfg.life.n_experts} experts, TD-CB-IM selector, "
            f"random reinforcers; kernel best of {repeats} x {kernel_steps} steps, "
            f"reference {reference_steps} steps; one core; life: {lives} whole reinforcers lives of the "
            f"paper protocol ({world.cfg.life.childhood_steps} childhood + 6 x {world.cfg.life.adult_steps} "
            "adult steps, random numbers and Python between blocks included)"
        ),
        **parallel(world.cfg, threads, parallel_lives),
        "machine": f"{platform.machine()} {platform.processor() or ''} ({os.cpu_count()} cpus)".strip(),
    }


# ---------------------------------------------------------------- lives on N threads


def _user_cpu() -> float:
    """User CPU seconds of this process so far, all its threads together."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_utime


def parallel(cfg: Config, threads: int = 2, lives: int = 8, rounds: int = 3) -> dict:
    """The first `lives` lives of generation 0 of a reinforcers GA run (run 0) under `cfg`,
    as `evolve --threads` runs them (evolution.evaluate_all), on one thread and on
    `threads`: `rounds` times each, alternating (1, N; N, 1; ...).

    parallel_speedup: best wall time on one thread / best on N. parallel_cpu_ratio: user CPU
    time on N threads / on one (1.0: the threads add no work). parallel_cores_used: user CPU
    time / wall time on 1 and on N threads (1 and N on an idle machine; less where other
    jobs share the cores). The lives' fitnesses must agree, bit for bit (else RuntimeError)."""
    genomes = ga.first_generation(cfg, "reinforcers", 0)
    pairs = [(g, s) for g, own in zip(genomes, ga.generation_seeds(cfg, "reinforcers", 0, 0)) for s in own][:lives]
    World.build(cfg)  # the oracle, before the clock
    live("reinforcers", genomes[0], 0, cfg.replace(life__childhood_steps=1000, life__adult_steps=100))  # kernel load
    order = [(1, threads) if r % 2 == 0 else (threads, 1) for r in range(rounds)]
    wall, cpu, fitness = {1: [], threads: []}, {1: 0.0, threads: 0.0}, {}
    for k in (k for pair in order for k in pair):
        t, c = time.perf_counter(), _user_cpu()
        evals = ga.evaluate_all(cfg, "reinforcers", [g for g, _ in pairs], [[s] for _, s in pairs], k)
        wall[k].append(time.perf_counter() - t)
        cpu[k] += _user_cpu() - c
        fitness.setdefault(k, [e.fitness for e in evals])
    if fitness[1] != fitness[threads]:
        raise RuntimeError(f"parallel: lives on {threads} threads differ from the same lives on one")
    return {
        "parallel_speedup": round(min(wall[1]) / min(wall[threads]), 2),
        "parallel_threads": threads,
        "parallel_cpu_ratio": round(cpu[threads] / cpu[1], 2),
        "parallel_cores_used": {str(k): round(cpu[k] / sum(wall[k]), 2) for k in wall},
        "parallel_runs_s": {str(k): [round(v, 2) for v in w] for k, w in wall.items()},
        "parallel_workload": (
            f"{len(pairs)} whole lives of generation 0 of a reinforcers GA run ({cfg.life.childhood_steps} childhood + "
            f"6 x {cfg.life.adult_steps} adult steps each) on 1 and {threads} threads, {rounds} times each, "
            "alternating, in one process; speedup: best wall time over best"
        ),
    }


# ---------------------------------------------------------------- whole lives


def time_lives(cfg: Config, condition: str, lives: int, seed: int = 0) -> float:
    """Steps per second of `lives` whole lives of `condition` (random genes), one core."""
    rng = np.random.default_rng(seed)
    genomes = rng.uniform(-1, 1, (lives, genes(condition, cfg)))
    live(condition, genomes[0], seed, cfg.replace(life__childhood_steps=1000, life__adult_steps=100))  # warm
    t = time.perf_counter()
    for i, g in enumerate(genomes):
        live(condition, g, seed + i, cfg)
    return lives * plan.life_steps(cfg, condition) / (time.perf_counter() - t)


class _Timers:
    """Wall time spent inside named module attributes (functions, or generators: each
    item is timed), while the `with` block runs; the attributes are restored after."""

    def __init__(self, targets: dict[str, tuple[object, str]]):
        self.targets, self.seconds, self.saved = targets, dict.fromkeys(targets, 0.0), {}

    def _wrap(self, name: str, fn):
        def timed(*args, **kw):
            t = time.perf_counter()
            out = fn(*args, **kw)
            self.seconds[name] += time.perf_counter() - t
            return out

        def timed_gen(*args, **kw):
            it = fn(*args, **kw)
            while True:
                t = time.perf_counter()
                try:
                    item = next(it)
                except StopIteration:
                    self.seconds[name] += time.perf_counter() - t
                    return
                self.seconds[name] += time.perf_counter() - t
                yield item

        return timed_gen if inspect.isgeneratorfunction(fn) else timed

    def __enter__(self):
        for name, (module, attr) in self.targets.items():
            self.saved[name] = getattr(module, attr)
            setattr(module, attr, self._wrap(name, self.saved[name]))
        return self

    def __exit__(self, *exc):
        for name, (module, attr) in self.targets.items():
            setattr(module, attr, self.saved[name])


_STARTUP = """
import json, time
t0 = time.perf_counter()
from tdcbim.config import Config
from tdcbim.experiments import jobs
from tdcbim.model import life
from tdcbim.model.world import World
import numpy as np
t1 = time.perf_counter()
cfg = Config.from_dict({CFG})
World.build(cfg)
t2 = time.perf_counter()
genes = life.random_genome("experts", cfg, np.random.default_rng(0))
life.live("experts", genes, 0, cfg.replace(life__adult_steps=10))
t3 = time.perf_counter()
print(json.dumps({{"import": t1 - t0, "oracle": t2 - t1, "kernel_load": t3 - t2}}))
"""


def startup(cfg: Config) -> dict[str, float]:
    """What a fresh `tdcbim` job pays before its first life (seconds, in a subprocess):
    the interpreter and imports, the oracle (World.build), loading the compiled kernel."""
    code = _STARTUP.format(CFG=repr(cfg.to_dict()))
    t = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    total = time.perf_counter() - t
    parts = json.loads(done.stdout)
    return {"interpreter": total - sum(parts.values()), **parts}


def profile_generation(cfg: Config, condition: str, seed: int = 0) -> dict[str, float]:
    """Where one GA generation of `condition` goes under `cfg` (seconds, one core): the
    kernel's childhood and adult steps, the random-number draws, the Python of a life
    between blocks, and the GA's bookkeeping, checkpoint and log (a 2-generation
    `evolve` job, in-process, less its lives, per generation)."""
    ev_cfg = cfg.replace(evolution__generations=2, evolution__reevaluations=1)
    timers = _Timers(
        {
            "childhood steps": (kernel, "childhood"),
            "adult steps": (kernel, "adulthood"),
            "flat steps": (kernel, "flat"),
            "random numbers": (life, "_blocks"),
            "lives": (ga, "evaluate_all"),
        }
    )
    World.build(cfg)  # the oracle, paid once per job (see startup)
    time_lives(cfg, condition, 1, seed)  # compile or load the kernel
    with tempfile.TemporaryDirectory() as tmp, timers:
        t = time.perf_counter()
        jobs.evolve(ev_cfg, condition, 0, Path(tmp) / "run0.mcap", progress=None)
        wall = time.perf_counter() - t
    s = timers.seconds
    n_gen = ev_cfg.evolution.generations + ev_cfg.evolution.reevaluations / (
        cfg.evolution.population * plan.lives_per_individual(cfg, condition)
    )
    steps = sum(s[k] for k in ("childhood steps", "adult steps", "flat steps", "random numbers"))
    out = {k: s[k] / n_gen for k in ("childhood steps", "adult steps", "random numbers")}
    out["python in a life"] = (s["lives"] - steps) / n_gen
    out["GA, checkpoint, log"] = (wall - s["lives"]) / ev_cfg.evolution.generations
    return out


def profile(cfg: Config | None = None) -> dict:
    """`tdcbim bench --profile`: profile_generation for each evolved condition and the
    start-up of a job, at the paper scale (the default config) unless told otherwise."""
    cfg = cfg or Config()
    out: dict = {"start-up of a job (s)": {k: round(v, 3) for k, v in startup(cfg).items()}}
    for condition in plan.EVOLVED:
        parts = profile_generation(cfg, condition)
        total = sum(parts.values())
        out[f"{condition}: one generation (s)"] = {
            "total": round(total, 3),
            **{k: f"{v:.3f} ({v / total:.0%})" for k, v in parts.items()},
        }
    out["workload"] = (
        f"one GA generation of each condition at population {cfg.evolution.population}, "
        f"{cfg.life.childhood_steps} childhood + 6 x {cfg.life.adult_steps} adult steps, "
        f"{cfg.evolution.childhood_seeds} childhoods per reinforcers individual; one core"
    )
    return out


def experts(counts=(3, 6, 12), steps: int = 500_000, repeats: int = 3) -> dict:
    """The kernel's childhood step against the number of experts (the same workload with
    E experts and E random reinforcers): best of `repeats` runs of `steps` steps each,
    the counts interleaved so that a slow spell of the machine hits them alike."""
    world = World.build(Config())
    runs = {n: [] for n in counts}
    for i in range(repeats):
        for n in counts:
            runs[n].append(time_kernel(world, steps, seed=i, n_experts=n))
    best = {n: max(v) for n, v in runs.items()}
    first = best[counts[0]]
    return {
        "experts": list(counts),
        "kernel_steps_per_s": [round(best[n]) for n in counts],
        "ns_per_step": [round(1e9 / best[n], 1) for n in counts],
        "cost_vs_first": [round(first / best[n], 3) for n in counts],
        "kernel_runs_steps_per_s": [[round(v) for v in runs[n]] for n in counts],
        "workload": (
            f"childhood, TD-CB-IM selector, random reinforcers; kernel best of {repeats} x {steps} steps "
            "per number of experts, interleaved; one core"
        ),
        "machine": f"{platform.machine()} {platform.processor() or ''} ({os.cpu_count()} cpus)".strip(),
    }

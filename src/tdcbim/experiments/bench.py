"""`tdcbim bench`: the numba kernel against the numpy reference on one childhood workload.

Workload: a childhood (selector pick, expert act with exploration, reinforcer reward,
camera, kinematics, the expert's and the selector's updates) of a 3-expert brain whose
reinforcers are random genes, from the default config. Both run in this process, one
after the other, on one core; the kernel is compiled (and warmed) before it is timed.
Random numbers are drawn before the clock starts, so only the step loop is timed.
"""

from __future__ import annotations

import os
import platform
import time

import numpy as np

from tdcbim.config import Config
from tdcbim.model import kernel, reference
from tdcbim.model.life import child_params, n_windows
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
    return brain, carry, rec, p, rng.random(steps), rng.standard_normal((steps, 2))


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


def run(kernel_steps: int = 2_000_000, reference_steps: int = 5_000, repeats: int = 3) -> dict:
    world = World.build(Config())
    runs = [time_kernel(world, kernel_steps, seed=i) for i in range(repeats)]
    k = max(runs)
    r = time_reference(world, reference_steps)
    return {
        "kernel_steps_per_s": round(k),
        "kernel_runs_steps_per_s": [round(v) for v in runs],  # all runs: how noisy the hour is
        "reference_steps_per_s": round(r),
        "ratio": round(k / r, 1),
        "workload": (
            f"childhood, {world.cfg.life.n_experts} experts, TD-CB-IM selector, "
            f"random reinforcers; kernel best of {repeats} x {kernel_steps} steps, "
            f"reference {reference_steps} steps; one core"
        ),
        "machine": f"{platform.machine()} {platform.processor() or ''} ({os.cpu_count()} cpus)".strip(),
    }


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

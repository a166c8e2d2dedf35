"""Behaviour traces (Figure 4): every step of chosen stretches of one life.

The traced life is a `reinforcers` life of the best final elite (the run whose elite
re-evaluated best), with a childhood of life.childhood_steps and then adult learning of
learning_test.steps per sub-task. Traced segments:
    childhood_start   the first trace.childhood_steps steps of childhood
    childhood_end     the last trace.childhood_steps steps of childhood
    task_1..task_6    the last trace.adult_steps steps of each sub-task, after learning
The traced steps run in the reference implementation (which reports every step), the
rest in the kernel; both consume the same random numbers, so tracing does not change
the life (tests check this).

Per step: t (step of its phase), x, y (m), heading (rad), expert (picked), prob (the
selector's probabilities), floor (colour under the robot centre: 0 black, 1 R, 2 G, 3 B),
view (dominant colour in view), reinforcer (each expert's reinforcer output for this
view), td_expert (TD error of the expert that acted at t - 1; childhood only), td_selector
(the selector's TD error), reward (the selector's reward: TD-CB-IM in childhood, the
extrinsic reward in adulthood). NaN where a value does not exist (the first step).
"""

from __future__ import annotations

import numpy as np

from tdcbim.config import Config
from tdcbim.constants import TASK_IDS
from tdcbim.experiments.learning_tests import learning_config
from tdcbim.experiments.seeds import trace_seed
from tdcbim.model.actor_critic import reinforcer_reward
from tdcbim.model.body import dominant_colour
from tdcbim.model.life import World, live

SEGMENTS = ("childhood_start", "childhood_end", *(f"task_{k}" for k in TASK_IDS))
FIELDS = ("t", "x", "y", "heading", "expert", "floor", "view", "td_expert", "td_selector", "reward")


class Tracer:
    """Collects one segment's steps (the callback of reference.py)."""

    def __init__(self, world: World, G: np.ndarray):
        self.world, self.G = world, G
        self.per_cell = world.cfg.camera.samples**2
        self.rows: list[tuple] = []
        self.prob: list[np.ndarray] = []
        self.reinforcer: list[np.ndarray] = []

    def __call__(self, t, pose, k, prob, x, td_e, td, rho):
        floor = self.world.geo.floor
        scale = self.world.geo.scale
        i, j = int(pose[1] * scale), int(pose[0] * scale)
        colour = int(floor[i, j]) if 0 <= i < floor.shape[0] and 0 <= j < floor.shape[1] else 0
        self.rows.append((t, pose[0], pose[1], pose[2], k, colour, dominant_colour(x, self.per_cell), td_e, td, rho))
        self.prob.append(np.array(prob, dtype=float))
        self.reinforcer.append(np.array([reinforcer_reward(g, x) for g in self.G]))

    def arrays(self) -> dict[str, np.ndarray]:
        cols = list(zip(*self.rows)) if self.rows else [[] for _ in FIELDS]
        out = {
            name: np.array(col, dtype=np.int64 if name in ("t", "expert", "floor", "view") else float)
            for name, col in zip(FIELDS, cols)
        }
        out["prob"] = np.array(self.prob)
        out["reinforcer"] = np.array(self.reinforcer)
        return out


def trace_life(cfg: Config, genome: np.ndarray, run: int) -> dict[str, dict[str, np.ndarray]]:
    """The traced segments of one reinforcers life of `genome` (see the module docstring)."""
    lcfg = learning_config(cfg, "reinforcers")
    world = World.build(lcfg)
    G = np.asarray(genome, dtype=float).reshape(cfg.life.n_experts, -1)
    C, S = lcfg.life.childhood_steps, lcfg.life.adult_steps
    n, m = cfg.trace.childhood_steps, cfg.trace.adult_steps
    tracers = {name: Tracer(world, G) for name in SEGMENTS}

    def child_trace(t, *rest):
        tracers["childhood_start" if t < n else "childhood_end"](t, *rest)

    live(
        "reinforcers",
        genome,
        trace_seed(cfg, run),
        lcfg,
        trace_child=([(0, n), (C - n, C)], child_trace),
        trace_task=lambda k: ([(S - m, S)], tracers[f"task_{k + 1}"]),
    )
    return {name: tr.arrays() for name, tr in tracers.items()}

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

The trace log (`log_messages`) is laid out for Foxglove: the segments follow each other
in log time, STEP_NS a step with GAP_NS between two segments (so the default trace's
9,600 steps span 16 minutes of log time, not the life's hours), each announced by a
foxglove.Log line naming it on /trace/segment; every step is one /trace/step message
(its scalars plot over time), one /robot/pose and one /robot scene (the robot coloured
by its selected expert, EXPERT_RGB); /arena draws the walls, the track and the targets.
"""

from __future__ import annotations

import numpy as np

from tdcbim.config import Config
from tdcbim.constants import EXPERT_RGB, TASK_IDS
from tdcbim.data.logs import SECOND, arena_scene, log_entry, pose_in_frame, robot_scene
from tdcbim.experiments.learning_tests import learning_config
from tdcbim.experiments.seeds import trace_seed
from tdcbim.model.actor_critic import reinforcer_reward
from tdcbim.model.arena import Floor
from tdcbim.model.body import dominant_colour
from tdcbim.model.life import World, live

STEP_NS = 100_000_000  # a traced step lasts 0.1 s of log time
GAP_NS = 2 * SECOND  # log time between the last step of a segment and the first of the next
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


def describe(cfg: Config, segment: str, arr: dict[str, np.ndarray], learner: str, run: int) -> str:
    """One line naming a traced segment: which steps of which phase of whose life."""
    C, S = cfg.life.childhood_steps, cfg.learning_test.steps
    first, last = int(arr["t"][0]), int(arr["t"][-1])
    if segment.startswith("childhood"):
        which = "first" if segment == "childhood_start" else "last"
        what = f"the {which} {len(arr['t']):,} steps of childhood (steps {first:,}-{last:,} of {C:,})"
    else:
        task = Floor(cfg.arena).subtasks()[int(segment[-1]) - 1]
        what = (
            f"the last {len(arr['t']):,} steps of adult learning on sub-task {segment[-1]} "
            f"({task.name}, {task.colours}; steps {first:,}-{last:,} of {S:,})"
        )
    return f"{segment}: {what}; {learner}, run {run}"


def log_messages(cfg: Config, segments: dict[str, dict[str, np.ndarray]], learner: str, run: int) -> list[dict]:
    """The trace log's messages ({topic, log_time, payload}), in log-time order (see the
    module docstring)."""
    floor = Floor(cfg.arena)
    scene = arena_scene(
        floor.segments(),
        [t.target for t in floor.subtasks()],
        cfg.arena.side,
        cfg.arena.line_width,
        cfg.arena.target_radius,
    )
    diameter = 2 * cfg.arena.wall_margin  # the robot's centre comes that close to a wall
    messages = [{"topic": "/arena", "log_time": 0, "payload": scene}]
    start = 0
    for name, arr in segments.items():
        n = len(arr["t"])
        if n == 0:
            continue
        text = describe(cfg, name, arr, learner, run)
        messages.append(
            {"topic": "/trace/segment", "log_time": start, "payload": log_entry(start, text, "tdcbim.trace")}
        )
        cols = {
            key: [None if isinstance(v, float) and not np.isfinite(v) else v for v in col.tolist()]
            for key, col in arr.items()
        }
        for i in range(n):
            ns = start + i * STEP_NS
            step = {"condition": learner, "segment": name, "run": run, **{key: col[i] for key, col in cols.items()}}
            x, y, h, e = step["x"], step["y"], step["heading"], step["expert"]
            shown = {"segment": name, "t": str(step["t"]), "expert": str(e + 1)}
            messages += [
                {"topic": "/trace/step", "log_time": ns, "payload": step},
                {"topic": "/robot/pose", "log_time": ns, "payload": pose_in_frame(ns, x, y, h)},
                {
                    "topic": "/robot",
                    "log_time": ns,
                    "payload": robot_scene(ns, x, y, h, diameter, EXPERT_RGB[e % len(EXPERT_RGB)], shown),
                },
            ]
        start += n * STEP_NS + GAP_NS
    return messages

"""Upper bounds of a sub-task's reward rate: how fast any policy could reach its target.

The oracle's rate (oracle.py) bounds ideal colour followers only; a learned actor may cut
corners or drive across black. Two bounds, in steps from the start pose to the target:

track   the shortest path whose every point lies on the coloured line (within
        line_width / 2 of a side's centreline), from the start to the target centre,
        less the target radius, at max_translation per step. Bounds every policy that
        keeps the robot centre on the track (every follower tried keeps it within
        0.016 m; half a line is 0.0175 m). U-turns are free, so it bounds them too.
flight  the straight line from the start to the target centre, less the target radius,
        at max_translation per step. Bounds every policy whatsoever.

A trial of n moves gives a reward every n steps (see oracle.reward_rates), so the bound
of the reward rate is 1 / steps. Turning is free in both, so neither is tight.

The honest scale (docs/model.md, "Two performance scales") is the flight bound: `upper_rates`
gives its rewards per step, `to_upper` turns a performance on the oracle's scale into one
against it. Why no policy beats it, whatever the layout:
- a step moves the centre at most max_translation (a0 is clipped to [0, 1]), and the
  walls' clip is a projection onto a box, which never lengthens a move;
- a reward needs the centre strictly inside the target disk, so n moves need
  n * max_translation > distance - radius (steps_for rounds down where that is exact);
- the reached step restarts the trial from the start pose, and the first step of a
  sub-task has no reward check, so N steps hold at most (N - 1) / n rewards.

The track path is found on a visibility graph: in the corridor around the track a
shortest path bends only at the inner corners of its black holes, one per angle of
less than 180 degrees between two sides at a vertex.
"""

from __future__ import annotations

import heapq
import math
from functools import lru_cache

import numpy as np

from tdcbim import elementary as el
from tdcbim.config import Config
from tdcbim.model.arena import Floor, SubTask
from tdcbim.model.oracle import reward_rates

SAMPLE = 2.5e-4  # spacing of the points that check a straight piece stays on the line (m)


def _key(p) -> tuple[float, float]:
    return (round(p[0], 9), round(p[1], 9))


def _corners(segments, half: float) -> list[tuple[float, float]]:
    """The inner corners of the corridor: at each vertex, for each pair of neighbouring
    sides less than 180 degrees apart, the point `half` from both, on their bisector."""
    out: dict[tuple[float, float], list[float]] = {}
    for a, b, _ in segments:
        for p, q in ((a, b), (b, a)):
            out.setdefault(_key(p), []).append(el.atan2(q[1] - p[1], q[0] - p[0]))
    corners = []
    for (vx, vy), angles in out.items():
        angles = sorted(angles)
        for i, t0 in enumerate(angles):
            t1 = angles[(i + 1) % len(angles)] + (2 * math.pi if i + 1 == len(angles) else 0.0)
            gap = t1 - t0
            if 1e-9 < gap < math.pi - 1e-9:
                r, mid = half / el.sin(gap / 2), t0 + gap / 2
                corners.append((vx + r * el.cos(mid), vy + r * el.sin(mid)))
    return corners


def _on_track(points: np.ndarray, a: np.ndarray, d: np.ndarray, half: float) -> bool:
    """Whether every point (n, 2) lies within `half` of some side (from a to a + d, (m, 2))."""
    rel = points[:, None, :] - a[None, :, :]
    t = np.clip(np.einsum("nmk,mk->nm", rel, d) / np.einsum("mk,mk->m", d, d), 0.0, 1.0)
    ex, ey = (rel - t[..., None] * d[None, :, :]).transpose(2, 0, 1)
    gap = np.sqrt(ex * ex + ey * ey)
    return bool((gap.min(axis=1) <= half * (1 + 1e-6)).all())


def track_length(cfg: Config, task: SubTask) -> float:
    """Length (m) of the shortest on-the-line path from the start to the target centre."""
    floor = Floor(cfg.arena)
    segments = floor.segments()
    ends = np.array([(s[0], s[1]) for s in segments])  # (sides, 2 ends, xy)
    origin, along = ends[:, 0], ends[:, 1] - ends[:, 0]
    half = cfg.arena.line_width / 2
    nodes = [tuple(task.start[:2]), tuple(task.target), *_corners(segments, half)]
    pts = np.array(nodes)
    reach = 3 * cfg.arena.hex_side  # no straight piece on the line is longer than this
    dist = {0: 0.0}
    queue = [(0.0, 0)]
    while queue:
        d, i = heapq.heappop(queue)
        if i == 1:
            return d
        if d > dist[i]:
            continue
        for j in range(len(nodes)):
            step = el.hypot(*(pts[j] - pts[i]).tolist())
            if j == i or step > reach or d + step >= dist.get(j, math.inf):
                continue
            n = max(2, int(step / SAMPLE) + 2)
            line = pts[i] + np.linspace(0.0, 1.0, n)[:, None] * (pts[j] - pts[i])
            if _on_track(line[:: max(1, n // 16)], origin, along, half) and _on_track(line, origin, along, half):
                dist[j] = d + step
                heapq.heappush(queue, (d + step, j))
    raise ValueError(f"sub-task {task.name!r}: its target cannot be reached along the track")


def flight_length(task: SubTask) -> float:
    """Length (m) of the straight line from the start to the target centre."""
    return el.hypot(task.target[0] - task.start[0], task.target[1] - task.start[1])


def steps_for(cfg: Config, length: float) -> int:
    """Fewest moves that bring the centre within the target radius along a path of `length`."""
    return max(1, math.ceil((length - cfg.arena.target_radius) / cfg.robot.max_translation - 1e-9))


@lru_cache(maxsize=16)
def track_steps(cfg: Config) -> tuple[int, ...]:
    """Per sub-task, the fewest steps of any policy that keeps to the coloured line."""
    return tuple(steps_for(cfg, track_length(cfg, t)) for t in Floor(cfg.arena).subtasks())


@lru_cache(maxsize=16)
def flight_steps(cfg: Config) -> tuple[int, ...]:
    """Per sub-task, the fewest steps of any policy at all (the straight line)."""
    return tuple(steps_for(cfg, flight_length(t)) for t in Floor(cfg.arena).subtasks())


@lru_cache(maxsize=16)
def upper_rates(cfg: Config) -> tuple[float, ...]:
    """Per sub-task, the most rewards per step that any policy can earn (1 / flight steps)."""
    return tuple(1.0 / n for n in flight_steps(cfg))


@lru_cache(maxsize=16)
def to_upper(cfg: Config) -> tuple[float, ...]:
    """Per sub-task, the factor that turns a performance on the oracle's scale into one
    against upper_rates: oracle rate / upper rate = flight steps / the oracle's steps, at
    most 1 (the oracle is a policy)."""
    return tuple(n / round(1.0 / rate) for n, rate in zip(flight_steps(cfg), reward_rates(cfg)))

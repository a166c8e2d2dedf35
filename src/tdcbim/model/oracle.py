"""The scripted oracle: ideal colour followers composed by a view -> expert table.

It proves each sub-task solvable by composing colour-following skills, and its reward
rate is the normaliser of the performance measure ("normalised number of received
rewards": rewards in a window / the oracle's rewards in a window of the same length).

A follower of colour c steers, at full speed, towards the centre of one blob of c in
the camera (the far row when it shows c, else the near row); a left-handed follower
takes the leftmost blob, a right-handed one the rightmost, which decides its branch at
a junction. With c out of view it goes straight. The table of a sub-task whose path
follows colours c1 > c2 > ... picks the follower of the latest colour of the sequence
that is in view (e.g. B>G>R: red if red is in view, else green if green is, else blue).
The normaliser is the best, over left- and right-handed variants, of the oracle's
rewards per step (1 / its trial length): a true upper bound for composed followers,
not for every policy (one may cut corners or cross black; bounds.py bounds those).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tdcbim import elementary as el
from tdcbim.config import Config, ConfigError
from tdcbim.constants import COLS
from tdcbim.model.arena import Floor, SubTask, rasterise
from tdcbim.model.body import Body
from tdcbim.model.ordered import total

CODE = {"R": 1, "G": 2, "B": 3}


def follow(x: np.ndarray, colour: int, hand: int, gain: float = 1.0) -> tuple[float, float]:
    """Command (a0, a1) of the ideal follower of `colour`; hand +1 left, -1 right."""
    for row in (1, 0):
        cov = np.array([x[3 * (COLS * row + col) + colour - 1] for col in range(COLS)])
        if cov.sum() > 0:
            break
    else:
        return 1.0, 0.5
    cols = np.flatnonzero(cov > 0)
    # split into contiguous blobs; take the leftmost (hand +1) or rightmost (hand -1)
    blobs = np.split(cols, np.flatnonzero(np.diff(cols) > 1) + 1)
    blob = blobs[0] if hand > 0 else blobs[-1]
    centre = total(cov[blob] * blob) / total(cov[blob])  # sums in one order (ordered.py)
    offset = (centre - (COLS - 1) / 2) / ((COLS - 1) / 2)  # -1 left edge .. +1 right edge
    return 1.0, float(np.clip(0.5 - 0.5 * gain * offset, 0.0, 1.0))


def table_pick(x: np.ndarray, sequence: str) -> int:
    """The colour whose follower acts: the latest colour of the sequence that is in view."""
    colours = [CODE[c] for c in sequence.split(">")]
    for c in reversed(colours):
        if any(x[3 * j + c - 1] > 0 for j in range(12)):
            return c
    return colours[0]


@dataclass(frozen=True)
class OracleTrial:
    steps: int | None  # steps from start to target; None if it timed out
    path: tuple[tuple[float, float], ...]
    followers: tuple[int, ...]  # colour of the follower acting at each step


def trial(cfg: Config, task: SubTask, hand: int, sequence: str | None = None, see=None) -> OracleTrial:
    """One oracle trial of `task` (with another task's table if `sequence` is given).
    `see`: pose -> camera inputs; by default the Body's (body.py, the reference camera)."""
    body = Body(cfg.arena, cfg.robot, cfg.camera)
    floor = rasterise(cfg.arena) if see is None else None
    see = see or (lambda pose: body.see(pose, floor))
    pose = np.array(task.start, dtype=float)
    seq = sequence or task.colours
    path, used = [], []
    for step in range(1, cfg.life.trial_timeout + 1):
        x = see(pose)
        c = table_pick(x, seq)
        a0, a1 = follow(x, c, hand)
        pose = body.move(pose, a0, a1)
        path.append((pose[0], pose[1]))
        used.append(c)
        if el.hypot(pose[0] - task.target[0], pose[1] - task.target[1]) < cfg.arena.target_radius:
            return OracleTrial(step, tuple(path), tuple(used))
    return OracleTrial(None, tuple(path), tuple(used))


class Unsolvable(ConfigError):
    """A config (a valid one, key by key) whose arena makes a sub-task unsolvable."""


def reward_rates(cfg: Config) -> tuple[float, ...]:
    """Best oracle rewards per step for each sub-task (the performance normaliser);
    Unsolvable if the oracle cannot solve one (no performance could be normalised). Made
    once per arena, robot, camera and trial timeout in a process: a job that reads another
    stage's config (a learning test, whose adult phase is its own, and its evolution log)
    does not run the oracle twice."""
    key = (cfg.arena, cfg.robot, cfg.camera, cfg.life.trial_timeout)  # all that trial() reads
    if key not in _RATES:
        _RATES[key] = _reward_rates(cfg)
    return _RATES[key]


_RATES: dict[tuple, tuple[float, ...]] = {}


def _reward_rates(cfg: Config) -> tuple[float, ...]:
    rates = []
    for task in Floor(cfg.arena).subtasks():
        lengths = [t.steps for h in (1, -1) if (t := trial(cfg, task, h)).steps]
        if not lengths:
            raise Unsolvable(
                f"arena: the oracle cannot solve sub-task {task.name!r} in this arena "
                f"(side {cfg.arena.side}, hex_side {cfg.arena.hex_side}, wall_margin {cfg.arena.wall_margin}, "
                f"target_radius {cfg.arena.target_radius}); change the arena"
            )
        # the step that sees the target also starts the next trial from the start pose
        # (reference.adulthood), so a trial of L moves gives a reward every L steps
        rates.append(1.0 / min(lengths))
    return tuple(rates)

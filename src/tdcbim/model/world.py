"""The world a life runs in: what does not change from step to step, built once per config.

Both step implementations take it: the reference reads the body (camera, kinematics) and
the floor raster, the kernel the same facts as plain arrays (geo, motion). A world is
cached per config and shared by every life, on any thread, so its arrays are read-only.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from tdcbim.config import Config
from tdcbim.model.arena import Floor, SubTask, rasterise
from tdcbim.model.body import Body
from tdcbim.model.oracle import reward_rates
from tdcbim.model.state import Geometry, Motion


@dataclass(frozen=True)
class World:
    """Everything a life needs that does not change: body, floor, sub-tasks, normaliser."""

    cfg: Config
    body: Body
    geo: Geometry
    motion: Motion
    tasks: tuple[SubTask, ...]
    rates: tuple[float, ...]  # oracle rewards per step, per sub-task (empty without the oracle)

    @staticmethod
    def build(cfg: Config, oracle: bool = True) -> World:
        """The world of `cfg`; oracle=False leaves out the oracle's normaliser (rates is
        empty, and a trial_timeout too short for the oracle is allowed): for the
        Gymnasium env (env.py), which rewards the target only. Built once per config,
        whichever thread asks first (workers.py), then cached."""
        with _BUILDING:
            return _build(cfg, oracle)


_BUILDING = threading.Lock()  # the lives of N threads wait for one build, not N


@lru_cache(maxsize=8)
def _build(cfg: Config, oracle: bool) -> World:
    body = Body(cfg.arena, cfg.robot, cfg.camera)
    fwd, left, cell = body.sample_points()
    floor = rasterise(cfg.arena)
    scale = cfg.arena.raster / cfg.arena.side
    reach = float(np.max(np.sqrt(fwd * fwd + left * left)))  # farthest sample from the robot centre (m)
    pad = int(np.ceil(max(0.0, reach - cfg.arena.wall_margin) * scale)) + 2
    padded = np.pad(floor, pad).ravel()
    for shared in (fwd, left, cell, padded):  # every life reads them, none may write
        shared.setflags(write=False)
    geo = Geometry(
        floor=floor,
        scale=scale,
        fwd=fwd,
        left=left,
        cell=cell,
        per_cell=cfg.camera.samples**2,
        padded=padded,
        pad=pad,
        stride=floor.shape[0] + 2 * pad,
    )
    m = cfg.arena.wall_margin
    motion = Motion(
        max_translation=cfg.robot.max_translation,
        speed_floor=cfg.robot.speed_floor,
        max_rotation=body.max_rotation,
        lo=m,
        hi=cfg.arena.side - m,
    )
    tasks = Floor(cfg.arena).subtasks()
    return World(cfg, body, geo, motion, tasks, reward_rates(cfg) if oracle else ())

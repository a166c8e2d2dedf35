"""The robot's body and camera: the plain, readable reference of both.

Body (FACT: a two-wheel kinematic robot whose controller sets translation and rotation
speed each step; the constants are RECON)
    pose (x, y, theta): position in metres, heading in radians (0 = east, ccw positive).
    command a = (a0, a1) in [0, 1]^2 (the actor's noisy output, clipped to [0, 1]):
        rotation    dtheta = (a1 - 0.5) * 2 * max_rotation            (30 deg per step)
        translation d      = max_translation * (floor + (1 - floor) * a0)
                                                   (0.005 to 0.01 m per step; the floor
                                                    stops experts learning to sit still)
    A step turns first, then moves d along the new heading; the centre is then clipped
    to [margin, side - margin] on each axis (the walls). Heading is kept in [-pi, pi).

Camera (FACT: it looks down at the floor ahead, 2 x 6 abstract pixels, each the mean of
its patch, R, G, B channels: 36 inputs; layout RECON)
    2 rows (0 near, 1 far) x 6 columns (0 leftmost) of square cells of side `cell`,
    the near row starting `offset` ahead of the robot centre; the view is 0.12 m wide and
    0.04 m deep. Each cell is sampled at `samples x samples` evenly spaced points, and a
    channel's value is the fraction of the cell's samples whose floor colour is that
    channel (so black adds to no channel). Input x[3 * (6 * row + col) + ch], ch = 0 red,
    1 green, 2 blue, all in [0, 1]; x[36] = 1 is the bias input every network has.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from tdcbim import elementary as el
from tdcbim.config import ArenaConfig, CameraConfig, RobotConfig
from tdcbim.constants import CHANNELS, COLS, N_INPUTS, N_PIXELS, ROWS


@dataclass(frozen=True)
class Body:
    arena: ArenaConfig
    robot: RobotConfig
    camera: CameraConfig

    @property
    def max_rotation(self) -> float:
        return math.radians(self.robot.max_rotation_deg)

    def move(self, pose: np.ndarray, a0: float, a1: float) -> np.ndarray:
        """Next pose after command (a0, a1); each in [0, 1] (values outside are clipped)."""
        a0 = min(1.0, max(0.0, a0))
        a1 = min(1.0, max(0.0, a1))
        r = self.robot
        theta = wrap_angle(pose[2] + (a1 - 0.5) * 2.0 * self.max_rotation)
        d = r.max_translation * (r.speed_floor + (1.0 - r.speed_floor) * a0)
        lo, hi = self.arena.wall_margin, self.arena.side - self.arena.wall_margin
        x = min(hi, max(lo, pose[0] + d * el.cos(theta)))
        y = min(hi, max(lo, pose[1] + d * el.sin(theta)))
        return np.array([x, y, theta])

    def sample_points(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Camera samples in the robot frame: forward (m), left (m), and cell index.

        Cell by cell (row-major), so the samples of one cell are consecutive.
        """
        fwd, left, cell = zip(*_samples(self.camera))
        return np.array(fwd), np.array(left), np.array(cell, dtype=np.int64)

    def see(self, pose: np.ndarray, floor: np.ndarray) -> np.ndarray:
        """The 37 inputs (36 colour fractions and the bias) seen from `pose`."""
        px, py = float(pose[0]), float(pose[1])
        ct, st = el.cos(pose[2]), el.sin(pose[2])
        n = floor.shape[0]
        scale = n / self.arena.side
        counts = np.zeros(N_INPUTS)
        for f, lt, k in _samples(self.camera):
            wx = px + f * ct - lt * st
            wy = py + f * st + lt * ct
            colour = floor_colour(floor, wx * scale, wy * scale)
            if colour:
                counts[3 * k + colour - 1] += 1.0
        x = counts * (1.0 / self.camera.samples**2)
        x[N_PIXELS] = 1.0
        return x


@functools.cache
def _samples(camera: CameraConfig) -> tuple[tuple[float, float, int], ...]:
    """(forward, left, cell) of each camera sample, cell by cell (Body.sample_points),
    made once per camera: every step of the reference and of the oracle reads them."""
    c, S = camera.cell, camera.samples
    samples = []
    for row in range(ROWS):
        for col in range(COLS):
            for i in range(S):
                for j in range(S):
                    forward = camera.offset + row * c + (i + 0.5) * c / S
                    left = (COLS / 2 - col) * c - (j + 0.5) * c / S
                    samples.append((forward, left, row * COLS + col))
    return tuple(samples)


def floor_colour(floor: np.ndarray, u: float, v: float) -> int:
    """Colour index at raster coordinates (u = x, v = y, in pixels); black outside."""
    n = floor.shape[0]
    if u < 0.0 or v < 0.0 or u >= n or v >= n:
        return 0
    return int(floor[int(v), int(u)])


def wrap_angle(theta: float) -> float:
    """theta mapped into [-pi, pi)."""
    return theta - 2.0 * math.pi * math.floor((theta + math.pi) / (2.0 * math.pi))


def dominant_colour(x: np.ndarray, per_cell: int) -> int:
    """The colour with most samples in view (ties: the lower index); 0 when none is.

    `per_cell` is the number of samples per cell; counting whole samples keeps ties exact.
    """
    counts = np.rint(x[:N_PIXELS] * per_cell).reshape(ROWS * COLS, CHANNELS).sum(axis=0)
    return 0 if counts.max() <= 0 else int(np.argmax(counts)) + 1

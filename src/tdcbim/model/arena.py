"""The arena: a walled square with a flower of hexagons drawn on a black floor.

Spec sheet (all geometry is RECON unless marked FACT; lengths in metres)
------------------------------------------------------------------------
Arena     square [0, side] x [0, side], side 1.0, closed by walls (FACT: walled arena).
          The robot centre is clipped to [margin, side - margin], margin 0.02.
Floor     (FACT) hexagon sides coloured red, green or blue, the rest black (RECON).
          A flower of 7 pointy-top hexagons of side s = 0.14 centred at (0.5, 0.5):
          - the 6 sides of the centre hexagon are RED (the inner ring, a closed loop);
          - the 6 sides shared by neighbouring outer hexagons are GREEN (the spokes,
            each joining a vertex of the inner ring, at radius s, to the outer loop, at
            radius 2s);
          - the 18 sides of the flower's outer perimeter are BLUE (the outer loop).
          Sides are drawn 0.035 wide; where two colours meet, the nearer side wins.
          The floor is rasterised once into `raster x raster` colour indices
          (0 black, 1 red, 2 green, 3 blue); a point is looked up by truncation.
Vertices  inner ring P_k = c + s (cos t_k, sin t_k), spoke ends Q_k = c + 2s (cos t_k,
          sin t_k), t_k = 30 + 60 k degrees, k = 0..5 counter-clockwise from the east.
Sub-tasks six adult sub-tasks, each a start pose on the track and a target disk of
          radius 0.04 centred on the track (FACT: both on a non-black portion). Each needs
          a different sequence of colour-following skills. All loops are closed, so each
          target is reachable whichever way the robot turns at a junction; the shortest
          path (the one the oracle normaliser takes) goes counter-clockwise round a loop:
          1. B      outer loop, middle of hexagon 0's outer side -> 3 sides on (ccw)
          2. R      inner ring, middle of side P1P2 -> 3 sides on (ccw)
          3. G->R   middle of spoke 3 heading in -> middle of inner side P3P4
          4. G->B   middle of spoke 4 heading out -> middle of the next blue side (ccw)
          5. B->G->R blue side ending at Q1, heading to Q1 -> middle of inner side P1P2
          6. R->G->B inner side ending at P5, heading to P5 -> middle of the next blue
             side after Q5 (ccw)
Trials    an adult trial ends (terminated) when the robot centre enters the target disk,
          reward 1, or is cut (truncated) after `trial_timeout` steps, reward 0; either way
          the robot goes back to the sub-task's start pose.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from tdcbim.config import ArenaConfig
from tdcbim.constants import BLACK, BLUE, GREEN, RED


@dataclass(frozen=True)
class SubTask:
    """One adult sub-task: where the robot starts and where its target is."""

    name: str
    colours: str  # the colour sequence its shortest path follows, e.g. "G>R"
    start: tuple[float, float, float]  # x (m), y (m), heading (rad)
    target: tuple[float, float]  # centre of the target disk (m)


def _polar(c, r, deg):
    t = math.radians(deg)
    return (c[0] + r * math.cos(t), c[1] + r * math.sin(t))


@dataclass(frozen=True)
class Floor:
    """The flower of hexagons: its coloured segments and the sub-tasks laid on it."""

    cfg: ArenaConfig

    @property
    def centre(self):
        return (self.cfg.side / 2, self.cfg.side / 2)

    def P(self, k):  # vertex k of the inner ring
        return _polar(self.centre, self.cfg.hex_side, 30 + 60 * (k % 6))

    def Q(self, k):  # outer end of spoke k
        return _polar(self.centre, 2 * self.cfg.hex_side, 30 + 60 * (k % 6))

    def O(self, j, m):  # noqa: E743 (P, Q, O: inner vertex, spoke end, outer vertex)
        """Outer vertex m (0 or 1, counter-clockwise) of outer hexagon j."""
        s = self.cfg.hex_side
        hc = _polar(self.centre, s * math.sqrt(3), 60 * (j % 6))
        return _polar(hc, s, 60 * (j % 6) - 30 + 60 * m)

    def segments(self) -> list[tuple[tuple[float, float], tuple[float, float], int]]:
        """All 30 coloured sides as (a, b, colour)."""
        segs = []
        for k in range(6):
            segs.append((self.P(k), self.P(k + 1), RED))
            segs.append((self.P(k), self.Q(k), GREEN))
        for j in range(6):  # outer perimeter of hexagon j: Q_{j-1} -> O_j0 -> O_j1 -> Q_j
            pts = [self.Q(j - 1), self.O(j, 0), self.O(j, 1), self.Q(j)]
            segs += [(pts[i], pts[i + 1], BLUE) for i in range(3)]
        return segs

    def outer_loop(self) -> list[tuple[float, float]]:
        """The 18 vertices of the blue loop, counter-clockwise, starting at O_00."""
        pts = []
        for j in range(6):
            pts += [self.O(j, 0), self.O(j, 1), self.Q(j)]
        return pts

    def subtasks(self) -> tuple[SubTask, ...]:
        return _subtasks(self)

    def colour_at(self, x: float, y: float) -> int:
        """Exact colour of a floor point (nearest side within half a line width)."""
        best, colour = self.cfg.line_width / 2, BLACK
        for a, b, c in self.segments():
            d = _point_segment_distance(x, y, a, b)
            if d <= best:
                best, colour = d, c
        return colour


def _point_segment_distance(x, y, a, b):
    ax, ay = a
    bx, by = b
    dx, dy = bx - ax, by - ay
    t = ((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy)
    t = min(1.0, max(0.0, t))
    return math.hypot(x - ax - t * dx, y - ay - t * dy)


def _mid(a, b):
    return ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)


def _heading(a, b):
    return math.atan2(b[1] - a[1], b[0] - a[0])


def _subtasks(f: Floor) -> tuple[SubTask, ...]:
    loop = f.outer_loop()  # O00 O01 Q0 O10 O11 Q1 ... (ccw)

    def blue_side(i):  # side i of the blue loop: loop[i] -> loop[i+1]
        return loop[i % 18], loop[(i + 1) % 18]

    def q_index(k):  # index of Q_k in the loop
        return 3 * k + 2

    t = []
    a, b = blue_side(0)  # hexagon 0's outermost side, heading ccw
    a3, b3 = blue_side(3)
    t.append(SubTask("1 outer loop", "B", (*_mid(a, b), _heading(a, b)), _mid(a3, b3)))
    a, b = f.P(1), f.P(2)
    t.append(SubTask("2 inner ring", "R", (*_mid(a, b), _heading(a, b)), _mid(f.P(4), f.P(5))))
    a, b = f.Q(3), f.P(3)
    t.append(SubTask("3 spoke in", "G>R", (*_mid(a, b), _heading(a, b)), _mid(f.P(3), f.P(4))))
    a, b = f.P(4), f.Q(4)
    qa, qb = blue_side(q_index(4))
    t.append(SubTask("4 spoke out", "G>B", (*_mid(a, b), _heading(a, b)), _mid(qa, qb)))
    a, b = blue_side(q_index(1) - 1)
    t.append(SubTask("5 outer to inner", "B>G>R", (*_mid(a, b), _heading(a, b)), _mid(f.P(1), f.P(2))))
    a, b = f.P(4), f.P(5)
    qa, qb = blue_side(q_index(5))
    t.append(SubTask("6 inner to outer", "R>G>B", (*_mid(a, b), _heading(a, b)), _mid(qa, qb)))
    return tuple(t)


@lru_cache(maxsize=8)
def rasterise(cfg: ArenaConfig) -> np.ndarray:
    """The floor as a (raster, raster) uint8 array of colour indices, row = y, col = x.

    Pixel (i, j) holds the colour of the point at the pixel's centre.
    """
    n = cfg.raster
    px = (np.arange(n) + 0.5) * cfg.side / n
    X, Y = np.meshgrid(px, px)  # X[i, j] = x of column j, Y[i, j] = y of row i
    best = np.full((n, n), cfg.line_width / 2)
    out = np.zeros((n, n), np.uint8)
    reach = cfg.line_width / 2 + 2 * cfg.side / n  # farther pixels cannot be on the side
    for (ax, ay), (bx, by), colour in Floor(cfg).segments():
        # only the pixels of the side's bounding box (the same numbers as over the whole floor)
        j0, j1 = np.searchsorted(px, [min(ax, bx) - reach, max(ax, bx) + reach])
        i0, i1 = np.searchsorted(px, [min(ay, by) - reach, max(ay, by) + reach])
        box = np.s_[i0:i1, j0:j1]
        Xb, Yb = X[box], Y[box]
        dx, dy = bx - ax, by - ay
        t = np.clip(((Xb - ax) * dx + (Yb - ay) * dy) / (dx * dx + dy * dy), 0.0, 1.0)
        d = np.hypot(Xb - ax - t * dx, Yb - ay - t * dy)
        hit = d <= best[box]
        best[box] = np.where(hit, d, best[box])
        out[box][hit] = colour
    out.setflags(write=False)
    return out

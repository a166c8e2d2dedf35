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
          sin t_k), t_k = 30 + 60 k degrees, k = 0..5 counter-clockwise from the east;
          O_j0, O_j1 the outer corners of outer hexagon j (centred at angle 60 j), ccw.
Sub-tasks six adult sub-tasks, each a start pose on the track and a target disk of
          radius 0.04 centred on the track (FACT: both on a non-black portion). The floor
          is the same in every layout; `arena.layout` (RECON) picks the six:
Layout    rings (the default; the first layout). All loops are closed, so each target is
          reachable whichever way the robot turns at a junction; the shortest path (the
          one the oracle normaliser takes) goes counter-clockwise round a loop:
          1. B      outer loop, middle of hexagon 0's outer side -> 3 sides on (ccw)
          2. R      inner ring, middle of side P1P2 -> 3 sides on (ccw)
          3. G->R   middle of spoke 3 heading in -> middle of inner side P3P4
          4. G->B   middle of spoke 4 heading out -> middle of the next blue side (ccw)
          5. B->G->R blue side ending at Q1, heading to Q1 -> middle of inner side P1P2
          6. R->G->B inner side ending at P5, heading to P5 -> middle of the next blue
             side after Q5 (ccw)
          Only 5 and 6 need a switch: one follower (red or blue, "go straight, then
          follow") solves 1-4, and one priority rule (blue if in view, else red) 1-4.
Layout    junctions: each sub-task needs a switch of follower at a junction. Starts and
          targets lie a quarter side (0.035 m) from a vertex; "turn" is the branch taken:
          1. G>R>G  spoke 0 near P0 heading in; right onto the ring at P0 (ccw), right
             out at P1 -> spoke 1 near P1
          2. G>R>G  spoke 3 near P3 heading in; left at P3 (cw), left out at P2 ->
             spoke 2 near P2
          3. B>G>R  blue side O21-Q2 near Q2 heading to Q2; in at Q2, right at P2 (ccw),
             on along the ring past P3 -> red side P3P4 near P3
          4. B>G>R  blue side O20-Q1 near Q1 heading to Q1; in at Q1, left at P1 (cw),
             on past P0 -> red side P0P5 near P0
          5. B>G>R>G blue side O31-Q3 near O31 heading to Q3; in at Q3, right at P3
             (ccw), right out at P4 -> spoke 4 near P4
          6. B>G>R>G blue side O10-Q0 near O10 heading to Q0; in at Q0, left at P0 (cw),
             left out at P5 -> spoke 5 near P5
          Why each needs a switch: a follower drives straight where its colour ends, so
          red or green alone leaves the track (at a blue corner, or across the inner
          hexagon); blue alone circles the outer loop, red alone the ring. The same view
          asks for different followers: arriving at a ring junction counter-clockwise,
          3 stays on red (at P3) while 1 and 5 leave onto green (at P1, P4). So no single
          follower reaches any target within the timeout and no priority rule (follow
          the first colour of an order that is in view) solves more than two: red > green
          > blue solves 3 and 4, green first with the right hand 1 and 5, with the left
          2 and 6. The pairs (1, 2), (3, 4), (5, 6) are mirror images: 1, 3 and 5 need
          the red follower to keep right, 2, 4 and 6 left. tests/test_layouts.py checks
          all of this, and that no U-turn or other way round beats the oracle. (A
          follower of any colour, one-handed, goes round one hexagon: it solves 1 or 2.)
Trials    an adult trial ends (terminated) when the robot centre enters the target disk,
          reward 1, or is cut (truncated) after `trial_timeout` steps, reward 0; either way
          the robot goes back to the sub-task's start pose.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from tdcbim import elementary as el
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
    return (c[0] + r * el.cos(t), c[1] + r * el.sin(t))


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
    return el.hypot(x - ax - t * dx, y - ay - t * dy)


def _mid(a, b):
    return ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)


def _heading(a, b):
    return el.atan2(b[1] - a[1], b[0] - a[0])


def _subtasks(f: Floor) -> tuple[SubTask, ...]:
    return {"rings": _rings, "junctions": _junctions}[f.cfg.layout](f)


def _rings(f: Floor) -> tuple[SubTask, ...]:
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


def _on(a, b, fraction):
    """The point `fraction` of the way from a to b."""
    return (a[0] + fraction * (b[0] - a[0]), a[1] + fraction * (b[1] - a[1]))


def _pose(a, b, fraction):
    """The pose `fraction` of the way from a to b, heading towards b."""
    return (*_on(a, b, fraction), _heading(a, b))


def _junctions(f: Floor) -> tuple[SubTask, ...]:
    P, Q, O = f.P, f.Q, f.O  # noqa: E741 (inner vertex, spoke end, outer corner: the spec's names)
    q = 0.25  # starts and targets lie a quarter of a side from a vertex
    return (
        SubTask("1 spoke, ring, spoke (right)", "G>R>G", _pose(Q(0), P(0), 1 - q), _on(P(1), Q(1), q)),
        SubTask("2 spoke, ring, spoke (left)", "G>R>G", _pose(Q(3), P(3), 1 - q), _on(P(2), Q(2), q)),
        SubTask("3 loop to ring (ccw)", "B>G>R", _pose(O(2, 1), Q(2), 1 - q), _on(P(3), P(4), q)),
        SubTask("4 loop to ring (cw)", "B>G>R", _pose(O(2, 0), Q(1), 1 - q), _on(P(0), P(5), q)),
        SubTask("5 loop to spoke (ccw)", "B>G>R>G", _pose(O(3, 1), Q(3), q), _on(P(4), Q(4), q)),
        SubTask("6 loop to spoke (cw)", "B>G>R>G", _pose(O(1, 0), Q(0), q), _on(P(5), Q(5), q)),
    )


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
        ex, ey = Xb - ax - t * dx, Yb - ay - t * dy
        d = np.sqrt(ex * ex + ey * ey)  # IEEE sqrt: the same bits everywhere (np.hypot is the C library's)
        hit = d <= best[box]
        best[box] = np.where(hit, d, best[box])
        out[box][hit] = colour
    out.setflags(write=False)
    return out

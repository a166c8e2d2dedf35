"""Kinematics, wall clipping and the camera on known floor patches."""

import math

import numpy as np
import pytest

from tdcbim.config import Config
from tdcbim.model import kernel
from tdcbim.model.arena import BLUE, GREEN, RED, Floor, rasterise
from tdcbim.model.body import Body, dominant_colour
from tdcbim.model.life import World


@pytest.fixture(scope="module")
def cfg():
    return Config()


@pytest.fixture(scope="module")
def body(cfg):
    return Body(cfg.arena, cfg.robot, cfg.camera)


def test_full_speed_straight_ahead(body):
    """a = (1, 0.5): no turn, 0.01 m along the heading (here north)."""
    pose = body.move(np.array([0.5, 0.5, math.pi / 2]), 1.0, 0.5)
    np.testing.assert_allclose(pose, [0.5, 0.51, math.pi / 2], atol=1e-12)


def test_speed_floor_and_turn(body):
    """a = (0, 1): the slowest translation is half the maximum, 0.005 m, after a turn
    of +30 degrees; a1 = 0 turns -30 degrees."""
    pose = body.move(np.array([0.5, 0.5, 0.0]), 0.0, 1.0)
    t = math.radians(30)
    np.testing.assert_allclose(pose, [0.5 + 0.005 * math.cos(t), 0.5 + 0.005 * math.sin(t), t], atol=1e-12)
    assert body.move(np.array([0.5, 0.5, 0.0]), 0.0, 0.0)[2] == pytest.approx(-t)


def test_commands_outside_the_unit_square_are_clipped(body):
    """a0 = 5 moves no faster than a0 = 1; a1 = -3 turns no more than a1 = 0."""
    p = np.array([0.5, 0.5, 0.0])
    np.testing.assert_allclose(body.move(p, 5.0, -3.0), body.move(p, 1.0, 0.0))


def test_walls_clip_the_robot(body):
    """Driving east from x = 0.975 stops at 1 - margin = 0.98 and stays there."""
    pose = np.array([0.975, 0.5, 0.0])
    for _ in range(5):
        pose = body.move(pose, 1.0, 0.5)
    assert pose[0] == pytest.approx(0.98)
    assert pose[1] == pytest.approx(0.5)


def test_heading_stays_wrapped(body):
    """Twelve +30 degree turns bring the heading back to start, within [-pi, pi)."""
    pose = np.array([0.5, 0.5, 3.0])
    for _ in range(12):
        pose = body.move(pose, 0.0, 1.0)
        assert -math.pi <= pose[2] < math.pi
    assert pose[2] == pytest.approx(3.0)


def test_camera_over_black_floor_sees_nothing(body, cfg):
    """In the arena's corner the floor is black: all 36 inputs 0, bias 1."""
    x = body.see(np.array([0.05, 0.05, 0.0]), rasterise(cfg.arena))
    assert x[:36].sum() == 0 and x[36] == 1.0
    assert dominant_colour(x, 9) == 0


def test_camera_over_a_red_side(body, cfg):
    """Standing on the red side P1P2 (heading along it, west), the red line, 0.035 wide,
    covers the middle columns (2 and 3, each 0.02 wide, fully inside the line) of both
    rows, and nothing green or blue is in view."""
    f = Floor(cfg.arena)
    (ax, ay), (bx, by) = f.P(1), f.P(2)
    pose = np.array([(ax + bx) / 2, (ay + by) / 2, math.atan2(by - ay, bx - ax)])
    x = body.see(pose, rasterise(cfg.arena))
    red = x[0:36:3].reshape(2, 6)
    np.testing.assert_allclose(red[:, 2:4], 1.0)
    np.testing.assert_allclose(red[:, [0, 5]], 0.0)
    assert x[1:36:3].sum() == 0 and x[2:36:3].sum() == 0
    assert dominant_colour(x, 9) == RED


def test_camera_sees_a_line_to_the_left(body, cfg):
    """Turned so that the green spoke 0 runs along the robot's left: green fills the
    left columns, not the right."""
    f = Floor(cfg.arena)
    (ax, ay), (bx, by) = f.P(0), f.Q(0)
    h = math.atan2(by - ay, bx - ax)
    # 0.04 m to the right of the spoke's middle, heading along it
    mx, my = (ax + bx) / 2 + 0.04 * math.sin(h), (ay + by) / 2 - 0.04 * math.cos(h)
    x = body.see(np.array([mx, my, h]), rasterise(cfg.arena))
    green = x[1:36:3].reshape(2, 6)
    assert green[:, :2].sum() > 1.0 and green[:, 4:].sum() == 0
    assert dominant_colour(x, 9) == GREEN


def test_kernel_camera_equals_reference(cfg, body):
    """The numba camera gives the same 37 inputs and dominant colour at 500 random poses
    (on and off the track, at the walls)."""
    world = World.build(cfg)
    rng = np.random.default_rng(0)
    x = np.empty(37)
    for _ in range(500):
        pose = np.array([*rng.uniform(0.02, 0.98, 2), rng.uniform(-math.pi, math.pi)])
        ref = body.see(pose, world.geo.floor)
        dom = kernel.see(world.geo, pose, x)
        np.testing.assert_array_equal(x, ref)
        assert dom == dominant_colour(ref, 9)


def test_raster_matches_exact_geometry(cfg):
    """The rasterised floor agrees with the exact nearest-side colour at pixel centres."""
    floor = rasterise(cfg.arena)
    f = Floor(cfg.arena)
    rng = np.random.default_rng(1)
    n = cfg.arena.raster
    for i, j in rng.integers(0, n, (300, 2)):
        assert floor[i, j] == f.colour_at((j + 0.5) / n, (i + 0.5) / n)
    assert {RED, GREEN, BLUE} <= set(np.unique(floor))

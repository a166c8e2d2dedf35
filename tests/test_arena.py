"""The six sub-tasks are well posed: on the track, solvable by the oracle, distinct."""

import itertools

import numpy as np
import pytest

from tdcbim.config import Config
from tdcbim.model import oracle
from tdcbim.model.arena import BLACK, Floor, rasterise


@pytest.fixture(scope="module")
def cfg():
    return Config()


@pytest.fixture(scope="module")
def tasks(cfg):
    return Floor(cfg.arena).subtasks()


def test_floor_has_thirty_sides(cfg):
    """6 red inner sides, 6 green spokes, 18 blue outer sides."""
    colours = [c for *_, c in Floor(cfg.arena).segments()]
    assert [colours.count(c) for c in (1, 2, 3)] == [6, 6, 18]


def test_starts_and_targets_lie_on_coloured_track(cfg, tasks):
    """(a) Every start and target centre is on a non-black floor point."""
    f = Floor(cfg.arena)
    for t in tasks:
        assert f.colour_at(t.start[0], t.start[1]) != BLACK, t.name
        assert f.colour_at(*t.target) != BLACK, t.name


def test_start_colour_is_the_first_of_the_sequence(cfg, tasks):
    """Each sub-task starts on the first colour of its colour sequence."""
    f = Floor(cfg.arena)
    for t in tasks:
        assert f.colour_at(t.start[0], t.start[1]) == oracle.CODE[t.colours[0]], t.name


@pytest.mark.parametrize("k", range(6))
def test_oracle_reaches_every_target_whichever_branch(cfg, tasks, k):
    """(b) Composed ideal colour followers reach the target, left- or right-handed,
    within the trial timeout, using the colours of the sub-task's sequence in order."""
    for hand in (1, -1):
        trial = oracle.trial(cfg, tasks[k], hand)
        assert trial.steps is not None, (tasks[k].name, hand)
        used = [c for c, _ in itertools.groupby(trial.followers)]
        assert used == [oracle.CODE[c] for c in tasks[k].colours.split(">")], (tasks[k].name, hand)


def test_subtasks_need_different_expert_sequences(tasks):
    """(c) The six sub-tasks follow six different colour sequences."""
    assert len({t.colours for t in tasks}) == 6


def test_one_table_cannot_serve_all_tasks(cfg, tasks):
    """(c) Each task's own table fails (times out or is slower) on some other task,
    so no single colour -> expert map is best for all six."""
    rates = oracle.reward_rates(cfg)
    for t in tasks:
        worse = 0
        for k, other in enumerate(tasks):
            steps = [oracle.trial(cfg, other, h, t.colours).steps for h in (1, -1)]
            best = min((s for s in steps if s), default=None)
            if best is None or 1 / best < rates[k] - 1e-12:
                worse += 1
        assert worse >= 1, t.name


def test_oracle_rate_is_an_upper_bound_of_its_variants(cfg, tasks):
    """The normaliser is the best of the left- and right-handed oracles."""
    rates = oracle.reward_rates(cfg)
    for k, t in enumerate(tasks):
        for hand in (1, -1):
            assert 1 / oracle.trial(cfg, t, hand).steps <= rates[k] + 1e-12


def test_raster_is_cached_and_read_only(cfg):
    floor = rasterise(cfg.arena)
    assert floor is rasterise(cfg.arena)
    assert not floor.flags.writeable
    assert floor.shape == (cfg.arena.raster, cfg.arena.raster) and floor.dtype == np.uint8


@pytest.mark.parametrize("line_width, raster", [(0.035, 256), (0.08, 300), (0.01, 512)])
def test_raster_equals_the_whole_floor_computation(line_width, raster):
    """Rasterising side by side within bounding boxes gives the very pixels of computing
    every side's distance over the whole floor."""
    from tdcbim.config import ArenaConfig

    cfg = ArenaConfig(line_width=line_width, raster=raster)
    px = (np.arange(raster) + 0.5) * cfg.side / raster
    X, Y = np.meshgrid(px, px)
    best = np.full((raster, raster), line_width / 2)
    want = np.zeros((raster, raster), np.uint8)
    for (ax, ay), (bx, by), colour in Floor(cfg).segments():
        dx, dy = bx - ax, by - ay
        t = np.clip(((X - ax) * dx + (Y - ay) * dy) / (dx * dx + dy * dy), 0.0, 1.0)
        d = np.hypot(X - ax - t * dx, Y - ay - t * dy)
        hit = d <= best
        best = np.where(hit, d, best)
        want[hit] = colour
    assert np.array_equal(rasterise(cfg), want)


def test_the_normaliser_is_made_once_per_arena_robot_camera_and_timeout(cfg, monkeypatch):
    """A config that differs in what the oracle's trials do not read (the adult phase's
    length, the learning rates) gets the cached rates; another trial timeout runs the
    trials again, and so would a change of the arena."""
    ran = []
    real = oracle._reward_rates
    monkeypatch.setattr(oracle, "_RATES", {})
    monkeypatch.setattr(oracle, "_reward_rates", lambda c: ran.append(c) or real(c))
    first = oracle.reward_rates(cfg)
    assert oracle.reward_rates(cfg.replace(life__adult_steps=7, learning__gamma=0.5)) is first and len(ran) == 1
    oracle.reward_rates(cfg.replace(life__trial_timeout=499))
    assert len(ran) == 2

"""The honest performance scale: no policy beats the upper bound of any policy, and it is tight.

The bound (model/bounds.py, flight; docs/model.md, "Two performance scales"): the straight
line from the start to the target at top speed, the trial restarting from the start.
Performance against it is the oracle-scale number times flight steps / the oracle's steps.
"""

import math

import numpy as np
import pytest

from helpers import ROOT
from tdcbim.config import Config
from tdcbim.constants import TASK_IDS
from tdcbim.data.rows import PERF, PERF_UPPER
from tdcbim.data.tables import build, build_table
from tdcbim.experiments.handmade import handmade_genome
from tdcbim.model import bounds, oracle
from tdcbim.model.arena import Floor
from tdcbim.model.body import Body, wrap_angle
from tdcbim.model.life import live

LAYOUTS = ("rings", "junctions")


def _cfg(layout: str, base: dict | None = None) -> Config:
    data = dict(base or {})
    return Config.from_dict(data | {"arena": dict(data.get("arena", {}), layout=layout)})


def _oracle_steps(cfg: Config) -> list[int]:
    return [round(1 / r) for r in oracle.reward_rates(cfg)]


def _beeline(cfg: Config, task) -> int | None:
    """Moves of a blind policy: turn towards the target (at most max_rotation a step), full speed."""
    body = Body(cfg.arena, cfg.robot, cfg.camera)
    pose = np.array(task.start, float)
    for step in range(1, cfg.life.trial_timeout + 1):
        want = math.atan2(task.target[1] - pose[1], task.target[0] - pose[0])
        turn = max(-1.0, min(1.0, wrap_angle(want - pose[2]) / body.max_rotation))
        pose = body.move(pose, 1.0, 0.5 + turn / 2)
        if math.hypot(pose[0] - task.target[0], pose[1] - task.target[1]) < cfg.arena.target_radius:
            return step
    return None


def test_the_factor_is_the_bound_over_the_oracle_worked_out_by_hand():
    """rings sub-task 3: start and target 0.07 m from P3 on sides 120 degrees apart, so the
    straight line is 0.14 sin 60 = 0.1212 m; less the radius 0.04, at 0.01 m a step: 9
    steps. The oracle follows the line in 10, so its scale is 9 / 10 of the bound's."""
    cfg = Config()
    task = Floor(cfg.arena).subtasks()[2]
    assert bounds.flight_length(task) == pytest.approx(0.14 * math.sin(math.pi / 3), abs=1e-12)
    assert bounds.flight_steps(cfg)[2] == 9 and _oracle_steps(cfg)[2] == 10
    assert bounds.to_upper(cfg)[2] == 0.9
    assert bounds.upper_rates(cfg)[2] == 1 / 9


@pytest.mark.parametrize("layout", LAYOUTS)
def test_the_bound_is_attained_by_a_blind_beeline_and_never_beaten_by_the_oracle(layout):
    """A policy that turns towards the target and drives at top speed reaches every target
    in exactly the bound's steps (the turn of at most 90 degrees costs nothing), so the
    bound is the least any command sequence needs; the oracle needs as many or more."""
    cfg = _cfg(layout)
    flight = bounds.flight_steps(cfg)
    assert [_beeline(cfg, t) for t in Floor(cfg.arena).subtasks()] == list(flight)
    assert all(f <= o for f, o in zip(flight, _oracle_steps(cfg)))


@pytest.mark.parametrize(
    "layout, lowest",
    [("rings", (0.94, 0.59, 0.89, 0.89, 0.91, 0.91)), ("junctions", (0.87, 0.87, 0.93, 0.93, 0.86, 0.88))],
)
def test_the_oracle_scores_close_to_the_bound_but_not_above_it(layout, lowest):
    """The oracle's own adult score against the bound, (N - 1) // L rewards in N steps
    (a trial of L moves gives a reward every L steps) times flight steps / N, measured:
    rings 0.942, 0.600, 0.900, 0.900, 0.912, 0.912 (sub-task 2 crosses the inner hexagon:
    21 steps against the oracle's 35 round the ring); junctions 0.874, 0.874, 0.930,
    0.930, 0.860, 0.885. At most 1, and never below `lowest`."""
    cfg = _cfg(layout)
    N = cfg.life.adult_steps
    score = [(N - 1) // L * F / N for L, F in zip(_oracle_steps(cfg), bounds.flight_steps(cfg))]
    assert all(s <= 1 for s in score)
    assert all(s >= low for s, low in zip(score, lowest)), score
    assert all(f <= 1 for f in bounds.to_upper(cfg))


@pytest.mark.parametrize("layout", LAYOUTS)
def test_hand_made_reinforcers_and_straight_ahead_experts_stay_under_the_bound(layout):
    """Lives of the hand-made reinforcers (a childhood, then the adult selector) and of
    experts that all drive straight ahead at top speed score at most 1 against the bound
    on every sub-task."""
    cfg = _cfg(layout, {"life": {"childhood_steps": 3000, "adult_steps": 600}})
    factors = np.array(bounds.to_upper(cfg))
    hand = live("reinforcers", handmade_genome(cfg.life.n_experts), 5, cfg)
    straight = np.zeros((cfg.life.n_experts, 2, 37))
    straight[:, 0, -1], straight[:, 1, -1] = 30.0, 0.0  # sigmoid(30) = 1: full speed; sigmoid(0) = 0.5: no turn
    ahead = live("experts", straight.ravel(), 5, cfg)
    for result in (hand, ahead):
        upper = result.performance * factors
        assert (upper <= 1).all(), (result.condition, upper)


def test_the_tables_carry_the_bound_beside_the_oracle_scale(tiny_log):
    """The tiny evolution logs' tables: perf_upper_<k> = perf_<k> x factor k, fitness_upper
    their mean, every one at most 1; a table with performance is refused without the bound."""
    logs = [tiny_log(c, 0) for c in ("reinforcers", "experts", "experts_selector")]
    factors = np.array(bounds.to_upper(Config.from_dict({})))
    for name in ("evolution", "elites"):
        df = build_table(name, logs, upper=bounds.to_upper)
        assert list(df.columns[-7:]) == ["fitness_upper", *PERF_UPPER]
        assert np.allclose(df[PERF_UPPER].to_numpy(), df[PERF].to_numpy() * factors, rtol=1e-15, atol=0)
        assert np.allclose(df.fitness_upper, df[PERF_UPPER].mean(axis=1), rtol=1e-15, atol=0)
        assert (df[PERF_UPPER].to_numpy() <= 1).all()
    with pytest.raises(ValueError, match="needs `upper`"):
        build_table("evolution", logs)


@pytest.mark.slow
def test_the_published_evolved_actors_beat_the_oracle_but_not_the_bound():
    """The paper-scale logs (docs/results/paper), measured when written: evolved actors
    score up to 1.22 on the oracle's scale (sub-task 2, across the inner hexagon; 1.11 on
    3 and 4), the learning tests' windows up to 1.11; against the bound at most 0.9999.
    Every generation, elite and window stays at most 1 (a window of W steps holds at most
    ceil(W / L) rewards, so it may pass 1 by L / W; a whole adult life may not)."""
    folder = ROOT / "docs/results/paper"
    evolution = sorted((folder / "evolution").glob("*/run*.mcap"))
    assert evolution
    for name, built in build(["evolution", "elites"], evolution, upper=bounds.to_upper).items():
        df = built.table
        assert (df[PERF_UPPER].to_numpy() <= 1).all(), name
        assert (df.fitness_upper <= 1).all(), name
    learning = build_table("learning", sorted((folder / "learning").glob("*/run*.mcap")), upper=bounds.to_upper)
    window = int(learning.step_end.min())
    slack = max(bounds.flight_steps(Config.from_file(folder / "config/learn.yaml"))) / window
    assert (learning.performance_upper <= 1 + slack).all()
    assert len(TASK_IDS) == len(PERF_UPPER)

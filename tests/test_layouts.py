"""The sub-task layouts (arena.layout): `junctions` needs composition, `rings` does not.

Policies run in the Gymnasium env (the kernel's camera and kinematics, bit for bit the
model's; tests/test_env.py), each trial cut at the config's trial_timeout (500 steps).
Policies tried, from every sub-task's start:
  followers  the oracle's ideal follower of one colour (R, G or B), left or right hand,
             going straight where its colour is out of view; and of any colour
  rules      a priority order of the colours (the first in view is followed), either hand
  U-turns    6 steps of full rotation (left or right, slow or fast), then any of the above
  across     k x 30 degrees of rotation, then n steps straight (across black), then a rule
  cuts       the oracle, driving straight for n steps from its step s on
"""

import functools
import itertools

import numpy as np
import pytest

from tdcbim.config import Config
from tdcbim.constants import BLACK, COLS, N_INPUTS, N_TASKS, ROWS, TASK_IDS
from tdcbim.env import HexArenaEnv
from tdcbim.model import bounds, oracle
from tdcbim.model.arena import Floor
from tdcbim.model.world import World

LEFT, RIGHT = 1, -1
ORDERS = list(itertools.permutations((1, 2, 3)))  # red 1, green 2, blue 3
STRAIGHT = (1.0, 0.5)


def _cfg(layout: str) -> Config:
    return Config.from_dict({"arena": {"layout": layout}})


def _in_view(x, colour):
    return any(x[3 * j + colour - 1] > 0 for j in range(ROWS * COLS))


def follower(colour, hand):
    return lambda x, t: oracle.follow(x, colour, hand)


def any_colour(hand):
    """The follower of whatever colour is in view: coverage summed over the channels."""

    def act(x, t):
        y = np.zeros(N_INPUTS)
        y[0 : 3 * ROWS * COLS : 3] = x[: 3 * ROWS * COLS].reshape(-1, 3).sum(axis=1)
        return oracle.follow(y, 1, hand)

    return act


def rule(order, hand):
    def act(x, t):
        for c in order:
            if _in_view(x, c):
                return oracle.follow(x, c, hand)
        return STRAIGHT

    return act


def prefixed(commands, then):
    """`commands` first, one a step, then the policy `then`."""
    return lambda x, t: commands[t] if t < len(commands) else then(x, t)


def _basic():
    pols = {f"{'RGB'[c - 1]} follower {'LR'[h < 0]}": follower(c, h) for c in (1, 2, 3) for h in (LEFT, RIGHT)}
    pols |= {f"any follower {'LR'[h < 0]}": any_colour(h) for h in (LEFT, RIGHT)}
    pols |= {
        f"rule {''.join('RGB'[c - 1] for c in o)} {'LR'[h < 0]}": rule(o, h) for o in ORDERS for h in (LEFT, RIGHT)
    }
    return pols


def trial(cfg, k, policy, steps=None):
    """(steps to the target or None, whether the centre kept to the coloured line)."""
    env = HexArenaEnv(task=TASK_IDS[k], config=cfg)
    x, info = env.reset()
    poses = []
    for t in range(steps or cfg.life.trial_timeout):
        x, reward, terminated, truncated, info = env.step(np.array(policy(x, t), dtype=float))
        poses.append(info["pose"][:2])
        if terminated:
            return t + 1, _on_line(cfg, np.array(poses))
        if truncated:
            break
    return None, _on_line(cfg, np.array(poses))


def _on_line(cfg, points):
    segs = Floor(cfg.arena).segments()
    gap = np.full(len(points), np.inf)
    for (ax, ay), (bx, by), _ in segs:
        d = np.array([bx - ax, by - ay])
        rel = points - (ax, ay)
        t = np.clip(rel @ d / (d @ d), 0.0, 1.0)
        gap = np.minimum(gap, np.hypot(*(rel - t[:, None] * d).T))
    return bool(gap.max() <= cfg.arena.line_width / 2)


def _oracle_policy(task, hand):
    return lambda x, t: oracle.follow(x, oracle.table_pick(x, task.colours), hand)


@functools.lru_cache(maxsize=2)
def _runs(layout):
    """layout, cfg, and per sub-task: the oracle's steps and {family: {policy: (steps, on line)}}."""
    cfg = _cfg(layout)
    tasks = Floor(cfg.arena).subtasks()
    rates = oracle.reward_rates(cfg)
    out = []
    for k, task in enumerate(tasks):
        L = round(1 / rates[k])
        basic = _basic()
        fam = {"plain": {name: trial(cfg, k, p) for name, p in basic.items()}}
        fam["U-turns"] = {
            f"U-turn a0={a0} a1={a1}, {name}": trial(cfg, k, prefixed([(a0, a1)] * 6, p), L + 6)
            for a0 in (0.0, 1.0)
            for a1 in (0.0, 1.0)
            for name, p in basic.items()
        }
        fam["across"] = {
            f"turn {turns}x{a1}, straight {n}, {name}": trial(
                cfg, k, prefixed([(1.0, a1)] * turns + [STRAIGHT] * n, p), L
            )
            for turns in (1, 2, 3, 4)
            for a1 in (0.0, 1.0)
            for n in (0, 6, 12, 18, 24)
            for name, p in basic.items()
            if name.startswith("rule")
        }
        hand = (
            LEFT
            if (oracle.trial(cfg, task, LEFT).steps or 10**9) <= (oracle.trial(cfg, task, RIGHT).steps or 10**9)
            else RIGHT
        )
        best = _oracle_policy(task, hand)
        fam["cuts"] = {
            f"oracle, straight {n} from step {s}": trial(cfg, k, _cut(best, s, n), L)
            for s in range(0, L, 4)
            for n in (4, 8, 12, 16, 20)
        }
        out.append({"task": task, "oracle": L, "families": fam})
    return layout, cfg, out


@pytest.fixture(params=["rings", "junctions"])
def runs(request):
    return _runs(request.param)


def _cut(policy, start, n):
    return lambda x, t: STRAIGHT if start <= t < start + n else policy(x, t)


def _solved(entry, prefix):
    return {name for name, (steps, _) in entry["families"]["plain"].items() if name.startswith(prefix) and steps}


# ---------------------------------------------------------------- (a) well posed


@pytest.mark.parametrize("layout", ["rings", "junctions"])
def test_starts_and_targets_lie_on_coloured_track_and_start_on_the_first_colour(layout):
    cfg = _cfg(layout)
    f = Floor(cfg.arena)
    tasks = f.subtasks()
    assert len(tasks) == N_TASKS
    for t in tasks:
        assert f.colour_at(*t.start[:2]) == oracle.CODE[t.colours[0]], t.name
        assert f.colour_at(*t.target) != BLACK, t.name


def test_everything_downstream_takes_the_layout_in_use():
    """The world (normaliser, kernel loops), the env and the oracle's command all read arena.layout."""
    cfg = _cfg("junctions")
    tasks = Floor(cfg.arena).subtasks()
    assert tasks != Floor(Config().arena).subtasks()
    assert World.build(cfg).tasks == tasks
    assert World.build(cfg).rates == oracle.reward_rates(cfg) != oracle.reward_rates(Config())
    for k, task in enumerate(tasks):
        env = HexArenaEnv(task=TASK_IDS[k], config={"arena": {"layout": "junctions"}})
        _, info = env.reset()
        assert tuple(info["pose"]) == task.start


# ---------------------------------------------------------------- (b) the oracle solves them


@pytest.mark.parametrize("k", range(N_TASKS))
def test_junctions_oracle_reaches_every_target_by_its_sequence_and_its_better_hand_is_the_normaliser(k):
    """Followers in the order of the sequence (a start a quarter side before a junction
    sees the next colour at once, so the first follower may not act at all)."""
    cfg = _cfg("junctions")
    task = Floor(cfg.arena).subtasks()[k]
    steps = {h: oracle.trial(cfg, task, h) for h in (LEFT, RIGHT)}
    done = {h: t for h, t in steps.items() if t.steps}
    assert done, task.name
    seq = [oracle.CODE[c] for c in task.colours.split(">")]
    for t in done.values():
        assert [c for c, _ in itertools.groupby(t.followers)] in (seq, seq[1:]), task.name
    assert oracle.reward_rates(cfg)[k] == 1 / min(t.steps for t in done.values())


# ---------------------------------------------------------------- (c) composition is needed


def test_junctions_no_single_follower_reaches_any_target():
    """Neither colour alone: red or green drives off the track, blue circles the loop."""
    for e in _runs("junctions")[2]:
        assert not _solved(e, "R follower") | _solved(e, "G follower") | _solved(e, "B follower"), e["task"].name


def test_junctions_no_priority_rule_solves_more_than_two_and_the_pairs_need_opposite_hands():
    out = _runs("junctions")[2]
    solves = {name: [k + 1 for k, e in enumerate(out) if e["families"]["plain"][name][0]] for name in _basic()}
    rules = {n: s for n, s in solves.items() if n.startswith("rule")}
    assert max(len(s) for s in rules.values()) == 2
    assert rules["rule RGB L"] == rules["rule RGB R"] == [3, 4]
    assert rules["rule GRB R"] == rules["rule GBR R"] == [1, 5]
    assert rules["rule GRB L"] == rules["rule GBR L"] == [2, 6]
    # a follower of any colour with one hand goes round one hexagon: it solves 1 or 2 only
    assert solves["any follower R"] == [1] and solves["any follower L"] == [2]


def test_junctions_colour_sequences_are_not_mostly_the_same():
    seqs = [t.colours for t in Floor(_cfg("junctions").arena).subtasks()]
    assert len(set(seqs)) == 3 and max(seqs.count(s) for s in seqs) == 2


def test_rings_a_single_follower_or_one_priority_rule_solves_sub_tasks_1_to_4():
    """What junctions mends: on rings, red-right reaches 2 and 3 and blue-left 1 and 4 at
    the oracle's speed, and "blue if in view, else red" reaches all four."""
    out = _runs("rings")[2]
    plain = [e["families"]["plain"] for e in out]
    assert [plain[k]["R follower R"][0] for k in (1, 2)] == [out[1]["oracle"], out[2]["oracle"]]
    assert [plain[k]["B follower L"][0] for k in (0, 3)] == [out[0]["oracle"], out[3]["oracle"]]
    for hand in "LR":
        assert all(plain[k][f"rule BRG {hand}"][0] for k in range(4))
    assert len(set(t.colours for t in Floor(Config().arena).subtasks())) == 6


# ---------------------------------------------------------------- (d) no shortcut


def test_no_u_turn_and_no_other_way_round_beats_the_oracle(runs):
    """Every follower and rule, either hand, with or without a U-turn first, takes at
    least the oracle's steps (the normaliser's best hand)."""
    layout, _, out = runs
    for e in out:
        for fam in ("plain", "U-turns"):
            fast = {n: s for n, (s, _) in e["families"][fam].items() if s and s < e["oracle"]}
            assert not fast, (layout, e["task"].name, fast)


def test_driving_across_black_gains_at_most_what_the_flight_bound_allows(runs):
    """Turning off the track and driving straight across black, or cutting a corner of
    the oracle's path: junctions gains at most 17% over the oracle, the straight line's
    own margin (1.07 to 1.16); rings gains 59% on sub-task 2 (across the inner hexagon)."""
    layout, cfg, out = runs
    gain = []
    for k, e in enumerate(out):
        best = min((s for fam in ("across", "cuts") for s, _ in e["families"][fam].values() if s), default=e["oracle"])
        assert best >= bounds.flight_steps(cfg)[k], e["task"].name
        gain.append(e["oracle"] / best)
    if layout == "junctions":
        assert max(gain) <= 1.17
    else:
        assert gain[1] > 1.5 and max(gain[k] for k in (0, 2, 3, 4, 5)) <= 1.12


# ---------------------------------------------------------------- the honest upper bound


def test_bounds_hold_for_every_policy_tried_and_the_oracle(runs):
    """flight <= track <= the oracle's steps; every policy tried needs at least the
    flight steps, and one that kept its centre on the line at least the track steps."""
    layout, cfg, out = runs
    track, flight = bounds.track_steps(cfg), bounds.flight_steps(cfg)
    for k, e in enumerate(out):
        assert flight[k] <= track[k] <= e["oracle"], e["task"].name
        for fam in e["families"].values():
            for name, (steps, on_line) in fam.items():
                if steps:
                    assert steps >= (track[k] if on_line else flight[k]), (layout, e["task"].name, name)


def test_track_length_round_a_corner_is_worked_out_by_hand():
    """From the middle of P0P1 to the middle of P1P2 the shortest path on a line of
    half-width w = 0.0175 bends at the inner corner, w / sin 60 = 0.0202 from P1 on the
    bisector: 2 * hypot(0.07 cos 60 - 0.0202, 0.07 sin 60) = 0.12478 m (the centreline:
    0.14 m); less the target radius 0.04, at 0.01 m a step: 9 steps."""
    cfg = Config()
    f = Floor(cfg.arena)
    a, b, c = f.P(0), f.P(1), f.P(2)
    mid = lambda p, q: ((p[0] + q[0]) / 2, (p[1] + q[1]) / 2)  # noqa: E731
    heading = np.arctan2(b[1] - a[1], b[0] - a[0])
    task = type(f.subtasks()[0])("corner", "R", (*mid(a, b), heading), mid(b, c))
    w = cfg.arena.line_width / 2
    want = 2 * np.hypot(0.07 * np.cos(np.pi / 3) - w / np.sin(np.pi / 3), 0.07 * np.sin(np.pi / 3))
    assert bounds.track_length(cfg, task) == pytest.approx(want, abs=1e-9)
    assert bounds.steps_for(cfg, want) == 9
    assert bounds.flight_length(task) == pytest.approx(0.07 * np.sqrt(3), abs=1e-12)

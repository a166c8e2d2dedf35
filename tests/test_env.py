"""The arena as a Gymnasium environment (tdcbim.env): Gymnasium's checker passes for v0 and
v1, a seeded reset is deterministic, a scripted command sequence gives, step by step, the
very poses, inputs, rewards and trial ends of the model's adult loops (kernel and
reference), and v1 (u = 2a - 1, float32) steps as v0 does."""

import math
import re
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces
from gymnasium.utils.env_checker import check_env

from helpers import ROOT
from tdcbim.config import Config
from tdcbim.constants import N_INPUTS, TASK_IDS, TRACK_RGB
from tdcbim.env import ENV_ID, ENV_ID_V1, HexArenaEnv
from tdcbim.model import kernel, oracle, reference
from tdcbim.model.selector import SELECTOR_RULES
from tdcbim.model.state import AdultParams, AdultRecord, Brain, Carry
from tdcbim.model.world import World

# Gymnasium's rule: making an id with a newer version warns that it is out of date (one test checks it)
pytestmark = pytest.mark.filterwarnings("ignore:.*HexArena-v0 is out of date:DeprecationWarning")

TIMEOUT = 50  # longer than every oracle trial of the best hand (10-35 steps)
HAND = {1: 1, 2: 1, 3: -1, 4: 1, 5: -1, 6: 1}  # the oracle's faster hand per sub-task


def _cfg():
    return Config.from_dict({"life": {"trial_timeout": TIMEOUT}})


def _exact(a: float) -> float:
    """A command on a grid of 1/1024: 0.5 + (a - 0.5) gives it back exactly, so the loops'
    actor (sigmoid(0) = 0.5 plus noise z = a - 0.5) executes exactly this command."""
    return round(a * 1024) / 1024


def _scripted_run(task: int, symmetric: bool = False):
    """The env driven by a script: the oracle's follower (commands on the 1/1024 grid) to
    the target, then turning on the spot (a = (0, 1)) to the timeout, then one more step.
    With `symmetric` (v1), each command a is sent as u = 2a - 1 in float32 (exact on the grid).

    Returns the commands, the inputs each was chosen on and the pose it started from,
    the pose it reached, and each step's reward, terminated and truncated."""
    env = HexArenaEnv(task=task, config=_cfg(), symmetric=symmetric)
    seq = env.world.tasks[TASK_IDS.index(task)].colours
    obs, info = env.reset(seed=0)
    rows = []
    for phase in ("oracle", "turn", "after"):
        for _ in range(TIMEOUT):
            if phase == "oracle":
                a0, a1 = oracle.follow(obs, oracle.table_pick(obs, seq), HAND[task])
                a = (_exact(a0), _exact(a1))
            else:
                a = (0.0, 1.0)
            u = np.array(a) * 2 - 1 if symmetric else np.array(a)
            nxt, r, term, trunc, nxt_info = env.step(u.astype(env.action_space.dtype))
            rows.append((a, obs, info["pose"], nxt_info["pose"], r, term, trunc))
            obs, info = nxt, nxt_info
            if term or trunc or phase == "after":
                obs, info = env.reset()
                break
    return rows


def _loop_state(world, task):
    """One frozen expert with zero weights and noise sd 1 (so the command is 0.5 + z) and
    a selector that does not learn, on sub-task `task`, for the adult loops."""
    k, cfg = TASK_IDS.index(task), world.cfg
    zeros = np.zeros((1, N_INPUTS))
    brain = Brain(
        Wa=np.zeros((1, 2, N_INPUTS)), Wc=zeros.copy(), G=zeros.copy(), Ws=zeros.copy(), Vs=np.zeros(N_INPUTS)
    )
    tx, ty = world.tasks[k].target
    rule = SELECTOR_RULES.index(cfg.learning.selector_rule)
    p = AdultParams(
        gamma=cfg.learning.gamma,
        lr_c=0.0,
        lr_a=0.0,
        sd=1.0,
        tx=tx,
        ty=ty,
        radius=cfg.arena.target_radius,
        timeout=TIMEOUT,
        window=1,
        rule=rule,
    )
    start = np.array(world.tasks[k].start)
    return brain, p, start, Carry.start(start, 1)


@pytest.mark.parametrize("task", TASK_IDS)
def test_scripted_commands_give_the_adult_loops_poses_inputs_rewards_and_trial_ends(task):
    """Step by step and bit for bit, against kernel.adulthood (one step per call) and
    reference.adulthood (its trace), including a target hit (terminated, reward 1) and a
    timeout (truncated); and against the reference body's see and move."""
    rows = _scripted_run(task)
    kinds = [(term, trunc) for *_, term, trunc in rows]
    assert kinds.count((True, False)) == 1 and kinds.count((False, True)) == 1, "no hit or no timeout"
    assert [r for *_, r, _, _ in rows].count(1.0) == 1
    assert kinds.index((False, True)) - kinds.index((True, False)) == TIMEOUT  # a whole trial after the hit
    world = World.build(_cfg())
    n = len(rows)
    z = np.array([a for a, *_ in rows]) - 0.5
    u = np.zeros(n)

    brain, p, start, carry = _loop_state(world, task)
    rec = AdultRecord.empty(n, 1)
    for i, (a, obs, _, pose_after, *_) in enumerate(rows):
        kernel.adulthood(world, brain, carry, rec, p, start, u[i : i + 1], z[i : i + 1], i)
        assert carry.a_prev.tolist() == list(a), f"step {i}: the loop executed another command"
        assert np.array_equal(carry.x_prev, obs), f"step {i}: other inputs than the kernel's"
        assert np.array_equal(carry.pose, pose_after), f"step {i}: another pose than the kernel's"
    # the loop tests the pose a command reached at the next step: window i + 1 counts step i's end
    for i, (*_, r, term, trunc) in enumerate(rows[:-1]):
        assert (rec.rewards[i + 1], rec.trials[i + 1]) == (r, float(term or trunc)), f"step {i}"

    brain, p, start, carry = _loop_state(world, task)
    rec = AdultRecord.empty(n, 1)
    seen = []
    reference.adulthood(
        world, brain, carry, rec, p, start, u, z, 0, trace=lambda t, pose, k, prob, x, *_: seen.append((pose.copy(), x))
    )
    for i, (_, obs, pose_before, *_) in enumerate(rows):
        assert np.array_equal(seen[i][1], obs) and np.array_equal(seen[i][0], pose_before), f"step {i}"
    assert np.array_equal(carry.pose, rows[-1][3])
    for i, (*_, r, term, trunc) in enumerate(rows[:-1]):
        assert (rec.rewards[i + 1], rec.trials[i + 1]) == (r, float(term or trunc)), f"step {i}"

    body, floor = world.body, world.geo.floor
    for i, (a, obs, pose_before, pose_after, *_) in enumerate(rows):
        assert np.array_equal(body.see(pose_before, floor), obs), f"step {i}"
        assert np.array_equal(body.move(pose_before, *a), pose_after), f"step {i}"


@pytest.mark.parametrize("task", TASK_IDS)
def test_v1_sent_u_equal_to_2a_minus_1_steps_as_v0_with_float32_inputs(task):
    """The same poses, rewards and ends, bit for bit; each input is v0's rounded to float32."""
    v0, v1 = _scripted_run(task), _scripted_run(task, symmetric=True)
    assert len(v0) == len(v1)
    for i, ((a, obs, before, after, *ends), (b, obs1, before1, after1, *ends1)) in enumerate(zip(v0, v1)):
        assert a == b and ends == ends1, f"step {i}"
        assert np.array_equal(before, before1) and np.array_equal(after, after1), f"step {i}"
        assert obs1.dtype == np.float32 and np.array_equal(obs1, obs.astype(np.float32)), f"step {i}"


def test_the_two_ids_spaces():
    """v0: the command in Box(0, 1), float64; v1: Box(-1, 1), float32, observation too.
    Making v0 warns that v1 is newer, as Gymnasium does for every older version."""
    with pytest.warns(DeprecationWarning, match="HexArena-v0 is out of date.*`v1`"):
        v0 = gym.make(ENV_ID).unwrapped
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        v1 = gym.make(ENV_ID_V1).unwrapped
    assert v0.action_space == spaces.Box(0.0, 1.0, (2,), np.float64) and not v0.symmetric
    assert v0.observation_space == spaces.Box(0.0, 1.0, (N_INPUTS,), np.float64)
    assert v1.action_space == spaces.Box(-1.0, 1.0, (2,), np.float32) and v1.symmetric
    assert v1.observation_space == spaces.Box(0.0, 1.0, (N_INPUTS,), np.float32)
    assert v0.reset(seed=0)[0].dtype == np.float64 and v1.reset(seed=0)[0].dtype == np.float32
    # u = (0, 1) is the command (0.5, 1): v0's pose after that command
    v0.reset(seed=0, options={"task": 3})
    v1.reset(seed=0, options={"task": 3})
    assert np.array_equal(v0.step([0.5, 1.0])[4]["pose"], v1.step([0.0, 1.0])[4]["pose"])
    with pytest.raises(TypeError, match="symmetric: expected True"):
        HexArenaEnv(symmetric=1)


@pytest.mark.parametrize("env_id", [ENV_ID, ENV_ID_V1])
def test_gymnasium_env_checker_passes_without_a_warning(env_id):
    env = gym.make(env_id, render_mode="rgb_array")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped)
    assert env.spec.id == env_id and env.spec.max_episode_steps is None  # the env truncates itself


def test_the_env_is_registered_and_made_with_its_module_prefix_too():
    assert ENV_ID in gym.registry and ENV_ID_V1 in gym.registry
    env = gym.make(f"tdcbim.env:{ENV_ID}", task=2, config={"life": {"trial_timeout": 7}})
    assert isinstance(env.unwrapped, HexArenaEnv) and env.unwrapped.cfg.life.trial_timeout == 7
    env.reset(seed=1)
    ends = [env.step([0.0, 1.0])[3] for _ in range(7)]
    assert ends == [False] * 6 + [True]


def _trajectory(seed, steps=300):
    env = HexArenaEnv()
    rng = np.random.default_rng(5)
    obs, info = env.reset(seed=seed)
    out = [(obs, info["task"])]
    for _ in range(steps):
        obs, r, term, trunc, info = env.step(rng.random(2))
        out.append((obs, info["task"], info["pose"], r, term, trunc))
        if term or trunc:
            obs, info = env.reset()
            out.append((obs, info["task"]))
    return out


def _same(a, b):
    return len(a) == len(b) and all(
        all(np.array_equal(u, v) for u, v in zip(row_a, row_b)) and len(row_a) == len(row_b)
        for row_a, row_b in zip(a, b)
    )


def test_a_seeded_reset_gives_the_same_tasks_and_trajectory():
    assert _same(_trajectory(3), _trajectory(3))
    env = HexArenaEnv()
    draws = {seed: [env.reset(seed=seed)[1]["task"]] + [env.reset()[1]["task"] for _ in range(11)] for seed in (3, 4)}
    assert draws[3] != draws[4]
    assert set(draws[3]) <= set(TASK_IDS) and len(set(draws[3] + draws[4])) > 2


@pytest.mark.parametrize("task", TASK_IDS)
def test_each_sub_task_is_selected_by_the_option_or_by_the_env(task):
    world = World.build(Config())
    start = np.array(world.tasks[TASK_IDS.index(task)].start)
    obs, info = HexArenaEnv().reset(seed=0, options={"task": task})
    assert info["task"] == task and info["steps"] == 0 and np.array_equal(info["pose"], start)
    assert np.array_equal(obs, world.body.see(start, world.geo.floor))
    other = TASK_IDS[task % len(TASK_IDS)]
    env = HexArenaEnv(task=task)
    assert [env.reset()[1]["task"] for _ in range(3)] == [task] * 3
    assert env.reset(options={"task": other})[1]["task"] == other  # the option is for this episode
    assert env.reset()[1]["task"] == task


def test_render_draws_the_floor_the_target_and_the_robot():
    env = HexArenaEnv(task=1, render_mode="rgb_array", render_size=200)
    _, info = env.reset(seed=0)
    img = env.render()
    assert img.shape == (200, 200, 3) and img.dtype == np.uint8
    colours = {tuple(c) for c in img.reshape(-1, 3)}
    assert {(0, 0, 0), *(tuple(round(v * 255) for v in rgb) for rgb in TRACK_RGB.values())} <= colours
    x, y, _ = info["pose"]
    assert tuple(img[200 - 1 - int(y * 200), int(x * 200)]) in {(235, 235, 235), (40, 40, 40)}  # the robot
    env.step([1.0, 0.5])
    assert not np.array_equal(img, env.render())  # the robot moved
    with pytest.warns(UserWarning, match="render_mode"):
        assert HexArenaEnv().render() is None


@pytest.mark.parametrize(
    "options, error",
    [
        ({"task": 0}, r"options\['task'\]: 0 is not a sub-task \(allowed: 1, 2, 3, 4, 5, 6"),
        ({"task": 7}, "7 is not a sub-task"),
        ({"task": "3"}, "'3' is not a sub-task"),
        ({"task": 2.0}, "2.0 is not a sub-task"),
        ({"task": True}, "True is not a sub-task"),
        ({"tsak": 1}, r"options: unknown key 'tsak' \(allowed: task\)"),
    ],
)
def test_bad_options_are_refused_naming_the_key(options, error):
    with pytest.raises(ValueError, match=error):
        HexArenaEnv().reset(options=options)


def test_bad_arguments_and_calls_are_refused_clearly():
    with pytest.raises(TypeError, match="options: expected a mapping"):
        HexArenaEnv().reset(options=[("task", 1)])
    with pytest.raises(ValueError, match=r"task: 9 is not a sub-task"):
        HexArenaEnv(task=9)
    with pytest.raises(ValueError, match="render_mode: 'human' is not supported"):
        HexArenaEnv(render_mode="human")
    with pytest.raises(ValueError, match="life.trial_timeout"):
        HexArenaEnv(config={"life": {"trial_timeout": 0}})
    env = HexArenaEnv(task=1, config={"life": {"trial_timeout": 1}})
    with pytest.raises(RuntimeError, match=r"step\(\) before reset\(\)"):
        env.step([0.5, 0.5])
    env.reset()
    with pytest.raises(ValueError, match=r"action: expected shape \(2,\)"):
        env.step([0.5, 0.5, 0.5])
    with pytest.raises(ValueError, match="is not finite"):
        env.step([math.nan, 0.5])
    assert env.step([0.5, 0.5])[3]  # truncated after the one step the config allows
    with pytest.raises(RuntimeError, match="the episode has ended"):
        env.step([0.5, 0.5])


@pytest.mark.parametrize(
    "action, dtype",
    [
        (np.array([0.5 + 1j, 0.5]), "complex128"),
        ([0.5 + 0j, 0.5], "complex128"),
        ([True, False], "bool"),
        (np.array(["0.5", "0.5"]), "<U3"),
        ([None, 0.5], "object"),
        ([np.datetime64("2020"), 1], "object"),
    ],
)
def test_an_action_of_anything_but_real_numbers_is_refused(action, dtype):
    """NumPy would cast a complex action with only a warning, dropping its imaginary part
    (and text, booleans and objects too): the env refuses them, and the pose stays."""
    env = HexArenaEnv(task=1)
    env.reset(seed=0)
    pose = env.unwrapped._pose.copy()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        said = rf"^action: expected real numbers \(a0 translation, a1 rotation\), got .* \(dtype {re.escape(dtype)}\)$"
        with pytest.raises(ValueError, match=said):
            env.step(action)
    assert np.array_equal(env.unwrapped._pose, pose) and env.unwrapped._steps == 0
    for real in ([0.5, 0.5], np.float32([0.5, 0.5]), [1, 0], np.array([1, 0], dtype=np.uint8)):
        env.reset(seed=0)
        env.step(real)


def test_a_config_every_command_refuses_is_refused_by_the_env_too(tmp_path):
    """An arena whose sub-tasks the oracle cannot solve is refused by every command (its
    oracle check, --config); the env refuses it with the same line. A trial timeout too
    short for the oracle stays the env's to set (the oracle gets the default 500 steps)."""
    from helpers import run_cli

    small = {"arena": {"side": 0.2, "hex_side": 0.3}}
    path = tmp_path / "small.yaml"
    path.write_text("arena: {side: 0.2, hex_side: 0.3}\n")
    out = run_cli("oracle", "--config", path)
    assert out.returncode == 2 and out.stderr.startswith("tdcbim: error: --config: arena: the oracle cannot solve ")
    said = out.stderr[len("tdcbim: error: --config: ") :].strip()
    for config in (small, Config.from_dict(small), path):
        with pytest.raises(ValueError) as caught:
            HexArenaEnv(config=config)
        assert str(caught.value) == said
    assert HexArenaEnv(config={"life": {"trial_timeout": 3}}).cfg.life.trial_timeout == 3


def test_the_documented_learner_runs_and_reaches_the_target():
    text = (ROOT / "docs/gymnasium.md").read_text()
    code = re.search(r"```python\n(.*?)```", text, re.S).group(1)
    scope = {}
    exec(compile(code, "docs/gymnasium.md", "exec"), scope)
    assert scope["best"] > 0.0  # the learnt policy reaches the target

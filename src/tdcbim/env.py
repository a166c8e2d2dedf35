"""The arena as a Gymnasium environment: `tdcbim/HexArena-v0` and `tdcbim/HexArena-v1`.

HexArenaEnv's docstring is the spec sheet. Both ids step the same robot; v1 only rescales
the action to [-1, 1] and gives float32 arrays, as RL libraries expect.

The same steps as the adult loops (kernel._adulthood, reference.adulthood), in another
form. There one iteration sees x_t at the pose p_t, checks whether p_t (reached by the
previous command) lies in the target disk (reward 1, the trial ends) or the trial has run
`trial_timeout` commands (it ends), restarts at the start pose and sees again if it ended,
then acts on x_t and moves to p_{t+1}. Here step(a_t) moves to p_{t+1}, sees x_{t+1} there
and checks p_{t+1} the same way, and the restart is the user's reset(). So a command is
chosen on the same inputs, and the poses, the reward, the commands per trial and the
trials' ends are the same: terminated is the loops' "reached", whose TD error takes no
value of the next state; truncated is their timeout, where it bootstraps from V(x).
tests/test_env.py checks this step by step against both loops, for v0 bit for bit (v1:
its observation is v0's rounded to float32). The env keeps no learner: the loops' random
numbers (the selector's pick, the exploration noise) are the user's.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from tdcbim import elementary as el
from tdcbim.config import Config, LifeConfig, excerpt
from tdcbim.constants import BLACK, N_INPUTS, TASK_IDS, TRACK_RGB
from tdcbim.model import kernel
from tdcbim.model.oracle import reward_rates
from tdcbim.model.world import World

ENV_ID = "tdcbim/HexArena-v0"  # the command in Box(0, 1), float64
ENV_ID_V1 = "tdcbim/HexArena-v1"  # the action in Box(-1, 1), float32, as RL libraries expect
OPTIONS = ("task",)  # the keys reset(options=...) takes

# What render() draws, in the floor's colours (TRACK_RGB); sizes in metres.
ROBOT_RADIUS = 0.02  # the robot's body as drawn (the walls keep its centre wall_margin away)
ROBOT_RGB = (235, 235, 235)
HEADING_RGB = (40, 40, 40)
TARGET_RGB = (255, 200, 0)
SAMPLE_RGB = (255, 0, 255)  # the camera's floor samples


def _task_id(value, key: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or int(value) not in TASK_IDS:
        allowed = ", ".join(map(str, TASK_IDS))
        raise ValueError(f"{key}: {excerpt(value)} is not a sub-task (allowed: {allowed}, or None to draw one)")
    return int(value)


def _config(config) -> Config:
    """The config of `config=`, refused (a ConfigError, a ValueError) where every command
    refuses it: a key or value out of range, or an arena that leaves a sub-task unsolvable
    (oracle.reward_rates' Unsolvable). The oracle is given at least the default trial
    timeout, so that a shorter life.trial_timeout stays the env's to set."""
    if config is None:
        return Config()
    if isinstance(config, Config):
        cfg = config
    elif isinstance(config, Mapping):
        cfg = Config.from_dict(dict(config))
    elif isinstance(config, (str, Path)):
        cfg = Config.from_file(config)
    else:
        raise TypeError(f"config: expected a Config, a mapping or a YAML file's path, got {type(config).__name__}")
    timeout = max(cfg.life.trial_timeout, LifeConfig.trial_timeout)
    reward_rates(cfg if timeout == cfg.life.trial_timeout else cfg.replace(life__trial_timeout=timeout))
    return cfg


def _action(action) -> np.ndarray:
    """The action as float64: real numbers only (a complex, boolean, text or object one is
    refused, not cast: NumPy would drop an imaginary part with only a warning)."""
    a = np.asarray(action)
    if a.dtype.kind not in "iuf":
        raise ValueError(
            f"action: expected real numbers (a0 translation, a1 rotation), got {excerpt(action)} (dtype {a.dtype})"
        )
    return a.astype(np.float64)


class HexArenaEnv(gym.Env):
    """The two-wheel robot in the hexagon arena, one adult sub-task per episode.

    ## Description

    An episode is one adult trial of one of the six sub-tasks (model/arena.py). The kernel's
    own camera and kinematics step it (kernel.see, kernel.move), in the world of a config
    (World.build): a learner of the user's own meets the very arena the model's selector does.

    ## Observation space

    Box(0, 1, (37,)), float64 in v0 and float32 in v1: the camera's 2 x 6 cells, row 0
    nearest, column 0 leftmost, each sampled at camera.samples^2 points (9; body.py).

    | index                     | observation                                          | min | max |
    |---------------------------|------------------------------------------------------|-----|-----|
    | 3 * (6 * row + col) + ch  | the share of the cell's samples of colour ch         | 0   | 1   |
    |                           | (ch 0 red, 1 green, 2 blue; black counts in none)    |     |     |
    | 36                        | the bias input every network has                     | 1   | 1   |

    ## Action space

    v0: the command a = (a0, a1) itself, Box(0, 1, (2,), float64).
    v1: u = (u0, u1) in Box(-1, 1, (2,), float32); the command is a = (u + 1) / 2.
    a0 sets the translation, a1 the rotation. A command outside [0, 1] is clipped, as the
    kernel clips the actor's noisy output. So u = (0, 0) is a = (0.5, 0.5): straight on, 0.0075 m.
    An action of anything but real numbers (complex, boolean, text, objects) is a ValueError,
    not cast (NumPy would drop an imaginary part with only a warning).

    ## Transition dynamics (body.py; the robot config's defaults)

        heading   theta <- theta + (a1 - 0.5) * 2 * max_rotation      (at most 30 deg a step)
        distance  d = max_translation * (speed_floor + (1 - speed_floor) * a0)  (0.005-0.01 m)

    A step turns first, then moves d along the new heading. The walls clip the centre to
    [wall_margin, side - wall_margin] on each axis (0.02-0.98 m).

    ## Reward

    1.0 at the step that brings the robot centre within arena.target_radius (0.04 m) of the
    sub-task's target, else 0.0.

    ## Starting state

    The sub-task's start pose. The sub-task (1-6, numbered as in the paper) is
    options={"task": k} for this episode, else the env's `task`. Else the env's generator
    draws one uniformly (seeded by reset(seed=...)); nothing else is random.

    ## Episode end

    terminated: at the step that reaches the target. truncated: after life.trial_timeout
    steps (500) without it. The env truncates itself: it is registered with no
    max_episode_steps.

    ## Info

    task; pose (x m, y m, heading rad); steps (in this trial); colour, the dominant colour
    in view (0 black, 1 red, 2 green, 3 blue).

    ## Arguments

    task: 1-6, the sub-task of every episode whose reset names none; None draws one per
    episode. config: a Config, a mapping of its sections or a YAML file (default: the
    model's defaults); refused (ValueError) where every command refuses it, an arena
    that leaves a sub-task unsolvable by the oracle included (its trial timeout at least
    the default 500 steps, so that a shorter life.trial_timeout stays the env's to set).
    render_mode: None or "rgb_array". render_size: the side of the rgb_array image in
    pixels. symmetric: v1's spaces (gym.make of v1 sets it).

    ## Version history

    - v1: the action u in Box(-1, 1, (2,), float32), the command a = (u + 1) / 2; the
      observation float32. A Gaussian policy centred at 0 (stable-baselines3's PPO)
      is clipped at v0's bound half the time. The dynamics are v0's: u = 2a - 1 gives
      v0's poses, rewards and ends.
    - v0: the first release: the command itself in Box(0, 1), float64 throughout. Kept
      for the model's loops; gym.make warns that v1 is newer (Gymnasium's rule).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(
        self,
        task: int | None = None,
        config=None,
        render_mode: str | None = None,
        render_size: int = 256,
        symmetric: bool = False,
    ):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode: {render_mode!r} is not supported (allowed: rgb_array, or None)")
        if isinstance(render_size, bool) or not isinstance(render_size, int) or not 16 <= render_size <= 4096:
            raise ValueError(f"render_size: {render_size!r} is outside the allowed range [16, 4096]")
        self.task = None if task is None else _task_id(task, "task")
        self.cfg = _config(config)
        self.world = World.build(self.cfg, oracle=False)
        self.render_mode = render_mode
        self.render_size = render_size
        if not isinstance(symmetric, bool):
            raise TypeError(f"symmetric: expected True (v1's spaces) or False (v0's), got {symmetric!r}")
        self.symmetric = symmetric
        dtype = np.float32 if symmetric else np.float64
        self.observation_space = spaces.Box(0.0, 1.0, (N_INPUTS,), dtype)
        self.action_space = spaces.Box(-1.0 if symmetric else 0.0, 1.0, (2,), dtype)
        self._pose = np.zeros(3)
        self._k = 0  # index of this episode's sub-task in world.tasks
        self._steps = 0
        self._colour = BLACK
        self._state = "new"  # new (no reset yet), running, ended
        self._floor_rgb = None

    # ------------------------------------------------------------ the Gymnasium API

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        if options is None:
            options = {}
        if not isinstance(options, Mapping):
            raise TypeError(f"options: expected a mapping such as {{'task': 1}}, got {type(options).__name__}")
        unknown = sorted(set(options) - set(OPTIONS), key=str)
        if unknown:
            raise ValueError(f"options: unknown key {unknown[0]!r} (allowed: {', '.join(OPTIONS)})")
        task = options.get("task")
        if task is not None:
            task = _task_id(task, "options['task']")
        elif self.task is not None:
            task = self.task
        else:
            task = int(self.np_random.integers(len(TASK_IDS))) + TASK_IDS[0]
        self._k = TASK_IDS.index(task)
        self._pose = np.array(self.world.tasks[self._k].start, dtype=np.float64)
        self._steps = 0
        self._state = "running"
        return self._see(), self._info()

    def step(self, action):
        if self._state != "running":
            raise RuntimeError(
                "step() before reset(): call reset() first"
                if self._state == "new"
                else "the episode has ended (terminated or truncated): call reset() before step()"
            )
        a = _action(action)
        if a.shape != (2,):
            raise ValueError(f"action: expected shape (2,) (a0 translation, a1 rotation), got shape {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action: {a.tolist()} is not finite")
        if self.symmetric:
            a = (a + 1.0) / 2.0  # v1: u in [-1, 1] is the command (u + 1) / 2
        kernel.move(self.world.motion, self._pose, float(a[0]), float(a[1]))
        self._steps += 1
        x = self._see()
        tx, ty = self.world.tasks[self._k].target
        # the loops' own test of the pose the command reached (reference.adulthood)
        terminated = el.hypot(self._pose[0] - tx, self._pose[1] - ty) < self.cfg.arena.target_radius
        truncated = not terminated and self._steps >= self.cfg.life.trial_timeout
        if terminated or truncated:
            self._state = "ended"
        return x, 1.0 if terminated else 0.0, terminated, truncated, self._info()

    def render(self):
        if self.render_mode is None:
            gym.logger.warn('render() without a render_mode: make the env with render_mode="rgb_array"')
            return None
        return self._draw()

    # ------------------------------------------------------------ helpers

    def _see(self) -> np.ndarray:
        x = np.empty(N_INPUTS)
        self._colour = int(kernel.see(self.world.geo, self._pose, x))
        return x.astype(self.observation_space.dtype, copy=False)

    def _info(self) -> dict[str, Any]:
        return {
            "task": TASK_IDS[self._k],
            "pose": self._pose.copy(),
            "steps": self._steps,
            "colour": self._colour,
        }

    def _draw(self) -> np.ndarray:
        """The floor, the target disk's rim, the robot with its heading and the camera's
        samples, seen from above: x to the right, y up."""
        n, side = self.render_size, self.cfg.arena.side
        if self._floor_rgb is None:
            floor = self.world.geo.floor
            idx = ((np.arange(n) + 0.5) * floor.shape[0] / n).astype(np.int64)
            palette = np.zeros((4, 3), np.uint8)
            for colour, rgb in TRACK_RGB.items():
                palette[colour] = np.round(np.array(rgb) * 255)
            self._floor_rgb = palette[floor[np.ix_(idx, idx)]][::-1]  # row 0 at the top: y = side
        img = self._floor_rgb.copy()
        c = (np.arange(n) + 0.5) * side / n
        X, Y = np.meshgrid(c, c[::-1])  # the metres at each pixel's centre
        px = side / n
        tx, ty = self.world.tasks[self._k].target
        d = np.hypot(X - tx, Y - ty)
        img[np.abs(d - self.cfg.arena.target_radius) <= px] = TARGET_RGB
        x, y, th = self._pose
        img[np.hypot(X - x, Y - y) <= ROBOT_RADIUS] = ROBOT_RGB
        ahead = np.linspace(0.0, ROBOT_RADIUS, 4 * max(1, int(ROBOT_RADIUS / px)))
        self._dots(img, x + ahead * math.cos(th), y + ahead * math.sin(th), HEADING_RGB)
        geo = self.world.geo
        ct, st = math.cos(th), math.sin(th)
        self._dots(img, x + geo.fwd * ct - geo.left * st, y + geo.fwd * st + geo.left * ct, SAMPLE_RGB)
        return img

    def _dots(self, img, xs, ys, rgb):
        n, side = self.render_size, self.cfg.arena.side
        cols = np.clip((np.asarray(xs) / side * n).astype(np.int64), 0, n - 1)
        rows = np.clip(n - 1 - (np.asarray(ys) / side * n).astype(np.int64), 0, n - 1)
        img[rows, cols] = rgb


gym.register(id=ENV_ID, entry_point="tdcbim.env:HexArenaEnv")
gym.register(id=ENV_ID_V1, entry_point="tdcbim.env:HexArenaEnv", kwargs={"symmetric": True})

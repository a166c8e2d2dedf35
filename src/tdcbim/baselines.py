"""A modern flat baseline: PPO from stable-baselines3 on `tdcbim/HexArena-v1`.

    what       how
    learner    PPO("MlpPolicy"), stable-baselines3's defaults (2048 steps a rollout, minibatch 64,
               10 epochs, learning rate 3e-4, gamma 0.99), on the CPU; a fresh network per sub-task
    env        one tdcbim/HexArena-v1 (env.py) per sub-task, of the learning test's config
               (learning_config(cfg, "flat")), stable-baselines3's own Monitor and DummyVecEnv
    budget     learning_test.steps env steps per sub-task; PPO's last rollout may run past them,
               and those steps are not recorded
    seeds      test t of run r lives on the flat learner's seed (learner_seed(cfg, "ppo", ...));
               sub-task k on SeedSequence(seed).spawn(2 + N_TASKS)[2 + k], a life's own stream
               of that sub-task (model/life.py), as a 32-bit seed for PPO(seed=...)
    curve      per window of learning_test.window steps: targets reached, trials ended, and
               rewards / (the oracle's rate x the window's steps), as learning_tests.Curve
    log        a learning-test log like `tdcbim learn`'s (kind learn, condition ppo), so the
               learning table reads it as one more learner

torch runs on one thread (torch.set_num_threads(1)), so a run writes the same log every
time with the same packages. A job is checkpointed after every sub-task (resumable.py):
run again after an interruption, it goes on from there with the same packages.
stable-baselines3 and torch come with the `baselines` extra (environment-baselines.lock).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TextIO

import gymnasium as gym
import numpy as np
import stable_baselines3
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.logger import Logger

from tdcbim.config import Config
from tdcbim.constants import BASELINES, N_TASKS, TASK_IDS
from tdcbim.env import ENV_ID_V1
from tdcbim.experiments.learning_tests import Curve, curve_message, learner_seed, learning_config
from tdcbim.experiments.resumable import Resumable, fingerprint
from tdcbim.model.life import n_windows
from tdcbim.model.world import World

BASELINE = BASELINES[0]  # "ppo", the learner's name in the logs and tables


class WindowRecorder(gym.Wrapper):
    """Counts, per window of `window` steps, the rewards and the trials that ended, over
    the first `steps` steps of the env's whole life (every episode)."""

    def __init__(self, env: gym.Env, steps: int, window: int):
        super().__init__(env)
        self.steps, self.window, self.t = steps, window, 0
        self.rewards = np.zeros(n_windows(steps, window))
        self.trials = np.zeros(n_windows(steps, window))

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        if self.t < self.steps:
            w = self.t // self.window
            self.rewards[w] += reward
            self.trials[w] += terminated or truncated
        self.t += 1
        return obs, reward, terminated, truncated, info


def subtask_seed(seed: int, k: int) -> int:
    """The 32-bit PPO seed of sub-task k (0-5) of a test living on `seed`."""
    return int(np.random.SeedSequence(seed).spawn(2 + N_TASKS)[2 + k].generate_state(1)[0])


def train(tcfg: Config, world: World, k: int, seed: int) -> Curve:
    """PPO on sub-task k for learning_test.steps steps of `tcfg`; its learning curve."""
    torch.set_num_threads(1)
    lt = tcfg.learning_test
    env = WindowRecorder(gym.make(ENV_ID_V1, task=TASK_IDS[k], config=tcfg), lt.steps, lt.window)
    model = PPO("MlpPolicy", env, seed=subtask_seed(seed, k), device="cpu", verbose=0)
    # a logger that writes nowhere: SB3's own makes an empty folder in the temp dir per run
    model.set_logger(Logger(folder=None, output_formats=[]))
    model.learn(total_timesteps=lt.steps)
    env.close()
    sizes = np.minimum(lt.window, lt.steps - lt.window * np.arange(len(env.rewards)))
    return Curve(k, env.rewards, env.trials, env.rewards / (world.rates[k] * sizes))


def baseline(cfg: Config, run: int, out: str | Path, progress: TextIO | None = sys.stderr) -> Path:
    """learning_test.repeats tests of PPO on the six sub-tasks, run `run`; writes the log
    `out`. Checkpointed after every sub-task; a checkpoint made with other versions of
    stable-baselines3 or torch is not taken."""
    lt = cfg.learning_test
    tcfg = learning_config(cfg, "flat")
    world = World.build(tcfg)
    versions = {"stable_baselines3": stable_baselines3.__version__, "torch": torch.__version__}
    key = fingerprint(cfg, kind="learn", condition=BASELINE, run=run, **versions)
    label = f"baseline {BASELINE} run {run}"
    with Resumable(out, key, label, lt.repeats * N_TASKS, "sub-task", progress) as job:
        for i in job.todo():
            test, k = divmod(i, N_TASKS)
            seed = learner_seed(cfg, BASELINE, run, test)
            curve = train(tcfg, world, k, seed)
            message = curve_message(cfg, BASELINE, run, test, test, curve, seed)
            job.record([message], f"task {k + 1} last-window performance {curve.performance[-1]:.3f}", lt.steps)
        return job.finish(cfg, kind="learn", condition=BASELINE, run=str(run), **versions)

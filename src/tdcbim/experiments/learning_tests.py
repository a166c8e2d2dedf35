"""Learning tests (Figure 3b): how fast the adult sub-tasks are learned.

A learning test takes the final elite of a GA run and lets it learn each of the six
sub-tasks for `learning_test.steps` steps, recording the normalised performance of every
window of `learning_test.window` steps (rewards in the window / what the oracle would
get in it):
    reinforcers   a fresh childhood with the evolved reinforcers, then adult learning
    experts       the evolved experts, the selector learning each sub-task
    flat          the flat learner, reset before each sub-task, learning rates matched
                  to the experts' (learning.flat_actor_lr / flat_critic_lr)
    flat_tuned    the same with the tuned rates (learning_test.tuned_actor_lr / _critic_lr)
    handmade      the hand-made reinforcers (handmade.py, the positive control, not
                  evolved): a childhood, then adult learning, as `reinforcers`
Test t of run r lives on a seed of seeds.py's scheme for the condition it lives as
(LIVES_AS): both flat variants use the same seeds, so they differ only in their rates,
and the hand-made reinforcers live on the seeds of the evolved ones. The flat baselines
of other libraries (BASELINES: PPO, src/tdcbim/baselines.py) live no life of
model/life.py; they learn on the flat learner's seeds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tdcbim.config import Config
from tdcbim.constants import BASELINES, N_TASKS
from tdcbim.data.logs import SECOND
from tdcbim.experiments.handmade import handmade_genome
from tdcbim.experiments.plan import LIVES_AS
from tdcbim.experiments.seeds import learning_seed
from tdcbim.model.life import LifeResult, World, live

# the condition whose learning-test seeds each learner takes (a baseline: the flat learner's)
SEEDS_AS = LIVES_AS | {b: "flat" for b in BASELINES}


def learner_seed(cfg: Config, learner: str, run: int, test: int) -> int:
    """The seed of a learner's learning test (seeds.learning_seed)."""
    return learning_seed(cfg, SEEDS_AS[learner], run, test)


def learner_genome(cfg: Config, learner: str, elite: np.ndarray | None) -> np.ndarray | None:
    """The genes a learner lives with: its run's elite, the hand-made reinforcers, or none."""
    return handmade_genome(cfg.life.n_experts) if learner == "handmade" else elite


def learning_config(cfg: Config, condition: str) -> Config:
    """The config a learning test lives with: adult learning of learning_test.steps."""
    lt = cfg.learning_test
    out = cfg.replace(life__adult_steps=lt.steps, life__window=lt.window)
    if condition == "flat_tuned":
        out = out.replace(learning__flat_actor_lr=lt.tuned_actor_lr, learning__flat_critic_lr=lt.tuned_critic_lr)
    return out


@dataclass
class Curve:
    task: int
    rewards: np.ndarray  # (W,) targets reached per window
    trials: np.ndarray  # (W,) trials ended per window
    performance: np.ndarray  # (W,) normalised rewards per window


def run_test(
    cfg: Config, condition: str, genome: np.ndarray | None, run: int, test: int, noise_expert: int | None = None
) -> tuple[LifeResult, list[Curve]]:
    """One learning test: a life of `condition` with learning_test.steps per sub-task
    (`noise_expert`: that expert's reinforcer is noise, see model.life.live)."""
    tcfg = learning_config(cfg, condition)
    world = World.build(tcfg)
    result = live(LIVES_AS[condition], genome, learner_seed(cfg, condition, run, test), tcfg, noise_expert=noise_expert)
    curves = []
    steps, window = tcfg.life.adult_steps, tcfg.life.window
    sizes = np.minimum(window, steps - window * np.arange(len(result.adult[0].rewards)))
    for k, rec in enumerate(result.adult):
        perf = rec.rewards / (world.rates[k] * sizes)
        curves.append(Curve(k, rec.rewards.copy(), rec.trials.copy(), perf))
    return result, curves


def curve_message(cfg: Config, condition: str, run: int, test: int, index: int, curve: Curve, seed: int) -> dict:
    """The /learning/curve message of one sub-task's curve of a learning test, the
    `index`-th test of its log."""
    lt = cfg.learning_test
    return {
        "topic": "/learning/curve",
        "log_time": (index * N_TASKS + curve.task) * SECOND,
        "payload": {
            "condition": condition,
            "run": run,
            "test": test,
            "task": curve.task + 1,
            "seed": seed,
            "window": lt.window,
            "steps": lt.steps,
            "rewards": curve.rewards.tolist(),
            "trials": curve.trials.tolist(),
            "performance": curve.performance.tolist(),
        },
    }

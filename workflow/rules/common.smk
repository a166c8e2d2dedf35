# Shared by every rule: the checked config, the PATH of `tdcbim`, the grid of jobs.

import json
import math
import os
import sys

from snakemake.exceptions import WorkflowError

from tdcbim.config import STAGES, Config, ConfigError
from tdcbim.experiments.evolution import EVOLVED, run_steps
from tdcbim.experiments.learning_tests import HIERARCHICAL, LEARNERS

try:
    CFG = Config.from_dict(config).check_experiment()
except ConfigError as exc:
    raise WorkflowError(f"config: {exc}")
# from here on the config is typed and complete (--config gives nested values as text)
config.update(CFG.to_dict())


# Jobs run `tdcbim` from the environment that runs Snakemake (the bin folder of its
# Python goes first on PATH, whatever PATH held); with --use-conda the activated
# environment's own bin folder goes before it.
envvars:
    "PATH",


os.environ["PATH"] = os.pathsep.join(
    [os.path.dirname(sys.executable), os.environ.get("PATH", "")]
)

ENV = "../envs/tdcbim.yaml"
CONDITIONS = list(EVOLVED)
RUNS = list(range(CFG.experiment.runs))


def learn_inputs(wildcards):
    """The resolved config, and for an evolved learner its run's evolution log."""
    inputs = {"config": "results/config/learn.yaml"}
    if wildcards.learner in HIERARCHICAL:
        inputs["evolution"] = (
            f"results/evolution/{wildcards.learner}/run{wildcards.run}.mcap"
        )
    return inputs


def learn_minutes(wildcards):
    """Wall-time request of one learner's tests (cluster): as evolve_minutes."""
    lt = CFG.learning_test
    child = CFG.life.childhood_steps if wildcards.learner == "reinforcers" else 0
    return max(10, math.ceil(3 * lt.repeats * (6 * lt.steps + child) / 0.5e6 / 60))


def evolve_minutes(wildcards):
    """Wall-time request of one GA run (cluster): 3x its steps at 0.5 M steps/s, >= 10 min."""
    return max(10, math.ceil(3 * run_steps(CFG, wildcards.condition) / 0.5e6 / 60))


wildcard_constraints:
    condition="|".join(CONDITIONS),
    run=r"\d+",
    learner="|".join(LEARNERS),
    stage="|".join(STAGES),

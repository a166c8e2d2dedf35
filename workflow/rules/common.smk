# Shared by every rule: the checked config, the PATH of `tdcbim`, the grid of jobs.

import json
import math
import os
import sys

from snakemake.exceptions import WorkflowError

from tdcbim.config import STAGES, Config, ConfigError
from tdcbim.experiments.evolution import EVOLVED, learning_test_steps, run_steps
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
    inputs = {"config": expand(rules.settings.output.config, stage="learn")}
    if wildcards.learner in HIERARCHICAL:
        inputs["evolution"] = expand(
            rules.evolve.output.log, condition=wildcards.learner, run=wildcards.run
        )
    return inputs


def minutes(steps):
    """Wall-time request (cluster) of a job of `steps` agent steps: 3x its steps at
    0.5 M steps/s, at least 10 min."""
    return max(10, math.ceil(3 * steps / 0.5e6 / 60))


def evolve_minutes(wildcards):
    """Wall-time request of one GA run."""
    return minutes(run_steps(CFG, wildcards.condition))


def learn_minutes(wildcards):
    """Wall-time request of one learner's tests."""
    steps = learning_test_steps(CFG, wildcards.learner)
    return minutes(CFG.learning_test.repeats * steps)


wildcard_constraints:
    condition="|".join(CONDITIONS),
    run=r"\d+",
    learner="|".join(LEARNERS),
    stage="|".join(STAGES),

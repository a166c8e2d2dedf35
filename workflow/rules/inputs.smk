# The functions that give a job its inputs: which logs a table, a learner and a trace read.

import os

from tdcbim.experiments.plan import EVOLVED_LEARNERS  # no model


def provenance_records(*tables):
    """The provenance records that `tdcbim aggregate` writes beside its tables."""
    return [f"results/tables/{name}.csv.provenance.json" for name in tables]


def learn_inputs(wildcards):
    """The resolved config, and for an evolved learner its run's evolution log."""
    inputs = {"config": expand(rules.settings.output.config, stage="learn")}
    if wildcards.learner in EVOLVED_LEARNERS:
        inputs["evolution"] = expand(
            rules.evolve.output.log, condition=wildcards.learner, run=wildcards.run
        )
    return inputs


def baseline_logs():
    """Every run's log of each baseline."""
    return expand(rules.baseline.output.log, baseline=BASELINES, run=RUNS)


def learning_logs(wildcards):
    """The learning-test logs of the tables: every learner's, then the baselines' when
    the `baselines` target asks for them or they all exist."""
    logs = expand(rules.learn.output.log, learner=LEARNERS, run=RUNS)
    wanted = "baselines" in workflow.dag_settings.targets
    if wanted or all(os.path.isfile(p) for p in baseline_logs()):
        logs += baseline_logs()
    return logs


def trace_inputs(wildcards):
    """The resolved config, and for the evolved reinforcers every run's evolution log."""
    inputs = {"config": expand(rules.settings.output.config, stage="trace")}
    if wildcards.traced == "reinforcers":
        inputs["evolution"] = expand(
            rules.evolve.output.log, condition="reinforcers", run=RUNS
        )
    return inputs

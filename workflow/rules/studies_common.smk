# The arms and scopes of the studies beyond the paper (studies.smk's rules), and the
# functions its rules call.

from tdcbim.experiments.arms import ARMS as STUDY_ARMS
from tdcbim.experiments.arms import STUDIES

STUDY_SCOPES = {
    **STUDIES,
    "all": sorted({a for arms in STUDIES.values() for a in arms}),
}
SCOPE_STUDIES = {**{s: [s] for s in STUDIES}, "all": list(STUDIES)}


def study_inputs(wildcards):
    """The resolved config, and for an evolved arm every run's reinforcers evolution log."""
    inputs = {"config": expand(rules.settings.output.config, stage="learn")}
    if STUDY_ARMS[wildcards.arm].reinforcers == "evolved":
        inputs["evolution"] = expand(
            rules.evolve.output.log, condition="reinforcers", run=RUNS
        )
    return inputs


def study_steps(wildcards):
    """Agent steps of one arm (all its learning tests)."""
    steps = learning_test_steps(CFG, "handmade")
    return CFG.experiment.runs * CFG.learning_test.repeats * steps


def study_minutes(wildcards, threads):
    """Wall-time request of one arm."""
    return minutes(study_steps(wildcards), threads)


def study_logs(wildcards):
    return expand(rules.study_arm.output.log, arm=STUDY_SCOPES[wildcards.scope])

# Shared by every rule, after config.smk: the PATH of `tdcbim`, the audit's freshness,
# the grid of jobs, and the functions that give a job its inputs and wall time.

import json  # the rules pass config sections to `tdcbim config --json`
import math
import os
import re
import sys
from types import SimpleNamespace

from snakemake.exceptions import WorkflowError

from tdcbim.config import STAGES
from tdcbim.constants import BASELINES, N_TASKS
from tdcbim.data.audit import stale_report
from tdcbim.experiments.plan import (  # no model: a Snakemake start imports no numba
    EVOLVED,
    EVOLVED_LEARNERS,
    LEARNERS,
    TRACED,
    composition_steps,
    learning_test_steps,
    lives_per_individual,
    run_steps,
)

# results/audit.txt names the sha256 of every file it calls OK. If one has changed or
# gone since, the report no longer holds: it is removed, so that the audit (and what
# depends on it) runs again, and a missing log or table is made again on the way
# (Snakemake alone would not re-make a missing intermediate file). A sweep point's files
# are under results/sweep/<point>/ (ROOT), which Snakemake puts before the rules' paths.
ROOT = f"results/sweep/{POINT}/" if POINT is not None else ""
AUDIT = f"{ROOT}results/audit.txt"
_stale = stale_report(AUDIT)
if _stale:
    try:
        os.remove(AUDIT)
    except OSError as exc:
        raise WorkflowError(
            f"{AUDIT}: {_stale}, and it cannot be removed ({exc.strerror})"
        )
    print(f"{AUDIT}: {_stale}; removed, the audit runs again", file=sys.stderr)


# On a cluster, the jobs of seconds (settings, tables, figures, the claims table, the
# audit, the sweep's and the studies' summaries) run in the Snakemake process itself,
# not as one cluster job each; the simulations (evolve, learn, trace, compose, the
# baseline, the study arms and bench) go to the cluster. The Snakefile declares them, and
# rules/sweep.smk each sweep point's namesakes.
def defined(rule):
    """Whether this workflow has a rule of that name."""
    try:
        getattr(rules, rule)
    except (AttributeError, WorkflowError):
        return False
    return True


LOCAL_RULES = [
    "all",
    "baselines",
    "settings",
    "aggregate_evolution",
    "aggregate_learning",
    "aggregate_traces",
    "aggregate_composition",
    "audit",
    "summary",
    "fig3a",
    "fig3b",
    "fig3b_tasks",
    "fig4",
    "specialisation",
    "claims_figure",
    "composition_figure",
    "sweep_config",
    "sweep_summary",
    "sweep",
    "study_aggregate",
    "study_audit",
    "study_summary",
    "study_figure",
    "ablation",
    "unlearnable",
    "experts",
    "studies",
    "beyond",
]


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
# Figure 4 of each traced learner
FIG4 = {"fig4": "reinforcers", "fig4_handmade": "handmade"}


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


# A job whose lives are independent (a generation's, a job's learning tests) runs them on
# threads (`tdcbim evolve --threads`; the logs are the same for any number). It asks for
# at most MAX_THREADS; Snakemake gives it at most --cores (and --max-threads, or
# --set-threads RULE=N), and SLURM that many CPUs (--cpus-per-task). 4, not 8: a life's
# serial share makes 4 jobs of 4 threads do more than 2 of 8 (tools/schedule.py: the paper
# scale on 16 cores 11 min 17 s instead of 12 min 04 s, overlap model; docs/performance.md)
MAX_THREADS = 4


def job_threads(lives):
    """Threads of a job of `lives` lives at a time: the fewest that run them in as few
    rounds as MAX_THREADS would (10 lives: 4 threads, 3 rounds)."""
    rounds = math.ceil(lives / MAX_THREADS)
    return max(1, math.ceil(lives / rounds))


def evolve_threads(wildcards):
    """Threads of one GA run: its generation's lives at a time."""
    lives = CFG.evolution.population * lives_per_individual(CFG, wildcards.condition)
    return job_threads(lives)


def minutes(steps, threads=1):
    """Wall-time request (cluster) of a job of `steps` agent steps on `threads` threads:
    3x its steps at 0.5 M steps/s a thread, at least 10 min."""
    return max(10, math.ceil(3 * steps / threads / 0.5e6 / 60))


def evolve_steps(wildcards):
    """Agent steps of one GA run."""
    return run_steps(CFG, wildcards.condition)


def learn_steps(wildcards):
    """Agent steps of one learner's tests."""
    return CFG.learning_test.repeats * learning_test_steps(CFG, wildcards.learner)


def evolve_minutes(wildcards, threads):
    """Wall-time request of one GA run."""
    return minutes(evolve_steps(wildcards), threads)


def compose_minutes(wildcards, threads):
    """Wall-time request of one run's composition read-outs."""
    steps = composition_steps(CFG, wildcards.condition)
    return minutes(CFG.evolution.reevaluations * steps, threads)


def learn_minutes(wildcards, threads):
    """Wall-time request of one learner's tests."""
    return minutes(learn_steps(wildcards), threads)


# The longest jobs first: a rule's `priority:` is its job's agent steps in millions, so
# that among the ready jobs Snakemake starts the longest (the reinforcers GA runs at the
# paper scale: 1,283 M steps; the other GA runs 241 M, a learning-test job 60-62 M). The
# jobs without a priority (tables, figures) have 0 and take seconds; the resolved configs,
# which gate every simulation, come before all (before_all).
def longest_first(steps):
    """The priority of a job of `steps` agent steps: a function of the job's wildcards
    (Snakemake >= 9.17), at least 1."""
    return lambda wildcards: max(1, round(steps(wildcards) / 1e6))


def before_all(wildcards):
    """The priority of a resolved config's job (rules/settings.smk): above every
    simulation's, since it takes a second and the simulations of its stage wait for it
    (at 0 the learning tests, ready first, would start before the GA runs' config)."""
    steps = [evolve_steps(SimpleNamespace(condition=c)) for c in CONDITIONS]
    steps += [learn_steps(SimpleNamespace(learner=learner)) for learner in LEARNERS]
    return 1 + longest_first(lambda _: max(steps))(wildcards)


def baseline_minutes(wildcards, threads):
    """Wall-time request of one run's PPO tests (tdcbim baseline): 3x their steps at
    1,000 steps/s, at least 10 min (docs/baselines.md: 1,170 steps/s of one core)."""
    steps = CFG.learning_test.repeats * N_TASKS * CFG.learning_test.steps
    return max(10, math.ceil(3 * steps / 1000 / 60))


# A run is named one way: 0, 1, ... (not run00.mcap, a second name of run 0; nor a
# digit of another script, which \d takes), as `tdcbim --run` reads it.
wildcard_constraints:
    condition="|".join(CONDITIONS),
    run=r"0|[1-9][0-9]*",
    learner="|".join(LEARNERS),
    baseline="|".join(BASELINES),
    traced="|".join(TRACED),
    point="|".join(map(re.escape, SWEEP)),
    stage="|".join(STAGES),


# ---- the sweep's points as modules (rules/sweep.smk)
def point_rules(point):
    """The prefix of the names of a sweep point's rules."""
    name = re.sub(r"\W", "_", point)
    return f"sweep_{name}_"


def point_target(point):
    """What a sweep point makes: its default target's files (its `all` rule's inputs)."""
    return getattr(rules, f"{point_rules(point)}all").input


def sweep_wanted(argv=sys.argv):
    """Whether the command line asks for the sweep: the target `sweep`, one of the
    sweep's rules (sweep_...) or a file under results/sweep/, as a target or in
    --forcerun, --until and the like, or the jobs an executor hands a job's own Snakemake
    (--target-jobs names their rules). Snakemake reads the Snakefile before it sets its own view of
    the targets, so this reads the command line."""
    return any(
        arg == "sweep" or arg.startswith("sweep_") or "results/sweep/" in arg
        for token in argv[1:]
        for arg in token.split("=", 1)[-1].split(",")
    )


def print_claims(summary="results/summary.md", numbers="results/summary.csv"):
    """After a run of the default target (or of `baselines`): where the claims table is,
    and its verdicts."""
    others = set(workflow.dag_settings.targets) - {"all", "baselines"}
    if others or not os.path.isfile(numbers):
        return  # another target (sweep, studies, a file): its own outputs say where
    from tdcbim.analysis.claims.table import verdict_line  # pandas: only when it prints

    print(f"Claims table: {summary} (as numbers: {numbers})", file=sys.stderr)
    print(f"Verdicts: {verdict_line(numbers)}", file=sys.stderr)

# What a job asks for: its threads, its wall time on a cluster, and its priority (the
# longest first), each from the config and the job's agent steps (experiments/plan.py).

import math
from types import SimpleNamespace

from tdcbim.constants import N_TASKS
from tdcbim.experiments.plan import (  # no model: a Snakemake start imports no numba
    adult_sweep_steps,
    best_curve_steps,
    composition_steps,
    learning_test_steps,
    lives_per_individual,
    run_steps,
)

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


def best_curve_job_steps(wildcards):
    """Agent steps of one run's best curve."""
    return best_curve_steps(CFG, wildcards.condition)


def best_curve_minutes(wildcards, threads):
    """Wall-time request of one run's best curve."""
    return minutes(best_curve_job_steps(wildcards), threads)


def adult_sweep_job_steps(wildcards):
    """Agent steps of one run's adult sweep."""
    return adult_sweep_steps(CFG, wildcards.condition)


def adult_sweep_minutes(wildcards, threads):
    """Wall-time request of one run's adult sweep."""
    return minutes(adult_sweep_job_steps(wildcards), threads)


def learn_minutes(wildcards, threads):
    """Wall-time request of one learner's tests."""
    return minutes(learn_steps(wildcards), threads)


def baseline_minutes(wildcards, threads):
    """Wall-time request of one run's PPO tests (tdcbim baseline): 3x their steps at
    1,000 steps/s, at least 10 min (docs/baselines.md: 1,170 steps/s of one core)."""
    steps = CFG.learning_test.repeats * N_TASKS * CFG.learning_test.steps
    return max(10, math.ceil(3 * steps / 1000 / 60))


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

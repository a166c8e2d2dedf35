"""What the workflow plans, without the model: the jobs' names and their lengths.

EVOLVED              the evolved conditions, one GA job per run      (evolution.py)
LEARNERS             the learning tests' learners, one job per run   (learning_tests.py)
EVOLVED_LEARNERS     those that learn their run's elite
LIVES_AS             the condition of model/life.py each learner lives as
TRACED               the learners a trace job traces                 (traces.py)
best_curve_generations
                     the generations whose best genome the best curve re-evaluates
adult_cells          the adult sweep's cells: the adult selector's actor rate, critic rate
                     and mode (a study beyond the paper)
life_steps, lives_per_individual, run_steps, learning_test_steps, map_steps,
colour_maps, composition_steps, best_curve_steps, adult_sweep_steps
                     agent steps of a life and of a job, for progress reports and the
                     workflow's wall-time requests

The Snakefile reads these (workflow/rules/wildcards.smk, resources.smk). Nothing here
imports the model, so a Snakemake start imports no numba and no kernel.
"""

from __future__ import annotations

import itertools

from tdcbim.config import Config
from tdcbim.constants import ADULT_SELECTORS, N_TASKS

EVOLVED = ("reinforcers", "experts", "experts_selector")
LEARNERS = ("reinforcers", "experts", "flat", "flat_tuned", "handmade")
EVOLVED_LEARNERS = ("reinforcers", "experts")  # they learn the elite of their run's evolution log
LIVES_AS = {
    "reinforcers": "reinforcers",
    "experts": "experts",
    "flat": "flat",
    "flat_tuned": "flat",
    "handmade": "reinforcers",
}
TRACED = ("reinforcers", "handmade")


def lives_per_individual(cfg: Config, condition: str) -> int:
    return cfg.evolution.childhood_seeds if condition == "reinforcers" else 1


def life_steps(cfg: Config, condition: str) -> int:
    """Agent steps of one life (for progress and speed reports)."""
    child = cfg.life.childhood_steps if condition == "reinforcers" else 0
    return child + N_TASKS * cfg.life.adult_steps


def run_steps(cfg: Config, condition: str) -> int:
    """Agent steps of one whole GA run, re-evaluation included."""
    ev = cfg.evolution
    lives = ev.generations * ev.population * lives_per_individual(cfg, condition) + ev.reevaluations
    return lives * life_steps(cfg, condition)


def learning_test_steps(cfg: Config, learner: str) -> int:
    """Agent steps of one learning test of a learner (those that live as reinforcers live
    a childhood first), for progress reports and the workflow's wall-time requests."""
    child = cfg.life.childhood_steps if LIVES_AS[learner] == "reinforcers" else 0
    return child + N_TASKS * cfg.learning_test.steps


def map_steps(cfg: Config) -> int:
    """Steps of one colour map on one sub-task: two trial timeouts, at most the adult
    phase (a fixed selector of noiseless experts repeats one trial, so its rate shows
    within them)."""
    return min(cfg.life.adult_steps, 2 * cfg.life.trial_timeout)


def colour_maps(n_experts: int) -> list[tuple[int, int, int, int]]:
    """Every map (expert on red, on green, on blue, on black), in itertools order."""
    return list(itertools.product(range(n_experts), repeat=4))


def composition_steps(cfg: Config, condition: str) -> int:
    """Agent steps of one composition life: the life, E more adult phases, the maps."""
    E, L = cfg.life.n_experts, cfg.life
    return life_steps(cfg, condition) + E * N_TASKS * L.adult_steps + len(colour_maps(E)) * N_TASKS * map_steps(cfg)


def best_curve_generations(cfg: Config) -> list[int]:
    """The generations whose best genome a best-curve job re-evaluates: 0, k, 2k, ... (k:
    best_curve.every) and the last, G - 1, always."""
    G = cfg.evolution.generations
    return sorted({*range(0, G, cfg.best_curve.every), G - 1})


def best_curve_steps(cfg: Config, condition: str) -> int:
    """Agent steps of one best-curve job: best_curve.lives lives per generation re-evaluated."""
    return len(best_curve_generations(cfg)) * cfg.best_curve.lives * life_steps(cfg, condition)


# The adult sweep (a study beyond the paper): the composition gain of a run's final elite
# under each adult selector's actor rate, critic rate and mode (constants.ADULT_SELECTORS:
# the paper's step rule and the option-style selector), after one childhood. RECON grid.
ADULT_ACTOR_LRS = (0.3, 1.0, 3.0)
ADULT_CRITIC_LRS = (0.02, 0.1, 0.5)
ADULT_CONDITIONS = EVOLVED_LEARNERS  # the conditions whose selector learns in adulthood


def adult_cells(cfg: Config) -> list[dict]:
    """The adult sweep's cells, mode by mode, then actor rate, then critic rate, each
    rising: the grid's rates and the config's own (learning.selector_actor_lr_adult and
    selector_critic_lr_adult, 1 and 0.02 by default: already in it), so that the config's
    adult phase is a cell of each mode."""
    L = cfg.learning
    actors = sorted({*ADULT_ACTOR_LRS, L.selector_actor_lr_adult})
    critics = sorted({*ADULT_CRITIC_LRS, L.selector_critic_lr_adult})
    return [{"selector": s, "actor_lr": a, "critic_lr": c} for s in ADULT_SELECTORS for a in actors for c in critics]


def adult_sweep_steps(cfg: Config, condition: str) -> int:
    """Agent steps of one adult-sweep job: per re-evaluation seed of the run's elite, one
    childhood, the adult phase once per cell and once per expert alone."""
    child = life_steps(cfg, condition) - N_TASKS * cfg.life.adult_steps
    adult = (len(adult_cells(cfg)) + cfg.life.n_experts) * N_TASKS * cfg.life.adult_steps
    return cfg.evolution.reevaluations * (child + adult)

"""Every seed of an experiment, from one number: `experiment.seed`.

All randomness of a run comes from `SeedSequence(experiment.seed, spawn_key=KEY)`, with a
spawn key naming what the stream is for. A life is run from one 63-bit integer seed,
which the logs record, so any life can be re-run by hand (`tdcbim life --seed S`), and
a job resumed after an interruption draws exactly what an uninterrupted one draws.

    spawn key                                            stream
    (condition, run, generation, MUTATION)               a generation's genes: generation 0
                                                         the first genomes, g + 1 the
                                                         offspring of generation g
    (condition, run, generation, LIFE, individual, rep)  the seed of a GA life
    (condition, run, G, REEVALUATION, rep)               the seed of an elite's re-evaluation
                                                         (and of its composition life rep)
    (condition, run, g, REEVALUATION, rep)               the seed of life rep re-evaluating
                                                         generation g's best genome (the best
                                                         curve, g < G: apart from the final
                                                         elite's and from every GA life's)
    (condition, run, G, LEARNING_TEST, test)             the seed of a learning test, condition
                                                         the one the learner lives as (both
                                                         flat learners: flat; the hand-made
                                                         reinforcers: reinforcers, so they
                                                         live on the evolved ones' seeds)
    ("reinforcers", run, G, TRACE, 0)                    the seed of the traced life
    ("reinforcers", run, G, STUDY, test)                 the random reinforcers' genes of a
                                                         learning test of the studies beyond
                                                         the paper (experiments/studies.py)

condition is its index in model.life.CONDITIONS and G is evolution.generations. Inside a
life, `SeedSequence(seed).spawn(2 + N_TASKS)` gives the initial weights, the childhood
and each adult sub-task a stream of their own (model/life.py). `tdcbim life` without
--genome draws its genes from `SeedSequence([seed, GENES])`, a stream apart from the
life's. The statistics' bootstraps take their own fixed seed (analysis/stats.py).
"""

from __future__ import annotations

import numpy as np

from tdcbim.config import Config
from tdcbim.model.life import CONDITIONS

MUTATION, LIFE, REEVALUATION, LEARNING_TEST, TRACE, STUDY = 0, 1, 2, 3, 4, 5
GENES = 0x6E0  # `tdcbim life`'s genes, beside the life's own seed


def stream(cfg: Config, condition: str, run: int, *key: int) -> np.random.SeedSequence:
    """The stream with spawn key (condition, run, *key)."""
    return np.random.SeedSequence(cfg.experiment.seed, spawn_key=(CONDITIONS.index(condition), run, *key))


def life_seed(cfg: Config, condition: str, run: int, *key: int) -> int:
    """A 63-bit integer seed for one life, as `tdcbim life --seed` takes it."""
    return int(stream(cfg, condition, run, *key).generate_state(1, np.uint64)[0] >> np.uint64(1))


def genes_rng(cfg: Config, condition: str, run: int, generation: int) -> np.random.Generator:
    """The generator of a generation's genes (0: the first genomes; g + 1: g's offspring)."""
    return np.random.default_rng(stream(cfg, condition, run, generation, MUTATION))


def learning_seed(cfg: Config, lives_as: str, run: int, test: int) -> int:
    """The seed of learning test `test` of `run` for a learner that lives as condition
    `lives_as` (learning_tests.LIVES_AS)."""
    return life_seed(cfg, lives_as, run, cfg.evolution.generations, LEARNING_TEST, test)


def trace_seed(cfg: Config, run: int) -> int:
    """The seed of the traced life of reinforcers run `run`."""
    return life_seed(cfg, "reinforcers", run, cfg.evolution.generations, TRACE, 0)


def genes_of_life(seed: int) -> np.random.Generator:
    """The generator of `tdcbim life --seed SEED`'s genes when no genome is given."""
    return np.random.default_rng(np.random.SeedSequence([seed, GENES]))


def study_genes_rng(cfg: Config, run: int, test: int) -> np.random.Generator:
    """The generator of the random reinforcers' genes of learning test `test` of `run` in
    the studies beyond the paper."""
    return np.random.default_rng(stream(cfg, "reinforcers", run, cfg.evolution.generations, STUDY, test))

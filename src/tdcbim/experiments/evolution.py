"""The genetic algorithm that evolves one condition's genomes (SPEC: RECON values).

One run: a population of `population` genomes, genes drawn from U[-g, g]. Each
generation every individual lives once (a `reinforcers` individual lives
`childhood_seeds` times and its fitness is the mean, as childhood makes it noisy), on
seeds of its own. The `parents` best (ties: lower index first) each get
population / parents offspring; every gene of an offspring is mutated with probability
`mutation_rate` by adding N(0, mutation_sd); the first `elites` offspring of the best
parents are unmutated copies instead. With `mutated_genes` set the probability is
mutated_genes / genome size, so that offspring of every condition carry as many
mutations on average (111, 222 and 888 genes: 11, 22 and 89 at 0.1). No crossover. After the last generation the best
individual of that generation is re-evaluated on `reevaluations` fresh seeds; the best
curve's job re-evaluates each generation's best on fresh seeds of its own
(`best_curve_seeds`, jobs.reevaluate).

Seeds: every random number of a run comes from experiment.seed through the spawn keys
of experiments/seeds.py, so any one life can be re-run by hand from its logged seed
(`tdcbim life --seed S --genome G`), and a run resumed after an interruption draws
exactly what an uninterrupted run draws.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial

import numpy as np

from tdcbim.config import Config
from tdcbim.experiments.plan import lives_per_individual
from tdcbim.experiments.seeds import LIFE, REEVALUATION, genes_rng, life_seed
from tdcbim.experiments.workers import in_order
from tdcbim.model.life import genes, live
from tdcbim.model.normal import standard_normal


@dataclass(frozen=True)
class Evaluation:
    fitness: float
    performance: np.ndarray  # (6,) mean over the lives
    seeds: tuple[int, ...]


def evaluate(cfg: Config, condition: str, genome: np.ndarray, seeds) -> Evaluation:
    """Mean fitness and per-sub-task performance of `genome` over lives with `seeds`."""
    return evaluate_all(cfg, condition, [genome], [seeds])[0]


def evaluate_all(cfg: Config, condition: str, genomes, seeds, threads: int = 1) -> list[Evaluation]:
    """`evaluate` of each genome over its own seeds (seeds[i] for genomes[i]), every life
    of them one item of workers.in_order on `threads` threads (the same numbers for any)."""
    lives = [(genome, s) for genome, own in zip(genomes, seeds, strict=True) for s in own]
    results = iter(list(in_order(partial(_life, cfg, condition), lives, threads)))
    out = []
    for own in seeds:
        fitness, perf = zip(*[next(results) for _ in own])
        out.append(Evaluation(float(np.mean(fitness)), np.mean(perf, axis=0), tuple(own)))
    return out


def _life(cfg: Config, condition: str, life: tuple[np.ndarray, int]) -> tuple[float, np.ndarray]:
    """Fitness and per-sub-task performance of one (genome, seed) life."""
    result = live(condition, life[0], life[1], cfg)
    return result.fitness, result.performance


def first_generation(cfg: Config, condition: str, run: int) -> np.ndarray:
    ev = cfg.evolution
    rng = genes_rng(cfg, condition, run, 0)
    n = genes(condition, cfg)
    return rng.uniform(-ev.gene_range, ev.gene_range, (ev.population, n))


def gene_mutation_probability(cfg: Config, genes: int) -> float:
    """The probability that one gene of an offspring is mutated, for a genome of `genes`."""
    ev = cfg.evolution
    return min(1.0, ev.mutated_genes / genes) if ev.mutated_genes > 0 else ev.mutation_rate


def rank(fitness: np.ndarray) -> np.ndarray:
    """Individuals from best to worst; ties keep the lower index first."""
    return np.argsort(-np.asarray(fitness), kind="stable")


def next_generation(
    cfg: Config, condition: str, run: int, generation: int, population: np.ndarray, fitness: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The offspring of generation `generation` and, for each, the index of its parent."""
    ev = cfg.evolution
    rng = genes_rng(cfg, condition, run, generation + 1)
    parents = rank(fitness)[: ev.parents]
    parent_of = np.repeat(parents, ev.population // ev.parents)
    children = population[parent_of].copy()
    mutate = rng.random(children.shape) < gene_mutation_probability(cfg, children.shape[1])
    children += mutate * (ev.mutation_sd * standard_normal(rng, children.shape))
    elite_slots = np.arange(ev.population) % (ev.population // ev.parents) == 0
    keep = np.flatnonzero(elite_slots)[: ev.elites]  # first child of each of the best parents
    children[keep] = population[parent_of[keep]]
    return children, parent_of


def generation_seeds(cfg: Config, condition: str, run: int, generation: int) -> list[list[int]]:
    n = lives_per_individual(cfg, condition)
    return [
        [life_seed(cfg, condition, run, generation, LIFE, i, rep) for rep in range(n)]
        for i in range(cfg.evolution.population)
    ]


def reevaluation_seeds(cfg: Config, condition: str, run: int) -> list[int]:
    g = cfg.evolution.generations
    return [life_seed(cfg, condition, run, g, REEVALUATION, rep) for rep in range(cfg.evolution.reevaluations)]


def best_curve_seeds(cfg: Config, condition: str, run: int, generation: int) -> list[int]:
    """The seeds of the best_curve.lives lives re-evaluating generation `generation`'s best
    genome (generation < G: the final elite's re-evaluation has G, seeds.py)."""
    if not 0 <= generation < cfg.evolution.generations:
        raise ValueError(f"generation {generation}: a run has generations 0..{cfg.evolution.generations - 1}")
    return [life_seed(cfg, condition, run, generation, REEVALUATION, rep) for rep in range(cfg.best_curve.lives)]

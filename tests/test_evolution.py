"""The genetic algorithm: selection, elitism, mutation and seeds do what the docs say."""

import numpy as np
import pytest

from tdcbim.config import Config, ConfigError
from tdcbim.experiments import evolution as ga
from tdcbim.experiments.seeds import genes_rng
from tdcbim.model.life import genome_size, live
from tdcbim.model.normal import standard_normal


def test_best_parents_get_the_offspring_and_the_elite_is_an_exact_copy():
    cfg = Config.from_dict({"evolution": {"population": 20, "parents": 5, "elites": 1}})
    pop = np.arange(20, dtype=float)[:, None] * np.ones((20, 7))
    fitness = np.linspace(0.0, 1.0, 20)[::-1].copy()  # individual 0 best, 19 worst
    fitness[7] = 2.0  # now 7 is best
    children, parent = ga.next_generation(cfg, "experts", 0, 0, pop, fitness)
    assert list(parent) == [7] * 4 + [0] * 4 + [1] * 4 + [2] * 4 + [3] * 4
    assert np.array_equal(children[0], pop[7])  # the elite, unmutated
    assert not np.array_equal(children[1:4], pop[[7, 7, 7]])  # its other offspring mutated


def test_mutation_rate_and_size_follow_the_config():
    cfg = Config.from_dict(
        {"evolution": {"population": 20, "parents": 5, "elites": 0, "mutation_rate": 0.1, "mutation_sd": 1.0}}
    )
    pop = np.zeros((20, 2000))
    children, _ = ga.next_generation(cfg, "experts", 0, 0, pop, np.zeros(20))
    changed = children != 0
    assert changed.mean() == pytest.approx(0.1, abs=0.01)
    assert children[changed].std() == pytest.approx(1.0, abs=0.05)


def _mutations_per_child(cfg, condition, generations=10):
    """Mean number of mutated genes per offspring, over `generations` of an all-zero population."""
    n = genome_size(condition, cfg.life.n_experts)
    pop = np.zeros((cfg.evolution.population, n))
    counts = [
        (ga.next_generation(cfg, condition, 0, g, pop, np.zeros(len(pop)))[0] != 0).sum(axis=1)
        for g in range(generations)
    ]
    return float(np.mean(counts))


def test_mutated_genes_gives_offspring_of_every_genome_size_as_many_mutations():
    """Per gene at 0.1 the three conditions' offspring carry 11.1, 22.2 and 88.8 mutations
    (111, 222, 888 genes: the confound in C1's generation counts); with mutated_genes 11
    each carries 11 (binomial, sd 3.3 per child; 200 children: se 0.24)."""
    base = {"population": 20, "parents": 5, "elites": 0}
    per_gene = Config.from_dict({"evolution": base})
    per_genome = Config.from_dict({"evolution": {**base, "mutated_genes": 11}})
    conditions = ("reinforcers", "experts", "experts_selector")
    for condition, want in zip(conditions, (11.1, 22.2, 88.8)):
        assert _mutations_per_child(per_gene, condition) == pytest.approx(want, rel=0.1), condition
        assert _mutations_per_child(per_genome, condition) == pytest.approx(11, abs=1.0), condition


def test_mutated_genes_draws_the_same_numbers_and_is_off_by_default():
    """The default children are today's rule, draw for draw (one uniform per gene, then one
    normal per gene (model/normal.py), from the generation's generator); mutated_genes = 0.1 x genes gives
    the very same children as mutation_rate 0.1."""
    cfg = Config.from_dict({"evolution": {"population": 20, "parents": 5, "elites": 1}})
    assert cfg.evolution.mutated_genes == 0.0
    pop = np.random.default_rng(1).normal(size=(20, 2000))
    fitness = np.random.default_rng(2).random(20)
    got, parent = ga.next_generation(cfg, "experts", 0, 3, pop, fitness)
    rng = genes_rng(cfg, "experts", 0, 4)
    want = pop[parent].copy()
    want += (rng.random(want.shape) < 0.1) * standard_normal(rng, want.shape)
    want[0] = pop[parent[0]]  # the elite
    assert np.array_equal(got, want)
    same = cfg.replace(evolution__mutated_genes=200.0)
    assert np.array_equal(ga.next_generation(same, "experts", 0, 3, pop, fitness)[0], got)


def test_ties_keep_the_lower_index_first():
    assert list(ga.rank(np.array([0.5, 0.9, 0.9, 0.1]))) == [1, 2, 0, 3]


def test_seeds_are_distinct_deterministic_and_rerun_a_life(tiny_cfg):
    seeds = ga.generation_seeds(tiny_cfg, "experts", 0, 0)
    flat = [s for row in seeds for s in row]
    assert len(set(flat)) == len(flat)
    assert seeds == ga.generation_seeds(tiny_cfg, "experts", 0, 0)
    assert seeds != ga.generation_seeds(tiny_cfg, "experts", 1, 0)
    assert seeds != ga.generation_seeds(tiny_cfg, "reinforcers", 0, 0)
    pop = ga.first_generation(tiny_cfg, "experts", 0)
    ev = ga.evaluate(tiny_cfg, "experts", pop[0], seeds[0])
    assert ev.fitness == live("experts", pop[0], seeds[0][0], tiny_cfg).fitness


def test_reinforcers_fitness_is_the_mean_over_childhood_seeds(tiny_cfg):
    cfg = tiny_cfg.replace(evolution__childhood_seeds=2)
    seeds = ga.generation_seeds(cfg, "reinforcers", 0, 0)[0]
    assert len(seeds) == 2
    genome = ga.first_generation(cfg, "reinforcers", 0)[0]
    lives = [live("reinforcers", genome, s, cfg).fitness for s in seeds]
    assert ga.evaluate(cfg, "reinforcers", genome, seeds).fitness == pytest.approx(np.mean(lives))


def test_impossible_ga_combinations_are_refused():
    with pytest.raises(ConfigError, match="evolution.parents: 3 must divide evolution.population"):
        Config.from_dict({"evolution": {"population": 20, "parents": 3}})
    with pytest.raises(ConfigError, match="evolution.elites: 6 is more than evolution.parents"):
        Config.from_dict({"evolution": {"elites": 6}})

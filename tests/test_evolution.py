"""The genetic algorithm: selection, elitism, mutation and seeds do what the docs say."""

import numpy as np
import pytest

from tdcbim.config import Config, ConfigError
from tdcbim.experiments import evolution as ga
from tdcbim.model.life import live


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

"""The adult sweep, a study beyond the paper: does the composition gain of an evolved
repertoire depend on how the adult selector learns?

For each re-evaluation seed of a run's final elite (as the composition read-outs take
them, so the childhood is the composition log's, bit for bit): one childhood, then the
adult phase under each cell of plan.adult_cells (the adult selector's actor rate, critic
rate and mode; every other key the config's), and once with each expert alone (forced
to act every step). The gain of a cell is its fitness over the best expert alone's.
"""

from __future__ import annotations

from tdcbim.config import Config
from tdcbim.experiments.evolution import reevaluation_seeds
from tdcbim.experiments.plan import adult_cells
from tdcbim.model.life import World, live_cells


def cell_config(cfg: Config, cell: dict) -> Config:
    """`cfg` with the adult selector's actor rate, critic rate and mode of `cell`."""
    changes = {
        "learning__selector_actor_lr_adult": cell["actor_lr"],
        "learning__selector_critic_lr_adult": cell["critic_lr"],
    }
    return cfg.replace(**changes, learning__adult_selector=cell["selector"])


def cell_worlds(cfg: Config) -> list[World]:
    """The world of each cell of plan.adult_cells, built once (a life lives its adult
    phase in each)."""
    return [World.build(cell_config(cfg, cell)) for cell in adult_cells(cfg)]


def life_payload(cfg: Config, condition: str, genome, run: int, worlds: list[World], rep: int) -> dict:
    """The /composition/adult_sweep message of re-evaluation life `rep` of a run's elite."""
    seed = reevaluation_seeds(cfg, condition, run)[rep]  # the composition life's seed (composition_seeds)
    lives, alone = live_cells(condition, genome, seed, cfg, worlds)
    return {
        "condition": condition,
        "run": run,
        "rep": rep,
        "seed": seed,
        "cells": adult_cells(cfg),
        "fitness": [life.fitness for life in lives],
        "performance": [life.performance.tolist() for life in lives],
        "alone_fitness": [a.fitness for a in alone],
        "alone_performance": [a.performance.tolist() for a in alone],
    }

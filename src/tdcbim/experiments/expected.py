"""What a job's log holds, from its config and its job alone (data/contents.py checks it).

    job                 what follows from the config, per message in log-time order
    evolve C run R      generation g = 0..G-1: its number, the seeds of every life
                        (evolution.generation_seeds), P fitnesses, P x 6 performances, P
                        parents (all -1 in generation 0); best genome g: its number,
                        life.genes(C, cfg) genes; the re-evaluation: generation G-1, its
                        seeds (evolution.reevaluation_seeds), R lives, the genome's size
    learn L run R       per test t and sub-task k: test, task, its seed (learner_seed),
                        window, steps, W = n_windows(steps, window) numbers per curve; a
                        childhood record per test for the learners that live as reinforcers
                        (n_windows(life.childhood_steps, window) x 4 colours x E experts);
                        a baseline (ppo) likewise, on the flat learner's seeds
    learn arm (all)     every run's tests as above, on the reinforcers' seeds, the arm's
                        /beyond/arm message and metadata (experiments/arms.py)
    trace L run R       per segment its steps t (traces.py: the first and last
                        trace.childhood_steps of childhood, the last trace.adult_steps of
                        each sub-task), E probabilities and reinforcer outputs per step;
                        one /robot/pose and /robot per step, 8 segments, 1 arena
    compose C run R     the follower table (6 sub-tasks x 3 colours x 2 hands); per
                        re-evaluation seed rep (composition_seeds): rep, seed, 6
                        performances, E experts' fitnesses and E x 6 performances,
                        6 best colour maps' performances and the 6 maps (4 experts each)
    reevaluate C run R  per re-evaluated generation g (plan.best_curve_generations): its
                        number, best_curve.lives seeds (evolution.best_curve_seeds), as many
                        fitnesses and lists of 6 performances
    adult C run R       per re-evaluation seed rep (composition_seeds): rep, seed, the cells
                        of plan.adult_cells, one fitness and 6 performances per cell, E
                        experts' fitnesses and E x 6 performances

G, P, R: evolution.generations, population, reevaluations; E: life.n_experts (an arm's own).
A log of a job no command runs (an unknown condition) has no Contents (None). A log made
from an evolution log (an evolved learner's tests, the evolved reinforcers' trace, a
composition, a best curve, an adult sweep) names it in its metadata (SOURCE: evolution_log,
evolution_sha256).
"""

from __future__ import annotations

import functools

from tdcbim.config import Config
from tdcbim.constants import BASELINES, N_COLOURS, N_TASKS, TASK_IDS, TRACK_RGB
from tdcbim.data import adult_sweep, best_curve
from tdcbim.data.contents import Contents, Shape
from tdcbim.data.provenance import ALL_RUNS
from tdcbim.experiments.arms import ARMS, arm_about, arm_metadata
from tdcbim.experiments.composition import HANDS, composition_seeds
from tdcbim.experiments.evolution import best_curve_seeds, generation_seeds, reevaluation_seeds
from tdcbim.experiments.learning_tests import learner_seed
from tdcbim.experiments.plan import (
    ADULT_CONDITIONS,
    EVOLVED,
    EVOLVED_LEARNERS,
    LEARNERS,
    LIVES_AS,
    TRACED,
    adult_cells,
    best_curve_generations,
)
from tdcbim.experiments.traces import SEGMENTS
from tdcbim.model.life import genes as genome_genes
from tdcbim.model.life import n_windows

SOURCE = ("evolution_log", "evolution_sha256")  # what elites.source writes


def expected(cfg: Config, meta: dict[str, str]) -> Contents | None:
    """The Contents of the log of job `meta` (kind, condition, run) made with `cfg`, made
    once per (config, job) in a process (the audit asks for each log's up to three times)."""
    return _expected(cfg, meta["kind"], meta["condition"], meta["run"])


@functools.lru_cache(maxsize=1024)
def _expected(cfg: Config, kind: str, condition: str, run: str) -> Contents | None:
    if kind == "learn" and run == ALL_RUNS:
        return _arm(cfg, condition) if condition in ARMS else None
    if not run.isdigit():
        return None
    if kind == "evolve" and condition in EVOLVED:
        return _evolution(cfg, condition, int(run))
    if kind == "learn" and condition in LEARNERS + BASELINES:
        return _learning(cfg, condition, int(run))
    if kind == "compose" and condition in EVOLVED:
        return _composition(cfg, condition, int(run))
    if kind == "reevaluate" and condition in EVOLVED:
        return _best_curve(cfg, condition, int(run))
    if kind == "adult" and condition in ADULT_CONDITIONS:
        return _adult_sweep(cfg, condition, int(run))
    if kind == "trace" and condition in TRACED and (condition != "handmade" or run == "0"):  # jobs.trace: run 0
        return _trace(cfg, condition, int(run))
    return None


def _evolution(cfg: Config, condition: str, run: int) -> Contents:
    ev = cfg.evolution
    P, G, R = ev.population, ev.generations, ev.reevaluations
    genes = Shape((genome_genes(condition, cfg),))
    generations = [
        {
            "condition": condition,
            "run": run,
            "generation": g,
            "fitness": Shape((P,)),
            "performance": Shape((P, N_TASKS)),
            "seeds": generation_seeds(cfg, condition, run, g),
            "parent": [-1] * P if g == 0 else Shape((P,)),
        }
        for g in range(G)
    ]
    reevaluation = {
        "generation": G - 1,
        "seeds": reevaluation_seeds(cfg, condition, run),
        "fitness": Shape((R,)),
        "performance": Shape((R, N_TASKS)),
        "genome": genes,
    }
    return Contents(
        {
            "/evolution/generation": generations,
            "/evolution/best": [{"generation": g, "genome": genes} for g in range(G)],
            "/evolution/reevaluation": [reevaluation],
        }
    )


def _per_test(cfg: Config, condition: str, runs: range, fields: dict) -> list[dict]:
    """One message per test of `runs`: its condition, run, test, window and `fields`."""
    lt = cfg.learning_test
    head = [
        {"condition": condition, "run": run, "test": test, "window": lt.window}
        for run in runs
        for test in range(lt.repeats)
    ]
    return [h | fields for h in head]


def _curves(cfg: Config, condition: str, lives_as: str, runs: range) -> list[dict]:
    """The /learning/curve messages of the tests of `runs`, six each, a learner living as `lives_as`."""
    lt = cfg.learning_test
    W = Shape((n_windows(lt.steps, lt.window),))
    numbers = {"steps": lt.steps, "rewards": W, "trials": W, "performance": W}
    return [
        h | {"task": task, "seed": learner_seed(cfg, lives_as, h["run"], h["test"])} | numbers
        for h in _per_test(cfg, condition, runs, {})
        for task in TASK_IDS
    ]


def _learning(cfg: Config, learner: str, run: int) -> Contents:
    windows, E = n_windows(cfg.life.childhood_steps, cfg.learning_test.window), cfg.life.n_experts
    picks = {"picks": Shape((windows, N_COLOURS, E)), "td_sum": Shape((windows, E)), "r_sum": Shape((windows, E))}
    lives_a_childhood = LIVES_AS.get(learner) == "reinforcers"  # recorded in the test's windows
    runs = range(run, run + 1)
    childhood = _per_test(cfg, learner, runs, picks) if lives_a_childhood else []
    messages = {"/learning/curve": _curves(cfg, learner, learner, runs), "/learning/childhood": childhood}
    return Contents(messages, sources=SOURCE if learner in EVOLVED_LEARNERS else ())


def _arm(cfg: Config, name: str) -> Contents:
    arm, runs = ARMS[name], range(cfg.experiment.runs)
    by_colour = Shape((n_windows(cfg.life.childhood_steps, cfg.learning_test.window), N_COLOURS, arm.experts))
    childhood = _per_test(cfg, name, runs, {"picks": by_colour, "td": by_colour, "r": by_colour})
    messages = {
        "/beyond/arm": [arm_about(arm)],
        "/learning/curve": _curves(cfg, name, "reinforcers", runs),  # every arm lives on the reinforcers' seeds
        "/beyond/childhood": childhood,
    }
    return Contents(messages, arm_metadata(arm))


def _trace(cfg: Config, learner: str, run: int) -> Contents:
    C, S = cfg.life.childhood_steps, cfg.learning_test.steps
    n, m, E = cfg.trace.childhood_steps, cfg.trace.adult_steps, cfg.life.n_experts
    spans = dict(zip(SEGMENTS, [range(n), range(C - n, C), *[range(S - m, S)] * N_TASKS]))
    steps = [
        {"condition": learner, "segment": segment, "run": run, "t": t, "prob": Shape((E,)), "reinforcer": Shape((E,))}
        for segment, ts in spans.items()
        for t in ts
    ]
    return Contents(
        {
            "/arena": [{}],
            "/trace/segment": [{}] * len(spans),
            "/trace/step": steps,
            "/robot/pose": [{}] * len(steps),
            "/robot": [{}] * len(steps),
        },
        sources=SOURCE if learner != "handmade" else (),
    )


def _composition(cfg: Config, condition: str, run: int) -> Contents:
    E = cfg.life.n_experts
    followers = {
        "sequences": Shape((N_TASKS,)),
        "oracle_steps": Shape((N_TASKS,)),
        "steps": Shape((N_TASKS, len(TRACK_RGB), len(HANDS))),
    }
    lives = [
        {
            "condition": condition,
            "run": run,
            "rep": rep,
            "seed": seed,
            "performance": Shape((N_TASKS,)),
            "alone_fitness": Shape((E,)),
            "alone_performance": Shape((E, N_TASKS)),
            "map_performance": Shape((N_TASKS,)),
            "maps": Shape((N_TASKS, 4)),
        }
        for rep, seed in enumerate(composition_seeds(cfg, condition, run))
    ]
    return Contents({"/composition/followers": [followers], "/composition/life": lives}, sources=SOURCE)


def _best_curve(cfg: Config, condition: str, run: int) -> Contents:
    L = cfg.best_curve.lives
    generations = [
        {
            "condition": condition,
            "run": run,
            "generation": g,
            "seeds": best_curve_seeds(cfg, condition, run, g),
            "fitness": Shape((L,)),
            "performance": Shape((L, N_TASKS)),
        }
        for g in best_curve_generations(cfg)
    ]
    return Contents({best_curve.TOPIC: generations}, sources=SOURCE)


def _adult_sweep(cfg: Config, condition: str, run: int) -> Contents:
    cells = adult_cells(cfg)
    E, C = cfg.life.n_experts, len(cells)
    lives = [
        {
            "condition": condition,
            "run": run,
            "rep": rep,
            "seed": seed,
            "cells": cells,
            "fitness": Shape((C,)),
            "performance": Shape((C, N_TASKS)),
            "alone_fitness": Shape((E,)),
            "alone_performance": Shape((E, N_TASKS)),
        }
        for rep, seed in enumerate(composition_seeds(cfg, condition, run))
    ]
    return Contents({adult_sweep.TOPIC: lives}, sources=SOURCE)

"""The long jobs, each writing one MCAP log, resumable (resumable.py) where long.

    evolve   one GA run of one condition (checkpoint after every generation)
    learn    the learning tests of one learner and run (checkpoint after every test)
    trace    the behaviour traces of the best reinforcers elite (short: no checkpoint;
             run again, it writes the same log)
    compose  the composition read-outs of one run's final elite (checkpoint after every
             life; composition.py)
    reevaluate  the best curve of one run: each generation's best genome lived again on
             fresh seeds (checkpoint after every generation re-evaluated)
    adult_sweep  the adult sweep of one run's final elite (a study beyond the paper;
             checkpoint after every life; adult_sweep.py)

Started again with the same arguments after an interruption, at any moment, a job goes
on from its last checkpoint and writes exactly the log an uninterrupted run writes
(every random number comes from a seed named by what it is for, see evolution.py and
seeds.py). The log appears under its final name only when complete.

With `threads` N > 1 a job runs N of its lives at once (a generation's, or its learning
tests; workers.py), and writes the same log and checkpoints as on one thread.

`learn`, `trace`, `compose`, `reevaluate` and `adult_sweep` read an evolution log only if it passes the audit and is
of the job asked for (an evolution log of that condition and run, made with this
config; elites.py); else LogError naming the file and the key that differs. Their logs
name that evolution log in their metadata (`evolution_log`, its file name;
`evolution_sha256`), which the audit checks.
"""

from __future__ import annotations

import sys
import time
from functools import partial
from pathlib import Path
from typing import TextIO

import numpy as np

from tdcbim.config import Config
from tdcbim.constants import N_TASKS
from tdcbim.data import adult_sweep as adult_sweep_log
from tdcbim.data import best_curve as best_curve_log
from tdcbim.data import composition as composition_log
from tdcbim.data.logs import SECOND
from tdcbim.experiments import adult_sweep as adults
from tdcbim.experiments import composition as comp
from tdcbim.experiments import evolution as ga
from tdcbim.experiments import learning_tests as learning
from tdcbim.experiments import traces
from tdcbim.experiments.elites import best_elite, bests, elite, source
from tdcbim.experiments.handmade import handmade_genome
from tdcbim.experiments.plan import (
    ADULT_CONDITIONS,
    EVOLVED,
    EVOLVED_LEARNERS,
    LEARNERS,
    TRACED,
    adult_sweep_steps,
    best_curve_generations,
    composition_steps,
    learning_test_steps,
    life_steps,
    lives_per_individual,
)
from tdcbim.experiments.progress import duration
from tdcbim.experiments.resumable import Resumable, fingerprint
from tdcbim.experiments.workers import in_order


def evolve(
    cfg: Config, condition: str, run: int, out: str | Path, progress: TextIO | None = sys.stderr, threads: int = 1
) -> Path:
    """One GA run of `condition`; writes the MCAP log `out` and returns its path. A
    generation's lives, and the re-evaluation's, run on `threads` threads (workers.py).
    The checkpoint after every generation holds the messages so far and the next
    population."""
    if condition not in EVOLVED:
        raise ValueError(f"unknown condition {condition!r} (allowed: {', '.join(EVOLVED)})")
    ev = cfg.evolution

    def first() -> dict:
        population = ga.first_generation(cfg, condition, run).tolist()
        return {"population": population, "parent": [-1] * ev.population, "fitness": None}

    key = fingerprint(cfg, kind="evolve", condition=condition, run=run)
    steps_per_generation = ev.population * lives_per_individual(cfg, condition) * life_steps(cfg, condition)
    label = f"{condition} run {run}"
    with Resumable(out, key, label, ev.generations, "generation", progress, first, counter="generation") as job:
        for g in job.todo():
            population = np.array(job.state["population"], dtype=np.float64)
            seeds = ga.generation_seeds(cfg, condition, run, g)
            evals = ga.evaluate_all(cfg, condition, population, seeds, threads)
            fitness = np.array([e.fitness for e in evals])
            best = int(ga.rank(fitness)[0])
            messages = [
                {
                    "topic": "/evolution/generation",
                    "log_time": g * SECOND,
                    "payload": {
                        "condition": condition,
                        "run": run,
                        "generation": g,
                        "fitness": fitness.tolist(),
                        "performance": [e.performance.tolist() for e in evals],
                        "seeds": [list(e.seeds) for e in evals],
                        "parent": list(job.state["parent"]),
                    },
                },
                {
                    "topic": "/evolution/best",
                    "log_time": g * SECOND,
                    "payload": {
                        "generation": g,
                        "individual": best,
                        "fitness": float(fitness[best]),
                        "genome": population[best].tolist(),
                    },
                },
            ]
            nxt = {}
            if g + 1 < ev.generations:
                children, parent = ga.next_generation(cfg, condition, run, g, population, fitness)
                nxt = {"population": children.tolist(), "parent": parent.tolist()}
            summary = f"best {fitness.max():.3f}  mean {fitness.mean():.3f}"
            job.record(messages, summary, steps_per_generation, **nxt, fitness=fitness.tolist())

        population = np.array(job.state["population"], dtype=np.float64)
        top = int(ga.rank(np.array(job.state["fitness"]))[0])
        seeds = ga.reevaluation_seeds(cfg, condition, run)
        job.bar.say(f"re-evaluating the final elite (individual {top}) on {len(seeds)} fresh seeds")
        lives = ga.evaluate_all(cfg, condition, [population[top]] * len(seeds), [[s] for s in seeds], threads)
        reevaluation = {
            "topic": "/evolution/reevaluation",
            "log_time": ev.generations * SECOND,
            "payload": {
                "generation": ev.generations - 1,
                "individual": top,
                "fitness": [e.fitness for e in lives],
                "performance": [e.performance.tolist() for e in lives],
                "seeds": seeds,
                "genome": population[top].tolist(),
            },
        }
        fits = [e.fitness for e in lives]
        said = (
            f"re-evaluated elite {np.mean(fits):.3f} +/- {np.std(fits):.3f}; "
            f"{duration(time.perf_counter() - job.bar.t0)} in this process; "
        )
        messages = [*job.messages, reevaluation]
        return job.finish(cfg, messages, said=said, kind="evolve", condition=condition, run=str(run))


def learn(
    cfg: Config,
    condition: str,
    run: int,
    out: str | Path,
    evolution_log: str | Path | None = None,
    progress: TextIO | None = sys.stderr,
    config_name: str = "the config given",
    threads: int = 1,
) -> Path:
    """Learning tests of one run (learning_tests.py): the elite of `evolution_log`, or the
    flat learner. Checkpointed after every test; the tests run on `threads` threads, each
    checkpointed in order."""
    if condition not in LEARNERS:
        raise ValueError(f"unknown learner {condition!r} (allowed: {', '.join(LEARNERS)})")
    if (condition in EVOLVED_LEARNERS) != (evolution_log is not None):
        raise ValueError(
            f"{condition}: "
            + ("needs --evolution (the run's evolution log)" if evolution_log is None else "takes no evolution log")
        )
    evolved = elite(evolution_log, cfg, condition, run, config_name)[0] if evolution_log else None
    sources = source(evolution_log) if evolution_log else {}
    genome = learning.learner_genome(cfg, condition, evolved)
    lt = cfg.learning_test
    key = fingerprint(
        cfg, kind="learn", condition=condition, run=run, genome=None if genome is None else genome.tolist()
    )
    steps = learning_test_steps(cfg, condition)
    with Resumable(out, key, f"learn {condition} run {run}", lt.repeats, "test", progress) as job:
        todo = job.todo()
        tests = in_order(partial(learning.run_test, cfg, condition, genome, run), todo, threads)
        for test, (result, curves) in zip(todo, tests, strict=True):
            seed = learning.learner_seed(cfg, condition, run, test)
            messages = [learning.curve_message(cfg, condition, run, test, test, c, seed) for c in curves]
            if result.child is not None:
                ch = result.child
                messages.append(
                    {
                        "topic": "/learning/childhood",
                        "log_time": test * N_TASKS * SECOND,
                        "payload": {
                            "condition": condition,
                            "run": run,
                            "test": test,
                            "window": lt.window,  # the test's childhood is recorded in its windows
                            "picks": ch.picks.tolist(),
                            "td_sum": ch.td_sum.tolist(),
                            "r_sum": ch.r_sum.tolist(),
                        },
                    }
                )
            messages.sort(key=lambda m: m["log_time"])  # a test's messages come after the last test's
            last = np.mean([c.performance[-1] for c in curves])
            job.record(messages, f"last-window performance {last:.3f}", steps)
        return job.finish(cfg, kind="learn", condition=condition, run=str(run), **sources)


def trace(
    cfg: Config,
    evolution_logs: list[str | Path],
    out: str | Path,
    progress: TextIO | None = sys.stderr,
    learner: str = "reinforcers",
    config_name: str = "the config given",
) -> Path:
    """Behaviour traces (traces.py) of the best final elite among reinforcers runs, or,
    for learner `handmade`, of the hand-made reinforcers (run 0, no evolution log). One
    unit of work, so no checkpoint: run again, it writes the same log."""
    if learner not in TRACED:
        raise ValueError(f"unknown learner {learner!r} to trace (allowed: {', '.join(TRACED)})")
    logs = sorted(Path(p) for p in evolution_logs)
    with Resumable(out, "", "trace", 1, "trace", progress) as job:
        if learner == "handmade":
            if logs:
                raise ValueError("handmade: takes no evolution log")
            genome, run, sources = handmade_genome(cfg.life.n_experts), 0, {}
            job.bar.say("tracing the hand-made reinforcers (run 0)")
        else:
            if not logs:
                raise ValueError("trace needs at least one reinforcers evolution log")
            log, genome, fitness, run = best_elite(logs, cfg, "reinforcers", config_name)
            sources = source(log)
            job.bar.say(f"tracing the elite of {log} (re-evaluated fitness {fitness:.3f})")
        segments = traces.trace_life(cfg, genome, run)
        messages = traces.log_messages(cfg, segments, learner, run)
        messages.sort(key=lambda m: m["log_time"])
        said = f"{len(messages)} messages; "
        return job.finish(cfg, messages, said=said, kind="trace", condition=learner, run=str(run), **sources)


def compose(
    cfg: Config,
    condition: str,
    run: int,
    out: str | Path,
    evolution_log: str | Path,
    progress: TextIO | None = sys.stderr,
    config_name: str = "the config given",
    threads: int = 1,
) -> Path:
    """Composition read-outs (composition.py) of the final elite of `evolution_log`: one
    /composition/life message per re-evaluation seed, and the oracle's single-follower
    table. Checkpointed after every life; lives run on `threads` threads."""
    genome, sources, reps, key = _final_elite(cfg, "compose", condition, run, evolution_log, config_name, EVOLVED)
    steps = composition_steps(cfg, condition)
    with Resumable(out, key, f"compose {condition} run {run}", reps, "life", progress) as job:
        if not job.messages:
            followers = comp.followers_table(cfg)
            job.messages.append({"topic": "/composition/followers", "log_time": 0, "payload": followers})
        todo = job.todo()
        lives = in_order(partial(comp.life_payload, cfg, condition, genome, run), todo, threads)
        for rep, payload in zip(todo, lives, strict=True):
            best = max(payload["alone_fitness"])
            message = {"topic": "/composition/life", "log_time": rep * SECOND, "payload": payload}
            job.record([message], f"hierarchy {payload['fitness']:.3f}  best expert alone {best:.3f}", steps)
        schemas = composition_log.SCHEMAS
        return job.finish(cfg, None, schemas, kind="compose", condition=condition, run=str(run), **sources)


def _final_elite(cfg: Config, kind: str, condition: str, run: int, evolution_log, config_name: str, allowed):
    """What a job on a run's final elite (compose, adult_sweep) starts from: the elite's
    genome, the metadata naming its evolution log, its lives (one per re-evaluation seed)
    and the job's fingerprint; ValueError for a condition not `allowed`."""
    if condition not in allowed:
        raise ValueError(f"unknown condition {condition!r} (allowed: {', '.join(allowed)})")
    genome = elite(evolution_log, cfg, condition, run, config_name)[0]
    key = fingerprint(cfg, kind=kind, condition=condition, run=run, genome=genome.tolist())
    return genome, source(evolution_log), len(comp.composition_seeds(cfg, condition, run)), key


def reevaluate(
    cfg: Config,
    condition: str,
    run: int,
    out: str | Path,
    evolution_log: str | Path,
    progress: TextIO | None = sys.stderr,
    config_name: str = "the config given",
    threads: int = 1,
) -> Path:
    """The best curve without the winner's curse: for each generation g of
    plan.best_curve_generations, g's best genome of `evolution_log` (its /evolution/best)
    lived again on best_curve.lives fresh seeds (evolution.best_curve_seeds), one
    /evolution/best_reevaluation message each. Checkpointed after every generation; the
    lives, of every generation left, run on `threads` threads."""
    if condition not in EVOLVED:
        raise ValueError(f"unknown condition {condition!r} (allowed: {', '.join(EVOLVED)})")
    best = bests(evolution_log, cfg, condition, run, config_name)
    sources = source(evolution_log)
    generations = best_curve_generations(cfg)
    key = fingerprint(cfg, kind="reevaluate", condition=condition, run=run, evolution=sources["evolution_sha256"])
    steps = cfg.best_curve.lives * life_steps(cfg, condition)
    label = f"best curve {condition} run {run}"
    with Resumable(out, key, label, len(generations), "generation", progress) as job:
        todo = [generations[u] for u in job.todo()]
        seeds = {g: ga.best_curve_seeds(cfg, condition, run, g) for g in todo}
        lives = [(g, s) for g in todo for s in seeds[g]]
        lived = in_order(partial(_best_life, cfg, condition, best), lives, threads)
        for g in todo:
            evals = [next(lived) for _ in seeds[g]]
            payload = {
                "condition": condition,
                "run": run,
                "generation": g,
                "individual": best[g]["individual"],
                "seeds": seeds[g],
                "fitness": [e.fitness for e in evals],
                "performance": [e.performance.tolist() for e in evals],
            }
            message = {"topic": best_curve_log.TOPIC, "log_time": g * SECOND, "payload": payload}
            again = np.mean(payload["fitness"])
            job.record([message], f"generation {g}: logged best {best[g]['fitness']:.3f}, again {again:.3f}", steps)
        schemas = best_curve_log.SCHEMAS
        return job.finish(cfg, None, schemas, kind="reevaluate", condition=condition, run=str(run), **sources)


def adult_sweep(
    cfg: Config,
    condition: str,
    run: int,
    out: str | Path,
    evolution_log: str | Path,
    progress: TextIO | None = sys.stderr,
    config_name: str = "the config given",
    threads: int = 1,
) -> Path:
    """The adult sweep (adult_sweep.py) of the final elite of `evolution_log`: one
    /composition/adult_sweep message per re-evaluation seed. Checkpointed after every
    life; lives run on `threads` threads."""
    allowed = ADULT_CONDITIONS
    genome, sources, reps, key = _final_elite(cfg, "adult", condition, run, evolution_log, config_name, allowed)
    steps = adult_sweep_steps(cfg, condition) // reps
    with Resumable(out, key, f"adult sweep {condition} run {run}", reps, "life", progress) as job:
        worlds = adults.cell_worlds(cfg)
        todo = job.todo()
        lives = in_order(partial(adults.life_payload, cfg, condition, genome, run, worlds), todo, threads)
        for rep, payload in zip(todo, lives, strict=True):
            best = max(payload["alone_fitness"])
            gains = [f / best for f in payload["fitness"]] if best > 0 else []
            said = f"best expert alone {best:.3f}, gain {min(gains):.2f}..{max(gains):.2f}" if gains else "no gain"
            message = {"topic": adult_sweep_log.TOPIC, "log_time": rep * SECOND, "payload": payload}
            job.record([message], said, steps)
        schemas = adult_sweep_log.SCHEMAS
        return job.finish(cfg, None, schemas, kind="adult", condition=condition, run=str(run), **sources)


def _best_life(cfg: Config, condition: str, best: dict[int, dict], life: tuple[int, int]) -> ga.Evaluation:
    """One life of generation g's best genome on `seed` (life: (g, seed)), as the final
    elite's re-evaluation lives its own (evolution.evaluate, one seed)."""
    g, seed = life
    return ga.evaluate(cfg, condition, np.array(best[g]["genome"], dtype=np.float64), [seed])

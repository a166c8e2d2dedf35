"""`tdcbim audit --replay`: lives that the logs name, lived again, every logged number
compared bit for bit (the simulation gives the same bits on every CPU: docs/checks.md).

What one item of a replay lives again, and the numbers it compares:

    individual    evolve: a GA individual of one generation, its genome rebuilt
                  (derived.populations: the config's seeds, the logged fitnesses), on
                  its seeds (evolution.evaluate): fitness[i], performance[i] of its
                  /evolution/generation message
    reevaluation  evolve: one life of the final elite on its re-evaluation seed:
                  fitness[r], performance[r] of /evolution/reevaluation
    test          learn: one learning test (learning_tests.run_test; an arm's:
                  studies.arm_messages): its six /learning/curve messages whole and its
                  childhood record (/learning/childhood, or an arm's /beyond/childhood)
    life          compose: one composition life (live_alone): the hierarchy's fitness and
                  performance, each expert alone's, and per sub-task the performance of
                  the colour map logged as its best (`all`: every map, experiments/
                  composition.life_payload, so that the best is the best)
    followers     compose: the oracle's single-follower table, whole
    best          reevaluate: one life of a generation's best genome on its best-curve
                  seed (evolution.evaluate): fitness[r], performance[r] of its
                  /evolution/best_reevaluation message, and its individual (the evolution
                  log's best of that generation)
    segment       trace: the traced life again, one segment through the reference (`all`:
                  every segment): each of its /trace/step messages whole
    cells         adult: one life of an adult sweep (adult_sweep.life_payload): its
                  /composition/adult_sweep message whole, every cell and expert alone

The genome of a learn, compose, trace or adult log is the final elite of the evolution log it
names (evolution_sha256), found among the logs audited (a best-curve log's: that log's
/evolution/best genomes); the hand-made reinforcers' and the flat learners' need none.
Not replayed, and said so: a log whose evolution log is not among them; PPO's logs
(PyTorch's numbers differ by CPU); a log made before the simulation was portable
(derived.portable: every log under docs/results/), whose lives drew NumPy's normals and
called the C library's functions, so that a life lived today need not be theirs (at the
paper scale the experts' still match, the reinforcers' do not).

The sample (`sample`, the default) is seeded from each log's experiment.seed and its job,
so it is the same at every audit of the same logs. It replays one item of each kind of
each log (the kinds above, the cheapest of each), then more, in a seeded order, while the
whole replay costs at most SHARE of what the logs cost to make (the first ones even where
they alone cost more). A cost is agent steps: a life's childhood_steps + 6 x adult_steps,
a learning test's, a composition life's (plan.py); REFERENCE_STEPS per traced step (the
reference) and ORACLE_STEPS per step of the oracle's followers, which are that much
slower; a followers table once per config (it is made once). `all` replays every item:
the run again.

Each item gives an Outcome: the fields it compared, how many numbers, and its problems,
each one line `<topic> message <k> (log time <ns>): <field> is <x> in the log, <y>
re-lived`. The certificate (`certificate`, `write_certificate`) says what was replayed and
matched, per log and message, with the machine and the code that replayed it.
"""

from __future__ import annotations

import functools
import json
import math
import platform
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

import llvmlite
import numba
import numpy as np

from tdcbim import __version__
from tdcbim.config import Config
from tdcbim.constants import N_TASKS
from tdcbim.data.adult_sweep import TOPIC as ADULT_SWEEP
from tdcbim.data.best_curve import TOPIC as BEST_CURVE
from tdcbim.data.files import sha256_file, write_all
from tdcbim.data.logs import SECOND, Message, provenance
from tdcbim.data.provenance import log_config
from tdcbim.data.substance import bits
from tdcbim.experiments import adult_sweep as adults
from tdcbim.experiments import composition as comp
from tdcbim.experiments import derived, traces
from tdcbim.experiments import evolution as ga
from tdcbim.experiments import learning_tests as learning
from tdcbim.experiments.handmade import handmade_genome
from tdcbim.experiments.learning_tests import learning_config
from tdcbim.experiments.plan import (
    EVOLVED_LEARNERS,
    LEARNERS,
    adult_sweep_steps,
    colour_maps,
    composition_steps,
    learning_test_steps,
    life_steps,
    lives_per_individual,
    map_steps,
    run_steps,
)
from tdcbim.experiments.progress import Progress
from tdcbim.experiments.seeds import trace_seed
from tdcbim.experiments.studies import ARMS, arm_messages
from tdcbim.experiments.workers import in_order
from tdcbim.model.life import World, live, live_alone

SHARE = 0.10  # a sample's cost, at most, as a share of what the logs cost to make
REFERENCE_STEPS = 250  # agent steps of the kernel that one traced step (in the reference) costs
ORACLE_STEPS = 50  # agent steps of the kernel that one step of the oracle's follower costs
REPLAY = 0x5E9  # the sample's stream, beside experiment.seed (as seeds.GENES is)
MODES = ("sample", "all")


@dataclass(eq=False)
class Log:
    """A log that passed the audit, as the replay reads it."""

    path: Path
    meta: dict[str, str]
    messages: list[Message]
    cfg: Config = field(init=False)
    sha256: str = field(init=False)
    topics: dict[str, list[tuple[int, dict]]] = field(init=False)  # topic -> [(log time, payload)], log-time order
    at: dict[tuple[str, int], tuple[int, dict]] = field(init=False)  # (topic, log time) -> its first (k, payload)

    def __post_init__(self) -> None:
        self.cfg = Config.from_dict(log_config(self.path))
        self.sha256 = sha256_file(self.path)
        self.topics, self.at = {}, {}
        for m in self.messages:
            mine = self.topics.setdefault(m.topic, [])
            self.at.setdefault((m.topic, m.log_time), (len(mine), m.payload))
            mine.append((m.log_time, m.payload))

    @property
    def job(self) -> str:
        return f"{self.meta['kind']} {self.meta['condition']} run {self.meta['run']}"


# A part of a replay: (topic, log time, [(field path, the number re-lived)]), the path a
# tuple of keys and indices into the message's payload
Part = tuple[str, int, list[tuple[tuple, Any]]]


@dataclass(eq=False)
class Item:
    """One thing to live again: `replay()` gives its Parts."""

    log: Log
    kind: str  # individual, reevaluation, test, life, followers, segment, best, cells
    what: str  # in words: "generation 2, individual 4"
    steps: int  # its cost, in agent steps
    replay: Callable[[], list[Part]] = field(repr=False)


@dataclass
class Outcome:
    item: Item
    parts: list[tuple[str, int, int, list[str], int]]  # (topic, k, log time, fields, numbers) compared
    problems: list[str]
    seconds: float


def _where(log: Log, topic: str, t: int) -> tuple[int, dict] | None:
    """(k, payload) of the log's message of `topic` at log time t (the first), or None."""
    return log.at.get((topic, t))


def _name(path: tuple) -> str:
    head, *rest = path
    return str(head) + "".join(f"[{i}]" for i in rest)


def _get(payload, path: tuple):
    for key in path:
        payload = payload[key]
    return payload


def _differ(held, lived, at: str) -> tuple[str, Any, Any] | None:
    """(where, held, lived) of the first number or value that is not the same, bit for bit."""
    if isinstance(lived, list) or isinstance(held, list):
        if not (isinstance(lived, list) and isinstance(held, list)) or len(held) != len(lived):
            return at, _short(held), _short(lived)
        for i, (a, b) in enumerate(zip(held, lived)):
            found = _differ(a, b, f"{at}[{i}]")
            if found:
                return found
        return None
    if isinstance(lived, dict) or isinstance(held, dict):
        if not (isinstance(lived, dict) and isinstance(held, dict)) or held.keys() != lived.keys():
            return at, _short(held), _short(lived)
        for key in lived:
            found = _differ(held[key], lived[key], f"{at}.{key}")
            if found:
                return found
        return None
    if bits(lived) is not None and bits(held) is not None:
        return None if bits(held) == bits(lived) else (at, held, lived)
    return None if held == lived and type(held) is type(lived) else (at, held, lived)


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _numbers(value) -> int:
    if isinstance(value, list):
        return sum(_numbers(v) for v in value)
    if isinstance(value, dict):
        return sum(_numbers(v) for v in value.values())
    return 1


def hint(meta: dict[str, str]) -> str:
    """Why a log's lives may not be today's, for a mismatch's line ('' if nothing says so)."""
    here = _here_revision()
    rev = derived.revision(meta)
    if not derived.portable(meta):
        return (
            f"; the log was made at revision {rev[:12]}, before the simulation was portable "
            f"({derived.PORTABLE[:12]}): its lives drew NumPy's normals and called the C library's functions, "
            "so a life lived today need not be its life"
        )
    if rev != here.split("+")[0]:
        return f"; the log was made by revision {rev[:12]}, this is {here[:12]}"
    return ""


def compare(log: Log, parts: list[Part]) -> tuple[list[tuple[str, int, int, list[str], int]], list[str]]:
    """The parts re-lived against the log: what was compared, and the problems."""
    done, problems = [], []
    for topic, t, values in parts:
        found = _where(log, topic, t)
        if found is None:
            problems.append(f"{topic}: no message at log time {t}, which the replay gives")
            continue
        k, payload = found
        names, count, bad = [], 0, []
        for path, lived in values:
            try:
                held = _get(payload, path)
            except (KeyError, IndexError, TypeError):
                bad.append(f"{_name(path)} is missing in the log")
                continue
            names.append(_name(path))
            count += _numbers(lived)
            diff = _differ(held, lived, _name(path))
            if diff:
                bad.append(f"{diff[0]} is {diff[1]!r} in the log, {diff[2]!r} re-lived")
        if bad:
            more = f" (and {len(bad) - 1} more fields)" if len(bad) > 1 else ""
            problems.append(f"{topic} message {k} (log time {t}): {bad[0]}{more}{hint(log.meta)}")
        done.append((topic, k, t, names, count))
    return done, problems


# ---- what each log can replay


def _evolution_elite(log: Log, logs: dict[Path, Log]) -> tuple[Log | None, str]:
    """The evolution log that a learn, compose, trace or best-curve log comes from, among `logs`."""
    sha = log.meta.get("evolution_sha256")
    for other in logs.values():
        if other.meta["kind"] == "evolve" and other.sha256 == sha:
            return other, ""
    want = "reinforcers" if log.meta["kind"] == "trace" else log.meta["condition"]
    if sha is None:
        for other in logs.values():
            same = (other.meta["condition"], other.meta["run"]) == (want, log.meta["run"])
            if other.meta["kind"] == "evolve" and same:
                return other, ""
    named = log.meta.get("evolution_log", f"the {want} run {log.meta['run']} evolution log")
    return None, f"its evolution log ({named}) is not among the logs audited"


def _elite_genome(evo: Log) -> np.ndarray:
    payload = evo.topics["/evolution/reevaluation"][0][1]
    return np.asarray(payload["genome"], dtype=np.float64)


def items(log: Log, logs: dict[Path, Log], mode: str, older: bool = False) -> tuple[list[Item], str]:
    """Every item a log can replay (in its own order), or ([], why it cannot). `older`:
    a log made before the simulation was portable too (its numbers will differ)."""
    if not older and not derived.portable(log.meta):
        return [], (
            f"made at revision {derived.revision(log.meta)[:12]}, before the simulation was portable "
            f"({derived.PORTABLE[:12]}): its lives drew NumPy's normals and called the C library's functions"
        )
    kind = log.meta["kind"]
    if kind == "evolve":
        return _evolve_items(log), ""
    if kind == "learn":
        return _learn_items(log, logs)
    if kind == "compose":
        return _compose_items(log, logs, mode)
    if kind == "trace":
        return _trace_items(log, logs, mode)
    if kind == "reevaluate":
        return _best_curve_items(log, logs)
    if kind == "adult":
        return _adult_items(log, logs)
    return [], f"no replay for a {kind} log"


def _evolve_items(log: Log) -> list[Item]:
    cfg, condition, run = log.cfg, log.meta["condition"], int(log.meta["run"])
    gens = [p for _, p in log.topics.get("/evolution/generation", [])]
    pops = derived.populations(cfg, condition, run, gens, legacy=not derived.portable(log.meta))
    life, lives = life_steps(cfg, condition), lives_per_individual(cfg, condition)
    out = []

    def individual(g: int, i: int) -> list[Part]:
        ev = ga.evaluate(cfg, condition, pops[g][0][i], ga.generation_seeds(cfg, condition, run, g)[i])
        return [
            (
                "/evolution/generation",
                g * SECOND,
                [(("fitness", i), ev.fitness), (("performance", i), ev.performance.tolist())],
            )
        ]

    for g in range(len(gens)):
        for i in range(cfg.evolution.population):
            out.append(
                Item(
                    log,
                    "individual",
                    f"generation {g}, individual {i}",
                    lives * life,
                    lambda g=g, i=i: individual(g, i),
                )
            )
    reevaluation = log.topics.get("/evolution/reevaluation", [])
    if reevaluation:
        t, payload = reevaluation[0]
        genome = np.asarray(payload["genome"], dtype=np.float64)
        seeds = ga.reevaluation_seeds(cfg, condition, run)

        def again(r: int) -> list[Part]:
            ev = ga.evaluate(cfg, condition, genome, [seeds[r]])
            return [
                (
                    "/evolution/reevaluation",
                    t,
                    [(("fitness", r), ev.fitness), (("performance", r), ev.performance.tolist())],
                )
            ]

        for r in range(len(seeds)):
            out.append(Item(log, "reevaluation", f"re-evaluation life {r}", life, lambda r=r: again(r)))
    return out


def _learn_items(log: Log, logs: dict[Path, Log]) -> tuple[list[Item], str]:
    cfg, learner, run = log.cfg, log.meta["condition"], log.meta["run"]
    lt = cfg.learning_test
    if learner in ARMS:
        arm = ARMS[learner]
        elites = {}
        if arm.reinforcers == "evolved":
            for other in logs.values():
                if other.meta["kind"] == "evolve" and other.meta["condition"] == "reinforcers":
                    elites[int(other.meta["run"])] = _elite_genome(other)
            missing = [r for r in range(cfg.experiment.runs) if r not in elites]
            if missing:
                return [], f"its reinforcers run {missing[0]} evolution log is not among the logs audited"

        def arm_test(r: int, test: int) -> list[Part]:
            return [_whole(m) for m in arm_messages(cfg, arm, r, test, elites.get(r))]

        steps = learning_test_steps(cfg, "handmade")
        return [
            Item(log, "test", f"run {r}, learning test {test}", steps, lambda r=r, test=test: arm_test(r, test))
            for r in range(cfg.experiment.runs)
            for test in range(lt.repeats)
        ], ""
    if learner not in LEARNERS:
        return [], f"{learner}: PyTorch's numbers differ by CPU (docs/checks.md), so its tests are not replayed"
    run = int(run)
    evolved = None
    if learner in EVOLVED_LEARNERS:
        evo, why = _evolution_elite(log, logs)
        if evo is None:
            return [], why
        evolved = _elite_genome(evo)
    genome = learning.learner_genome(cfg, learner, evolved)

    def test_parts(test: int) -> list[Part]:
        result, curves = learning.run_test(cfg, learner, genome, run, test)
        seed = learning.learner_seed(cfg, learner, run, test)
        parts = [_whole(learning.curve_message(cfg, learner, run, test, test, c, seed)) for c in curves]
        if result.child is not None:
            ch = result.child
            head = {"condition": learner, "run": run, "test": test, "window": lt.window}
            payload = head | {"picks": ch.picks.tolist(), "td_sum": ch.td_sum.tolist(), "r_sum": ch.r_sum.tolist()}
            parts.append(
                _whole({"topic": "/learning/childhood", "log_time": test * N_TASKS * SECOND, "payload": payload})
            )
        return parts

    steps = learning_test_steps(cfg, learner)
    return [Item(log, "test", f"learning test {t}", steps, lambda t=t: test_parts(t)) for t in range(lt.repeats)], ""


def _whole(message: dict) -> Part:
    """A message re-lived, every field of it compared."""
    return message["topic"], message["log_time"], [((key,), value) for key, value in message["payload"].items()]


def _followers_cost(cfg: Config) -> int:
    """The followers table's cost: 6 sub-tasks x 3 colours x 2 hands, a trial each, at most its timeout."""
    return N_TASKS * 3 * 2 * cfg.life.trial_timeout * ORACLE_STEPS


def _compose_items(log: Log, logs: dict[Path, Log], mode: str) -> tuple[list[Item], str]:
    cfg, condition, run = log.cfg, log.meta["condition"], int(log.meta["run"])
    evo, why = _evolution_elite(log, logs)
    if evo is None:
        return [], why
    genome = _elite_genome(evo)
    E = cfg.life.n_experts
    out = []

    def life(rep: int, t: int, payload: dict) -> list[Part]:
        if mode == "all":
            return [
                _whole(
                    {
                        "topic": "/composition/life",
                        "log_time": t,
                        "payload": comp.life_payload(cfg, condition, genome, run, rep),
                    }
                )
            ]
        maps = sorted({tuple(m) for m in payload["maps"]})
        seed = comp.composition_seeds(cfg, condition, run)[rep]
        selectors = [comp.map_selector(m, E) for m in maps]
        whole, alone, fixed = live_alone(condition, genome, seed, cfg, selectors, map_steps(cfg))
        values = [
            (("seed",), seed),
            (("fitness",), whole.fitness),
            (("performance",), whole.performance.tolist()),
            (("alone_fitness",), [a.fitness for a in alone]),
            (("alone_performance",), [a.performance.tolist() for a in alone]),
        ]
        values += [
            (("map_performance", k), float(fixed[maps.index(tuple(m)), k])) for k, m in enumerate(payload["maps"])
        ]
        return [("/composition/life", t, values)]

    for rep, (t, payload) in enumerate(log.topics.get("/composition/life", [])):
        n_maps = len(colour_maps(E)) if mode == "all" else len({tuple(m) for m in payload["maps"]})
        steps = life_steps(cfg, condition) + E * N_TASKS * cfg.life.adult_steps + n_maps * N_TASKS * map_steps(cfg)
        out.append(Item(log, "life", f"composition life {rep}", steps, lambda rep=rep, t=t, p=payload: life(rep, t, p)))
    if log.topics.get("/composition/followers"):
        t = log.topics["/composition/followers"][0][0]

        def followers(t: int = t) -> list[Part]:
            return [_whole({"topic": "/composition/followers", "log_time": t, "payload": _followers(cfg)})]

        out.append(Item(log, "followers", "the oracle's single-follower table", _followers_cost(cfg), followers))
    return out, ""


_FOLLOWERS: dict[Config, dict] = {}  # config -> its followers table, made once in a process


def _best_curve_items(log: Log, logs: dict[Path, Log]) -> tuple[list[Item], str]:
    cfg, condition, run = log.cfg, log.meta["condition"], int(log.meta["run"])
    evo, why = _evolution_elite(log, logs)
    if evo is None:
        return [], why
    bests = {p["generation"]: p for _, p in evo.topics.get("/evolution/best", [])}
    life = life_steps(cfg, condition)

    def again(g: int, r: int, t: int) -> list[Part]:
        best = bests[g]
        seed = ga.best_curve_seeds(cfg, condition, run, g)[r]
        ev = ga.evaluate(cfg, condition, np.asarray(best["genome"], dtype=np.float64), [seed])
        values = [
            (("individual",), best["individual"]),
            (("seeds", r), seed),
            (("fitness", r), ev.fitness),
            (("performance", r), ev.performance.tolist()),
        ]
        return [(BEST_CURVE, t, values)]

    out = []
    for t, payload in log.topics.get(BEST_CURVE, []):
        g = payload["generation"]
        if g not in bests:
            return [], f"its evolution log holds no best genome of generation {g}"
        for r in range(len(payload["seeds"])):
            what = f"generation {g}'s best, life {r}"
            out.append(Item(log, "best", what, life, lambda g=g, r=r, t=t: again(g, r, t)))
    return out, ""


def _adult_items(log: Log, logs: dict[Path, Log]) -> tuple[list[Item], str]:
    cfg, condition, run = log.cfg, log.meta["condition"], int(log.meta["run"])
    evo, why = _evolution_elite(log, logs)
    if evo is None:
        return [], why
    genome = _elite_genome(evo)
    steps = adult_sweep_steps(cfg, condition) // cfg.evolution.reevaluations
    worlds = functools.cache(adults.cell_worlds)  # built once a log, at its first item (18 oracles)

    def life(rep: int, t: int) -> list[Part]:
        payload = adults.life_payload(cfg, condition, genome, run, worlds(cfg), rep)
        return [_whole({"topic": ADULT_SWEEP, "log_time": t, "payload": payload})]

    lives = enumerate(log.topics.get(ADULT_SWEEP, []))
    return [Item(log, "cells", f"adult-sweep life {r}", steps, lambda r=r, t=t: life(r, t)) for r, (t, _) in lives], ""


def _followers(cfg: Config) -> dict:
    if cfg not in _FOLLOWERS:
        _FOLLOWERS[cfg] = comp.followers_table(cfg)
    return _FOLLOWERS[cfg]


def _trace_items(log: Log, logs: dict[Path, Log], mode: str) -> tuple[list[Item], str]:
    cfg, learner, run = log.cfg, log.meta["condition"], int(log.meta["run"])
    if learner == "handmade":
        genome = handmade_genome(cfg.life.n_experts)
    else:
        evo, why = _evolution_elite(log, logs)
        if evo is None:
            return [], why
        genome = _elite_genome(evo)
    steps_of: dict[str, list[int]] = {}
    for t, payload in log.topics.get("/trace/step", []):
        steps_of.setdefault(payload["segment"], []).append(t)
    life = cfg.life.childhood_steps + N_TASKS * cfg.learning_test.steps

    def segment(names: tuple[str, ...]) -> list[Part]:
        arrays = _traced(cfg, genome, run, names)
        parts = []
        for name in names:
            lived = [
                m["payload"]
                for m in traces.log_messages(cfg, {name: arrays[name]}, learner, run)
                if m["topic"] == "/trace/step"
            ]
            held = steps_of.get(name, [])
            if len(lived) != len(held):
                parts.append(("/trace/step", held[0] if held else 0, [(("segment",), f"{len(lived)} steps of {name}")]))
                continue
            parts += [("/trace/step", t, [((key,), value) for key, value in p.items()]) for t, p in zip(held, lived)]
        return parts

    names = [n for n in traces.SEGMENTS if n in steps_of]
    if mode == "all":
        traced = sum(len(v) for v in steps_of.values())
        return [
            Item(log, "segment", "every traced segment", life + REFERENCE_STEPS * traced, lambda: segment(tuple(names)))
        ], ""
    return [
        Item(log, "segment", f"segment {n}", life + REFERENCE_STEPS * len(steps_of[n]), lambda n=n: segment((n,)))
        for n in names
    ], ""


def _traced(cfg: Config, genome: np.ndarray, run: int, names: tuple[str, ...]) -> dict[str, dict]:
    """The arrays of the traced segments `names` of traces.trace_life's life, only those
    through the reference (the kernel runs the rest: the same numbers, tested)."""
    lcfg = learning_config(cfg, "reinforcers")
    world = World.build(lcfg)
    G = np.asarray(genome, dtype=float).reshape(cfg.life.n_experts, -1)
    C, S = lcfg.life.childhood_steps, lcfg.life.adult_steps
    n, m = cfg.trace.childhood_steps, cfg.trace.adult_steps
    tracers = {name: traces.Tracer(world, G) for name in names}
    child = [span for name, span in (("childhood_start", (0, n)), ("childhood_end", (C - n, C))) if name in names]

    def child_trace(t, *rest):
        tracers["childhood_start" if t < n else "childhood_end"](t, *rest)

    def task_trace(k: int):
        name = f"task_{k + 1}"
        return ([(S - m, S)], tracers[name]) if name in tracers else None

    live(
        "reinforcers",
        genome,
        trace_seed(cfg, run),
        lcfg,
        trace_child=(child, child_trace) if child else None,
        trace_task=task_trace,
    )
    return {name: tr.arrays() for name, tr in tracers.items()}


# ---- what a log cost to make, and the sample


def log_steps(log: Log) -> int:
    """What a log cost to make, in agent steps (the module docstring's measure)."""
    cfg, kind, condition = log.cfg, log.meta["kind"], log.meta["condition"]
    if kind == "evolve":
        return run_steps(cfg, condition)
    if kind == "learn":
        tests = len(log.topics.get("/learning/curve", [])) // N_TASKS
        learner = condition if condition in LEARNERS else "handmade" if condition not in ("ppo",) else "flat"
        return tests * learning_test_steps(cfg, learner)
    if kind == "compose":
        reps = len(log.topics.get("/composition/life", []))
        return reps * composition_steps(cfg, condition) + _followers_cost(cfg)
    if kind == "trace":
        traced = len(log.topics.get("/trace/step", []))
        return cfg.life.childhood_steps + N_TASKS * cfg.learning_test.steps + REFERENCE_STEPS * traced
    if kind == "reevaluate":
        lives = sum(len(p["seeds"]) for _, p in log.topics.get(BEST_CURVE, []))
        return lives * life_steps(cfg, condition)
    if kind == "adult":
        return adult_sweep_steps(cfg, condition)
    return 0


def _order(log: Log, found: list[Item]) -> list[Item]:
    """A log's items in its own seeded order (experiment.seed, its job)."""
    job = f"{log.meta['kind']} {log.meta['condition']} {log.meta['run']}".encode()
    rng = np.random.default_rng(np.random.SeedSequence([log.cfg.experiment.seed, REPLAY, *job]))
    return [found[i] for i in rng.permutation(len(found))]


@dataclass
class Plan:
    items: list[Item]
    skipped: dict[Path, tuple[Log, str]]  # log -> (it, why it replays nothing)
    run_steps: int  # what the logs cost to make
    budget: int  # what the sample may cost (all: run_steps)
    first: int = 0  # the items that cover every log and kind, before those the budget allows

    @property
    def steps(self) -> int:
        return sum(i.steps for i in self.items)


def plan(
    logs: list[Log], mode: str = "sample", share: float = SHARE, older: bool = False, kinds: tuple[str, ...] = ()
) -> Plan:
    """The items to replay (module docstring): every one (`all`), or the seeded sample
    that covers each log and each kind of item of it, within `share` of the run's cost
    (the first item of each kind, the cheapest of its kind, even where those alone cost
    more). `older`: the logs made before the simulation was portable too (items()).
    `kinds`: only the logs of these job kinds (e.g. adult) are replayed, and the share is
    of their cost; the others still lend their genomes (an evolution log's elite)."""
    if mode not in MODES:
        raise ValueError(f"unknown replay {mode!r} (allowed: {', '.join(MODES)})")
    by_path = {log.path: log for log in logs}
    asked = [log for log in logs if not kinds or log.meta["kind"] in kinds]
    total = sum(log_steps(log) for log in asked)
    chosen, rest, skipped = [], [], {}
    for log in sorted(logs, key=lambda x: str(x.path)):
        if kinds and log.meta["kind"] not in kinds:
            skipped[log.path] = (log, f"not asked: only {', '.join(kinds)} logs are replayed (--replay-kind)")
            continue
        found, why = items(log, by_path, mode, older)
        if not found:
            skipped[log.path] = (log, why)
            continue
        if mode == "all":
            chosen += found
            continue
        ordered, first = _order(log, found), {}
        for item in ordered:  # the first of the cheapest of each kind
            if item.kind not in first or item.steps < first[item.kind].steps:
                first[item.kind] = item
        chosen += first.values()
        taken = {id(i) for i in first.values()}
        rest.append([i for i in ordered if id(i) not in taken])
    made = set()
    for item in chosen:  # one followers table per config: the others are made in no time (_followers)
        if item.kind == "followers":
            item.steps = 0 if item.log.cfg in made else item.steps
            made.add(item.log.cfg)
    budget = total if mode == "all" else math.floor(share * total)
    first, spent = len(chosen), sum(i.steps for i in chosen)
    for round_ in _round_robin(rest):
        if spent + round_.steps <= budget:
            chosen.append(round_)
            spent += round_.steps
    return Plan(chosen, skipped, total, budget, first)


def _round_robin(lists: list[list[Item]]):
    """The first item of each list, then the second of each, and so on."""
    for i in range(max((len(x) for x in lists), default=0)):
        for x in lists:
            if i < len(x):
                yield x[i]


def run(todo: Plan, progress: TextIO | None = sys.stderr, threads: int = 1) -> list[Outcome]:
    """Replay every item of a plan, `threads` at a time (workers.in_order: the same
    outcomes for any number), one line of progress each on `progress`, in order."""
    bar = Progress("replay", len(todo.items), progress)
    share = todo.steps / todo.run_steps if todo.run_steps else 0.0
    bar.say(
        f"{len(todo.items)} items, {todo.steps:,} agent steps ({share:.1%} of the {todo.run_steps:,} the logs cost)"
    )
    for path, (_, why) in todo.skipped.items():
        bar.say(f"not replayed: {path}: {why}")
    out = []
    for n, o in enumerate(in_order(_replay_one, todo.items, threads), start=1):
        out.append(o)
        bar.step(n, f"{o.item.log.path} {o.item.what}: {'matched' if not o.problems else 'DIFFERS'}", o.item.steps)
    return out


def _replay_one(item: Item) -> Outcome:
    t0 = time.perf_counter()
    parts, problems = compare(item.log, item.replay())
    return Outcome(item, parts, problems, time.perf_counter() - t0)


# ---- the certificate


def environment() -> dict[str, str]:
    """The machine and the code a replay ran on."""
    return {
        "cpu": _cpu(),
        "machine": platform.machine(),
        "os": platform.platform(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "numba": numba.__version__,
        "llvmlite": llvmlite.__version__,
        "tdcbim": __version__,
        "git_revision": _here_revision(),
    }


@functools.lru_cache(maxsize=1)
def _here_revision() -> str:
    """The git revision of this code (as a log's metadata names it)."""
    return provenance(0)["git_revision"]


def _cpu() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def _by_topic(parts) -> list[dict[str, Any]]:
    """Parts compared, per topic: the messages (their index k), the fields, how many numbers."""
    rows: dict[str, dict[str, Any]] = {}
    for topic, k, _, names, numbers in parts:
        row = rows.setdefault(topic, {"topic": topic, "messages": [], "fields": [], "numbers": 0})
        row["messages"] += [k] if k not in row["messages"] else []
        row["fields"] += [n for n in dict.fromkeys(name.split("[")[0] for name in names) if n not in row["fields"]]
        row["numbers"] += numbers
    return list(rows.values())


def certificate(todo: Plan, outcomes: list[Outcome], mode: str) -> dict[str, Any]:
    """What was replayed and matched, per log and message (a JSON-able mapping)."""
    logs: dict[Path, dict[str, Any]] = {}
    for o in outcomes:
        entry = logs.setdefault(o.item.log.path, _log_entry(o.item.log))
        entry["replayed"].append(
            {
                "what": o.item.what,
                "kind": o.item.kind,
                "steps": o.item.steps,
                "matched": not o.problems,
                "compared": _by_topic(o.parts),
                "problems": o.problems,
            }
        )
    for path, (log, why) in todo.skipped.items():
        logs[path] = _log_entry(log) | {"not_replayed": why}
    summary = []
    for path in sorted(logs, key=str):
        mine = [o for o in outcomes if o.item.log.path == path]
        for row in _by_topic([part for o in mine for part in o.parts]):
            bad = any(o.problems and any(p[0] == row["topic"] for p in o.parts) for o in mine)
            summary.append({"log": str(path), **row, "messages": len(row["messages"]), "matched": not bad})
    matched = all(not o.problems for o in outcomes)
    return {
        "certificate": "tdcbim replay: lives named by the logs, lived again, every number compared bit for bit",
        "mode": mode,
        "share": SHARE if mode == "sample" else 1.0,
        "verdict": "every number matched" if matched else "a number differs",
        "matched": matched,
        "items": len(outcomes),
        "numbers": sum(r["numbers"] for r in summary),
        "steps": {"replayed": todo.steps, "run": todo.run_steps, "budget": todo.budget},
        "environment": environment(),
        "summary": summary,
        "logs": [logs[p] for p in sorted(logs, key=str)],
    }


def _log_entry(log: Log) -> dict[str, Any]:
    made_by = {k: log.meta[k] for k in ("git_revision", "tdcbim", "python", "numpy", "numba") if k in log.meta}
    return {"log": str(log.path), "sha256": log.sha256, "job": log.job, "made_by": made_by, "replayed": []}


def markdown(cert: dict[str, Any]) -> str:
    """A short rendering of a certificate, to attach to a paper."""
    env = cert["environment"]
    steps = cert["steps"]
    share = steps["replayed"] / steps["run"] if steps["run"] else 0.0
    lines = [
        "# Replay certificate",
        "",
        f"Verdict: **{cert['verdict']}**. {cert['items']} items re-lived ({cert['mode']}), "
        f"{cert['numbers']:,} logged numbers compared bit for bit.",
        f"Cost: {steps['replayed']:,} agent steps, {share:.1%} of the {steps['run']:,} the logs cost to make.",
        "",
        f"Replayed on {env['cpu']} ({env['machine']}), {env['os']}.",
        f"Python {env['python']}, NumPy {env['numpy']}, numba {env['numba']}, llvmlite {env['llvmlite']}, "
        f"tdcbim {env['tdcbim']} at revision {env['git_revision']}.",
        "",
        "| log | message | fields | messages | numbers | matched |",
        "|---|---|---|---:|---:|---|",
    ]
    for row in cert["summary"]:
        ok = "yes" if row["matched"] else "**no**"
        fields = ", ".join(row["fields"])
        lines.append(f"| {row['log']} | {row['topic']} | {fields} | {row['messages']} | {row['numbers']:,} | {ok} |")
    skipped = [e for e in cert["logs"] if "not_replayed" in e]
    if skipped:
        lines += ["", "Not replayed:", ""] + [f"- {e['log']}: {e['not_replayed']}" for e in skipped]
    problems = [p for e in cert["logs"] for r in e.get("replayed", []) for p in r["problems"]]
    if problems:
        lines += ["", "Differences:", ""] + [f"- {p}" for p in problems]
    return "\n".join(lines) + "\n"


def markdown_path(path: str | Path) -> Path:
    """Where a certificate's Markdown rendering goes: beside it, `.md` for its suffix."""
    return Path(path).with_suffix(".md")


def write_certificate(path: str | Path, cert: dict[str, Any]) -> tuple[Path, Path]:
    """The certificate as JSON at `path` and as Markdown beside it, both or neither (atomically)."""
    path = Path(path)
    md = markdown_path(path)
    write_all({path: (json.dumps(cert, indent=1) + "\n").encode(), md: markdown(cert).encode()})
    return path, md

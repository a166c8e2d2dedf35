"""Long jobs with progress, checkpoints and one MCAP log each.

    evolve   one GA run of one condition (checkpoint after every generation)
    learn    the learning tests of one learner and run (checkpoint after every test)
    trace    the behaviour traces of the best reinforcers elite (short: no checkpoint;
             run again, it writes the same log)
    compose  the composition read-outs of one run's final elite (checkpoint after every
             life; composition.py)

`evolve` runs one GA run of one condition. After every generation it saves a checkpoint
(`.<log name>.ckpt.json` beside the log, written atomically) holding the messages so far
and the next population; started again with the same arguments after an interruption,
at any moment, it goes on from the last checkpoint and writes exactly the log an
uninterrupted run writes (every random number comes from a seed named by what it is
for, see evolution.py). The log appears under its final name only when complete; the
checkpoint is then removed. A checkpoint made with another config, condition or run, or
whose checksum does not hold (edited or damaged), is ignored (and said so on stderr),
never trusted.

With `threads` N > 1 a job runs N of its lives at once (a generation's, or its learning
tests; workers.py), and writes the same log and checkpoints as on one thread.

Every log's `run` metadata holds its job (kind, condition, run) and the fingerprint of
the config sections its stage reads (data/provenance.py). `learn` and `trace` read an
evolution log only if it passes the audit and is of the job asked for (an evolution log
of that condition and run, made with this config); else LogError naming the file and
the key that differs; so does `compose`. Their logs name that evolution log in their metadata
(`evolution_log`, its file name; `evolution_sha256`), which the audit checks.
"""

from __future__ import annotations

import hashlib
import json
import sys
import time
from functools import partial
from pathlib import Path
from typing import TextIO

import numpy as np
import yaml

from tdcbim.config import Config
from tdcbim.constants import N_TASKS
from tdcbim.data import composition as composition_log
from tdcbim.data.files import sha256_file, write_text
from tdcbim.data.logs import SECOND, LogError, Message, provenance, write_log
from tdcbim.data.provenance import read_log
from tdcbim.experiments import composition as comp
from tdcbim.experiments import evolution as ga
from tdcbim.experiments.expected import expected
from tdcbim.experiments.plan import (
    EVOLVED,
    EVOLVED_LEARNERS,
    LEARNERS,
    TRACED,
    composition_steps,
    learning_test_steps,
    life_steps,
    lives_per_individual,
)
from tdcbim.experiments.workers import in_order


def _fingerprint(cfg: Config, **job) -> str:
    from tdcbim import __version__

    text = json.dumps({"config": cfg.stage_dict(job["kind"]), "job": job, "tdcbim": __version__}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


def checkpoint_path(out: Path) -> Path:
    return out.with_name(f".{out.name}.ckpt.json")


def _duration(seconds: float) -> str:
    seconds = int(round(seconds))
    h, rest = divmod(seconds, 3600)
    m, s = divmod(rest, 60)
    return f"{h}h{m:02d}m" if h else f"{m}m{s:02d}s"


class Progress:
    """One line per step of a long job on stderr: n/N, a summary, speed and ETA."""

    def __init__(self, label: str, total: int, stream: TextIO | None):
        self.label, self.total, self.stream = label, total, stream
        self.t0, self.done_here = time.perf_counter(), 0

    def say(self, text: str) -> None:
        if self.stream is not None:
            print(f"[{self.label}] {text}", file=self.stream, flush=True)

    def step(self, n: int, text: str, steps: int) -> None:
        self.done_here += 1
        elapsed = time.perf_counter() - self.t0
        per = elapsed / self.done_here
        speed = steps * self.done_here / elapsed if elapsed > 0 else float("nan")
        self.say(f"{n}/{self.total}  {text}  {speed / 1e6:.2f} M steps/s  ETA {_duration(per * (self.total - n))}")


def evolve(
    cfg: Config, condition: str, run: int, out: str | Path, progress: TextIO | None = sys.stderr, threads: int = 1
) -> Path:
    """One GA run of `condition`; writes the MCAP log `out` and returns its path. A
    generation's lives, and the re-evaluation's, run on `threads` threads (workers.py)."""
    if condition not in EVOLVED:
        raise ValueError(f"unknown condition {condition!r} (allowed: {', '.join(EVOLVED)})")
    out = Path(out)
    ev = cfg.evolution
    ckpt = checkpoint_path(out)
    fingerprint = _fingerprint(cfg, kind="evolve", condition=condition, run=run)
    bar = Progress(f"{condition} run {run}", ev.generations, progress)

    state = _load_checkpoint(ckpt, fingerprint, bar)
    if state is None:
        state = {
            "fingerprint": fingerprint,
            "generation": 0,
            "messages": [],
            "population": ga.first_generation(cfg, condition, run).tolist(),
            "parent": [-1] * ev.population,
            "fitness": None,
        }
    else:
        bar.say(f"resuming after generation {state['generation']}/{ev.generations} from {ckpt}")

    steps_per_generation = ev.population * lives_per_individual(cfg, condition) * life_steps(cfg, condition)
    while state["generation"] < ev.generations:
        g = state["generation"]
        population = np.array(state["population"], dtype=np.float64)
        seeds = ga.generation_seeds(cfg, condition, run, g)
        evals = ga.evaluate_all(cfg, condition, population, seeds, threads)
        fitness = np.array([e.fitness for e in evals])
        best = int(ga.rank(fitness)[0])
        state["messages"] += [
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
                    "parent": list(state["parent"]),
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
        if g + 1 < ev.generations:
            children, parent = ga.next_generation(cfg, condition, run, g, population, fitness)
            state["population"], state["parent"] = children.tolist(), parent.tolist()
        state["fitness"] = fitness.tolist()
        state["generation"] = g + 1
        _save_checkpoint(ckpt, state)
        bar.step(g + 1, f"best {fitness.max():.3f}  mean {fitness.mean():.3f}", steps_per_generation)

    population = np.array(state["population"], dtype=np.float64)
    elite = int(ga.rank(np.array(state["fitness"]))[0])
    seeds = ga.reevaluation_seeds(cfg, condition, run)
    bar.say(f"re-evaluating the final elite (individual {elite}) on {len(seeds)} fresh seeds")
    lives = ga.evaluate_all(cfg, condition, [population[elite]] * len(seeds), [[s] for s in seeds], threads)
    state["messages"].append(
        {
            "topic": "/evolution/reevaluation",
            "log_time": ev.generations * SECOND,
            "payload": {
                "generation": ev.generations - 1,
                "individual": elite,
                "fitness": [e.fitness for e in lives],
                "performance": [e.performance.tolist() for e in lives],
                "seeds": seeds,
                "genome": population[elite].tolist(),
            },
        }
    )

    _write(out, state["messages"], cfg, kind="evolve", condition=condition, run=str(run))
    ckpt.unlink(missing_ok=True)
    fits = [e.fitness for e in lives]
    bar.say(
        f"done: re-evaluated elite {np.mean(fits):.3f} +/- {np.std(fits):.3f}; "
        f"{_duration(time.perf_counter() - bar.t0)} in this process; wrote {out}"
    )
    return out


def _checksum(state: dict) -> str:
    body = {k: v for k, v in state.items() if k != "checksum"}
    return hashlib.sha256(json.dumps(body, sort_keys=True, allow_nan=False).encode()).hexdigest()


def _save_checkpoint(ckpt: Path, state: dict) -> None:
    state["checksum"] = _checksum(state)
    write_text(ckpt, json.dumps(state, allow_nan=False))


def _load_checkpoint(ckpt: Path, fingerprint: str, bar: Progress) -> dict | None:
    if not ckpt.is_file():
        return None
    try:
        state = json.loads(ckpt.read_text())
        if not isinstance(state, dict):
            raise ValueError("not a JSON object")
    except (OSError, ValueError, RecursionError) as exc:
        bar.say(f"ignoring unreadable checkpoint {ckpt} ({exc}); starting over")
        return None
    if state.get("checksum") != _checksum(state):
        bar.say(f"ignoring checkpoint {ckpt}: its checksum does not hold (edited or damaged); starting over")
        return None
    if state.get("fingerprint") != fingerprint:
        bar.say(f"ignoring checkpoint {ckpt}: it was made with another config or job; starting over")
        return None
    return state


def _write(out: Path, messages: list[dict], cfg: Config, schemas=None, **meta: str) -> None:
    """The log, with the config sections its job reads as the `config.yaml` attachment
    (`schemas`: further channels, as logs.write_log takes them)."""
    msgs = [Message(m["topic"], m["log_time"], m["payload"]) for m in messages]
    run_meta = {"run": provenance(cfg.experiment.seed) | meta | {"fingerprint": cfg.fingerprint(meta["kind"])}}
    config_yaml = yaml.safe_dump(cfg.stage_dict(meta["kind"]), sort_keys=True).encode()
    write_log(out, msgs, run_meta, {"config.yaml": ("application/yaml", config_yaml)}, schemas)


def elite(
    log: str | Path,
    cfg: Config | None = None,
    condition: str | None = None,
    run: int | None = None,
    config_name: str = "the config given",
) -> tuple[np.ndarray, float, dict[str, str]]:
    """The final elite's genome of an evolution log, its mean re-evaluated fitness and the
    log's metadata; the log read by provenance.read_log (of `condition` and `run`, made
    with `cfg`, where given)."""
    meta, messages = read_log(
        log,
        "evolve",
        cfg,
        config_name,
        condition=condition,
        run=run,
        topics=["/evolution/reevaluation"],
        expect=expected,
    )
    for m in messages:
        return np.array(m.payload["genome"], dtype=np.float64), float(np.mean(m.payload["fitness"])), meta
    raise LogError(f"{log}: incomplete evolution log (no /evolution/reevaluation message)")


def best_elite(
    logs: list[str | Path],
    cfg: Config | None = None,
    condition: str | None = None,
    config_name: str = "the config given",
) -> tuple[Path, np.ndarray, float, int]:
    """(log, genome, mean re-evaluated fitness, run) of the final elite that re-evaluated
    best among evolution logs of one condition (the first of equal fitness, in the order
    given), each read by provenance.read_log (of `condition` and made with `cfg`, where
    given); logs of two conditions, or two logs of one run, are refused."""
    logs = [Path(p) for p in logs]
    elites = [elite(p, cfg, condition, config_name=config_name) for p in logs]
    keys = [(meta["condition"], int(meta["run"])) for _, _, meta in elites]
    for i, (c, r) in enumerate(keys):
        if c != keys[0][0]:
            raise LogError(f"{logs[i]}: is a log of {c}, {logs[0]} of {keys[0][0]}")
        if (c, r) in keys[:i]:
            raise LogError(f"{logs[i]}: is {c} run {r}, as is {logs[keys.index((c, r))]}")
    runs = [r for _, r in keys]
    best = int(np.argmax([f for _, f, _ in elites]))
    return logs[best], elites[best][0], elites[best][1], runs[best]


def curve_message(cfg: Config, condition: str, run: int, test: int, index: int, curve, seed: int) -> dict:
    """The /learning/curve message of one sub-task's curve (learning_tests.Curve) of a
    learning test, the `index`-th of its log."""
    lt = cfg.learning_test
    return {
        "topic": "/learning/curve",
        "log_time": (index * N_TASKS + curve.task) * SECOND,
        "payload": {
            "condition": condition,
            "run": run,
            "test": test,
            "task": curve.task + 1,
            "seed": seed,
            "window": lt.window,
            "steps": lt.steps,
            "rewards": curve.rewards.tolist(),
            "trials": curve.trials.tolist(),
            "performance": curve.performance.tolist(),
        },
    }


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
    """Learning tests of one run (learning.py): the elite of `evolution_log`, or the flat
    learner. Checkpointed after every test, resumable like `evolve`; the tests run on
    `threads` threads, each checkpointed in order."""
    from tdcbim.experiments import learning_tests as learning

    if condition not in LEARNERS:
        raise ValueError(f"unknown learner {condition!r} (allowed: {', '.join(LEARNERS)})")
    if (condition in EVOLVED_LEARNERS) != (evolution_log is not None):
        raise ValueError(
            f"{condition}: "
            + ("needs --evolution (the run's evolution log)" if evolution_log is None else "takes no evolution log")
        )
    out = Path(out)
    evolved = elite(evolution_log, cfg, condition, run, config_name)[0] if evolution_log else None
    source = _source(evolution_log) if evolution_log else {}
    genome = learning.learner_genome(cfg, condition, evolved)
    lt = cfg.learning_test
    ckpt = checkpoint_path(out)
    fingerprint = _fingerprint(
        cfg, kind="learn", condition=condition, run=run, genome=None if genome is None else genome.tolist()
    )
    bar = Progress(f"learn {condition} run {run}", lt.repeats, progress)
    state = _load_checkpoint(ckpt, fingerprint, bar) or {"fingerprint": fingerprint, "done": 0, "messages": []}
    if state["done"]:
        bar.say(f"resuming after test {state['done']}/{lt.repeats} from {ckpt}")
    steps = learning_test_steps(cfg, condition)
    todo = range(state["done"], lt.repeats)
    tests = in_order(partial(learning.run_test, cfg, condition, genome, run), todo, threads)
    for test, (result, curves) in zip(todo, tests, strict=True):
        seed = learning.learner_seed(cfg, condition, run, test)
        state["messages"] += [curve_message(cfg, condition, run, test, test, c, seed) for c in curves]
        if result.child is not None:
            ch = result.child
            state["messages"].append(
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
        state["messages"].sort(key=lambda m: m["log_time"])
        state["done"] = test + 1
        _save_checkpoint(ckpt, state)
        last = np.mean([c.performance[-1] for c in curves])
        bar.step(test + 1, f"last-window performance {last:.3f}", steps)
    _write(out, state["messages"], cfg, kind="learn", condition=condition, run=str(run), **source)
    ckpt.unlink(missing_ok=True)
    bar.say(f"done: wrote {out}")
    return out


def _source(log: str | Path) -> dict[str, str]:
    """The evolution log a learn or trace log comes from, for its metadata."""
    return {"evolution_log": Path(log).name, "evolution_sha256": sha256_file(log)}


def trace(
    cfg: Config,
    evolution_logs: list[str | Path],
    out: str | Path,
    progress: TextIO | None = sys.stderr,
    learner: str = "reinforcers",
    config_name: str = "the config given",
) -> Path:
    """Behaviour traces (traces.py) of the best final elite among reinforcers runs, or,
    for learner `handmade`, of the hand-made reinforcers (run 0, no evolution log)."""
    from tdcbim.experiments import traces
    from tdcbim.experiments.handmade import handmade_genome

    if learner not in TRACED:
        raise ValueError(f"unknown learner {learner!r} to trace (allowed: {', '.join(TRACED)})")
    logs = sorted(Path(p) for p in evolution_logs)
    bar = Progress("trace", 1, progress)
    if learner == "handmade":
        if logs:
            raise ValueError("handmade: takes no evolution log")
        genome, run, source = handmade_genome(cfg.life.n_experts), 0, {}
        bar.say("tracing the hand-made reinforcers (run 0)")
    else:
        if not logs:
            raise ValueError("trace needs at least one reinforcers evolution log")
        log, genome, fitness, run = best_elite(logs, cfg, "reinforcers", config_name)
        source = _source(log)
        bar.say(f"tracing the elite of {log} (re-evaluated fitness {fitness:.3f})")
    segments = traces.trace_life(cfg, genome, run)
    messages = traces.log_messages(cfg, segments, learner, run)
    messages.sort(key=lambda m: m["log_time"])
    _write(out, messages, cfg, kind="trace", condition=learner, run=str(run), **source)
    bar.say(f"done: {len(messages)} messages; wrote {out}")
    return Path(out)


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
    table. Checkpointed after every life, resumable like `learn`; lives run on `threads`."""
    if condition not in EVOLVED:
        raise ValueError(f"unknown condition {condition!r} (allowed: {', '.join(EVOLVED)})")
    out = Path(out)
    genome = elite(evolution_log, cfg, condition, run, config_name)[0]
    source = _source(evolution_log)
    reps = len(comp.composition_seeds(cfg, condition, run))
    ckpt = checkpoint_path(out)
    fingerprint = _fingerprint(cfg, kind="compose", condition=condition, run=run, genome=genome.tolist())
    bar = Progress(f"compose {condition} run {run}", reps, progress)
    state = _load_checkpoint(ckpt, fingerprint, bar) or {"fingerprint": fingerprint, "done": 0, "messages": []}
    if state["done"]:
        bar.say(f"resuming after life {state['done']}/{reps} from {ckpt}")
    if not state["messages"]:
        state["messages"].append(
            {"topic": "/composition/followers", "log_time": 0, "payload": comp.followers_table(cfg)}
        )
    steps = composition_steps(cfg, condition)
    todo = range(state["done"], reps)
    lives = in_order(partial(comp.life_payload, cfg, condition, genome, run), todo, threads)
    for rep, payload in zip(todo, lives, strict=True):
        state["messages"].append({"topic": "/composition/life", "log_time": rep * SECOND, "payload": payload})
        state["done"] = rep + 1
        _save_checkpoint(ckpt, state)
        best = max(payload["alone_fitness"])
        bar.step(rep + 1, f"hierarchy {payload['fitness']:.3f}  best expert alone {best:.3f}", steps)
    schemas = composition_log.SCHEMAS
    _write(out, state["messages"], cfg, schemas, kind="compose", condition=condition, run=str(run), **source)
    ckpt.unlink(missing_ok=True)
    bar.say(f"done: wrote {out}")
    return out

"""Long jobs with progress, checkpoints and one MCAP log each.

`evolve` runs one GA run of one condition. After every generation it saves a checkpoint
(`.<log name>.ckpt.json` beside the log, written atomically) holding the messages so far
and the next population; started again with the same arguments after an interruption,
at any moment, it goes on from the last checkpoint and writes exactly the log an
uninterrupted run writes (every random number comes from a seed named by what it is
for, see evolution.py). The log appears under its final name only when complete; the
checkpoint is then removed. A checkpoint made with another config, condition or run is
ignored (and said so on stderr), never trusted.
"""

from __future__ import annotations

import hashlib
import json
import sys
import time
from pathlib import Path
from typing import TextIO

import numpy as np
import yaml

from . import evolution as ga
from .config import Config
from .files import write_text
from .logs import SECOND, Message, provenance, write_log


def _fingerprint(cfg: Config, **job) -> str:
    from . import __version__

    text = json.dumps({"config": cfg.to_dict(), "job": job, "tdcbim": __version__}, sort_keys=True)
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
        self.say(f"{n}/{self.total}  {text}  {speed / 1e6:.2f} M steps/s  "
                 f"ETA {_duration(per * (self.total - n))}")


def evolve(cfg: Config, condition: str, run: int, out: str | Path,
           progress: TextIO | None = sys.stderr) -> Path:
    """One GA run of `condition`; writes the MCAP log `out` and returns its path."""
    if condition not in ga.EVOLVED:
        raise ValueError(f"unknown condition {condition!r} (allowed: {', '.join(ga.EVOLVED)})")
    out = Path(out)
    ev = cfg.evolution
    ckpt = checkpoint_path(out)
    fingerprint = _fingerprint(cfg, kind="evolve", condition=condition, run=run)
    bar = Progress(f"{condition} run {run}", ev.generations, progress)

    state = _load_checkpoint(ckpt, fingerprint, bar)
    if state is None:
        state = {"fingerprint": fingerprint, "generation": 0, "messages": [],
                 "population": ga.first_generation(cfg, condition, run).tolist(),
                 "parent": [-1] * ev.population, "fitness": None}
    else:
        bar.say(f"resuming after generation {state['generation']}/{ev.generations} from {ckpt}")

    steps_per_generation = ev.population * ga.lives_per_individual(cfg, condition) * ga.life_steps(cfg, condition)
    while state["generation"] < ev.generations:
        g = state["generation"]
        population = np.array(state["population"], dtype=np.float64)
        seeds = ga.generation_seeds(cfg, condition, run, g)
        evals = [ga.evaluate(cfg, condition, genome, s) for genome, s in zip(population, seeds)]
        fitness = np.array([e.fitness for e in evals])
        best = int(ga.rank(fitness)[0])
        state["messages"] += [
            {"topic": "/evolution/generation", "log_time": g * SECOND, "payload": {
                "condition": condition, "run": run, "generation": g, "fitness": fitness.tolist(),
                "performance": [e.performance.tolist() for e in evals],
                "seeds": [list(e.seeds) for e in evals], "parent": list(state["parent"])}},
            {"topic": "/evolution/best", "log_time": g * SECOND, "payload": {
                "generation": g, "individual": best, "fitness": float(fitness[best]),
                "genome": population[best].tolist()}},
        ]
        if g + 1 < ev.generations:
            children, parent = ga.next_generation(cfg, condition, run, g, population, fitness)
            state["population"], state["parent"] = children.tolist(), parent.tolist()
        state["fitness"] = fitness.tolist()
        state["generation"] = g + 1
        write_text(ckpt, json.dumps(state))
        bar.step(g + 1, f"best {fitness.max():.3f}  mean {fitness.mean():.3f}", steps_per_generation)

    population = np.array(state["population"], dtype=np.float64)
    elite = int(ga.rank(np.array(state["fitness"]))[0])
    seeds = ga.reevaluation_seeds(cfg, condition, run)
    bar.say(f"re-evaluating the final elite (individual {elite}) on {len(seeds)} fresh seeds")
    lives = [ga.evaluate(cfg, condition, population[elite], [s]) for s in seeds]
    state["messages"].append({"topic": "/evolution/reevaluation", "log_time": ev.generations * SECOND, "payload": {
        "generation": ev.generations - 1, "individual": elite, "fitness": [e.fitness for e in lives],
        "performance": [e.performance.tolist() for e in lives], "seeds": seeds,
        "genome": population[elite].tolist()}})

    messages = [Message(m["topic"], m["log_time"], m["payload"]) for m in state["messages"]]
    meta = {"run": provenance(cfg.experiment.seed) | {"kind": "evolve", "condition": condition, "run": str(run)}}
    config_yaml = yaml.safe_dump(cfg.to_dict(), sort_keys=True).encode()
    write_log(out, messages, meta, {"config.yaml": ("application/yaml", config_yaml)})
    ckpt.unlink(missing_ok=True)
    fits = [e.fitness for e in lives]
    bar.say(f"done: re-evaluated elite {np.mean(fits):.3f} +/- {np.std(fits):.3f}; "
            f"{_duration(time.perf_counter() - bar.t0)} in this process; wrote {out}")
    return out


def _load_checkpoint(ckpt: Path, fingerprint: str, bar: Progress) -> dict | None:
    if not ckpt.is_file():
        return None
    try:
        state = json.loads(ckpt.read_text())
    except (OSError, ValueError) as exc:
        bar.say(f"ignoring unreadable checkpoint {ckpt} ({exc}); starting over")
        return None
    if state.get("fingerprint") != fingerprint:
        bar.say(f"ignoring checkpoint {ckpt}: it was made with another config or job; starting over")
        return None
    return state

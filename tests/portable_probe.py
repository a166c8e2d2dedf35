"""Prints, as JSON, a sha256 of every kind of number the simulation makes, on the tiny
config: the floor's raster, the oracle's reward rates, the elementary functions, normal
draws, a GA generation, a life of each condition (the kernel), and traced steps (the
reference). tests/test_portable.py runs it under every library's CPU dispatch setting and
compares; a mismatch names the piece. Run by hand: python tests/portable_probe.py"""

from __future__ import annotations

import hashlib
import json
import math

import numpy as np

from helpers import TINY
from tdcbim import elementary as el
from tdcbim.config import Config
from tdcbim.experiments import evolution as ga
from tdcbim.model.arena import rasterise
from tdcbim.model.life import CONDITIONS, live, random_genome, run_flat
from tdcbim.model.normal import standard_normal
from tdcbim.model.oracle import reward_rates
from tdcbim.model.world import World


def digest(*arrays) -> str:
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(a, dtype=np.float64).tobytes())
    return h.hexdigest()


def main() -> None:
    cfg = Config.from_dict(TINY)
    rng = np.random.default_rng(2007)
    points = np.concatenate([rng.uniform(-30.0, 30.0, 5000), rng.uniform(-1.0, 1.0, 5000)])
    out = {
        "raster": hashlib.sha256(rasterise(cfg.arena).tobytes()).hexdigest(),
        "oracle": digest(reward_rates(cfg)),
        "elementary": digest(
            *([getattr(el, f)(v) for v in points.tolist()] for f in ("exp", "tanh", "sin", "cos", "sigmoid")),
            [el.log(v) for v in np.abs(points).tolist()],
            [el.atan2(a, b) for a, b in zip(points.tolist(), points[::-1].tolist())],
        ),
        "normal": digest(standard_normal(np.random.default_rng(1), (4001, 2))),
    }
    pop = ga.first_generation(cfg, "reinforcers", 0)
    children, parents = ga.next_generation(cfg, "reinforcers", 0, 0, pop, np.arange(len(pop), dtype=float))
    out["generation"] = digest(pop, children, parents)
    for condition in CONDITIONS:
        if condition == "flat":
            rec = run_flat(World.build(cfg), 2, np.random.default_rng(5), 3000)
            out["life_flat"] = digest(*rec)
            continue
        res = live(condition, random_genome(condition, cfg, np.random.default_rng(3)), 11, cfg)
        out[f"life_{condition}"] = digest([res.fitness], res.performance, *(res.child or ()), *res.adult[0])
    rows = []

    def row(*values):
        rows.append(np.hstack([np.ravel(np.asarray(v, dtype=float)) for v in values]))

    spans = ((100, 700),)
    genome = random_genome("reinforcers", cfg, np.random.default_rng(4))
    res = live("reinforcers", genome, 12, cfg, trace_child=(spans, row), trace_task=lambda k: (spans, row))
    out["trace"] = digest(*rows, [res.fitness])
    # what the platform's own functions give on the same points (not the model's): a
    # setting that takes effect on this CPU changes some of these
    m = np.random.default_rng(6).uniform(-1.0, 1.0, (64, 64))
    control = {
        "libm": digest(*([f(v) for v in points.tolist()] for f in (math.exp, math.tanh, math.sin, math.cos))),
        "numpy": digest(np.exp(points), np.tanh(points), np.sin(points)),
        "blas": digest(m @ m, m @ points[:64]),
    }
    print(json.dumps({"model": out, "control": control}, indent=1, sort_keys=True))


if __name__ == "__main__":
    main()

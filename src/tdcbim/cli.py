"""The `tdcbim` command line: every job of the workflow also runs by hand.

    tdcbim life  --condition C --seed S [--config FILE] [--genome FILE] [--json]
    tdcbim bench [--json] [--steps N] [--reference-steps N]
    tdcbim oracle [--config FILE]
    tdcbim schema
Bad arguments end with one line on stderr naming the argument, and exit status 2.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2, no usage dump
        self.exit(2, f"tdcbim: error: {message}\n")


def _nonneg_int(name):
    def parse(text):
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a non-negative integer, got {text!r}") from None
        if value < 0:
            raise argparse.ArgumentTypeError(f"{name} must be a non-negative integer, got {text!r}")
        return value
    return parse


def _pos_int(name):
    def parse(text):
        value = _nonneg_int(name)(text)
        if value == 0:
            raise argparse.ArgumentTypeError(f"{name} must be a positive integer, got {text!r}")
        return value
    return parse


def _existing_file(name):
    def parse(text):
        if not Path(text).is_file():
            raise argparse.ArgumentTypeError(f"{name}: no such file: {text}")
        return Path(text)
    return parse


def build_parser() -> argparse.ArgumentParser:
    from .life import CONDITIONS

    ap = _Parser(prog="tdcbim", description="TD-CB-IM reproduction: one life, benchmarks, oracle.")
    sub = ap.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("life", help="run one whole life and print its fitness",
                       description="Run one life (childhood, then six adult sub-tasks) and print "
                                   "its fitness and per-sub-task normalised performance.")
    p.add_argument("--condition", required=True, choices=CONDITIONS,
                   help="what the genome holds (flat: the flat-learner baseline, no genome)")
    p.add_argument("--seed", required=True, type=_nonneg_int("--seed"), help="the life's seed")
    p.add_argument("--config", type=_existing_file("--config"), help="YAML config (default: built-in)")
    p.add_argument("--genome", type=_existing_file("--genome"),
                   help=".npy or JSON list of genes (default: random genes U[-1, 1] from the seed)")
    p.add_argument("--json", action="store_true", help="print one JSON line")

    p = sub.add_parser("bench", help="time the numba kernel against the numpy reference")
    p.add_argument("--json", action="store_true", help="print one JSON line")
    p.add_argument("--steps", type=_pos_int("--steps"), default=2_000_000, help="kernel steps per repeat")
    p.add_argument("--reference-steps", type=_pos_int("--reference-steps"), default=5_000,
                   help="reference steps")

    p = sub.add_parser("oracle", help="print the oracle's trial lengths per sub-task")
    p.add_argument("--config", type=_existing_file("--config"), help="YAML config (default: built-in)")

    sub.add_parser("schema", help="print the config's JSON Schema (from the typed config)")
    return ap


def _fail(message: str):
    """One line on stderr and exit status 2, as argparse does for bad arguments."""
    print(f"tdcbim: error: {message}", file=sys.stderr)
    raise SystemExit(2)


def _load_config(path):
    from .config import Config, ConfigError

    try:
        return Config.from_file(path) if path else Config()
    except ConfigError as exc:
        _fail(f"--config: {exc}")


def _load_genome(path: Path | None):
    if path is None:
        return None
    try:
        if path.suffix == ".npy":
            return np.load(path)
        return np.array(json.loads(path.read_text()), dtype=np.float64)
    except (ValueError, OSError) as exc:
        _fail(f"--genome: cannot read {path}: {exc}")


def cmd_life(args) -> int:
    from .life import genome_size, live, random_genome

    cfg = _load_config(args.config)
    genome = _load_genome(args.genome)
    if genome is None and args.condition != "flat":
        ss = np.random.SeedSequence([args.seed, 0x6E0])  # genes: a stream apart from the life's
        genome = random_genome(args.condition, cfg, np.random.default_rng(ss))
    n = genome_size(args.condition, cfg.life.n_experts)
    if genome is not None and genome.shape != (n,):
        _fail(f"--genome: a {args.condition} genome has {n} genes, got shape {genome.shape}")
    t = time.perf_counter()
    result = live(args.condition, genome, args.seed, cfg)
    out = result.to_json() | {"seconds": round(time.perf_counter() - t, 3)}
    if args.json:
        print(json.dumps(out))
    else:
        print(f"{args.condition} seed {args.seed}: fitness {result.fitness:.4f}")
        for task, perf in zip(("1", "2", "3", "4", "5", "6"), result.performance):
            print(f"  sub-task {task}: {perf:.4f}")
    return 0


def cmd_bench(args) -> int:
    from . import bench

    out = bench.run(kernel_steps=args.steps, reference_steps=args.reference_steps)
    if args.json:
        print(json.dumps(out))
    else:
        for key, value in out.items():
            print(f"{key}: {value}")
    return 0


def cmd_oracle(args) -> int:
    from . import oracle
    from .arena import Floor

    cfg = _load_config(args.config)
    for task, rate in zip(Floor(cfg.arena).subtasks(), oracle.reward_rates(cfg)):
        print(f"{task.name:18s} {task.colours:6s} best trial {round(1 / rate):4d} steps")
    return 0


def cmd_schema(args) -> int:
    from .config import schema

    print(json.dumps(schema(), indent=2))
    return 0


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    return {"life": cmd_life, "bench": cmd_bench, "oracle": cmd_oracle, "schema": cmd_schema}[args.command](args)


if __name__ == "__main__":
    sys.exit(main())

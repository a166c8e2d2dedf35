"""What the commands share: the parser, the argument types, and the checks of configs and outputs.

A bad argument raises UsageError; `tdcbim.cli.main` turns it, and every other error, into
one line and an exit status. An argument type's own error is argparse's line,
"argument OPTION: ...", except `name_csv`'s, which names the option alone.
"""

from __future__ import annotations

import argparse
import contextlib
import re
import sys
from pathlib import Path

from tdcbim.config import Config
from tdcbim.data.files import OutputError, check_outputs
from tdcbim.data.logs import LogError
from tdcbim.data.provenance import sidecar
from tdcbim.model.oracle import reward_rates


class UsageError(Exception):
    """A bad argument, or an output that may not be written: one line, exit status 2.
    Not a ValueError, so that argparse lets it through from an argument type unchanged."""


class Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, no usage dump
        raise UsageError(message)


# ---- argument types


def nonneg_int(name):
    def parse(text):
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a non-negative integer, got {text!r}") from None
        if value < 0:
            raise argparse.ArgumentTypeError(f"{name} must be a non-negative integer, got {text!r}")
        return value

    return parse


def run_index(name):
    """A run's index, written as the workflow names it: 0 or a number without leading zeros
    (not 00, +1, 1_0 or ' 1', each another name of a run)."""

    def parse(text):
        if not re.fullmatch(r"0|[1-9][0-9]*", text):
            raise argparse.ArgumentTypeError(
                f"{name} must be a run index (0, 1, 2, ...; no sign or leading zero), got {text!r}"
            )
        return int(text)

    return parse


def pos_int(name, most: int | None = None):
    def parse(text):
        value = nonneg_int(name)(text)
        if value == 0:
            raise argparse.ArgumentTypeError(f"{name} must be a positive integer, got {text!r}")
        if most is not None and value > most:
            raise argparse.ArgumentTypeError(f"{name} must be at most {most:,}, got {text!r}")
        return value

    return parse


def out_path(text: str) -> Path:
    """An output path: not empty (Path('') would be the current folder)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("an empty path; expected a file name")
    return Path(text)


def existing_file(name):
    def parse(text):
        if not Path(text).is_file():
            raise argparse.ArgumentTypeError(f"{name}: no such file: {text}")
        return Path(text)

    return parse


def name_csv(option: str, names: tuple[str, ...] = (), exists: bool = False):
    """`NAME=CSV` -> (NAME, Path(CSV)): NAME one of `names` where given, CSV a file where `exists`."""

    def parse(text):
        name, eq, csv = text.partition("=")
        if not eq or not name or not csv:
            raise UsageError(f"{option}: expected NAME=CSV, got {text!r}")
        if names and name not in names:
            raise UsageError(f"{option}: unknown table {name!r} (known: {', '.join(names)})")
        if exists and not Path(csv).is_file():
            raise UsageError(f"{option}: no such file: {csv}")
        return name, Path(csv)

    return parse


# ---- arguments of several commands


def add_config(p, help="YAML config (default: built-in)") -> None:
    p.add_argument("--config", type=existing_file("--config"), metavar="FILE", help=help)


def add_log_out(p) -> None:
    """--out and --quiet: what every long job takes."""
    p.add_argument("--out", required=True, type=out_path, metavar="PATH.mcap", help="the MCAP log to write")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")


def add_job(p, conditions, what: str) -> None:
    """--config, --condition, --run, --out, --quiet, --threads: what `evolve` and `learn` take."""
    add_config(p)
    p.add_argument("--condition", required=True, choices=conditions, help=what)
    p.add_argument("--run", required=True, type=run_index("--run"), metavar="R", help="index of the run")
    add_log_out(p)
    add_threads(p)


def add_threads(p) -> None:
    """--threads: how many of a job's independent lives run at once (experiments/workers.py)."""
    p.add_argument(
        "--threads",
        type=pos_int("--threads", 1024),
        default=1,
        metavar="N",
        help="N lives at once, one thread each (default 1); the same log for any N",
    )


def progress(args):
    """Where a long job reports its progress: stderr, or nowhere with --quiet."""
    return None if args.quiet else sys.stderr


# ---- checks


def outputs(outputs: list[tuple[str, Path]], inputs: list[Path | None]) -> None:
    """Refuse what data.files.check_outputs refuses (links to an input included); a
    table's provenance record counts as an input too."""
    records = [sidecar(p) for p in inputs if p is not None]
    try:
        check_outputs(outputs, [*inputs, *records])
    except OutputError as exc:
        raise UsageError(str(exc)) from None


@contextlib.contextmanager
def writing(option: str):
    """An output written inside: its OutputError names `option` (a UsageError)."""
    try:
        yield
    except OutputError as exc:
        raise UsageError(f"{option}: {exc}") from None


def config_name(path) -> str:
    return str(path) if path else "the built-in config"


def load_config(path) -> Config:
    """The config of --config, or the built-in one; a bad one raises ConfigError."""
    return Config.from_file(path) if path else Config()


def experiment_config(path, stage: str) -> Config:
    """The config of --config, checked for what `stage` of the experiment reads."""
    return load_config(path).check_experiment(stage)


def model_config(path, stage: str | None = None) -> Config:
    """The config of a command that runs the model: a --config whose arena leaves a
    sub-task unsolvable is refused first (Unsolvable, a ConfigError)."""
    cfg = load_config(path)
    if path is not None:
        reward_rates(cfg)
    return cfg.check_experiment(stage) if stage else cfg


def run_job(job, *args, **kwargs):
    """Run a simulation job: its ValueError is a bad request (UsageError), its LogError bad data."""
    try:
        return job(*args, **kwargs)
    except LogError:
        raise
    except ValueError as exc:
        raise UsageError(str(exc)) from None

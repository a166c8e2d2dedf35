"""The `tdcbim` command line: every job of the workflow also runs by hand.

    tdcbim --version
    tdcbim life  --condition C --seed S [--config FILE] [--genome FILE] [--json]
    tdcbim bench [--json] [--steps N] [--reference-steps N] [--lives N] [--threads N] [--parallel-lives N]
                 [--profile | --experts N...] [--out FILE]
    tdcbim evolve --config FILE --condition C --run R --out PATH.mcap [--threads N]
    tdcbim learn --config FILE --condition L --run R [--evolution LOG] --out PATH.mcap [--threads N]
    tdcbim baseline --config FILE --run R --out PATH.mcap   (PPO, the `baselines` extra: baselines.py)
    tdcbim study --config FILE --arm A [--evolution LOG...] --out PATH.mcap [--threads N]   (experiments/studies.py)
    tdcbim trace --config FILE --out PATH.mcap EVOLUTION_LOG...    (or --learner handmade, no logs)
    tdcbim composition --config FILE --condition C --run R --evolution LOG --out PATH.mcap [--threads N]
    tdcbim best-curve --config FILE --condition C --run R --evolution LOG --out PATH.mcap [--threads N]
    tdcbim adult-sweep --config FILE --condition C --run R --evolution LOG --out PATH.mcap [--threads N]
    tdcbim genome EVOLUTION_LOG... [--run-best] [--generation G] [--out GENES.json]
    tdcbim aggregate LOG.mcap... --out NAME=CSV [--out NAME=CSV ...] [--config FILE]
    tdcbim audit LOG.mcap... [--table NAME=CSV ...] [--logs LOG.mcap... [--table NAME=CSV ...]]... [--json]
                 [--out FILE] [--config FILE] [--replay [sample|all]] [--threads N] [--certificate FILE]
    tdcbim figure {fig3a,fig3b,fig4} --evolution|--learning|--traces CSV --out STEM [--config FILE]
                  [--condition reinforcers|handmade]   (fig4: whose trace)
    tdcbim summarize --config FILE [--evolution CSV --elites CSV] [--learning CSV] [--childhood CSV]
                     [--traces CSV] [--composition CSV --followers CSV] [--best_curve CSV]
                     --md FILE --csv FILE [--metrics CSV]
    tdcbim study-summary --arms CSV --learning CSV --childhood CSV --study S... --md FILE --csv FILE --metrics CSV
    tdcbim study-figure STUDY --arms CSV --learning CSV --childhood CSV --out STEM
    tdcbim adult-summary --adult_sweep CSV --config FILE --md FILE --csv FILE --figure STEM
    tdcbim sweep-summary --point NAME=CSV [--point NAME=CSV ...] --table OUT.csv --figure STEM
                         [--baseline NAME]   (each CSV: a point's summarize --metrics)
    tdcbim config [--config FILE] [--json TEXT] [--stage S] --out FILE
    tdcbim oracle [--config FILE]
    tdcbim schema [--yaml | --markdown]

study, study-summary and study-figure also answer to their old names: beyond,
beyond-summary and beyond-figure (argparse aliases).

One module per layer of commands: experiments.py (life to genome), data.py (aggregate,
audit), analysis.py (figure to sweep-summary), config.py (config, oracle, schema); each
command's arguments beside its function. arguments.py holds what they share.

`main` is the one place an error becomes a line on stderr and an exit status:

    status  what                                                  the line
    0       done
    1       bad data: a log or table damaged, of another config   tdcbim: error: FILE: ...
            or job, or not what was asked for (LogError)
    2       a bad argument, config or output (UsageError,         tdcbim: error: --OPTION: ...
            ConfigError, OutputError, a file not found)
    3       out of memory: while starting (numpy, numba's         tdcbim: out of memory while starting (...)
            llvmlite or the CLI itself cannot load), or running   tdcbim: error: out of memory
    130     Ctrl-C                                                tdcbim: interrupted
An output that is one of the inputs, that two outputs share, or that exists and is not
a regular file (a device, a FIFO, a folder) is refused before anything is run.
`audit` also exits 1 when it finds anything BAD. Importing this package imports none of
the layers below it (numpy, numba, yaml): `main` loads them, so that a machine with too
little memory to load them (`ulimit -v`) gets its one line too, not a traceback.
"""

from __future__ import annotations

import contextlib
import errno
import gc
import importlib
import re
import sys
from typing import TYPE_CHECKING

from tdcbim import __version__

if TYPE_CHECKING:
    from tdcbim.cli.arguments import Parser

OUT_OF_MEMORY = 3  # the exit status when the machine runs out of memory

# The module of each command, in the order `tdcbim --help` lists them. A command imports
# only its own module, and that module its layer: the model's kernel (loaded with a numba
# cache, numba_cache.py) for experiments and data, pandas for data and analysis, neither
# for config. An old name (an alias) is listed beside its command.
MODULES = {
    "experiments": (
        "life",
        "bench",
        "evolve",
        "learn",
        "study",
        "beyond",
        "trace",
        "genome",
        "composition",
        "best-curve",
        "adult-sweep",
        "baseline",
    ),
    "data": ("aggregate", "audit"),
    "analysis": (
        "figure",
        "summarize",
        "study-summary",
        "study-figure",
        "beyond-summary",
        "beyond-figure",
        "adult-summary",
        "sweep-summary",
    ),
    "config": ("config", "oracle", "schema"),
}


def modules_for(argv: list[str]) -> tuple[str, ...]:
    """The command modules that `argv` needs: its command's; every one for no command
    (--help, --version) or an unknown one."""
    command = next((a for a in argv if not a.startswith("-")), None)
    named = tuple(name for name, commands in MODULES.items() if command in commands)
    return named or tuple(MODULES)


def build_parser(modules: tuple[str, ...] = tuple(MODULES)) -> Parser:
    """A new parser of the commands of `modules` (default: every command); nothing is kept
    between two calls of `main`."""
    from tdcbim.cli.arguments import Parser  # the layers load inside main's try (module docstring)

    ap = Parser(
        prog="tdcbim",
        description="TD-CB-IM (Schembri, Mirolli & Baldassarre 2007): every job of the workflow, by hand.",
        epilog="Exit status: 0 done, 1 bad data (a log or table), 2 a bad argument, config or output, "
        "3 out of memory, 130 Ctrl-C.",
    )
    ap.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = ap.add_subparsers(dest="command", title="commands", metavar="command", required=True, parser_class=Parser)
    for name in modules:
        importlib.import_module(f"tdcbim.cli.{name}").add_parsers(sub)
    return ap


# The garbage collector's thresholds while a command runs. Decoding a log makes millions
# of small dicts and lists, none in a cycle; under CPython's (700, 10, 10) collecting them
# again and again took a fifth of `tdcbim audit`'s CPU time (docs/performance.md).
FEW_COLLECTIONS = (50_000, 20, 100)


@contextlib.contextmanager
def few_collections():
    """FEW_COLLECTIONS while the block runs, then the thresholds as they were."""
    before = gc.get_threshold()
    gc.set_threshold(*FEW_COLLECTIONS)
    try:
        yield
    finally:
        gc.set_threshold(*before)


def main(argv: list[str] | None = None) -> int:
    """Run one command (`argv`, default sys.argv[1:]) and return its exit status."""
    argv = sys.argv[1:] if argv is None else argv
    try:  # start: the parser and the layers its commands import (numpy, numba and its llvmlite)
        parser = build_parser(modules_for(argv))
    except KeyboardInterrupt:
        return _interrupted()
    except Exception as exc:
        why = out_of_memory(exc)
        if why is None:
            raise
        print(f"tdcbim: out of memory while starting ({why})", file=sys.stderr)
        return OUT_OF_MEMORY
    return _run(parser, argv)


def _run(parser, argv: list[str]) -> int:
    # the errors' layers, not at this package's import (module docstring); build_parser has loaded them
    from tdcbim.cli.arguments import UsageError
    from tdcbim.config import ConfigError
    from tdcbim.data.files import OutputError
    from tdcbim.data.logs import LogError

    try:
        args = parser.parse_args(argv)
        with few_collections():
            return args.func(args)
    except SystemExit as exc:  # --help: argparse prints it and exits 0
        return exc.code
    except LogError as exc:
        return _error(exc, 1)
    except ConfigError as exc:
        return _error(f"--config: {exc}", 2)
    except (UsageError, OutputError, FileNotFoundError) as exc:
        return _error(exc, 2)
    except KeyboardInterrupt:
        return _interrupted()
    except Exception as exc:
        if out_of_memory(exc) is None:
            raise
        return _error("out of memory", OUT_OF_MEMORY)


# what a shared library that cannot be mapped says (dlopen under `ulimit -v`: llvmlite's
# libllvmlite.so, numpy's OpenBLAS), and ENOMEM's words
_NO_MEMORY = re.compile(r"failed to map segment from shared object|cannot allocate memory|out of memory", re.I)


def out_of_memory(exc: BaseException) -> str | None:
    """Why `exc`, or an exception it was raised from or while handling, is the machine
    running out of memory, in a few words; None if none of them is. A MemoryError; an
    OSError of ENOMEM; or a library that could not be loaded for want of memory (an
    ImportError or OSError saying so: llvmlite raises its own OSError, numpy its own
    ImportError, each from dlopen's)."""
    seen: set[int] = set()
    while exc is not None and id(exc) not in seen:
        seen.add(id(exc))
        text = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
        if isinstance(exc, MemoryError):
            return f"MemoryError{_address_space()}"
        if isinstance(exc, OSError) and exc.errno == errno.ENOMEM:
            return f"{exc.strerror}{_address_space()}"
        if isinstance(exc, (OSError, ImportError)) and _NO_MEMORY.search(text):
            where, sep, what = text.rpartition(": ")
            return f"{where.rsplit('/', 1)[-1]}{sep}{what}{_address_space()}"
        exc = exc.__cause__ or exc.__context__
    return None


def _address_space() -> str:
    """'; ulimit -v N' where the address space is limited, else ''."""
    try:
        import resource  # Unix only: its ImportError is caught

        soft, _ = resource.getrlimit(resource.RLIMIT_AS)
    except (ImportError, OSError, ValueError):
        return ""
    return "" if soft == resource.RLIM_INFINITY else f"; ulimit -v {soft // 1024}"


def _interrupted() -> int:
    print("tdcbim: interrupted", file=sys.stderr)
    return 130


def _error(message, status: int) -> int:
    print(f"tdcbim: error: {' '.join(str(message).split())}", file=sys.stderr)
    return status

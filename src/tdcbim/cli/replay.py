"""`tdcbim audit`'s checks that need the model (data.py calls them): the numbers a log's
other numbers give through the model (experiments/derived.py, on every log that passes),
and with --replay the lives the logs name, lived again (experiments/replay.py), and the
replay's certificate (--certificate FILE, and its Markdown rendering FILE.md)."""

from __future__ import annotations

import sys
from pathlib import Path

from tdcbim.cli.arguments import UsageError, out_path, outputs, pos_int, writing
from tdcbim.config import Config
from tdcbim.data.logs import Message
from tdcbim.data.provenance import KINDS, log_config
from tdcbim.experiments import derived, replay


def add_options(p) -> None:
    """--replay [sample|all], --threads N and --certificate FILE, on the audit's parser."""
    p.add_argument(
        "--replay",
        nargs="?",
        const="sample",
        choices=replay.MODES,
        help="live again lives that the logs name and compare every logged number bit for bit: a seeded "
        f"sample (the default) that covers every log and costs at most {replay.SHARE:.0%}% of what the logs "
        "cost to make, or all of them",
    )
    p.add_argument(
        "--replay-kind",
        action="append",
        choices=tuple(KINDS),
        metavar="KIND",
        help="with --replay: replay only the logs of this job kind (repeatable; the sample is a share of their "
        "cost); the others are audited as ever and lend their genomes (e.g. adult: an adult sweep's logs "
        f"beside their evolution logs). KIND: {', '.join(KINDS)}",
    )
    p.add_argument(
        "--threads",
        type=pos_int("--threads", 1024),
        default=1,
        metavar="N",
        help="with --replay: N lives at once, one thread each (default 1); the same numbers for any N",
    )
    p.add_argument(
        "--certificate",
        type=out_path,
        metavar="FILE",
        help="with --replay: write what was replayed and matched, and on what machine and code, as JSON to "
        "FILE and as Markdown beside it (FILE with .md), atomically",
    )


def check_options(args, inputs: list[Path | None]) -> None:
    """Refuse --certificate without --replay, and a certificate that is refused as an output."""
    if args.replay_kind and args.replay is None:
        raise UsageError("--replay-kind: needs --replay (it says which logs to replay)")
    if args.certificate is None:
        return
    if args.replay is None:
        raise UsageError("--certificate: needs --replay (there is nothing to certify without it)")
    md = replay.markdown_path(args.certificate)
    named = [("--certificate", args.certificate), ("--certificate", md)]
    if args.out is not None:
        named.append(("--out", args.out))
    outputs(named, inputs)


def derived_problems(path: Path, read: tuple[dict[str, str], list[Message]]) -> list[str]:
    """experiments/derived.py's problems of a log that passed the audit ((run metadata, messages))."""
    meta, messages = read
    return derived.check_log(Config.from_dict(log_config(path)), meta, messages)


def run_replay(args, passed: dict[Path, tuple[dict[str, str], list[Message]]]) -> dict[Path, list[str]]:
    """Replay what --replay asks of the logs that passed ((run metadata, messages) each)
    on --threads threads, progress on stderr; write the certificate if asked. Returns,
    per log, the problems of its numbers re-lived (none: every one matched, or none of
    its lives was replayed, which stderr and the certificate say)."""
    logs = [replay.Log(path, meta, messages) for path, (meta, messages) in passed.items()]
    todo = replay.plan(logs, args.replay, kinds=tuple(args.replay_kind or ()))
    outcomes = replay.run(todo, sys.stderr, args.threads)
    if args.certificate is not None:
        with writing("--certificate"):
            replay.write_certificate(args.certificate, replay.certificate(todo, outcomes, args.replay))
    problems: dict[Path, list[str]] = {path: [] for path in passed}
    for o in outcomes:
        problems[o.item.log.path] += [f"replay: {p}" for p in o.problems]
    return problems

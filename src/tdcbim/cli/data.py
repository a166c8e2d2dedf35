"""The commands on saved data: aggregate (logs into tables) and audit (logs and tables checked).

aggregate   logs -> tables, each with its provenance record   (data/tables.py, data/provenance.py)
audit       each log whole and valid, each table rebuilt        (data/audit.py; the model's checks and
            --replay: replay.py)
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from tdcbim.numba_cache import load_kernel

load_kernel()  # first: this module imports the model, whose kernel needs a numba cache

from tdcbim.cli import replay as replay_cli  # noqa: E402
from tdcbim.cli.arguments import (  # noqa: E402
    UsageError,
    add_config,
    config_name,
    existing_file,
    load_config,
    name_csv,
    out_path,
    outputs,
    writing,
)
from tdcbim.data.audit import table_ok  # noqa: E402
from tdcbim.data.catalog import CATALOG  # noqa: E402
from tdcbim.data.files import sha256_file, write_text  # noqa: E402
from tdcbim.data.provenance import audit_provenance, audited, evolution_index, sidecar  # noqa: E402
from tdcbim.data.tables import audit_table, build, write_tables  # noqa: E402
from tdcbim.experiments.expected import expected  # noqa: E402
from tdcbim.model.bounds import to_upper  # noqa: E402

NAMES = tuple(CATALOG)  # every table that logs are built into


def add_parsers(sub) -> None:
    """The commands of this module, in the order `tdcbim --help` lists them."""
    _aggregate_parser(sub)
    _audit_parser(sub)


# ---- aggregate


def _aggregate_parser(sub) -> None:
    p = sub.add_parser(
        "aggregate",
        help="build tables from logs",
        description="Read logs (only them) into tables, all of them or none. Beside each table goes its "
        "provenance record, CSV.provenance.json: the logs' sha256, condition, run and config fingerprint. A log "
        "that the audit calls BAD, that has no provenance fingerprint, that is of another kind of job, or (with "
        "--config) made with another config is refused by name, as are logs of two configs in one table.",
        epilog=f"NAME: one of {', '.join(NAMES)}.",
    )
    p.add_argument("logs", nargs="+", type=existing_file("LOG"), help="MCAP logs")
    p.add_argument(
        "--out",
        action="append",
        required=True,
        type=name_csv("--out", NAMES),
        metavar="NAME=CSV",
        help="a table to build and where to write it (repeatable)",
    )
    add_config(p, help="refuse any log not made with this config (the sections its stage reads)")
    p.set_defaults(func=cmd_aggregate)


def cmd_aggregate(args) -> int:
    outs = {}
    for name, csv in args.out:
        if name in outs:
            raise UsageError(f"--out: the {name} table is asked for twice")
        outs[name] = csv
    files = [(f"--out {n}", p) for n, p in outs.items()] + [(f"--out {n}", sidecar(p)) for n, p in outs.items()]
    outputs(files, [*args.logs, args.config])
    cfg = load_config(args.config) if args.config else None
    made = build(list(outs), args.logs, cfg, config_name(args.config), expected, to_upper)  # all built, then written
    write_tables({name: (built, outs[name]) for name, built in made.items()})
    for name, built in made.items():
        print(f"{len(args.logs)} logs -> {name}: {len(built.table)} rows -> {outs[name]}", file=sys.stderr)
    return 0


# ---- audit


class _AuditGroup(argparse.Action):
    """`audit`: --logs starts a further group of (logs, tables); --table adds to the latest."""

    def __call__(self, parser, namespace, values, option_string=None):
        groups = getattr(namespace, self.dest) or [([], [])]  # the first: the positional logs
        if option_string == "--logs":
            groups.append((list(values), []))
        else:
            groups[-1][1].append(values)
        setattr(namespace, self.dest, groups)


def _audit_parser(sub) -> None:
    p = sub.add_parser(
        "audit",
        help="check logs (CRCs, index, statistics, schemas) and saved tables",
        description="Check each log: whole (CRCs), indexed, statistics equal to what it holds, log times in "
        "order, every message valid against its schema and the project's own, its numbers in agreement with "
        "each other (a fitness and its performance, a generation's best, its genomes rebuilt from the seeds, a "
        "curve and its rewards). Each log must carry its provenance fingerprint, and "
        "with --config be made with that config. A learning-test or trace log that names the evolution log it "
        "comes from (its sha256) must come from the evolution log of its condition and run among the logs "
        "audited (any group), where there is one. Each --table NAME=CSV is rebuilt from the logs of its group "
        "and compared byte for byte; its provenance record must name those logs. A group is the positional "
        "logs, or those of the --logs before the --table. Each OK line names the file's sha256 (a table's, "
        "also its record's). With --replay, lives that the logs name are lived again and every number "
        "compared bit for bit. Exit status 1 if anything is BAD.",
        epilog=f"NAME: one of {', '.join(NAMES)}.",
    )
    p.add_argument("logs", nargs="+", type=existing_file("LOG"), help="MCAP logs")
    p.add_argument(
        "--table",
        action=_AuditGroup,
        dest="groups",
        type=name_csv("--table", NAMES, exists=True),
        metavar="NAME=CSV",
        help="a saved table to rebuild from the logs of its group and compare (repeatable)",
    )
    p.add_argument(
        "--logs",
        nargs="+",
        action=_AuditGroup,
        dest="groups",
        type=existing_file("LOG"),
        metavar="LOG",
        help="a further group of MCAP logs (repeatable)",
    )
    p.add_argument("--json", action="store_true", help="one JSON line per log and table")
    p.add_argument(
        "--out", type=out_path, metavar="FILE", help="write the report to this file (atomically), not to stdout"
    )
    add_config(p, help="every log must be made with this config (its stage's sections)")
    replay_cli.add_options(p)
    p.set_defaults(func=cmd_audit)


def cmd_audit(args) -> int:
    groups = [(logs or args.logs, tables) for logs, tables in args.groups or [([], [])]]  # positional, each --logs
    inputs = [p for logs, tables in groups for p in [*logs, *(csv for _, csv in tables)]]
    if args.out is not None:
        outputs([("--out", args.out)], [*inputs, args.config])
    replay_cli.check_options(args, [*inputs, args.config])
    cfg = load_config(args.config) if args.config else None
    evolution = evolution_index([p for logs, _ in groups for p in logs])  # of every group
    report = []  # (ok, line)
    passed = {}  # path -> (its line's index, findings, (run metadata, messages)): the logs that pass, for --replay
    for logs, tables in groups:
        known = {}  # the group's logs that pass, as read: its tables are built from them, not decoded again
        for path in logs:
            found = audited(path)  # an evolution log audited once already, by evolution_index
            if not found:
                found += audit_provenance(path, cfg, config_name(args.config), evolution, expected, known)
            if not found:  # the numbers the model gives from its other numbers (experiments/derived.py)
                found += replay_cli.derived_problems(path, known[path])
            report.append(_log_line(path, found, args.json))
            if not found:
                passed.setdefault(path, (len(report) - 1, found, known[path]))
            if args.out is None and args.replay is None:
                print(report[-1][1])
        for name, csv in tables:
            found = audit_table(name, csv, logs, cfg, config_name(args.config), expected, to_upper, known)
            report.append(_table_line(name, csv, found, args.json))
            if args.out is None and args.replay is None:
                print(report[-1][1])
    if args.replay is not None:  # after every log is read: a learn log's genome is its evolution log's
        differ = replay_cli.run_replay(args, {path: read for path, (_, _, read) in passed.items()})
        for path, (line, found, _) in passed.items():
            if differ[path]:  # a number re-lived is not the log's: BAD (what matched, the certificate says)
                found += differ[path]
                report[line] = _log_line(path, found, args.json)
        if args.out is None:
            print("".join(f"{line}\n" for _, line in report), end="")
    if args.out is not None:  # the report to the file, whole or not at all; what is BAD also on stderr
        with writing("--out"):
            write_text(args.out, "".join(f"{line}\n" for _, line in report))
        for ok, line in report:
            if not ok:
                print(line, file=sys.stderr)
    return 0 if all(ok for ok, _ in report) else 1


def _log_line(path: Path, found, as_json: bool) -> tuple[bool, str]:
    """(ok, the report's line) of one log."""
    digest = sha256_file(path) if not found else None
    if as_json:
        fields = {"log": str(path), "ok": not found, "problems": list(found), "messages": found.messages}
        return not found, json.dumps(fields | {"channels": found.channels, "sha256": digest})
    if found:
        return False, f"BAD {path}: {'; '.join(found)}"
    return True, f"OK  {path}  ({found.messages} messages on {found.channels} channels, sha256 {digest})"


def _table_line(name: str, csv: Path, found: list, as_json: bool) -> tuple[bool, str]:
    """(ok, the report's line) of one table."""
    digest, record = (sha256_file(csv), sha256_file(sidecar(csv))) if not found else (None, None)
    if as_json:
        fields = {"table": name, "csv": str(csv), "ok": not found, "problems": found, "sha256": digest}
        return not found, json.dumps(fields | {"record_sha256": record})
    if found:
        return False, f"BAD table {name}: {'; '.join(found)}"
    return True, table_ok(name, csv, sidecar(csv))

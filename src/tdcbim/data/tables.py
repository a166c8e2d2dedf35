"""The tables, (re)built from MCAP logs only: what `tdcbim aggregate` writes and what
`tdcbim audit` compares with the saved CSVs (jobs -> logs -> tables -> figures).

Each table of the catalog (catalog.py) is made one way: its logs are read by
provenance.read_logs, its builder gives the rows (rows.py, studies.py), sorted by its key.
A log the audit calls BAD, one without a fingerprint, of another kind of job, or (given a
config) made with another config is refused with its file name and the reason
(LogError), as is a log that lacks what a complete log of its kind holds, logs of
different configs in one table, and two logs that give one row: no table is made from
part of the data or from mixed data. CSVs are written atomically with exact float values
(repr), so re-aggregating the same logs gives byte-identical tables; each with its
provenance record beside it (provenance.table_record), all of one command's files or none.

A table with performance columns also gets them against the upper bound of any policy
(catalog `upper`): `upper` is model.bounds.to_upper, passed in by the command line (the
data layer runs no model), applied to the config the logs hold. Such a table is refused
without it, so that no table lacks the columns docs/tables.md lists.

`audit_table` rebuilds a saved table from its logs: the CSV must be the rebuilt one,
byte for byte, and its provenance record must name those logs (sha256, condition, run),
their fingerprint and their config. `expect` (experiments.expected.expected) is passed
on to provenance.read_log: the numbers each log holds are checked against its config.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import NamedTuple

import pandas as pd

from tdcbim.config import Config
from tdcbim.data.catalog import CATALOG
from tdcbim.data.files import write_all
from tdcbim.data.logs import LogError
from tdcbim.data.provenance import log_config, read_logs, sidecar, table_record

_LOG = "_log"  # the log a row comes from, while a table is built


def frame(name: str, logs, upper=None) -> pd.DataFrame:
    """Table `name` from its logs read (provenance.read_logs), sorted by its key; `upper`
    (Config -> per sub-task factors, model.bounds.to_upper) for a table with performance."""
    table = CATALOG[name]
    columns, rows = table.builder(logs)
    df = pd.DataFrame(rows, columns=[*columns, _LOG])
    df = _unique(df.sort_values(table.key, kind="stable", ignore_index=True), table.key)
    if table.upper is None:
        return df
    if upper is None:
        raise ValueError(f"the {name} table needs `upper` (model.bounds.to_upper) for its columns against the bound")
    return table.upper(df, upper(Config.from_dict(log_config(logs[0][0])) if logs else Config()))


def _unique(df: pd.DataFrame, key: list[str]) -> pd.DataFrame:
    """The table without its _log column, once no two rows share `key`; else LogError
    naming the logs."""
    dup = df.duplicated(key, keep=False)
    if dup.any():
        rows = df[dup]
        first = rows.iloc[0]
        same = rows[(rows[key] == first[key]).all(axis=1)]
        logs = sorted({str(p) for p in same[_LOG]})
        where = f"{logs[0]} and {logs[1]}" if len(logs) > 1 else f"{logs[0]} (twice)"
        ident = ", ".join(f"{k} {first[k]}" for k in key)
        raise LogError(f"{where}: hold the same rows ({ident}); each row must come from one log")
    return df.drop(columns=_LOG)


class Built(NamedTuple):
    """A table as `build` makes it: the frame, its provenance record and its CSV text."""

    table: pd.DataFrame
    record: str
    csv: str


def build(
    names, paths, cfg: Config | None = None, config_name: str = "", expect=None, upper=None, known=None
) -> dict[str, Built]:
    """name -> Built for each of `names`, from `paths`; the logs are read once per kind of
    log. `upper`: as frame takes it; `known`: as provenance.read_logs takes it."""
    reads: dict[str, list] = {}
    out = {}
    for name in names:
        kind = CATALOG[name].kind
        if kind not in reads:
            reads[kind] = read_logs(paths, kind, cfg, config_name, expect, known)
        df = frame(name, reads[kind], upper)
        csv = to_csv(df)
        out[name] = Built(df, table_record(name, csv, [(p, m) for p, m, _ in reads[kind]]), csv)
    return out


def build_table(
    name: str, paths, cfg: Config | None = None, config_name: str = "", expect=None, upper=None
) -> pd.DataFrame:
    """Table `name` from the logs `paths` (given `cfg`, made with it); `upper` as frame takes it."""
    return frame(name, read_logs(paths, CATALOG[name].kind, cfg, config_name, expect), upper)


def to_csv(df: pd.DataFrame) -> str:
    """CSV text with exact floats (shortest repr that round-trips)."""
    return df.to_csv(index=False, float_format=None, lineterminator="\n")


def write_tables(tables: dict[str, tuple[Built, str | Path]]) -> None:
    """Write each table (name -> (Built, csv path)) and its provenance record: all of
    them, or (a write fails) none."""
    files = {}
    for built, path in tables.values():
        files[Path(path)] = built.csv.encode()
        files[sidecar(path)] = built.record.encode()
    write_all(files)


def read_csv(path: str | Path) -> pd.DataFrame:
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no such table: {path}")
    return pd.read_csv(path)


def _first_difference(saved: str, rebuilt: str) -> str:
    a, b = saved.splitlines(), rebuilt.splitlines()
    for n, (x, y) in enumerate(zip(a, b), start=1):
        if x != y:
            return f"line {n} (saved {x[:80]!r}, from the logs {y[:80]!r})"
    return f"saved has {len(a)} lines, the logs give {len(b)}" if len(a) != len(b) else "line endings or encoding"


def _record_view(record: dict) -> tuple | None:
    """What a record says of a table's logs and their config (None: not a record)."""
    try:
        return (
            record.get("table"),
            record.get("kind"),
            record.get("fingerprint"),
            record.get("config"),
            [(x.get("sha256"), x.get("condition"), x.get("run")) for x in record.get("logs", [])],
        )
    except (AttributeError, TypeError):
        return None


def audit_table(
    name: str,
    csv_path: str | Path,
    logs: list[str | Path],
    cfg=None,
    config_name: str = "",
    expect=None,
    upper=None,
    known=None,
) -> list[str]:
    """The table `name` rebuilt from `logs` (`upper` as frame takes it, `known` as
    provenance.read_logs) against the saved CSV and its provenance record; problems
    (empty: OK)."""
    try:
        saved = Path(csv_path).read_bytes()
        _, record, csv = build([name], logs, cfg, config_name, expect, upper, known)[name]
        rebuilt = csv.encode()
    except (LogError, OSError) as exc:
        return [f"cannot compare: {exc}"]
    if saved != rebuilt:
        return [
            f"{csv_path} differs from the table the logs give, first at "
            f"{_first_difference(saved.decode(errors='replace'), rebuilt.decode())}"
        ]
    side = sidecar(csv_path)
    try:
        said = json.loads(side.read_text())
    except FileNotFoundError:
        return [f"{csv_path}: no provenance record {side.name} beside it"]
    except (OSError, ValueError, RecursionError) as exc:
        return [f"{side}: not a provenance record ({type(exc).__name__})"]
    if not isinstance(said, dict) or _record_view(said) != _record_view(json.loads(record)):
        return [f"{side}: does not name the logs the table is built from, or their config"]
    if said.get("csv_sha256") != json.loads(record)["csv_sha256"]:
        return [f"{side}: its sha256 is not the table's"]
    return []

"""Provenance, checked at every read: which config and job a log comes from, and which
logs a table comes from.

A log's `run` metadata holds its job (`kind`: evolve, learn, trace, compose or
reevaluate; `condition`; `run`) and `fingerprint`, the sha256 of the canonical JSON of
the config sections its stage reads (Config.fingerprint; experiment.runs left out, as it changes no run's
numbers). A log without a fingerprint is refused, and so is a log with no job in its
metadata; but for the published logs written before fingerprints (BEFORE_FINGERPRINTS,
by sha256: the studies' first logs, docs/results/beyond_view/), which have the job in
their metadata and the stage's config as their attachment: their fingerprint is that of
the config they hold, so they are checked like any other. `read_log` is how every
command reads a log: the log must pass the whole audit (audit.audit_log: CRCs, index,
statistics, schemas, no NaN), carry a fingerprint, be of
the job asked for (kind, condition, run), agree with the config given (a mismatch names
the first key that differs, from the config the log holds as its attachment), and its
messages must say the condition and run its metadata says. Whatever the config given,
the attachment must give the log's fingerprint and its `experiment.seed` the metadata's
`seed`; and, given `expect` (experiments/expected.py), the numbers the log holds must be
those its config gives its job (data/contents.py: the seeds of every life, the sizes,
the step counts), and its numbers must agree with each other (data/substance.py: a
fitness and its performance, a generation's best, a curve and its rewards). `read_logs`
reads the logs of one table so, all of one config (`same_config`), with a warning line
on stderr when they were made by different code
(git revision, package versions); `audit_provenance` gives `tdcbim audit` read_log's
refusal as a problem.

A learning-test log of an evolved learner, a trace of the evolved reinforcers, a
composition log and a best-curve log also name the evolution log they come from in their
metadata: `evolution_log` (its file name) and `evolution_sha256`. Given the evolution
logs at hand (`evolution_index`; `tdcbim audit` takes every log it audits), `read_log`
refuses such a log when an evolution log of its condition and run is among them and is
another file, naming both; without the keys it is refused (data/contents.py), but for
the published ones made before they were recorded (contents.BEFORE_EVOLUTION_SHA256).
Any such log, with or without `evolution_sha256`, is refused when that evolution log was
made with another config than the sections of its own that the evolution reads, naming
the first key that differs.

A table is written with a provenance record beside it, `<table>.csv.provenance.json`:
the table's name, the sha256 of the CSV, the logs' kind, fingerprint and config, and
each log (path, sha256, condition, run). `read_table` refuses a table without one, whose
bytes do not match it, whose record names another table or kind of log, or whose config
does not give the fingerprint it names (or, with a config, is not that config).
"""

from __future__ import annotations

import copy
import functools
import hashlib
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from tdcbim.config import Config, ConfigError, first_difference, parse_yaml
from tdcbim.data.audit import Findings, audit_log, reason
from tdcbim.data.catalog import CATALOG
from tdcbim.data.contents import check_contents
from tdcbim.data.files import sha256_file
from tdcbim.data.logs import LogError, Message, file_version, read_messages, read_metadata
from tdcbim.data.substance import check_numbers

KINDS = {
    "evolve": "an evolution",
    "learn": "a learning-test",
    "trace": "a trace",
    "compose": "a composition",
    "reevaluate": "a best-curve",
    "adult": "an adult-sweep",
}
ALL_RUNS = "all"  # the `run` of a log that holds every run (an arm of a study beyond the paper)
CODE = ("tdcbim", "git_revision", "python", "numpy", "numba", "mcap")  # the metadata that names the code

# The published logs written before fingerprints, by sha256 (docs/results/ is never
# rewritten): the only logs without a `fingerprint` that are read. Deleting the key from
# any other log makes it BAD.
BEFORE_FINGERPRINTS = frozenset(
    {
        "b26752ecdaa33ae4af42ace9f9fe796ae26b4e267dc245ebac253dfffb33925e",  # beyond_view/evolution/run0.mcap
        "29f1b132d2438972887a455dc79da72d4524970c3135ad2fdfcbfccf808d144c",  # beyond_view/evolution/run1.mcap
        "250905315cea44eb4ca79628731e5bffba7ad673b3fd8765fe32ef60feb7ed35",  # beyond_view/evolution/run2.mcap
        "8635752ba42bcb12b1c0afb66e5d1551cedf70f767291babd17ace19939b005a",  # beyond_view/evolution/run3.mcap
        "eced2687a17b647271e0ede5bcad487943d0483dd9a2298fdddc4eac8bc003e9",  # beyond_view/evolution/run4.mcap
        "189ef4e505168173b8f1c2802c74c5940ee47058a8c112fadbdd978bfade61f0",  # beyond_view/logs/evolved_abs_td.mcap
        "72ac09725582be24992ab40de258d2249bef73a927ee027e898c11a7856905e2",  # beyond_view/logs/evolved_random.mcap
        "68be57eee0493530121e573b206c692a8403a68287c90d1e199d27bcb149668a",  # beyond_view/logs/evolved_reward.mcap
        "51655477e7ba27c4aedd057d4b79443d386afe03d891b65d8252d6a11051a552",  # beyond_view/logs/evolved_td.mcap
        "c2c38bcf35534a5a664cd4ad28126b69a42711c270119ce9b304ee75514a129d",  # beyond_view/logs/handmade_abs_td.mcap
        "85a7233d650fa10aefed661403c86b3fe5e5f006e3b6fec8cacbdfe098a1fe43",  # beyond_view/logs/handmade_random.mcap
        "f0b8b693b4e666e9f516220a8e1deb8d2c87cc83af702eae17c82afe7a25b21f",  # beyond_view/logs/handmade_reward.mcap
        "a7c0fefaad819dac2352be408260b604f6dca79cd2085431b465cb92670050ce",  # beyond_view/logs/handmade_td.mcap
        "c96f5b125da5d8e9d85897f8f478deb60e73316f8bab622cf7a3ca812c45e490",  # beyond_view/logs/handmade_td_12.mcap
        "4b9c2d1eff02bef0c59ca01949682bb81b611de1927636fd0ef05b50bcfbe5af",  # beyond_view/logs/handmade_td_6.mcap
        "eb1cbdcf77e3bb9614e038c52fc162e20f6885dc0d7f0828196e5002668eb8b1",  # beyond_view/logs/noise_abs_td.mcap
        "7ceead62e13526bed06c36fcbb17cd80367af87d19e7411bde279071e9e63a7d",  # beyond_view/logs/noise_random.mcap
        "71e156da5262d29619b68fd9f2d9d153d57648cd825eb67085c346dc067a2dba",  # beyond_view/logs/noise_reward.mcap
        "8fd9174d0c834ebfd5d54a36ad8d72b99534adb9f1430f51d0619bdb51f98f2c",  # beyond_view/logs/noise_td.mcap
        "bc7a00ffe2ba2c0dcefd0434fca185fb081ec134f6bc5f4468e23fe08bab47c7",  # beyond_view/logs/random_td.mcap
        "88bdb13d1eb20c40f8a2b090598db0c35a4f7013592b60ce226717ba5581104a",  # beyond_view/logs/random_td_12.mcap
        "f4f6e454635dbc44bd234a9afcee9fa7f1fefea848e1e3ae69d2d97a7d7db614",  # beyond_view/logs/random_td_6.mcap
        "38fd8f9ea034c4ce67cbef30c764063686a8a7297652ec9e64ba63cd17b068fb",  # beyond_view/logs/zero_abs_td.mcap
        "03e9dddadd9ae341083f452fd81e4d4c4efda114e88544e31db944cb3c4fe776",  # beyond_view/logs/zero_random.mcap
        "180b214d509efe320c6229e0d830f3d153e2478843c0a1109c5e48ccfc56d25f",  # beyond_view/logs/zero_reward.mcap
        "03c67615e71359e5d4b262d64dbff39bb790e235e6c6f9c26dd46ce8150125e7",  # beyond_view/logs/zero_td.mcap
    }
)


@functools.lru_cache(maxsize=256)
def _audited(path: str, stamp: tuple) -> Findings:
    return audit_log(path)


def audited(path: str | Path) -> Findings:
    """audit.audit_log's findings on a log, made once per version of the file (inode, size,
    mtime) in a process; a copy, which the caller may add to."""
    path = Path(path)
    if not path.is_file():
        raise LogError(f"{path}: no such log file")
    found = _audited(str(path), file_version(path))
    copy = Findings(found)
    copy.messages, copy.channels = found.messages, found.channels
    return copy


def audit_problems(path: str | Path) -> tuple[str, ...]:
    """audit.audit_log's problems of a log, once per version of the file in a process."""
    return tuple(audited(path))


def log_meta(path: str | Path) -> dict[str, str]:
    """The `run` metadata of a log that passes the audit and carries a fingerprint."""
    problems = audit_problems(path)
    if problems:
        raise LogError(f"{path}: {problems[0]}" + (f" (and {len(problems) - 1} more problems)" if problems[1:] else ""))
    meta = read_metadata(path).get("run")
    if meta is None or meta.get("kind") not in KINDS or not {"condition", "run"} <= set(meta):
        raise LogError(f"{path}: made before provenance fingerprints (no fingerprint in its metadata); re-run it")
    if "fingerprint" not in meta and sha256_file(path) not in BEFORE_FINGERPRINTS:
        raise LogError(
            f"{path}: no fingerprint in its metadata (only the published logs written before fingerprints "
            "have none); re-run it"
        )
    held = _held_config(path)
    if "fingerprint" not in meta:  # written before fingerprints: the config it holds gives it
        meta = meta | {"fingerprint": held.fingerprint(meta["kind"])}
    elif held.fingerprint(meta["kind"]) != meta["fingerprint"]:  # the attachment must be what it says
        raise LogError(f"{path}: its config.yaml attachment does not give the fingerprint in its metadata")
    if "seed" in meta and meta["seed"] != str(held.experiment.seed):
        raise LogError(
            f"{path}: its metadata says seed {meta['seed']}, its config.yaml attachment "
            f"experiment.seed {held.experiment.seed}"
        )
    return meta


def _held_config(path: str | Path) -> Config:
    """The log's config.yaml attachment as a (frozen) Config, made once per version of the file."""
    return _held_config_of(str(path), file_version(path))


@functools.lru_cache(maxsize=1024)
def _held_config_of(path: str, stamp: tuple) -> Config:
    try:
        return Config.from_dict(log_config(path))
    except ConfigError as exc:
        raise LogError(f"{path}: its config.yaml attachment is not a valid config ({exc})") from None


def log_config(path: str | Path) -> dict[str, Any]:
    """The config sections a log holds as its `config.yaml` attachment (read by config.parse_yaml),
    parsed once per version of the file in a process; a copy, which the caller may change."""
    if not Path(path).is_file():
        raise LogError(f"{path}: no such log file")
    return copy.deepcopy(_log_config(str(path), file_version(path)))


@functools.lru_cache(maxsize=1024)
def _log_config(path: str, stamp: tuple) -> dict[str, Any]:
    from mcap.reader import make_reader  # mcap only where a log is read: every command imports this module

    with open(path, "rb") as fh:
        for att in make_reader(fh).iter_attachments():
            if att.name == "config.yaml":
                try:
                    data = parse_yaml(att.data, "its config.yaml attachment")
                except ConfigError as exc:
                    raise LogError(f"{path}: {exc}") from None
                if isinstance(data, dict):
                    return data
    raise LogError(f"{path}: holds no config.yaml attachment")


def _config_mismatch(path, theirs: dict, mine: dict, mine_name: str) -> str:
    found = first_difference(theirs, mine)
    key, a, b = found if found else ("the fingerprint", "another", "this one")
    return f"{path}: made with another config than {mine_name} ({key}: {a!r} in the log, {b!r} in {mine_name})"


def check_fingerprint(path, meta: dict[str, str], cfg: Config, config_name: str) -> None:
    """A log's fingerprint must be the one `cfg` gives its stage; else LogError naming the key."""
    kind = meta["kind"]
    if meta["fingerprint"] != cfg.fingerprint(kind):
        raise LogError(_config_mismatch(path, log_config(path), cfg.stage_dict(kind), config_name))


Index = dict[tuple[str, str], list[tuple[Path, str, str]]]  # what evolution_index gives


def evolution_index(logs) -> Index:
    """(condition, run) -> [(path, sha256, fingerprint)] of the evolution logs among `logs`
    (any kind), those that pass the audit; the others are left out (read_log refuses them by name)."""
    index: Index = {}
    for path in logs:
        try:  # its metadata first: only an evolution log is audited here (the others when read)
            if read_metadata(path).get("run", {}).get("kind") != "evolve":
                continue
            meta = log_meta(path)
        except (LogError, OSError):
            continue
        entry = (Path(path), sha256_file(path), meta["fingerprint"])
        index.setdefault((meta["condition"], meta["run"]), []).append(entry)
    return index


def check_source(path, meta: dict[str, str], evolution: Index) -> None:
    """A learn or trace log must come from the evolution log of its condition and run in
    `evolution`, where there is one (evolution_index): the same file, where it names its
    sha256, and in any case one made with the evolution's sections of its own config;
    else LogError naming both files."""
    given = evolution.get((meta["condition"], meta["run"]), [])
    if not given:
        return
    what = f"the {meta['condition']} run {meta['run']} evolution log given"
    sha = meta.get("evolution_sha256")
    if sha is not None and not any(theirs == sha for _, theirs, _ in given):
        other, theirs, _ = given[0]
        raise LogError(
            f"{path}: made from the evolution log {meta.get('evolution_log', '?')} (sha256 {sha[:12]}), not from "
            f"{other} (sha256 {theirs[:12]}), {what}"
        )
    held = _held_config(path)
    for other, _, fingerprint in given:
        if fingerprint != held.fingerprint("evolve"):
            found = first_difference(held.stage_dict("evolve"), log_config(other))
            key, a, b = found if found else ("the fingerprint", "another", "this one")
            raise LogError(f"{path}: made with another config than {other}, {what} ({key}: {a!r} here, {b!r} there)")


def read_log(
    path: str | Path,
    kind: str,
    cfg: Config | None = None,
    config_name: str = "the config given",
    condition: str | tuple[str, ...] | None = None,
    run: int | None = None,
    topics: list[str] | None = None,
    evolution: Index | None = None,
    expect=None,
) -> tuple[dict[str, str], list[Message]]:
    """(run metadata, messages) of a log checked as the module docstring says (with
    `evolution`, an evolution_index, a learn or trace log against the evolution log it
    names; with `expect`, experiments.expected.expected, the numbers it holds against its
    config); LogError naming the file and what does not match."""
    path = Path(path)
    meta = log_meta(path)
    if meta["kind"] != kind:
        got = KINDS[meta["kind"]]
        raise LogError(f"{path}: is {got} log ({meta['condition']} run {meta['run']}), not {KINDS[kind]} log")
    allowed = (condition,) if isinstance(condition, str) else condition
    if allowed is not None and meta["condition"] not in allowed:
        raise LogError(
            f"{path}: is a log of {meta['condition']} run {meta['run']}, not of {' or '.join(allowed)}"
            + (f" run {run}" if run is not None else "")
        )
    if run is not None and meta["run"] != str(run):
        raise LogError(f"{path}: is a log of {meta['condition']} run {meta['run']}, not of run {run}")
    if cfg is not None:
        check_fingerprint(path, meta, cfg, config_name)
        if meta["run"] != ALL_RUNS and int(meta["run"]) >= cfg.experiment.runs:
            raise LogError(f"{path}: is run {meta['run']}, but {config_name} has experiment.runs {cfg.experiment.runs}")
    if evolution is not None:
        check_source(path, meta, evolution)
    messages = list(read_messages(path, topics))
    for m in messages:
        for key in ("condition", "run") if meta["run"] != ALL_RUNS else ("condition",):
            if key in m.payload and str(m.payload[key]) != meta[key]:
                raise LogError(f"{path}: a {m.topic} message says {key} {m.payload[key]!r}, its metadata {meta[key]!r}")
    if expect is not None:
        check_contents(path, meta, messages, expect(_held_config(path), meta), topics)
    problems = check_numbers(messages)  # the numbers against each other (data/substance.py)
    if problems:
        raise LogError(f"{path}: {problems[0]}" + (f" (and {len(problems) - 1} more problems)" if problems[1:] else ""))
    return meta, messages


def read_logs(
    paths, kind: str, cfg: Config | None = None, config_name: str = "", expect=None, known=None
) -> list[tuple[Path, dict[str, str], list[Message]]]:
    """[(path, run metadata, messages)] of the logs of one table, sorted by path, each read
    by read_log, all of one config (same_config); logs of different code are said on stderr.
    `known`: path -> (run metadata, messages) of logs that read_log has passed already with
    this `cfg` and `expect` (audit_provenance fills it); those of this kind are not read again."""
    logs = []
    for path in sorted(Path(p) for p in paths):
        if known and path in known and known[path][0]["kind"] == kind:
            meta, msgs = known[path]
        else:
            meta, msgs = read_log(path, kind, cfg, config_name or "the config given", expect=expect)
        logs.append((path, meta, msgs))
    same_config([(p, m) for p, m, _ in logs])
    other_code = code_differences([(p, m) for p, m, _ in logs])
    if other_code:
        print(f"tdcbim: warning: {other_code}", file=sys.stderr)
    return logs


def audit_provenance(
    path: str | Path, cfg=None, config_name: str = "the config given", evolution=None, expect=None, known=None
) -> list[str]:
    """The provenance checks on one log that passes `audit_log` (problems; empty: OK);
    `evolution`: an evolution_index of the evolution logs at hand; `expect` as read_log
    takes it. A log that passes goes into `known` (a dict, if given) as read_logs takes it,
    so that the tables built from it next do not decode it again."""
    path = Path(path)
    try:
        read = read_log(path, log_meta(path)["kind"], cfg, config_name, evolution=evolution, expect=expect)
    except LogError as exc:
        return [reason(exc, path)]
    if known is not None:
        known[path] = read
    return []


def code_differences(metas: list[tuple[Path, dict[str, str]]]) -> str | None:
    """Which logs read together were made by other code (CODE keys) than the first, in one line; or None."""
    if not metas:
        return None
    first, said = metas[0]
    others = [(p, [k for k in CODE if m.get(k) != said.get(k)]) for p, m in metas[1:]]
    others = [(p, keys) for p, keys in others if keys]
    if not others:
        return None
    path, keys = others[0]
    meta = dict(metas)[path]
    diffs = ", ".join(f"{k} {meta.get(k)} here, {said.get(k)} there" for k in keys)
    more = f" (and {len(others) - 1} more logs)" if len(others) > 1 else ""
    return f"{path}: made by other code than {first} ({diffs}){more}, read into one table"


def same_config(metas: list[tuple[Path, dict[str, str]]]) -> None:
    """Logs read together (into one table) must share one fingerprint; else LogError naming
    the first log that differs from the first and the key."""
    if not metas:
        return
    first, fp = metas[0][0], metas[0][1]["fingerprint"]
    for path, meta in metas[1:]:
        if meta["fingerprint"] != fp:
            found = first_difference(log_config(path), log_config(first))
            key, a, b = found if found else ("the fingerprint", meta["fingerprint"][:12], fp[:12])
            raise LogError(f"{path}: made with another config than {first} ({key}: {a!r} here, {b!r} there)")


# ---- tables


def sidecar(csv: str | Path) -> Path:
    csv = Path(csv)
    return csv.with_name(csv.name + ".provenance.json")


def table_record(name: str, csv_text: str, logs: list[tuple[Path, dict[str, str]]]) -> str:
    """The provenance record of table `name` (its CSV text) built from `logs` ((path, meta))."""
    record = {
        "table": name,
        "csv_sha256": hashlib.sha256(csv_text.encode()).hexdigest(),
        "kind": CATALOG[name].kind,
        "fingerprint": logs[0][1]["fingerprint"] if logs else None,
        "config": log_config(logs[0][0]) if logs else None,
        "logs": [
            {"log": str(p), "sha256": sha256_file(p), "condition": m["condition"], "run": m["run"]} for p, m in logs
        ],
    }
    return json.dumps(record, sort_keys=True, indent=1) + "\n"


def read_record(csv: str | Path, name: str) -> dict[str, Any]:
    """A table's provenance record, checked against the table's bytes; LogError naming the file."""
    csv, side = Path(csv), sidecar(csv)
    if not csv.is_file():
        raise LogError(f"{csv}: no such table")
    if not side.is_file():
        raise LogError(f"{csv}: no provenance record {side.name} beside it; build the table with tdcbim aggregate")
    try:
        record = json.loads(side.read_text())
        table = record["table"]
    except (OSError, ValueError, KeyError, TypeError, RecursionError) as exc:
        raise LogError(f"{side}: not a provenance record ({type(exc).__name__}: {exc})") from None
    if table != name:
        raise LogError(f"{csv}: is the {table} table, not the {name} table ({side.name})")
    if record.get("csv_sha256") != sha256_file(csv):
        raise LogError(f"{csv}: changed since tdcbim aggregate built it (its sha256 is not the one in {side.name})")
    logs = record.get("logs")
    if not isinstance(logs, list) or not all(isinstance(x, dict) and isinstance(x.get("sha256"), str) for x in logs):
        raise LogError(f"{side}: not a provenance record (no list of its logs and their sha256)")
    if record.get("kind") != CATALOG[name].kind:
        raise LogError(
            f"{side}: says its logs are of kind {record.get('kind')!r}; the {name} table's are {CATALOG[name].kind!r}"
        )
    if record_config(csv, record).fingerprint(record["kind"]) != record.get("fingerprint"):
        raise LogError(
            f"{side}: its config does not give the fingerprint it names; build the table again with tdcbim aggregate"
        )
    return record


def check_record(csv, record: dict[str, Any], cfg: Config, config_name: str) -> None:
    kind = record["kind"]
    if record.get("fingerprint") != cfg.fingerprint(kind):
        found = first_difference(record.get("config") or {}, cfg.stage_dict(kind))
        key, a, b = found if found else ("the fingerprint", "another", "this one")
        raise LogError(
            f"{csv}: built from logs of another config than {config_name} ({key}: {a!r} in its logs, "
            f"{b!r} in {config_name})"
        )


def record_config(csv, record: dict[str, Any]) -> Config:
    """The config of the logs a table comes from, as its provenance record holds it."""
    try:
        return Config.from_dict(record.get("config") or {})
    except (ConfigError, TypeError, AttributeError, RecursionError) as exc:
        raise LogError(f"{csv}: its provenance record holds no valid config ({exc})") from None


def read_table(csv: str | Path, name: str, cfg: Config | None = None, config_name: str = "the config given"):
    """(table, provenance record): the CSV as a DataFrame once its record holds (and, with
    `cfg`, its logs' config is `cfg`), its columns are the table's and its numbers finite."""
    import pandas as pd  # pandas (about 0.5 s) only where a table is read: every command imports this module

    record = read_record(csv, name)
    if cfg is not None:
        check_record(csv, record, cfg, config_name)
    try:
        df = pd.read_csv(csv)
    except (ValueError, UnicodeDecodeError) as exc:
        raise LogError(f"{csv}: not a readable CSV ({type(exc).__name__}: {str(exc).splitlines()[0]})") from None
    want = CATALOG[name].columns
    cols = list(df.columns)
    if cols[: len(want)] != want:
        raise LogError(f"{csv}: columns {cols[:12]} are not those of the {name} table ({', '.join(want)})")
    if df.empty:
        raise LogError(f"{csv}: the {name} table holds no rows")
    for col in cols:
        if col in ("condition", "segment") or col in CATALOG[name].nullable:
            continue
        values = pd.to_numeric(df[col], errors="coerce").astype(float)
        bad = ~np.isfinite(values.to_numpy())
        if bad.any():
            row = int(bad.nonzero()[0][0])
            raise LogError(f"{csv}: column {col} row {row + 1} is {df[col].iloc[row]!r}, not a finite number")
    return df, record


def same_logs(pairs: list[tuple[str, str | Path, dict[str, Any]]]) -> None:
    """Tables read together (evolution and elites; learning and childhood) must come
    from the same logs: (option, csv, record) each; LogError naming both."""
    for (opt_a, a, rec_a), (opt_b, b, rec_b) in zip(pairs, pairs[1:]):
        if [(x.get("log"), x["sha256"]) for x in rec_a["logs"]] != [(x.get("log"), x["sha256"]) for x in rec_b["logs"]]:
            raise LogError(f"{opt_b} {b}: built from other logs than {opt_a} {a}")

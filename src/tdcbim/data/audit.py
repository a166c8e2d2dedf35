"""Is a log whole? The checks of one MCAP file that every read of a log makes
(provenance.read_log), and the first part of `tdcbim audit`.

Checks on one log (`audit_log`), each problem one line:
    sizes       no message, schema, attachment, metadata record or chunk past logs.LIMITS,
                from the lengths the records carry, before any is decoded (logs.check_sizes)
    whole       a stream pass with chunk and data-section CRCs holds (logs.read_verified), and
                the CRCs are there (a zero CRC means "not computed", which our logs never are)
    indexed     a summary section with chunk indexes, and its CRC (in the footer) holds
    statistics  message, schema, channel, attachment, metadata and chunk counts, and the
                per-channel message counts, equal what is read; no statistics is BAD
    times       log times never decrease within a channel in file order; the statistics'
                message_start_time / message_end_time are the first / last log time read
    messages    every message is JSON without NaN or infinity (json.loads takes `NaN`,
                `Infinity` and `1e999`; they are refused here) and is valid against its
                channel's JSON Schema as stored in the file
    encodings   message encoding "json", schema encoding "jsonschema"; one definition per id
    project     every message is valid against the project's own schema of its channel too,
                whatever schema the log brings; a channel the project has none for is BAD
                (data/substance.py)
The rest of `tdcbim audit` is above this module: the provenance of a log
(provenance.audit_provenance: the checks of provenance.read_log) and the saved tables
(tables.audit_table: each rebuilt from its logs, byte for byte).
A report (`--out`) names the sha256 of every file it calls OK (of a table, of the CSV and
of its provenance record: `table_ok`); `stale_report` says whether any of them has
changed or gone since (the workflow then runs the audit again).
"""

from __future__ import annotations

import json
import math
import re
import struct
import zlib
from collections import Counter, defaultdict
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

from tdcbim.data.files import sha256_file
from tdcbim.data.logs import LogError, Message, file_version, keep_decoded, read_verified
from tdcbim.data.substance import check_schemas


class Findings(list):
    """The problems found in one log (empty: OK), and what it holds."""

    messages = 0
    channels = 0


@dataclass
class _Contents:
    """What one stream pass over a log reads, in file order."""

    schemas: dict[int, Any] = field(default_factory=dict)
    channels: dict[int, Any] = field(default_factory=dict)
    messages: list[Any] = field(default_factory=list)
    records: Counter = field(default_factory=Counter)  # record type name -> count
    conflicts: list[str] = field(default_factory=list)
    data_crc: int | None = None
    chunk_crcs: list[int] = field(default_factory=list)
    chunks: list[tuple] = field(default_factory=list)  # each chunk's shape, as its index says it (_shape)
    loose: int = 0  # messages outside chunks
    payloads: list[Any] = field(default_factory=list)  # each message's, as check_messages parsed it


def reason(exc: Exception, path: Path) -> str:
    """The message of `exc` less the file name it begins with (a problem of that file)."""
    text = str(exc)
    return text[len(f"{path}: ") :] if text.startswith(f"{path}: ") else text


def _read(path: Path) -> _Contents:
    """The log's records in one pass that also checks its CRCs (logs.read_verified)."""
    # mcap and jsonschema only where a log is audited: the Snakefile imports this module (stale_report)
    from mcap.records import Channel, DataEnd, Schema
    from mcap.records import Message as Record

    out = _Contents()
    for chunk, inner in read_verified(path):
        if chunk is not None:
            out.chunk_crcs.append(chunk.uncompressed_crc)
            out.chunks.append(_shape(chunk.message_start_time, chunk.message_end_time, chunk, len(chunk.data)))
        for r in inner:
            out.records[type(r).__name__] += 1
            if isinstance(r, Record):
                out.messages.append(r)
                out.loose += chunk is None
            elif isinstance(r, (Schema, Channel)):
                known = out.schemas if isinstance(r, Schema) else out.channels
                if known.setdefault(r.id, r) != r:
                    out.conflicts.append(f"two different {type(r).__name__.lower()}s with id {r.id}")
            elif isinstance(r, DataEnd):
                out.data_crc = r.data_section_crc
    return out


def _shape(start: int, end: int, chunk, compressed_size: int) -> tuple:
    return (start, end, chunk.uncompressed_size, chunk.compression, compressed_size)


def _decoded(c: _Contents, summary) -> list[Message] | None:
    """The messages of a log that passed every check, as logs.read_messages reads them
    through the summary's chunk indexes (log-time order, a tie in file order); None where
    the index does not list every chunk in file order, so that reading it may differ."""
    indexes = sorted(summary.chunk_indexes, key=lambda i: i.chunk_start_offset)
    shapes = [_shape(i.message_start_time, i.message_end_time, i, i.compressed_size) for i in indexes]
    if c.loose or shapes != c.chunks or len(c.payloads) != len(c.messages):
        return None
    topic = {cid: ch.topic for cid, ch in summary.channels.items()}
    got = [Message(topic[m.channel_id], m.log_time, p) for m, p in zip(c.messages, c.payloads, strict=True)]
    return sorted(got, key=lambda m: m.log_time)  # stable


def check_crcs(c: _Contents) -> list[str]:
    problems = [] if c.data_crc else ["no data-section CRC"]
    missing = sum(1 for crc in c.chunk_crcs if not crc)
    return problems + ([f"{missing} of {len(c.chunk_crcs)} chunks have no CRC"] if missing else [])


def check_index(path: Path, summary) -> list[str]:
    if summary is None:
        return ["no summary section (no index, no statistics)"]
    problems = [] if summary.chunk_indexes else ["no chunk indexes in the summary"]
    with open(path, "rb") as fh:  # footer: opcode, length, summary start, offset start, CRC; magic
        fh.seek(-(1 + 8 + 8 + 8 + 4 + 8), 2)
        _, _, start, _, crc = struct.unpack("<BQQQI", fh.read(29))
        fh.seek(start)
        covered = fh.read()[: -(4 + 8)]
    if crc and zlib.crc32(covered) != crc:
        problems.append("summary section CRC does not hold")
    return problems


def check_statistics(c: _Contents, summary) -> list[str]:
    stats = summary.statistics if summary is not None else None
    if stats is None:
        return ["no statistics in the summary"]
    per_channel = Counter(m.channel_id for m in c.messages)
    read = {
        "message_count": len(c.messages),
        "schema_count": len(c.schemas),
        "channel_count": len(c.channels),
        "attachment_count": c.records["Attachment"],
        "metadata_count": c.records["Metadata"],
        "chunk_count": len(c.chunk_crcs),
        "channel_message_counts": dict(per_channel),
    }
    said = {k: getattr(stats, k) for k in read}
    said["channel_message_counts"] = {k: v for k, v in stats.channel_message_counts.items() if v}
    problems = [f"statistics say {k} {said[k]}, read {v}" for k, v in read.items() if said[k] != v]
    if len(summary.chunk_indexes) != len(c.chunk_crcs):
        problems.append(f"{len(summary.chunk_indexes)} chunk indexes for {len(c.chunk_crcs)} chunks")
    return problems


def check_times(c: _Contents, summary) -> list[str]:
    problems, last = [], {}
    for m in c.messages:
        before = last.get(m.channel_id)
        if before is not None and m.log_time < before:
            topic = c.channels[m.channel_id].topic if m.channel_id in c.channels else f"channel {m.channel_id}"
            problems.append(f"{topic}: log time goes back from {before} to {m.log_time}")
        last[m.channel_id] = m.log_time
    stats = summary.statistics if summary is not None else None
    if stats is not None and c.messages:
        times = [m.log_time for m in c.messages]
        if (stats.message_start_time, stats.message_end_time) != (min(times), max(times)):
            problems.append(
                f"statistics say log times {stats.message_start_time}..{stats.message_end_time}, "
                f"read {min(times)}..{max(times)}"
            )
    return problems


def check_encodings(c: _Contents) -> list[str]:
    problems = list(c.conflicts)
    for ch in c.channels.values():
        schema = c.schemas.get(ch.schema_id)
        if ch.message_encoding != "json":
            problems.append(f"{ch.topic}: message encoding {ch.message_encoding!r}, not 'json'")
        if schema is None:
            problems.append(f"{ch.topic}: no schema (id {ch.schema_id})")
        elif schema.encoding != "jsonschema":
            problems.append(f"{ch.topic}: schema encoding {schema.encoding!r}, not 'jsonschema'")
    return problems


def _refuse(token: str):
    raise ValueError(f"{token} is not JSON")


def _finite(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(f"{text} overflows to infinity")
    return value


# The keywords whose meaning is the same in JSON Schema draft 7 and 2020-12 (the draft
# jsonschema reads a schema without "$schema" in), with "items" a single schema. A schema
# of these only is checked by fastjsonschema's compiled draft-7 code first: ~10x faster.
SAME_IN_DRAFT_7 = frozenset(
    "$comment additionalProperties const contentEncoding description enum items maxItems maximum "
    "minItems minimum oneOf anyOf allOf properties required title type".split()
)


def _same_in_draft_7(schema: Any) -> bool:
    """Whether every keyword of `schema` (and of its sub-schemas) means the same in both drafts."""
    if isinstance(schema, bool):
        return True
    if not isinstance(schema, dict) or "$schema" in schema or not SAME_IN_DRAFT_7.issuperset(schema):
        return False
    props = schema.get("properties", {})
    subs = list(props.values()) if isinstance(props, dict) else [None]  # None: not a schema, so no
    for key in ("items", "additionalProperties"):
        if key in schema and not isinstance(schema[key], bool):
            subs.append(schema[key])
    for key in ("oneOf", "anyOf", "allOf"):
        if key in schema:
            subs += schema[key] if isinstance(schema[key], list) else [None]
    return all(_same_in_draft_7(sub) for sub in subs)


@dataclass
class _Validator:
    """A channel's schema: jsonschema's validator, and where the schema allows, a compiled
    draft-7 check that says at once whether a message is valid (jsonschema then says why not)."""

    full: Any
    fast: Any = None

    def first_error(self, payload: Any):
        # jsonschema only where a log is audited (see _read)
        from fastjsonschema import JsonSchemaException
        from jsonschema.exceptions import best_match

        if self.fast is not None:
            try:
                self.fast(payload)
                return None
            except JsonSchemaException:
                pass
        return best_match(self.full.iter_errors(payload))


@lru_cache(maxsize=64)
def _validator(data: bytes) -> _Validator:
    """The validator of a schema record's data (raises ValueError or SchemaError)."""
    # jsonschema (about 0.3 s) only where a log is audited (see _read)
    import fastjsonschema
    import jsonschema

    schema = json.loads(data)
    cls = jsonschema.validators.validator_for(schema)
    cls.check_schema(schema)
    fast = None
    if _same_in_draft_7(schema):
        fast = fastjsonschema.compile({**schema, "$schema": "http://json-schema.org/draft-07/schema#"})
    return _Validator(cls(schema), fast)


def _validators(c: _Contents) -> dict[int, Any]:
    """channel id -> a validator for its schema as stored in the file, or the reason there is none."""
    import jsonschema  # only where a log is audited (see _read)

    out = {}
    for ch in c.channels.values():
        try:
            out[ch.id] = _validator(bytes(c.schemas[ch.schema_id].data))
        except (KeyError, ValueError, jsonschema.SchemaError) as exc:
            out[ch.id] = f"unusable schema ({type(exc).__name__}: {str(exc).splitlines()[0]})"
    return out


def check_messages(c: _Contents) -> list[str]:
    """At most one problem per channel (the first bad message) and how many more there are."""
    validators, bad = _validators(c), defaultdict(list)
    for i, m in enumerate(c.messages):
        v = validators.get(m.channel_id, "no channel record")
        if isinstance(v, str):
            bad[m.channel_id].append(v)
            continue
        try:
            payload = json.loads(m.data, parse_constant=_refuse, parse_float=_finite)
        except (ValueError, RecursionError) as exc:
            bad[m.channel_id].append(f"message {i} (log time {m.log_time}) is not strict JSON: {exc}")
            continue
        c.payloads.append(payload)
        error = v.first_error(payload)
        if error is not None:
            where = "/".join(map(str, error.absolute_path)) or "the message"
            bad[m.channel_id].append(
                f"message {i} (log time {m.log_time}) violates the schema at {where}: {error.message[:120]}"
            )
    problems = []
    for cid, found in bad.items():
        topic = c.channels[cid].topic if cid in c.channels else f"channel {cid}"
        more = f" (and {len(found) - 1} more)" if len(found) > 1 else ""
        problems.append(f"{topic}: {found[0]}{more}")
    return problems


def audit_log(path: str | Path) -> Findings:
    """Every check above on one log; never raises for a bad file. The messages of a log
    that passes, decoded by the checks, are kept for the next logs.read_messages of the
    file (logs.keep_decoded), which then does not read it again."""
    from mcap.reader import make_reader  # only where a log is audited (see _read)

    path, found = Path(path), Findings()
    if path.is_file() and path.stat().st_size == 0:
        return Findings(["empty file"])
    try:
        version = file_version(path)
        contents = _read(path)
        with open(path, "rb") as fh:
            summary = make_reader(fh, validate_crcs=True).get_summary()
        found.messages, found.channels = len(contents.messages), len(contents.channels)
        if not contents.messages:
            found.append("holds no messages")
        found += check_crcs(contents) + check_index(path, summary) + check_statistics(contents, summary)
        found += check_times(contents, summary) + check_encodings(contents) + check_messages(contents)
        if not found:  # every message against the project's own schema too (data/substance.py)
            found += check_schemas(contents, _validator)
        if not found:
            keep_decoded(path, version, _decoded(contents, summary))
    except LogError as exc:
        found.append(reason(exc, path))
    except Exception as exc:  # mcap raises several kinds for a bad file
        found.append(f"not a readable MCAP file ({type(exc).__name__}: {exc})")
    return found


def stale_report(report: str | Path) -> str | None:
    """Why an audit report no longer holds (a BAD line; a file it calls OK changed or
    gone since), or None; None too if there is no report."""
    report = Path(report)
    try:
        lines = report.read_text().splitlines()
    except FileNotFoundError:
        return None
    except (OSError, UnicodeDecodeError) as exc:
        return f"unreadable ({exc})"
    for line in lines:
        if not line.startswith("OK  "):
            return "it reports a problem"
        table = line.startswith("OK  table ")
        found = (TABLE if table else DIGEST).search(line)
        if found is None:
            what = "sha256 of a table's provenance record" if table else "sha256"
            return f"it names no {what} (written by an earlier tdcbim)"
        named = [(found["path"], found["sha256"])] + ([(found["record"], found["record_sha256"])] if table else [])
        for path, digest in named:
            if not Path(path).is_file():
                return f"{path} is gone since it was written"
            if sha256_file(path) != digest:
                return f"{path} changed since it was written"
    return None


def table_ok(name: str, csv: str | Path, record: str | Path) -> str:
    """The OK line of a table: the sha256 of its CSV and of its provenance record (`record`)."""
    return f"OK  table {name} = {csv}  (sha256 {sha256_file(csv)}, record {record} sha256 {sha256_file(record)})"


# the file and its sha256 in an OK line of a log; the table, its record and their sha256 in a table's
DIGEST = re.compile(r"^OK  (?P<path>.+?)  \(.*sha256 (?P<sha256>[0-9a-f]{64})\)$")
TABLE = re.compile(
    r"^OK  table \w+ = (?P<path>.+?)  \(sha256 (?P<sha256>[0-9a-f]{64}), "
    r"record (?P<record>.+?) sha256 (?P<record_sha256>[0-9a-f]{64})\)$"
)

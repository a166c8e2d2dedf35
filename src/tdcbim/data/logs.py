"""MCAP logs: what every job writes, and the only thing tables are built from.

A log is an MCAP file (zstd-compressed chunks, full index, CRCs) whose channels carry
JSON messages, each channel with a JSON Schema. Log times come from the simulation
(e.g. one second per GA generation), never from the wall clock, so the same seed gives
a byte-identical file. A log is written under a temporary name and renamed when complete
(see files.py). Each log holds the run's config as an attachment (`config.yaml`) and a
metadata record `run` (seed, versions, git revision).

Channels so far (schema name: fields):
    /evolution/generation    tdcbim.Generation: condition, run, generation, and per
                             individual: fitness, performance (6), seeds, parent
    /evolution/best          tdcbim.BestGenome: generation, individual, fitness, genome
    /evolution/reevaluation  tdcbim.Reevaluation: the final elite's lives on fresh seeds
    /learning/curve          tdcbim.LearningCurve: one sub-task of one learning test,
                             rewards, trials and normalised performance per window
    /learning/childhood      tdcbim.ChildhoodRecord: a learning test's childhood, picks of
                             each expert by the colour in view, per window
    /trace/step              tdcbim.TraceStep: one traced step (pose, selected expert,
                             selector probabilities, colours, reward, TD errors), one
                             message per step, so each number plots over time
    /trace/segment           foxglove.Log: the name of each traced segment, at its start
    /robot/pose              foxglove.PoseInFrame: the robot, one message per traced step
    /robot                   foxglove.SceneUpdate: the robot coloured by its selected expert
    /arena                   foxglove.SceneUpdate: the walls, the coloured track, the targets
The foxglove.* schemas are Foxglove's official ones, verbatim from @foxglove/schemas
(foxglove_schemas.json), so Foxglove reads the messages made here (pose_in_frame,
log_entry, arena_scene, robot_scene) as its own, and `tdcbim audit` checks them against
the official schemas stored in the file.

What a log may bring is bounded (LIMITS), each limit far above what the project writes
(the largest in docs/results/: a message of 42.6 kB, a schema of 23.1 kB, 31.6 kB of
schemas in a log, an attachment of 1.1 kB, a chunk of 1.06 MB decompressed, 15.3 MB in
a log, 8.5 times its size on disk). `check_sizes` reads the lengths that the records
outside chunks and the chunks' headers carry (a seek past each record), before any
record is read whole or a chunk decompressed; `read_verified` checks the records inside
each chunk as it breaks it up. Past a limit, LogError names it, e.g. `a message of
60,000,062 bytes, over the limit of 16 MiB on a message`.

Imports: every command (the CLI's error mapper, for LogError) and the Snakefile (through
data/audit.py) import this module, and most of them read no log. So it loads no mcap,
numpy or numba at import: each function that needs one imports it.
"""

from __future__ import annotations

import json
import os
import platform
import struct
import subprocess
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tdcbim import __version__
from tdcbim import elementary as el
from tdcbim.constants import TRACK_RGB
from tdcbim.data.files import OutputError, atomic_path

SECOND = 1_000_000_000  # ns
PROFILE = "tdcbim"

# JSON Schemas of a message's fields, for the channels here and those a log adds (data/studies.py)
NUMBER = {"type": "number"}
INTEGERS = {"type": "array", "items": {"type": "integer"}}
NUMBERS = {"type": "array", "items": NUMBER}

_perf6 = {**NUMBERS, "minItems": 6, "maxItems": 6}  # one number per sub-task


def message_schema(title: str, description: str, **props) -> dict[str, Any]:
    """A JSON Schema object whose every property is required and no other is allowed."""
    return {
        "title": title,
        "description": description,
        "type": "object",
        "properties": props,
        "required": list(props),
        "additionalProperties": False,
    }


def _foxglove_schemas() -> dict[str, dict[str, Any]]:
    """Foxglove's official JSON Schemas of the message types we write (foxglove.Log,
    foxglove.PoseInFrame, foxglove.SceneUpdate), as published in @foxglove/schemas and
    kept verbatim in foxglove_schemas.json (tools/foxglove_schemas.py brings them)."""
    return json.loads(Path(__file__).with_name("foxglove_schemas.json").read_text())["schemas"]


def _stamp(ns: int) -> dict[str, int]:
    return {"sec": ns // SECOND, "nsec": ns % SECOND}


def _pose(x: float, y: float, z: float = 0.0, heading: float = 0.0) -> dict[str, Any]:
    """A foxglove.Pose: position (m), heading (rad) as a rotation about z."""
    half = float(heading) / 2  # the project's sin and cos: the C library's differ by CPU (elementary.py)
    orientation = {"x": 0.0, "y": 0.0, "z": el.sin(half), "w": el.cos(half)}
    return {"position": {"x": float(x), "y": float(y), "z": float(z)}, "orientation": orientation}


def _rgba(rgb, a: float = 1.0) -> dict[str, float]:
    return {"r": float(rgb[0]), "g": float(rgb[1]), "b": float(rgb[2]), "a": float(a)}


def pose_in_frame(ns: int, x: float, y: float, heading: float) -> dict[str, Any]:
    """A foxglove.PoseInFrame of the robot at log time `ns`: position (m), heading (rad)
    as a rotation about z."""
    return {"timestamp": _stamp(ns), "frame_id": "arena", "pose": _pose(x, y, heading=heading)}


def log_entry(ns: int, message: str, name: str = "tdcbim") -> dict[str, Any]:
    """A foxglove.Log line at log time `ns` (level INFO), e.g. the name of a traced segment."""
    return {"timestamp": _stamp(ns), "level": 2, "message": message, "name": name, "file": "", "line": 0}


def entity(ns: int, ident: str, metadata: dict[str, str] | None = None, **primitives) -> dict[str, Any]:
    """A foxglove.SceneEntity in the arena's frame, shown until replaced (same id), with the
    given primitives (lines=[...], cylinders=[...], ...) and every other list empty."""
    kinds = ("arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models")
    return {
        "timestamp": _stamp(ns),
        "frame_id": "arena",
        "id": ident,
        "lifetime": {"sec": 0, "nsec": 0},
        "frame_locked": False,
        "metadata": [{"key": k, "value": v} for k, v in (metadata or {}).items()],
        **{k: primitives.get(k, []) for k in kinds},
    }


def _lines(points, rgba, width: float, kind: int = 2) -> dict[str, Any]:
    """A foxglove.LinePrimitive: kind 2 a list of segments (pairs of points), 1 a loop."""
    return {
        "type": kind,
        "pose": _pose(0.0, 0.0),
        "thickness": float(width),
        "scale_invariant": False,
        "points": [{"x": float(p[0]), "y": float(p[1]), "z": 0.0} for p in points],
        "color": rgba,
        "colors": [],
        "indices": [],
    }


def _disk(x: float, y: float, diameter: float, height: float, rgba) -> dict[str, Any]:
    size = {"x": float(diameter), "y": float(diameter), "z": float(height)}
    return {"pose": _pose(x, y, height / 2), "size": size, "bottom_scale": 1.0, "top_scale": 1.0, "color": rgba}


def _text(x: float, y: float, text: str, size: float) -> dict[str, Any]:
    return {
        "pose": _pose(x, y, 0.02),
        "billboard": True,
        "font_size": float(size),
        "scale_invariant": False,
        "color": _rgba((1.0, 1.0, 1.0)),
        "text": text,
    }


def arena_scene(segments, targets, side: float, line_width: float, target_radius: float) -> dict[str, Any]:
    """The arena as a foxglove.SceneUpdate at log time 0: the walls (the square [0, side]^2),
    one line list per track colour (segments: (a, b, colour), points in m), and each
    target disk (targets: centres in m) with its sub-task's number."""
    walls = _lines([(0, 0), (side, 0), (side, side), (0, side)], _rgba((0.8, 0.8, 0.8)), 0.01, kind=1)
    track = [
        _lines([p for a, b, c in segments if c == colour for p in (a, b)], _rgba(rgb), line_width)
        for colour, rgb in TRACK_RGB.items()
    ]
    disks = [_disk(x, y, 2 * target_radius, 0.005, _rgba((1.0, 0.8, 0.0), 0.6)) for x, y in targets]
    labels = [_text(x, y, str(k), 0.05) for k, (x, y) in enumerate(targets, start=1)]
    return {"deletions": [], "entities": [entity(0, "arena", lines=[walls, *track], cylinders=disks, texts=labels)]}


def robot_scene(ns: int, x: float, y: float, heading: float, diameter: float, rgb, metadata) -> dict[str, Any]:
    """The robot at log time `ns` as a foxglove.SceneUpdate: a disk of colour `rgb` (its
    selected expert's) with an arrow along its heading; `metadata` names what it shows."""
    arrow = {
        "pose": _pose(x, y, 0.012, heading),
        "shaft_length": float(diameter) * 0.6,
        "shaft_diameter": float(diameter) * 0.15,
        "head_length": float(diameter) * 0.4,
        "head_diameter": float(diameter) * 0.4,
        "color": _rgba((1.0, 1.0, 1.0)),
    }
    body = _disk(x, y, diameter, 0.01, _rgba(rgb))
    return {"deletions": [], "entities": [entity(ns, "robot", metadata, cylinders=[body], arrows=[arrow])]}


SCHEMAS: dict[str, dict[str, Any]] = {
    s["title"]: s
    for s in (
        message_schema(
            "tdcbim.Generation",
            "One GA generation: every individual's fitness and per-sub-task performance",
            condition={"type": "string"},
            run={"type": "integer"},
            generation={"type": "integer"},
            fitness=NUMBERS,
            performance={"type": "array", "items": _perf6},
            seeds={"type": "array", "items": INTEGERS},
            parent={**INTEGERS, "description": "index of the parent in the previous generation; -1 in the first"},
        ),
        message_schema(
            "tdcbim.BestGenome",
            "The best individual of a generation and its genes",
            generation={"type": "integer"},
            individual={"type": "integer"},
            fitness=NUMBER,
            genome=NUMBERS,
        ),
        message_schema(
            "tdcbim.Reevaluation",
            "The final elite re-evaluated on fresh seeds, one life each",
            generation={"type": "integer"},
            individual={"type": "integer"},
            fitness=NUMBERS,
            performance={"type": "array", "items": _perf6},
            seeds=INTEGERS,
            genome=NUMBERS,
        ),
        message_schema(
            "tdcbim.LearningCurve",
            "One sub-task of one learning test: rewards and trials per window",
            condition={"type": "string"},
            run={"type": "integer"},
            test={"type": "integer"},
            task={"type": "integer", "minimum": 1, "maximum": 6},
            seed={"type": "integer"},
            window={"type": "integer"},
            steps={"type": "integer"},
            rewards=NUMBERS,
            trials=NUMBERS,
            performance=NUMBERS,
        ),
        message_schema(
            "tdcbim.ChildhoodRecord",
            "Per window of a childhood: picks of each expert by dominant colour in view",
            condition={"type": "string"},
            run={"type": "integer"},
            test={"type": "integer"},
            window={"type": "integer"},
            picks={"type": "array", "items": {"type": "array", "items": NUMBERS}},
            td_sum={"type": "array", "items": NUMBERS},
            r_sum={"type": "array", "items": NUMBERS},
        ),
        message_schema(
            "tdcbim.TraceStep",
            "One traced step of one segment (null where a value is undefined)",
            condition={"type": "string"},
            segment={"type": "string"},
            run={"type": "integer"},
            t={"type": "integer", "description": "step of its phase (childhood, or adult learning of the sub-task)"},
            x=NUMBER,
            y=NUMBER,
            heading=NUMBER,
            expert={"type": "integer", "description": "the selected expert, from 0"},
            floor={"type": "integer"},
            view={"type": "integer"},
            td_expert={"type": ["number", "null"]},
            td_selector={"type": ["number", "null"]},
            reward={"type": ["number", "null"]},
            prob=NUMBERS,
            reinforcer=NUMBERS,
        ),
    )
}
SCHEMAS |= _foxglove_schemas()

TOPICS = {
    "/evolution/generation": "tdcbim.Generation",
    "/evolution/best": "tdcbim.BestGenome",
    "/evolution/reevaluation": "tdcbim.Reevaluation",
    "/learning/curve": "tdcbim.LearningCurve",
    "/learning/childhood": "tdcbim.ChildhoodRecord",
    "/trace/step": "tdcbim.TraceStep",
    "/trace/segment": "foxglove.Log",
    "/robot/pose": "foxglove.PoseInFrame",
    "/robot": "foxglove.SceneUpdate",
    "/arena": "foxglove.SceneUpdate",
}


class LogError(ValueError):
    """A log that cannot be read or is not what it should be; the message names the file."""


MiB = 1 << 20
# What one log may bring (bytes), checked before it is decoded (module docstring).
LIMITS = {
    "message": 16 * MiB,  # a message's data
    "schema": 1 * MiB,  # a schema's data
    "schemas": 4 * MiB,  # every schema of the log together (one per id)
    "attachment": 1 * MiB,  # an attachment's data
    "metadata": 1 * MiB,  # a metadata record
    "chunk": 64 * MiB,  # a chunk, decompressed
    "record": 64 * MiB,  # any other record
    "decompressed": 64 * MiB,  # every chunk together, decompressed, beyond EXPANSION times the file's size
}
EXPANSION = 64  # the chunks of a log may decompress to this many times its size on disk (or LIMITS["decompressed"])

_MAGIC = b"\x89MCAP0\r\n"
_OPCODES = {3: "schema", 5: "message", 6: "chunk", 9: "attachment", 12: "metadata"}  # mcap.opcode.Opcode


def _too_big(path, what: str, size: int, limit: str) -> LogError:
    """`<path>: <what> <size> bytes, over the <LIMITS[limit]> limit on <the limit's name>`."""
    return LogError(f"{path}: {what} {size:,} bytes, over the {_bytes(LIMITS[limit])} limit on {_LIMIT_NAMES[limit]}")


def _bytes(bound: int) -> str:
    return f"{bound // MiB} MiB" if bound % MiB == 0 else f"{bound:,}-byte"


_LIMIT_NAMES = {
    "message": "a message",
    "schema": "a schema",
    "schemas": "a log's schemas",
    "attachment": "an attachment",
    "metadata": "a metadata record",
    "chunk": "a chunk (decompressed)",
    "record": "a record",
}
_HOLDS = {
    "message": "a message holds",
    "schema": "a schema holds",
    "attachment": "an attachment holds",
    "metadata": "a metadata record holds",
    "record": "a record holds",
}


def check_sizes(path: str | Path) -> None:
    """Refuse (LogError naming the limit) a log that brings more than LIMITS allows, from
    the lengths its records carry: each record outside chunks (a schema's, a message's,
    an attachment's data, a metadata record, any other), each chunk's decompressed size
    (its header's, and its zstd frame's) and all of them together, and the schemas
    outside chunks. Reads a few bytes per record; a file that is not MCAP, or whose record
    runs past its end, is left to the reader to name (damage, not size)."""
    size = os.path.getsize(path)
    unpacked, schemas = 0, {}
    with open(path, "rb") as fh:
        if fh.read(8) != _MAGIC:
            return
        pos = 8
        while pos + 9 <= size:
            fh.seek(pos)
            opcode, length = struct.unpack("<BQ", fh.read(9))
            if opcode == 2 or pos + 9 + length > size:  # the footer; or a cut or damaged file
                break
            kind = _OPCODES.get(opcode, "record")
            if kind == "chunk":
                unpacked += _check_chunk(path, fh, length)
            elif kind in ("message", "schema", "attachment"):
                data = _data_length(fh, kind, length)
                if data is not None and data > LIMITS[kind]:
                    raise _too_big(path, _HOLDS[kind], data, kind)
                if kind == "schema" and data is not None:
                    fh.seek(pos + 9)
                    schemas[struct.unpack("<H", fh.read(2))[0]] = data
                    if sum(schemas.values()) > LIMITS["schemas"]:
                        raise _too_big(path, f"its first {len(schemas)} schemas hold", sum(schemas.values()), "schemas")
            elif length > LIMITS[kind]:
                raise _too_big(path, _HOLDS[kind], length, kind)
            pos += 9 + length
    if unpacked > max(LIMITS["decompressed"], EXPANSION * size):
        raise LogError(
            f"{path}: its chunks decompress to {unpacked:,} bytes, over the limit on a log's chunks decompressed "
            f"(the {_bytes(LIMITS['decompressed'])} limit, or {EXPANSION} times its {size:,} bytes on disk)"
        )


def _check_chunk(path, fh, length: int) -> int:
    """A chunk's decompressed size (its header's), once it and its zstd frame's are within LIMITS."""
    if length < 8 + 8 + 8 + 4 + 4:
        return 0
    _, _, unpacked, _, n = struct.unpack("<QQQII", fh.read(32))
    if unpacked > LIMITS["chunk"]:
        raise _too_big(path, "a chunk decompresses to", unpacked, "chunk")
    compression = fh.read(min(n, 16))
    if compression == b"zstd" and 32 + n + 8 <= length:
        fh.seek(n - len(compression), 1)
        fh.read(8)  # the length of the compressed records
        declared = _zstd_size(fh.read(18))
        if declared is not None and declared > LIMITS["chunk"]:
            raise _too_big(path, "a chunk's zstd frame decompresses to", declared, "chunk")
    return unpacked


def _zstd_size(head: bytes) -> int | None:
    """The content size a zstd frame's header declares, or None (none, or not a frame)."""
    from mcap.stream_reader import zstandard  # mcap's own, which decompresses the chunks

    if zstandard is None:
        return None
    try:
        declared = zstandard.frame_content_size(head)
    except Exception:  # not a zstd frame: the reader names it
        return None
    return declared if declared >= 0 else None


def _data_length(fh, kind: str, length: int) -> int | None:
    """The length of the data of a message, schema or attachment record (its content at
    the file's position, `length` bytes), read from its fields; None where they do not fit."""
    if kind == "message":  # channel id u16, sequence u32, log time u64, publish time u64, data
        return length - 22
    fixed = 2 if kind == "schema" else 16  # schema: id u16; attachment: log time, create time u64
    used = fixed
    fh.seek(fixed, 1)
    for _ in range(2):  # name, then encoding or media type: u32 length + bytes
        if used + 4 > length:
            return None
        (n,) = struct.unpack("<I", fh.read(4))
        used += 4 + n
        fh.seek(n, 1)
    width = 4 if kind == "schema" else 8
    if used + width > length:
        return None
    return struct.unpack("<I" if width == 4 else "<Q", fh.read(width))[0]


def _check_inner(path, records, schemas: dict[int, int]) -> None:
    """A chunk's records (or one outside chunks) against LIMITS: each message's and schema's
    data, and the schemas so far together (`schemas`: id -> size, updated)."""
    # mcap only where a log is read or written (module docstring, Imports)
    from mcap.records import Message as Record
    from mcap.records import Schema

    for r in records:
        if isinstance(r, Record) and len(r.data) > LIMITS["message"]:
            raise _too_big(path, _HOLDS["message"], len(r.data), "message")
        if isinstance(r, Schema):
            if len(r.data) > LIMITS["schema"]:
                raise _too_big(path, _HOLDS["schema"], len(r.data), "schema")
            schemas[r.id] = len(r.data)
            total = sum(schemas.values())
            if total > LIMITS["schemas"]:
                raise _too_big(path, f"its first {len(schemas)} schemas hold", total, "schemas")


def encode(payload: dict[str, Any]) -> bytes:
    """Compact JSON; floats keep their exact value (repr), NaN and inf are refused."""
    return json.dumps(payload, separators=(",", ":"), allow_nan=False).encode()


def provenance(seed: int) -> dict[str, str]:
    """The `run` metadata: seed, versions and git revision (no clock, no host)."""
    # for the versions a job's log names: numba (about 0.5 s), numpy and mcap stay out of
    # this module's import (module docstring, Imports)
    import mcap
    import numba
    import numpy

    here = Path(__file__).resolve().parent
    try:
        rev = (
            subprocess.run(
                ["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True, timeout=10
            ).stdout.strip()
            or "unknown"
        )
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=here,
            capture_output=True,
            text=True,
            timeout=10,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        rev, dirty = "unknown", ""
    return {
        "seed": str(seed),
        "tdcbim": __version__,
        "git_revision": rev + ("+dirty" if dirty else ""),
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "numba": numba.__version__,
        "mcap": mcap.__version__ if hasattr(mcap, "__version__") else "unknown",
    }


@dataclass
class Message:
    topic: str
    log_time: int  # ns
    payload: dict[str, Any]


def write_log(
    path: str | Path,
    messages: list[Message],
    metadata: dict[str, dict[str, str]],
    attachments: dict[str, tuple[str, bytes]],
    schemas: dict[str, dict[str, Any]] | None = None,
) -> None:
    """Write a complete log atomically. `attachments`: name -> (media type, bytes).
    `schemas`: further channels of this log, topic -> JSON Schema (named by its title),
    registered after SCHEMAS, so a log without them is byte for byte what it was."""
    from mcap.writer import CompressionType, Writer  # mcap only where a log is read or written

    extra = schemas or {}
    with atomic_path(path) as tmp, open(tmp, "wb") as fh:
        w = Writer(fh, compression=CompressionType.ZSTD, enable_data_crcs=True)
        w.start(profile=PROFILE)
        schema_ids = {
            name: w.register_schema(name, "jsonschema", json.dumps(s, sort_keys=True).encode())
            for name, s in (SCHEMAS | {s["title"]: s for s in extra.values()}).items()
        }
        topics = TOPICS | {topic: s["title"] for topic, s in extra.items()}
        channels: dict[str, int] = {}
        for m in messages:
            if m.topic not in channels:
                channels[m.topic] = w.register_channel(m.topic, "json", schema_ids[topics[m.topic]])
            w.add_message(channels[m.topic], log_time=m.log_time, data=encode(m.payload), publish_time=m.log_time)
        for name, data in metadata.items():
            w.add_metadata(name, data)
        for name, (media, data) in attachments.items():
            w.add_attachment(create_time=0, log_time=0, name=name, media_type=media, data=data)
        w.finish()


def _reader(fh, path):
    from mcap.reader import make_reader  # mcap only where a log is read or written

    try:
        return make_reader(fh, validate_crcs=True)
    except Exception as exc:  # mcap raises several kinds for a bad file
        raise LogError(f"{path}: not a readable MCAP file ({exc})") from None


def verify(path: str | Path) -> int:
    """Read every record of a log once, checking the chunk and data-section CRCs; returns
    the number of records. Raises LogError naming the file if it is damaged. A version of
    the file (inode, size, mtime) that passed is not read again in the same process."""
    path = Path(path)
    if not path.is_file():
        raise LogError(f"{path}: no such log file")
    key = (str(path), file_version(path))
    if key not in _VERIFIED:
        check_sizes(path)
        _remember(key, _count_records(key[0]))
    return _VERIFIED[key]


def read_verified(path: str | Path) -> list[tuple[Any, list[Any]]]:
    """Every record of a log in file order, read once: (chunk, its records) for a chunk,
    (None, [record]) for a record outside chunks. The pass checks the CRCs as `verify`
    does, and the file's version then counts as verified; first, what the log brings
    against LIMITS (check_sizes, then each chunk's records as it is broken up). A damaged
    log raises what `verify` raises, or else what mcap raised."""
    # mcap only where a log is read or written
    from mcap.records import Chunk
    from mcap.stream_reader import StreamReader, breakup_chunk

    path = Path(path)
    if not path.is_file():
        raise LogError(f"{path}: no such log file")
    check_sizes(path)
    key, out, schemas = (str(path), file_version(path)), [], {}
    try:
        with open(path, "rb") as fh:
            for rec in StreamReader(fh, skip_magic=False, emit_chunks=True, validate_crcs=True).records:
                out.append((rec, breakup_chunk(rec, validate_crc=True)) if isinstance(rec, Chunk) else (None, [rec]))
                _check_inner(path, out[-1][1], schemas)
    except LogError:
        raise
    except Exception:
        verify(path)  # the damage named as verify names it
        raise
    _remember(key, sum(len(records) for _, records in out))
    return out


def file_version(path: str | Path) -> tuple[int, int, int]:
    """A version of a file (inode, size, mtime in ns): what per-process caches of a log's
    contents are keyed by, so that a changed or replaced file is read again."""
    st = Path(path).stat()
    return (st.st_ino, st.st_size, st.st_mtime_ns)


# (path, file version) -> records, of the versions whose CRCs passed in this process
_VERIFIED: dict[tuple[str, tuple], int] = {}


def _remember(key: tuple[str, tuple], records: int) -> None:
    if len(_VERIFIED) >= 4096:
        del _VERIFIED[next(iter(_VERIFIED))]  # the oldest
    _VERIFIED[key] = records


def _count_records(path: str) -> int:
    from mcap.stream_reader import StreamReader  # mcap only where a log is read or written

    n = 0
    with open(path, "rb") as fh:
        try:
            for _ in StreamReader(fh, skip_magic=False, validate_crcs=True).records:
                n += 1
        except Exception as exc:  # truncation, bad CRC, garbage: mcap raises several kinds
            raise LogError(f"{path}: damaged log ({type(exc).__name__}: {exc})") from None
    return n


# The messages of the last log that passed audit.audit_log, decoded there, for the read
# that follows it (provenance.read_log: the audit, then the read): ((path, file version), messages)
_kept: list = [None]


def keep_decoded(path: str | Path, version: tuple, messages: list[Message] | None) -> None:
    """Keep `messages`, those of `path` at `version`, for its next read_messages (one log
    at a time: the last kept goes)."""
    _kept[0] = None if messages is None else ((str(path), version), messages)


def read_messages(path: str | Path, topics: list[str] | None = None) -> Iterator[Message]:
    """Every message of a log, decoded, in log-time order, once the whole file has
    passed `verify` (so a damaged log yields nothing, not its first part). Those that
    audit.audit_log kept for this version of the file are taken, not read again."""
    path = Path(path)
    verify(path)
    kept = _kept[0]
    if kept is not None and kept[0] == (str(path), file_version(path)):
        _kept[0] = None  # the caller's now: not handed out twice
        wanted = None if topics is None else {topics} if isinstance(topics, str) else set(topics)
        yield from (m for m in kept[1] if wanted is None or m.topic in wanted)
        return
    with open(path, "rb") as fh:
        reader = _reader(fh, path)
        try:
            for _, channel, msg in reader.iter_messages(topics=topics, log_time_order=True):
                yield Message(channel.topic, msg.log_time, json.loads(msg.data))
        except LogError:
            raise
        except Exception as exc:
            raise LogError(f"{path}: damaged log ({type(exc).__name__}: {exc})") from None


def read_metadata(path: str | Path) -> dict[str, dict[str, str]]:
    """The metadata records of a log (name -> record), once its sizes are within LIMITS."""
    check_sizes(path)
    with open(path, "rb") as fh:
        try:
            return {m.name: dict(m.metadata) for m in _reader(fh, path).iter_metadata()}
        except LogError:
            raise
        except Exception as exc:
            raise LogError(f"{path}: damaged log ({type(exc).__name__}: {exc})") from None


__all__ = [
    "INTEGERS",
    "LIMITS",
    "LogError",
    "Message",
    "NUMBER",
    "NUMBERS",
    "OutputError",
    "SCHEMAS",
    "SECOND",
    "TOPICS",
    "arena_scene",
    "check_sizes",
    "file_version",
    "keep_decoded",
    "log_entry",
    "message_schema",
    "pose_in_frame",
    "provenance",
    "read_messages",
    "read_metadata",
    "read_verified",
    "robot_scene",
    "verify",
    "write_log",
]

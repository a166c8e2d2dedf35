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
    /trace/steps             tdcbim.TraceChunk: traced steps in arrays (pose, picked
                             expert, selector probabilities, colours, rewards, TD errors)
    /robot/pose              foxglove.PoseInFrame: the robot, one message per traced step
    /arena                   foxglove.SceneUpdate: the coloured track and the targets
Foxglove's well-known schemas are written as JSON Schema with the fields we use, and
their messages are made here (pose_in_frame, scene_update), so Foxglove draws the arena
and the robot from a trace log.
"""

from __future__ import annotations

import json
import platform
import subprocess
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tdcbim.constants import TRACK_RGB
from tdcbim.data.files import OutputError, atomic_path

SECOND = 1_000_000_000  # ns
PROFILE = "tdcbim"

_num = {"type": "number"}
_ints = {"type": "array", "items": {"type": "integer"}}
_nums = {"type": "array", "items": _num}

_perf6 = {**_nums, "minItems": 6, "maxItems": 6}  # one number per sub-task
_opt_nums = {"type": "array", "items": {"type": ["number", "null"]}}


def _record(title: str, description: str, **props) -> dict[str, Any]:
    """A JSON Schema object whose every property is required and no other is allowed."""
    return {
        "title": title,
        "description": description,
        "type": "object",
        "properties": props,
        "required": list(props),
        "additionalProperties": False,
    }


def _obj(**props) -> dict[str, Any]:
    return {"type": "object", "properties": props, "required": list(props)}


_time = _obj(sec={"type": "integer", "minimum": 0}, nsec={"type": "integer", "minimum": 0, "maximum": 999_999_999})
_vec3 = _obj(x=_num, y=_num, z=_num)
_pose = _obj(position=_vec3, orientation=_obj(x=_num, y=_num, z=_num, w=_num))
_colour = _obj(r=_num, g=_num, b=_num, a=_num)


def _foxglove_pose() -> dict[str, Any]:
    """Foxglove's well-known PoseInFrame (the fields we write), so Foxglove shows the robot."""
    return {
        "title": "foxglove.PoseInFrame",
        "description": "A timestamped pose in a reference frame",
        **_obj(timestamp=_time, frame_id={"type": "string"}, pose=_pose),
    }


def _foxglove_scene() -> dict[str, Any]:
    """Foxglove's well-known SceneUpdate, restricted to the primitives we draw (line
    lists for the track, cylinders for the targets)."""
    line = _obj(
        type={"type": "integer"},
        pose=_pose,
        thickness=_num,
        scale_invariant={"type": "boolean"},
        points={"type": "array", "items": _vec3},
        color=_colour,
        colors={"type": "array", "items": _colour},
        indices={"type": "array", "items": {"type": "integer"}},
    )
    cylinder = _obj(pose=_pose, size=_vec3, bottom_scale=_num, top_scale=_num, color=_colour)
    entity = _obj(
        timestamp=_time,
        frame_id={"type": "string"},
        id={"type": "string"},
        lifetime=_time,
        frame_locked={"type": "boolean"},
        lines={"type": "array", "items": line},
        cylinders={"type": "array", "items": cylinder},
    )
    return {
        "title": "foxglove.SceneUpdate",
        "description": "The arena: track lines and target disks",
        **_obj(deletions={"type": "array", "items": {"type": "object"}}, entities={"type": "array", "items": entity}),
    }


def pose_in_frame(ns: int, x: float, y: float, heading: float) -> dict[str, Any]:
    """A foxglove.PoseInFrame of the robot at log time `ns`: position (m), heading (rad)
    as a rotation about z."""
    return {
        "timestamp": {"sec": ns // SECOND, "nsec": ns % SECOND},
        "frame_id": "arena",
        "pose": {
            "position": {"x": x, "y": y, "z": 0.0},
            "orientation": {"x": 0.0, "y": 0.0, "z": float(np.sin(heading / 2)), "w": float(np.cos(heading / 2))},
        },
    }


def scene_update(segments, targets, line_width: float, target_radius: float) -> dict[str, Any]:
    """The arena as a foxglove.SceneUpdate: one line list per track colour (segments:
    (a, b, colour) with a, b points in m), a cylinder per target (targets: centres in m)."""
    ident = {"position": {"x": 0.0, "y": 0.0, "z": 0.0}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}}
    zero = {"sec": 0, "nsec": 0}
    lines = []
    for colour, (r, g, b) in TRACK_RGB.items():
        pts = [{"x": float(p[0]), "y": float(p[1]), "z": 0.0} for a, b_, c in segments if c == colour for p in (a, b_)]
        lines.append(
            {
                "type": 2,
                "pose": ident,
                "thickness": line_width,
                "scale_invariant": False,
                "points": pts,
                "color": {"r": r, "g": g, "b": b, "a": 1.0},
                "colors": [],
                "indices": [],
            }
        )
    d = 2 * target_radius
    cylinders = [
        {
            "pose": {"position": {"x": tx, "y": ty, "z": 0.0}, "orientation": ident["orientation"]},
            "size": {"x": d, "y": d, "z": 0.005},
            "bottom_scale": 1.0,
            "top_scale": 1.0,
            "color": {"r": 1.0, "g": 0.8, "b": 0.0, "a": 0.6},
        }
        for tx, ty in targets
    ]
    entity = {
        "timestamp": zero,
        "frame_id": "arena",
        "id": "arena",
        "lifetime": zero,
        "frame_locked": True,
        "lines": lines,
        "cylinders": cylinders,
    }
    return {"deletions": [], "entities": [entity]}


SCHEMAS: dict[str, dict[str, Any]] = {
    s["title"]: s
    for s in (
        _record(
            "tdcbim.Generation",
            "One GA generation: every individual's fitness and per-sub-task performance",
            condition={"type": "string"},
            run={"type": "integer"},
            generation={"type": "integer"},
            fitness=_nums,
            performance={"type": "array", "items": _perf6},
            seeds={"type": "array", "items": _ints},
            parent={**_ints, "description": "index of the parent in the previous generation; -1 in the first"},
        ),
        _record(
            "tdcbim.BestGenome",
            "The best individual of a generation and its genes",
            generation={"type": "integer"},
            individual={"type": "integer"},
            fitness=_num,
            genome=_nums,
        ),
        _record(
            "tdcbim.Reevaluation",
            "The final elite re-evaluated on fresh seeds, one life each",
            generation={"type": "integer"},
            individual={"type": "integer"},
            fitness=_nums,
            performance={"type": "array", "items": _perf6},
            seeds=_ints,
            genome=_nums,
        ),
        _record(
            "tdcbim.LearningCurve",
            "One sub-task of one learning test: rewards and trials per window",
            condition={"type": "string"},
            run={"type": "integer"},
            test={"type": "integer"},
            task={"type": "integer", "minimum": 1, "maximum": 6},
            seed={"type": "integer"},
            window={"type": "integer"},
            steps={"type": "integer"},
            rewards=_nums,
            trials=_nums,
            performance=_nums,
        ),
        _record(
            "tdcbim.ChildhoodRecord",
            "Per window of a childhood: picks of each expert by dominant colour in view",
            condition={"type": "string"},
            run={"type": "integer"},
            test={"type": "integer"},
            window={"type": "integer"},
            picks={"type": "array", "items": {"type": "array", "items": _nums}},
            td_sum={"type": "array", "items": _nums},
            r_sum={"type": "array", "items": _nums},
        ),
        _record(
            "tdcbim.TraceChunk",
            "Consecutive traced steps of one segment (arrays; null where undefined)",
            condition={"type": "string"},
            segment={"type": "string"},
            run={"type": "integer"},
            t=_ints,
            x=_nums,
            y=_nums,
            heading=_nums,
            expert=_ints,
            floor=_ints,
            view=_ints,
            td_expert=_opt_nums,
            td_selector=_opt_nums,
            reward=_opt_nums,
            prob={"type": "array", "items": _nums},
            reinforcer={"type": "array", "items": _nums},
        ),
        _foxglove_pose(),
        _foxglove_scene(),
    )
}

TOPICS = {
    "/evolution/generation": "tdcbim.Generation",
    "/evolution/best": "tdcbim.BestGenome",
    "/evolution/reevaluation": "tdcbim.Reevaluation",
    "/learning/curve": "tdcbim.LearningCurve",
    "/learning/childhood": "tdcbim.ChildhoodRecord",
    "/trace/steps": "tdcbim.TraceChunk",
    "/robot/pose": "foxglove.PoseInFrame",
    "/arena": "foxglove.SceneUpdate",
}


class LogError(ValueError):
    """A log that cannot be read or is not what it should be; the message names the file."""


def encode(payload: dict[str, Any]) -> bytes:
    """Compact JSON; floats keep their exact value (repr), NaN and inf are refused."""
    return json.dumps(payload, separators=(",", ":"), allow_nan=False).encode()


def provenance(seed: int) -> dict[str, str]:
    """The `run` metadata: seed, versions and git revision (no clock, no host)."""
    import mcap
    import numba
    import numpy

    from tdcbim import __version__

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
    from mcap.writer import CompressionType, Writer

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
    from mcap.reader import make_reader

    try:
        return make_reader(fh, validate_crcs=True)
    except Exception as exc:  # mcap raises several kinds for a bad file
        raise LogError(f"{path}: not a readable MCAP file ({exc})") from None


def verify(path: str | Path) -> int:
    """Read every record of a log once, checking the chunk and data-section CRCs; returns
    the number of records. Raises LogError naming the file if it is damaged."""
    from mcap.stream_reader import StreamReader

    path = Path(path)
    if not path.is_file():
        raise LogError(f"{path}: no such log file")
    n = 0
    with open(path, "rb") as fh:
        try:
            for _ in StreamReader(fh, skip_magic=False, validate_crcs=True).records:
                n += 1
        except Exception as exc:  # truncation, bad CRC, garbage: mcap raises several kinds
            raise LogError(f"{path}: damaged log ({type(exc).__name__}: {exc})") from None
    return n


def read_messages(path: str | Path, topics: list[str] | None = None) -> Iterator[Message]:
    """Every message of a log, decoded, in log-time order, once the whole file has
    passed `verify` (so a damaged log yields nothing, not its first part)."""
    path = Path(path)
    verify(path)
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
    with open(path, "rb") as fh:
        try:
            return {m.name: dict(m.metadata) for m in _reader(fh, path).iter_metadata()}
        except LogError:
            raise
        except Exception as exc:
            raise LogError(f"{path}: damaged log ({type(exc).__name__}: {exc})") from None


__all__ = [
    "LogError",
    "Message",
    "OutputError",
    "SCHEMAS",
    "SECOND",
    "TOPICS",
    "pose_in_frame",
    "provenance",
    "read_messages",
    "read_metadata",
    "scene_update",
    "verify",
    "write_log",
]

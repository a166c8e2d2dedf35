"""Does a log hold what its config says? The numbers a job's log holds that follow from
its config alone, compared with those it holds.

A job writes its log from its config and its job (kind, condition, run) only: the seeds
of every life follow from `experiment.seed` and the spawn keys, the sizes from the
genome's and the protocol's, the step counts from the protocol. The experiments layer
says what they are (experiments/expected.py gives a `Contents`); `check_contents`
compares, at every read of a log (provenance.read_log), so a log whose metadata and
config attachment were edited to another config's is refused by its own numbers.

    Contents.messages   topic -> one entry per message of that topic, in log-time order:
                        field -> the value it must hold, or a Shape (a nested list of
                        those lengths). A topic the log holds that is not named is refused.
    Contents.metadata   key -> the value the `run` metadata record must hold
    Contents.sources    the keys the `run` metadata record must hold, whatever their value:
                        a log made from an evolution log names it (evolution_log,
                        evolution_sha256), but for the published logs made before it was
                        recorded (BEFORE_EVOLUTION_SHA256, by sha256)

What it cannot see: the numbers a life's simulation gives (fitness, rewards, poses),
short of living the life again. See docs/provenance-checks.md.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from tdcbim.data.files import sha256_file
from tdcbim.data.logs import LogError, Message

# The published logs made from an evolution log before its sha256 was recorded, by their
# own sha256 (docs/results/ is never rewritten): the default scale's first learning tests
# and trace, docs/results/default_view/. Any other log made from one names it.
BEFORE_EVOLUTION_SHA256 = frozenset(
    {
        "aa24785b716005821edb4b2e8e49b625762599a97b23a2277c2901ede674d22f",  # default_view/learning/experts/run0.mcap
        "643cefcb273b63b18ae39b90adf5d0571126bac1742172d281d7b7bb4c08abba",  # default_view/learning/experts/run1.mcap
        "7877ec0531375d2e3519e865a2a6b3ae62f0fde72f9a7afc8090ec7494d8205a",  # default_view/learning/experts/run2.mcap
        "0c20b6d72fc0396107b8a3583412884bcb09d23d08078e119d3a8a45c7fdc8a2",  # default_view/learning/experts/run3.mcap
        "e996862fab8e8a695a28380589f9396760ddcc0981cd21b5cbba0d59fcca7cb0",  # default_view/learning/experts/run4.mcap
        "6460aa3e4adb53ca12ed4af0e5e8f1ec56100aa62a73cf9676522db10784e6f7",  # default_view/learning/reinforcers/run0
        "f2c326bcc583c25ff5a659888ed6e87771286f4535f97374566a0b694c6f0bb0",  # default_view/learning/reinforcers/run1
        "892a39ee08064c2fc41c1e4ebab40f178969002a374c32069ad3072da8ca7a45",  # default_view/learning/reinforcers/run2
        "ebf3054c027be661eec809b836345d989abadc01ddf2734329829d1bac628344",  # default_view/learning/reinforcers/run3
        "9c43bfce8c0d9b39e624809b60e3a60ead3ef367b5c631c74577b4619f07fa24",  # default_view/learning/reinforcers/run4
        "53a7b68b072697c145e3c9d3d86dba4e3adcee8126195627cc32ff89e88a9dd7",  # default_view/traces/reinforcers.mcap
    }
)


@dataclass(frozen=True)
class Shape:
    """A nested list of these lengths, e.g. Shape((20, 6)): 20 lists of 6 numbers."""

    dims: tuple[int, ...]


@dataclass(frozen=True)
class Contents:
    """What a log made under its config holds (see the module docstring)."""

    messages: dict[str, list[dict[str, Any]]]
    metadata: dict[str, str] = field(default_factory=dict)
    sources: tuple[str, ...] = ()


def shape(value: Any, depth: int) -> tuple[int, ...] | None:
    """The lengths of a nested list `depth` levels down, or None if it is not one (ragged)."""
    dims, level = [], [value]
    for _ in range(depth):
        if not all(isinstance(v, list) for v in level) or len({len(v) for v in level}) > 1:
            return None
        dims.append(len(level[0]) if level else 0)
        level = [x for v in level for x in v]
    return tuple(dims)


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _first_difference(held: Any, value: Any, where: str = "") -> tuple[str, Any, Any]:
    """(index path, held, value) of the first element where two nested lists differ."""
    if isinstance(held, list) and isinstance(value, list) and len(held) == len(value):
        for k, (a, b) in enumerate(zip(held, value)):
            if a != b:
                return _first_difference(a, b, f"{where}[{k}]")
    return where, held, value


def check_contents(path, meta: dict[str, str], messages: list[Message], want: Contents | None, topics=None) -> None:
    """LogError naming the first field of `messages` (those of `topics`, if given) or of
    `meta` that is not what `want` says; `want` None: no job writes such a log."""
    if want is None:
        raise LogError(f"{path}: no {meta['kind']} job writes a log of {meta['condition']} run {meta['run']}")
    for key, value in want.metadata.items():
        if meta.get(key) != value:
            raise LogError(f"{path}: its metadata says {key} {meta.get(key)!r}, its config gives {value!r}")
    missing = [key for key in want.sources if key not in meta]
    if missing and sha256_file(path) not in BEFORE_EVOLUTION_SHA256:
        raise LogError(
            f"{path}: its metadata names no {missing[0]} (of the evolution log it was made from, which every "
            f"{meta['kind']} log of {meta['condition']} names); re-run it"
        )
    unknown = sorted({m.topic for m in messages} - set(want.messages))
    if unknown:
        raise LogError(f"{path}: holds {unknown[0]} messages, which its job does not write")
    for topic, expected in want.messages.items():
        if topics is not None and topic not in topics:
            continue
        got = [m.payload for m in messages if m.topic == topic]
        if len(got) != len(expected):
            raise LogError(f"{path}: holds {len(got)} {topic} messages, its config gives {len(expected)}")
        for i, (payload, fields) in enumerate(zip(got, expected)):
            problem = _mismatch(payload, fields)
            if problem:
                raise LogError(f"{path}: {topic} message {i}: {problem}")


def _mismatch(payload: dict[str, Any], fields: dict[str, Any]) -> str | None:
    """The first field of a message that is not what `fields` says, in words; or None."""
    for key, value in fields.items():
        held = payload.get(key)
        if isinstance(value, Shape):
            found = shape(held, len(value.dims))
            if found != value.dims:
                said = "is not a nested list of one length per level" if found is None else f"has shape {found}"
                return f"{key} {said}, its config gives shape {value.dims}"
        elif held != value:
            where, a, b = _first_difference(held, value)
            return f"{key}{where} is {_short(a)}, its config gives {_short(b)}"
    return None

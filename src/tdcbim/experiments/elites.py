"""The elites of evolution logs, as the jobs that start from one read them.

    elite        the final elite's genome of one log, its mean re-evaluated fitness and the
                 log's metadata
    best_elite   the elite that re-evaluated best among a condition's logs (the traces')
    bests        each generation's best genome of one log, as /evolution/best logs it (the
                 best curve's)
    source       what a log made from an evolution log says of it in its metadata

Each log is read by provenance.read_log: audited, of the job asked for, made with the
config given, and holding what that job's log holds (expected.py).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tdcbim.config import Config
from tdcbim.data.files import sha256_file
from tdcbim.data.logs import LogError
from tdcbim.data.provenance import read_log
from tdcbim.experiments.expected import SOURCE, expected


def _read(log, cfg: Config | None, condition: str | None, run: int | None, config_name: str, topics: list[str]):
    """(run metadata, messages of `topics`) of an evolution log, read by provenance.read_log."""
    return read_log(log, "evolve", cfg, config_name, condition=condition, run=run, topics=topics, expect=expected)


def elite(
    log: str | Path,
    cfg: Config | None = None,
    condition: str | None = None,
    run: int | None = None,
    config_name: str = "the config given",
) -> tuple[np.ndarray, float, dict[str, str]]:
    """The final elite's genome of an evolution log, its mean re-evaluated fitness and the
    log's metadata; the log read by provenance.read_log (of `condition` and `run`, made
    with `cfg`, where given)."""
    meta, messages = _read(log, cfg, condition, run, config_name, ["/evolution/reevaluation"])
    for m in messages:
        return np.array(m.payload["genome"], dtype=np.float64), float(np.mean(m.payload["fitness"])), meta
    raise LogError(f"{log}: incomplete evolution log (no /evolution/reevaluation message)")


def best_elite(
    logs: list[str | Path],
    cfg: Config | None = None,
    condition: str | None = None,
    config_name: str = "the config given",
) -> tuple[Path, np.ndarray, float, int]:
    """(log, genome, mean re-evaluated fitness, run) of the final elite that re-evaluated
    best among evolution logs of one condition (the first of equal fitness, in the order
    given), each read by provenance.read_log (of `condition` and made with `cfg`, where
    given); logs of two conditions, or two logs of one run, are refused."""
    logs = [Path(p) for p in logs]
    elites = [elite(p, cfg, condition, config_name=config_name) for p in logs]
    keys = [(meta["condition"], int(meta["run"])) for _, _, meta in elites]
    for i, (c, r) in enumerate(keys):
        if c != keys[0][0]:
            raise LogError(f"{logs[i]}: is a log of {c}, {logs[0]} of {keys[0][0]}")
        if (c, r) in keys[:i]:
            raise LogError(f"{logs[i]}: is {c} run {r}, as is {logs[keys.index((c, r))]}")
    runs = [r for _, r in keys]
    best = int(np.argmax([f for _, f, _ in elites]))
    return logs[best], elites[best][0], elites[best][1], runs[best]


def bests(
    log: str | Path,
    cfg: Config | None = None,
    condition: str | None = None,
    run: int | None = None,
    config_name: str = "the config given",
) -> dict[int, dict]:
    """generation -> its /evolution/best payload (generation, individual, fitness, genome)
    of a complete evolution log, read by provenance.read_log (of `condition` and `run`,
    made with `cfg`, where given)."""
    _, messages = _read(log, cfg, condition, run, config_name, ["/evolution/best", "/evolution/reevaluation"])
    if not any(m.topic == "/evolution/reevaluation" for m in messages):
        raise LogError(f"{log}: incomplete evolution log (no /evolution/reevaluation message)")
    return {m.payload["generation"]: m.payload for m in messages if m.topic == "/evolution/best"}


def source(log: str | Path) -> dict[str, str]:
    """The metadata (SOURCE) naming the evolution log a log is made from: its file name
    and sha256, which the audit checks."""
    name, sha = SOURCE
    return {name: Path(log).name, sha: sha256_file(log)}

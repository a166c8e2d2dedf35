"""One way to run a resumable, logged job: progress, fingerprint, checkpoint, atomic log.

A job is `total` units of work done in order (a GA generation, a learning test, a
composition life, a baseline's sub-task). `Resumable` holds its state: the messages so
far, the units done and whatever else the job must carry from one unit to the next (the
GA's next population). After each unit, `record` adds its messages, saves the state as a
checkpoint (`.<log name>.ckpt.json` beside the log, written atomically, with a checksum)
and prints a progress line. Started again with the same arguments, a job finds its
checkpoint and goes on after its last unit; a checkpoint of another job or config (its
`fingerprint`), or whose checksum does not hold, is said so on stderr and ignored, never
trusted. `finish` writes the log atomically under its final name and removes the
checkpoint: a log that exists is complete.

Every log's `run` metadata names its job (kind, condition, run, and what the job adds)
and the fingerprint of the config sections its stage reads (data/provenance.py); its
`config.yaml` attachment holds those sections.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any, TextIO

import yaml

from tdcbim import __version__
from tdcbim.config import Config
from tdcbim.data.files import write_text
from tdcbim.data.logs import Message, provenance, write_log
from tdcbim.experiments.progress import Progress


def checkpoint_path(out: Path) -> Path:
    """Where the checkpoint of the job writing `out` lies."""
    out = Path(out)
    return out.with_name(f".{out.name}.ckpt.json")


def fingerprint(cfg: Config, **job: Any) -> str:
    """What a checkpoint must have been made with: the config sections of the job's stage
    (job['kind']), the job's own arguments and the package's version."""
    text = json.dumps({"config": cfg.stage_dict(job["kind"]), "job": job, "tdcbim": __version__}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()


def write_job_log(out: str | Path, messages: list[dict], cfg: Config, schemas: dict | None = None, **meta: str) -> None:
    """The log of a job (`meta`: kind, condition, run and what the job adds) with the
    config sections its stage reads as the `config.yaml` attachment (`schemas`: further
    channels, as logs.write_log takes them), written atomically."""
    msgs = [Message(m["topic"], m["log_time"], m["payload"]) for m in messages]
    run_meta = {"run": provenance(cfg.experiment.seed) | meta | {"fingerprint": cfg.fingerprint(meta["kind"])}}
    config_yaml = yaml.safe_dump(cfg.stage_dict(meta["kind"]), sort_keys=True).encode()
    write_log(out, msgs, run_meta, {"config.yaml": ("application/yaml", config_yaml)}, schemas)


def _checksum(state: dict) -> str:
    body = {k: v for k, v in state.items() if k != "checksum"}
    return hashlib.sha256(json.dumps(body, sort_keys=True, allow_nan=False).encode()).hexdigest()


def save_checkpoint(ckpt: Path, state: dict) -> None:
    """The state with its checksum, written atomically to `ckpt`."""
    state["checksum"] = _checksum(state)
    write_text(ckpt, json.dumps(state, allow_nan=False))


def load_checkpoint(ckpt: Path, fingerprint: str, bar: Progress) -> dict | None:
    """The state saved at `ckpt` if it holds and is of `fingerprint`; else None, and why
    on `bar`."""
    if not ckpt.is_file():
        return None
    try:
        state = json.loads(ckpt.read_text())
        if not isinstance(state, dict):
            raise ValueError("not a JSON object")
    except (OSError, ValueError, RecursionError) as exc:
        bar.say(f"ignoring unreadable checkpoint {ckpt} ({exc}); starting over")
        return None
    if state.get("checksum") != _checksum(state):
        bar.say(f"ignoring checkpoint {ckpt}: its checksum does not hold (edited or damaged); starting over")
        return None
    if state.get("fingerprint") != fingerprint:
        bar.say(f"ignoring checkpoint {ckpt}: it was made with another config or job; starting over")
        return None
    return state


class Resumable:
    """The state of one job writing the log `out`, `total` units of `unit` long, from its
    checkpoint if it has one of this `fingerprint`, else fresh: no unit done, no message,
    and `fresh()`'s entries (called only then). `counter` names the state's count of
    units done (an evolution's is 'generation'). A context manager: leaving it ends the
    progress bar, whether the job finished or not."""

    def __init__(
        self,
        out: str | Path,
        fingerprint: str,
        label: str,
        total: int,
        unit: str,
        progress: TextIO | None,
        fresh: Callable[[], dict] | None = None,
        counter: str = "done",
    ):
        self.out, self.total, self.counter = Path(out), total, counter
        self.ckpt = checkpoint_path(self.out)
        self.bar = Progress(label, total, progress)
        state = load_checkpoint(self.ckpt, fingerprint, self.bar)
        if state is None:
            state = {"fingerprint": fingerprint, counter: 0, "messages": []} | (fresh() if fresh else {})
        elif state[counter]:
            self.bar.say(f"resuming after {unit} {state[counter]}/{total} from {self.ckpt}")
        self.state = state

    def __enter__(self) -> Resumable:
        return self

    def __exit__(self, *exc) -> None:
        self.bar.close()

    @property
    def done(self) -> int:
        """Units done."""
        return self.state[self.counter]

    @property
    def messages(self) -> list[dict]:
        return self.state["messages"]

    def todo(self) -> range:
        """The units left, in order."""
        return range(self.done, self.total)

    def record(self, messages: list[dict], summary: str, steps: int, **state: Any) -> None:
        """One more unit done: its messages and `state` (entries the next unit needs) kept,
        the checkpoint saved, a progress line (`summary`; `steps`: its agent steps)."""
        self.state["messages"] += messages
        self.state.update(state)
        self.state[self.counter] += 1
        save_checkpoint(self.ckpt, self.state)
        self.bar.step(self.done, summary, steps)

    def finish(
        self, cfg: Config, messages: list[dict] | None = None, schemas: dict | None = None, said: str = "", **meta: str
    ) -> Path:
        """Write the log (`messages`, by default those recorded; `meta` as write_job_log
        takes it), remove the checkpoint and say so (after `said`, if given)."""
        write_job_log(self.out, self.messages if messages is None else messages, cfg, schemas, **meta)
        self.ckpt.unlink(missing_ok=True)
        self.bar.say(f"done: {said}wrote {self.out}")
        return self.out

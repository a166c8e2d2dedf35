"""Helpers shared by the test files: the repository root, a tiny config, the `tdcbim`
command in this process (`run_cli`) or as a subprocess (`tdcbim`, for the few smoke tests
that need a process of its own), a job killed once its checkpoint shows progress, the
third-party packages the code imports, state objects compared bit for bit, and a log
written again with edits (a crafted log)."""

import ast
import contextlib
import io
import json
import os
import shutil
import signal
import subprocess
import sys
import time
import warnings
from pathlib import Path
from typing import NamedTuple

import numpy as np
import pandas as pd
from matplotlib import image

from tdcbim.cli import main
from tdcbim.constants import TASK_IDS

ROOT = Path(__file__).resolve().parents[1]
TINY = {
    "life": {"childhood_steps": 3000, "adult_steps": 600},
    "evolution": {"generations": 3, "population": 4, "parents": 2, "reevaluations": 2, "childhood_seeds": 1},
    "learning_test": {"repeats": 2, "steps": 1200, "window": 300},
    "trace": {"childhood_steps": 500, "adult_steps": 150},
    "experiment": {"runs": 2, "seed": 11},
}


def third_party_imports() -> dict[str, set[str]]:
    """Each third-party module that src/tdcbim imports, at the top or inside a function
    (top-level name -> the files, relative to src/tdcbim, that import it)."""
    found: dict[str, set[str]] = {}
    for path in sorted((ROOT / "src/tdcbim").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names = [a.name.split(".")[0] for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names = [node.module.split(".")[0]]
            else:
                continue
            for name in names:
                if name not in sys.stdlib_module_names and name not in ("tdcbim", "__future__"):
                    found.setdefault(name, set()).add(path.relative_to(ROOT / "src/tdcbim").as_posix())
    return found


def assert_same_bits(a, b, name=""):
    """Every array of a and b (a state object of model/state.py, a NamedTuple of arrays,
    or an array) is the same, bit for bit: shape, dtype and bytes."""
    if isinstance(a, tuple):
        for f in a._fields:
            assert_same_bits(getattr(a, f), getattr(b, f), f"{name}{type(a).__name__}.{f}")
        return
    assert a.shape == b.shape and a.dtype == b.dtype, name
    assert a.tobytes() == b.tobytes(), f"{name}: {np.flatnonzero(a.ravel() != b.ravel())[:5]} differ"


def copy_workflow(folder):
    """A copy of the workflow in `folder`: the Snakefile, workflow/ (its rules, schemas and
    profiles, and the standard layout's Snakefile), profiles/ and config/."""
    shutil.copy(ROOT / "Snakefile", folder / "Snakefile")
    for name in ("workflow", "profiles", "config"):
        shutil.copytree(ROOT / name, folder / name, symlinks=True)
    return folder


def tdcbim(*args, **kw):
    """Run `python -m tdcbim ARGS`; returns the CompletedProcess (text)."""
    return subprocess.run([sys.executable, "-m", "tdcbim", *map(str, args)], capture_output=True, text=True, **kw)


class Ran(NamedTuple):
    """What `tdcbim ARGS` did: its exit status and what it printed (as a CompletedProcess names them)."""

    returncode: int
    stdout: str
    stderr: str


# a fresh interpreter's warning filters (python -W unset), so a warning the command gives
# is on its stderr here as it would be in a process of its own
_PYTHON_WARNINGS = [
    ("default", DeprecationWarning, "__main__"),
    ("ignore", DeprecationWarning, None),
    ("ignore", PendingDeprecationWarning, None),
    ("ignore", ImportWarning, None),
    ("ignore", ResourceWarning, None),
]


def _show_warning(message, category, filename, lineno, file=None, line=None):
    sys.stderr.write(warnings.formatwarning(message, category, filename, lineno, line))


def run_cli(*args, cwd=None) -> Ran:
    """`tdcbim ARGS` in this process, through `tdcbim.cli.main` (in `cwd` if given): its
    exit status (a SystemExit's code, or what main returns), stdout and stderr."""
    out, err = io.StringIO(), io.StringIO()
    with (
        contextlib.redirect_stdout(out),
        contextlib.redirect_stderr(err),
        contextlib.chdir(cwd or os.getcwd()),
        warnings.catch_warnings(),
    ):
        warnings.resetwarnings()
        for action, category, module in _PYTHON_WARNINGS:
            warnings.filterwarnings(action, category=category, module=module or "", append=True)
        warnings.showwarning = _show_warning
        try:
            code = main([str(a) for a in args])
        except SystemExit as exc:
            code = exc.code
    if isinstance(code, str):  # sys.exit("text"): the text on stderr, status 1
        err.write(code + "\n")
        code = 1
    return Ran(0 if code is None else code, out.getvalue(), err.getvalue())


def sigint_default() -> None:
    """In a child (Popen's preexec_fn): SIGINT does what it does at a terminal, even where
    the suite itself was started with it ignored (`pytest &` in a script, nohup)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def kill_after_checkpoint(cmd, ckpt: Path, key: str, at_least: int) -> None:
    """Start cmd; SIGKILL it once its checkpoint's `key` reaches `at_least`. Fails if the
    job ended (or the checkpoint never got there) before the kill."""
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    reached = False
    while time.time() < deadline and proc.poll() is None and not reached:
        try:
            reached = json.loads(ckpt.read_text())[key] >= at_least
        except (OSError, ValueError, KeyError):
            time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    code = proc.wait()
    assert reached, f"the checkpoint's {key} never reached {at_least}"
    assert code == -signal.SIGKILL, f"the job ended (exit {code}) before it was killed"


class Stopped(Exception):
    """A job stopped right after one of its checkpoints, as if killed there."""


def stop_after_checkpoint(monkeypatch, done: int, key: str = "done") -> None:
    """From now on (in this monkeypatch or its context) a job stops, Stopped, right after
    writing a checkpoint whose `key` is at least `done`."""
    from tdcbim.experiments import resumable

    save = resumable.save_checkpoint

    def save_then_stop(ckpt, state):
        save(ckpt, state)
        if state[key] >= done:
            raise Stopped

    monkeypatch.setattr(resumable, "save_checkpoint", save_then_stop)


def assert_a_stopped_job_resumes(monkeypatch, job, out: Path, whole: Path, said: str) -> None:
    """job(out, progress) stopped right after its first checkpoint, then run again: it
    goes on from there (its progress says `said`) and writes `whole`'s bytes, and its
    checkpoint is gone."""
    from tdcbim.experiments.resumable import checkpoint_path

    with monkeypatch.context() as m:
        stop_after_checkpoint(m, 1)
        try:
            job(out, None)
        except Stopped:
            pass
        else:
            raise AssertionError("the job did not stop after its first checkpoint")
    assert not out.exists() and checkpoint_path(out).exists()
    progress = io.StringIO()
    assert job(out, progress).read_bytes() == whole.read_bytes()
    assert said in progress.getvalue() and not checkpoint_path(out).exists()


def learning_table(speed: dict, units=5, windows=20, seed=0):
    """A learning table (data/rows.py columns) whose learner c's performance rises
    linearly to 1.0 at window speed[c], then stays (small noise, seeded)."""
    rng = np.random.default_rng(seed)
    rows = []
    for c, top in speed.items():
        for u in range(units):
            for task in TASK_IDS:
                for w in range(windows):
                    perf = min(1.0, (w + 1) / top) + rng.normal(0, 0.01)
                    rows.append([c, u, 0, task, w, (w + 1) * 100, perf, 1.0, perf])
    return pd.DataFrame(
        rows, columns=["condition", "run", "test", "task", "window", "step_end", "rewards", "trials", "performance"]
    )


def documented_columns(table: str) -> list[str]:
    """The columns docs/tables.md lists for `table` (its "## `table`" section), in order;
    `<k>` stands for a number."""
    import re

    text = (ROOT / "docs/tables.md").read_text()
    section = text.split(f"\n## `{table}`\n", 1)[1].split("\n## ", 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("| `")]
    return [name for row in rows for name in re.findall(r"`([^`]+)`", row.split("|")[1])]


def undocumented(table: str, columns) -> list[str]:
    """`columns` (a written table's) against docs/tables.md: what differs, [] if nothing."""
    import re

    columns, out = list(columns), []
    for name in documented_columns(table):
        pattern = re.compile(re.escape(name).replace("<k>", r"\d+") + r"\Z")
        if "<k>" in name:
            n = next((i for i, c in enumerate(columns) if not pattern.match(c)), len(columns))
            if n == 0:
                out.append(f"{name}: not written")
            columns = columns[n:]
        elif columns and pattern.match(columns[0]):
            columns = columns[1:]
        else:
            out.append(f"{name}: not written here (next written: {columns[:1]})")
    return out + [f"{c}: written but not in docs/tables.md" for c in columns]


def rewrite_log(src, dst, edit=None, metadata=None, config=None, schema=None):
    """`src` written again message by message (valid CRCs, index, statistics): each
    payload through edit(topic, payload) -> a payload, JSON text written as it is (which
    may hold NaN), or None (left out); each metadata record through metadata(name,
    record); the config.yaml attachment through config(mapping) -> a mapping or bytes;
    each channel's schema through schema(name, schema) -> the schema the log brings."""
    import yaml
    from mcap.reader import make_reader
    from mcap.writer import Writer

    from tdcbim.data.adult_sweep import SCHEMAS as ADULT_SWEEP_SCHEMAS
    from tdcbim.data.best_curve import SCHEMAS as BEST_CURVE_SCHEMAS
    from tdcbim.data.composition import SCHEMAS as COMPOSITION_SCHEMAS
    from tdcbim.data.logs import SCHEMAS, TOPICS
    from tdcbim.data.studies import SCHEMAS as STUDY_SCHEMAS

    with open(src, "rb") as fh:
        reader = make_reader(fh)
        messages = [(c.topic, m.log_time, json.loads(m.data)) for _, c, m in reader.iter_messages()]
        records = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        attachments = [(a.name, a.media_type, a.data) for a in reader.iter_attachments()]
    extra = STUDY_SCHEMAS | COMPOSITION_SCHEMAS | BEST_CURVE_SCHEMAS | ADULT_SWEEP_SCHEMAS
    schemas = SCHEMAS | {s["title"]: s for s in extra.values()}
    schemas = {n: schema(n, s) if schema else s for n, s in schemas.items()}
    topics = TOPICS | {t: s["title"] for t, s in extra.items()}
    with open(dst, "wb") as fh:
        w = Writer(fh, enable_data_crcs=True)
        w.start(profile="tdcbim")
        ids = {
            n: w.register_schema(n, "jsonschema", json.dumps(s, sort_keys=True).encode()) for n, s in schemas.items()
        }
        channels = {}
        for topic, t, payload in messages:
            payload = edit(topic, payload) if edit else payload
            if payload is None:
                continue
            if topic not in channels:
                channels[topic] = w.register_channel(topic, "json", ids[topics[topic]])
            data = payload if isinstance(payload, str) else json.dumps(payload)
            w.add_message(channels[topic], log_time=t, publish_time=t, data=data.encode())
        for name, record in records.items():
            w.add_metadata(name, metadata(name, record) if metadata else record)
        for name, media, data in attachments:
            if name == "config.yaml" and config is not None:
                data = config(yaml.safe_load(data))
                data = data if isinstance(data, bytes) else yaml.safe_dump(data, sort_keys=True).encode()
            w.add_attachment(create_time=0, log_time=0, name=name, media_type=media, data=data)
        w.finish()
    return dst


PNG = b"\x89PNG\r\n\x1a\n"
# The figures beyond the paper's (test_pictures.py): each one's option of `tdcbim figure`
# and the table it reads under a run's folder
NEW = {
    "fig3b_tasks": ("--learning", "results/tables/learning.csv"),
    "specialisation": ("--childhood", "results/tables/childhood.csv"),
    "claims": ("--summary", "results/summary.csv"),
}


def valid_png(path) -> tuple[int, int]:
    """The PNG's height and width, once it reads back as an image (not blank)."""
    data = path.read_bytes()
    assert data.startswith(PNG), path
    pixels = image.imread(path)
    assert pixels.ndim == 3 and pixels.shape[0] > 200 and pixels.shape[1] > 200, pixels.shape
    assert pixels.std() > 0.01, "a blank image"
    return pixels.shape[:2]

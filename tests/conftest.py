"""Shared helpers: a tiny GA config, the `tdcbim` command as a subprocess."""

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tdcbim.config import Config

ROOT = Path(__file__).resolve().parents[1]
TINY = {
    "life": {"childhood_steps": 3000, "adult_steps": 600},
    "evolution": {"generations": 3, "population": 4, "parents": 2, "reevaluations": 2, "childhood_seeds": 1},
    "learning_test": {"repeats": 2, "steps": 1200, "window": 300},
    "trace": {"childhood_steps": 500, "adult_steps": 150},
    "experiment": {"runs": 2, "seed": 11},
}


def tdcbim(*args, **kw):
    """Run `python -m tdcbim ARGS`; returns the CompletedProcess (text)."""
    return subprocess.run([sys.executable, "-m", "tdcbim", *map(str, args)], capture_output=True, text=True, **kw)


@pytest.fixture
def tiny_cfg() -> Config:
    return Config.from_dict(TINY)


@pytest.fixture
def tiny_file(tmp_path) -> Path:
    import yaml

    path = tmp_path / "tiny.yaml"
    path.write_text(yaml.safe_dump(TINY))
    return path


def kill_after_checkpoint(cmd, ckpt: Path, key: str, at_least: int) -> None:
    """Start cmd; SIGKILL it once its checkpoint's `key` reaches `at_least`."""
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and proc.poll() is None:
        try:
            if json.loads(ckpt.read_text())[key] >= at_least:
                break
        except (OSError, ValueError, KeyError):
            pass
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait()

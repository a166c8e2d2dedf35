"""Helpers shared by the test files: the repository root, a tiny config, the `tdcbim`
command as a subprocess, and a job killed once its checkpoint shows progress."""

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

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

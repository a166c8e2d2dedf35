"""Shared helpers: a tiny GA config, the `tdcbim` command as a subprocess."""

import subprocess
import sys
from pathlib import Path

import pytest

from tdcbim.config import Config

ROOT = Path(__file__).resolve().parents[1]
TINY = {"life": {"childhood_steps": 3000, "adult_steps": 600},
        "evolution": {"generations": 3, "population": 4, "parents": 2, "reevaluations": 2,
                      "childhood_seeds": 1},
        "experiment": {"runs": 2, "seed": 11}}


def tdcbim(*args, **kw):
    """Run `python -m tdcbim ARGS`; returns the CompletedProcess (text)."""
    return subprocess.run([sys.executable, "-m", "tdcbim", *map(str, args)], capture_output=True,
                          text=True, **kw)


@pytest.fixture
def tiny_cfg() -> Config:
    return Config.from_dict(TINY)


@pytest.fixture
def tiny_file(tmp_path) -> Path:
    import yaml

    path = tmp_path / "tiny.yaml"
    path.write_text(yaml.safe_dump(TINY))
    return path

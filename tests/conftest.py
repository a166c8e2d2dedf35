"""Fixtures shared by the test files (plain helpers are in helpers.py)."""

from pathlib import Path

import pytest
import yaml

from helpers import TINY
from tdcbim.config import Config


@pytest.fixture
def tiny_cfg() -> Config:
    return Config.from_dict(TINY)


@pytest.fixture
def tiny_file(tmp_path) -> Path:
    path = tmp_path / "tiny.yaml"
    path.write_text(yaml.safe_dump(TINY))
    return path

"""Fixtures shared by the test files (plain helpers are in helpers.py)."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from filelock import FileLock

from helpers import TINY, copy_workflow
from tdcbim.config import Config
from tdcbim.experiments.jobs import evolve

# The longest tests, longest first (measured: pytest --durations; the paper's rebuild is
# about half of the slow tests' time). Under pytest -n they start first, so that the two
# workers end together. The tiny run's end-to-end test is first: one worker makes the
# tiny run (the tiny_run fixture) while the other rebuilds the paper scale, and the tests
# that read the tiny run come after both.
LONGEST = (
    "test_workflow.py::test_tiny_config_end_to_end",
    "test_published.py::test_a_published_run_is_rebuilt_from_its_logs_byte_for_byte[paper]",
    "test_published.py::test_a_published_run_is_rebuilt_from_its_logs_byte_for_byte[default]",
    "test_published.py::test_the_published_studies_beyond_the_paper_are_rebuilt_from_their_logs[beyond]",
    "test_published.py::test_the_published_studies_beyond_the_paper_are_rebuilt_from_their_logs[beyond_view]",
    "test_sweep.py::test_a_sweep_runs_each_point_in_its_own_folder_and_gathers_their_claims",
    "test_restore.py::test_the_paper_rebuild_plans_no_simulation_after_a_default_run_in_the_same_checkout",
    "test_resume.py::test_killed_evolve_job_resumes_to_exactly_the_uninterrupted_log",
)


def _rank(item) -> tuple[int, bool]:
    name = item.nodeid.rsplit("/", 1)[-1]
    return (LONGEST.index(name) if name in LONGEST else len(LONGEST), item.get_closest_marker("slow") is None)


def pytest_collection_modifyitems(config, items):
    """Under pytest -n (in each worker), the LONGEST tests first, then the other slow ones:
    the long ones start early and the short ones fill the gaps, so that no long test ends
    the run alone."""
    if os.environ.get("PYTEST_XDIST_WORKER"):
        items.sort(key=_rank)  # stable: else as collected


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory, worker_id):
    """The tiny config run whole on 2 cores, once per test run; returns (folder, completed
    process). Under pytest -n the workers share it: the first that needs it runs it in
    the run's common temporary folder, under a file lock, and the others wait for it and
    read the same folder (the xdist docs' recipe). Read it; copy it to change it."""
    root = tmp_path_factory.getbasetemp()
    root = root.parent if worker_id != "master" else root
    folder, record = root / "tiny_run", root / "tiny_run.json"
    cmd = [sys.executable, "-m", "snakemake", "--cores", "2", "--configfile", "config/tiny.yaml"]
    with FileLock(str(root / "tiny_run.lock")):
        if not record.is_file():
            folder.mkdir()
            ran = subprocess.run(cmd, cwd=copy_workflow(folder), capture_output=True, text=True)
            record.write_text(json.dumps([ran.returncode, ran.stdout, ran.stderr]))
    status, stdout, stderr = json.loads(record.read_text())
    return folder, subprocess.CompletedProcess(cmd, status, stdout, stderr)


@pytest.fixture
def tiny_cfg() -> Config:
    return Config.from_dict(TINY)


@pytest.fixture
def tiny_file(tmp_path) -> Path:
    path = tmp_path / "tiny.yaml"
    path.write_text(yaml.safe_dump(TINY))
    return path


@pytest.fixture(scope="session")
def tiny_log(tmp_path_factory):
    """The tiny config's evolution logs, each evolved once per test run when first asked
    for: tiny_log(condition, run, seed=TINY's) is its path. Read them; copy one to change it."""
    folder = tmp_path_factory.mktemp("tiny_logs")
    made = {}

    def get(condition: str, run: int, seed: int = TINY["experiment"]["seed"]) -> Path:
        if (condition, run, seed) not in made:
            cfg = Config.from_dict(dict(TINY, experiment=dict(TINY["experiment"], seed=seed)))
            path = folder / f"{condition}_run{run}_seed{seed}.mcap"
            made[condition, run, seed] = evolve(cfg, condition, run, path, progress=None)
        return made[condition, run, seed]

    return get

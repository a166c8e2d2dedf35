"""Every long job resumes: killed (SIGKILL), then run again with the same command, it
writes the very log an uninterrupted run writes, and a killed job never leaves a log under
its final name. The kills are of `python -m tdcbim` processes; the same command again runs
in this process (tdcbim.cli.main). The workflow-level version (Snakemake killed twice, then
resumed) is in test_workflow.py."""

import json
import signal
import subprocess
import sys

import pytest
import yaml

from helpers import TINY, kill_after_checkpoint, run_cli
from tdcbim.config import Config
from tdcbim.data.logs import read_messages
from tdcbim.data.tables import build_table
from tdcbim.experiments.jobs import evolve, learn, trace
from tdcbim.experiments.resumable import checkpoint_path
from tdcbim.model.bounds import to_upper


def _job(job: str, config, out, *more) -> list[str]:
    """The arguments of reinforcers run 0's `job`."""
    return [job, "--config", config, "--condition", "reinforcers", "--run", 0, *more, "--out", out]


def _process(args) -> list[str]:
    """`args` as a `python -m tdcbim` command line."""
    return [sys.executable, "-m", "tdcbim", *map(str, args)]


@pytest.mark.slow
def test_killed_evolve_job_resumes_to_exactly_the_uninterrupted_log(tmp_path):
    """SIGKILL twice, at different generations, then the same command: the same bytes."""
    cfg = dict(TINY, evolution=dict(TINY["evolution"], generations=6))
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(cfg))
    whole = evolve(Config.from_dict(cfg), "reinforcers", 0, tmp_path / "whole.mcap", progress=None)
    out = tmp_path / "resumed.mcap"
    args = _job("evolve", path, out)
    for generation in (2, 4):  # killed twice, at different points
        kill_after_checkpoint(_process(args), checkpoint_path(out), "generation", generation)
        assert not out.exists(), "a killed run left its log under the final name"
        assert checkpoint_path(out).exists()
    done = run_cli(*args)
    assert done.returncode == 0, done.stderr
    assert "resuming after generation" in done.stderr
    assert out.read_bytes() == whole.read_bytes()
    assert not checkpoint_path(out).exists()


def test_checkpoint_of_another_config_is_not_trusted(tiny_cfg, tmp_path):
    """A checkpoint whose config fingerprint differs is ignored: the run starts over."""
    out = tmp_path / "e.mcap"
    ckpt = checkpoint_path(out)
    ckpt.write_text(
        json.dumps(
            {"fingerprint": "other", "generation": 2, "messages": [], "population": [], "parent": [], "fitness": None}
        )
    )
    evolve(tiny_cfg, "experts", 0, out, progress=None)
    gens = [m for m in read_messages(out) if m.topic == "/evolution/generation"]
    assert len(gens) == tiny_cfg.evolution.generations


@pytest.mark.slow
def test_killed_learning_job_resumes_to_the_same_log(tiny_log, tmp_path):
    """SIGKILL after two learning tests, then the same command: the same bytes, every test.
    (The evolution log is the tiny config's: the learning tests are no part of its stage.)"""
    raw = dict(TINY, learning_test=dict(TINY["learning_test"], repeats=4))
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(raw))
    cfg = Config.from_dict(raw)
    ev = tiny_log("reinforcers", 0)
    whole = learn(cfg, "reinforcers", 0, tmp_path / "whole.mcap", ev, progress=None)
    out = tmp_path / "resumed.mcap"
    args = _job("learn", path, out, "--evolution", ev)
    kill_after_checkpoint(_process(args), checkpoint_path(out), "done", 2)
    assert not out.exists() and checkpoint_path(out).exists()
    done = run_cli(*args)
    assert done.returncode == 0 and "resuming after test" in done.stderr, done.stderr
    assert out.read_bytes() == whole.read_bytes()
    table = build_table("learning", [out], upper=to_upper)
    assert sorted(set(table.test)) == [0, 1, 2, 3] and len(list(read_messages(out, ["/learning/childhood"]))) == 4


@pytest.mark.slow
def test_killed_trace_job_run_again_writes_the_same_log(tiny_log, tmp_path):
    """The trace job has no checkpoint (it is short); killed and run again it still gives
    the very log of an uninterrupted run, and nothing under its final name meanwhile."""
    cfg = Config.from_dict(TINY)
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(TINY))
    ev = tiny_log("reinforcers", 0)
    whole = trace(cfg, [ev], tmp_path / "whole.mcap", progress=None)
    out = tmp_path / "again.mcap"
    args = ["trace", "--config", path, "--out", out, ev]
    proc = subprocess.Popen(_process(args), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    line = proc.stderr.readline()
    assert line.startswith("[trace] tracing the elite of"), line  # the marker: the traced life has begun
    proc.send_signal(signal.SIGKILL)
    assert proc.wait() == -signal.SIGKILL, "the trace job ended before the kill"
    assert not out.exists()
    assert run_cli(*args).returncode == 0
    assert out.read_bytes() == whole.read_bytes()

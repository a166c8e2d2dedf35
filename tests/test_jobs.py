"""A GA run logs to MCAP, resumes after SIGKILL to the very same log, and never leaves a
half-written log under its final name."""

import json
import subprocess
import sys

import yaml

from conftest import TINY, kill_after_checkpoint, tdcbim
from tdcbim.config import Config
from tdcbim.data.logs import read_messages, read_metadata
from tdcbim.experiments import evolution as ga
from tdcbim.experiments.jobs import checkpoint_path, evolve


def test_log_holds_every_generation_the_best_genome_and_the_reevaluation(tiny_cfg, tmp_path):
    out = evolve(tiny_cfg, "experts", 0, tmp_path / "e.mcap", progress=None)
    msgs = list(read_messages(out))
    gens = [m.payload for m in msgs if m.topic == "/evolution/generation"]
    assert [g["generation"] for g in gens] == [0, 1, 2]
    assert all(len(g["fitness"]) == 4 and len(g["performance"][0]) == 6 for g in gens)
    best = int(ga.rank(gens[0]["fitness"])[0])
    assert gens[0]["parent"] == [-1] * 4 and gens[1]["parent"][:2] == [best, best]
    bests = [m.payload for m in msgs if m.topic == "/evolution/best"]
    assert bests[0]["individual"] == best and bests[0]["fitness"] == max(gens[0]["fitness"])
    re = [m.payload for m in msgs if m.topic == "/evolution/reevaluation"]
    assert len(re) == 1 and len(re[0]["fitness"]) == 2
    assert [m.log_time for m in msgs] == sorted(m.log_time for m in msgs)
    meta = read_metadata(out)["run"]
    assert meta["seed"] == "11" and meta["condition"] == "experts" and meta["git_revision"]
    assert not checkpoint_path(out).exists()


def test_same_seed_same_bytes_other_seed_other_log(tiny_cfg, tmp_path):
    a = evolve(tiny_cfg, "experts_selector", 1, tmp_path / "a.mcap", progress=None).read_bytes()
    b = evolve(tiny_cfg, "experts_selector", 1, tmp_path / "b.mcap", progress=None).read_bytes()
    other = tiny_cfg.replace(experiment__seed=12)
    c = evolve(other, "experts_selector", 1, tmp_path / "c.mcap", progress=None).read_bytes()
    assert a == b and a != c


def test_killed_and_restarted_run_writes_exactly_the_uninterrupted_log(tmp_path):
    cfg = dict(TINY, evolution=dict(TINY["evolution"], generations=6))
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(cfg))
    whole = evolve(Config.from_dict(cfg), "reinforcers", 0, tmp_path / "whole.mcap", progress=None)
    out = tmp_path / "resumed.mcap"
    cmd = [
        sys.executable,
        "-m",
        "tdcbim",
        "evolve",
        "--config",
        str(path),
        "--condition",
        "reinforcers",
        "--run",
        "0",
        "--out",
        str(out),
    ]
    for generation in (2, 4):  # killed twice, at different points
        kill_after_checkpoint(cmd, checkpoint_path(out), "generation", generation)
        assert not out.exists(), "a killed run left its log under the final name"
        assert checkpoint_path(out).exists()
    done = subprocess.run(cmd, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "resuming after generation" in done.stderr
    assert out.read_bytes() == whole.read_bytes()
    assert not checkpoint_path(out).exists()


def test_checkpoint_of_another_config_is_not_trusted(tiny_cfg, tmp_path):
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


def test_evolve_command_shows_progress_and_refuses_bad_input(tiny_file, tmp_path):
    out = tmp_path / "r.mcap"
    done = tdcbim("evolve", "--config", tiny_file, "--condition", "experts", "--run", "0", "--out", out)
    assert done.returncode == 0, done.stderr
    assert "[experts run 0] 3/3  best" in done.stderr and "ETA" in done.stderr and "M steps/s" in done.stderr
    bad = tdcbim("evolve", "--config", tiny_file, "--condition", "flat", "--run", "0", "--out", out)
    assert bad.returncode == 2 and "--condition" in bad.stderr and "Traceback" not in bad.stderr
    bad = tdcbim("evolve", "--config", tiny_file, "--condition", "experts", "--run", "-1", "--out", out)
    assert bad.returncode == 2 and "--run" in bad.stderr
    assert ga.run_steps(Config.from_dict(TINY), "experts") == (3 * 4 + 2) * 6 * 600

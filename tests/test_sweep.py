"""The RECON sweep: config/sweep.yaml gives one complete, checked config per point, and
`snakemake sweep` runs each point as a whole workflow in its own folder, then gathers
every point's claims into one table and one figure."""

import json
import os
import re
import shutil
import subprocess
import sys

import pandas as pd
import pytest
import yaml

from helpers import ROOT, copy_workflow, run_cli
from tdcbim.config import Config, ConfigError
from tdcbim.experiments.sweep import merged, points


def _sweep(tmp_path, data):
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_a_point_is_the_base_with_its_keys_changed(tmp_path):
    """Only the point's keys change; every other key is the base's (or the default)."""
    base = {"life": {"childhood_steps": 5000, "adult_steps": 1000}, "trace": {"childhood_steps": 1000}}
    got = points(_sweep(tmp_path, {"base": base, "points": {"b": {}, "r": {"life": {"adult_steps": 2000}}}}))
    assert list(got) == ["b", "r"]
    assert got["b"] == Config.from_dict(base).to_dict()
    assert got["r"] == Config.from_dict(merged(base, {"life": {"adult_steps": 2000}})).to_dict()
    assert got["r"]["life"]["childhood_steps"] == 5000 and base["life"]["adult_steps"] == 1000


@pytest.mark.parametrize(
    "data, said",
    [
        ({"points": {"p": {"life": {"adult_step": 5}}}}, "point p: life.adult_step: unknown key"),
        (
            {"points": {"p": {"learning": {"selector_rule": "best"}}}},
            "point p: learning.selector_rule: expected one of",
        ),
        ({"points": {"a/b": {}}}, "point 'a/b': a name is letters"),
        ({"points": {}}, "no points"),
        ({"base": {}, "point": {}}, "expected `base` (a config) and `points`"),
    ],
)
def test_a_bad_sweep_is_refused_naming_the_point_and_key(tmp_path, data, said):
    with pytest.raises(ConfigError) as err:
        points(_sweep(tmp_path, data))
    assert said in str(err.value)


def test_the_shipped_sweep_is_valid_and_has_a_baseline():
    got = points(ROOT / "config/sweep.yaml")
    assert "baseline" in got and len(got) >= 2


@pytest.mark.slow
def test_a_bad_sweep_stops_the_workflow_before_any_job(tmp_path):
    copy_workflow(tmp_path)
    (tmp_path / "config/sweep.yaml").write_text(yaml.safe_dump({"points": {"x": {"life": {"adult_steps": 0}}}}))
    out = subprocess.run([sys.executable, "-m", "snakemake", "-n"], cwd=tmp_path, capture_output=True, text=True)
    assert out.returncode != 0 and "point x: life.adult_steps: 0 is outside" in out.stdout + out.stderr
    assert "Traceback" not in out.stderr and not (tmp_path / "results").exists()


@pytest.mark.slow
def test_a_sweep_runs_each_point_in_its_own_folder_and_gathers_their_claims(tiny_run, tmp_path):
    """Two tiny points. "picked" (one GA run per condition, to be quicker) runs as a whole
    run under results/sweep/picked/, its jobs jobs of this Snakemake (rules sweep_picked_*,
    no nested Snakemake). "baseline" is the tiny config itself, already complete under
    results/sweep/baseline/ (the tiny run, copied there as the sweep would have made it:
    its audit report names the files under the point's folder): none of its jobs runs
    again. The default run's results/ gets nothing else, and claims.csv holds every
    point's metrics in order."""
    copy_workflow(tmp_path)
    tiny = yaml.safe_load((ROOT / "config/tiny.yaml").read_text())
    picked = {"learning": {"selector_rule": "picked"}, "experiment": {"runs": 1}}
    sweep = {"base": tiny, "points": {"baseline": {}, "picked": picked}}
    (tmp_path / "config/sweep.yaml").write_text(yaml.safe_dump(sweep))
    done = tmp_path / "results/sweep/baseline"
    for name in ("results", "figures"):
        shutil.copytree(tiny_run[0] / name, done / name)
    audit = done / "results/audit.txt"
    stamp = audit.stat().st_mtime_ns
    audit.write_text(re.sub(r"(?<= )(results/)", "results/sweep/baseline/results/", audit.read_text()))
    os.utime(audit, ns=(stamp, stamp))
    point = json.dumps(points(tmp_path / "config/sweep.yaml")["baseline"], sort_keys=True)
    assert run_cli("config", "--json", point, "--out", done / "config.yaml").returncode == 0  # as rule sweep_config
    made = min((done / "results" / f).stat().st_mtime_ns for f in ("summary.csv", "metrics.csv"))
    os.utime(done / "config.yaml", ns=(made - 10**9, made - 10**9))  # older than the point's outputs
    before = {p: p.read_bytes() for p in done.rglob("*") if p.is_file()}
    cmd = [sys.executable, "-m", "snakemake", "--cores", "2", "sweep"]
    out = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-3000:]
    assert {p: p.read_bytes() for p in done.rglob("*") if p.is_file()} == before  # not run again
    ran = set(re.findall(r"^(?:local)?rule (\w+):", out.stderr, flags=re.M))
    assert {"sweep_picked_evolve", "sweep_picked_learn", "sweep_picked_summary", "sweep_summary"} <= ran
    assert not {r for r in ran if r.startswith("sweep_baseline_")}, ran
    for point in sweep["points"]:
        assert (tmp_path / f"results/sweep/{point}/results/summary.md").is_file()
        assert (tmp_path / f"results/sweep/{point}/figures/fig4.png").is_file()
    assert sorted(p.name for p in (tmp_path / "results").iterdir()) == ["sweep"]
    claims = pd.read_csv(tmp_path / "results/sweep/claims.csv")
    assert list(dict.fromkeys(claims.point)) == ["baseline", "picked"]
    assert {"C1", "C3", "C5", "C3 control"} <= set(claims.claim)
    own = pd.read_csv(tiny_run[0] / "results/metrics.csv")
    baseline = claims[claims.point == "baseline"].drop(columns="point").reset_index(drop=True)
    pd.testing.assert_frame_equal(baseline[own.columns], own, check_dtype=False)
    assert (tmp_path / "results/sweep/claims.png").stat().st_size > 10_000
    picked = yaml.safe_load((tmp_path / "results/sweep/picked/config.yaml").read_text())
    assert picked["learning"]["selector_rule"] == "picked"
    assert picked["life"] == Config.from_dict(tiny).to_dict()["life"]


def _two_points(folder, points):
    copy_workflow(folder)
    tiny = yaml.safe_load((ROOT / "config/tiny.yaml").read_text())
    (folder / "config/sweep.yaml").write_text(yaml.safe_dump({"base": tiny, "points": points}))


@pytest.mark.slow
def test_each_point_s_simulations_are_jobs_of_their_own_also_through_the_slurm_profile(tmp_path):
    """A dry run of a two-point sweep: each point's jobs are jobs of this run
    (sweep_<point>_<rule>, `.` in a name as `_`), its GA runs one job each. Through
    workflow/profiles/slurm the same jobs are planned, the learning tests in groups. The
    default target alone plans no point."""
    _two_points(tmp_path, {"baseline": {}, "a.b": {"learning": {"selector_rule": "picked"}}})
    cmd = [sys.executable, "-m", "snakemake", "-n"]
    plans = {}
    for how in (["--cores", "2"], ["--profile", "workflow/profiles/slurm"]):
        out = subprocess.run([*cmd, *how, "sweep"], cwd=tmp_path, capture_output=True, text=True)
        assert out.returncode == 0 and "Warning" not in out.stdout + out.stderr, out.stderr[-3000:]
        plans[how[0]] = re.findall(r"^ *rule (\w+):", out.stdout, flags=re.M)  # indented: in a group job
        plans[how[0], "groups"] = out.stdout.count("Group job learn")
    local = plans["--cores"]
    for point in ("baseline", "a_b"):
        assert local.count(f"sweep_{point}_evolve") == 3 * 2  # conditions x runs
        assert {f"sweep_{point}_{rule}" for rule in ("learn", "trace", "compose", "audit", "summary")} <= set(local)
    assert {"sweep_config", "sweep_summary", "sweep"} <= set(local)
    assert sorted(plans["--profile"]) == sorted(local)
    assert plans["--profile", "groups"] < plans["--cores", "groups"]  # group-components: learn=10
    plain = subprocess.run([*cmd, "--cores", "1"], cwd=tmp_path, capture_output=True, text=True)
    assert plain.returncode == 0 and "sweep_" not in plain.stdout


def test_points_whose_rules_would_share_a_name_are_refused(tmp_path):
    _two_points(tmp_path, {"a.b": {}, "a_b": {}})
    cmd = [sys.executable, "-m", "snakemake", "-n", "--cores", "1", "sweep"]
    out = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True)
    assert out.returncode == 1 and "Traceback" not in out.stderr
    assert "config/sweep.yaml: points a.b and a_b give their rules one name (sweep_a_b_...); rename one" in out.stderr

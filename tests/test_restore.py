"""The rebuild recipe works in a folder that has already run a workflow: a published run
is restored into a new folder (tools/publish.py --restore SRC --directory NEW), and a
folder that has run one is refused with one line, nothing written."""

import importlib.util
import json
import re
import subprocess
import sys

from helpers import ROOT, copy_workflow

spec = importlib.util.spec_from_file_location("publish", ROOT / "tools/publish.py")
publish = importlib.util.module_from_spec(spec)
spec.loader.exec_module(publish)


def _snakemake(folder, *args):
    cmd = [sys.executable, "-m", "snakemake", "--cores", "2", *args]
    return subprocess.run(cmd, cwd=folder, capture_output=True, text=True)


def _tree(folder):
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


def test_the_paper_rebuild_plans_no_simulation_after_a_default_run_in_the_same_checkout(tmp_path):
    """After the default config has run here (its Snakemake records exist), restoring the
    paper scale into a new folder plans only the ~12 jobs that read logs: its best curves,
    which it was published without, are left out (results/restored.json) and are planned
    once the marker is gone."""
    folder = copy_workflow(tmp_path)
    assert _snakemake(folder, "results/config/evolve.yaml").returncode == 0  # a run: .snakemake/ records
    assert (folder / ".snakemake").is_dir()
    code = publish.main(["--restore", str(ROOT / "docs/results/paper"), "--directory", str(folder / "rebuild/paper")])
    assert code == 0
    levers = [f"config/levers/{name}.yaml" for name in ("distance", "picked", "rings")]  # its model (2026-12-24)
    plan = _snakemake(folder, "-n", "--configfile", "config/paper.yaml", *levers, "--directory", "rebuild/paper")
    assert plan.returncode == 0, plan.stderr[-2000:]
    planned = set(re.findall(r"^rule (\w+):", plan.stdout, flags=re.M))
    for rule in ("evolve", "learn", "trace", "compose", "best_curve"):  # the paper run holds no best curve
        assert rule not in planned, f"the rebuild would run {rule}"
    reading = {"settings", "audit", "summary", "all"} | {r for r in planned if r.startswith(("aggregate", "fig"))}
    reading |= {"specialisation", "claims_figure", "composition_figure"}
    assert planned <= reading, planned - reading  # only the jobs that read logs and tables
    assert len(planned) >= 10, planned
    marker = json.loads((folder / "rebuild/paper/results/restored.json").read_text())
    assert marker["logs"] == ["composition", "evolution", "learning", "traces"]
    (folder / "rebuild/paper/results/restored.json").unlink()  # not a restored run: its best curves are made
    plan = _snakemake(folder, "-n", "--configfile", "config/paper.yaml", *levers, "--directory", "rebuild/paper")
    again = set(re.findall(r"^rule (\w+):", plan.stdout, flags=re.M))
    made = {"settings", "best_curve", "aggregate_best_curve"}  # the config of the best curve's stage, its jobs
    assert plan.returncode == 0 and again - planned == made, again - planned
    assert plan.stdout.count("rule best_curve:") == 30


def test_restoring_into_a_folder_that_has_run_is_refused_with_one_line(tmp_path, capsys):
    for used in ("results", ".snakemake"):
        folder = tmp_path / used.strip(".")
        (folder / used).mkdir(parents=True)
        before = _tree(folder)
        try:
            publish.main(["--restore", str(ROOT / "docs/results/default"), "--directory", str(folder)])
        except SystemExit as exc:
            said = str(exc)
        else:
            raise AssertionError("a used folder was restored into")
        assert said == (
            f"restore: {folder} has run a workflow before ({used}/ is there), and Snakemake's records of that "
            "run would make it simulate again; restore into a new folder: --directory NEW"
        )
        assert _tree(folder) == before


def test_the_studies_beyond_the_paper_restore_into_their_own_layout(tmp_path):
    """docs/results/beyond/: the arms' logs go to results/beyond/logs/, the flat evolution
    logs to results/evolution/reinforcers/, each kind newer than what it is made from."""
    logs = publish.restore_into(ROOT / "docs/results/beyond", tmp_path)
    results = tmp_path / "results"
    evolution = sorted((results / "evolution/reinforcers").glob("*.mcap"))
    arms = sorted((results / "beyond/logs").glob("*.mcap"))
    assert evolution and arms and sorted(logs) == sorted(evolution + arms)
    assert max(p.stat().st_mtime_ns for p in evolution) < min(p.stat().st_mtime_ns for p in arms)
    config = max(p.stat().st_mtime_ns for p in (results / "config").glob("*.yaml"))
    assert config < min(p.stat().st_mtime_ns for p in evolution)


def test_a_published_folder_whose_files_differ_from_its_crate_is_refused_with_one_line(tmp_path):
    """--restore checks the folder against its RO-Crate first (tools/crate.py's check): a
    log changed, a file gone or one the crate does not list refuses it, nothing restored."""
    import shutil

    src = shutil.copytree(ROOT / "docs/results/camera_2x2", tmp_path / "published")
    log = sorted(src.rglob("*.mcap"))[0]
    assert publish.restore(src, tmp_path / "ok" / "results")  # as its crate says: restored

    def refused(folder, says):
        try:
            publish.restore_into(folder, tmp_path / "new")
        except SystemExit as exc:
            said = str(exc)
        else:
            raise AssertionError("a folder unlike its crate was restored")
        assert said.startswith(f"restore: {folder} is not what its crate says: {says}") and "\n" not in said, said
        assert not (tmp_path / "new").exists()

    data = log.read_bytes()
    log.write_bytes(data[:-1] + bytes([data[-1] ^ 1]))
    refused(src, f"{log}: changed (the crate says sha256 ")
    log.write_bytes(data)
    (src / "extra.txt").write_text("x")
    refused(src, f"{src / 'extra.txt'}: not in the crate")
    (src / "extra.txt").unlink()
    log.unlink()
    refused(src, f"{log}: missing")

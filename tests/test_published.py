"""Every published run (docs/results/, paper/, the studies beyond the paper, and the three
made under the reward per view) is rebuilt from its own logs, byte for byte: its claims
table, metrics and figures, through the workflow, with no simulation (tools/publish.py
--restore, then snakemake with the run's config)."""

import importlib.util
import os
import signal
import subprocess
import sys

import pytest

from helpers import ROOT, copy_workflow, run_cli

spec = importlib.util.spec_from_file_location("publish", ROOT / "tools/publish.py")
publish = importlib.util.module_from_spec(spec)
spec.loader.exec_module(publish)

pytestmark = pytest.mark.slow

# The model of every run published before 2026-12-25 (the picked selector rule and the
# rings layout were then the defaults), and the reward per distance of issue 20's protocol
BEFORE = tuple(str(ROOT / f"config/levers/{name}.yaml") for name in ("picked", "rings"))
DISTANCE = str(ROOT / "config/levers/distance.yaml")

PUBLISHED = {
    "default": (ROOT / "docs/results/default", ()),
    # the default scale and the paper scale under the reward per view, as published
    # before issue 20 settled the protocol
    "default_view": (
        ROOT / "docs/results/default_view",
        (str(ROOT / "docs/results/default_view/view.yaml"), *BEFORE),
    ),
    "paper": (ROOT / "docs/results/paper", ("config/paper.yaml", DISTANCE, *BEFORE)),
    "paper_view": (
        ROOT / "docs/results/paper_view",
        ("config/paper.yaml", str(ROOT / "docs/results/paper_view/view.yaml"), *BEFORE),
    ),
}


def _rebuild(folder, args, simulations=("evolve", "learn", "trace", "compose", "best_curve")):
    """Snakemake in `folder` with `args`, its plan read as it prints it: the job stats
    before the first job. A plan with one of the `simulations` rules is stopped at once
    (nothing is simulated again) and fails the test; the run must end well."""
    cmd = [sys.executable, "-m", "snakemake", "--cores", "2", *args]
    proc = subprocess.Popen(
        cmd, cwd=folder, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True
    )
    said, planned = [], None
    for line in proc.stdout:
        said.append(line)
        if line.startswith("Job stats:"):
            planned = []
        elif planned is not None and line.split()[:1] == ["total"]:
            rerun = sorted(set(planned) & set(simulations))
            if rerun:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
                pytest.fail(f"the rebuild in {folder} would run {', '.join(rerun)}")
            planned = None
        elif planned is not None and line.strip() and not line.startswith(("job ", "---")):
            planned.append(line.split()[0])
    assert proc.wait() == 0, "".join(said)[-3000:]
    assert any(line.startswith("Job stats:") for line in said), "nothing was rebuilt"


@pytest.mark.parametrize("name", PUBLISHED)
def test_a_published_run_is_rebuilt_from_its_logs_byte_for_byte(name, tmp_path):
    src, configfiles = PUBLISHED[name]
    folder = copy_workflow(tmp_path)
    logs = publish.restore(src, folder / "results")
    assert logs, f"{src} holds no logs"
    _rebuild(folder, ["--configfile", *configfiles] if configfiles else [])  # one flag: a second replaces the first
    rebuilt = [folder / "results" / f for f in ("summary.md", "summary.csv", "metrics.csv")]
    rebuilt += sorted((folder / "figures").glob("*.png"))
    assert len(rebuilt) >= 7
    for path in rebuilt:
        assert path.read_bytes() == (src / path.name).read_bytes(), f"{path.name} differs from {src / path.name}"


def test_the_published_ppo_baseline_is_rebuilt_from_its_logs(tmp_path):
    """docs/results/baselines, the default run published before 2026-12-25 with PPO's
    logs: what PPO's logs change (the claims table, metrics, Figure 3b and its sub-tasks)
    is rebuilt from the logs byte for byte, with no simulation."""
    src = ROOT / "docs/results/baselines"
    folder = copy_workflow(tmp_path)
    logs = publish.restore(src, folder / "results")
    assert sum(1 for p in logs if p.parent.name == "ppo") == 5
    changed = ["results/summary.md", "results/summary.csv", "results/metrics.csv"]
    changed += ["figures/fig3b.png", "figures/fig3b_tasks.png"]
    configs = ["--configfile", DISTANCE, *BEFORE]  # the default run published before 2026-12-25
    _rebuild(folder, [*changed, *configs], ("evolve", "learn", "trace", "compose", "baseline"))
    for name in changed:
        path = folder / name
        assert path.read_bytes() == (src / path.name).read_bytes(), f"{path.name} differs from {src / path.name}"
    assert "| C2 vs PPO |" in (src / "summary.md").read_text()


STUDIES = {
    "beyond": (ROOT / "docs/results/beyond", (DISTANCE, *BEFORE)),
    # made under the reward per view, before issue 20 settled the protocol
    "beyond_view": (ROOT / "docs/results/beyond_view", (str(ROOT / "docs/results/beyond_view/view.yaml"), *BEFORE)),
}


@pytest.mark.parametrize("name", STUDIES)
def test_the_published_studies_beyond_the_paper_are_rebuilt_from_their_logs(name, tmp_path):
    """The arms' logs and the evolution logs they read, put back as results-beyond.md
    says, give the same claims table, metrics and figures (the bench, a timing, aside),
    with no arm lived again."""
    src, configfiles = STUDIES[name]
    folder = copy_workflow(tmp_path)
    results = folder / "results"
    logs = publish.restore(src, results)
    assert (results / "evolution/reinforcers/run0.mcap") in logs and (results / "beyond/logs/handmade_td.mcap") in logs
    names = ["summary.md", "claims.csv", "metrics.csv", "ablation.png", "unlearnable.png", "experts.png"]
    targets = [f"results/beyond/all/{n}" for n in names]
    _rebuild(folder, [*targets, "--configfile", *configfiles] if configfiles else targets, ("study_arm", "evolve"))
    for name in names:
        assert (results / "beyond/all" / name).read_bytes() == (src / name).read_bytes(), f"{name} differs"


# each adult sweep, and the published run whose evolution logs it read
ADULT_SWEEPS = {"junctions": "paper_faithful", "rings": "paper"}


@pytest.mark.parametrize("name", ADULT_SWEEPS)
def test_a_published_adult_sweep_is_its_logs_read_out_and_its_logs_name_their_run(name, tmp_path):
    """The adult sweep's logs, aggregated and read out by the commands its rules run, give
    its summary, CSV and figure byte for byte; the audit passes them beside the evolution
    logs of the run its README names (each log names its own by sha256)."""
    folder = ROOT / "docs/results/adult_sweep" / name
    logs = sorted(folder.glob("*/run*.mcap"))
    assert len(logs) == 20, logs
    config = folder / "config/adult.yaml"
    table = tmp_path / "adult_sweep.csv"
    assert run_cli("aggregate", *logs, "--config", config, "--out", f"adult_sweep={table}").returncode == 0
    out = ["--md", tmp_path / "summary.md", "--csv", tmp_path / "summary.csv", "--figure", tmp_path / "adult_sweep"]
    said = run_cli("adult-summary", "--adult_sweep", table, "--config", config, *out)
    assert said.returncode == 0, said.stderr
    for published in ("summary.md", "summary.csv", "adult_sweep.png"):
        assert (tmp_path / published).read_bytes() == (folder / published).read_bytes(), f"{published} differs"
    run = ROOT / "docs/results" / ADULT_SWEEPS[name]
    evolution = [p for c in ("reinforcers", "experts") for p in sorted((run / "evolution" / c).glob("*.mcap"))]
    said = run_cli("audit", *evolution, "--logs", *logs, "--config", folder / "config/report.yaml")
    assert said.returncode == 0 and said.stdout.count("OK  ") == 40, said.stdout[-2000:]


CRATED = (
    "default",
    "baselines",
    "default_view",
    "paper",
    "paper_view",
    "beyond",
    "beyond_view",
    "camera_2x2",
    "sweep",
    "sweep_view",
    "in_progress/paper_speed_floor_0.8",
    "in_progress/paper_distance",
    "paper_faithful",
    "adult_sweep/junctions",
    "adult_sweep/rings",
)


def test_every_published_run_is_as_its_ro_crate_says():
    """Each published folder holds its Workflow Run RO-Crate (tools/crate.py), every file as
    the crate says: none missing, changed or unlisted, the nested crates too."""
    sys.path.insert(0, str(ROOT / "tools"))
    try:
        import crate
    finally:
        sys.path.pop(0)
    missing = [name for name in CRATED if not (ROOT / "docs/results" / name / crate.NAME).is_file()]
    assert not missing, f"no crate in docs/results/{missing[0]}: docs/releases.md says how to write them"
    problems = [line for name in CRATED for line in crate.check(ROOT / "docs/results" / name)]
    assert problems == []
    runs = [ROOT / "docs/results" / name for name in CRATED]
    loose = [
        p for p in (ROOT / "docs/results").rglob("*") if p.is_file() and not any(p.is_relative_to(r) for r in runs)
    ]
    assert loose == [], f"docs/results/ holds published runs' folders only, not {loose[:3]}"

"""The Snakemake workflow: lint-clean, formatted, its schema and conda file in step with
the code and the lock, bad configs refused before any job, the tiny config end to end,
and the same bytes whether run on 1 core or 2, whole or killed and resumed."""

import importlib.util
import os
import re
import shutil
import signal
import subprocess
import sys
import time

import pytest
import yaml

from helpers import NEW, ROOT, copy_workflow, run_cli, undocumented, valid_png
from tdcbim.analysis.claims import SUMMARY_COLUMNS
from tdcbim.config import Config, config_markdown, recon_table, schema_yaml
from tdcbim.data.catalog import TABLES
from tdcbim.data.logs import read_messages
from tdcbim.data.tables import build_table, read_csv
from tdcbim.experiments.plan import EVOLVED, LEARNERS, TRACED
from tdcbim.experiments.resumable import checkpoint_path
from tdcbim.model.bounds import to_upper


def snakemake(cwd, *args):
    return subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=cwd, capture_output=True, text=True)


@pytest.fixture
def workdir(tmp_path):
    return copy_workflow(tmp_path)


TINY_RUN = ("--configfile", "config/tiny.yaml")


def outputs(folder) -> dict[str, bytes]:
    """Every log, table and summary of a run, and the figures' PNGs, by relative path."""
    paths = [
        *folder.glob("results/**/*.mcap"),
        *folder.glob("results/**/*.csv"),
        folder / "results/summary.md",
        folder / "results/audit.txt",
        *folder.glob("figures/*.png"),
    ]
    return {str(p.relative_to(folder)): p.read_bytes() for p in paths}


def logs_and_tables(folder) -> dict[str, bytes]:
    """Every log and table of a run, by relative path."""
    paths = [*folder.glob("results/**/*.mcap"), *folder.glob("results/**/*.csv")]
    return {str(p.relative_to(folder)): p.read_bytes() for p in paths}


def test_schema_file_is_the_one_the_typed_config_makes():
    assert (ROOT / "workflow/schemas/config.schema.yaml").read_text() == schema_yaml()


def test_config_readme_is_the_one_the_typed_config_makes():
    """config/README.md (the workflow catalog's config description) lists every key; the
    catalog's usage file has the keys the catalog reads."""
    text = (ROOT / "config/README.md").read_text()
    assert text == config_markdown()
    assert all(f"| `{key}` | {default} |" in text for key, default, _, _ in recon_table())
    catalog = yaml.safe_load((ROOT / ".snakemake-workflow-catalog.yml").read_text())["usage"]
    assert set(catalog) == {"mandatory-flags", "software-stack-deployment", "report"}
    assert set(catalog["mandatory-flags"]) == {"desc", "flags"} and catalog["report"] is True
    assert set(catalog["software-stack-deployment"]) == {"conda", "apptainer", "apptainer+conda"}


def test_conda_environment_pins_exactly_what_the_lock_pins():
    """workflow/envs/tdcbim.yaml is tools/conda_env.py's rendering of environment.lock:
    every package of the lock, at its version, and nothing else."""
    sys.path.insert(0, str(ROOT / "tools"))
    try:
        import conda_env
    finally:
        sys.path.pop(0)
    lock_text = (ROOT / "environment.lock").read_text()
    assert (ROOT / "workflow/envs/tdcbim.yaml").read_text() == conda_env.render(lock_text)
    env = yaml.safe_load((ROOT / "workflow/envs/tdcbim.yaml").read_text())
    pins = [p for d in env["dependencies"] if isinstance(d, dict) for p in d["pip"] if "==" in p]
    lock = dict(re.findall(r"^([a-z0-9_.-]+)==(\S+)", lock_text, re.M))
    assert dict(p.split("==") for p in pins) == lock and len(lock) > 50


def test_paper_config_restores_the_full_protocol_over_the_default():
    default = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    paper = yaml.safe_load((ROOT / "config/paper.yaml").read_text())
    merged = {k: {**default.get(k, {}), **paper.get(k, {})} for k in default.keys() | paper.keys()}
    assert Config.from_dict(merged) == Config().replace(arena__layout="junctions")  # config.yaml's layout (issue 34)
    assert Config.from_dict(default) != Config()


@pytest.mark.slow
def test_lint_and_format_are_clean():
    """snakemake --lint through both Snakefiles (the root's, and workflow/Snakefile of the
    standard layout, which includes it), and snakefmt on both and on the rules."""
    for snakefile in ("Snakefile", "workflow/Snakefile"):
        lint = snakemake(ROOT, "--lint", "-s", snakefile)
        assert lint.returncode == 0 and "Congratulations" in lint.stdout + lint.stderr, lint.stdout + lint.stderr
    fmt = subprocess.run(
        [sys.executable, "-m", "snakefmt", "--check", "workflow", "Snakefile"], cwd=ROOT, capture_output=True, text=True
    )
    assert fmt.returncode == 0 and "24 file(s)" in fmt.stderr, fmt.stdout + fmt.stderr  # 21, best_curve, adult_sweep


@pytest.mark.slow
@pytest.mark.parametrize(
    "bad, key",
    [
        ("evolution: {population: 0}", "evolution.population: 0 is outside the allowed range"),
        ("evolution: {populaton: 20}", "evolution.populaton: unknown key"),
        ("life: {adult_steps: many}", "life.adult_steps: expected an integer"),
        ("evolution: {population: }", "evolution.population: expected an integer in [2, 10000], got None"),
        ("experiment: {runs: 2.5}", "experiment.runs: expected an integer"),
        ("evolution: {population: 20, parents: 3}", "evolution.parents: 3 must divide"),
        ("evolution: {elites: 9, parents: 5}", "evolution.elites: 9 is more than evolution.parents"),
        (
            "arena: {side: 0.2}",
            "config: arena: the oracle cannot solve sub-task '1 spoke, ring, spoke (right)' in this arena",
        ),
    ],
)
def test_bad_config_is_refused_before_any_job_and_results_stay(workdir, bad, key):
    kept = workdir / "results/tables/evolution.csv"
    kept.parent.mkdir(parents=True)
    kept.write_text("earlier results\n")
    (workdir / "bad.yaml").write_text(bad + "\n")
    out = snakemake(workdir, "--cores", "1", "--configfile", "bad.yaml")
    assert out.returncode == 1
    assert key in out.stdout + out.stderr
    said = [line for line in out.stderr.splitlines() if line.startswith("config: ")]
    assert len(said) == 1 and "WorkflowError" not in out.stderr and 'File "' not in out.stderr, out.stderr
    assert kept.read_text() == "earlier results\n"
    assert sorted(p.name for p in (workdir / "results").rglob("*") if p.is_file()) == ["evolution.csv"]


@pytest.mark.slow
def test_a_yaml_alias_bomb_is_refused_in_one_line_before_any_job(workdir):
    """In --configfile the Snakefile refuses it when it reads the file again as tdcbim
    reads YAML; in --config (which Snakemake reads as YAML too) by the size of what
    Snakemake made of it, before the schema's message would print its 10^9 values (that
    ran past a minute and 3.7 GB). Snakemake's own loaders expand nothing: its shared
    lists cost it nothing, so each refusal is Snakemake's start-up and a few ms."""
    import time

    from test_integrity import alias_bomb

    (workdir / "bomb.yaml").write_text(alias_bomb())
    population = alias_bomb().splitlines()[1].split(": ", 1)[1]
    said = {
        ("--configfile", "bomb.yaml"): f"config: config file {workdir / 'bomb.yaml'} holds YAML aliases that expand "
        "it past 100,000 values (an alias bomb)",
        ("--config", f"evolution={{population: {population}}}"): "config: the config names more than 100,000 values "
        "(YAML aliases expanded: an alias bomb)",
    }
    for args, line in said.items():
        start = time.perf_counter()
        out = snakemake(workdir, "-n", "--cores", "1", *args)
        assert time.perf_counter() - start < 30
        assert out.returncode == 1 and [x for x in out.stderr.splitlines() if x.startswith("config: ")] == [line]
        assert "Traceback" not in out.stderr and not (workdir / "results").exists()


@pytest.mark.slow
def test_a_run_has_one_name(workdir):
    """run00.mcap is no second name of run 0: no rule makes it (wildcard_constraints)."""
    out = snakemake(workdir, "-n", "results/evolution/experts/run00.mcap", *TINY_RUN)
    said = out.stdout + out.stderr
    assert out.returncode == 1 and "No rule to produce results/evolution/experts/run00.mcap" in said, said[-2000:]
    out = snakemake(workdir, "-n", "results/evolution/experts/run0.mcap", *TINY_RUN)
    assert out.returncode == 0 and "evolve" in out.stdout
    assert not (workdir / "results").exists()


@pytest.mark.slow
def test_no_writable_numba_cache_is_one_warning_line_and_the_snakefile_loads_no_kernel(tmp_path):
    """numba finds no cache folder (a file where the source's __pycache__ and the user's
    numba cache folder would go; NUMBA_CACHE_DIR unset): a command of the model falls back
    to a temporary folder with one warning line. The Snakefile, which imports tdcbim but
    no model, plans the tiny run with no warning and no numba. A config command loads
    neither the kernel nor pandas: no warning."""
    src = tmp_path / "src"
    shutil.copytree(ROOT / "src/tdcbim", src / "tdcbim", ignore=shutil.ignore_patterns("__pycache__"))
    (src / "tdcbim/model/__pycache__").write_text("a file, not a folder\n")
    (tmp_path / "cache").mkdir()
    (tmp_path / "cache/numba").write_text("a file, not a folder\n")
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env |= {"PYTHONPATH": str(src), "XDG_CACHE_HOME": str(tmp_path / "cache"), "TMPDIR": str(tmp_path)}
    warning = f"tdcbim: warning: no writable numba cache folder; compiling into {tmp_path / 'tdcbim-numba-'}"
    plan = "import sys, snakemake.cli\ntry: snakemake.cli.main(sys.argv[1:])\nexcept SystemExit as e: code = e.code\n"
    plan += "print(code, sorted({'numba', 'tdcbim.model.kernel'} & {*sys.modules}))"
    cmd = [sys.executable, "-c", plan, "-s", str(ROOT / "workflow/Snakefile"), "-n", "--configfile"]
    cmd.append(str(ROOT / "config/tiny.yaml"))
    (tmp_path / "work").mkdir()
    out = subprocess.run(cmd, cwd=tmp_path / "work", env=env, capture_output=True, text=True)
    assert out.stdout.endswith("\n0 []\n") and "numba" not in out.stderr, out.stdout[-500:] + out.stderr[-2000:]
    out = subprocess.run([sys.executable, "-m", "tdcbim", "life", "--help"], env=env, capture_output=True, text=True)
    assert out.returncode == 0 and "Traceback" not in out.stderr, out.stderr[-2000:]
    assert [line for line in out.stderr.splitlines() if "numba" in line] == [f"{warning}{os.getuid()}"]
    loaded = (
        "import sys; from tdcbim.cli import main; main(['schema']); print(sorted({'numba', 'pandas'} & {*sys.modules}))"
    )
    out = subprocess.run([sys.executable, "-c", loaded], env=env, capture_output=True, text=True)
    assert out.returncode == 0 and out.stderr == "" and out.stdout.endswith("\n[]\n"), out.stdout[-300:] + out.stderr


@pytest.mark.slow
def test_the_schema_sees_the_config_as_loaded_not_the_typed_one(workdir):
    """The schema is checked before tdcbim completes the config with its defaults: a key
    that a (test) schema requires and the config leaves out is refused, naming it, though
    the typed config would fill it in; numbers written as text (--config) still pass."""
    path = workdir / "workflow/schemas/config.schema.yaml"
    stricter = yaml.safe_load(path.read_text())
    stricter["properties"]["life"]["required"] = ["n_experts"]
    path.write_text(yaml.safe_dump(stricter, sort_keys=False))
    out = snakemake(workdir, "-n", *TINY_RUN)
    said = "config: life: 'n_experts' is a required property (workflow/schemas/config.schema.yaml)"
    assert out.returncode != 0 and said in out.stdout + out.stderr, out.stderr[-2000:]
    text = ("--config", "life={n_experts: '3'}", "evolution={generations: '3', mutation_sd: 0.3}")
    out = snakemake(workdir, "-n", *TINY_RUN, *text)
    assert out.returncode == 0, out.stderr[-2000:]


@pytest.mark.slow
def test_tiny_config_end_to_end(tiny_run):
    workdir, out = tiny_run
    assert out.returncode == 0, out.stderr[-3000:]
    for fig in ("fig3a", "fig3b", "fig4", "fig4_handmade", "composition"):
        for ext in (".png", ".pdf"):
            assert (workdir / "figures" / (fig + ext)).stat().st_size > 0, fig + ext
    audit = (workdir / "results/audit.txt").read_text().splitlines()
    runs = Config.from_file(workdir / "config/tiny.yaml").experiment.runs
    n_logs = (3 * len(EVOLVED) + len(LEARNERS)) * runs + len(TRACED)  # evolve, compose, best_curve per (condition, run)
    assert len(audit) == n_logs + len(TABLES) and all(line.startswith("OK") for line in audit)
    evo = read_csv(workdir / "results/tables/evolution.csv")
    assert set(evo.condition) == {"reinforcers", "experts", "experts_selector"}
    assert set(read_csv(workdir / "results/tables/learning.csv").condition) == set(LEARNERS)
    assert set(read_csv(workdir / "results/tables/traces.csv").condition) == set(TRACED)
    logs = sorted((workdir / "results/evolution").rglob("*.mcap"))
    assert len(logs) == 3 * 2
    assert evo.equals(build_table("evolution", logs, upper=to_upper))
    assert all(next(read_messages(p)).topic.startswith("/evolution/") for p in logs)
    summary = read_csv(workdir / "results/summary.csv")
    assert list(summary.id.unique()) == ["C1", "C2", "C3", "C4", "C5", "C3 control", "C4 control", "C5 control"]
    assert list(summary.columns) == SUMMARY_COLUMNS and set(summary.verdict) <= {"yes", "partly", "no"}
    assert summary.estimate.dtype == float and summary.n.dtype == int
    assert "| C1 |" in (workdir / "results/summary.md").read_text()
    bench = workdir / "results/benchmarks"
    assert len(list((bench / "evolve").glob("*.tsv"))) == 6
    assert all((bench / f"{rule}.tsv").is_file() for rule in ("aggregate_evolution", "fig3a", "summary", "audit"))
    report = snakemake(workdir, "--configfile", "config/tiny.yaml", "--report", "report.html")
    assert report.returncode == 0 and (workdir / "report.html").stat().st_size > 100_000, report.stderr[-2000:]
    again = snakemake(workdir, "--cores", "2", "--configfile", "config/tiny.yaml")
    assert again.returncode == 0 and "Nothing to be done" in again.stdout + again.stderr


@pytest.mark.slow
def test_the_workflow_s_new_figures_come_from_its_tables_alone(tiny_run, tmp_path):
    """The tiny run's tables, provenance records, claims table and report config copied to a
    folder without a single log: each new figure drawn there twice is the workflow's own
    file, byte for byte."""
    folder, out = tiny_run
    assert out.returncode == 0, out.stderr[-3000:]
    for name in NEW:
        valid_png(folder / "figures" / f"{name}.png")
        assert (folder / "figures" / f"{name}.pdf").stat().st_size > 0
    bare = tmp_path / "bare"
    for rel in ["results/config/report.yaml", "results/summary.csv"] + [
        p.relative_to(folder).as_posix() for p in (folder / "results/tables").iterdir()
    ]:
        (bare / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(folder / rel, bare / rel)
    assert not list(bare.rglob("*.mcap"))
    for name, (option, table) in NEW.items():
        for again in ("a", "b"):
            stem = tmp_path / again / name
            ran = run_cli(
                "figure", name, option, bare / table, "--config", bare / "results/config/report.yaml", "--out", stem
            )
            assert ran.returncode == 0, ran.stderr
            assert stem.with_suffix(".png").read_bytes() == (folder / "figures" / f"{name}.png").read_bytes(), name


@pytest.mark.slow
def test_every_column_of_every_table_is_in_the_data_dictionary(tiny_run):
    """docs/tables.md lists exactly the columns each table of the tiny run has, in order."""
    folder = tiny_run[0]
    files = {name: f"results/tables/{name}.csv" for name in TABLES}
    files |= {"summary": "results/summary.csv", "metrics": "results/metrics.csv"}
    for name, path in files.items():
        assert undocumented(name, read_csv(folder / path).columns) == [], name


@pytest.mark.slow
def test_the_data_package_describes_every_table_the_tiny_run_writes(tiny_run):
    """tools/datapackage.py on the tiny run's results/: a resource for each table it wrote, and
    frictionless finds every column there with its type (docs/tables.md) and each key unique."""
    import frictionless

    spec = importlib.util.spec_from_file_location("datapackage", ROOT / "tools/datapackage.py")
    datapackage = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(datapackage)
    results = tiny_run[0] / "results"
    package = datapackage.describe(results)
    written = sorted(p.relative_to(results).as_posix() for p in (results / "tables").glob("*.csv"))
    assert sorted(r["path"] for r in package["resources"]) == sorted([*written, "metrics.csv", "summary.csv"])
    report = frictionless.Package(package, basepath=str(results)).validate()
    assert report.valid, report.flatten(["resourceName", "rowNumber", "fieldName", "type", "note"])[:5]


@pytest.mark.slow
def test_every_foxglove_message_of_the_traces_is_valid_against_foxglove_s_own_schemas(tiny_run):
    """Each foxglove.* message of the tiny run's trace logs against the official JSON Schema
    of its type (@foxglove/schemas, kept verbatim in data/foxglove_schemas.json), and the
    schema the log stores for it is that very schema."""
    import json

    import jsonschema
    from mcap.reader import make_reader

    official = json.loads((ROOT / "src/tdcbim/data/foxglove_schemas.json").read_text())
    assert official["source"].startswith("@foxglove/schemas 2.1.0 (npm, sha512-")
    assert all(
        s["$comment"] == "Generated by https://github.com/foxglove/foxglove-sdk" for s in official["schemas"].values()
    )
    validators = {name: jsonschema.validators.validator_for(s)(s) for name, s in official["schemas"].items()}
    counts = {}
    for path in sorted((tiny_run[0] / "results/traces").glob("*.mcap")):
        with open(path, "rb") as fh:
            for schema, channel, message in make_reader(fh).iter_messages():
                if not schema.name.startswith("foxglove."):
                    continue
                assert json.loads(schema.data) == official["schemas"][schema.name], schema.name
                validators[schema.name].validate(json.loads(message.data))
                counts[channel.topic] = counts.get(channel.topic, 0) + 1
    steps = len(read_csv(tiny_run[0] / "results/tables/traces.csv"))
    assert counts == {"/arena": 2, "/trace/segment": 16, "/robot/pose": steps, "/robot": steps}


@pytest.mark.slow
def test_one_core_killed_twice_and_resumed_gives_the_same_bytes_as_two_cores_whole(tiny_run, tmp_path):
    """The tiny run without one GA run's log, its learning tests' log and the tables, so
    that they and every job that reads them run again, on one core, up to the tables: SIGKILL to
    Snakemake and all its jobs in that GA run (once it has a checkpoint) and in those
    learning tests, then the same command again: every log and table equals the
    uninterrupted 2-core run's (the summary and figures are made from the tables alone;
    the published rebuilds check those)."""
    whole = logs_and_tables(tiny_run[0])
    folder = tmp_path / "copy"
    shutil.copytree(tiny_run[0], folder, symlinks=True)
    evo, learn = (folder / f"results/{kind}/reinforcers/run1.mcap" for kind in ("evolution", "learning"))
    tables = sorted(str(p.relative_to(folder)) for p in folder.glob("results/tables/*.csv"))
    assert len(tables) == 8, tables
    for path in (
        evo,
        learn,
        *(folder / t for t in tables),
    ):  # Snakemake re-makes a missing log only for a missing table
        path.unlink()
    cmd = [sys.executable, "-m", "snakemake", "--cores", "1", *tables, *TINY_RUN]  # --configfile last: it takes 1+
    for log in (evo, learn):  # kill inside the GA run, then inside the learning tests
        proc = subprocess.Popen(
            cmd, cwd=folder, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
        )
        deadline = time.time() + 300
        while time.time() < deadline and proc.poll() is None and not (checkpoint_path(log).exists() or log.exists()):
            time.sleep(0.02)
        assert proc.poll() is None, f"Snakemake ended (status {proc.returncode}) before it could be killed in {log}"
        os.killpg(proc.pid, signal.SIGKILL)
        assert proc.wait() == -signal.SIGKILL
        assert not learn.exists() or log == learn, "killed after the learning tests"
        # a killed Snakemake leaves its lock behind: one --unlock, then the same command
        assert snakemake(folder, "--unlock", *TINY_RUN).returncode == 0
        for made in folder.glob("results/**/*.mcap"):  # whatever exists under a final name is whole
            assert made.read_bytes() == whole[str(made.relative_to(folder))], made
    done = snakemake(folder, *cmd[3:])
    assert done.returncode == 0, done.stderr[-3000:]
    ran = set(re.findall(r"^(?:local)?rule (\w+):", done.stderr, flags=re.M))
    assert {"learn", "aggregate_evolution", "aggregate_learning"} <= ran, ran  # the GA run ended in the second
    assert logs_and_tables(folder) == whole


@pytest.mark.slow
def test_the_audit_rule_writes_what_the_three_audits_print(tiny_run, tmp_path):
    """One `tdcbim audit` with a --logs group each for the learning tests, the trace, the
    composition and the best-curve logs, and --out, writes the very text that one audit
    per group printed; a BAD table: exit 1, the report still written, the BAD line on stderr."""
    folder, runs = tiny_run[0], range(2)
    evolution = [f"results/evolution/{c}/run{r}.mcap" for c in EVOLVED for r in runs]
    learning = [f"results/learning/{c}/run{r}.mcap" for c in LEARNERS for r in runs]
    tables = {name: f"{name}=results/tables/{name}.csv" for name in TABLES}
    groups = [
        [*evolution, "--table", tables["evolution"], "--table", tables["elites"]],
        [*learning, "--table", tables["learning"], "--table", tables["childhood"]],
        [*(f"results/traces/{t}.mcap" for t in TRACED), "--table", tables["traces"]],
        [
            *(f"results/composition/{c}/run{r}.mcap" for c in EVOLVED for r in runs),
            *("--table", tables["composition"], "--table", tables["followers"]),
        ],
        [*(f"results/best_curve/{c}/run{r}.mcap" for c in EVOLVED for r in runs), "--table", tables["best_curve"]],
    ]
    printed = ""
    for group in groups:
        one = run_cli("audit", *group, cwd=folder)
        assert one.returncode == 0, one.stdout + one.stderr
        printed += one.stdout
    out = run_cli(
        "audit", *groups[0], *(a for g in groups[1:] for a in ("--logs", *g)), "--out", tmp_path / "a.txt", cwd=folder
    )
    assert out.returncode == 0 and out.stdout == out.stderr == "", out.stdout + out.stderr
    assert (tmp_path / "a.txt").read_text() == printed == (folder / "results/audit.txt").read_text()
    swapped = tables["elites"].replace("elites.csv", "evolution.csv")
    out = run_cli("audit", *evolution, "--table", swapped, "--out", tmp_path / "b.txt", cwd=folder)
    said = (tmp_path / "b.txt").read_text().splitlines()
    assert out.returncode == 1 and len(said) == 6 + 1 and said[-1].startswith("BAD table elites"), said
    assert out.stdout == "" and out.stderr.splitlines() == said[-1:]


@pytest.mark.slow
def test_a_damaged_log_stops_every_job_that_reads_it_naming_the_file(tiny_run, tmp_path):
    folder = tmp_path / "copy"
    shutil.copytree(tiny_run[0], folder, symlinks=True)
    log = folder / "results/evolution/experts/run1.mcap"
    log.write_bytes(log.read_bytes()[:-200])  # truncated, and newer than what was made from it
    out = snakemake(folder, "--cores", "1", "--keep-going", *TINY_RUN)
    assert out.returncode != 0, out.stdout[-2000:]
    for job in ("aggregate_evolution", "learn/experts_run1"):
        said = (folder / f"results/logs/{job}.log").read_text()
        assert "run1.mcap" in said and "damaged log" in said and "Traceback" not in said, job
    assert not (folder / "results/tables/evolution.csv").exists()  # no table from part of the data


@pytest.mark.slow
@pytest.mark.parametrize(
    "bad, key",
    [
        ("learning_test: {steps: 1000, window: 5000}", "learning_test.window: 5000 is more than learning_test.steps"),
        ("trace: {childhood_steps: 60000}", "trace.childhood_steps: 60000 twice is more than life.childhood_steps"),
    ],
)
def test_learning_and_trace_lengths_are_checked_before_any_job(workdir, bad, key):
    (workdir / "bad.yaml").write_text(bad + "\n")
    out = snakemake(workdir, "--cores", "1", "-n", "--configfile", "bad.yaml")
    assert out.returncode != 0 and key in out.stdout + out.stderr


def _planned(out) -> dict[str, int]:
    """Job counts from a dry run's stats table ("job  count" lines; not a job's "threads: N")."""
    counts = {}
    for line in (out.stdout + out.stderr).splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit() and parts[0] not in ("total", "job") and parts[0][-1] != ":":
            counts[parts[0]] = int(parts[1])
    return counts


@pytest.mark.slow
@pytest.mark.parametrize(
    "change, reruns, keeps",
    [
        ("learning_test={repeats: 2}", "learn", "evolve"),
        ("trace={adult_steps: 100}", "trace", "learn"),
        ("evolution={mutation_sd: 0.3}", "evolve", None),
        ("best_curve={lives: 2}", "best_curve", "compose"),
    ],
)
def test_a_change_re_runs_only_the_stages_that_read_it(tiny_run, tmp_path, change, reruns, keeps):
    folder = tmp_path / "copy"
    shutil.copytree(tiny_run[0], folder, symlinks=True)
    plan = _planned(snakemake(folder, "-n", *TINY_RUN, "--config", change))
    assert plan.get(reruns, 0) > 0, plan
    if keeps:
        assert keeps not in plan, plan


@pytest.mark.slow
def test_the_snakefile_finds_its_own_config_when_run_from_elsewhere(tmp_path):
    """-s path/Snakefile, or path/workflow/Snakefile (the standard layout's, which includes
    it), from another folder reads path/config/config.yaml under the --configfile, as from
    the project's own folder: the same jobs and commands."""
    (tmp_path / "project").mkdir()
    folder = copy_workflow(tmp_path / "project")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()

    def plan(cwd, *args):
        out = snakemake(cwd, "-n", "-p", "--cores", "1", *args)
        assert out.returncode == 0, out.stderr[-2000:]
        return [line for line in (out.stdout + out.stderr).splitlines() if "tdcbim config --stage" in line]

    here = plan(folder, *TINY_RUN)
    for snakefile in ("Snakefile", "workflow/Snakefile"):
        there = plan(elsewhere, "-s", folder / snakefile, "--configfile", folder / "config/tiny.yaml")
        assert here and sorted(there) == sorted(here), snakefile  # the same jobs, in any order


@pytest.mark.slow
def test_the_test_folder_runs_the_tiny_config(tmp_path):
    """.test/config/config.yaml (the template's test config) is config/tiny.yaml, and
    --directory .test with it plans the tiny run's jobs there."""
    assert (ROOT / ".test/config/config.yaml").read_text() == (ROOT / "config/tiny.yaml").read_text()
    folder = copy_workflow(tmp_path)
    shutil.copytree(ROOT / ".test", folder / ".test")

    def plan(*args):
        out = snakemake(folder, "-n", "-p", "--cores", "1", *args)
        assert out.returncode == 0, out.stderr[-2000:]
        return sorted(line for line in (out.stdout + out.stderr).splitlines() if "tdcbim " in line)

    assert plan("--directory", ".test", "--configfile", ".test/config/config.yaml") == plan(*TINY_RUN)


@pytest.mark.slow
def test_a_changed_table_stops_the_workflow_before_the_summary(tiny_run, tmp_path):
    folder = tmp_path / "copy"
    shutil.copytree(tiny_run[0], folder, symlinks=True)
    table = folder / "results/tables/evolution.csv"
    lines = table.read_text().splitlines(keepends=True)
    fields = lines[1].split(",")
    fields[4] = "0.99"  # one fitness
    table.write_text("".join([lines[0], ",".join(fields), *lines[2:]]))
    summary = (folder / "results/summary.md").read_bytes()
    out = snakemake(folder, "--cores", "1", *TINY_RUN)
    assert out.returncode != 0
    assert "results/audit.txt: results/tables/evolution.csv changed since it was written" in out.stderr
    assert "BAD table evolution" in (folder / "results/logs/audit.log").read_text()
    assert not (folder / "results/audit.txt").exists()  # it never says OK about the edited table
    assert (folder / "results/summary.md").read_bytes() == summary  # not rebuilt from it


@pytest.mark.slow
def test_a_deleted_log_is_made_again_and_audited(tiny_run, tmp_path):
    """Snakemake alone would not re-make a missing intermediate file ("Nothing to be
    done"): the default target names every file the audit reads, so it is made again and
    the audit runs again; the report, stale, stays where it is until then."""
    folder = tmp_path / "copy"
    shutil.copytree(tiny_run[0], folder, symlinks=True)
    (folder / "results/evolution/experts/run1.mcap").unlink()
    out = snakemake(folder, "-n", *TINY_RUN)
    assert out.returncode == 0, out.stderr[-2000:]
    said = "results/audit.txt: results/evolution/experts/run1.mcap is gone since it was written; the audit runs again"
    assert said in out.stderr
    plan = _planned(out)
    assert plan.get("evolve") == 1 and plan.get("audit") == 1 and plan.get("summary") == 1, plan
    assert (folder / "results/audit.txt").read_bytes() == (tiny_run[0] / "results/audit.txt").read_bytes()


@pytest.mark.slow
def test_a_table_changed_under_an_older_time_is_audited_again(tiny_run, tmp_path):
    """A table whose bytes changed but whose time did not pass the report's: the audit's
    parameter (one sha256 of what it reads) has changed, so the audit runs again."""
    folder = tmp_path / "copy"
    shutil.copytree(tiny_run[0], folder, symlinks=True)
    table = folder / "results/tables/traces.csv"
    was = table.stat()
    table.write_bytes(table.read_bytes().replace(b"\n", b"\r\n", 1))
    os.utime(table, ns=(was.st_atime_ns, was.st_mtime_ns))
    out = snakemake(folder, "-n", *TINY_RUN)
    assert out.returncode == 0, out.stderr[-2000:]
    assert "results/audit.txt: results/tables/traces.csv changed since it was written" in out.stderr
    plan = _planned(out)
    assert plan.get("audit") == 1 and plan.get("summary") == 1 and "aggregate_traces" not in plan, plan
    assert "Params have changed since last execution" in out.stdout + out.stderr


def _tree(folder) -> dict[str, tuple[int, bytes]]:
    """Every file under `folder` but Snakemake's own records (.snakemake/): its time and bytes."""
    return {
        str(p.relative_to(folder)): (p.stat().st_mtime_ns, p.read_bytes())
        for p in sorted(folder.rglob("*"))
        if p.is_file() and ".snakemake" not in p.relative_to(folder).parts
    }


@pytest.mark.slow
def test_a_dry_run_and_lint_change_no_file_where_the_audit_is_stale(workdir):
    """A report that names a log gone since: a dry run and --lint say so, and neither
    removes or writes a file (nothing is done while Snakemake reads the Snakefile)."""
    (workdir / "results").mkdir()
    gone = "results/evolution/experts/run1.mcap"
    (workdir / "results/audit.txt").write_text(f"OK  {gone}  (12 messages, sha256 {'0' * 64})\n")
    before = _tree(workdir)
    said = f"results/audit.txt: {gone} is gone since it was written; the audit runs again"
    for args in (("-n", "--cores", "1"), ("--lint",)):
        out = snakemake(workdir, *args, *TINY_RUN)
        assert out.returncode == 0 and said in out.stderr, out.stdout[-2000:] + out.stderr[-2000:]
        assert _tree(workdir) == before, args
    assert "Congratulations" in out.stdout + out.stderr


@pytest.mark.slow
def test_a_log_of_another_config_stops_the_workflow_naming_it(tiny_run, tmp_path):
    folder = tmp_path / "copy"
    shutil.copytree(tiny_run[0], folder, symlinks=True)
    seed1 = yaml.safe_load((folder / "results/config/evolve.yaml").read_text())  # the run's resolved config
    seed = seed1["experiment"]["seed"]
    seed1["experiment"]["seed"] = seed + 1
    (tmp_path / "seed1.yaml").write_text(yaml.safe_dump(seed1))
    log = folder / "results/evolution/experts/run1.mcap"
    args = ("--config", tmp_path / "seed1.yaml", "--condition", "experts", "--run", 1, "--out", tmp_path / "s1.mcap")
    assert run_cli("evolve", *args, "--quiet").returncode == 0
    shutil.copy(tmp_path / "s1.mcap", log)
    summary = (folder / "results/summary.md").read_bytes()
    out = snakemake(folder, "--cores", "1", "--keep-going", *TINY_RUN)
    assert out.returncode != 0
    said = (
        f"tdcbim: error: {log.relative_to(folder)}: made with another config than results/config/evolve.yaml "
        f"(experiment.seed: {seed + 1} in the log, {seed} in results/config/evolve.yaml)\n"
    )
    assert (folder / "results/logs/aggregate_evolution.log").read_text() == said
    assert "made with another config" in (folder / "results/logs/learn/experts_run1.log").read_text()
    assert (folder / "results/summary.md").read_bytes() == summary and not (folder / "results/audit.txt").exists()


@pytest.mark.slow
def test_the_slurm_profile_plans_every_job_of_the_paper_scale(workdir):
    """The SLURM executor plugin is in the lock: through workflow/profiles/slurm, a dry run of the
    paper scale plans the same jobs as a local one (nothing is submitted)."""
    paper = ("--configfile", "config/paper.yaml")
    local = snakemake(workdir, "-n", "--cores", "2", *paper)
    slurm = snakemake(workdir, "-n", "--profile", "workflow/profiles/slurm", *paper)
    assert local.returncode == 0 and slurm.returncode == 0, slurm.stderr[-2000:]
    plan = _planned(slurm)
    assert plan == _planned(local) and plan["evolve"] == 30 and plan["learn"] == 50, plan
    said = re.search(r"the same (\d+) jobs", " ".join((ROOT / "docs/cluster.md").read_text().split()))
    assert said and int(said[1]) == sum(plan.values()), "docs/cluster.md's job count is not the dry run's"


# a stand-in for sbatch: runs the job script in the background, on this machine, in the
# shared folder (the working directory), and prints its process id as the job id
SUBMIT = """#!/bin/bash
nohup bash "$1" > "$1.out" 2>&1 &
echo $!
"""

spec = importlib.util.spec_from_file_location("compare_runs", ROOT / "tools/compare_runs.py")
compare_runs = importlib.util.module_from_spec(spec)
spec.loader.exec_module(compare_runs)


@pytest.mark.slow
def test_the_tiny_config_through_a_cluster_executor_is_the_local_run_byte_for_byte(tiny_run, tmp_path):
    """Snakemake's cluster-generic executor submits each job of a rule that is not local
    (the learning tests in groups) to a submit script that runs it apart, on the shared
    folder. The tiny run less one GA run's log (reinforcers run 0) and one learning test's
    log (the flat learner's run 0): one job of each submitted rule runs again (evolve,
    trace, compose, best_curve, and the two learning tests as one group job), and every
    local job after them. Its logs, tables, summary and figures are those of the local run."""
    folder = copy_workflow(tmp_path)
    for name in ("results", "figures"):
        shutil.copytree(tiny_run[0] / name, folder / name)  # copy2: the times stay, nothing is newer
    remade = [folder / "results/evolution/reinforcers/run0.mcap", folder / "results/learning/flat/run0.mcap"]
    for log in remade:
        log.unlink()
    (folder / "submit.sh").write_text(SUBMIT)
    cluster = ("--executor", "cluster-generic", "--cluster-generic-submit-cmd", "bash submit.sh", "--jobs", "2")
    cluster += ("--seconds-between-status-checks", "1")  # 10 s by default: a wait after each job
    out = snakemake(folder, *cluster, "--group-components", "learn=2", "--latency-wait", "10", *TINY_RUN)
    assert out.returncode == 0, out.stderr[-3000:]
    said = out.stdout + out.stderr
    submitted = re.findall(r"^Submitted (job|group job) ", said, flags=re.M)
    assert sorted(submitted) == ["group job", "job", "job", "job", "job"], said[-3000:]
    ran = set(re.findall(r"^(?:local)?rule (\w+):", said, flags=re.M))  # a group's rules are not named
    assert {"evolve", "trace", "compose", "best_curve", "aggregate_learning", "audit", "summary", "fig3b"} <= ran, ran
    assert all(log.is_file() for log in remade)
    differences, logs, files = compare_runs.compare(tiny_run[0], folder)
    assert differences == [] and (logs, files) == (30, 11), differences  # 6 composition, 6 best-curve logs; 8 figures
    # the audit's parameter is the one it ran with, the remade logs' sha256s: nothing to do
    again = snakemake(folder, "-n", *TINY_RUN)
    assert again.returncode == 0 and "Nothing to be done" in again.stdout + again.stderr, again.stderr[-2000:]


@pytest.mark.slow
def test_the_adult_sweep_target_reads_the_run_s_evolution_logs_and_leaves_the_run_alone(tiny_run, tmp_path):
    """`snakemake adult_sweep` over a finished run: one adult-sweep job per run of the two
    conditions whose selector learns as an adult, its table, its audit (a replayed
    sample, OK) and its read-out; no GA run again, and no file of the default target
    changed."""
    folder = tmp_path / "copy"
    shutil.copytree(tiny_run[0], folder, symlinks=True)
    before = outputs(folder)
    out = snakemake(folder, "adult_sweep", "--cores", "2", *TINY_RUN)
    assert out.returncode == 0, out.stderr[-2000:]
    assert "rule evolve:" not in out.stderr and "rule adult_sweep_life:" in out.stderr
    runs = yaml.safe_load((folder / "config/tiny.yaml").read_text())["experiment"]["runs"]
    logs = sorted(folder.glob("results/adult_sweep/*/run*.mcap"))
    assert [p.relative_to(folder / "results/adult_sweep").as_posix() for p in logs] == sorted(
        f"{c}/run{r}.mcap" for c in ("reinforcers", "experts") for r in range(runs)
    )
    audit = (folder / "results/adult_sweep/audit.txt").read_text().splitlines()
    assert len(audit) == 2 * runs * 2 + 1 and all(line.startswith("OK") for line in audit), audit
    assert "## reinforcers" in (folder / "results/adult_sweep/summary.md").read_text()
    assert {k: v for k, v in outputs(folder).items() if k in before} == before

"""The command line: one JSON line from `life`, clear one-line errors with exit 2 (in this
process, through `tdcbim.cli.main`; `python -m tdcbim` itself: the smoke tests below)."""

import gc
import json

import pytest

from helpers import TINY, tdcbim
from helpers import run_cli as run
from tdcbim import cli


@pytest.mark.slow
@pytest.mark.parametrize(
    "args, status, needle",
    [
        (["life", "--condition", "flat", "--seed", "1", "--config", "missing.yaml"], 2, "no such file"),
        (["oracle"], 0, ""),
    ],
)
def test_python_m_tdcbim_runs_the_command_line(args, status, needle):
    """A smoke test of `python -m tdcbim` in a process of its own: the in-process calls'
    exit status and output, here from the real entry point."""
    out = tdcbim(*args)
    assert (out.returncode, out.stdout, out.stderr) == run(*args)
    assert out.returncode == status and needle in out.stderr and "Traceback" not in out.stderr


def test_life_prints_one_json_line(tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text("life: {childhood_steps: 2000, adult_steps: 1000}\n")
    out = run("life", "--condition", "reinforcers", "--seed", "4", "--config", str(cfg), "--json")
    assert out.returncode == 0, out.stderr
    lines = out.stdout.strip().splitlines()
    assert len(lines) == 1
    data = json.loads(lines[0])
    assert data["condition"] == "reinforcers" and data["seed"] == 4
    assert len(data["performance"]) == 6
    assert data["fitness"] == pytest.approx(sum(data["performance"]) / 6)
    again = json.loads(run("life", "--condition", "reinforcers", "--seed", "4", "--config", str(cfg), "--json").stdout)
    assert again["fitness"] == data["fitness"]


def test_life_reports_the_childhood_of_the_reinforcers_only(tmp_path):
    """The reinforcers' "childhood" holds its C3/C4 values (4 windows: start and end are
    one window each); the other conditions have none, "childhood": null."""
    cfg = tmp_path / "c.yaml"
    cfg.write_text("life: {childhood_steps: 20000, window: 5000, adult_steps: 500}\n")
    out = run("life", "--condition", "reinforcers", "--seed", "1", "--config", str(cfg), "--json")
    assert out.returncode == 0, out.stderr
    child = json.loads(out.stdout)["childhood"]
    assert (child["windows"], child["window_steps"], child["edge_windows"]) == (4, 5000, 1)
    for key in ("nmi_start", "nmi_end", "track_start", "track_end"):
        assert 0.0 <= child[key] <= 1.0, key
    assert len(child["experts_end"]) == 3 and all(0 <= e < 3 for e in child["experts_end"])
    assert child["distinct_end"] is (len(set(child["experts_end"])) == 3)
    text = run("life", "--condition", "reinforcers", "--seed", "1", "--config", str(cfg)).stdout
    assert f"start {child['nmi_start']:.4f}, end {child['nmi_end']:.4f}" in text
    assert f"start {child['track_start']:.4f}, end {child['track_end']:.4f}" in text
    out = run("life", "--condition", "experts", "--seed", "1", "--config", str(cfg), "--json")
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["childhood"] is None
    assert "childhood" not in run("life", "--condition", "experts", "--seed", "1", "--config", str(cfg)).stdout


def test_genome_file_is_used(tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text("life: {adult_steps: 500}\n")
    genome = tmp_path / "g.json"
    genome.write_text(json.dumps([0.0] * 222))
    out = run("life", "--condition", "experts", "--seed", "1", "--config", str(cfg), "--genome", str(genome), "--json")
    assert out.returncode == 0, out.stderr
    genome.write_text(json.dumps([0.0] * 5))
    out = run("life", "--condition", "experts", "--seed", "1", "--genome", str(genome))
    assert out.returncode == 2 and "--genome: a experts genome has 222 genes" in out.stderr


@pytest.mark.parametrize(
    "args, needle",
    [
        (["life", "--condition", "bogus", "--seed", "1"], "--condition: invalid choice"),
        (["life", "--condition", "flat", "--seed", "-1"], "--seed must be a non-negative integer"),
        (["life", "--condition", "flat", "--seed", "1.5"], "--seed must be a non-negative integer"),
        (["life", "--condition", "flat", "--seed", "1", "--config", "missing.yaml"], "no such file"),
        (["bench", "--steps", "0"], "--steps must be a positive integer"),
        (["life", "--seed", "1"], "--condition"),
    ],
)
def test_bad_arguments_give_one_line_and_exit_2(args, needle):
    out = run(*args)
    assert out.returncode == 2
    assert needle in out.stderr
    assert "Traceback" not in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1


def test_bad_config_value_names_the_key(tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text("learning: {gamma: 2}\n")
    out = run("life", "--condition", "flat", "--seed", "1", "--config", str(cfg))
    assert out.returncode == 2
    assert "learning.gamma: 2.0 is outside the allowed range [0.0, 0.999]" in out.stderr
    assert "Traceback" not in out.stderr


def test_bench_json_has_the_promised_keys():
    quick = ("--steps", "20000", "--reference-steps", "200", "--lives", "1", "--parallel-lives", "2")
    out = run("bench", "--json", *quick)
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert {"kernel_steps_per_s", "reference_steps_per_s", "ratio", "life_steps_per_s", "workload"} <= set(data)
    assert data["parallel_threads"] == 2 and data["parallel_speedup"] > 0
    assert "2 whole lives" in data["parallel_workload"]
    assert "1 whole reinforcers lives" in data["workload"]
    assert data["kernel_steps_per_s"] > data["reference_steps_per_s"]
    runs = data["kernel_runs_steps_per_s"]
    assert data["kernel_steps_per_s"] == max(runs) and f"best of {len(runs)} x 20000 steps" in data["workload"]


def test_every_named_table_has_a_builder():
    from tdcbim.data.catalog import CATALOG, STUDY_TABLES, TABLES

    assert TABLES + STUDY_TABLES == tuple(CATALOG) and all(callable(t.builder) for t in CATALOG.values())


def test_bench_profile_splits_a_generation_where_its_steps_run():
    from tdcbim.config import Config
    from tdcbim.experiments import bench

    cfg = Config.from_dict(TINY)
    child = bench.profile_generation(cfg, "reinforcers")
    adult = bench.profile_generation(cfg, "experts")
    parts = {"childhood steps", "adult steps", "random numbers", "python in a life", "GA, checkpoint, log"}
    assert set(child) == set(adult) == parts
    assert child["childhood steps"] > 0 and adult["childhood steps"] == 0  # experts have no childhood
    assert all(v > 0 for k, v in adult.items() if k != "childhood steps")
    start = bench.startup(cfg)
    assert set(start) == {"interpreter", "import", "oracle", "kernel_load"} and all(v > 0 for v in start.values())


def test_main_returns_each_status_and_runs_twice_in_one_process(capsys):
    """`main` returns the exit status (no SystemExit), each call with a fresh parser."""
    from tdcbim import __version__
    from tdcbim.cli import main

    for _ in range(2):
        assert main(["oracle"]) == 0
        assert len(capsys.readouterr().out.splitlines()) == 6
        assert main(["life", "--seed", "1"]) == 2
        assert capsys.readouterr().err == "tdcbim: error: the following arguments are required: --condition\n"
        assert main(["aggregate", __file__, "--out", "y"]) == 2  # a log that is there (it is not read)
        assert capsys.readouterr().err == "tdcbim: error: --out: expected NAME=CSV, got 'y'\n"
        assert main(["--help"]) == 0
        assert capsys.readouterr().out.startswith("usage: tdcbim [-h] [--version] command ...")
        assert main(["--version"]) == 0
        assert capsys.readouterr().out == f"tdcbim {__version__}\n"


def test_a_command_runs_with_few_collections_and_leaves_the_thresholds_as_they_were(monkeypatch, capsys):
    """A command runs under cli.FEW_COLLECTIONS; the caller's thresholds come back after
    it, also when it fails."""
    from tdcbim.cli import config as commands

    seen, before = [], gc.get_threshold()
    real = commands.cmd_oracle
    monkeypatch.setattr(commands, "cmd_oracle", lambda args: seen.append(gc.get_threshold()) or real(args))
    assert cli.main(["oracle"]) == 0 and seen == [cli.FEW_COLLECTIONS] != [before]
    assert gc.get_threshold() == before
    with pytest.raises(RuntimeError), cli.few_collections():
        raise RuntimeError
    assert gc.get_threshold() == before


def test_every_command_is_in_one_command_module():
    """cli.MODULES names each command's module once, so no command falls back to importing all of them."""
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    named = [c for commands in cli.MODULES.values() for c in commands]
    assert sorted(named) == sorted(sub.choices), set(named) ^ set(sub.choices)
    for module, commands in cli.MODULES.items():
        only = cli.build_parser((module,))
        own = next(a for a in only._actions if a.dest == "command")
        assert sorted(own.choices) == sorted(commands), module


@pytest.mark.parametrize(
    "old, new", [("beyond", "study"), ("beyond-summary", "study-summary"), ("beyond-figure", "study-figure")]
)
def test_an_old_command_name_runs_its_new_command_and_says_so(old, new, capsys):
    """The studies' commands keep their old names (argparse aliases): the same command, named in --help."""
    parser = cli.build_parser(cli.modules_for([old]))
    sub = next(a for a in parser._actions if a.dest == "command")
    assert sub.choices[old] is sub.choices[new] and cli.modules_for([old]) == cli.modules_for([new])
    assert cli.main([old, "--help"]) == 0
    assert f"The old name `tdcbim {old}` still works." in " ".join(capsys.readouterr().out.split())
    assert f"{new} ({old})" in parser.format_help()


def _no_map(name: str) -> OSError:
    """What llvmlite raises when dlopen cannot map its library for want of memory: its own
    OSError, raised while handling dlopen's."""
    try:
        raise OSError(f"/site-packages/{name}: failed to map segment from shared object")
    except OSError:
        try:
            raise OSError(f"Could not find/load shared object file '{name}' from resource location")
        except OSError as exc:
            return exc


@pytest.mark.parametrize(
    "failure, why",
    [
        (_no_map("libllvmlite.so"), "libllvmlite.so: failed to map segment from shared object"),
        (MemoryError(), "MemoryError"),
        (ImportError("libscipy_openblas64_.so: failed to map segment from shared object"), "libscipy_openblas64_.so: "),
    ],
)
def test_out_of_memory_while_starting_is_one_line_and_exit_3(monkeypatch, capsys, failure, why):
    """The CLI's layers load in `main` (importing tdcbim.cli loads none), so a start that
    runs out of memory (`ulimit -v`: llvmlite or numpy cannot be mapped, a MemoryError
    while importing) ends in one line and exit status 3, nothing written."""

    def fail(modules):
        raise failure

    monkeypatch.setattr(cli, "build_parser", fail)
    assert cli.main(["evolve", "--help"]) == cli.OUT_OF_MEMORY == 3
    out, err = capsys.readouterr()
    assert out == "" and len(err.splitlines()) == 1
    assert err.startswith(f"tdcbim: out of memory while starting ({why}") and err.endswith(")\n")


def test_a_start_that_fails_otherwise_is_not_called_out_of_memory(monkeypatch):
    def fail(modules):
        raise ImportError("No module named 'numba'")

    monkeypatch.setattr(cli, "build_parser", fail)
    with pytest.raises(ImportError, match="numba"):
        cli.main(["evolve", "--help"])


def test_out_of_memory_while_running_is_one_line_and_exit_3(monkeypatch, capsys, tmp_path):
    from tdcbim.cli import config as commands

    def fail(args):
        raise MemoryError

    monkeypatch.setattr(commands, "cmd_config", fail)
    assert cli.main(["config", "--out", str(tmp_path / "c.yaml")]) == 3
    assert capsys.readouterr().err == "tdcbim: error: out of memory\n"
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_python_m_tdcbim_under_ulimit_v_is_one_line():
    """The issue's machine: `ulimit -v 250000` (kB) leaves no room for llvmlite (or numpy);
    `python -m tdcbim --version` and `aggregate` say so in one line, exit 3, no traceback."""
    import resource

    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (250_000 * 1024, resource.getrlimit(resource.RLIMIT_AS)[1]))

    for args in (["--version"], ["aggregate"]):
        out = tdcbim(*args, preexec_fn=limit)
        assert out.returncode == 3, out.stderr[-2000:]
        assert out.stdout == "" and len(out.stderr.splitlines()) == 1
        assert out.stderr.startswith("tdcbim: out of memory while starting (") and "ulimit -v 250000)" in out.stderr

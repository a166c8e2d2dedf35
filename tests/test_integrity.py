"""Integrity, round three (issue 22): what a log says must agree with what it holds, every
output is checked, and bad input ends in one line, never a traceback. Each refusal is
checked for its exact line, its exit status, and that nothing was written or changed."""

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from helpers import TINY, copy_workflow, rewrite_log
from tdcbim.cli import main
from tdcbim.config import Config, ConfigError
from tdcbim.data.audit import stale_report
from tdcbim.data.logs import read_messages, read_metadata
from tdcbim.data.provenance import log_config, sidecar
from tdcbim.experiments.evolution import generation_seeds, reevaluation_seeds
from tdcbim.experiments.jobs import learn, trace
from tdcbim.experiments.resumable import checkpoint_path
from tdcbim.experiments.studies import run_arm
from tdcbim.experiments.sweep import points

SEED1 = dict(TINY, experiment=dict(TINY["experiment"], seed=1))
DEEP = "[" * 100_000 + "]" * 100_000  # JSON and YAML nested past Python's recursion limit


@pytest.fixture(scope="module")
def made(tmp_path_factory, tiny_log):
    """Tiny experts runs 0 and 1; experts run 1 with seed 1 and its learning tests; the
    hand-made reinforcers' trace; the configs. The evolution logs are copies of the
    session's (conftest.tiny_log: the same bytes as evolving them here)."""
    d = tmp_path_factory.mktemp("made")
    (d / "tiny.yaml").write_text(yaml.safe_dump(TINY))
    cfg, seed1 = Config.from_dict(TINY), Config.from_dict(SEED1)
    runs = {"e0": (0, TINY["experiment"]["seed"]), "e1": (1, TINY["experiment"]["seed"]), "s1": (1, 1)}
    logs = {name: Path(shutil.copyfile(tiny_log("experts", *job), d / f"{name}.mcap")) for name, job in runs.items()}
    logs["h"] = trace(cfg, [], d / "h.mcap", progress=None, learner="handmade")
    logs["ls1"] = learn(seed1, "experts", 1, d / "ls1.mcap", logs["s1"], progress=None)
    return d, logs


def refused(capsys, argv, status: int, said: str) -> None:
    """`tdcbim ARGV` in-process ends with exit `status` and stderr exactly `tdcbim: error: <said>`."""
    assert main([str(a) for a in argv]) == status
    assert capsys.readouterr().err == f"tdcbim: error: {said}\n"


def snapshot(*folders):
    return {p: p.read_bytes() for f in folders for p in sorted(f.iterdir()) if p.is_file()}


def rewrite(src, dst, edit=None, meta=None, config=None):
    """helpers.rewrite_log, the run metadata record through meta(record)."""
    return rewrite_log(
        src, dst, edit, (lambda name, record: meta(record) if name == "run" else record) if meta else None, config
    )


def no_fingerprint(meta):
    return {k: v for k, v in meta.items() if k != "fingerprint"}


def seed(value):
    return lambda c: c | {"experiment": c["experiment"] | {"seed": value}}


# ---- 1. an output that is an input, through a link too, is refused by every command


def test_an_output_that_is_an_input_or_a_link_to_one_is_refused(made, tmp_path, capsys):
    d, logs = made
    e0 = logs["e0"]
    link, hard = tmp_path / "link.json", tmp_path / "hard.csv"
    link.symlink_to(e0)
    os.link(e0, hard)
    before = snapshot(d, tmp_path)
    also = "write the output elsewhere"
    refused(capsys, ["genome", "--out", e0, e0], 2, f"--out: {e0} is also an input; {also}")
    refused(capsys, ["genome", "--out", link, e0], 2, f"--out: {link} is also an input ({e0}, the same file); {also}")
    refused(capsys, ["genome", "--out", hard, e0], 2, f"--out: {hard} is also an input ({e0}, the same file); {also}")
    said = f"--out evolution: {hard} is also an input ({e0}, the same file); {also}"
    refused(capsys, ["aggregate", e0, "--out", f"evolution={hard}"], 2, said)
    record = sidecar(tmp_path / "x.csv")  # an output too
    os.link(e0, record)
    said = f"--out elites: {record} is also an input ({e0}, the same file); {also}"
    refused(capsys, ["aggregate", e0, "--out", f"elites={tmp_path / 'x.csv'}"], 2, said)
    record.unlink()
    assert snapshot(d, tmp_path) == before


def test_a_tables_provenance_record_is_an_input_too(made, tmp_path, capsys):
    d, logs = made
    table, elites = tmp_path / "evolution.csv", tmp_path / "elites.csv"
    assert main(["aggregate", str(logs["e0"]), "--out", f"evolution={table}", "--out", f"elites={elites}"]) == 0
    capsys.readouterr()
    before = snapshot(tmp_path)
    side = sidecar(table)
    argv = ["summarize", "--evolution", table, "--elites", elites, "--md", side, "--csv", tmp_path / "s.csv"]
    refused(capsys, argv, 2, f"--md: {side} is also an input; write the output elsewhere")
    argv = ["audit", logs["e0"], "--table", f"evolution={table}", "--out", side]
    refused(capsys, argv, 2, f"--out: {side} is also an input; write the output elsewhere")
    assert snapshot(tmp_path) == before


def test_a_bad_output_is_refused_before_the_job_runs(made, tmp_path, capsys):
    """bench (minutes) and a job whose checkpoint beside its log cannot be written."""
    d, _ = made
    refused(
        capsys, ["bench", "--out", tmp_path], 2, f"--out: cannot write {tmp_path}: it is a folder, not a regular file"
    )
    out = tmp_path / "e.mcap"
    checkpoint_path(out).mkdir()
    argv = ["evolve", "--config", d / "tiny.yaml", "--condition", "experts", "--run", 0, "--out", out]
    said = f"--out: cannot write {checkpoint_path(out)}: it is a folder, not a regular file"
    refused(capsys, argv, 2, said)
    assert [p.name for p in tmp_path.iterdir()] == [checkpoint_path(out).name]


# ---- 2. what a log holds must be what its config gives its job


def test_a_log_whose_fingerprint_is_deleted_is_bad(made, tmp_path, capsys):
    """Only the published logs written before fingerprints lack one (BEFORE_FINGERPRINTS):
    a log whose fingerprint is deleted is refused by every reader, by name, and nothing
    is written (docs/checks.md)."""
    d, logs = made
    a = rewrite(logs["s1"], tmp_path / "a.mcap", meta=no_fingerprint)
    before = snapshot(d, tmp_path)
    said = f"{a}: no fingerprint in its metadata (only the published logs written before fingerprints have none)"
    said += "; re-run it"
    refused(capsys, ["aggregate", a, "--out", f"evolution={tmp_path / 'e.csv'}"], 1, said)
    assert main(["audit", str(a), str(logs["e0"])]) == 1
    assert capsys.readouterr().out.splitlines()[0] == f"BAD {said}"
    argv = ["learn", "--config", d / "tiny.yaml", "--condition", "experts", "--run", 1, "--evolution", a]
    refused(capsys, [*argv, "--out", tmp_path / "l.mcap"], 1, said)
    assert snapshot(d, tmp_path) == before


def test_a_log_whose_fingerprint_and_config_are_edited_back_is_refused(made, tmp_path, capsys):
    """A seed-1 log passed off as one of the tiny config (seed 11), its fingerprint made
    again for the edited attachment: its metadata's seed contradicts the attachment; with
    that edited too, the seeds of its lives do."""
    d, logs = made
    tiny = Config.from_dict(seed(11)(log_config(logs["s1"]))).fingerprint("evolve")
    a = rewrite(logs["s1"], tmp_path / "a.mcap", meta=lambda m: m | {"fingerprint": tiny}, config=seed(11))
    b = rewrite(
        logs["s1"], tmp_path / "b.mcap", meta=lambda m: m | {"fingerprint": tiny, "seed": "11"}, config=seed(11)
    )
    before = snapshot(d, tmp_path)
    out = ["--out", f"evolution={tmp_path / 'e.csv'}"]
    said = f"{a}: its metadata says seed 1, its config.yaml attachment experiment.seed 11"
    refused(capsys, ["aggregate", a, "--config", d / "tiny.yaml", *out], 1, said)
    held = next(read_messages(b, ["/evolution/generation"])).payload["seeds"][0][0]
    given = generation_seeds(Config.from_dict(TINY), "experts", 1, 0)[0][0]
    said = f"{b}: /evolution/generation message 0: seeds[0][0] is {held}, its config gives {given}"
    refused(capsys, ["aggregate", b, "--config", d / "tiny.yaml", *out], 1, said)
    assert main(["audit", str(b)]) == 1
    assert capsys.readouterr().out == f"BAD {said}\n"
    held = next(read_messages(b, ["/evolution/reevaluation"])).payload["seeds"][0]
    given = reevaluation_seeds(Config.from_dict(TINY), "experts", 1)[0]
    said = f"{b}: /evolution/reevaluation message 0: seeds[0] is {held}, its config gives {given}"
    argv = ["learn", "--config", d / "tiny.yaml", "--condition", "experts", "--run", 1, "--evolution", b]
    refused(capsys, [*argv, "--out", tmp_path / "l.mcap"], 1, said)  # learn reads the re-evaluation only
    assert snapshot(d, tmp_path) == before


def test_an_attachment_that_does_not_give_the_fingerprint_is_refused_without_a_config(made, tmp_path, capsys):
    d, logs = made
    edited = rewrite(logs["e0"], tmp_path / "e0.mcap", config=lambda c: c | {"arena": c["arena"] | {"side": 1.1}})
    said = f"{edited}: its config.yaml attachment does not give the fingerprint in its metadata"
    refused(capsys, ["aggregate", edited, "--out", f"evolution={tmp_path / 'e.csv'}"], 1, said)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["e0.mcap"]


@pytest.mark.parametrize("dropped", [("evolution_sha256",), ("evolution_log", "evolution_sha256")])
def test_a_learning_log_without_its_evolution_keys_is_bad(made, tmp_path, capsys, dropped):
    """Every learning-test log of an evolved learner names the evolution log it was made
    from (elites.source writes both keys); only the published ones made before it was
    recorded lack them (contents.BEFORE_EVOLUTION_SHA256, checked by config:
    test_provenance). One dropped is BAD, by name, beside its own evolution log too."""
    d, logs = made
    edited = rewrite(logs["ls1"], tmp_path / "l.mcap", meta=lambda m: {k: v for k, v in m.items() if k not in dropped})
    assert not set(dropped) & set(read_metadata(edited)["run"])
    before = snapshot(d, tmp_path)
    assert main(["audit", str(logs["s1"]), "--logs", str(edited)]) == 1
    lines = capsys.readouterr().out.splitlines()
    said = (
        f"its metadata names no {dropped[0]} (of the evolution log it was made from, which every learn log of "
        "experts names); re-run it"
    )
    assert lines[0].startswith(f"OK  {logs['s1']}  (") and lines[1] == f"BAD {edited}: {said}"
    refused(capsys, ["aggregate", edited, "--out", f"learning={tmp_path / 'l.csv'}"], 1, f"{edited}: {said}")
    assert snapshot(d, tmp_path) == before


def _drop_last_best(topic, p):
    return None if topic == "/evolution/best" and p["generation"] == 2 else p


def _short_genome(topic, p):
    return p | {"genome": p["genome"][:-1]} if topic == "/evolution/best" else p


def _other_steps(topic, p):
    return p | {"steps": 1000} if topic == "/learning/curve" and p["test"] == 1 else p


def _late_step(topic, p):
    return p | {"t": p["t"] + 1} if topic == "/trace/step" and (p["segment"], p["t"]) == ("task_1", 1100) else p


@pytest.mark.parametrize(
    "log, edit, table, said",
    [
        ("e0", _drop_last_best, "evolution", "holds 2 /evolution/best messages, its config gives 3"),
        (
            "e0",
            _short_genome,
            "evolution",
            "/evolution/best message 0: genome has shape (221,), its config gives shape (222,)",
        ),
        ("ls1", _other_steps, "learning", "/learning/curve message 6: steps is 1000, its config gives 1200"),
        ("h", _late_step, "traces", "/trace/step message 1050: t is 1101, its config gives 1100"),
    ],
)
def test_the_sizes_and_steps_a_log_holds_are_those_of_its_config(made, tmp_path, capsys, log, edit, table, said):
    _, logs = made
    crafted = rewrite(logs[log], tmp_path / "x.mcap", edit)
    refused(capsys, ["aggregate", crafted, "--out", f"{table}={tmp_path / 't.csv'}"], 1, f"{crafted}: {said}")
    assert [p.name for p in tmp_path.iterdir()] == ["x.mcap"]


def test_logs_of_one_table_made_by_other_code_give_a_warning_line(made, tmp_path, capsys):
    _, logs = made
    other = rewrite(logs["e1"], tmp_path / "e1.mcap", meta=lambda m: m | {"git_revision": "0" * 40})
    assert main(["aggregate", str(logs["e0"]), str(other), "--out", f"evolution={tmp_path / 'e.csv'}"]) == 0
    first, second = sorted([logs["e0"], other])
    revision = {logs["e0"]: read_metadata(logs["e0"])["run"]["git_revision"], other: "0" * 40}
    said = f"git_revision {revision[second]} here, {revision[first]} there"
    warning = f"tdcbim: warning: {second}: made by other code than {first} ({said}), read into one table"
    assert capsys.readouterr().err.splitlines()[0] == warning


# ---- 3. a table's record is trusted whole or not at all


def test_a_record_with_an_edited_config_or_kind_is_refused(made, tmp_path, capsys):
    """figure without --config draws with the record's config: an edited arena there is
    refused; the audit compares the whole record with the one its logs give."""
    _, logs = made
    table = tmp_path / "traces.csv"
    assert main(["aggregate", str(logs["h"]), "--out", f"traces={table}"]) == 0
    side = sidecar(table)
    record = json.loads(side.read_text())
    record["config"]["arena"]["side"] = 1.2
    side.write_text(json.dumps(record))
    before = snapshot(tmp_path)
    capsys.readouterr()
    said = f"{side}: its config does not give the fingerprint it names; build the table again with tdcbim aggregate"
    refused(capsys, ["figure", "fig4", "--traces", table, "--condition", "handmade", "--out", tmp_path / "f"], 1, said)
    record["fingerprint"] = Config.from_dict(record["config"]).fingerprint("trace")  # edited whole
    side.write_text(json.dumps(record))
    assert main(["audit", str(logs["h"]), "--table", f"traces={table}"]) == 1
    said = f"BAD table traces: {side}: does not name the logs the table is built from, or their config"
    assert capsys.readouterr().out.splitlines()[1] == said
    side.write_text(json.dumps(record | {"kind": "learn"}))
    said = f"{side}: says its logs are of kind 'learn'; the traces table's are 'trace'"
    refused(capsys, ["figure", "fig4", "--traces", table, "--condition", "handmade", "--out", tmp_path / "f"], 1, said)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(p.name for p in before)


def test_an_audit_report_goes_stale_when_a_tables_record_changes_or_goes(made, tmp_path, capsys):
    _, logs = made
    table, report = tmp_path / "evolution.csv", tmp_path / "audit.txt"
    assert main(["aggregate", str(logs["e0"]), "--out", f"evolution={table}"]) == 0
    assert main(["audit", str(logs["e0"]), "--table", f"evolution={table}", "--out", str(report)]) == 0
    side = sidecar(table)
    line = report.read_text().splitlines()[1]
    digests = [__import__("hashlib").sha256(p.read_bytes()).hexdigest() for p in (table, side)]
    assert line == f"OK  table evolution = {table}  (sha256 {digests[0]}, record {side} sha256 {digests[1]})"
    assert stale_report(report) is None
    assert main(["audit", str(logs["e0"]), "--table", f"evolution={table}", "--json"]) == 0
    item = json.loads(capsys.readouterr().out.splitlines()[1])
    assert (item["sha256"], item["record_sha256"]) == tuple(digests)
    side.write_text(side.read_text() + " ")
    assert stale_report(report) == f"{side} changed since it was written"
    side.unlink()
    assert stale_report(report) == f"{side} is gone since it was written"
    report.write_text(f"OK  table evolution = {table}  (sha256 {digests[0]})\n")  # an earlier report's line
    assert stale_report(report) == "it names no sha256 of a table's provenance record (written by an earlier tdcbim)"


# ---- 6. one line, never a traceback


def test_deeply_nested_json_or_yaml_is_one_line(made, tmp_path, capsys):
    d, logs = made
    deep = tmp_path / "deep.yaml"
    deep.write_text(DEEP)
    said = f"--config: config file {deep} is nested too deeply (past Python's recursion limit) to be a config"
    refused(capsys, ["life", "--condition", "experts", "--seed", 1, "--config", deep], 2, said)
    genome = tmp_path / "g.json"
    genome.write_text(DEEP)
    code = main(["life", "--condition", "experts", "--seed", "1", "--genome", str(genome)])
    err = capsys.readouterr().err
    assert code == 2 and len(err.splitlines()) == 1
    assert err.startswith(f"tdcbim: error: --genome: cannot read {genome}: maximum recursion depth exceeded")
    code = main(["config", "--json", DEEP, "--out", str(tmp_path / "c.yaml")])
    err = capsys.readouterr().err
    assert code == 2 and err.startswith("tdcbim: error: --json: not valid JSON (maximum recursion depth")
    table = tmp_path / "evolution.csv"
    assert main(["aggregate", str(logs["e0"]), "--out", f"evolution={table}"]) == 0
    sidecar(table).write_text(DEEP)
    capsys.readouterr()
    code = main(["figure", "fig3a", "--evolution", str(table), "--out", str(tmp_path / "f")])
    err = capsys.readouterr().err
    assert code == 1 and err.startswith(f"tdcbim: error: {sidecar(table)}: not a provenance record (RecursionError")
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "deep.yaml",
        "evolution.csv",
        "evolution.csv.provenance.json",
        "g.json",
    ]


def test_a_deeply_nested_checkpoint_is_ignored(made, tmp_path, capsys):
    d, logs = made
    out = tmp_path / "e0.mcap"
    checkpoint_path(out).write_text(DEEP)
    assert (
        main(["evolve", "--config", str(d / "tiny.yaml"), "--condition", "experts", "--run", "0", "--out", str(out)])
        == 0
    )
    assert f"ignoring unreadable checkpoint {checkpoint_path(out)} (maximum recursion depth" in capsys.readouterr().err
    assert out.read_bytes() == logs["e0"].read_bytes() and not checkpoint_path(out).exists()


def test_a_key_given_twice_in_a_yaml_file_is_refused_naming_the_key_and_file(made, tmp_path, capsys):
    _, logs = made
    dup = tmp_path / "dup.yaml"
    dup.write_text("evolution:\n  generations: 3\n  generations: 5\n")
    said = f"--config: config file {dup} is not valid YAML: the key 'generations' is given twice at line 3, column 3"
    refused(capsys, ["life", "--condition", "experts", "--seed", 1, "--config", dup], 2, said)
    argv = ["evolve", "--config", dup, "--condition", "experts", "--run", 0, "--out", tmp_path / "e.mcap"]
    refused(capsys, argv, 2, said)
    bad = tmp_path / "bad.yaml"
    bad.write_text("experiment: {seed: " + "1" * 5000 + "}\n")
    said = f"--config: config file {bad} is not valid YAML: Exceeds the limit (4300 digits) for integer string "
    code = main(["life", "--condition", "experts", "--seed", "1", "--config", str(bad)])  # a value its tag cannot make
    assert code == 2 and capsys.readouterr().err.startswith(f"tdcbim: error: {said}")
    bad.unlink()
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text("base: {}\npoints:\n  a: {}\n  a: {life: {n_experts: 2}}\n")
    said = f"{sweep} is not valid YAML: the key 'a' is given twice at line 4, column 3"
    with pytest.raises(ConfigError, match=f"^{re.escape(said)}$"):
        points(sweep)
    twice = rewrite(logs["e0"], tmp_path / "e0.mcap", config=lambda c: yaml.safe_dump(c).encode() + b"arena: {}\n")
    said = f"{twice}: its config.yaml attachment is not valid YAML: the key 'arena' is given twice at line "
    code = main(["aggregate", str(twice), "--out", f"evolution={tmp_path / 'e.csv'}"])
    err = capsys.readouterr().err
    assert code == 1 and err.startswith(f"tdcbim: error: {said}") and len(err.splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dup.yaml", "e0.mcap", "sweep.yaml"]


def test_the_snakefile_refuses_a_configfile_with_a_key_twice_or_yte(tmp_path):
    """Snakemake reads a --configfile itself; the Snakefile reads it again as tdcbim does.
    YTE templating runs before the Snakefile does (docs/provenance-checks.md): the marker
    its code writes shows it; the run is refused all the same."""
    folder = copy_workflow(tmp_path)
    dup, yte, marker = tmp_path / "dup.yaml", tmp_path / "yte.yaml", tmp_path / "ran"
    dup.write_text("evolution:\n  generations: 3\n  generations: 5\n")
    yte.write_text(f'__use_yte__: true\nexperiment:\n  seed: ?open("{marker}", "w").write("1")\n')
    said = {
        dup: f"config: config file {dup} is not valid YAML: the key 'generations' is given twice at line 3, column 3",
        yte: f"config: config file {yte}: __use_yte__ asks for YTE templating, which runs the Python the file holds; "
        "a config is plain YAML",
    }
    for config, line in said.items():
        out = subprocess.run(
            [sys.executable, "-m", "snakemake", "-n", "--cores", "1", "--configfile", str(config)],
            cwd=folder,
            capture_output=True,
            text=True,
        )
        said = out.stdout + out.stderr
        assert out.returncode == 1 and line in said.splitlines(), said[-2000:]
        assert "Traceback" not in said and not (folder / "results").exists()
    assert marker.read_text() == "1"


def test_study_summary_and_figure_refuse_the_wrong_tables(made, tmp_path, capsys):
    d, logs = made
    arm = run_arm(Config.from_dict(TINY), "handmade_td", tmp_path / "arm.mcap", progress=None)
    t = {name: tmp_path / f"{name}.csv" for name in ("arms", "learning", "childhood")}
    outs = [f"beyond_arms={t['arms']}", f"learning={t['learning']}", f"beyond_childhood={t['childhood']}"]
    assert main(["aggregate", str(arm), *[a for o in outs for a in ("--out", o)]]) == 0
    other = tmp_path / "other.csv"
    assert main(["aggregate", str(logs["ls1"]), "--out", f"learning={other}"]) == 0
    capsys.readouterr()
    before = snapshot(tmp_path)
    files = ["--md", tmp_path / "s.md", "--csv", tmp_path / "s.csv", "--metrics", tmp_path / "m.csv"]
    summary = ["study-summary", "--study", "ablation", *files]
    swapped = ["--arms", t["learning"], "--learning", t["arms"], "--childhood", t["childhood"]]
    said = f"{t['learning']}: is the learning table, not the beyond_arms table (learning.csv.provenance.json)"
    refused(capsys, [*summary, *swapped], 1, said)
    refused(capsys, ["study-figure", "ablation", *swapped, "--out", tmp_path / "f"], 1, said)
    mixed = ["--arms", t["arms"], "--learning", other, "--childhood", t["childhood"]]
    refused(capsys, [*summary, *mixed], 1, f"--learning {other}: built from other logs than --arms {t['arms']}")
    right = ["--arms", t["arms"], "--learning", t["learning"], "--childhood", t["childhood"]]
    said = f"--md: {t['arms']} is also an input; write the output elsewhere"
    old = "beyond-summary"  # the old names still work
    refused(capsys, [old, "--study", "ablation", *right, "--md", t["arms"], *files[2:]], 2, said)
    said = "argument --out: an empty path; expected a file name"
    refused(capsys, ["beyond-figure", "ablation", *right, "--out", ""], 2, said)
    assert snapshot(tmp_path) == before


# ---- 7. reliability (issue 37): aliases, sizes, outputs and names, each one line


def alias_bomb(levels: int = 9) -> str:
    """The 429-byte alias bomb of the issue: 9 anchors, each a list of ten aliases of the
    one before, under evolution.population: 10^9 values once expanded."""
    text = "evolution:\n  population: [&a0 [1,1,1,1,1,1,1,1,1,1]"
    for i in range(1, levels):
        text += f", &a{i} [" + ",".join([f"*a{i - 1}"] * 10) + "]"
    return text + "]\n"


def test_a_yaml_alias_bomb_is_refused_in_one_line_by_every_reader(made, tmp_path, capsys):
    """--config of every command, config/sweep.yaml and a log's config.yaml attachment: each
    refused in well under a second (it parses in milliseconds; an error message that
    printed its value walked 10^9 leaves), one line, nothing written."""
    import time

    d, logs = made
    bomb = tmp_path / "bomb.yaml"
    bomb.write_text(alias_bomb())
    assert len(bomb.read_bytes()) == 429
    said = f"--config: config file {bomb} holds YAML aliases that expand it past 100,000 values (an alias bomb)"
    start = time.perf_counter()
    refused(capsys, ["config", "--config", bomb, "--out", tmp_path / "c.yaml"], 2, said)
    refused(capsys, ["life", "--condition", "experts", "--seed", 1, "--config", bomb], 2, said)
    argv = ["evolve", "--config", bomb, "--condition", "experts", "--run", 0, "--out", tmp_path / "e.mcap"]
    refused(capsys, argv, 2, said)
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text("base: {}\npoints:\n  a:\n" + "".join(f"    {line}\n" for line in alias_bomb().splitlines()))
    with pytest.raises(ConfigError, match="holds YAML aliases that expand it past 100,000 values"):
        points(sweep)
    bombed = rewrite(logs["e0"], tmp_path / "e0.mcap", config=lambda c: alias_bomb().encode())
    said = f"{bombed}: its config.yaml attachment holds YAML aliases that expand it past 100,000 values (an alias bomb)"
    refused(capsys, ["aggregate", bombed, "--out", f"evolution={tmp_path / 'e.csv'}"], 1, said)
    assert main(["audit", str(bombed)]) == 1
    assert capsys.readouterr().out == f"BAD {said}\n"
    assert time.perf_counter() - start < 5  # six refusals, each in milliseconds but the audit's
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bomb.yaml", "e0.mcap", "sweep.yaml"]


def test_aliases_past_the_budget_are_refused_and_a_few_are_read(tmp_path, capsys):
    many = tmp_path / "many.yaml"
    anchors = ", ".join(f"&a{i} 1" for i in range(101))
    many.write_text(f"a: [{anchors}]\nb: [{', '.join(f'*a{i}' for i in range(101))}]\n")
    said = f"--config: config file {many} holds more than 100 YAML aliases (*name) at line 2"
    refused(capsys, ["config", "--config", many, "--out", tmp_path / "c.yaml"], 2, said)
    itself = tmp_path / "itself.yaml"
    itself.write_text("evolution: &e {population: *e}\n")
    said = f"--config: config file {itself} holds a YAML alias inside the value it names (a value that holds itself)"
    refused(capsys, ["config", "--config", itself, "--out", tmp_path / "c.yaml"], 2, said)
    few = tmp_path / "few.yaml"  # an alias within the budget is read, as Snakemake reads it
    few.write_text("life: {childhood_steps: &n 30000, adult_steps: *n}\n")
    assert main(["config", "--config", str(few), "--out", str(tmp_path / "c.yaml")]) == 0
    assert yaml.safe_load((tmp_path / "c.yaml").read_text())["life"]["adult_steps"] == 30000
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.yaml", "few.yaml", "itself.yaml", "many.yaml"]


def test_an_error_message_shows_a_short_excerpt_of_a_huge_value():
    """A value of 10^9 shared leaves (what another loader makes of a bomb, or a Python
    caller's) is shown in at most 80 characters, in microseconds; so is a huge text."""
    import time

    from tdcbim.config import check_expanded, excerpt

    bomb = [1] * 10
    for _ in range(8):
        bomb = [bomb] * 10
    start = time.perf_counter()
    with pytest.raises(ConfigError) as caught:
        Config.from_dict({"evolution": {"population": bomb}})
    said = str(caught.value)
    assert said.startswith("evolution.population: expected an integer in [2, 10000], got [[[[") and said.endswith("...")
    assert len(said) - len("evolution.population: expected an integer in [2, 10000], got ") == 80
    with pytest.raises(ConfigError, match=r"^the config names more than 100,000 values \(YAML aliases expanded"):
        check_expanded({"evolution": {"population": bomb}}, "the config")
    assert time.perf_counter() - start < 0.5
    assert excerpt("x" * 10**7).startswith("'xxx") and len(excerpt("x" * 10**7)) == 80
    assert excerpt({"a": 1, "b": [1.5, "c"]}) == repr({"a": 1, "b": [1.5, "c"]})  # a short value: its repr
    check_expanded(Config().to_dict(), "the config")  # a config: within the budget


def test_a_dangling_output_link_is_refused_and_a_link_to_a_file_is_replaced(tmp_path, capsys):
    """A symbolic link to nothing is refused, not replaced by a file (which would drop the
    link); a link to a regular file is replaced, as a file is, and the file it named is
    left as it was (docs/checks.md)."""
    dangling, live, target = tmp_path / "dangling.yaml", tmp_path / "live.yaml", tmp_path / "target.yaml"
    dangling.symlink_to(tmp_path / "nowhere" / "x.yaml")
    said = f"cannot write {dangling}: it is a symbolic link to {tmp_path / 'nowhere' / 'x.yaml'}, which does not exist"
    refused(capsys, ["config", "--out", dangling], 2, f"--out: {said}")
    assert dangling.is_symlink() and not (tmp_path / "nowhere").exists()
    refused(capsys, ["aggregate", __file__, "--out", f"evolution={dangling}"], 2, f"--out evolution: {said}")
    target.write_text("earlier\n")
    live.symlink_to(target)
    assert main(["config", "--out", str(live)]) == 0
    assert not live.is_symlink() and "experiment:" in live.read_text() and target.read_text() == "earlier\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dangling.yaml", "live.yaml", "target.yaml"]


def test_a_missing_or_folder_log_given_to_aggregate_is_a_bad_argument(tmp_path, capsys):
    folder = tmp_path / "folder.mcap"
    folder.mkdir()
    for log in (tmp_path / "missing.mcap", folder):
        refused(
            capsys,
            ["aggregate", log, "--out", f"evolution={tmp_path / 'e.csv'}"],
            2,
            f"argument logs: LOG: no such file: {log}",
        )
    assert [p.name for p in tmp_path.iterdir()] == ["folder.mcap"]


def test_summarize_with_no_table_is_refused(made, tmp_path, capsys):
    d, _ = made
    said = "no table given; give at least one of --evolution, --elites, --learning, --childhood, --traces, "
    said += "--composition, --followers, --best_curve"
    refused(
        capsys,
        ["summarize", "--config", d / "tiny.yaml", "--md", tmp_path / "s.md", "--csv", tmp_path / "s.csv"],
        2,
        said,
    )
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("run", ["00", "01", "+1", " 1", "1_0", "-1", "٣"])
def test_a_run_index_written_otherwise_is_refused(made, tmp_path, capsys, run):
    """A run is 0, 1, 2, ... as the workflow names its logs (run0.mcap, never run00.mcap)."""
    d, _ = made
    said = f"argument --run: --run must be a run index (0, 1, 2, ...; no sign or leading zero), got {run!r}"
    argv = ["evolve", "--config", d / "tiny.yaml", "--condition", "experts", "--run", run, "--out", tmp_path / "e.mcap"]
    refused(capsys, argv, 2, said)
    argv = ["learn", "--config", d / "tiny.yaml", "--condition", "flat", "--run", run, "--out", tmp_path / "l.mcap"]
    refused(capsys, argv, 2, said)
    assert list(tmp_path.iterdir()) == []

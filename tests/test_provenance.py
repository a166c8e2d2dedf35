"""Provenance and integrity along the chain (issue 13): a log of another config, job or
run, a table changed after it was built, an output that is an input or a device, a NaN:
each is refused with one line naming the file (exit 1: bad data; 2: usage), and the
files beside it are left as they were."""

import json
import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from helpers import ROOT, TINY, rewrite_log, run_cli, sigint_default
from tdcbim.config import Config
from tdcbim.data.audit import stale_report
from tdcbim.data.files import sha256_file, write_text
from tdcbim.data.logs import read_metadata
from tdcbim.data.provenance import BEFORE_FINGERPRINTS, sidecar
from tdcbim.experiments.jobs import learn, trace
from tdcbim.experiments.resumable import checkpoint_path, save_checkpoint

SEED1 = dict(TINY, experiment=dict(TINY["experiment"], seed=1))


@pytest.fixture(scope="module")
def made(tmp_path_factory, tiny_log):
    """Tiny experts runs 0 and 1 and reinforcers run 0, run 1 of experts with seed 1 (copies
    of the session's logs), the configs, and the evolution tables of runs 0 and 1
    (aggregated by the command)."""
    d = tmp_path_factory.mktemp("made")
    (d / "tiny.yaml").write_text(yaml.safe_dump(TINY))
    (d / "seed1.yaml").write_text(yaml.safe_dump(SEED1))
    made = {"e0": ("experts", 0), "e1": ("experts", 1), "r0": ("reinforcers", 0), "s1": ("experts", 1, 1)}
    logs = {name: Path(shutil.copyfile(tiny_log(*job), d / f"{name}.mcap")) for name, job in made.items()}
    out = run_cli(
        "aggregate", logs["e0"], logs["e1"], "--config", d / "tiny.yaml",
        "--out", f"evolution={d / 'evolution.csv'}", "--out", f"elites={d / 'elites.csv'}",
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    return d, logs


def one_line(out, status: int, said: str) -> None:
    """Exit `status`, stderr exactly `tdcbim: error: <said>`, no traceback."""
    assert out.returncode == status, out.stderr
    assert out.stderr == f"tdcbim: error: {said}\n", out.stderr


def snapshot(folder):
    return {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file()}


# ---- 1. a log of another config or run is refused by name


def test_a_log_carries_its_job_and_config_fingerprint(made):
    d, logs = made
    meta = read_metadata(logs["e1"])["run"]
    assert (meta["kind"], meta["condition"], meta["run"]) == ("evolve", "experts", "1")
    assert meta["fingerprint"] == Config.from_dict(TINY).fingerprint("evolve")
    assert meta["fingerprint"] != Config.from_dict(SEED1).fingerprint("evolve")
    # experiment.runs changes no run's numbers, so not the fingerprint either
    more = dict(TINY, experiment=dict(TINY["experiment"], runs=5))
    assert Config.from_dict(more).fingerprint("evolve") == meta["fingerprint"]


@pytest.mark.parametrize(
    "args, said",
    [
        (
            ["--condition", "experts", "--run", "1", "--evolution", "{e0}"],
            "{e0}: is a log of experts run 0, not of run 1",
        ),
        (
            ["--condition", "reinforcers", "--run", "0", "--evolution", "{e0}"],
            "{e0}: is a log of experts run 0, not of reinforcers run 0",
        ),
        (
            ["--condition", "experts", "--run", "1", "--evolution", "{s1}"],
            "{s1}: made with another config than {cfg} (experiment.seed: 1 in the log, 11 in {cfg})",
        ),
    ],
)
def test_learn_refuses_an_evolution_log_of_another_run_or_config(made, args, said):
    d, logs = made
    names = {k: str(v) for k, v in logs.items()} | {"cfg": str(d / "tiny.yaml")}
    before = snapshot(d)
    out = run_cli("learn", "--config", d / "tiny.yaml", *[a.format(**names) for a in args], "--out", d / "l.mcap")
    one_line(out, 1, said.format(**names))
    assert snapshot(d) == before


def test_trace_refuses_an_experts_log_and_another_config(made):
    d, logs = made
    out = run_cli("trace", "--config", d / "tiny.yaml", "--out", d / "t.mcap", logs["e0"])
    one_line(out, 1, f"{logs['e0']}: is a log of experts run 0, not of reinforcers")
    out = run_cli("trace", "--config", d / "seed1.yaml", "--out", d / "t.mcap", logs["r0"])
    cfg = d / "seed1.yaml"
    one_line(out, 1, f"{logs['r0']}: made with another config than {cfg} (experiment.seed: 11 in the log, 1 in {cfg})")
    assert not (d / "t.mcap").exists()


def test_study_checks_its_output_and_its_evolution_logs_like_learn(made):
    """An arm's log that is one of its inputs is refused as a usage error (2); a log of
    another condition or a missing run is bad data (1); nothing is written."""
    d, logs = made
    e0, r0 = logs["e0"], logs["r0"]
    before = snapshot(d)
    study = ("study", "--config", d / "tiny.yaml", "--arm")
    one_line(
        run_cli(*study, "evolved_td", "--evolution", r0, "--out", r0),
        2,
        f"--out: {r0} is also an input; write the output elsewhere",
    )
    one_line(
        run_cli(*study, "evolved_td", "--evolution", e0, "--out", d / "b.mcap"),
        1,
        f"{e0}: is a log of experts run 0, not of reinforcers",
    )
    one_line(
        run_cli(*study, "evolved_td", "--evolution", r0, "--out", d / "b.mcap"),
        1,
        "evolved_td: needs one reinforcers evolution log per run [0, 1], got runs [0]",
    )
    one_line(
        run_cli(*study, "handmade_td", "--evolution", r0, "--out", d / "b.mcap"),
        2,
        "handmade_td: takes no evolution log",
    )
    assert snapshot(d) == before


@pytest.mark.slow
def test_learn_and_trace_logs_name_their_evolution_log_and_the_audit_checks_it(made, tiny_log, tmp_path):
    """In their metadata (their messages are unchanged); the audit refuses a
    learn or trace log when the evolution log of its condition and run among those it is
    given is another file, naming both; a log made before the key is read as before."""
    d, logs = made
    cfg = Config.from_dict(TINY)
    learned = learn(cfg, "experts", 1, tmp_path / "l1.mcap", logs["e1"], progress=None)
    traced = trace(cfg, [logs["r0"]], tmp_path / "t.mcap", progress=None)
    for log, source in ((learned, logs["e1"]), (traced, logs["r0"])):
        meta = read_metadata(log)["run"]
        assert (meta["evolution_log"], meta["evolution_sha256"]) == (source.name, sha256_file(source))
    out = run_cli("audit", logs["e1"], logs["r0"], "--logs", learned, traced)
    assert out.returncode == 0, out.stdout
    other = Path(shutil.copyfile(tiny_log("reinforcers", 0, 1), tmp_path / "s_r0.mcap"))
    out = run_cli("audit", learned, traced, "--logs", logs["s1"], other)
    assert out.returncode == 1, out.stdout
    said = [
        f"BAD {log}: made from the evolution log {source.name} (sha256 {sha256_file(source)[:12]}), not from "
        f"{given} (sha256 {sha256_file(given)[:12]}), the {what} evolution log given"
        for log, source, given, what in (
            (learned, logs["e1"], logs["s1"], "experts run 1"),
            (traced, logs["r0"], other, "reinforcers run 0"),
        )
    ]
    assert out.stdout.splitlines()[:2] == said
    published = ROOT / "docs/results/default_view/learning/experts/run0.mcap"  # no evolution_sha256
    assert "evolution_sha256" not in read_metadata(published)["run"]
    out = run_cli("audit", published, ROOT / "docs/results/default_view/evolution/experts/run0.mcap")
    assert out.returncode == 0, out.stdout
    out = run_cli("audit", published, logs["e0"])  # checked by its config (issue 22)
    said = f"made with another config than {logs['e0']}, the experts run 0 evolution log given"
    assert out.stdout.splitlines()[0] == f"BAD {published}: {said} (evolution.generations: 30 here, 3 there)"


def test_aggregate_refuses_logs_of_two_configs_or_of_another_config(made, tmp_path):
    d, logs = made
    table = tmp_path / "evolution.csv"
    table.write_text("earlier table\n")
    out = run_cli("aggregate", logs["e0"], logs["s1"], "--out", f"evolution={table}")
    one_line(out, 1, f"{logs['s1']}: made with another config than {logs['e0']} (experiment.seed: 1 here, 11 there)")
    out = run_cli("aggregate", logs["s1"], "--config", d / "tiny.yaml", "--out", f"evolution={table}")
    cfg = d / "tiny.yaml"
    one_line(out, 1, f"{logs['s1']}: made with another config than {cfg} (experiment.seed: 1 in the log, 11 in {cfg})")
    assert table.read_text() == "earlier table\n" and sorted(p.name for p in tmp_path.iterdir()) == ["evolution.csv"]


def test_audit_with_the_config_calls_a_log_of_another_config_bad(made):
    d, logs = made
    out = run_cli("audit", logs["e0"], logs["s1"], "--config", d / "tiny.yaml")
    assert out.returncode == 1, out.stdout
    lines = out.stdout.splitlines()
    assert lines[0].startswith(f"OK  {logs['e0']}  (")
    cfg = d / "tiny.yaml"
    assert (
        lines[1]
        == f"BAD {logs['s1']}: made with another config than {cfg} (experiment.seed: 1 in the log, 11 in {cfg})"
    )


def test_a_log_made_before_fingerprints_is_checked_by_the_config_it_holds(made, tmp_path):
    """A published log written before fingerprints (docs/results/beyond_view/, known by its
    sha256: provenance.BEFORE_FINGERPRINTS) gets its fingerprint from the config attached
    to it, so any other config is refused by key; a log whose fingerprint is deleted is
    BAD (test_integrity)."""
    d, _ = made
    old = ROOT / "docs/results/beyond_view/evolution/run0.mcap"
    assert "fingerprint" not in read_metadata(old)["run"] and sha256_file(old) in BEFORE_FINGERPRINTS
    out = run_cli("audit", old)
    assert out.returncode == 0 and out.stdout.startswith(f"OK  {old}  ("), out.stdout
    cfg = d / "tiny.yaml"
    out = run_cli("aggregate", old, "--config", cfg, "--out", f"evolution={tmp_path / 'e.csv'}")
    assert out.returncode == 1 and out.stderr.startswith(f"tdcbim: error: {old}: made with another config than {cfg} (")
    assert not (tmp_path / "e.csv").exists()


# ---- 2. outputs never overwrite inputs, devices or each other


def test_outputs_that_are_inputs_devices_fifos_or_shared_are_refused(made, tmp_path):
    d, logs = made
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    log = logs["e0"]
    before = log.read_bytes()
    cases = [
        ([f"evolution={log}"], f"--out evolution: {log} is also an input; write the output elsewhere"),
        (
            ["evolution=/dev/null"],
            "--out evolution: cannot write /dev/null: it is a character device, not a regular file",
        ),
        ([f"evolution={fifo}"], f"--out evolution: cannot write {fifo}: it is a FIFO, not a regular file"),
        ([f"evolution={tmp_path}"], f"--out evolution: cannot write {tmp_path}: it is a folder, not a regular file"),
        (
            [f"evolution={tmp_path / 'a.csv'}", f"elites={tmp_path / 'a.csv'}"],
            f"--out elites: {tmp_path / 'a.csv'} is also --out evolution {tmp_path / 'a.csv'}; "
            "two outputs cannot share one file",
        ),
    ]
    for outs, said in cases:
        out = run_cli("aggregate", log, *[a for o in outs for a in ("--out", o)])
        one_line(out, 2, said)
    assert log.read_bytes() == before and fifo.is_fifo() and os.path.exists("/dev/null")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fifo"]
    one_line(run_cli("config", "--out", ""), 2, "argument --out: an empty path; expected a file name")
    one_line(
        run_cli("figure", "fig3a", "--evolution", d / "evolution.csv", "--out", ""),
        2,
        "argument --out: an empty path; expected a file name",
    )


def test_aggregate_writes_all_its_tables_or_none(made, tmp_path):
    d, logs = made
    (tmp_path / "evolution.csv").write_text("earlier\n")
    blocked = tmp_path / "file"
    blocked.write_text("a file, not a folder\n")
    out = run_cli(
        "aggregate", logs["e0"], "--out", f"evolution={tmp_path / 'evolution.csv'}",
        "--out", f"elites={blocked / 'elites.csv'}",
    )  # fmt: skip
    assert out.returncode == 2 and "cannot write" in out.stderr and len(out.stderr.splitlines()) == 1
    assert (tmp_path / "evolution.csv").read_text() == "earlier\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["evolution.csv", "file"]


def test_a_stale_temporary_file_of_a_killed_writer_is_removed(tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    stale = tmp_path / f".t.csv.{dead.stdout.strip()}.tmp"
    stale.write_text("half")
    write_text(tmp_path / "t.csv", "whole\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.csv"]


# ---- 3, 4. tables carry their provenance; summarize and figure check it


def test_summarize_and_figure_refuse_a_changed_swapped_or_foreign_table(made, tmp_path):
    d, logs = made
    evo, eli = d / "evolution.csv", d / "elites.csv"
    md, csv = tmp_path / "s.md", tmp_path / "s.csv"
    ok = run_cli(
        "summarize", "--config", d / "tiny.yaml", "--evolution", evo, "--elites", eli, "--md", md, "--csv", csv
    )
    assert ok.returncode == 0, ok.stderr
    written = snapshot(tmp_path)

    edited = tmp_path / "edited"
    edited.mkdir()
    for name in ("evolution.csv", "evolution.csv.provenance.json"):
        (edited / name).write_bytes((d / name).read_bytes())
    lines = (edited / "evolution.csv").read_text().splitlines(keepends=True)
    fields = lines[1].split(",")
    fields[4] = "0.99"
    (edited / "evolution.csv").write_text("".join([lines[0], ",".join(fields), *lines[2:]]))
    bad = edited / "evolution.csv"
    seed1 = d / "seed1.yaml"
    side = "evolution.csv.provenance.json"
    cases = [
        (
            bad,
            eli,
            d / "tiny.yaml",
            f"{bad}: changed since tdcbim aggregate built it (its sha256 is not the one in {side})",
        ),
        (
            eli,
            eli,
            d / "tiny.yaml",
            f"{eli}: is the elites table, not the evolution table (elites.csv.provenance.json)",
        ),
        (
            evo,
            eli,
            seed1,
            f"{evo}: built from logs of another config than {seed1} (experiment.seed: 11 in its logs, 1 in {seed1})",
        ),
    ]
    for e, el, cfg, said in cases:
        out = run_cli("summarize", "--config", cfg, "--evolution", e, "--elites", el, "--md", md, "--csv", csv)
        one_line(out, 1, said)
    assert snapshot(tmp_path) == written
    out = run_cli("figure", "fig3a", "--evolution", bad, "--out", tmp_path / "f")
    one_line(out, 1, cases[0][3])
    bare = tmp_path / "bare.csv"
    bare.write_bytes(evo.read_bytes())
    out = run_cli("figure", "fig3a", "--evolution", bare, "--out", tmp_path / "f")
    one_line(
        out,
        1,
        f"{bare}: no provenance record bare.csv.provenance.json beside it; build the table with tdcbim aggregate",
    )
    assert not (tmp_path / "f.png").exists()


def test_figure_without_config_draws_with_the_config_of_the_tables_logs(tmp_path, monkeypatch):
    """Not the built-in config: Figure 4 of traces made in another arena gets their arena
    and trace.mark_every from the table's provenance record (with --config, the table is
    checked against it)."""
    from tdcbim import cli
    from tdcbim.analysis import figures

    other = Config.from_dict(dict(TINY, arena={"side": 1.2}, trace=dict(TINY["trace"], mark_every=7)))
    log = trace(other, [], tmp_path / "h.mcap", progress=None, learner="handmade")
    table = tmp_path / "traces.csv"
    assert cli.main(["aggregate", str(log), "--out", f"traces={table}"]) == 0
    drawn = []
    monkeypatch.setattr(
        figures, "fig4", lambda df, floor, tasks, stem, arena, mark_every: drawn.append((arena, mark_every))
    )
    out = ["--condition", "handmade", "--out", str(tmp_path / "f")]
    assert cli.main(["figure", "fig4", "--traces", str(table), *out]) == 0
    assert drawn == [(other.arena, 7)]


def test_evolution_and_elites_of_other_logs_are_refused_together(made, tmp_path):
    d, logs = made
    other = tmp_path / "elites.csv"
    out = run_cli("aggregate", logs["e0"], "--out", f"elites={other}")
    assert out.returncode == 0, out.stderr
    out = run_cli(
        "summarize", "--config", d / "tiny.yaml", "--evolution", d / "evolution.csv", "--elites", other,
        "--md", tmp_path / "s.md", "--csv", tmp_path / "s.csv",
    )  # fmt: skip
    one_line(out, 1, f"--elites {other}: built from other logs than --evolution {d / 'evolution.csv'}")


def test_a_table_with_a_nan_or_not_a_number_is_refused_by_name(made, tmp_path):
    """Even with a provenance record that matches its bytes (made by hand)."""
    d, _ = made
    for value in ("nan", "x", "", "inf"):
        lines = (d / "evolution.csv").read_text().splitlines(keepends=True)
        fields = lines[1].split(",")
        fields[4] = value
        table = tmp_path / "evolution.csv"
        table.write_text("".join([lines[0], ",".join(fields), *lines[2:]]))
        record = json.loads(sidecar(d / "evolution.csv").read_text())
        record["csv_sha256"] = __import__("hashlib").sha256(table.read_bytes()).hexdigest()
        sidecar(table).write_text(json.dumps(record))
        out = run_cli("figure", "fig3a", "--evolution", table, "--out", tmp_path / "f")
        assert out.returncode == 1 and "Traceback" not in out.stderr, out.stderr
        assert (
            out.stderr.startswith(f"tdcbim: error: {table}: column fitness row 1 is ")
            and "not a finite number" in out.stderr
        )
    assert not (tmp_path / "f.png").exists()


# ---- 5. NaN and inf


def test_a_genome_with_nan_is_refused(tmp_path):
    genome = tmp_path / "g.json"
    genome.write_text("[0.5, NaN, 1.0]")
    out = run_cli("life", "--condition", "experts", "--seed", "1", "--genome", genome)
    one_line(out, 2, f"--genome: {genome}: gene 1 is nan; every gene must be a finite number")


def _rewrite(src, dst, edit, edit_metadata=lambda name, meta: meta):
    """`src` written again, each payload through edit(topic, payload) -> JSON text (which
    may hold NaN), each metadata record through edit_metadata(name, record)."""
    return rewrite_log(src, dst, edit, edit_metadata)


def test_a_crafted_log_with_a_nan_genome_is_refused_by_learn_and_aggregate(made, tmp_path):
    d, logs = made

    def nan_genome(topic, payload):
        if topic == "/evolution/reevaluation":
            payload["genome"][0] = float("nan")
        return json.dumps(payload)

    crafted = _rewrite(logs["e1"], tmp_path / "e1.mcap", nan_genome)
    assert _rewrite(logs["e1"], tmp_path / "same.mcap", lambda t, p: json.dumps(p))  # the rewrite itself is sound
    assert run_cli("audit", tmp_path / "same.mcap").returncode == 0
    out = run_cli(
        "learn",
        "--config",
        d / "tiny.yaml",
        "--condition",
        "experts",
        "--run",
        1,
        "--evolution",
        crafted,
        "--out",
        tmp_path / "l.mcap",
    )
    assert out.returncode == 1 and out.stderr.startswith(f"tdcbim: error: {crafted}: /evolution/reevaluation: message ")
    assert "not strict JSON" in out.stderr and len(out.stderr.splitlines()) == 1
    out = run_cli("aggregate", crafted, "--out", f"evolution={tmp_path / 'e.csv'}")
    assert out.returncode == 1 and "not strict JSON" in out.stderr
    assert not (tmp_path / "l.mcap").exists() and not (tmp_path / "e.csv").exists()


def test_a_log_whose_messages_contradict_its_metadata_is_refused(made, tmp_path):
    d, logs = made

    def other_run(topic, payload):
        if "run" in payload:
            payload["run"] = 7
        return json.dumps(payload)

    crafted = _rewrite(logs["e1"], tmp_path / "e1.mcap", other_run)
    out = run_cli("aggregate", crafted, "--out", f"evolution={tmp_path / 'e.csv'}")
    one_line(out, 1, f"{crafted}: a /evolution/generation message says run 7, its metadata '1'")


# ---- 7, 8. checkpoints, YAML, Ctrl-C


def test_an_edited_checkpoint_is_not_trusted(tiny_log, tmp_path):
    whole = tiny_log("experts", 0)
    out = tmp_path / "e.mcap"
    ckpt = checkpoint_path(out)
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(TINY))
    cmd = ["evolve", "--config", tmp_path / "c.yaml", "--condition", "experts", "--run", 0, "--out", out]
    state = {"fingerprint": "x", "generation": 2, "messages": [], "population": [], "parent": [], "fitness": None}
    save_checkpoint(ckpt, state)
    edited = json.loads(ckpt.read_text())
    edited["generation"] = 1
    ckpt.write_text(json.dumps(edited))
    done = run_cli(*cmd)
    assert done.returncode == 0, done.stderr
    assert "its checksum does not hold (edited or damaged); starting over" in done.stderr
    assert out.read_bytes() == whole.read_bytes() and not ckpt.exists()


@pytest.mark.parametrize(
    "text, said",
    [
        (
            b"life: {adult_steps: [1,\n",
            "is not valid YAML: expected the node content, but found '<stream end>' at line 2, column 1",
        ),
        (b"\xff\xfe\x00binary", "is not text (not UTF-8); expected YAML"),
    ],
)
def test_a_bad_yaml_config_is_one_line(tmp_path, text, said):
    cfg = tmp_path / "c.yaml"
    cfg.write_bytes(text)
    out = run_cli("oracle", "--config", cfg)
    one_line(out, 2, f"--config: config file {cfg} {said}")


@pytest.mark.slow
def test_ctrl_c_exits_130_with_one_line(tmp_path):
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(dict(TINY, evolution=dict(TINY["evolution"], generations=50))))
    cmd = [sys.executable, "-m", "tdcbim", "evolve", "--config", str(tmp_path / "c.yaml")]
    cmd += ["--condition", "experts", "--run", "0", "--out", str(tmp_path / "e.mcap")]
    proc = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True, preexec_fn=sigint_default)
    assert proc.stderr.readline().startswith("[experts run 0] 1/50")
    proc.send_signal(signal.SIGINT)
    rest = proc.stderr.read()
    assert proc.wait() == 130
    assert "Traceback" not in rest and rest.splitlines()[-1] == "tdcbim: interrupted"
    assert not (tmp_path / "e.mcap").exists()


@pytest.mark.slow
def test_ctrl_c_on_trace_exits_130_with_one_line(made, tmp_path):
    """Its long part is the traced life (trace and learning_test steps: not the evolution
    log's config)."""
    d, logs = made
    lt, tr = dict(TINY["learning_test"], steps=300_000), dict(TINY["trace"], adult_steps=300_000)
    long = dict(TINY, learning_test=lt, trace=tr)
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(long))
    cmd = [sys.executable, "-m", "tdcbim", "trace", "--config", str(tmp_path / "c.yaml")]
    cmd += ["--out", str(tmp_path / "t.mcap"), str(logs["r0"])]
    proc = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True, preexec_fn=sigint_default)
    assert proc.stderr.readline().startswith(f"[trace] tracing the elite of {logs['r0']}")
    proc.send_signal(signal.SIGINT)
    rest = proc.stderr.read()
    assert proc.wait() == 130
    assert "Traceback" not in rest and rest.splitlines() == ["tdcbim: interrupted"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.yaml"]


# ---- the audit report names each file's sha256; a report whose files changed is stale


def test_an_audit_report_goes_stale_when_a_file_it_calls_ok_changes_or_goes(made, tmp_path):
    d, logs = made
    log = tmp_path / "e0.mcap"
    log.write_bytes(logs["e0"].read_bytes())
    report = tmp_path / "audit.txt"
    assert run_cli("audit", log, "--out", report).returncode == 0
    assert stale_report(report) is None and stale_report(tmp_path / "none.txt") is None
    log.write_bytes(log.read_bytes()[:-1] + b"\x00")
    assert stale_report(report) == f"{log} changed since it was written"
    log.unlink()
    assert stale_report(report) == f"{log} is gone since it was written"


def test_an_unsolvable_arena_is_refused_before_any_job(tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text("arena: {side: 0.2}\n")
    said = (
        "--config: arena: the oracle cannot solve sub-task '1 outer loop' in this arena (side 0.2, hex_side 0.14, "
        "wall_margin 0.02, target_radius 0.04); change the arena"
    )
    one_line(run_cli("oracle", "--config", cfg), 2, said)
    out = run_cli("evolve", "--config", cfg, "--condition", "experts", "--run", 0, "--out", tmp_path / "e.mcap")
    one_line(out, 2, said)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.yaml"]


def test_bench_steps_are_bounded():
    out = run_cli("bench", "--steps", "10000000000")
    one_line(out, 2, "argument --steps: --steps must be at most 100,000,000, got '10000000000'")

"""The adult sweep, a study beyond the paper (jobs.adult_sweep, `tdcbim adult-sweep`): a
run's final elite under each cell of plan.adult_cells after one childhood per
re-evaluation seed, its log checked against its config and its evolution log, its
table, its replay, its job resumable."""

import dataclasses
import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from helpers import TINY, assert_a_stopped_job_resumes, rewrite_log, run_cli
from tdcbim.analysis import adult_sweep as read_out
from tdcbim.analysis import composition as comp_read_out
from tdcbim.config import Config
from tdcbim.data import audit
from tdcbim.data.adult_sweep import ADULT_SWEEP_COLUMNS, ALONE, TOPIC
from tdcbim.data.files import sha256_file
from tdcbim.data.logs import read_messages, read_metadata
from tdcbim.data.tables import build_table
from tdcbim.experiments.adult_sweep import cell_config
from tdcbim.experiments.composition import composition_seeds, life_payload
from tdcbim.experiments.elites import elite
from tdcbim.experiments.expected import expected
from tdcbim.experiments.jobs import adult_sweep, compose
from tdcbim.experiments.plan import adult_cells, adult_sweep_steps, life_steps
from tdcbim.model.life import live


@pytest.fixture(scope="module")
def made(tiny_log, tmp_path_factory):
    """The adult-sweep log of the tiny config's reinforcers run 1, and its evolution log."""
    cfg = Config.from_dict(TINY)
    evo = tiny_log("reinforcers", 1)
    out = tmp_path_factory.mktemp("adult_sweep") / "a.mcap"
    return adult_sweep(cfg, "reinforcers", 1, out, evo, progress=None), evo


def test_the_cells_are_the_grid_and_the_config_s_own_rates_are_one(tiny_cfg):
    grid = adult_cells(tiny_cfg)
    L = tiny_cfg.learning
    own = {"selector": "step", "actor_lr": L.selector_actor_lr_adult, "critic_lr": L.selector_critic_lr_adult}
    assert own in grid and len({tuple(c.values()) for c in grid}) == len(grid)
    assert cell_config(tiny_cfg, own) == tiny_cfg  # the config's cell is the config
    last = grid[-1]
    other = cell_config(tiny_cfg, last)
    assert (other.learning.selector_actor_lr_adult, other.learning.selector_critic_lr_adult) == (
        last["actor_lr"],
        last["critic_lr"],
    )
    assert dataclasses.replace(other, learning=L) == tiny_cfg  # nothing else changed
    E, A, C = tiny_cfg.life.n_experts, tiny_cfg.life.adult_steps, len(grid)
    child = life_steps(tiny_cfg, "reinforcers") - 6 * A
    assert adult_sweep_steps(tiny_cfg, "reinforcers") == tiny_cfg.evolution.reevaluations * (child + (C + E) * 6 * A)
    assert len(grid) == 18  # the config's rates are in the grid
    other = tiny_cfg.replace(learning__selector_actor_lr_adult=2.0, learning__selector_critic_lr_adult=0.02)
    cells = adult_cells(other)
    assert len(cells) == 2 * 4 * 3 and [c["actor_lr"] for c in cells[:12:3]] == [0.3, 1.0, 2.0, 3.0]
    assert {"selector": "step", "actor_lr": 2.0, "critic_lr": 0.02} in cells


def test_each_cell_is_the_life_live_gives_under_its_config_and_alone_is_the_composition_s(made, tiny_cfg):
    grid = adult_cells(tiny_cfg)
    """A cell's fitness and performance are those `live` gives the elite on the seed under
    the cell's config (the same childhood: only adult keys change); the experts alone are
    the composition log's, bit for bit."""
    out, evo = made
    genome = elite(evo, tiny_cfg, "reinforcers", 1)[0]
    got = [m.payload for m in read_messages(out)]
    seeds = composition_seeds(tiny_cfg, "reinforcers", 1)
    assert [m.topic for m in read_messages(out)] == [TOPIC] * len(seeds)
    assert [p["rep"] for p in got] == list(range(len(seeds))) and [p["seed"] for p in got] == seeds
    p = got[-1]
    assert p["cells"] == [dict(c) for c in grid] and len(p["fitness"]) == len(grid)
    for i in (0, len(grid) // 2, len(grid) - 1):
        life = live("reinforcers", genome, p["seed"], cell_config(tiny_cfg, grid[i]))
        assert p["fitness"][i] == life.fitness and p["performance"][i] == life.performance.tolist()
    assert len(set(p["fitness"])) > 1  # the cells differ
    comp = life_payload(tiny_cfg, "reinforcers", genome, 1, p["rep"])
    assert p["alone_fitness"] == comp["alone_fitness"] and p["alone_performance"] == comp["alone_performance"]
    meta = read_metadata(out)["run"]
    assert meta["kind"] == "adult" and meta["condition"] == "reinforcers" and meta["run"] == "1"
    assert meta["evolution_log"] == evo.name and meta["evolution_sha256"] == sha256_file(evo)
    assert meta["fingerprint"] == tiny_cfg.fingerprint("adult")


def test_the_table_has_one_row_per_life_and_cell_and_per_expert_alone(made, tiny_cfg):
    grid = adult_cells(tiny_cfg)
    out, _ = made
    df = build_table("adult_sweep", [out], tiny_cfg, expect=expected)
    E, C = tiny_cfg.life.n_experts, len(grid)
    assert list(df.columns) == ADULT_SWEEP_COLUMNS
    assert len(df) == tiny_cfg.evolution.reevaluations * (C + E)
    for p in (m.payload for m in read_messages(out)):
        rows = df[(df.rep == p["rep"]) & (df.actor == "hierarchy")].sort_values("cell")
        assert rows.cell.tolist() == list(range(C)) and rows.fitness.tolist() == p["fitness"]
        assert rows.actor_lr.tolist() == [c["actor_lr"] for c in grid]
        assert rows.perf_3.tolist() == [perf[2] for perf in p["performance"]]
        alone = df[(df.rep == p["rep"]) & (df.cell == ALONE)].sort_values("actor")
        assert alone.actor.tolist() == [f"expert_{j + 1}" for j in range(E)]
        assert alone.fitness.tolist() == p["alone_fitness"] and alone.actor_lr.isna().all()


def test_the_command_writes_the_job_s_log_and_refuses_a_condition_without_adult_learning(made, tiny_file, tmp_path):
    out, evo = made
    args = ["adult-sweep", "--config", tiny_file, "--condition", "reinforcers", "--run", 1, "--evolution", evo]
    again = run_cli(*args, "--quiet", "--out", tmp_path / "again.mcap", "--threads", 2)
    assert again.returncode == 0, again.stderr
    assert (tmp_path / "again.mcap").read_bytes() == out.read_bytes()
    wrong = run_cli(*[a if a != "reinforcers" else "experts_selector" for a in args], "--out", tmp_path / "w.mcap")
    assert wrong.returncode == 2 and "invalid choice: 'experts_selector'" in wrong.stderr


def test_a_stopped_job_resumes_to_the_whole_job_s_bytes(made, tmp_path, monkeypatch):
    whole, evo = made
    cfg = Config.from_dict(TINY)

    def job(out, progress):
        return adult_sweep(cfg, "reinforcers", 1, out, evo, progress=progress)

    assert_a_stopped_job_resumes(monkeypatch, job, tmp_path / "resumed.mcap", whole, "resuming after life 1/")


def test_the_audit_and_its_replay_pass_the_log_and_refuse_one_forged(made, tmp_path):
    """`tdcbim audit` passes the log beside its evolution log and its replay matches it; a
    cell's fitness set off the mean of its performance is BAD by name, and a cell's
    performance changed consistently (its fitness the new mean) is found by the replay."""
    out, evo = made
    ok = run_cli("audit", evo, "--logs", out, "--replay", "all")
    assert ok.returncode == 0 and ok.stdout.count("OK  ") == 2, ok.stdout + ok.stderr

    lives = [m.payload for m in read_messages(out)]
    rep = max(range(len(lives)), key=lambda r: max(lives[r]["fitness"]))  # a life with a cell that earns
    cell = int(np.argmax(lives[rep]["fitness"]))
    assert lives[rep]["fitness"][cell] > 0

    def forge(name, change):
        def edit(topic, payload):
            if topic == TOPIC and payload["rep"] == rep:
                change(payload)
            return payload

        return rewrite_log(out, tmp_path / name, edit=edit)

    def fitness(p):
        p["fitness"][cell] += 0.125

    path = forge("fitness.mcap", fitness)
    assert audit.audit_log(path) == []
    said = run_cli("audit", evo, "--logs", path)
    where = f"{TOPIC} message {rep} (log time {rep * 10**9}): fitness[{cell}] is "
    assert said.returncode == 1 and f"BAD {path}: {where}" in said.stdout, said.stdout

    def consistent(p):
        p["performance"][cell] = [0.0] * 6
        p["fitness"][cell] = 0.0

    path = forge("consistent.mcap", consistent)
    assert run_cli("audit", evo, "--logs", path).returncode == 0  # numbers that agree with each other
    said = run_cli("audit", evo, "--logs", path, "--replay", "all")
    assert said.returncode == 1 and "fitness" in said.stdout and "re-lived" in said.stdout, said.stdout


def test_the_config_s_cell_has_the_composition_read_out_s_gain_and_the_summary_says_so(
    made, tiny_cfg, tiny_file, tmp_path
):
    """In the config's own cell the sweep's gain is analysis/composition.py's gain of the
    composition log of the same elite and seeds, bit for bit; `tdcbim adult-summary`
    writes the read-out, its CSV and its figure, and marks that cell."""
    out, evo = made
    comp_log = compose(tiny_cfg, "reinforcers", 1, tmp_path / "c.mcap", evo, progress=None)
    comp = comp_read_out.per_run(build_table("composition", [comp_log], tiny_cfg, expect=expected))
    runs = read_out.per_run(build_table("adult_sweep", [out], tiny_cfg, expect=expected))
    L = tiny_cfg.learning
    rates = (runs.actor_lr == L.selector_actor_lr_adult) & (runs.critic_lr == L.selector_critic_lr_adult)
    own = runs[rates & (runs.selector == L.adult_selector)]
    assert len(own) == 1 and float(own.gain.iloc[0]) == float(comp.gain.iloc[0])
    assert float(own.best_single.iloc[0]) == float(comp.best_single.iloc[0])

    table = tmp_path / "adult_sweep.csv"
    said = run_cli("aggregate", out, "--out", f"adult_sweep={table}")
    assert said.returncode == 0, said.stderr
    args = ["adult-summary", "--adult_sweep", table, "--config", tiny_file, "--md", tmp_path / "s.md"]
    said = run_cli(*args, "--csv", tmp_path / "s.csv", "--figure", tmp_path / "fig")
    assert said.returncode == 0, said.stderr
    md = (tmp_path / "s.md").read_text()
    assert md.count("(the config's)") == 1 and "| option | 3 | 0.5 |" in md
    assert "## reinforcers" in md and "## experts" not in md
    assert (tmp_path / "fig.png").exists() and (tmp_path / "fig.pdf").exists()
    summary = pd.read_csv(tmp_path / "s.csv")
    assert len(summary) == len(adult_cells(tiny_cfg)) and list(summary.columns) == read_out.SUMMARY_COLUMNS


def test_a_replay_of_adult_logs_only_lends_the_evolution_logs_their_genomes(made, tmp_path):
    """--replay-kind adult: the adult log's lives are replayed (a sample of its own cost:
    the first life at least), the evolution log is audited but none of its lives lived
    again, and the certificate says why; without --replay the option is refused."""
    out, evo = made
    cert = tmp_path / "replay.json"
    said = run_cli("audit", evo, "--logs", out, "--replay", "--replay-kind", "adult", "--certificate", cert)
    assert said.returncode == 0 and said.stdout.count("OK  ") == 2, said.stdout + said.stderr
    logs = {Path(entry["log"]).name: entry for entry in json.loads(cert.read_text())["logs"]}
    assert "only adult logs are replayed (--replay-kind)" in logs[evo.name]["not_replayed"]
    assert logs[out.name]["replayed"] and all(r["matched"] and r["kind"] == "cells" for r in logs[out.name]["replayed"])
    refused = run_cli("audit", evo, "--replay-kind", "adult")
    assert refused.returncode == 2 and "--replay-kind: needs --replay" in refused.stderr


def test_a_run_whose_experts_earn_nothing_alone_has_no_gain_and_the_read_out_says_n_a():
    """A run whose best expert alone earns 0 has no gain: it is left out of the mean and
    its CI (N counts the runs with one); a cell no run has a gain for reads n/a."""
    rows = []
    for run, alone in ((0, 0.5), (1, 0.0)):
        for cell, (selector, fitness) in enumerate((("step", 0.6), ("option", 0.3))):
            rows.append(["reinforcers", run, 0, cell, "hierarchy", selector, 1.0, 0.02, 7, fitness, *[fitness] * 6])
        rows.append(["reinforcers", run, 0, ALONE, "expert_1", "", np.nan, np.nan, 7, alone, *[alone] * 6])
    df = pd.DataFrame(rows, columns=ADULT_SWEEP_COLUMNS)
    summary = read_out.estimates(df, seed=0)
    assert summary.runs.tolist() == [1, 1] and summary.gain.tolist() == [0.6 / 0.5, 0.3 / 0.5]
    own = {"selector": "step", "actor_lr": 1.0, "critic_lr": 0.02}
    md = read_out.markdown(summary, own)
    assert "nan" not in md and "| step (the config's) | 1 | 0.02 | 1.20" in md
    empty = read_out.estimates(df[df.run == 1], seed=0)
    assert empty.runs.tolist() == [0, 0] and "| n/a | n/a |" in read_out.markdown(empty, own)

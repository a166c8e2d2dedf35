"""The best curve without the winner's curse (jobs.reevaluate, `tdcbim best-curve`): each
generation's best genome of an evolution log lived again on fresh seeds of its own, its
log checked against its config and its evolution log, its table, its job resumable."""

import numpy as np
import pytest
import yaml

from helpers import TINY, assert_a_stopped_job_resumes, rewrite_log, run_cli
from tdcbim.config import Config
from tdcbim.data import audit
from tdcbim.data.best_curve import BEST_CURVE_COLUMNS, TOPIC
from tdcbim.data.files import sha256_file
from tdcbim.data.logs import LogError, read_messages, read_metadata
from tdcbim.data.tables import build_table
from tdcbim.experiments.evolution import best_curve_seeds, generation_seeds, reevaluation_seeds
from tdcbim.experiments.expected import expected
from tdcbim.experiments.jobs import reevaluate
from tdcbim.experiments.plan import EVOLVED, best_curve_generations, best_curve_steps, life_steps
from tdcbim.experiments.seeds import REEVALUATION, learning_seed, life_seed, trace_seed
from tdcbim.model.life import live


def test_the_best_curve_s_seeds_are_fresh_and_named_by_their_generation(tiny_cfg):
    """The lives re-evaluating generation g's best have spawn key (condition, run, g,
    REEVALUATION, rep): none is a GA life's, the final elite's re-evaluation's, a learning
    test's or the trace's, nor another generation's or run's."""
    cfg = tiny_cfg.replace(best_curve__lives=5)
    G = cfg.evolution.generations
    for condition in EVOLVED:
        others = {s for r in range(2) for g in range(G) for own in generation_seeds(cfg, condition, r, g) for s in own}
        others |= {s for r in range(2) for s in reevaluation_seeds(cfg, condition, r)}
        others |= {learning_seed(cfg, condition, r, t) for r in range(2) for t in range(4)} | {trace_seed(cfg, 0)}
        mine = [s for r in range(2) for g in range(G) for s in best_curve_seeds(cfg, condition, r, g)]
        assert len(mine) == len(set(mine)) == 2 * G * 5 and not set(mine) & others, condition
        assert best_curve_seeds(cfg, condition, 1, 2) == [
            life_seed(cfg, condition, 1, 2, REEVALUATION, rep) for rep in range(5)
        ]
        assert best_curve_seeds(cfg, condition, 0, G - 1)[:2] != reevaluation_seeds(cfg, condition, 0)
    with pytest.raises(ValueError, match="generations 0..2"):
        best_curve_seeds(cfg, "experts", 0, G)  # G is the final elite's re-evaluation


def test_every_k_th_generation_and_the_last_are_re_evaluated(tiny_cfg):
    big = tiny_cfg.replace(evolution__generations=10)
    assert best_curve_generations(big) == list(range(10))
    assert best_curve_generations(big.replace(best_curve__every=4)) == [0, 4, 8, 9]
    assert best_curve_generations(big.replace(best_curve__every=3)) == [0, 3, 6, 9]
    assert best_curve_generations(big.replace(best_curve__every=50)) == [0, 9]
    cfg = big.replace(best_curve__every=4, best_curve__lives=3)
    assert best_curve_steps(cfg, "reinforcers") == 4 * 3 * life_steps(cfg, "reinforcers")


@pytest.fixture(scope="module")
def made(tiny_log, tmp_path_factory):
    """The best-curve log of the tiny config's experts run 0, and its evolution log."""
    cfg = Config.from_dict(TINY)
    evo = tiny_log("experts", 0)
    return reevaluate(cfg, "experts", 0, tmp_path_factory.mktemp("best_curve") / "b.mcap", evo, progress=None), evo


def test_the_log_re_lives_each_generation_s_best_genome_on_its_seeds(made, tiny_cfg):
    """One message per generation: its best individual (as /evolution/best names it), its
    seeds, and each life's fitness and performance, as `live` gives them for the genome
    /evolution/best logged; the metadata names the evolution log."""
    out, evo = made
    best = {m.payload["generation"]: m.payload for m in read_messages(evo, ["/evolution/best"])}
    got = [m.payload for m in read_messages(out)]
    assert [m.topic for m in read_messages(out)] == [TOPIC] * tiny_cfg.evolution.generations
    assert [p["generation"] for p in got] == best_curve_generations(tiny_cfg) == [0, 1, 2]
    for p in got:
        g = p["generation"]
        assert p["individual"] == best[g]["individual"] and p["seeds"] == best_curve_seeds(tiny_cfg, "experts", 0, g)
        assert len(p["fitness"]) == len(p["performance"]) == tiny_cfg.best_curve.lives == 4
        life = live("experts", np.array(best[g]["genome"]), p["seeds"][3], tiny_cfg)
        assert p["fitness"][3] == life.fitness and p["performance"][3] == life.performance.tolist()
    meta = read_metadata(out)["run"]
    assert meta["kind"] == "reevaluate" and meta["condition"] == "experts" and meta["run"] == "0"
    assert meta["evolution_log"] == evo.name and meta["evolution_sha256"] == sha256_file(evo)
    assert meta["fingerprint"] == tiny_cfg.fingerprint("reevaluate")


def test_the_table_has_one_row_per_generation_and_life(made, tiny_cfg):
    out, _ = made
    df = build_table("best_curve", [out], tiny_cfg, expect=expected)
    assert list(df.columns) == BEST_CURVE_COLUMNS
    assert len(df) == 3 * 4 and not df.duplicated(["condition", "run", "generation", "rep"]).any()
    for p in (m.payload for m in read_messages(out)):
        rows = df[df.generation == p["generation"]].sort_values("rep")
        assert rows.rep.tolist() == [0, 1, 2, 3] and rows.seed.tolist() == p["seeds"]
        assert rows.fitness.tolist() == p["fitness"] and (rows.individual == p["individual"]).all()
        assert rows.perf_6.tolist() == [perf[5] for perf in p["performance"]]


def test_the_command_writes_the_job_s_log_and_refuses_another_run_s_evolution_log(made, tiny_file, tmp_path):
    out, evo = made
    args = ["best-curve", "--config", tiny_file, "--condition", "experts", "--run", 0, "--evolution", evo, "--quiet"]
    again = run_cli(*args, "--out", tmp_path / "again.mcap", "--threads", 2)
    assert again.returncode == 0, again.stderr
    assert (tmp_path / "again.mcap").read_bytes() == out.read_bytes()
    other = run_cli(*[a if a != 0 else 1 for a in args], "--out", tmp_path / "other.mcap")
    assert other.returncode == 1 and "not of run 1" in other.stderr and not (tmp_path / "other.mcap").exists()
    wrong = run_cli(*[a if a != "experts" else "reinforcers" for a in args], "--out", tmp_path / "wrong.mcap")
    assert wrong.returncode == 1 and "not of reinforcers" in wrong.stderr
    with pytest.raises(LogError, match="is a best-curve log"):
        reevaluate(Config.from_dict(TINY), "experts", 0, tmp_path / "x.mcap", out, progress=None)


def test_a_stopped_job_resumes_to_the_whole_job_s_bytes(made, tmp_path, monkeypatch):
    """Stopped right after its first generation's checkpoint, then run again: it goes on
    from there and writes the uninterrupted job's log, byte for byte."""
    whole, evo = made
    cfg = Config.from_dict(TINY)

    def job(out, progress):
        return reevaluate(cfg, "experts", 0, out, evo, progress=progress)

    assert_a_stopped_job_resumes(monkeypatch, job, tmp_path / "resumed.mcap", whole, "resuming after generation 1/3")


def test_the_audit_passes_the_log_and_refuses_one_forged(made, tmp_path):
    """`tdcbim audit` passes the log beside its evolution log. A life's fitness set above
    the mean of its performance, a seed that is not its config's, and a log of another
    evolution log of the same run are each BAD by name."""
    out, evo = made
    ok = run_cli("audit", evo, "--logs", out)
    assert ok.returncode == 0 and ok.stdout.count("OK  ") == 2, ok.stdout + ok.stderr

    def forge(name, change):
        def edit(topic, payload):
            if topic == TOPIC and payload["generation"] == 1:
                change(payload)
            return payload

        return rewrite_log(out, tmp_path / name, edit=edit)

    def fitness(p):
        p["fitness"][2] = 0.9

    path = forge("fitness.mcap", fitness)
    assert audit.audit_log(path) == []
    said = run_cli("audit", evo, "--logs", path)
    (one,) = [m.payload for m in read_messages(path) if m.payload["generation"] == 1]
    mean = float(np.mean(one["performance"][2]))
    assert said.returncode == 1 and said.stdout.splitlines()[1] == (
        f"BAD {path}: {TOPIC} message 1 (log time 1000000000): fitness[2] is 0.9, "
        f"the mean of its performance[2] {mean!r}"
    ), said.stdout

    def seed(p):
        p["seeds"][0] += 1

    path = forge("seed.mcap", seed)
    said = run_cli("audit", path)
    assert said.returncode == 1 and f"{TOPIC} message 1: seeds[0] is " in said.stdout, said.stdout

    other = rewrite_log(evo, tmp_path / "other_evolution.mcap", metadata=lambda n, r: r | {"git_revision": "other"})
    said = run_cli("audit", other, "--logs", out)
    assert said.returncode == 1 and f"BAD {out}: made from the evolution log {evo.name}" in said.stdout, said.stdout


def test_a_config_s_best_curve_section_is_its_stage_s_alone(made, tmp_path):
    """Another best_curve.lives: the log is refused by that key, and the evolution log,
    whose stage does not read the section, is read as before."""
    out, evo = made
    raw = dict(TINY, best_curve={"lives": 2})
    path = tmp_path / "two.yaml"
    path.write_text(yaml.safe_dump(raw))
    said = run_cli("audit", evo, "--logs", out, "--config", path)
    assert said.returncode == 1 and f"OK  {evo}" in said.stdout
    assert f"BAD {out}: made with another config than {path} (best_curve: None in the log" in said.stdout, said.stdout
    cfg = Config.from_dict(raw)
    two = reevaluate(cfg, "experts", 0, tmp_path / "two.mcap", evo, progress=None)
    assert [len(m.payload["seeds"]) for m in read_messages(two)] == [2, 2, 2]
    assert run_cli("audit", evo, "--logs", two, "--config", path).returncode == 0

"""`tdcbim audit --replay`: lives that the logs name, lived again, every logged number
compared bit for bit (experiments/replay.py); the certificate of what matched; a number
forged with consistent checksums fails the replay by name; the sample is seeded, covers
every log and costs about a tenth of the run."""

import json

import numpy as np
import pytest

from helpers import ROOT, TINY, rewrite_log, run_cli
from tdcbim.config import Config
from tdcbim.data import audit
from tdcbim.data.provenance import log_meta, read_log
from tdcbim.experiments import replay
from tdcbim.experiments.expected import expected


@pytest.fixture(scope="module")
def cfg():
    return Config.from_dict(TINY)


@pytest.fixture(scope="module")
def run(tiny_log, cfg, tmp_path_factory):
    """A small run of the tiny config: evolution logs, learning tests, a trace, a composition,
    a best curve."""
    from tdcbim.experiments.jobs import compose, learn, reevaluate, trace

    folder = tmp_path_factory.mktemp("replay_run")
    evo = [tiny_log("reinforcers", 0), tiny_log("experts", 0)]
    learning = [
        learn(cfg, "flat", 0, folder / "flat.mcap", progress=None),
        learn(cfg, "experts", 0, folder / "experts.mcap", evolution_log=evo[1], progress=None),
    ]
    traced = [trace(cfg, [evo[0]], folder / "reinforcers.mcap", progress=None)]
    composed = [compose(cfg, "experts", 0, folder / "compose.mcap", evo[1], progress=None)]
    best = [reevaluate(cfg, "reinforcers", 0, folder / "best_curve.mcap", evo[0], progress=None)]
    return {"evolution": evo, "learning": learning, "trace": traced, "composition": composed, "best_curve": best}


def read(paths):
    out = []
    for path in paths:
        meta = log_meta(path)
        meta, messages = read_log(path, meta["kind"], expect=expected)
        out.append(replay.Log(path, meta, messages))
    return out


def groups(run):
    """The audit's arguments: each kind of log a group of its own."""
    return [
        *run["evolution"],
        *("--logs", *run["learning"], "--logs", *run["trace"], "--logs", *run["composition"]),
        *("--logs", *run["best_curve"]),
    ]


def every(run):
    return [p for paths in run.values() for p in paths]


def test_a_sound_run_replays_bit_for_bit_and_the_certificate_says_what_matched(run, tmp_path):
    cert = tmp_path / "replay.json"
    out = run_cli("audit", *groups(run), "--replay", "--certificate", cert)
    assert out.returncode == 0, out.stdout + out.stderr
    assert len(out.stdout.splitlines()) == len(every(run)) and all(
        x.startswith("OK  ") for x in out.stdout.splitlines()
    )
    assert "[replay] " in out.stderr and "DIFFERS" not in out.stderr
    said = json.loads(cert.read_text())
    assert said["matched"] is True and said["verdict"] == "every number matched" and said["mode"] == "sample"
    assert set(said["environment"]) >= {"cpu", "os", "python", "numpy", "numba", "llvmlite", "git_revision"}
    assert {e["log"] for e in said["logs"]} == {str(p) for p in every(run)}
    assert all(e["replayed"] and all(r["matched"] for r in e["replayed"]) for e in said["logs"])  # every log covered
    kinds = {r["kind"] for e in said["logs"] for r in e["replayed"]}
    assert kinds == {"individual", "reevaluation", "test", "segment", "life", "followers", "best"}
    rows = {(r["log"], r["topic"]): r for r in said["summary"]}
    assert set(rows[str(run["learning"][0]), "/learning/curve"]["fields"]) >= {"rewards", "trials", "performance"}
    assert rows[str(run["evolution"][0]), "/evolution/generation"]["fields"] == ["fitness", "performance"]
    best_curve = rows[str(run["best_curve"][0]), "/evolution/best_reevaluation"]["fields"]
    assert best_curve == ["individual", "seeds", "fitness", "performance"]
    assert all(r["numbers"] > 0 and r["messages"] > 0 for r in said["summary"])
    md = replay.markdown_path(cert).read_text()
    assert md.startswith("# Replay certificate\n") and "every number matched" in md and said["environment"]["cpu"] in md


def test_replaying_everything_matches_too(run):
    out = run_cli("audit", *groups(run), "--replay", "all", "--threads", "2")
    assert out.returncode == 0, out.stdout + out.stderr
    assert "DIFFERS" not in out.stderr


def test_the_sample_is_reproducible_covers_every_log_and_costs_about_a_tenth(run):
    logs = read(every(run))
    one, two = replay.plan(logs), replay.plan(list(reversed(read(every(run)))))
    assert [(i.log.path, i.what) for i in one.items] == [(i.log.path, i.what) for i in two.items]
    assert {i.log.path for i in one.items} == set(every(run))
    for log in logs:  # one item of each kind of each log, at least
        found, why = replay.items(log, {x.path: x for x in logs}, "sample")
        assert not why and {i.kind for i in found} == {i.kind for i in one.items if i.log.path == log.path}
    covering = sum(i.steps for i in one.items[: one.first])  # may cost more than the budget; the rest fit it
    assert one.steps <= max(one.budget, covering) and (one.steps == covering or one.steps <= one.budget)
    assert one.budget == int(replay.SHARE * one.run_steps)
    every_one = replay.plan(logs, "all")
    assert len(every_one.items) > len(one.items) and every_one.budget == every_one.run_steps


def test_a_number_forged_with_consistent_checksums_fails_the_replay_by_name(run, tmp_path, cfg):
    """A re-evaluation life's fitness and performance set to 0.5 (their mean: the content
    checks pass, and the CRCs hold), and a learning curve with one more reward and trial
    in a window, its performance recomputed: only living the life again tells."""
    from tdcbim.experiments.derived import curve_performance
    from tdcbim.model.oracle import reward_rates

    def life(topic, payload):
        if topic == "/evolution/reevaluation":
            payload["fitness"][1], payload["performance"][1] = 0.5, [0.5] * 6
        return payload

    evo = rewrite_log(run["evolution"][1], tmp_path / "evolution.mcap", edit=life)
    assert audit.audit_log(evo) == [] and run_cli("audit", evo).returncode == 0
    cert = tmp_path / "c.json"
    out = run_cli("audit", evo, "--replay", "all", "--certificate", cert)
    assert out.returncode == 1
    said = out.stdout.splitlines()[0]
    assert said.startswith(
        f"BAD {evo}: replay: /evolution/reevaluation message 0 (log time 3000000000): fitness[1] is 0.5 in the log, "
    ), said
    assert " re-lived (and 1 more fields)" in said and "DIFFERS" in out.stderr
    got = json.loads(cert.read_text())
    assert got["matched"] is False and got["verdict"] == "a number differs"
    assert [p for e in got["logs"] for r in e["replayed"] for p in r["problems"]] == [
        said[len(f"BAD {evo}: replay: ") :]
    ]

    rates = reward_rates(cfg)
    seen = []

    def curve(topic, payload):
        if topic == "/learning/curve" and not seen:
            seen.append(payload["task"])
            payload["rewards"][0] += 1.0
            payload["trials"][0] += 1.0
            payload["performance"] = curve_performance(rates, payload).tolist()
        return payload

    learned = rewrite_log(run["learning"][0], tmp_path / "flat.mcap", edit=curve)
    assert audit.audit_log(learned) == [] and run_cli("audit", learned).returncode == 0
    out = run_cli("audit", learned, "--replay", "all")
    assert out.returncode == 1
    assert out.stdout.startswith(f"BAD {learned}: replay: /learning/curve message 0 (log time 0): rewards[0] is "), (
        out.stdout
    )
    assert " re-lived (and 2 more fields)" in out.stdout


def test_a_best_curve_forged_with_consistent_numbers_fails_the_replay_by_name(run, tmp_path):
    """A best-curve life's fitness and performance set to 0.5 (the content checks pass),
    and a generation's individual set to another: only the replay, with the evolution log,
    tells. Without its evolution log the log is not replayed, and that is said."""
    evo, (best,) = run["evolution"][0], run["best_curve"]

    def life(topic, payload):
        if topic == "/evolution/best_reevaluation" and payload["generation"] == 2:
            payload["fitness"][3], payload["performance"][3] = 0.5, [0.5] * 6
        return payload

    forged = rewrite_log(best, tmp_path / "best.mcap", edit=life)
    assert run_cli("audit", evo, "--logs", forged).returncode == 0
    out = run_cli("audit", evo, "--logs", forged, "--replay", "all")
    assert out.returncode == 1 and out.stdout.splitlines()[1].startswith(
        f"BAD {forged}: replay: /evolution/best_reevaluation message 2 (log time 2000000000): fitness[3] is 0.5 in the "
        "log, "
    ), out.stdout

    def other(topic, payload):
        if topic == "/evolution/best_reevaluation" and payload["generation"] == 1:
            payload["individual"] = (payload["individual"] + 1) % TINY["evolution"]["population"]
        return payload

    forged = rewrite_log(best, tmp_path / "individual.mcap", edit=other)
    out = run_cli("audit", evo, "--logs", forged, "--replay", "all")
    said = " replay: /evolution/best_reevaluation message 1 (log time 1000000000): individual is "
    assert out.returncode == 1 and said in out.stdout, out.stdout
    alone = run_cli("audit", best, "--replay")
    assert alone.returncode == 0 and f"not replayed: {best}: its evolution log (" in alone.stderr


def test_a_log_made_before_the_simulation_was_portable_is_not_replayed(tmp_path):
    """The logs published before 2026-12-25 were made with the C library's functions and
    NumPy's normals (derived.portable): the replay says so and lives none of its lives;
    forced to, it names the field that differs and why. (The default run's, made since,
    is replayed: the workflow's audit does it.)"""
    published = ROOT / "docs/results/baselines/evolution/reinforcers/run0.mcap"
    out = run_cli("audit", published, "--replay")
    assert out.returncode == 0, out.stdout + out.stderr
    assert f"not replayed: {published}: made at revision " in out.stderr
    assert "before the simulation was portable (3e9a4abbc7da)" in out.stderr
    (log,) = read([published])
    found, why = replay.items(log, {log.path: log}, "sample", older=True)
    item = next(i for i in found if i.kind == "reevaluation")
    _, problems = replay.compare(log, item.replay())
    assert len(problems) == 1 and problems[0].startswith("/evolution/reevaluation message 0 (log time ")
    assert "its lives drew NumPy's normals and called the C library's functions" in problems[0]


def test_the_certificate_needs_the_replay_and_is_an_output(run, tmp_path):
    out = run_cli("audit", run["evolution"][0], "--certificate", tmp_path / "c.json")
    assert out.returncode == 2 and "--certificate: needs --replay" in out.stderr
    out = run_cli("audit", run["evolution"][0], "--replay", "--certificate", run["evolution"][0])
    assert out.returncode == 2 and "--certificate" in out.stderr


def test_a_row_mean_is_the_mean_of_the_row():
    """substance.means takes np.mean over each row at once: the same bits as one row at a time."""
    from tdcbim.data.substance import means

    rng = np.random.default_rng(0)
    rows = rng.random((500, 6)) * rng.choice([1e-3, 1.0, 7.0], (500, 1))
    assert np.array_equal(means(rows.tolist()).view(np.uint64), np.array([np.mean(r) for r in rows]).view(np.uint64))


@pytest.mark.slow
def test_the_workflow_replays_the_default_sample_and_writes_its_certificate(tiny_run):
    folder, ran = tiny_run
    assert ran.returncode == 0, ran.stderr[-3000:]
    said = json.loads((folder / "results/replay.json").read_text())
    assert said["matched"] is True and said["mode"] == "sample"
    logs = sorted(str(p.relative_to(folder)) for p in (folder / "results").rglob("*.mcap"))
    assert sorted(e["log"] for e in said["logs"]) == logs and all(e["replayed"] for e in said["logs"])
    assert said["steps"]["replayed"] <= 0.15 * said["steps"]["run"]
    assert (folder / "results/replay.md").read_text().startswith("# Replay certificate")
    assert "[replay] " in (folder / "results/logs/audit.log").read_text()


def test_an_arm_of_the_studies_beyond_the_paper_replays_too(cfg, tmp_path):
    """An arm's log (experiments/studies.py, every run in one log): its tests re-lived whole,
    the noise reinforcer's stream too."""
    from tdcbim.experiments.studies import run_arm

    log = run_arm(cfg, "noise_td", tmp_path / "noise_td.mcap", progress=None)
    cert = tmp_path / "c.json"
    out = run_cli("audit", log, "--replay", "all", "--certificate", cert)
    assert out.returncode == 0, out.stdout + out.stderr
    (entry,) = json.loads(cert.read_text())["logs"]
    assert [r["what"] for r in entry["replayed"]] == [f"run {r}, learning test {t}" for r in range(2) for t in range(2)]
    topics = {row["topic"] for r in entry["replayed"] for row in r["compared"]}
    assert topics == {"/learning/curve", "/beyond/childhood"}

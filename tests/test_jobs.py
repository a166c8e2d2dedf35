"""A GA run logs to MCAP every generation, the best genome and the re-evaluation, the
same bytes for the same seed, with progress on stderr. Kills and resumes: test_resume.py."""

import io

from helpers import TINY, run_cli
from tdcbim.config import Config
from tdcbim.data.logs import read_messages, read_metadata
from tdcbim.experiments import evolution as ga
from tdcbim.experiments.jobs import evolve
from tdcbim.experiments.plan import run_steps
from tdcbim.experiments.progress import Progress
from tdcbim.experiments.resumable import checkpoint_path


def test_log_holds_every_generation_the_best_genome_and_the_reevaluation(tiny_cfg, tmp_path):
    out = evolve(tiny_cfg, "experts", 0, tmp_path / "e.mcap", progress=None)
    msgs = list(read_messages(out))
    gens = [m.payload for m in msgs if m.topic == "/evolution/generation"]
    assert [g["generation"] for g in gens] == [0, 1, 2]
    assert all(len(g["fitness"]) == 4 and len(g["performance"][0]) == 6 for g in gens)
    best = int(ga.rank(gens[0]["fitness"])[0])
    assert gens[0]["parent"] == [-1] * 4 and gens[1]["parent"][:2] == [best, best]
    bests = [m.payload for m in msgs if m.topic == "/evolution/best"]
    assert bests[0]["individual"] == best and bests[0]["fitness"] == max(gens[0]["fitness"])
    re = [m.payload for m in msgs if m.topic == "/evolution/reevaluation"]
    assert len(re) == 1 and len(re[0]["fitness"]) == 2
    assert [m.log_time for m in msgs] == sorted(m.log_time for m in msgs)
    meta = read_metadata(out)["run"]
    assert meta["seed"] == "11" and meta["condition"] == "experts" and meta["git_revision"]
    assert not checkpoint_path(out).exists()


def test_same_seed_same_bytes_other_seed_other_log(tiny_cfg, tmp_path):
    a = evolve(tiny_cfg, "experts_selector", 1, tmp_path / "a.mcap", progress=None).read_bytes()
    b = evolve(tiny_cfg, "experts_selector", 1, tmp_path / "b.mcap", progress=None).read_bytes()
    other = tiny_cfg.replace(experiment__seed=12)
    c = evolve(other, "experts_selector", 1, tmp_path / "c.mcap", progress=None).read_bytes()
    assert a == b and a != c


def test_evolve_command_shows_progress_and_refuses_bad_input(tiny_file, tmp_path):
    out = tmp_path / "r.mcap"
    done = run_cli("evolve", "--config", tiny_file, "--condition", "experts", "--run", "0", "--out", out)
    assert done.returncode == 0, done.stderr
    assert "[experts run 0] 3/3  best" in done.stderr and "ETA" in done.stderr and "M steps/s" in done.stderr
    bad = run_cli("evolve", "--config", tiny_file, "--condition", "flat", "--run", "0", "--out", out)
    assert bad.returncode == 2 and "--condition" in bad.stderr and "Traceback" not in bad.stderr
    bad = run_cli("evolve", "--config", tiny_file, "--condition", "experts", "--run", "-1", "--out", out)
    assert bad.returncode == 2 and "--run" in bad.stderr
    assert run_steps(Config.from_dict(TINY), "experts") == (3 * 4 + 2) * 6 * 600


def test_genome_writes_the_elite_that_life_re_runs(tiny_log, tiny_file, tmp_path):
    """`tdcbim genome LOG` writes the final elite's genes as `life --genome` reads them: its
    first re-evaluation life, run again, has the logged fitness; --run-best picks the log
    whose elite re-evaluated best; --generation G writes that generation's best genome."""
    import json

    logs = [tiny_log("experts", run) for run in (0, 1)]
    reevals = [next(read_messages(p, ["/evolution/reevaluation"])).payload for p in logs]
    best = max((0, 1), key=lambda r: sum(reevals[r]["fitness"]))
    out = run_cli("genome", *logs, "--run-best", "--out", tmp_path / "g.json")
    assert out.returncode == 0 and f"experts run {best}, final elite" in out.stderr, out.stderr
    assert json.loads((tmp_path / "g.json").read_text()) == reevals[best]["genome"]
    seed = reevals[best]["seeds"][0]
    life = run_cli("life", "--condition", "experts", "--seed", seed, "--genome", tmp_path / "g.json",
                  "--config", tiny_file, "--json")  # fmt: skip
    assert json.loads(life.stdout)["fitness"] == reevals[best]["fitness"][0]
    gen1 = [m.payload for m in read_messages(logs[0], ["/evolution/best"])][1]
    assert json.loads(run_cli("genome", logs[0], "--generation", 1).stdout) == gen1["genome"]
    for args, needle in (
        ((*logs,), "add --run-best"),
        ((logs[0], "--generation", 9), "no best genome of generation 9"),
    ):
        bad = run_cli("genome", *args)
        assert bad.returncode == 2 and needle in bad.stderr and len(bad.stderr.splitlines()) == 1, bad.stderr


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_draws_a_bar_on_a_terminal_and_plain_lines_elsewhere():
    """On a terminal a job's progress is one bar (rich) with its count, summary, speed and
    ETA, its other lines above it; in a file or a pipe, one plain line per unit."""
    plain, tty = io.StringIO(), _Terminal()
    for stream in (plain, tty):
        bar = Progress("experts run 0", 3, stream)
        bar.say("resuming after generation 1/3")
        for n in (2, 3):
            bar.step(n, f"best 0.{n}00", 1000)
        bar.close()
    lines = plain.getvalue().splitlines()
    assert lines[0] == "[experts run 0] resuming after generation 1/3"
    expected = [["[experts run 0] 2/3", "best 0.200"], ["[experts run 0] 3/3", "best 0.300"]]
    assert [line.split("  ")[:2] for line in lines[1:]] == expected
    assert all(" M steps/s  ETA " in line for line in lines[1:])
    drawn = tty.getvalue()
    assert "[experts run 0] resuming after generation 1/3" in drawn
    assert "3/3" in drawn and "best 0.300" in drawn and "M steps/s  ETA" in drawn
    assert "━" in drawn  # the bar
    assert "[experts run 0] 2/3  best" not in drawn  # no plain line per unit


def test_progress_to_nowhere_says_nothing():
    bar = Progress("x", 2, None)
    bar.say("nothing")
    bar.step(1, "", 10)
    bar.close()

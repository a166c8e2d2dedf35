"""A job on N threads writes the very log it writes on one: evolve, learn, study, compose and
reevaluate (the best curve), for N = 1, 2, 3, and when resumed at one N from a checkpoint
written at another."""

import io
import threading
import time

import pytest
import yaml

from helpers import TINY, Stopped, stop_after_checkpoint
from tdcbim.cli import main
from tdcbim.config import Config
from tdcbim.experiments import bench, jobs, studies
from tdcbim.experiments.resumable import checkpoint_path
from tdcbim.experiments.workers import in_order
from tdcbim.model import kernel
from tdcbim.model.world import World

# two childhoods per reinforcers individual: a generation's lives are grouped back by individual
RAW = dict(TINY, evolution=dict(TINY["evolution"], childhood_seeds=2))
CFG = Config.from_dict(RAW)


def _job(job: str, evolution_log):
    """job(out, threads, progress=None): evolve reinforcers run 0, learn its elite, or a beyond arm."""
    return {
        "evolve": lambda out, n, progress=None: jobs.evolve(CFG, "reinforcers", 0, out, progress, threads=n),
        "learn": lambda out, n, progress=None: jobs.learn(
            CFG, "reinforcers", 0, out, evolution_log, progress, threads=n
        ),
        "study": lambda out, n, progress=None: studies.run_arm(CFG, "noise_td", out, None, progress, threads=n),
        "compose": lambda out, n, progress=None: jobs.compose(
            CFG, "reinforcers", 0, out, evolution_log, progress, threads=n
        ),
        "reevaluate": lambda out, n, progress=None: jobs.reevaluate(
            CFG, "reinforcers", 0, out, evolution_log, progress, threads=n
        ),
    }[job]


@pytest.fixture(scope="module")
def evolution_log(tmp_path_factory):
    return jobs.evolve(CFG, "reinforcers", 0, tmp_path_factory.mktemp("threads") / "ev.mcap", None)


def test_results_come_in_the_order_of_the_items_not_of_completion():
    """The first item finishes last, yet comes first; an item's error reaches the caller."""
    assert list(in_order(lambda s: time.sleep(s) or s, [0.2, 0.0, 0.1], threads=3)) == [0.2, 0.0, 0.1]
    with pytest.raises(ZeroDivisionError):
        list(in_order(lambda x: 1 / x, [1, 0, 2], threads=2))


def test_the_kernel_releases_the_gil_while_it_steps():
    """This thread runs on while a childhood steps on another: its longest pause is a small
    part of the call (holding the GIL, the loop would pause it for the whole call)."""
    world = World.build(Config())
    brain, carry, rec, p, u, z = bench._setup(world, 500_000, seed=0)
    kernel.childhood(world, brain, carry, rec, p, u[:10], z[:10], 0)  # compiled or loaded before the clock
    stepping = threading.Thread(target=kernel.childhood, args=(world, brain, carry, rec, p, u, z, 0))
    start = last = time.perf_counter()
    pause = 0.0
    stepping.start()
    while stepping.is_alive():
        now = time.perf_counter()
        pause, last = max(pause, now - last), now
    assert pause < (time.perf_counter() - start) / 3


@pytest.mark.parametrize("job", ["evolve", "learn", "study", "compose", "reevaluate"])
def test_a_job_writes_the_same_bytes_on_1_2_and_3_threads(job, evolution_log, tmp_path):
    run = _job(job, evolution_log)
    logs = [run(tmp_path / f"{n}.mcap", n).read_bytes() for n in (1, 2, 3)]
    assert logs[0] == logs[1] == logs[2]


@pytest.mark.parametrize(
    "job, key, at",
    [
        ("evolve", "generation", 2),
        ("learn", "done", 1),
        ("study", "done", 2),
        ("compose", "done", 1),
        ("reevaluate", "done", 1),
    ],
)
def test_a_job_resumed_at_another_thread_count_writes_the_same_bytes(
    job, key, at, evolution_log, tmp_path, monkeypatch
):
    """Stopped after a checkpoint written on 3 threads, resumed on 2: the log of 1 thread."""
    run = _job(job, evolution_log)
    whole = run(tmp_path / "whole.mcap", 1)
    out = tmp_path / "resumed.mcap"
    with monkeypatch.context() as m:
        stop_after_checkpoint(m, at, key)
        with pytest.raises(Stopped):
            run(out, 3)
    assert not out.exists() and checkpoint_path(out).exists()
    said = io.StringIO()
    assert run(out, 2, said).read_bytes() == whole.read_bytes()
    assert "resuming after" in said.getvalue()


def test_threads_option_gives_the_same_log_and_refuses_zero(tmp_path, capsys):
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(RAW))
    args = ["evolve", "--config", str(path), "--condition", "experts", "--run", "0", "--quiet"]
    assert main([*args, "--out", str(tmp_path / "1.mcap")]) == 0
    assert main([*args, "--out", str(tmp_path / "2.mcap"), "--threads", "2"]) == 0
    assert (tmp_path / "1.mcap").read_bytes() == (tmp_path / "2.mcap").read_bytes()
    assert main([*args, "--out", str(tmp_path / "0.mcap"), "--threads", "0"]) == 2
    assert "--threads must be a positive integer" in capsys.readouterr().err

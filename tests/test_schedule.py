"""The longest jobs first, and tools/schedule.py, the schedule simulation behind the scaling
table of docs/performance.md: hand-made cases whose optimum is known, and the paper scale's
priorities as a dry run plans them."""

import importlib.util
import sys

import pytest

from helpers import ROOT

spec = importlib.util.spec_from_file_location("schedule_tool", ROOT / "tools/schedule.py")
schedule = importlib.util.module_from_spec(spec)
sys.modules["schedule_tool"] = schedule  # its dataclasses look their module up
spec.loader.exec_module(schedule)
Job, simulate, critical_path = schedule.Job, schedule.simulate, schedule.critical_path


def test_longest_first_reaches_the_known_optimum_where_the_order_given_does_not():
    """Five 1 s jobs and one 5 s job on 2 cores: the optimum is 5 s (10 s of work on 2 cores,
    and the 5 s job alone on one). In the order given, the 5 s job starts last: 7 s."""
    lengths = [1, 1, 1, 1, 1, 5]
    in_order = [Job(f"j{i}", seconds=s) for i, s in enumerate(lengths)]
    longest = [Job(f"j{i}", priority=s, seconds=s) for i, s in enumerate(lengths)]
    assert simulate(in_order, 2).makespan == 7
    found = simulate(longest, 2)
    assert found.makespan == 5 and found.starts[5][:2] == (0, 5) and found.busy == 10


def test_a_job_runs_its_lives_in_rounds_of_its_threads():
    job = Job("ga", threads=4, startup=0.5, batches=[(4, 1.0), (2, 1.0)])
    assert job.duration(4) == 0.5 + 1 + 1
    assert job.duration(2) == 0.5 + 2 + 1
    assert job.duration(3) == 0.5 + 2 + 1  # 4 lives on 3 threads: two rounds
    # a quarter of each life holds the GIL: amdahl serialises it, overlap hides it
    assert job.duration(4, serial=0.25) == 0.5 + (4 * 0.25 + 0.75) + (2 * 0.25 + 0.75)
    assert job.duration(4, serial=0.25, model="overlap") == 0.5 + 1 + 1
    # on 2 cores it gets 2 threads (Snakemake caps a job's threads at --cores), on 8 its own 4
    assert simulate([job], 2).makespan == job.duration(2)
    assert simulate([job], 8).makespan == job.duration(4)
    assert simulate([job], 8, max_threads=1).makespan == job.duration(1) == 0.5 + 6


def test_a_job_waits_for_its_inputs_and_the_critical_path_is_the_longest_chain():
    # a (2 s) -> b (3 s) -> d (1 s), and c (4 s) -> d: the path a, b, d is 6 s
    jobs = [Job("a", seconds=2), Job("b", seconds=3, deps=[0]), Job("c", seconds=4), Job("d", seconds=1, deps=[1, 2])]
    assert critical_path(jobs, 1) == (6, [0, 1, 3])
    assert simulate(jobs, 3).makespan == 6 and simulate(jobs, 3).starts[3][0] == 5
    assert simulate(jobs, 1).makespan == 10
    with pytest.raises(ValueError, match="wait for themselves"):
        simulate([Job("x", deps=[1]), Job("y", deps=[0])], 2)


def test_a_wide_job_waits_for_its_cores_while_narrow_ones_fill_them():
    """List scheduling: the 4-thread job (higher priority) takes 4 of 6 cores, and the two
    1-thread jobs run beside it; a third 4-thread job waits for it."""
    jobs = [Job("w1", 9, 4, seconds=2), Job("w2", 9, 4, seconds=2), Job("n1", seconds=2), Job("n2", seconds=2)]
    found = simulate(jobs, 6)
    assert [found.starts[i][0] for i in range(4)] == [0, 2, 0, 0] and found.makespan == 4


def test_the_measured_job_times_are_read_from_the_performance_page():
    times = schedule.measured_times((ROOT / "docs/performance.md").read_text())
    assert times["reinforcers GA runs"] == 90 * 60 / 10 and times["learning-test jobs"] == 19 * 60 / 50
    assert schedule.seconds_of("1 h 17 min 27 s") == 4647
    with pytest.raises(ValueError, match="no job-table row"):
        schedule.measured_times("| jobs | number | each | together | share |")


@pytest.fixture(scope="module")
def paper_dry_run():
    return schedule.paper_dry_run()


@pytest.mark.slow
def test_the_reinforcers_ga_runs_have_the_highest_priority_of_the_paper_scale(paper_dry_run):
    """A rule's priority is its job's agent steps in millions (workflow/rules/resources.smk), so
    the reinforcers GA runs start first, then the other GA runs, then the learning tests;
    the resolved configs, which take a second and gate them, before all."""
    jobs = schedule.dry_run_jobs(paper_dry_run)
    assert len(jobs) == 164  # 96 jobs, the 30 composition read-outs, 6 figures, the 30 best curves (with `all`)
    rank = {}
    for job in jobs:
        kind = job["wildcards"].get("condition", "") if job["rule"] == "evolve" else job["rule"]
        rank.setdefault(kind, set()).add(job["priority"])
    assert rank["reinforcers"] == {1283} and rank["experts"] == rank["experts_selector"] == {241}
    assert rank["learn"] == {60, 62} and rank["audit"] == {0} and rank["settings"] == {1284}
    assert rank["best_curve"] == {128, 48}  # 100 generations x 4 lives of 320k and 120k steps
    reinforcers = [job for job in jobs if job["rule"] == "evolve" and job["wildcards"]["condition"] == "reinforcers"]
    assert len(reinforcers) == 10 and all(job["threads"] == 4 for job in reinforcers)


@pytest.mark.slow
def test_the_scaling_table_of_the_performance_page_is_what_the_simulation_gives(paper_dry_run):
    jobs = schedule.paper_jobs(paper_dry_run, schedule.measured_times((ROOT / "docs/performance.md").read_text()))
    # the job time measured, 30 best curves (400 lives each at their GA life's time, 970 s in
    # all) and their table and config (8 s each, as the other short jobs)
    assert len(jobs) == 163 and sum(job.duration(1) for job in jobs) == pytest.approx(148.8 * 60 + 970.217 + 16)
    assert schedule.table(jobs) in (ROOT / "docs/performance.md").read_text()

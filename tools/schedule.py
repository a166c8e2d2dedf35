"""The paper scale's wall time on C cores, simulated from its measured job times.

    python tools/schedule.py                  the scaling table of docs/performance.md
    python tools/schedule.py --cores 16 -v    one core count, every job's start and end

The jobs come from a Snakemake dry run of config/paper.yaml: their rules, wildcards, inputs,
outputs, threads and priorities. Their one-thread times come from docs/performance.md's job
table: each kind's total over its number. A GA run's generations and lives, and a
learning-test job's tests, come from the published run's configs (docs/results/paper/config/).
A best-curve job, not in that table, lives its lives at its condition's GA life's time
(the same lives: best_curve at its default, which those configs leave out).

A job on T threads pays its start-up, then runs its lives in rounds of T. Of each life a
share `serial` holds the GIL. Two models bound the truth: "amdahl" runs those shares one
after another with no kernel beside them; "overlap" lets them overlap other threads'
kernels. The scheduler is list scheduling: whenever cores are free, the ready jobs in
priority order, each started if its threads fit. Snakemake gives a job at most --cores
(and --max-threads) threads.
"""

from __future__ import annotations

import argparse
import heapq
import math
import re
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from tdcbim.config import Config
from tdcbim.experiments.evolution import lives_per_individual
from tdcbim.experiments.plan import best_curve_generations

ROOT = Path(__file__).resolve().parents[1]
PERFORMANCE = ROOT / "docs/performance.md"
PAPER_CONFIG = ROOT / "docs/results/paper/config"
CORES = (2, 4, 8, 16, 64, 256)
STARTUP = 1.5  # s a job pays before its first life, at a quiet hour (docs/performance.md)
SERIAL = 0.045  # share of a life that holds the GIL: the Python in a life (4%) and the GA's (0.5%)
JOB_TABLE = "### The paper scale, run whole"  # the heading of docs/performance.md's job table
# the rows of that job table, and the jobs each one times
KINDS = {
    "reinforcers GA runs": ("evolve", "reinforcers"),
    "experts GA runs": ("evolve", "experts"),
    "experts + selector GA runs": ("evolve", "experts_selector"),
    "learning-test jobs": ("learn", None),
    "traces, configs, tables, figures, summary, audit": (None, None),
}


@dataclass
class Job:
    """One job: its name, priority, threads (the rule's), the jobs it waits for, and its
    work: a start-up, then batches of (lives, seconds a life), else `seconds` on one thread."""

    name: str
    priority: float = 0
    threads: int = 1
    deps: list[int] = field(default_factory=list)
    seconds: float = 0.0
    startup: float = 0.0
    batches: list[tuple[int, float]] = field(default_factory=list)

    def duration(self, threads: int, serial: float = 0.0, model: str = "amdahl") -> float:
        """Wall time on `threads` threads."""
        time = self.startup + self.seconds
        for lives, life in self.batches:
            rounds = math.ceil(lives / threads)
            if model == "amdahl":
                time += lives * life * serial + rounds * life * (1 - serial)
            else:
                time += max(rounds * life, lives * life * serial)
        return time


@dataclass
class Schedule:
    makespan: float
    busy: float  # core-seconds the jobs held (their threads x their wall time)
    starts: dict[int, tuple[float, float, int]]  # job: (start, end, threads)


def simulate(jobs: list[Job], cores: int, max_threads: int | None = None, serial=0.0, model="amdahl") -> Schedule:
    """List scheduling of `jobs` on `cores` cores, the ready ones in priority order (ties: in
    the order given); a job gets min(its threads, cores, max_threads) threads."""
    cap = min(cores, max_threads or cores)
    waiting = {i: set(job.deps) for i, job in enumerate(jobs)}
    running: list[tuple[float, int]] = []
    starts: dict[int, tuple[float, float, int]] = {}
    now, free, busy = 0.0, cores, 0.0
    while waiting or running:
        ready = sorted((i for i, deps in waiting.items() if not deps), key=lambda i: (-jobs[i].priority, i))
        for i in ready:
            threads = min(jobs[i].threads, cap)
            if threads <= free:
                end = now + jobs[i].duration(threads, serial, model)
                starts[i] = (now, end, threads)
                busy += threads * (end - now)
                free -= threads
                heapq.heappush(running, (end, i))
                del waiting[i]
        if not running:
            raise ValueError(f"jobs that wait for themselves: {sorted(waiting)}")
        now, done = heapq.heappop(running)
        free += starts[done][2]
        for deps in waiting.values():
            deps.discard(done)
    return Schedule(now, busy, starts)


def critical_path(jobs: list[Job], threads: int, serial=0.0, model="amdahl") -> tuple[float, list[int]]:
    """The longest chain of dependent jobs, each on min(its threads, `threads`): its time and jobs."""
    memo: dict[int, tuple[float, list[int]]] = {}

    def longest(i: int) -> tuple[float, list[int]]:
        if i not in memo:
            before = max((longest(d) for d in jobs[i].deps), default=(0.0, []))
            own = jobs[i].duration(min(jobs[i].threads, threads), serial, model)
            memo[i] = (before[0] + own, [*before[1], i])
        return memo[i]

    return max((longest(i) for i in range(len(jobs))), key=lambda found: found[0])


# ---- the paper scale's jobs: a dry run, the measured times, the published configs


def seconds_of(text: str) -> float:
    """Seconds of a duration as docs/performance.md writes it: "1 h 30 min", "8 min 27 s"."""
    units = {"h": 3600, "min": 60, "s": 1}
    found = re.findall(r"(\d+(?:\.\d+)?)\s*(h|min|s)\b", text)
    if not found:
        raise ValueError(f"not a duration: {text!r}")
    return sum(float(n) * units[u] for n, u in found)


def measured_times(markdown: str) -> dict[str, float]:
    """Seconds of one job of each kind (KINDS): the row's "together" over its "number", from
    the job table under JOB_TABLE (the one the scaling table is computed from; the page's
    other job tables, of other runs and machines, are not read)."""
    section = markdown.partition(JOB_TABLE)[2].split("\n#", 1)[0]  # up to the next heading
    times = {}
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        kind = cells[0].split(" (")[0]  # "reinforcers GA runs (100 generations ...)"
        if len(cells) == 5 and kind in KINDS:
            times[kind] = seconds_of(cells[3]) / int(cells[1])
    missing = set(KINDS) - set(times)
    if missing:
        raise ValueError(f"{PERFORMANCE.name}: no job-table row for {sorted(missing)}")
    return times


def dry_run_jobs(text: str) -> list[dict]:
    """The jobs of a dry run's output: rule, jobid, inputs, outputs, wildcards, priority, threads."""
    jobs, job, pad = [], None, ""
    for line in text.splitlines():
        if m := re.match(r"^( *)(?:local)?rule (\w+):$", line):  # a job of a group job is indented
            job = {"rule": m[2], "input": [], "output": [], "wildcards": {}, "priority": 0, "threads": 1}
            jobs.append(job)
            pad = m[1]
        elif job is not None and (m := re.match(rf"^{pad}    (\w+): (.*)$", line)):
            key, value = m[1], m[2]
            if key in ("input", "output"):
                job[key] = value.split(", ")
            elif key == "wildcards":
                job[key] = dict(pair.split("=", 1) for pair in value.split(", "))
            elif key in ("priority", "threads", "jobid"):
                job[key] = float(value) if key == "priority" else int(value)
        elif not line.startswith(pad + "    "):
            job = None
    unique = {job["jobid"]: job for job in jobs}  # a dry run may print a job twice
    return [unique[k] for k in sorted(unique)]


def paper_dry_run() -> str:
    """A dry run of config/paper.yaml with every rule's own threads (256 cores)."""
    with tempfile.TemporaryDirectory() as folder:
        cmd = [sys.executable, "-m", "snakemake", "-n", "--cores", "256", "-s", str(ROOT / "Snakefile")]
        cmd += ["-d", folder, "--configfile", str(ROOT / "config/paper.yaml")]
        out = subprocess.run(cmd, capture_output=True, text=True, check=True)
    return out.stdout + out.stderr


def paper_jobs(dry_run: str, times: dict[str, float]) -> list[Job]:
    """The paper scale's jobs with their measured work (one thread) and dependencies."""
    evolve = Config.from_file(PAPER_CONFIG / "evolve.yaml")
    learn = Config.from_file(PAPER_CONFIG / "learn.yaml")
    found = [j for j in dry_run_jobs(dry_run) if j["rule"] != "all"]
    kind_of = {v: k for k, v in KINDS.items()}
    producer = {path: i for i, j in enumerate(found) for path in j["output"]}
    jobs = []
    for j in found:
        wild = j["wildcards"]
        name = j["rule"] + "".join(f" {k}={v}" for k, v in wild.items())
        job = Job(name, j["priority"], j["threads"], sorted({producer[p] for p in j["input"] if p in producer}))
        if j["rule"] in ("evolve", "best_curve"):
            ev = evolve.evolution
            lives = ev.population * lives_per_individual(evolve, wild["condition"])
            total = times[kind_of[("evolve", wild["condition"])]] - STARTUP
            life = total / (ev.generations * lives + ev.reevaluations)
            job.startup, job.batches = STARTUP, [(lives, life)] * ev.generations + [(ev.reevaluations, life)]
            if j["rule"] == "best_curve":  # every re-evaluated generation's lives at once
                job.batches = [(len(best_curve_generations(evolve)) * evolve.best_curve.lives, life)]
        elif j["rule"] == "learn":
            tests = learn.learning_test.repeats
            total = times[kind_of[("learn", None)]] - STARTUP
            job.startup, job.batches = STARTUP, [(tests, total / tests)]
        else:
            job.seconds = times[kind_of[(None, None)]]
        jobs.append(job)
    return jobs


def minutes(seconds: float) -> str:
    return f"{int(seconds // 60)} min {round(seconds % 60):02d} s"


def table(jobs: list[Job], serial: float = SERIAL) -> str:
    """The scaling table (markdown): each core count's simulated wall time in both models."""
    cpu = sum(job.duration(1) for job in jobs)
    rows = [
        "| cores | simulated wall time, amdahl | overlap | job time / cores | critical path (amdahl) |",
        "|---|---|---|---|---|",
    ]
    for cores in CORES:
        amdahl = simulate(jobs, cores, serial=serial, model="amdahl").makespan
        overlap = simulate(jobs, cores, serial=serial, model="overlap").makespan
        path = critical_path(jobs, cores, serial, "amdahl")[0]
        rows.append(f"| {cores} | {minutes(amdahl)} | {minutes(overlap)} | {minutes(cpu / cores)} | {minutes(path)} |")
    one = simulate(jobs, 2, max_threads=1).makespan
    rows.append(f"| 2, one thread a job (`--max-threads 1`) | {minutes(one)} | {minutes(one)} | {minutes(cpu / 2)} | |")
    return "\n".join(rows)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cores", type=int, help="one core count: its schedule, job by job (with -v)")
    parser.add_argument("--max-threads", type=int, help="at most this many threads a job (Snakemake's)")
    parser.add_argument("--serial", type=float, default=SERIAL, help=f"share of a life holding the GIL ({SERIAL})")
    parser.add_argument("--model", choices=("amdahl", "overlap"), default="amdahl")
    parser.add_argument("-v", "--verbose", action="store_true", help="every job's start, end and threads")
    args = parser.parse_args(argv)
    jobs = paper_jobs(paper_dry_run(), measured_times(PERFORMANCE.read_text()))
    if args.cores is None:
        print(table(jobs, args.serial))
        return 0
    found = simulate(jobs, args.cores, args.max_threads, args.serial, args.model)
    path_time, path = critical_path(jobs, min(args.cores, args.max_threads or args.cores), args.serial, args.model)
    busy = found.busy / found.makespan / args.cores
    print(f"{args.cores} cores: {minutes(found.makespan)} wall, cores held {busy:.0%}")
    print(f"critical path {minutes(path_time)}: " + " -> ".join(jobs[i].name for i in path))
    if args.verbose:
        for i, (start, end, threads) in sorted(found.starts.items(), key=lambda item: item[1]):
            print(f"{start:8.1f} {end:8.1f} {threads:3d}  {jobs[i].name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

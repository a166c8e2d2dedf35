"""Beyond the paper: three questions the paper leaves open, answered by learning tests.

    ablation     is it the signed expert TD error (eq. 3) that gives each colour its own
                 expert, or would any signal do? The childhood selector rewarded by td,
                 abs_td (|TD|, knowledge-style), reward (the expert's reinforcer reward, a
                 competence level) or random (uniform picks, no selector learning), with
                 the hand-made reinforcers and with the evolved elites
    unlearnable  what does TD-CB-IM do with a skill that cannot be learned? The hand-made
                 reinforcers with one of them (UNLEARNABLE_EXPERT, blue's) replaced by
                 noise (a fresh U[-1, 1] reward every step, from a stream of its own; see
                 model/life.py) or by an impossible goal (all genes zero: r = tanh(0) = 0
                 at every step, a reward that never comes), under each signal, beside the
                 unchanged hand-made reinforcers under the same signal
    experts      does it scale past three experts? 3, 6 and 12 experts under td, with the
                 hand-made reinforcers repeated (expert e rewards colour e mod 3) or with
                 random reinforcers (genes U[-1, 1], drawn per learning test; the 12 of a
                 test begin with its 6, which begin with its 3)

An arm is one way to live the learning tests; each arm lives all of them
(experiment.runs x learning_test.repeats, each a childhood of life.childhood_steps and
6 x learning_test.steps adult steps) on the seeds of the reinforcers' learning tests
(seeds.learning_seed), the very seeds the default run's `reinforcers` and `handmade`
learners live on, so arms differ only in what they vary. An `evolved` arm learns run r's
elite in its tests of run r: its job reads the default run's evolution logs with the
config they were made with, and the arm's variation (signal, experts, reinforcers) is the
job's argument, written in its log (metadata and the /beyond/arm message), never a config
of its own. With signal td, `handmade_td` and `evolved_td` are the default run's
`handmade` and `reinforcers` learning tests again.

`tdcbim study --arm NAME` runs one arm and writes its MCAP log (checkpointed after every
test, resumable like `tdcbim learn`); the tables are data/studies.py's and the learning
table; the analysis, figures and claims-style summary are analysis/studies/'s.
"""

from __future__ import annotations

import sys
from dataclasses import asdict
from pathlib import Path
from typing import TextIO

import numpy as np

from tdcbim.config import Config
from tdcbim.constants import N_INPUTS, N_TASKS
from tdcbim.data.logs import SECOND, LogError
from tdcbim.data.studies import SCHEMAS
from tdcbim.experiments import learning_tests as learning
from tdcbim.experiments import plan
from tdcbim.experiments.arms import ARMS, Arm, arm_about, arm_metadata
from tdcbim.experiments.elites import elite
from tdcbim.experiments.handmade import handmade_genome
from tdcbim.experiments.resumable import Resumable, fingerprint
from tdcbim.experiments.seeds import study_genes_rng
from tdcbim.experiments.workers import in_order


def arm_config(cfg: Config, arm: Arm) -> Config:
    """The config the arm's lives live with: cfg with its signal and number of experts."""
    return cfg.replace(life__childhood_signal=arm.signal, life__n_experts=arm.experts)


def arm_genome(cfg: Config, arm: Arm, run: int, test: int, elite: np.ndarray | None = None) -> np.ndarray:
    """The reinforcers' genes of one of the arm's learning tests (`elite`: the run's evolved
    elite, for an `evolved` arm). An unlearnable expert's genes are zero (its reward is 0,
    or, for noise, comes from the noise stream instead)."""
    E = arm.experts
    if arm.reinforcers == "evolved":
        if elite is None or elite.shape != (E * N_INPUTS,):
            raise ValueError(f"{arm.name}: needs its run's elite of {E * N_INPUTS} genes")
        return elite
    if arm.reinforcers == "random":
        return study_genes_rng(cfg, run, test).uniform(-1.0, 1.0, (E, N_INPUTS)).ravel()
    rows = handmade_genome(3).reshape(3, N_INPUTS)
    genes = np.array([rows[e % 3] for e in range(E)])
    if arm.unlearnable != "none":
        genes[arm.unlearnable_expert] = 0.0
    return genes.ravel()


def _elites(cfg: Config, arm: Arm, logs) -> dict[int, np.ndarray]:
    """run -> the elite of that run's evolution log (an evolved arm needs one per run)."""
    logs = [Path(p) for p in logs or []]
    if arm.reinforcers != "evolved":
        if logs:
            raise ValueError(f"{arm.name}: takes no evolution log")
        return {}
    read = [elite(p, cfg, "reinforcers") for p in sorted(logs)]  # provenance.read_log: this config's logs
    elites = {int(meta["run"]): genome for genome, _, meta in read}
    runs = list(range(cfg.experiment.runs))
    if sorted(elites) != runs or len(logs) != len(runs):
        raise LogError(f"{arm.name}: needs one reinforcers evolution log per run {runs}, got runs {sorted(elites)}")
    return elites


def arm_messages(cfg: Config, arm: Arm, run: int, test: int, elite=None) -> list[dict]:
    """One learning test of the arm: its six learning curves and its childhood, as messages."""
    index = run * cfg.learning_test.repeats + test
    acfg = arm_config(cfg, arm)
    lives_as = "reinforcers" if arm.reinforcers == "evolved" else "handmade"  # both on the reinforcers' seeds
    genome = arm_genome(cfg, arm, run, test, elite)
    noise = arm.unlearnable_expert if arm.unlearnable == "noise" else None
    result, curves = learning.run_test(acfg, lives_as, genome, run, test, noise_expert=noise)
    ch, seed = result.child, learning.learner_seed(cfg, lives_as, run, test)
    head = {"condition": arm.name, "run": run, "test": test}
    out = [learning.curve_message(cfg, arm.name, run, test, index, c, seed) for c in curves]
    payload = head | {
        "window": cfg.learning_test.window,
        "picks": ch.picks.tolist(),
        "td": ch.td_colour.tolist(),
        "r": ch.r_colour.tolist(),
    }
    return out + [{"topic": "/beyond/childhood", "log_time": index * N_TASKS * SECOND, "payload": payload}]


def run_arm(
    cfg: Config,
    name: str,
    out: str | Path,
    evolution_logs=None,
    progress: TextIO | None = sys.stderr,
    threads: int = 1,
) -> Path:
    """Every learning test of arm `name`; writes its MCAP log `out`. Checkpointed after
    every test and resumable (resumable.py), like jobs.learn; the tests run on `threads`."""
    if name not in ARMS:
        raise ValueError(f"unknown arm {name!r} (allowed: {', '.join(ARMS)})")
    arm, out = ARMS[name], Path(out)
    elites = _elites(cfg, arm, evolution_logs)
    lt = cfg.learning_test
    total = cfg.experiment.runs * lt.repeats
    genomes = {r: g.tolist() for r, g in elites.items()}
    key = fingerprint(cfg, kind="learn", condition=name, arm=asdict(arm), elites=genomes)
    steps = plan.learning_test_steps(cfg, "handmade")
    with Resumable(out, key, f"beyond {name}", total, "test", progress) as job:
        todo = [divmod(i, lt.repeats) for i in job.todo()]  # (run, test)
        for msgs in in_order(lambda t: arm_messages(cfg, arm, *t, elites.get(t[0])), todo, threads):
            last = np.mean([m["payload"]["performance"][-1] for m in msgs if m["topic"] == "/learning/curve"])
            job.record(msgs, f"last-window performance {last:.3f}", steps)
        messages = [{"topic": "/beyond/arm", "log_time": 0, "payload": arm_about(arm)}, *job.messages]
        messages.sort(key=lambda m: m["log_time"])
        sources = " ".join(sorted(Path(p).name for p in evolution_logs or []))
        meta = arm_metadata(arm) | {"evolution_logs": sources}
        return job.finish(cfg, messages, SCHEMAS, kind="learn", condition=name, run="all", **meta)

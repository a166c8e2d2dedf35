"""The commands that run the model: life, bench, evolve, learn, baseline, study, trace, composition,
best-curve, genome.

life     one whole life, its fitness and childhood           (model/life.py)
bench    the kernel's speed against the reference            (experiments/bench.py)
evolve   one GA run to an MCAP log, resumable                (experiments/jobs.py)
learn    one learner's learning tests to an MCAP log         (experiments/jobs.py)
baseline PPO's learning tests to an MCAP log, like learn's    (baselines.py; the `baselines` extra)
study    one arm of the studies beyond the paper             (experiments/studies.py; old name: beyond)
trace    the behaviour traces of Figure 4                    (experiments/jobs.py)
composition  each elite's hierarchy against its experts alone  (experiments/composition.py)
best-curve   each generation's best genome on fresh seeds     (experiments/jobs.py)
genome   an elite's genes from an evolution log, for `life --genome`
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

from tdcbim.numba_cache import load_kernel

load_kernel()  # first: this module imports the model, whose kernel needs a numba cache

from tdcbim.cli.arguments import (  # noqa: E402
    UsageError,
    add_config,
    add_job,
    add_log_out,
    add_threads,
    config_name,
    existing_file,
    experiment_config,
    model_config,
    nonneg_int,
    out_path,
    outputs,
    pos_int,
    progress,
    run_index,
    run_job,
    writing,
)
from tdcbim.constants import TASK_IDS  # noqa: E402
from tdcbim.data.files import write_text  # noqa: E402
from tdcbim.data.logs import read_messages, read_metadata  # noqa: E402
from tdcbim.experiments import bench, jobs  # noqa: E402
from tdcbim.experiments.elites import best_elite  # noqa: E402
from tdcbim.experiments.plan import (  # noqa: E402
    ADULT_ACTOR_LRS,
    ADULT_CONDITIONS,
    ADULT_CRITIC_LRS,
    ADULT_SELECTORS,
    EVOLVED,
    LEARNERS,
)
from tdcbim.experiments.resumable import checkpoint_path  # noqa: E402
from tdcbim.experiments.seeds import genes_of_life  # noqa: E402
from tdcbim.experiments.studies import ARMS, run_arm  # noqa: E402
from tdcbim.model.life import CONDITIONS, genes, live, random_genome  # noqa: E402


def add_parsers(sub) -> None:
    """The commands of this module, in the order `tdcbim --help` lists them."""
    for add in (
        _life_parser,
        _bench_parser,
        _evolve_parser,
        _learn_parser,
        _baseline_parser,
        _study_parser,
        _trace_parser,
        _composition_parser,
        _best_curve_parser,
        _adult_sweep_parser,
        _genome_parser,
    ):
        add(sub)


# ---- life


def _life_parser(sub) -> None:
    p = sub.add_parser(
        "life",
        help="run one whole life and print its fitness",
        description="Run one life (childhood, then six adult sub-tasks) and print its fitness and per-sub-task "
        "normalised performance. For the reinforcers, print also its childhood's C3/C4 values at its start and "
        "end: NMI between colour in view and picked expert, whether the three colours go to three experts, "
        "and time with track in view. With --json the childhood is null for the other conditions.",
    )
    p.add_argument(
        "--condition",
        required=True,
        choices=CONDITIONS,
        help="what the genome holds (flat: the flat-learner baseline, no genome)",
    )
    p.add_argument("--seed", required=True, type=nonneg_int("--seed"), metavar="S", help="the life's seed")
    add_config(p)
    p.add_argument(
        "--genome",
        type=existing_file("--genome"),
        metavar="FILE",
        help=".npy or JSON list of genes (default: random genes U[-1, 1] from the seed)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON line")
    p.set_defaults(func=cmd_life)


def cmd_life(args) -> int:
    cfg = model_config(args.config)
    genome = _load_genome(args.genome)
    if genome is None and args.condition != "flat":
        genome = random_genome(args.condition, cfg, genes_of_life(args.seed))
    n = genes(args.condition, cfg)
    if genome is not None and genome.shape != (n,):
        raise UsageError(f"--genome: a {args.condition} genome has {n} genes, got shape {genome.shape}")
    t = time.perf_counter()
    result = live(args.condition, genome, args.seed, cfg)
    child = None if result.child is None else _childhood_json(result.child.picks, cfg.life.window)
    out = result.to_json() | {"childhood": child, "seconds": round(time.perf_counter() - t, 3)}
    if args.json:
        print(json.dumps(out))
        return 0
    print(f"{args.condition} seed {args.seed}: fitness {result.fitness:.4f}")
    for task, perf in zip(TASK_IDS, result.performance):
        print(f"  sub-task {task}: {perf:.4f}")
    if child is not None:
        _print_childhood(child)
    return 0


def _load_genome(path: Path | None):
    if path is None:
        return None
    try:
        genome = np.load(path) if path.suffix == ".npy" else np.array(json.loads(path.read_text()), dtype=np.float64)
        genome = np.asarray(genome, dtype=np.float64)
    except (ValueError, OSError, TypeError, EOFError, RecursionError) as exc:  # a bad .npy, bad JSON, not numbers
        raise UsageError(f"--genome: cannot read {path}: {exc}") from None
    bad = np.flatnonzero(~np.isfinite(genome.ravel())) if genome.ndim else []
    if len(bad):
        raise UsageError(
            f"--genome: {path}: gene {bad[0]} is {genome.ravel()[bad[0]]}; every gene must be a finite number"
        )
    return genome


def _childhood_json(picks: np.ndarray, window: int) -> dict:
    """`life`'s "childhood": its C3/C4 values at the start and the end (the first and the
    last tenth of its windows), by the claims' own `childhood_values`."""
    from tdcbim.analysis.claims.c3_c4 import childhood_values, edge_windows  # pandas, scipy: for `life` alone

    first, _ = edge_windows(len(picks))
    return {"windows": len(picks), "window_steps": window, "edge_windows": first.stop, **childhood_values(picks)}


def _print_childhood(child: dict) -> None:
    k = child["edge_windows"]
    print(
        f"  childhood: {child['windows']} windows of {child['window_steps']:,} steps; "
        f"start: the first {k}, end: the last {k} (a tenth, at least one, as claims C3, C4 read it)"
    )
    print(f"    NMI(colour in view: R, G, B; expert): start {child['nmi_start']:.4f}, end {child['nmi_end']:.4f}")
    experts = ", ".join(str(e) for e in child["experts_end"])
    print(
        f"    most-picked expert (from 0) for red, green, blue at the end: {experts} "
        f"({'three different' if child['distinct_end'] else 'not three different'})"
    )
    print(f"    time with track in view: start {child['track_start']:.4f}, end {child['track_end']:.4f}")


# ---- bench


def _bench_parser(sub) -> None:
    p = sub.add_parser("bench", help="time the numba kernel against the numpy reference")
    p.add_argument("--json", action="store_true", help="print one JSON line")
    p.add_argument(
        "--steps",
        type=pos_int("--steps", 100_000_000),
        metavar="N",
        help="kernel steps per repeat (default 2,000,000; with --experts 500,000)",
    )
    steps = pos_int("--reference-steps", 10_000_000)
    p.add_argument("--reference-steps", type=steps, default=5_000, metavar="N", help="reference steps (default 5,000)")
    lives = pos_int("--lives", 10_000)
    p.add_argument("--lives", type=lives, default=5, metavar="N", help="whole paper-protocol lives timed (default 5)")
    speedup = "parallel_speedup: the same lives on N threads over one thread (default 2)"
    p.add_argument("--threads", type=pos_int("--threads", 1024), default=2, metavar="N", help=speedup)
    lives = pos_int("--parallel-lives", 1_000)
    speedup = "parallel_speedup: lives timed, of a paper-scale reinforcers generation (default 8)"
    p.add_argument("--parallel-lives", type=lives, default=8, metavar="N", help=speedup)
    what = p.add_mutually_exclusive_group()
    what.add_argument(
        "--profile",
        action="store_true",
        help="instead: where a paper-scale generation of each condition, and a job's start, spend their time",
    )
    what.add_argument(
        "--experts",
        nargs="+",
        type=pos_int("--experts", 32),
        metavar="E",
        help="instead: the kernel's childhood step against these numbers of experts",
    )
    p.add_argument(
        "--out", type=out_path, metavar="FILE", help="write the result to this file (atomically), not to stdout"
    )
    p.set_defaults(func=cmd_bench)


def cmd_bench(args) -> int:
    outputs([("--out", args.out)] if args.out else [], [])  # before the bench runs
    if args.profile:
        out = bench.profile()
    elif args.experts:
        out = bench.experts(tuple(args.experts), steps=args.steps or 500_000)
    else:
        out = bench.run(
            kernel_steps=args.steps or 2_000_000,
            reference_steps=args.reference_steps,
            lives=args.lives,
            threads=args.threads,
            parallel_lives=args.parallel_lives,
        )
    text = json.dumps(out) if args.json else "".join(f"{key}: {value}\n" for key, value in out.items())
    if args.out is None:
        print(text.rstrip("\n"))
        return 0
    with writing("--out"):
        write_text(args.out, text.rstrip("\n") + "\n")
    return 0


# ---- the workflow's jobs: evolve, learn, study, trace


def _evolve_parser(sub) -> None:
    p = sub.add_parser(
        "evolve",
        help="one GA run of one condition, logged to MCAP (resumable)",
        description="Evolve one condition for evolution.generations generations and write the log PATH.mcap. "
        "Progress goes to stderr. Killed and started again with the same arguments, it resumes from its last "
        "checkpoint. With --threads N a generation's lives run N at once; the log is the same for any N, "
        "a resumed run's too.",
    )
    add_job(p, EVOLVED, "what the genome holds")
    p.set_defaults(func=cmd_evolve)


def cmd_evolve(args) -> int:
    cfg = model_config(args.config, "evolve")
    outputs([("--out", args.out), ("--out", checkpoint_path(args.out))], [args.config])
    with writing("--out"):
        jobs.evolve(cfg, args.condition, args.run, args.out, progress=progress(args), threads=args.threads)
    return 0


def _learn_parser(sub) -> None:
    p = sub.add_parser(
        "learn",
        help="learning tests (Figure 3b) of one learner and run, logged to MCAP",
        description="Run learning_test.repeats learning tests of the final elite of an evolution log "
        "(reinforcers, experts) or of the flat learner (flat, flat_tuned), and write the log PATH.mcap. "
        "Resumable like evolve. With --threads N the tests run N at once.",
    )
    add_job(p, LEARNERS, "which learner")
    p.add_argument(
        "--evolution",
        type=existing_file("--evolution"),
        metavar="LOG",
        help="the run's evolution log (reinforcers and experts only)",
    )
    p.set_defaults(func=cmd_learn)


def _run_from_evolution(args, stage: str, job) -> int:
    """A job of one condition and run that reads the run's evolution log (learn, composition, best-curve)."""
    cfg = model_config(args.config, stage)
    outputs([("--out", args.out), ("--out", checkpoint_path(args.out))], [args.config, args.evolution])
    run_job(
        job,
        cfg,
        args.condition,
        args.run,
        args.out,
        args.evolution,
        progress=progress(args),
        config_name=config_name(args.config),
        threads=args.threads,
    )
    return 0


def cmd_learn(args) -> int:
    return _run_from_evolution(args, "learn", jobs.learn)


def _baseline_parser(sub) -> None:
    p = sub.add_parser(
        "baseline",
        help="learning tests of PPO (stable-baselines3), the flat learner's seeds, logged to MCAP",
        description="Train PPO from stable-baselines3 (its defaults, torch on one thread) on each of the six "
        "sub-tasks of tdcbim/HexArena-v1, for learning_test.repeats tests of run R on the flat learner's seeds "
        "and learning_test.steps steps each. Write their learning curves to PATH.mcap, as `learn` does "
        "(learner ppo). Needs the baselines extra (environment-baselines.lock). Checkpointed after every "
        "sub-task: killed and started again with the same arguments and packages, it resumes.",
    )
    add_config(p)
    p.add_argument("--run", required=True, type=run_index("--run"), metavar="R", help="index of the run")
    add_log_out(p)
    p.set_defaults(func=cmd_baseline)


def cmd_baseline(args) -> int:
    try:
        from tdcbim import baselines  # stable-baselines3 and torch: optional, the `baselines` extra
    except ImportError as exc:
        raise UsageError(
            f"baseline: {exc.name} is not installed; install the baselines extra "
            "(pip install --require-hashes -r environment-baselines.lock, or pip install .[baselines])"
        ) from None
    cfg = model_config(args.config, "learn")
    outputs([("--out", args.out), ("--out", checkpoint_path(args.out))], [args.config])
    with writing("--out"):
        baselines.baseline(cfg, args.run, args.out, progress=progress(args))
    return 0


def _study_parser(sub) -> None:
    p = sub.add_parser(
        "study",
        aliases=["beyond"],
        help="one arm of a study beyond the paper (ablation, unlearnable, experts), to MCAP; old name: beyond",
        description="Run every learning test of one arm on the reinforcers' learning-test seeds and write the "
        "log PATH.mcap. An arm (experiments/studies.py) sets the reinforcers, the childhood signal, the number "
        "of experts and an unlearnable expert. An evolved arm reads the reinforcers evolution logs, one per "
        "run, with the config they were made with. Resumable like learn. With --threads N the tests run N "
        "at once.",
        epilog=f"ARM: one of {', '.join(ARMS)}. The old name `tdcbim beyond` still works.",
    )
    add_config(p)
    p.add_argument("--arm", required=True, choices=ARMS, metavar="ARM", help="which arm (the list below)")
    p.add_argument(
        "--evolution",
        nargs="+",
        type=existing_file("--evolution"),
        metavar="LOG",
        help="reinforcers evolution logs (evolved arms)",
    )
    add_log_out(p)
    add_threads(p)
    p.set_defaults(func=cmd_study)


def cmd_study(args) -> int:
    cfg = experiment_config(args.config, "learn")
    checkpoint = ("--out", checkpoint_path(args.out))
    outputs([("--out", args.out), checkpoint], [args.config, *(args.evolution or [])])
    run_job(run_arm, cfg, args.arm, args.out, args.evolution, progress=progress(args), threads=args.threads)
    return 0


def _trace_parser(sub) -> None:
    p = sub.add_parser(
        "trace",
        help="behaviour traces (Figure 4) of the best reinforcers elite, to MCAP",
        description="Trace every step of the start and end of childhood and of the end of each adult "
        "sub-task. The life traced is that of the elite that re-evaluated best among the given reinforcers "
        "evolution logs, or (--learner handmade, no logs) of the hand-made reinforcers. The log opens in "
        "Foxglove.",
    )
    p.add_argument("logs", nargs="*", type=existing_file("LOG"), help="reinforcers evolution logs")
    p.add_argument("--learner", choices=("reinforcers", "handmade"), default="reinforcers", help="whose life to trace")
    add_config(p)
    add_log_out(p)
    p.set_defaults(func=cmd_trace)


def cmd_trace(args) -> int:
    cfg = model_config(args.config, "trace")
    outputs([("--out", args.out)], [args.config, *args.logs])
    run_job(
        jobs.trace,
        cfg,
        args.logs,
        args.out,
        progress=progress(args),
        learner=args.learner,
        config_name=config_name(args.config),
    )
    return 0


def _elite_job_parser(sub, name: str, help: str, description: str, func, conditions=EVOLVED, epilog=None) -> None:
    """A job of one evolved condition and run from the run's evolution log (composition,
    best-curve, adult-sweep)."""
    p = sub.add_parser(name, help=help, description=description, epilog=epilog)
    add_job(p, conditions, "what the genome holds")
    p.add_argument(
        "--evolution", required=True, type=existing_file("--evolution"), metavar="LOG", help="the run's evolution log"
    )
    p.set_defaults(func=func)


def _composition_parser(sub) -> None:
    _elite_job_parser(
        sub,
        "composition",
        "one run's final elite: the hierarchy against each expert alone, logged to MCAP",
        "Live the final elite of an evolution log on its re-evaluation seeds: one childhood per seed, "
        "then the adult phase as evolved and once with each expert alone (forced to act every step, no selector "
        "learning). Write the log PATH.mcap, with the oracle's single-follower table. Resumable like learn. With "
        "--threads N the lives run N at once.",
        cmd_composition,
    )


def cmd_composition(args) -> int:
    return _run_from_evolution(args, "compose", jobs.compose)


def _best_curve_parser(sub) -> None:
    _elite_job_parser(
        sub,
        "best-curve",
        "one run's best genome of each generation, lived again on fresh seeds, logged to MCAP",
        "Live the best genome of each generation of an evolution log again, best_curve.lives times "
        "on fresh seeds of its own, for every best_curve.every-th generation and the last. A generation's "
        "logged best is the best of evolution.population noisy fitnesses, so it sits above what the genome "
        "scores again (the winner's curse); these lives do not. Write the log PATH.mcap. Resumable like learn. "
        "With --threads N the lives run N at once.",
        cmd_best_curve,
    )


def cmd_best_curve(args) -> int:
    return _run_from_evolution(args, "reevaluate", jobs.reevaluate)


def _adult_sweep_parser(sub) -> None:
    grid = [", ".join(f"{v:g}" for v in values) for values in (ADULT_ACTOR_LRS, ADULT_CRITIC_LRS)]
    _elite_job_parser(
        sub,
        "adult-sweep",
        "one run's final elite under each adult selector's rates and mode, logged to MCAP (beyond the paper)",
        "A study beyond the paper. Live the final elite of an evolution log on its re-evaluation seeds, as "
        "`composition` does: one childhood per seed, then the adult phase under each cell of the sweep (the "
        "adult selector's mode, actor rate and critic rate; every other key the config's), and once with each "
        "expert alone. Write the log PATH.mcap. Resumable like learn. With --threads N the lives run N at once.",
        cmd_adult_sweep,
        conditions=ADULT_CONDITIONS,
        epilog=f"The cells: each mode ({', '.join(ADULT_SELECTORS)}) x actor rate ({grid[0]}) x critic rate "
        f"({grid[1]}), the config's own adult rates added where the grid lacks them.",
    )


def cmd_adult_sweep(args) -> int:
    return _run_from_evolution(args, "adult", jobs.adult_sweep)


# ---- genome


def _genome_parser(sub) -> None:
    p = sub.add_parser(
        "genome",
        help="write an elite's genes from an evolution log, as `life --genome` reads them",
        description="Write the genes of the final elite of an evolution log (the one it re-evaluated), or "
        "with --generation G the best genome of generation G, as a JSON list: the file `tdcbim life --genome` "
        "reads. With several logs, --run-best picks the log whose final elite re-evaluated best, as `tdcbim "
        "trace` does. The log, the condition and a `tdcbim life` command that re-runs the elite's first "
        "re-evaluation life go to stderr.",
    )
    p.add_argument("logs", nargs="+", type=existing_file("LOG"), help="evolution logs")
    p.add_argument("--run-best", action="store_true", help="of several logs, the one whose elite re-evaluated best")
    p.add_argument(
        "--generation", type=nonneg_int("--generation"), metavar="G", help="the best genome of this generation"
    )
    p.add_argument("--out", type=out_path, metavar="FILE", help="the JSON file to write (default: stdout)")
    p.set_defaults(func=cmd_genome)


def cmd_genome(args) -> int:
    if len(args.logs) > 1 and not args.run_best:
        raise UsageError(f"{len(args.logs)} logs given: add --run-best to pick the run whose elite re-evaluated best")
    outputs([("--out", args.out)] if args.out else [], args.logs)
    log, genome, fitness, _ = best_elite(args.logs)
    meta = read_metadata(log).get("run", {})
    condition = meta.get("condition", "?")
    if args.generation is None:
        (reeval,) = [m.payload for m in read_messages(log, ["/evolution/reevaluation"])]
        what = f"final elite, re-evaluated fitness {fitness:.4f} over {len(reeval['fitness'])} lives"
        hint = (
            f"; its first re-evaluation life: tdcbim life --condition {condition} --seed {reeval['seeds'][0]} "
            f"--genome {args.out or 'GENES.json'} --config <the run's evolve config>"
        )
    else:
        best = [
            m.payload for m in read_messages(log, ["/evolution/best"]) if m.payload["generation"] == args.generation
        ]
        if not best:  # a generation the run does not have: a wrong argument
            raise UsageError(f"{log}: holds no best genome of generation {args.generation}")
        genome, what, hint = (
            best[0]["genome"],
            f"best of generation {args.generation}, fitness {best[0]['fitness']:.4f}",
            "",
        )
    text = json.dumps([float(g) for g in genome]) + "\n"
    if args.out is None:
        print(text, end="")
    else:
        write_text(args.out, text)
    print(f"{log}: {condition} run {meta.get('run', '?')}, {what}{hint}", file=sys.stderr)
    return 0

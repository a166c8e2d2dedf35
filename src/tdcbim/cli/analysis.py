"""The commands that read saved tables into claims and figures.

figure          a figure from its table: 3a, 3b, 4 and more   (analysis/figures.py, ...)
summarize       the claims table C1-C5                      (analysis/claims/)
study-summary   the studies beyond the paper, as claims     (analysis/studies/; old name: beyond-summary)
study-figure    the figure of one such study                (analysis/studies/figures.py; old: beyond-figure)
sweep-summary   the claims' metrics across a sweep's points (analysis/sweep.py)
"""

from __future__ import annotations

import sys

import pandas as pd

from tdcbim.analysis import adult_sweep, claims, claims_figure, figures, specialisation, studies, sweep
from tdcbim.analysis.studies.figures import FIGURES
from tdcbim.cli.arguments import (
    UsageError,
    add_config,
    config_name,
    existing_file,
    load_config,
    name_csv,
    out_path,
    outputs,
)
from tdcbim.data.catalog import TABLES
from tdcbim.data.provenance import read_table, record_config, same_logs
from tdcbim.data.tables import to_csv
from tdcbim.model.arena import Floor


def add_parsers(sub) -> None:
    """The commands of this module, in the order `tdcbim --help` lists them."""
    for add in (
        _figure_parser,
        _summarize_parser,
        _study_summary_parser,
        _study_figure_parser,
        _adult_summary_parser,
        _sweep_parser,
    ):
        add(sub)


# ---- figure


# the table each figure is drawn from
FIGURE_TABLES = {
    "fig3a": "evolution",
    "fig3b": "learning",
    "fig3b_tasks": "learning",
    "fig4": "traces",
    "specialisation": "childhood",
    "claims": "summary",
    "composition": "composition",
}


def _figure_parser(sub) -> None:
    p = sub.add_parser(
        "figure",
        help="draw a figure from the saved tables",
        description="Draw a figure from a table made by tdcbim aggregate (claims: from summary.csv, made by "
        "tdcbim summarize). A table without its provenance record, changed since it was built, or (with "
        "--config) built from logs of another config is refused by name. Without --config the figure is drawn "
        "with the config of the table's logs, from its provenance record (for Figure 4 the arena and "
        "trace.mark_every); the title then names no scale. fig3b_tasks: Figure 3b per sub-task; "
        "specialisation: the childhood's share of picks per expert and colour over time; claims: each "
        "claim's value and CI against the paper's.",
    )
    p.add_argument("name", choices=tuple(FIGURE_TABLES), help="which figure")
    p.add_argument("--evolution", type=existing_file("--evolution"), metavar="CSV", help="evolution.csv (fig3a)")
    p.add_argument(
        "--learning", type=existing_file("--learning"), metavar="CSV", help="learning.csv (fig3b, fig3b_tasks)"
    )
    p.add_argument("--traces", type=existing_file("--traces"), metavar="CSV", help="traces.csv (fig4)")
    p.add_argument(
        "--childhood", type=existing_file("--childhood"), metavar="CSV", help="childhood.csv (specialisation)"
    )
    p.add_argument("--summary", type=existing_file("--summary"), metavar="CSV", help="summary.csv (claims)")
    p.add_argument(
        "--composition", type=existing_file("--composition"), metavar="CSV", help="composition.csv (composition)"
    )
    p.add_argument(
        "--condition", choices=("reinforcers", "handmade"), default="reinforcers", help="fig4: whose trace to draw"
    )
    p.add_argument("--out", required=True, type=out_path, metavar="STEM", help="output stem: STEM.png and STEM.pdf")
    add_config(
        p, help="the table's logs must be of this config; it gives the scale and Fig 4's arena (default: theirs)"
    )
    p.set_defaults(func=cmd_figure)


def cmd_figure(args) -> int:
    cfg = load_config(args.config) if args.config else None
    need = FIGURE_TABLES[args.name]
    table = getattr(args, need)
    if table is None:
        raise UsageError(f"{args.name} needs --{need}")
    stem = str(args.out)
    if not stem or stem.endswith("/"):
        raise UsageError(f"--out: expected a file stem (STEM.png and STEM.pdf are written), got {stem!r}")
    outputs([("--out", args.out.with_suffix(".png")), ("--out", args.out.with_suffix(".pdf"))], [table, args.config])
    if need == "summary":
        scale = claims.scale_text(cfg, short=True) if cfg else ""
        claims_figure.figure(_read_summary(table), args.out, scale=scale)
        return 0
    df, record = read_table(table, need, cfg, config_name(args.config))
    if cfg is None:  # the config of the table's logs: nothing to check the table against
        cfg = record_config(table, record)
    scale = _scale(args.name, cfg) if args.config else ""
    if args.name == "fig3a":
        figures.fig3a(df, args.out, scale=scale)
    elif args.name == "composition":
        figures.composition(df, args.out, scale=scale, seed=cfg.experiment.seed)
    elif args.name == "fig3b":
        figures.fig3b(df, args.out, scale=scale)
    elif args.name == "fig3b_tasks":
        figures.fig3b_tasks(df, args.out, scale=scale)
    elif args.name == "specialisation":
        specialisation.figure(df, args.out, cfg.learning_test.window, cfg.life.childhood_steps, scale=scale)
    else:
        df = df[df.condition == args.condition]
        if df.empty:
            raise UsageError(f"--traces: {table} holds no trace of {args.condition}")
        floor = Floor(cfg.arena)
        figures.fig4(df, floor, floor.subtasks(), args.out, cfg.arena, mark_every=cfg.trace.mark_every)
    return 0


def _scale(name: str, cfg) -> str:
    """The scale a figure's title names: the evolution's, or the learning tests'."""
    lt = cfg.learning_test
    tests = f"{lt.repeats} tests x {cfg.experiment.runs} runs"
    if name in ("fig3b", "fig3b_tasks"):
        return f"{tests}, {lt.steps:,} steps"
    if name == "specialisation":
        return f"{tests}, childhood {cfg.life.childhood_steps:,} steps"
    return claims.scale_text(cfg, short=True)


def _read_summary(path):
    """summary.csv (tdcbim summarize --csv), refused in one line if its columns are not a
    claims table's."""
    try:
        table = pd.read_csv(path, keep_default_na=True)
    except (ValueError, OSError) as exc:
        raise UsageError(f"--summary: {path}: not a claims table ({exc})") from None
    if list(table.columns) != claims.SUMMARY_COLUMNS:
        raise UsageError(f"--summary: {path}: not a claims table (columns {', '.join(map(str, table.columns))})")
    return table


# ---- summarize


def _summarize_parser(sub) -> None:
    p = sub.add_parser(
        "summarize",
        help="write the claims table from the saved tables",
        description="Write the claims table from whichever tables are given: C1 needs evolution and elites, "
        "C2 learning, C3-C4 childhood and traces, C5 learning and traces. Composition and followers, where "
        "given, add the composition read-outs to C1's and C5's details, and best_curve the best curve "
        "re-evaluated on fresh seeds to C1's row and details (no verdict reads them). Each table "
        "must carry its provenance record (tdcbim aggregate), be unchanged since it was built and come from "
        "logs of this config. Evolution and elites come from the same logs, as learning and childhood do, and "
        "composition and followers. The files are written all or none.",
    )
    add_config(p)
    for name in TABLES:
        p.add_argument(f"--{name}", type=existing_file(f"--{name}"), metavar="CSV", help=f"{name}.csv")
    p.add_argument("--md", required=True, type=out_path, metavar="FILE", help="the Markdown summary to write")
    p.add_argument("--csv", required=True, type=out_path, metavar="FILE", help="its CSV twin")
    p.add_argument(
        "--metrics",
        type=out_path,
        metavar="CSV",
        help="also write the claims' numbers, one row per metric (claim, metric, value, lo, hi, n, verdict, bound)",
    )
    p.set_defaults(func=cmd_summarize)


def cmd_summarize(args) -> int:
    cfg = load_config(args.config)
    if (args.evolution is None) != (args.elites is None):
        raise UsageError("--evolution and --elites go together")
    given = {name: path for name in TABLES if (path := getattr(args, name)) is not None}
    if not given:  # a claims table of no claim
        raise UsageError(f"no table given; give at least one of {', '.join(f'--{name}' for name in TABLES)}")
    outs = [("--md", args.md), ("--csv", args.csv)] + ([("--metrics", args.metrics)] if args.metrics else [])
    outputs(outs, [*given.values(), args.config])
    read = {name: read_table(path, name, cfg, config_name(args.config)) for name, path in given.items()}
    for pair in (("evolution", "elites"), ("learning", "childhood"), ("composition", "followers")):
        if all(name in read for name in pair):
            same_logs([(f"--{name}", given[name], read[name][1]) for name in pair])
    tables = {name: df for name, (df, _) in read.items()}
    rows = claims.write(tables, cfg, args.md, args.csv, metrics_path=args.metrics)
    for r in rows:
        print(f"{r['id']}: reproduced {r['reproduced']}", file=sys.stderr)
    return 0


# ---- the studies beyond the paper: study-summary, study-figure (old names: beyond-summary, beyond-figure)


def _study_tables(p) -> None:
    """--config and the three tables the study-summary and study-figure commands read."""
    add_config(p)
    for name in ("arms", "learning", "childhood"):
        p.add_argument(
            f"--{name}", required=True, type=existing_file(f"--{name}"), metavar="CSV", help=f"the {name} table"
        )


def _study_inputs(args) -> list:
    return [args.arms, args.learning, args.childhood, args.config]


def _read_study(args) -> dict:
    """The three tables, each read by its provenance record (of its name; with --config, of
    that config), all from the same logs."""
    given = {"beyond_arms": ("--arms", args.arms), "learning": ("--learning", args.learning)}
    given["beyond_childhood"] = ("--childhood", args.childhood)
    cfg = load_config(args.config) if args.config else None
    read = {name: read_table(path, name, cfg, config_name(args.config)) for name, (_, path) in given.items()}
    same_logs([(option, path, read[name][1]) for name, (option, path) in given.items()])
    return {name: df for name, (df, _) in read.items()}


def _study_summary_parser(sub) -> None:
    p = sub.add_parser(
        "study-summary",
        aliases=["beyond-summary"],
        help="the claims-style table of the studies beyond the paper, from their tables; old name: beyond-summary",
        description="Read the beyond tables (beyond_arms, learning, beyond_childhood of the arms' logs) and "
        "write the claims-style summary of the studies given (Markdown and CSV) and their numbers, one row per "
        "arm, metric and reference (analysis/studies/).",
        epilog="The old name `tdcbim beyond-summary` still works.",
    )
    _study_tables(p)
    p.add_argument("--study", action="append", required=True, choices=studies.STUDIES, help="a study (repeatable)")
    p.add_argument("--md", required=True, type=out_path, metavar="FILE", help="the Markdown summary to write")
    p.add_argument("--csv", required=True, type=out_path, metavar="FILE", help="its CSV twin")
    p.add_argument(
        "--metrics",
        required=True,
        type=out_path,
        metavar="CSV",
        help="the numbers, one row per arm, metric and reference",
    )
    p.set_defaults(func=cmd_study_summary)


def cmd_study_summary(args) -> int:
    cfg = load_config(args.config)
    outputs([("--md", args.md), ("--csv", args.csv), ("--metrics", args.metrics)], _study_inputs(args))
    tables, seed = _read_study(args), cfg.experiment.seed
    rows = studies.write(tables, args.study, seed, studies.scale_text(cfg), args.md, args.csv, args.metrics)
    for r in rows:
        print(f"{r['id']}: {r['answer']}", file=sys.stderr)
    return 0


def _study_figure_parser(sub) -> None:
    p = sub.add_parser(
        "study-figure",
        aliases=["beyond-figure"],
        help="the figure of one study beyond the paper, from its tables; old name: beyond-figure",
        epilog="The old name `tdcbim beyond-figure` still works.",
    )
    p.add_argument("study", choices=studies.STUDIES, help="which study")
    _study_tables(p)
    p.add_argument("--out", required=True, type=out_path, metavar="STEM", help="output stem: STEM.png and STEM.pdf")
    p.set_defaults(func=cmd_study_figure)


def cmd_study_figure(args) -> int:
    cfg = load_config(args.config)
    stem = args.out
    outputs([("--out", stem.with_suffix(".png")), ("--out", stem.with_suffix(".pdf"))], _study_inputs(args))
    FIGURES[args.study](studies.compute(_read_study(args), args.study, cfg.experiment.seed), args.out)
    return 0


# ---- sweep-summary


def _adult_summary_parser(sub) -> None:
    p = sub.add_parser(
        "adult-summary",
        help="the adult sweep's composition gain per cell, from its table (beyond the paper)",
        description="Read the adult_sweep table (tdcbim aggregate of adult-sweep logs) and write, per condition "
        "and cell (the adult selector's mode, actor rate and critic rate), the composition gain: the hierarchy's "
        "mean fitness over the best expert alone's, per run, then its mean over runs with a 95%% bootstrap CI "
        "drawn from experiment.seed. Markdown, CSV and a figure, all or none.",
    )
    p.add_argument("--adult_sweep", required=True, type=existing_file("--adult_sweep"), metavar="CSV")
    p.add_argument("--md", required=True, type=out_path, metavar="FILE", help="the Markdown read-out to write")
    p.add_argument("--csv", required=True, type=out_path, metavar="FILE", help="its CSV twin")
    p.add_argument("--figure", required=True, type=out_path, metavar="STEM", help="output stem: STEM.png and STEM.pdf")
    add_config(p, help="the table's logs must be of this config (its adult stage); it gives the seed and the scale")
    p.set_defaults(func=cmd_adult_summary)


def cmd_adult_summary(args) -> int:
    figure = [("--figure", args.figure.with_suffix(".png")), ("--figure", args.figure.with_suffix(".pdf"))]
    outputs([("--md", args.md), ("--csv", args.csv), *figure], [args.adult_sweep, args.config])
    cfg = load_config(args.config)
    df, _ = read_table(args.adult_sweep, "adult_sweep", cfg, config_name(args.config))
    L = cfg.learning
    own = {"selector": L.adult_selector, "actor_lr": L.selector_actor_lr_adult, "critic_lr": L.selector_critic_lr_adult}
    summary = adult_sweep.estimates(df, cfg.experiment.seed)
    scale = claims.scale_text(cfg, short=True)
    also = {args.md: adult_sweep.markdown(summary, own, scale).encode(), args.csv: to_csv(summary).encode()}
    adult_sweep.figure(summary, args.figure, own, scale, also=also)
    print(f"{len(summary)} cells -> {args.md}, {args.csv}; figure {args.figure}.png, .pdf", file=sys.stderr)
    return 0


def _sweep_parser(sub) -> None:
    p = sub.add_parser(
        "sweep-summary",
        help="compare the claims' metrics across the points of a sweep",
        description="Read each point's metrics file (summarize --metrics) and write one table and one figure. "
        "The table holds the point, then the metrics' columns: one row per point and metric, the points in the "
        "order given. The figure, STEM.png and STEM.pdf, has one dot-and-CI panel per key metric: the points "
        "side by side, the baseline highlighted, each point's verdict of that claim beside its dot.",
    )
    p.add_argument(
        "--point",
        action="append",
        required=True,
        type=name_csv("--point"),
        metavar="NAME=CSV",
        help="a point of the sweep and its metrics file (repeatable; the order is kept)",
    )
    p.add_argument("--table", required=True, type=out_path, metavar="OUT.csv", help="the combined table to write")
    p.add_argument("--figure", required=True, type=out_path, metavar="STEM", help="output stem: STEM.png and STEM.pdf")
    p.add_argument("--baseline", metavar="NAME", help="the point to highlight (default: the first)")
    p.set_defaults(func=cmd_sweep_summary)


def cmd_sweep_summary(args) -> int:
    points = args.point
    figure = [("--figure", args.figure.with_suffix(".png")), ("--figure", args.figure.with_suffix(".pdf"))]
    outputs([("--table", args.table), *figure], [p for _, p in points])
    if args.baseline is not None and args.baseline not in [name for name, _ in points]:
        raise UsageError(f"--baseline: {args.baseline!r} is not one of the points ({', '.join(n for n, _ in points)})")
    try:
        table = sweep.read_points(points)
    except sweep.PointError as exc:
        raise UsageError(f"--point {exc}") from None
    table_bytes = {args.table: to_csv(table).encode()}  # written with the figure: all or none
    sweep.figure(table, args.figure, baseline=args.baseline or points[0][0], also=table_bytes)
    print(f"{len(points)} points -> {len(table)} rows -> {args.table}; figure {args.figure}.png, .pdf", file=sys.stderr)
    return 0

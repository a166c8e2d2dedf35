"""Every table built from logs: its name, the kind of log it comes from, its columns,
its key, the columns that need not be numbers, and its builder. The one place that
names them.

    table             log     one row per (key)                               builder
    evolution         evolve  condition, run, generation, individual          rows.evolution
    elites            evolve  condition, run, rep                             rows.elites
    learning          learn   condition, run, test, task, window              rows.learning
    childhood         learn   condition, run, test, window, colour, expert    rows.childhood
    traces            trace   condition, segment, t                           rows.traces
    composition       compose condition, run, rep, actor                      composition.composition
    followers         compose task, colour, hand                              composition.followers
    best_curve        reevaluate condition, run, generation, rep              best_curve.best_curve
    beyond_arms       learn   arm, expert                                     studies.arms
    beyond_childhood  learn   condition, run, test, window, colour, expert    studies.childhood
    adult_sweep       adult   condition, run, rep, cell, actor                adult_sweep.adult_sweep

A table with performance on the oracle's scale also gets it against the upper bound of
any policy (`upper`, rows.with_upper and rows.learning_upper): its last columns.
`TABLES` are the paper's, in the order the workflow lists them; `STUDY_TABLES` those of
the studies beyond the paper (data/studies.py). What each column holds: docs/tables.md.
No pandas here, so that the command line names the tables without importing it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from tdcbim.data import adult_sweep, best_curve, composition, rows, studies


@dataclass(frozen=True)
class Table:
    name: str
    kind: str  # the kind of log it is built from: evolve, learn, trace, compose, reevaluate or adult
    columns: list[str]  # the columns it begins with (a saved table must have them)
    key: list[str]  # no two rows share these; the table is sorted by them
    builder: Callable  # the logs read -> (columns, rows): see rows.py
    nullable: tuple[str, ...] = ()  # columns that need not be finite numbers, beside condition and segment
    study: str = "paper"  # or "studies": a table of the studies beyond the paper
    upper: Callable | None = None  # (table, bounds.to_upper's factors) -> the table with its _upper columns


UPPER = rows.with_upper  # evolution and elites: fitness_upper, perf_upper_<k>
CATALOG: dict[str, Table] = {
    t.name: t
    for t in (
        Table("evolution", "evolve", rows.EVOLUTION_COLUMNS, rows.EVOLUTION_COLUMNS[:4], rows.evolution, upper=UPPER),
        Table("elites", "evolve", rows.ELITE_COLUMNS, rows.ELITE_COLUMNS[:3], rows.elites, upper=UPPER),
        Table(
            "learning",
            "learn",
            rows.LEARNING_COLUMNS,
            rows.LEARNING_COLUMNS[:5],
            rows.learning,
            upper=rows.learning_upper,
        ),
        Table("childhood", "learn", rows.CHILDHOOD_COLUMNS, rows.CHILDHOOD_COLUMNS[:6], rows.childhood),
        Table(
            "traces",
            "trace",
            rows.TRACE_COLUMNS,
            ["condition", "segment", "t"],
            rows.traces,
            nullable=tuple(rows.TRACE_NUMBERS),  # empty where undefined
        ),
        Table(
            "composition",
            "compose",
            composition.COMPOSITION_COLUMNS,
            composition.COMPOSITION_COLUMNS[:4],
            composition.composition,
            nullable=("actor",),  # a word
        ),
        Table(
            "followers",
            "compose",
            composition.FOLLOWER_COLUMNS,
            composition.FOLLOWER_COLUMNS[:3],
            composition.followers,
            nullable=("colour", "hand", "sequence"),  # words
        ),
        Table(
            "best_curve",
            "reevaluate",
            best_curve.BEST_CURVE_COLUMNS,
            best_curve.BEST_CURVE_COLUMNS[:4],
            best_curve.best_curve,
        ),
        Table(
            "beyond_arms",
            "learn",
            studies.ARM_COLUMNS,
            ["arm", "expert"],
            studies.arms,
            nullable=("arm", "reinforcers", "signal", "unlearnable"),  # words, not numbers
            study="studies",
        ),
        Table(
            "beyond_childhood",
            "learn",
            studies.CHILDHOOD_COLUMNS,
            studies.CHILDHOOD_COLUMNS[:6],
            studies.childhood,
            study="studies",
        ),
        Table(
            "adult_sweep",
            "adult",
            adult_sweep.ADULT_SWEEP_COLUMNS,
            adult_sweep.ADULT_SWEEP_COLUMNS[:5],
            adult_sweep.adult_sweep,
            nullable=("actor", "selector", "actor_lr", "critic_lr"),  # words; an expert alone has no rates
            study="studies",
        ),
    )
}
TABLES = tuple(name for name, t in CATALOG.items() if t.study == "paper")
STUDY_TABLES = tuple(name for name, t in CATALOG.items() if t.study == "studies")

"""The logs and table of the adult sweep (`tdcbim adult-sweep`, experiments/jobs.py's
adult_sweep), a study beyond the paper: one run's final elite, after one childhood per
re-evaluation seed, lives its adult phase under each cell of experiments/plan.py's
adult_cells (the adult selector's actor rate, critic rate and mode) and once with each
expert alone. An adult-sweep log holds one channel of its own:
    /composition/adult_sweep
        tdcbim.AdultSweepLife: one re-evaluation seed of the elite: the cells, and per cell
        the hierarchy's fitness and per-sub-task performance; the same for each expert
        alone (forced to act every step, as in the composition log)

Table (in the catalog, catalog.py; its rows are built here):
    adult_sweep  one row per (condition, run, rep, cell, actor): actor `hierarchy` for the
                 cells (cell 0, 1, ...: selector, actor_lr, critic_lr) and `expert_<j>` (j
                 from 1) for each expert alone (cell -1, no selector, no rates); seed,
                 fitness, perf_1..perf_6
The builder takes the logs read, [(path, run metadata, messages)], and returns (columns,
rows) as rows.py's do; each row ends with the path of its log.
"""

from __future__ import annotations

from tdcbim.data.logs import NUMBER, NUMBERS, message_schema
from tdcbim.data.rows import PERF, payloads

TOPIC = "/composition/adult_sweep"
_perf6 = {**NUMBERS, "minItems": 6, "maxItems": 6}
_cell = message_schema(
    "tdcbim.AdultCell",
    "One cell of the sweep: the adult selector's mode and rates",
    selector={"type": "string"},
    actor_lr=NUMBER,
    critic_lr=NUMBER,
)

# topic -> schema, as logs.write_log takes further channels
SCHEMAS = {
    TOPIC: message_schema(
        "tdcbim.AdultSweepLife",
        "One life of a final elite: its adult phase under each cell of the sweep, and each expert alone",
        condition={"type": "string"},
        run={"type": "integer"},
        rep={"type": "integer"},
        seed={"type": "integer"},
        cells={"type": "array", "items": _cell},
        fitness={**NUMBERS, "description": "per cell: the hierarchy's fitness"},
        performance={"type": "array", "items": _perf6, "description": "per cell: its performance per sub-task"},
        alone_fitness={**NUMBERS, "description": "per expert: the fitness with that expert acting every step"},
        alone_performance={"type": "array", "items": _perf6},
    ),
}

ADULT_SWEEP_COLUMNS = [
    "condition",
    "run",
    "rep",
    "cell",
    "actor",
    "selector",
    "actor_lr",
    "critic_lr",
    "seed",
    "fitness",
    *PERF,
]
ALONE = -1  # the cell of an expert alone


def adult_sweep(logs):
    rows = []
    for path, p in payloads(logs, TOPIC, "adult-sweep"):
        head = [p["condition"], p["run"], p["rep"]]
        for i, (cell, f, perf) in enumerate(zip(p["cells"], p["fitness"], p["performance"], strict=True)):
            what = ["hierarchy", cell["selector"], cell["actor_lr"], cell["critic_lr"]]
            rows.append([*head, i, *what, p["seed"], f, *perf, path])
        for j, (f, perf) in enumerate(zip(p["alone_fitness"], p["alone_performance"], strict=True)):
            nan = float("nan")
            rows.append([*head, ALONE, f"expert_{j + 1}", "", nan, nan, p["seed"], f, *perf, path])
    return ADULT_SWEEP_COLUMNS, rows

"""The logs and table of the best curve without the winner's curse (`tdcbim best-curve`,
experiments/jobs.py's reevaluate).

A GA generation's best genome is logged with the best of `population` noisy fitnesses,
which sits above what the genome scores again. A best-curve log holds one channel of its
own (beside the evolution log's /evolution/best, which it re-evaluates):
    /evolution/best_reevaluation
        tdcbim.BestReevaluation: one re-evaluated generation of one run: the generation,
        its best individual (/evolution/best of the run's evolution log), and
        best_curve.lives lives of that genome on fresh seeds: their seeds, fitnesses and
        per-sub-task performances

Table (in the catalog, catalog.py; its rows are built here):
    best_curve  one row per (condition, run, generation, rep): individual, seed, fitness,
                perf_1..perf_6
The builder takes the logs read, [(path, run metadata, messages)], and returns (columns,
rows) as rows.py's do; each row ends with the path of its log.
"""

from __future__ import annotations

from tdcbim.data.logs import INTEGERS, NUMBERS, message_schema
from tdcbim.data.rows import PERF, payloads

TOPIC = "/evolution/best_reevaluation"
_perf6 = {**NUMBERS, "minItems": 6, "maxItems": 6}

# topic -> schema, as logs.write_log takes further channels
SCHEMAS = {
    TOPIC: message_schema(
        "tdcbim.BestReevaluation",
        "One generation's best genome lived again on fresh seeds: each life's fitness and per-sub-task performance",
        condition={"type": "string"},
        run={"type": "integer"},
        generation={"type": "integer"},
        individual={"type": "integer", "description": "the generation's best individual, as /evolution/best names it"},
        seeds={**INTEGERS, "description": "per life: its seed"},
        fitness={**NUMBERS, "description": "per life: its fitness"},
        performance={"type": "array", "items": _perf6, "description": "per life: its performance per sub-task"},
    ),
}

BEST_CURVE_COLUMNS = ["condition", "run", "generation", "rep", "individual", "seed", "fitness", *PERF]


def best_curve(logs):
    rows = []
    for path, p in payloads(logs, TOPIC, "best-curve"):
        for rep, (seed, f, perf) in enumerate(zip(p["seeds"], p["fitness"], p["performance"], strict=True)):
            rows.append([p["condition"], p["run"], p["generation"], rep, p["individual"], seed, f, *perf, path])
    return BEST_CURVE_COLUMNS, rows

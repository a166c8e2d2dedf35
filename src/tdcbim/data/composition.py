"""The logs and table of the composition read-outs (`tdcbim composition`, experiments/composition.py).

A composition log holds two channels of its own:
    /composition/life       tdcbim.CompositionLife: one re-evaluation seed of a run's final
                            elite: the hierarchy's fitness and per-sub-task performance (as
                            `live` runs it), the same for each expert alone (forced to act
                            every step, after the same childhood), and per sub-task the best
                            colour map's performance and the map (experts on red, green,
                            blue, black; experiments/composition.py)
    /composition/followers  tdcbim.Followers: the oracle's single-follower table of the layout:
                            per sub-task its colours, the oracle's trial length, and each single
                            follower's (colour x hand; -1 where it times out)

Tables (in the catalog, catalog.py; their rows are built here):
    composition  one row per (condition, run, rep, actor): seed, fitness, perf_1..perf_6;
                 actor `hierarchy`, `expert_<j>` (j from 1) or `colour_map` (per sub-task
                 the best colour map; fitness: their mean)
    followers    one row per (task, colour, hand): sequence, oracle_steps, steps (-1: timed
                 out), the same in every composition log of a config
Each builder takes the logs read, [(path, run metadata, messages)], and returns (columns,
rows) as rows.py's do; each row ends with the path of its log.
"""

from __future__ import annotations

from tdcbim.constants import TASK_IDS
from tdcbim.data.logs import INTEGERS, NUMBER, NUMBERS, LogError, message_schema
from tdcbim.data.rows import PERF, payloads

_perf6 = {**NUMBERS, "minItems": 6, "maxItems": 6}

# topic -> schema, as logs.write_log takes further channels
SCHEMAS = {
    "/composition/life": message_schema(
        "tdcbim.CompositionLife",
        "One life of a final elite: the hierarchy, and each expert alone after the same childhood",
        condition={"type": "string"},
        run={"type": "integer"},
        rep={"type": "integer"},
        seed={"type": "integer"},
        fitness=NUMBER,
        performance=_perf6,
        alone_fitness={**NUMBERS, "description": "per expert: the fitness with that expert acting every step"},
        alone_performance={"type": "array", "items": _perf6},
        map_performance={**_perf6, "description": "per sub-task: the performance of its best colour map"},
        maps={
            "type": "array",
            "items": {**INTEGERS, "minItems": 4, "maxItems": 4},
            "description": "per sub-task: its best colour map, the experts (from 0) on red, green, blue and black",
        },
    ),
    "/composition/followers": message_schema(
        "tdcbim.Followers",
        "The oracle's single-follower table: trial lengths per sub-task, colour and hand (-1: timed out)",
        sequences={"type": "array", "items": {"type": "string"}},
        oracle_steps=INTEGERS,
        steps={"type": "array", "items": {"type": "array", "items": INTEGERS}},
    ),
}

COMPOSITION_COLUMNS = ["condition", "run", "rep", "actor", "seed", "fitness", *PERF]
FOLLOWER_COLUMNS = ["task", "colour", "hand", "sequence", "oracle_steps", "steps"]
COLOURS = ("red", "green", "blue")  # a follower's colour, as the followers table names it
HANDS = ("left", "right")
HIERARCHY = "hierarchy"
COLOUR_MAP = "colour_map"


def actor(expert: int) -> str:
    """The composition table's name of expert `expert` (from 0) alone."""
    return f"expert_{expert + 1}"


def composition(logs):
    rows = []
    for path, p in payloads(logs, "/composition/life", "composition"):
        head = [p["condition"], p["run"], p["rep"]]
        rows.append([*head, HIERARCHY, p["seed"], p["fitness"], *p["performance"], path])
        for j, (f, perf) in enumerate(zip(p["alone_fitness"], p["alone_performance"], strict=True)):
            rows.append([*head, actor(j), p["seed"], f, *perf, path])
        maps = p["map_performance"]
        rows.append([*head, COLOUR_MAP, p["seed"], sum(maps) / len(maps), *maps, path])
    return COMPOSITION_COLUMNS, rows


def followers(logs):
    """The followers table of the first log; every other log must hold the same one."""
    found = list(payloads(logs, "/composition/followers", "composition"))
    first_path, first = found[0]
    for path, p in found[1:]:
        if p != first:
            raise LogError(f"{path}: holds another single-follower table than {first_path}")
    rows = [
        [task, COLOURS[c], HANDS[h], first["sequences"][k], first["oracle_steps"][k], n, first_path]
        for k, task in enumerate(TASK_IDS)
        for c, by_hand in enumerate(first["steps"][k])
        for h, n in enumerate(by_hand)
    ]
    return FOLLOWER_COLUMNS, rows

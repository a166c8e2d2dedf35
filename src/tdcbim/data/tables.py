"""pandas tables built from MCAP logs only (jobs -> logs -> tables -> figures).

    evolution   one row per (condition, run, generation, individual): fitness,
                perf_1..perf_6 (normalised performance per sub-task), parent, seed
                (the first life's seed; `tdcbim life --seed` re-runs it), best (bool)
    elites      one row per re-evaluation life of a run's final elite: condition, run,
                rep, seed, fitness, perf_1..perf_6
    learning    one row per window of a learning curve: condition, run, test, task,
                window, step_end, rewards, trials, performance
    childhood   one row per (learning test, window, colour in view, expert) of the
                reinforcers' childhoods: condition, run, test, window, colour, expert, picks
    traces      one row per traced step: segment, run, t, x, y, heading, expert, floor,
                view, td_expert, td_selector, reward, prob_1.., reinforcer_1..

A log that cannot be read, or that lacks what a complete evolution log holds, is
refused with its file name and the reason (LogError): no table is made from part of
the data. CSVs are written atomically with exact float values (repr), so re-aggregating
the same logs gives byte-identical tables.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from tdcbim.constants import TASK_IDS
from tdcbim.data import BEYOND_TABLES
from tdcbim.data.files import write_text
from tdcbim.data.logs import LogError, read_messages

PERF = [f"perf_{k}" for k in TASK_IDS]
EVOLUTION_COLUMNS = ["condition", "run", "generation", "individual", "fitness", *PERF, "parent", "seed", "best"]
ELITE_COLUMNS = ["condition", "run", "rep", "seed", "fitness", *PERF]


def _evolution_rows(path: Path):
    gens, reeval = [], None
    for m in read_messages(path):
        if m.topic == "/evolution/generation":
            gens.append(m.payload)
        elif m.topic == "/evolution/reevaluation":
            reeval = m.payload
    if not gens:
        raise LogError(f"{path}: holds no /evolution/generation messages (not an evolution log?)")
    if reeval is None:
        raise LogError(f"{path}: incomplete evolution log (no /evolution/reevaluation message)")
    numbers = [p["generation"] for p in gens]
    if numbers != list(range(len(gens))):
        raise LogError(f"{path}: generations are not 0..{len(gens) - 1} in order (got {numbers[:5]}...)")
    condition, run = gens[0]["condition"], gens[0]["run"]
    rows = []
    for p in gens:
        fit = np.asarray(p["fitness"])
        best = int(np.argsort(-fit, kind="stable")[0])
        for i, f in enumerate(p["fitness"]):
            rows.append(
                [
                    condition,
                    run,
                    p["generation"],
                    i,
                    f,
                    *p["performance"][i],
                    p["parent"][i],
                    p["seeds"][i][0],
                    i == best,
                ]
            )
    elites = [
        [condition, run, r, s, f, *perf]
        for r, (s, f, perf) in enumerate(zip(reeval["seeds"], reeval["fitness"], reeval["performance"]))
    ]
    return rows, elites


def evolution_tables(paths: list[str | Path]) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(evolution, elites) tables from evolution logs, sorted by condition and run."""
    rows, elites = [], []
    for path in sorted(Path(p) for p in paths):
        r, e = _evolution_rows(path)
        rows += r
        elites += e
    evo = pd.DataFrame(rows, columns=EVOLUTION_COLUMNS).sort_values(
        ["condition", "run", "generation", "individual"], kind="stable", ignore_index=True
    )
    eli = pd.DataFrame(elites, columns=ELITE_COLUMNS).sort_values(
        ["condition", "run", "rep"], kind="stable", ignore_index=True
    )
    return _unique(evo, EVOLUTION_COLUMNS[:4]), eli


def _payloads(paths, topic: str, what: str):
    """(path, payload) of every `topic` message of the logs; refuses a log without any."""
    for path in sorted(Path(p) for p in paths):
        msgs = [m.payload for m in read_messages(path, [topic])]
        if not msgs:
            raise LogError(f"{path}: holds no {topic} messages (not a {what} log?)")
        yield from ((path, p) for p in msgs)


LEARNING_COLUMNS = ["condition", "run", "test", "task", "window", "step_end", "rewards", "trials", "performance"]
CHILDHOOD_COLUMNS = ["condition", "run", "test", "window", "colour", "expert", "picks"]


def learning_table(paths) -> pd.DataFrame:
    rows = []
    for _, p in _payloads(paths, "/learning/curve", "learning-test"):
        for w, (r, n, perf) in enumerate(zip(p["rewards"], p["trials"], p["performance"])):
            rows.append(
                [p["condition"], p["run"], p["test"], p["task"], w, min((w + 1) * p["window"], p["steps"]), r, n, perf]
            )
    df = pd.DataFrame(rows, columns=LEARNING_COLUMNS)
    return _unique(df.sort_values(LEARNING_COLUMNS[:5], kind="stable", ignore_index=True), LEARNING_COLUMNS[:5])


def childhood_table(paths) -> pd.DataFrame:
    """Childhood records of the reinforcers' learning tests (other learners have none)."""
    rows = []
    for path in sorted(Path(p) for p in paths):
        for m in read_messages(path, ["/learning/childhood"]):
            p = m.payload
            for w, by_colour in enumerate(p["picks"]):
                for colour, by_expert in enumerate(by_colour):
                    rows += [[p["condition"], p["run"], p["test"], w, colour, e, n] for e, n in enumerate(by_expert)]
    df = pd.DataFrame(rows, columns=CHILDHOOD_COLUMNS)
    return _unique(df.sort_values(CHILDHOOD_COLUMNS[:6], kind="stable", ignore_index=True), CHILDHOOD_COLUMNS[:6])


def traces_table(paths) -> pd.DataFrame:
    frames = []
    for _, p in _payloads(paths, "/trace/steps", "trace"):
        cols = {k: v for k, v in p.items() if k not in ("prob", "reinforcer", "condition", "segment", "run")}
        df = pd.DataFrame(cols)
        for key in ("prob", "reinforcer"):
            arr = np.array(p[key], dtype=float).reshape(len(df), -1)
            for e in range(arr.shape[1]):
                df[f"{key}_{e + 1}"] = arr[:, e]
        df.insert(0, "run", p["run"])
        df.insert(0, "segment", p["segment"])
        df.insert(0, "condition", p["condition"])
        frames.append(df)
    out = pd.concat(frames, ignore_index=True)
    for key in ("td_expert", "td_selector", "reward"):
        out[key] = out[key].astype(float)
    key = ["condition", "segment", "t"]
    return _unique(out.sort_values(key, kind="stable", ignore_index=True), key)


def _unique(df: pd.DataFrame, key: list[str]) -> pd.DataFrame:
    dup = df.duplicated(key)
    if dup.any():
        raise LogError(f"two logs hold the same rows ({dict(df.loc[dup.idxmax(), key])}); each must come from one log")
    return df


# name -> function(logs) -> the table, for `tdcbim audit` to rebuild a saved table
BUILDERS = {
    "evolution": lambda logs: evolution_tables(logs)[0],
    "elites": lambda logs: evolution_tables(logs)[1],
    "learning": learning_table,
    "childhood": childhood_table,
    "traces": traces_table,
}


def _beyond(name: str):
    """A table of the studies beyond the paper (data/beyond.py), imported when built."""

    def build(logs):
        from tdcbim.data import beyond

        return {"beyond_arms": beyond.arms_table, "beyond_childhood": beyond.childhood_table}[name](logs)

    return build


BUILDERS |= {name: _beyond(name) for name in BEYOND_TABLES}


def to_csv(df: pd.DataFrame) -> str:
    """CSV text with exact floats (shortest repr that round-trips)."""
    return df.to_csv(index=False, float_format=None, lineterminator="\n")


def write_csv(df: pd.DataFrame, path: str | Path) -> None:
    write_text(path, to_csv(df))


def read_csv(path: str | Path) -> pd.DataFrame:
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no such table: {path}")
    return pd.read_csv(path)

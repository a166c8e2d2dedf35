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

Every log is read through provenance.read_log: one the audit calls BAD, one without a
fingerprint, of another kind of job, or (given a config) made with another config is
refused with its file name and the reason (LogError), as is a log that lacks what a
complete log of its kind holds, and logs of different configs in one table: no table is
made from part of the data or from mixed data. CSVs are written atomically with exact
float values (repr), so re-aggregating the same logs gives byte-identical tables; each
with its provenance record beside it (provenance.table_record), all of one command's
files or none.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from tdcbim.config import Config
from tdcbim.constants import TASK_IDS
from tdcbim.data import BEYOND_TABLES
from tdcbim.data.files import write_all
from tdcbim.data.logs import LogError
from tdcbim.data.provenance import TABLE_KIND, read_log, same_config, sidecar, table_record

PERF = [f"perf_{k}" for k in TASK_IDS]
EVOLUTION_COLUMNS = ["condition", "run", "generation", "individual", "fitness", *PERF, "parent", "seed", "best"]
ELITE_COLUMNS = ["condition", "run", "rep", "seed", "fitness", *PERF]


class _Read:
    """Logs read for a table: [(path, meta, messages)], sorted by path, one config."""

    def __init__(self, paths, kind: str, cfg: Config | None = None, config_name: str = "", topics=None):
        self.logs = []
        for path in sorted(Path(p) for p in paths):
            meta, msgs = read_log(path, kind, cfg, config_name or "the config given", topics=topics)
            self.logs.append((path, meta, msgs))
        same_config([(p, m) for p, m, _ in self.logs])

    def metas(self):
        return [(p, m) for p, m, _ in self.logs]


def _evolution_rows(path: Path, messages):
    gens, reeval = [], None
    for m in messages:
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


def evolution_tables(paths, cfg: Config | None = None, config_name: str = "") -> tuple[pd.DataFrame, pd.DataFrame]:
    """(evolution, elites) tables from evolution logs, sorted by condition and run."""
    return _evolution_tables(_Read(paths, "evolve", cfg, config_name))


def _evolution_tables(read: _Read) -> tuple[pd.DataFrame, pd.DataFrame]:
    rows, elites = [], []
    for path, _, messages in read.logs:
        r, e = _evolution_rows(path, messages)
        rows += [[*row, path] for row in r]
        elites += [[*row, path] for row in e]
    evo = pd.DataFrame(rows, columns=[*EVOLUTION_COLUMNS, _LOG]).sort_values(
        ["condition", "run", "generation", "individual"], kind="stable", ignore_index=True
    )
    eli = pd.DataFrame(elites, columns=[*ELITE_COLUMNS, _LOG]).sort_values(
        ["condition", "run", "rep"], kind="stable", ignore_index=True
    )
    return _unique(evo, EVOLUTION_COLUMNS[:4]), _unique(eli, ELITE_COLUMNS[:3])


def _payloads(read: _Read, topic: str, what: str):
    """(path, payload) of every `topic` message of the logs; refuses a log without any."""
    for path, _, messages in read.logs:
        msgs = [m.payload for m in messages if m.topic == topic]
        if not msgs:
            raise LogError(f"{path}: holds no {topic} messages (not a {what} log?)")
        yield from ((path, p) for p in msgs)


LEARNING_COLUMNS = ["condition", "run", "test", "task", "window", "step_end", "rewards", "trials", "performance"]
CHILDHOOD_COLUMNS = ["condition", "run", "test", "window", "colour", "expert", "picks"]


def learning_table(paths, cfg: Config | None = None, config_name: str = "") -> pd.DataFrame:
    return _learning_table(_Read(paths, "learn", cfg, config_name))


def _learning_table(read: _Read) -> pd.DataFrame:
    rows = []
    for path, p in _payloads(read, "/learning/curve", "learning-test"):
        for w, (r, n, perf) in enumerate(zip(p["rewards"], p["trials"], p["performance"])):
            step_end = min((w + 1) * p["window"], p["steps"])
            rows.append([p["condition"], p["run"], p["test"], p["task"], w, step_end, r, n, perf, path])
    df = pd.DataFrame(rows, columns=[*LEARNING_COLUMNS, _LOG])
    return _unique(df.sort_values(LEARNING_COLUMNS[:5], kind="stable", ignore_index=True), LEARNING_COLUMNS[:5])


def childhood_table(paths, cfg: Config | None = None, config_name: str = "") -> pd.DataFrame:
    """Childhood records of the reinforcers' learning tests (other learners have none)."""
    return _childhood_table(_Read(paths, "learn", cfg, config_name))


def _childhood_table(read: _Read) -> pd.DataFrame:
    rows = []
    for path, _, messages in read.logs:
        for m in messages:
            if m.topic != "/learning/childhood":
                continue
            p = m.payload
            for w, by_colour in enumerate(p["picks"]):
                for colour, by_expert in enumerate(by_colour):
                    rows += [
                        [p["condition"], p["run"], p["test"], w, colour, e, n, path] for e, n in enumerate(by_expert)
                    ]
    df = pd.DataFrame(rows, columns=[*CHILDHOOD_COLUMNS, _LOG])
    return _unique(df.sort_values(CHILDHOOD_COLUMNS[:6], kind="stable", ignore_index=True), CHILDHOOD_COLUMNS[:6])


def traces_table(paths, cfg: Config | None = None, config_name: str = "") -> pd.DataFrame:
    """One row per /trace/step message (one per traced step)."""
    return _traces_table(_Read(paths, "trace", cfg, config_name))


def _traces_table(read: _Read) -> pd.DataFrame:
    found = list(_payloads(read, "/trace/step", "trace"))
    steps = [p for _, p in found]
    head = ["condition", "segment", "run"]
    scalars = [k for k in steps[0] if k not in (*head, "prob", "reinforcer")]
    out = pd.DataFrame({k: [p[k] for p in steps] for k in head + scalars})
    for key in ("prob", "reinforcer"):
        arr = np.array([p[key] for p in steps], dtype=float).reshape(len(steps), -1)
        for e in range(arr.shape[1]):
            out[f"{key}_{e + 1}"] = arr[:, e]
    out[_LOG] = [path for path, _ in found]
    for key in ("td_expert", "td_selector", "reward"):
        out[key] = out[key].astype(float)
    key = ["condition", "segment", "t"]
    return _unique(out.sort_values(key, kind="stable", ignore_index=True), key)


_LOG = "_log"  # the log a row comes from, while a table is built


def _unique(df: pd.DataFrame, key: list[str]) -> pd.DataFrame:
    """The table without its _log column, once no two rows share `key`; else LogError
    naming the logs."""
    dup = df.duplicated(key, keep=False)
    if dup.any():
        rows = df[dup]
        first = rows.iloc[0]
        same = rows[(rows[key] == first[key]).all(axis=1)]
        logs = sorted({str(p) for p in same[_LOG]})
        where = f"{logs[0]} and {logs[1]}" if len(logs) > 1 else f"{logs[0]} (twice)"
        ident = ", ".join(f"{k} {first[k]}" for k in key)
        raise LogError(f"{where}: hold the same rows ({ident}); each row must come from one log")
    return df.drop(columns=_LOG)


# name -> function(logs, cfg=None, config_name="") -> the table, for `tdcbim audit` to
# rebuild a saved table
BUILDERS = {
    "evolution": lambda logs, cfg=None, config_name="": evolution_tables(logs, cfg, config_name)[0],
    "elites": lambda logs, cfg=None, config_name="": evolution_tables(logs, cfg, config_name)[1],
    "learning": learning_table,
    "childhood": childhood_table,
    "traces": traces_table,
}
_FROM_READ = {
    "evolution": lambda read: _evolution_tables(read)[0],
    "elites": lambda read: _evolution_tables(read)[1],
    "learning": _learning_table,
    "childhood": _childhood_table,
    "traces": _traces_table,
}
COLUMNS = {
    "evolution": EVOLUTION_COLUMNS,
    "elites": ELITE_COLUMNS,
    "learning": LEARNING_COLUMNS,
    "childhood": CHILDHOOD_COLUMNS,
    "traces": ["condition", "segment", "run", "t", "x", "y", "heading", "expert", "floor", "view"],
}
NULLABLE = {"traces": ("td_expert", "td_selector", "reward")}  # empty where undefined


# the tables of the studies beyond the paper (data/beyond.py, which imports this module:
# its builders are looked up when a table is built)
BEYOND_ARM_COLUMNS = [
    "arm",
    "reinforcers",
    "signal",
    "experts",
    "unlearnable",
    "unlearnable_expert",
    "expert",
    "colour",
]
BEYOND_CHILDHOOD_COLUMNS = ["condition", "run", "test", "window", "colour", "expert", "picks", "td", "r"]


def _beyond_from_read(name: str):
    def from_read(read: _Read) -> pd.DataFrame:
        from tdcbim.data import beyond

        return {"beyond_arms": beyond.arms_from_read, "beyond_childhood": beyond.childhood_from_read}[name](read)

    return from_read


def _beyond_builder(name: str):
    def build_table(paths, cfg: Config | None = None, config_name: str = "") -> pd.DataFrame:
        return _beyond_from_read(name)(_Read(paths, TABLE_KIND[name], cfg, config_name))

    return build_table


BUILDERS |= {name: _beyond_builder(name) for name in BEYOND_TABLES}
_FROM_READ |= {name: _beyond_from_read(name) for name in BEYOND_TABLES}
COLUMNS |= {"beyond_arms": BEYOND_ARM_COLUMNS, "beyond_childhood": BEYOND_CHILDHOOD_COLUMNS}
NULLABLE |= {"beyond_arms": ("arm", "reinforcers", "signal", "unlearnable")}  # words, not numbers


def build(names, paths, cfg: Config | None = None, config_name: str = "") -> dict[str, tuple[pd.DataFrame, str]]:
    """name -> (table, its provenance record) for each of `names`, from `paths`; the logs
    are read once per kind of log."""
    reads: dict[str, _Read] = {}
    out = {}
    for name in names:
        kind = TABLE_KIND[name]
        if kind not in reads:
            reads[kind] = _Read(paths, kind, cfg, config_name)
        df = _FROM_READ[name](reads[kind])
        out[name] = (df, table_record(name, to_csv(df), reads[kind].metas()))
    return out


def to_csv(df: pd.DataFrame) -> str:
    """CSV text with exact floats (shortest repr that round-trips)."""
    return df.to_csv(index=False, float_format=None, lineterminator="\n")


def write_tables(tables: dict[str, tuple[pd.DataFrame, str, str | Path]]) -> None:
    """Write each table (name -> (table, record, csv path)) and its provenance record:
    all of them, or (a write fails) none."""
    files = {}
    for df, record, path in tables.values():
        files[Path(path)] = to_csv(df).encode()
        files[sidecar(path)] = record.encode()
    write_all(files)


def read_csv(path: str | Path) -> pd.DataFrame:
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no such table: {path}")
    return pd.read_csv(path)

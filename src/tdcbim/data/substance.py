"""What a log's numbers say of each other: checks that live no life, on every read of a log.

`check_schemas` runs in audit.audit_log, once the log is whole and every message is
valid JSON against the schema the log brings; `check_numbers` in provenance.read_log,
once the sizes, seeds and steps the log holds are those of its config (contents.py), so
that a log of the wrong length is named by its length. Each problem is one line naming
the message, `<topic> message <k> (log time <ns>)`, k counted in that topic's messages in
log-time order, and the field; at most one line per check and topic, with how many more.

    schemas       every message is valid against the project's own schema of its topic
                  (logs.SCHEMAS and TOPICS, composition.SCHEMAS, studies.SCHEMAS,
                  best_curve.SCHEMAS, adult_sweep.SCHEMAS), not only
                  against the schema the log brings: a log that brings `{}` switches no
                  check off. A topic the project has no schema for is refused.
    generation    per individual: fitness is the mean of its performance (np.mean, as
                  evolution.evaluate makes both). With one life per individual (its seeds)
                  they are the same bits. With n lives the fitness is the mean of the lives'
                  means and the performance the lives' mean per sub-task, two roundings
                  apart: within 2 (n + 6) + 4 ulps of the largest of them (n + 6 roundings each).
    best          /evolution/best names its generation's best individual (the first of
                  equal fitness, as evolution.rank) and that individual's fitness, bit for bit
    reevaluation  each life's fitness is the mean of its six performances (one life each:
                  the same bits); it re-evaluates the last generation's best individual, and
                  its genome is the genome /evolution/best logged for it
    curve         rewards and trials are whole counts, rewards at most trials; a window's
                  performance is 0 exactly where its rewards are; rewards / (performance x
                  the window's steps) is the oracle's rate of the sub-task, one rate per
                  sub-task in the whole log, within 16 ulps (the window's steps from
                  `steps` and `window`, as learning_tests.run_test cuts them)
    composition   the hierarchy's fitness is the mean of its performance, each expert alone's
                  of its own, the same bits (model.life's float(perf.mean())); each map names
                  experts the life has
    trace         each /robot/pose is at its /trace/step's position (x, y), bit for bit
    best curve    per re-evaluated generation: as many seeds, fitnesses and performances;
                  each life's fitness is the mean of its six performances (one life each:
                  the same bits); the generations rise
    adult sweep   per life: as many cells, fitnesses and performances; each cell's fitness
                  and each expert alone's is the mean of its performance, the same bits

What needs the model, short of living a life (each generation's genomes from the seeds and
the logged fitnesses; the oracle's rates themselves), is checked by `tdcbim audit`
(experiments/derived.py); what needs a life lived, by `tdcbim audit --replay`
(experiments/replay.py).
"""

from __future__ import annotations

import json
import math
import struct
from collections import defaultdict
from typing import Any

import numpy as np

from tdcbim.data import adult_sweep, best_curve, composition, studies
from tdcbim.data.logs import SCHEMAS, TOPICS

N_TASKS = 6
ULP = 2.0**-52  # the spacing of doubles in [1, 2)
CURVE_ULPS = 16  # one rate per sub-task: the implied rates' spread allowed, in ulps of the rate


def project_schemas() -> dict[str, dict[str, Any]]:
    """topic -> the project's own JSON Schema of its messages, for every channel a job writes."""
    own = {topic: SCHEMAS[title] for topic, title in TOPICS.items()}
    return own | composition.SCHEMAS | studies.SCHEMAS | best_curve.SCHEMAS | adult_sweep.SCHEMAS


def schema_bytes(schema: dict[str, Any]) -> bytes:
    """A schema as logs.write_log stores it."""
    return json.dumps(schema, sort_keys=True).encode()


def bits(x: Any) -> bytes | None:
    """The IEEE bits of a number as a double (None if it is not a number)."""
    if isinstance(x, bool) or not isinstance(x, int | float):
        return None
    return struct.pack("<d", float(x))


def same_bits(a: Any, b: Any) -> bool:
    """Whether two numbers are the same double, bit for bit (0.0 and -0.0 are not)."""
    return bits(a) is not None and bits(a) == bits(b)


def as_bits(values) -> np.ndarray:
    """A list of numbers as the IEEE bits of its doubles."""
    return np.asarray(values, dtype=np.float64).view(np.uint64)


def first_other(a: list, b: list) -> int | None:
    """The first index where two lists of numbers differ bit for bit (their common
    length if one is longer), or None where they are the same doubles."""
    n = min(len(a), len(b))
    differ = np.flatnonzero(as_bits(a[:n]) != as_bits(b[:n]))
    return int(differ[0]) if len(differ) else (None if len(a) == len(b) else n)


def mean(values) -> float:
    """np.mean of a list of numbers, as the jobs compute a fitness from a performance."""
    return float(np.mean(np.asarray(values, dtype=np.float64)))


class _Problems:
    """The problems of a log, at most one line per (check, topic), with how many more."""

    def __init__(self) -> None:
        self.found: dict[tuple[str, str], list[str]] = defaultdict(list)

    def add(self, check: str, topic: str, k: int, t: int, text: str) -> None:
        self.found[check, topic].append(f"{topic} message {k} (log time {t}): {text}")

    def lines(self) -> list[str]:
        return [v[0] + (f" (and {len(v) - 1} more)" if len(v) > 1 else "") for v in self.found.values()]


def check_schemas(read, validator) -> list[str]:
    """The `schemas` check (module docstring), from what audit.audit_log read (`read`: its
    channel and schema records by id, its message records in file order and their parsed
    payloads); `validator(schema bytes)` gives a validator with first_error(payload)."""
    by_topic: dict[str, list[tuple[int, Any]]] = defaultdict(list)
    topic = {cid: ch.topic for cid, ch in read.channels.items()}
    for m, p in zip(read.messages, read.payloads, strict=True):  # a channel's log times never go back
        by_topic[topic[m.channel_id]].append((m.log_time, p))
    stored = {
        ch.topic: bytes(read.schemas[ch.schema_id].data)
        for ch in read.channels.values()
        if ch.schema_id in read.schemas
    }
    problems = _Problems()
    _check_schemas(by_topic, stored, validator, problems)
    return problems.lines()


def check_numbers(messages) -> list[str]:
    """The checks of the numbers against each other (module docstring, all but `schemas`)
    on a log's messages (logs.Message, in log-time order) that passed `check_schemas`;
    those of the topics at hand (a read of some topics checks what they hold)."""
    by_topic: dict[str, list[tuple[int, Any]]] = defaultdict(list)
    for m in messages:
        by_topic[m.topic].append((m.log_time, m.payload))
    problems = _Problems()
    _check_evolution(by_topic, problems)
    _check_curves(by_topic.get("/learning/curve", []), problems)
    _check_composition(by_topic.get("/composition/life", []), problems)
    _check_trace(by_topic, problems)
    _check_best_curve(by_topic.get(best_curve.TOPIC, []), problems)
    _check_adult_sweep(by_topic.get(adult_sweep.TOPIC, []), problems)
    return problems.lines()


def _check_schemas(by_topic, stored: dict[str, bytes], validator, problems: _Problems) -> None:
    own = project_schemas()
    for topic, msgs in by_topic.items():
        if topic not in own:
            problems.add(
                "schema", topic, 0, msgs[0][0], "not a channel tdcbim writes (the project has no schema for it)"
            )
            continue
        data = schema_bytes(own[topic])
        if stored.get(topic) == data:
            continue  # the audit checked every message against these very bytes
        check = validator(data)
        for k, (t, payload) in enumerate(msgs):
            error = check.first_error(payload)
            if error is not None:
                where = "/".join(map(str, error.absolute_path)) or "the message"
                problems.add(
                    "schema",
                    topic,
                    k,
                    t,
                    f"violates the project's schema {own[topic]['title']} at {where}: {error.message[:120]} "
                    "(the schema the log brings lets it through)",
                )


def _check_evolution(by_topic, problems: _Problems) -> None:
    gens = by_topic.get("/evolution/generation", [])
    bests = by_topic.get("/evolution/best", [])
    by_number = {}
    for k, (t, g) in enumerate(gens):
        by_number.setdefault(g["generation"], g)
        _check_generation(k, t, g, problems)
    best_of = {}
    for k, (t, b) in enumerate(bests):
        best_of.setdefault(b["generation"], b)
        g = by_number.get(b["generation"])
        if g is None:
            if gens:
                problems.add(
                    "best", "/evolution/best", k, t, f"generation {b['generation']} is in no generation message"
                )
            continue
        _check_best(k, t, b, g, problems)
    topic = "/evolution/reevaluation"
    for k, (t, r) in enumerate(by_topic.get(topic, [])):
        fitness, perf = r["fitness"], r["performance"]
        if not len(fitness) == len(perf) == len(r["seeds"]):
            problems.add(
                "sizes", topic, k, t, f"{len(fitness)} fitnesses, {len(perf)} performances, {len(r['seeds'])} seeds"
            )
            continue
        for i, (f, p) in enumerate(zip(fitness, perf)):
            if not same_bits(f, mean(p)):
                problems.add(
                    "fitness", topic, k, t, f"fitness[{i}] is {f!r}, the mean of its performance[{i}] {mean(p)!r}"
                )
        if gens and r["generation"] != max(by_number):
            problems.add("elite", topic, k, t, f"generation is {r['generation']}, the last generation {max(by_number)}")
            continue
        b = best_of.get(r["generation"])
        if b is None:
            continue
        if r["individual"] != b["individual"]:
            problems.add(
                "elite",
                topic,
                k,
                t,
                f"individual is {r['individual']}, generation {r['generation']}'s best {b['individual']}",
            )
        elif (at := first_other(r["genome"], b["genome"])) is not None:
            said = (
                f"genome[{at}] is {r['genome'][at]!r}, /evolution/best's {b['genome'][at]!r}"
                if at < min(len(r["genome"]), len(b["genome"]))
                else f"genome has {len(r['genome'])} genes, /evolution/best's {len(b['genome'])}"
            )
            problems.add("elite", topic, k, t, f"{said} (generation {r['generation']}, individual {b['individual']})")


def means(performance) -> np.ndarray:
    """np.mean of each row of a (P, 6) list: per row the same bits as np.mean of the row
    (a reduction over the contiguous last axis sums each row as a row alone)."""
    return np.mean(np.asarray(performance, dtype=np.float64).reshape(len(performance), -1), axis=1)


def _check_generation(k: int, t: int, g: dict, problems: _Problems) -> None:
    topic, fitness = "/evolution/generation", g["fitness"]
    sizes = {key: len(g[key]) for key in ("performance", "seeds", "parent")}
    wrong = {key: n for key, n in sizes.items() if n != len(fitness)}
    if wrong:
        key, n = next(iter(wrong.items()))
        problems.add("sizes", topic, k, t, f"{key} holds {n} individuals, fitness {len(fitness)}")
        return
    if not fitness:
        return
    f, m = np.asarray(fitness, dtype=np.float64), means(g["performance"])
    lives = np.array([len(s) for s in g["seeds"]])
    scale = np.maximum(np.abs(f), np.abs(np.asarray(g["performance"], dtype=np.float64)).max(axis=1))
    exact = (lives == 1) & (f.view(np.uint64) != m.view(np.uint64))
    near = (lives > 1) & ~(np.abs(f - m) <= (2 * (lives + N_TASKS) + 4) * ULP * scale)
    for i in np.flatnonzero((lives == 0) | exact | near):
        if lives[i] == 0:
            problems.add("fitness", topic, k, t, f"seeds[{i}] is empty: individual {i} lived no life")
            continue
        said = f"fitness[{i}] is {fitness[i]!r}, the mean of its performance[{i}] {float(m[i])!r}"
        if lives[i] > 1:
            said += f", more than {2 * (lives[i] + N_TASKS) + 4} ulps apart ({lives[i]} lives)"
        problems.add("fitness", topic, k, t, said)


def _check_best(k: int, t: int, b: dict, g: dict, problems: _Problems) -> None:
    topic, fitness, i = "/evolution/best", g["fitness"], b["individual"]
    top = max(fitness) if fitness else None
    best = next((j for j, f in enumerate(fitness) if f == top), None)
    if best is None:
        return
    if i != best:
        problems.add(
            "best",
            topic,
            k,
            t,
            f"individual is {i}, generation {b['generation']}'s best is individual {best} (fitness {top!r}; "
            "ties: the lower index)",
        )
    elif not same_bits(b["fitness"], fitness[i]):
        problems.add(
            "best",
            topic,
            k,
            t,
            f"fitness is {b['fitness']!r}, individual {i}'s in generation {b['generation']} {fitness[i]!r}",
        )


def window_steps(steps: int, window: int, n: int) -> np.ndarray:
    """The steps of each of a curve's n windows, as learning_tests.run_test cuts them."""
    return np.minimum(window, steps - window * np.arange(n))


def _check_curves(curves, problems: _Problems) -> None:
    topic = "/learning/curve"
    rates: dict[int, list[tuple[int, int, np.ndarray, np.ndarray]]] = defaultdict(list)  # task -> (k, t, w, rate)
    for k, (t, c) in enumerate(curves):
        steps, window = c["steps"], c["window"]
        n = math.ceil(steps / window) if window > 0 and steps > 0 else None
        if n is None or not len(c["rewards"]) == len(c["trials"]) == len(c["performance"]) == n:
            said = f"steps {steps} in windows of {window}" if n is None else f"{n} windows of {steps} steps"
            lengths = f"{len(c['rewards'])} rewards, {len(c['trials'])} trials, {len(c['performance'])} performances"
            problems.add("sizes", topic, k, t, f"{lengths} for {said}")
            continue
        r, tr, p = (np.asarray(c[key], dtype=np.float64) for key in ("rewards", "trials", "performance"))
        counts = (r >= 0) & (r == np.floor(r)) & (tr == np.floor(tr)) & (r <= tr)
        for w in np.flatnonzero(~counts)[:1]:
            problems.add(
                "counts",
                topic,
                k,
                t,
                f"rewards[{w}] {float(r[w])!r} and trials[{w}] {float(tr[w])!r} are not counts, rewards <= trials",
            )
        zeros = counts & ((r == 0) != (p == 0))
        for w in np.flatnonzero(zeros)[:1]:
            problems.add(
                "curve",
                topic,
                k,
                t,
                f"performance[{w}] is {c['performance'][w]!r} for rewards[{w}] {c['rewards'][w]!r}",
            )
        some = np.flatnonzero(counts & ~zeros & (r > 0))
        if len(some):
            sizes = window_steps(steps, window, n).astype(np.float64)
            rates[c["task"]].append((k, t, some, r[some] / (p[some] * sizes[some])))
    for task, found in rates.items():
        middle = float(np.median(np.concatenate([rate for *_, rate in found])))
        for k, t, some, rate in found:
            off = np.flatnonzero(np.abs(rate - middle) > CURVE_ULPS * ULP * middle)
            if len(off):
                w, c = int(some[off[0]]), curves[k][1]
                problems.add(
                    "curve",
                    topic,
                    k,
                    t,
                    f"performance[{w}] is {c['performance'][w]!r}: with its rewards[{w}] {c['rewards'][w]!r} it gives "
                    f"sub-task {task} an oracle rate of {float(rate[off[0]])!r} rewards per step, the log's other "
                    f"windows {middle!r}",
                )


def _check_composition(lives, problems: _Problems) -> None:
    topic = "/composition/life"
    for k, (t, life) in enumerate(lives):
        if not same_bits(life["fitness"], mean(life["performance"])):
            problems.add(
                "fitness",
                topic,
                k,
                t,
                f"fitness is {life['fitness']!r}, the mean of its performance {mean(life['performance'])!r}",
            )
        alone, alone_perf = life["alone_fitness"], life["alone_performance"]
        if len(alone) != len(alone_perf):
            problems.add("sizes", topic, k, t, f"{len(alone)} alone_fitness for {len(alone_perf)} alone_performance")
            continue
        for j, (f, p) in enumerate(zip(alone, alone_perf)):
            if not same_bits(f, mean(p)):
                problems.add(
                    "alone",
                    topic,
                    k,
                    t,
                    f"alone_fitness[{j}] is {f!r}, the mean of its alone_performance[{j}] {mean(p)!r}",
                )
        for task, m in enumerate(life["maps"]):
            if not all(0 <= e < len(alone) for e in m):
                problems.add("maps", topic, k, t, f"maps[{task}] is {m}: the life has {len(alone)} experts")


def _check_trace(by_topic, problems: _Problems) -> None:
    steps = {t: s for t, s in by_topic.get("/trace/step", [])}
    if not steps:
        return
    topic = "/robot/pose"
    for k, (t, pose) in enumerate(by_topic.get(topic, [])):
        step = steps.get(t)
        at = pose["pose"]["position"]
        if step is None:
            problems.add("pose", topic, k, t, "no /trace/step message at its log time")
        elif not (same_bits(at["x"], step["x"]) and same_bits(at["y"], step["y"])):
            problems.add(
                "pose",
                topic,
                k,
                t,
                f"pose.position is ({at['x']!r}, {at['y']!r}), its /trace/step's x, y ({step['x']!r}, {step['y']!r})",
            )


def _check_best_curve(lives, problems: _Problems) -> None:
    topic, before = best_curve.TOPIC, None
    for k, (t, r) in enumerate(lives):
        fitness, perf, seeds = r["fitness"], r["performance"], r["seeds"]
        if before is not None and r["generation"] <= before:
            problems.add("order", topic, k, t, f"generation {r['generation']} comes after generation {before}")
        before = r["generation"]
        if not len(fitness) == len(perf) == len(seeds):
            said = f"{len(fitness)} fitnesses, {len(perf)} performances, {len(seeds)} seeds"
            problems.add("sizes", topic, k, t, said)
            continue
        for i, (f, p) in enumerate(zip(fitness, perf)):
            if not same_bits(f, mean(p)):
                problems.add(
                    "fitness", topic, k, t, f"fitness[{i}] is {f!r}, the mean of its performance[{i}] {mean(p)!r}"
                )


def _check_adult_sweep(lives, problems: _Problems) -> None:
    """Each cell's fitness and each expert's alone are the means of their performances."""
    topic = adult_sweep.TOPIC
    for k, (t, life) in enumerate(lives):
        cells, fitness, perf = life["cells"], life["fitness"], life["performance"]
        alone, alone_perf = life["alone_fitness"], life["alone_performance"]
        if not (len(cells) == len(fitness) == len(perf) and len(alone) == len(alone_perf)):
            said = f"{len(cells)} cells, {len(fitness)} fitnesses, {len(perf)} performances, "
            problems.add("sizes", topic, k, t, said + f"{len(alone)} alone_fitness for {len(alone_perf)}")
            continue
        for what, values, perfs in (("fitness", fitness, perf), ("alone_fitness", alone, alone_perf)):
            for i, (f, p) in enumerate(zip(values, perfs)):
                if not same_bits(f, mean(p)):
                    said = f"{what}[{i}] is {f!r}, the mean of its performance {mean(p)!r}"
                    problems.add("fitness", topic, k, t, said)

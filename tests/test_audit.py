"""`tdcbim audit`: a damaged, dishonest or schema-violating log is BAD by name (exit 1,
never a traceback), a saved table must be exactly what the logs give, bad arguments exit 2."""

import json
import os
import shutil

import pytest
from mcap.writer import Writer

from helpers import ROOT, run_cli
from tdcbim.data import audit, logs
from tdcbim.data.files import sha256_file
from tdcbim.data.logs import SCHEMAS, Message, write_log
from tdcbim.data.provenance import sidecar
from tdcbim.data.tables import audit_table, build, write_tables
from tdcbim.model.bounds import to_upper

BEST = {"generation": 0, "individual": 1, "fitness": 0.5, "genome": [0.25, -1.0]}


@pytest.fixture(scope="module")
def log(tiny_log):
    return tiny_log("reinforcers", 0)


@pytest.fixture(scope="module")
def table(log, tmp_path_factory):
    path = tmp_path_factory.mktemp("tables") / "evolution.csv"
    write_tables({"evolution": (build(["evolution"], [log], upper=to_upper)["evolution"], path)})
    return path


def raw_log(path, payloads, times=None, schema=None, tamper=None, **writer_options):
    """An MCAP with one /evolution/best channel whose message bytes are `payloads` as given;
    `tamper(statistics)` may change the statistics the writer is about to write."""
    with open(path, "wb") as fh:
        w = Writer(fh, enable_data_crcs=True, **writer_options)
        w.start(profile="tdcbim")
        sid = w.register_schema(
            "tdcbim.BestGenome", "jsonschema", json.dumps(schema or SCHEMAS["tdcbim.BestGenome"]).encode()
        )
        cid = w.register_channel("/evolution/best", "json", sid)
        for data, t in zip(payloads, times or range(len(payloads))):
            w.add_message(cid, log_time=t, publish_time=t, data=data)
        if tamper:
            tamper(w._Writer__statistics)
        w.finish()
    return path


def best_log(path, *payloads):
    write_log(path, [Message("/evolution/best", g, p) for g, p in enumerate(payloads)], {}, {})
    return path


def flip(data: bytes, at: int) -> bytes:
    return data[:at] + bytes([data[at] ^ 0x10]) + data[at + 1 :]


def test_a_sound_log_passes_and_its_counts_agree_with_the_summary(tmp_path, log):
    """A whole log without provenance metadata passes the file checks, but the command
    calls it BAD: made before provenance fingerprints; a job's log is OK, with its sha256."""
    path = best_log(tmp_path / "best.mcap", BEST, BEST | {"generation": 1})
    found = audit.audit_log(path)
    assert found == [] and (found.messages, found.channels) == (2, 1)
    out = run_cli("audit", path)
    assert out.returncode == 1, out.stdout + out.stderr
    said = "made before provenance fingerprints (no fingerprint in its metadata); re-run it"
    assert out.stdout == f"BAD {path}: {said}\n"
    out = run_cli("audit", log)
    assert out.returncode == 0, out.stdout + out.stderr
    assert out.stdout == f"OK  {log}  (7 messages on 3 channels, sha256 {sha256_file(log)})\n"


def test_an_evolution_log_is_whole_indexed_and_its_statistics_and_times_are_right(log):
    from mcap.reader import make_reader

    contents = audit._read(log)
    with open(log, "rb") as fh:
        summary = make_reader(fh).get_summary()
    assert len(contents.messages) == summary.statistics.message_count == 3 + 3 + 1
    assert audit.check_crcs(contents) == audit.check_index(log, summary) == []
    assert audit.check_statistics(contents, summary) == audit.check_times(contents, summary) == []
    assert audit.check_encodings(contents) == []


def test_an_evolution_log_and_its_table_pass(log, table):
    assert audit.audit_log(log) == []
    out = run_cli("audit", log, "--table", f"evolution={table}")
    assert out.returncode == 0, out.stdout


def test_damaged_empty_and_foreign_files_are_bad_by_name_without_a_traceback(log, tmp_path):
    from mcap.reader import make_reader

    data = log.read_bytes()
    with open(log, "rb") as fh:
        summary = make_reader(fh).get_summary()
    chunk = summary.chunk_indexes[0]
    attachment = data.index(b"config.yaml")
    files = {
        "cut": data[: len(data) // 2],
        "chunk": flip(data, chunk.chunk_start_offset + chunk.chunk_length - 100),
        "attachment": flip(data, attachment + 40),
        "summary": flip(data, data.rindex(b"/evolution/best") + 3),
        "empty": b"",
        "foreign": b"this is not an MCAP file at all, but it is long enough to seek in." * 3,
    }
    # a flipped chunk byte is caught by the chunk CRC or, first, by the zstd frame check
    says = {
        "cut": "damaged log (",  # the reader's reason depends on the record the cut falls in
        "chunk": ("damaged log (CRCValidationError: crc validation failed in Chunk", "damaged log (ZstdError"),
        "attachment": "damaged log (CRCValidationError: crc validation failed in DataEnd",
        "summary": "summary section CRC does not hold",
        "empty": "empty file",
        "foreign": "damaged log (InvalidMagic",
    }
    paths = []
    for name, content in files.items():
        paths.append(tmp_path / f"{name}.mcap")
        paths[-1].write_bytes(content)
        found = audit.audit_log(paths[-1])
        assert found and found[0].startswith(says[name]), (name, found)  # str.startswith takes a tuple
    out = run_cli("audit", *paths)
    assert out.returncode == 1 and "Traceback" not in out.stderr, out.stderr
    lines = out.stdout.splitlines()
    assert [line.split(":")[0] for line in lines] == [f"BAD {p}" for p in paths]


@pytest.mark.parametrize(
    "payload, says",
    [
        ({k: v for k, v in BEST.items() if k != "genome"}, "'genome' is a required property"),
        (BEST | {"fitness": "0.5"}, "at fitness"),
        (BEST | {"colour": "red"}, "Additional properties"),
    ],
)
def test_a_message_that_violates_its_schema_is_bad_naming_the_channel(tmp_path, payload, says):
    path = best_log(tmp_path / "bad.mcap", BEST, payload)
    found = audit.audit_log(path)
    assert len(found) == 1 and found[0].startswith("/evolution/best: message 1 ") and says in found[0]
    out = run_cli("audit", path)
    assert out.returncode == 1 and out.stdout.startswith(f"BAD {path}: /evolution/best: message 1")


@pytest.mark.parametrize("number", [b"NaN", b"Infinity", b"-Infinity", b"1e999", b"-2.5E+0400", b"9" * 309 + b".0"])
def test_nan_or_infinity_in_a_message_is_bad(tmp_path, number):
    data = b'{"generation":0,"individual":0,"fitness":%s,"genome":[]}' % number
    found = audit.audit_log(raw_log(tmp_path / "nan.mcap", [data]))
    assert len(found) == 1 and "not strict JSON" in found[0], found


def test_not_json_is_bad(tmp_path):
    found = audit.audit_log(raw_log(tmp_path / "x.mcap", [b'{"generation":', b"\xff"]))
    assert found == [
        "/evolution/best: message 0 (log time 0) is not strict JSON: "
        "Expecting value: line 1 column 15 (char 14) (and 1 more)"
    ]


def test_the_schema_stored_in_the_file_is_what_counts(tmp_path):
    strict = SCHEMAS["tdcbim.BestGenome"] | {
        "properties": {**SCHEMAS["tdcbim.BestGenome"]["properties"], "fitness": {"type": "integer"}}
    }
    good = json.dumps(BEST).encode()
    assert audit.audit_log(raw_log(tmp_path / "a.mcap", [good])) == []
    assert "at fitness" in audit.audit_log(raw_log(tmp_path / "b.mcap", [good], schema=strict))[0]
    assert "unusable schema" in audit.audit_log(raw_log(tmp_path / "c.mcap", [good], schema={"type": 5}))[0]


def test_wrong_or_missing_statistics_and_time_going_back_are_bad(tmp_path):
    good = json.dumps(BEST).encode()

    def one_more(stats):
        stats.message_count += 1
        stats.channel_message_counts[1] += 1

    def later_end(stats):
        stats.message_end_time += 5

    assert audit.audit_log(raw_log(tmp_path / "ok.mcap", [good, good], times=[3, 3])) == []
    assert audit.audit_log(raw_log(tmp_path / "n.mcap", [good], tamper=one_more)) == [
        "statistics say message_count 2, read 1",
        "statistics say channel_message_counts {1: 2}, read {1: 1}",
    ]
    assert audit.audit_log(raw_log(tmp_path / "t.mcap", [good, good], tamper=later_end)) == [
        "statistics say log times 0..6, read 0..1"
    ]
    assert audit.audit_log(raw_log(tmp_path / "s.mcap", [good], use_statistics=False)) == [
        "no statistics in the summary"
    ]
    assert audit.audit_log(raw_log(tmp_path / "b.mcap", [good, good], times=[5, 4])) == [
        "/evolution/best: log time goes back from 5 to 4"
    ]
    assert "no chunk indexes in the summary" in audit.audit_log(
        raw_log(tmp_path / "u.mcap", [good], use_chunking=False)
    )


def test_wrong_encodings_are_bad(tmp_path):
    path = tmp_path / "e.mcap"
    with open(path, "wb") as fh:
        w = Writer(fh, enable_data_crcs=True)
        w.start()
        sid = w.register_schema("x", "protobuf", b"")
        w.add_message(w.register_channel("/x", "cbor", sid), log_time=0, publish_time=0, data=b"{}")
        w.add_message(w.register_channel("/y", "json", 0), log_time=0, publish_time=0, data=b"{}")
        w.finish()
    found = audit.audit_log(path)
    assert "/x: message encoding 'cbor', not 'json'" in found
    assert "/x: schema encoding 'protobuf', not 'jsonschema'" in found
    assert "/y: no schema (id 0)" in found


def test_a_saved_table_must_be_what_the_logs_give(log, table, tmp_path):
    assert audit_table("evolution", table, [log], upper=to_upper) == []
    lines = table.read_text().splitlines(keepends=True)
    changed = tmp_path / "changed.csv"
    fields = lines[2].split(",")
    fields[4] = str(float(fields[4]) + 0.001)  # one fitness value
    changed.write_text("".join(lines[:2] + [",".join(fields)] + lines[3:]))
    found = audit_table("evolution", changed, [log], upper=to_upper)
    assert len(found) == 1 and "first at line 3" in found[0]
    out = run_cli(
        "audit", log, "--table", f"evolution={table}", "--table", f"evolution={changed}", "--table", f"elites={table}"
    )
    assert out.returncode == 1 and "Traceback" not in out.stderr
    lines = out.stdout.splitlines()[1:]
    record = sidecar(table)
    assert (
        lines[0]
        == f"OK  table evolution = {table}  (sha256 {sha256_file(table)}, record {record} sha256 {sha256_file(record)})"
    )
    assert lines[1].startswith(f"BAD table evolution: {changed} differs") and "line 3" in lines[1]
    assert lines[2].startswith("BAD table elites:") and "line 1" in lines[2]


def test_json_output_is_one_line_per_item(tmp_path, log, table):
    path = best_log(tmp_path / "best.mcap", BEST)
    out = run_cli("audit", log, path, "--table", f"evolution={table}", "--json")
    items = [json.loads(line) for line in out.stdout.splitlines()]
    assert items[0] == {
        "log": str(log),
        "ok": True,
        "problems": [],
        "messages": 7,
        "channels": 3,
        "sha256": sha256_file(log),
    }
    assert len(items) == 3 and items[2]["table"] == "evolution"
    assert items[2]["ok"] is False and "cannot compare" in items[2]["problems"][0]


@pytest.mark.parametrize(
    "args, says",
    [
        ([], "the following arguments are required: logs"),
        (["nosuch.mcap"], "LOG: no such file: nosuch.mcap"),
        (["LOG", "--table", "nosuch=x.csv"], "unknown table 'nosuch'"),
        (["LOG", "--table", "evolution"], "expected NAME=CSV"),
        (["LOG", "--table", "evolution=missing.csv"], "no such file: missing.csv"),
    ],
)
def test_bad_arguments_are_usage_errors(tmp_path, args, says):
    path = best_log(tmp_path / "best.mcap", BEST)
    out = run_cli("audit", *[str(path) if a == "LOG" else a for a in args], cwd=tmp_path)
    assert out.returncode == 2 and out.stdout == ""
    assert out.stderr.startswith("tdcbim: error: ") and says in out.stderr and len(out.stderr.splitlines()) == 1


def _mutants(payload):
    """Payloads one edit away from a valid one: each key dropped, retyped, out of range, or a
    stranger added; the same one level down, in the first element of each list of objects."""
    odd = (None, "x", 1.5, 2, True, [], {}, 1e300, -1e300, [1, "x"])
    if not isinstance(payload, dict):
        return
    yield {**payload, "stranger": 1}
    for key, value in payload.items():
        yield {k: v for k, v in payload.items() if k != key}
        for new in odd:
            yield {**payload, key: new}
        if isinstance(value, list) and value:
            yield {**payload, key: [*value, "x"]}
            if isinstance(value[0], dict):
                for inner in _mutants(value[0]):
                    yield {**payload, key: [inner, *value[1:]]}


def test_the_fast_schema_check_agrees_with_jsonschema_on_every_channel_and_mutant():
    """The audit's compiled draft-7 check (fastjsonschema) is only a shortcut: on each channel
    of the published default run's logs, for a real message and ~100 edits of it, it says valid
    exactly where jsonschema (2020-12) does."""
    checked = set()
    logs = sorted(ROOT.glob("docs/results/default/*/*/*.mcap")) + sorted(ROOT.glob("docs/results/default/*/*.mcap"))
    for path in logs:
        contents = audit._read(path)
        for ch in contents.channels.values():
            data = bytes(contents.schemas[ch.schema_id].data)
            first = next((m for m in contents.messages if m.channel_id == ch.id), None)
            if data in checked or first is None:
                continue
            checked.add(data)
            v = audit._validator(data)
            assert v.fast is not None, f"{ch.topic}: no fast check for a schema of the project's"
            for payload in [json.loads(first.data), *_mutants(json.loads(first.data))]:
                assert (v.first_error(payload) is None) == v.full.is_valid(payload), (ch.topic, payload)
    assert len(checked) >= 10  # every kind of log's schemas, foxglove's among them


def test_a_schema_with_a_keyword_that_changed_between_drafts_gets_no_fast_check():
    def fast(schema):
        return audit._validator(json.dumps({"type": "object", "properties": {"a": schema}}).encode()).fast

    assert fast({"prefixItems": [{"type": "integer"}]}) is None  # 2020-12 only
    assert fast({"type": "array", "items": {"type": "integer"}, "unevaluatedItems": False}) is None
    assert fast({"$ref": "#/properties/b"}) is None
    assert fast({"type": "integer", "minimum": 0}) is not None


KEPT = [
    "evolution/reinforcers/run0.mcap",
    "learning/flat/run1.mcap",
    "composition/experts/run2.mcap",
]


@pytest.mark.parametrize("log", KEPT)
def test_the_messages_the_audit_keeps_are_those_read_from_the_file(log, tmp_path):
    """audit_log keeps a sound log's messages, decoded, for the next read_messages of the
    file: the messages read through its index (in log-time order, a topic or all); handed
    out once, and not for another version of the file."""
    path = tmp_path / "log.mcap"
    shutil.copy(ROOT / "docs/results/default" / log, path)
    logs.keep_decoded(path, None, None)  # nothing kept: read from the file
    fresh = list(logs.read_messages(path))
    topic = fresh[-1].topic
    assert not audit.audit_log(path) and logs._kept[0] is not None
    assert list(logs.read_messages(path)) == fresh and logs._kept[0] is None
    assert not audit.audit_log(path)
    assert list(logs.read_messages(path, [topic])) == [m for m in fresh if m.topic == topic]
    assert not audit.audit_log(path)
    os.utime(path, ns=(1, 1))  # another version: read from the file, the kept ones left
    assert list(logs.read_messages(path)) == fresh and logs._kept[0] is not None


# ---- what a log may bring (logs.LIMITS), refused before it is decoded (issue 37)


def test_a_huge_message_in_a_small_log_is_bad_before_it_is_decompressed(tmp_path):
    """75 MB of one message in an 8 kB log: refused by its chunk's decompressed size, read
    from the chunk's header (it took 845 MB and 7.5 s to decode and refuse)."""
    import time

    data = b'{"generation": 0, "individual": 1, "fitness": 0.5, "genome": [' + b"0.0," * 18_750_000 + b"0.0]}"
    path = raw_log(tmp_path / "huge.mcap", [data])
    assert path.stat().st_size < 20_000
    start = time.perf_counter()
    found = audit.audit_log(path)
    assert time.perf_counter() - start < 0.5
    out = run_cli("audit", path)
    from mcap.reader import make_reader

    with open(path, "rb") as fh:
        unpacked = make_reader(fh).get_summary().chunk_indexes[0].uncompressed_size  # the message and its channel's
    assert unpacked > len(data) > 64 * logs.MiB
    said = f"BAD {path}: a chunk decompresses to {unpacked:,} bytes, over the 64 MiB limit on a chunk (decompressed)"
    assert (out.returncode, out.stdout, out.stderr) == (1, said + "\n", "")
    assert found == [said[len(f"BAD {path}: ") :]]
    out = run_cli("aggregate", path, "--out", f"evolution={tmp_path / 'e.csv'}")
    assert (out.returncode, out.stderr) == (1, f"tdcbim: error: {said[4:]}\n")
    assert [p.name for p in tmp_path.iterdir()] == ["huge.mcap"]


@pytest.mark.parametrize(
    "limit, bound, make, says",
    [
        ("message", 1000, lambda p: raw_log(p, [b'{"a": "' + b"x" * 2000 + b'"}']), "a message holds 2,009 bytes"),
        ("schema", 100, lambda p: raw_log(p, [b"{}"]), "a schema holds "),
        ("schemas", 300, lambda p: raw_log(p, [b"{}"]), "its first 1 schemas hold "),
        (
            "attachment",
            1000,
            lambda p: write_log(p, [Message("/evolution/best", 0, BEST)], {}, {"a": ("text/plain", b"x" * 2000)}),
            "an attachment holds 2,000 bytes",
        ),
        (
            "metadata",
            1000,
            lambda p: write_log(p, [Message("/evolution/best", 0, BEST)], {"run": {"x": "y" * 2000}}, {}),
            "a metadata record holds 2,0",
        ),
        (
            "decompressed",
            1000,
            lambda p: raw_log(p, [b'{"a": "' + b"x" * 100_000 + b'"}']),
            "its chunks decompress to ",
        ),
    ],
)
def test_each_size_limit_is_named_by_the_audit(tmp_path, monkeypatch, limit, bound, make, says):
    """Each limit, lowered for the test, gives one BAD line naming it; the log is not read past it."""
    path = tmp_path / "big.mcap"
    make(path)
    monkeypatch.setitem(logs.LIMITS, limit, bound)
    out = run_cli("audit", path)
    assert out.returncode == 1 and len(out.stdout.splitlines()) == 1 and out.stderr == ""
    assert out.stdout.startswith(f"BAD {path}: {says}"), out.stdout
    names = {"decompressed": "a log's chunks decompressed (the 1,000-byte limit", "schemas": "a log's schemas"}
    assert f"limit on {names.get(limit, 'a ' + limit)}" in out.stdout.replace("an attachment", "a attachment")


def test_the_published_logs_are_well_within_the_limits():
    """The largest of what docs/results/ holds is a small share of each limit (the module
    docstring of logs.py names them); every published log passes check_sizes."""
    published = sorted(ROOT.glob("docs/results/**/*.mcap"))
    assert len(published) > 500
    for path in published:
        logs.check_sizes(path)
    assert logs.LIMITS["message"] > 100 * 42_633 and logs.LIMITS["schema"] > 40 * 23_085
    assert logs.LIMITS["chunk"] > 60 * 1_063_964 and logs.LIMITS["attachment"] > 900 * 1_147


# ---- what a log's numbers say of each other (data/substance.py, experiments/derived.py)


def forged(src, dst, topic, change, **kw):
    """`src` written again with change(payload, k) applied to its k-th `topic` message
    (CRCs, index and statistics consistent: helpers.rewrite_log)."""
    from helpers import rewrite_log

    seen = {}

    def edit(t, payload):
        if t == topic:
            k = seen[t] = seen.get(t, -1) + 1
            change(payload, k)
        return payload

    return rewrite_log(src, dst, edit=edit, **kw)


def numbers(path):
    """The problems substance.check_numbers finds in a log (those provenance.read_log refuses it for)."""
    from tdcbim.data.substance import check_numbers

    return check_numbers(list(logs.read_messages(path)))


def bad_line(path, out):
    """The problem of a log's one BAD line in `tdcbim audit`'s output, after `BAD <path>: `."""
    assert out.returncode == 1 and "Traceback" not in out.stderr, out.stdout + out.stderr
    line = out.stdout.splitlines()[0]
    assert line.startswith(f"BAD {path}: "), line
    return line[len(f"BAD {path}: ") :]


def test_a_sound_log_passes_the_checks_of_its_numbers(log):
    from tdcbim.data.logs import read_messages
    from tdcbim.data.substance import project_schemas

    assert audit.audit_log(log) == [] and numbers(log) == []
    topics = {m.topic for m in read_messages(log)}
    assert topics == {"/evolution/generation", "/evolution/best", "/evolution/reevaluation"} <= set(project_schemas())


def test_a_reevaluation_fitness_that_is_not_the_mean_of_its_performances_is_bad(log, tmp_path):
    """The forgery of the issue: a re-evaluation fitness of 0.9 whose six performances average 0.14."""
    import numpy as np

    perf = [0.1, 0.2, 0.1, 0.2, 0.1, 0.14]

    def change(p, k):
        p["fitness"][0], p["performance"][0] = 0.9, perf

    path = forged(log, tmp_path / "f.mcap", "/evolution/reevaluation", change)
    mean = float(np.mean(perf))
    said = "/evolution/reevaluation message 0 (log time 3000000000): fitness[0] is 0.9, the mean of its performance[0] "
    said += repr(mean)
    assert audit.audit_log(path) == [] and numbers(path) == [said]
    assert bad_line(path, run_cli("audit", path)) == said


@pytest.mark.parametrize(
    "change, says",
    [
        (
            lambda p: p.update(individual=(p["individual"] + 1) % 4),
            "individual is {other}, generation 1's best is individual {best}",
        ),
        (
            lambda p: p.update(fitness=p["fitness"] + 0.125),
            "fitness is {held!r}, individual {best}'s in generation 1 {fitness!r}",
        ),
    ],
)
def test_a_best_that_is_not_its_generations_best_is_bad(log, tmp_path, change, says):
    from tdcbim.data.logs import read_messages

    best = [m.payload for m in read_messages(log, ["/evolution/best"])][1]
    path = forged(log, tmp_path / "b.mcap", "/evolution/best", lambda p, k: change(p) if k == 1 else None)
    held = [m.payload for m in read_messages(path, ["/evolution/best"])][1]
    text = says.format(other=held["individual"], best=best["individual"], held=held["fitness"], fitness=best["fitness"])
    found = numbers(path)
    assert len(found) == 1 and found[0].startswith(f"/evolution/best message 1 (log time 1000000000): {text}"), found
    assert bad_line(path, run_cli("audit", path)) == found[0]


def test_an_edited_best_genome_is_bad(log, tmp_path):
    """The last generation's: it is the re-evaluated genome (substance); an earlier one's
    differs from its individual's genome rebuilt from the seeds (derived, in `tdcbim audit`)."""
    from tdcbim.data.logs import read_messages

    bests = [m.payload for m in read_messages(log, ["/evolution/best"])]

    def last(p, k):
        if k == 2:
            p["genome"][3] = 0.5

    path = forged(log, tmp_path / "last.mcap", "/evolution/best", last)
    found = numbers(path)
    i = bests[2]["individual"]
    assert found == [
        f"/evolution/reevaluation message 0 (log time 3000000000): genome[3] is {bests[2]['genome'][3]!r}, "
        f"/evolution/best's 0.5 (generation 2, individual {i})"
    ]

    def first(p, k):
        if k == 0:
            p["genome"][3] = 0.5

    path = forged(log, tmp_path / "first.mcap", "/evolution/best", first)
    assert numbers(path) == []  # no number of the log says it: the rebuild does
    said = bad_line(path, run_cli("audit", path))
    assert said == (
        f"/evolution/best message 0 (log time 0): genome[3] is 0.5, the genome of generation 0's individual "
        f"{bests[0]['individual']} rebuilt from the config's seeds and the logged fitnesses is "
        f"{bests[0]['genome'][3]!r}"
    )


def test_a_generation_fitness_or_parent_that_its_numbers_contradict_is_bad(log, tmp_path):
    def fitness(p, k):
        if k == 1:
            p["fitness"][2] += 2.0**-40

    path = forged(log, tmp_path / "f.mcap", "/evolution/generation", fitness)
    found = numbers(path)
    assert found[0].startswith("/evolution/generation message 1 (log time 1000000000): fitness[2] is ")
    assert ", the mean of its performance[2] " in found[0]

    def parent(p, k):
        if k == 2:
            p["parent"][3] = 3 - p["parent"][3]  # another parent's index, of the generation's 4

    path = forged(log, tmp_path / "p.mcap", "/evolution/generation", parent)
    said = bad_line(path, run_cli("audit", path))
    assert said.startswith("/evolution/generation message 2 (log time 2000000000): parent[3] is "), said
    assert "rebuilt from the config's seeds and the logged fitnesses give" in said


def test_a_fitness_of_several_lives_may_differ_from_its_mean_performance_by_a_few_ulps(tmp_path):
    """With childhood_seeds 2 the fitness (mean of the lives' means) and the mean of the
    performance (the lives' mean per sub-task) are two roundings apart: within 20 ulps."""
    from helpers import TINY
    from tdcbim.config import Config
    from tdcbim.data.logs import read_messages
    from tdcbim.experiments.jobs import evolve

    cfg = Config.from_dict(TINY | {"evolution": TINY["evolution"] | {"childhood_seeds": 2, "generations": 1}})
    log = evolve(cfg, "reinforcers", 0, tmp_path / "two.mcap", progress=None)
    assert audit.audit_log(log) == [] and numbers(log) == []
    gen = next(read_messages(log, ["/evolution/generation"])).payload
    assert all(len(s) == 2 for s in gen["seeds"])

    def far(p, k):
        p["fitness"][1] += 1e-9

    path = forged(log, tmp_path / "far.mcap", "/evolution/generation", far)
    found = numbers(path)
    assert found[0].endswith(", more than 20 ulps apart (2 lives)"), found  # and its best's fitness is not its


def test_schemas_that_switch_the_checks_off_do_not(log, tmp_path):
    """A log that brings `{}` as every schema is still checked against the project's own."""
    from helpers import rewrite_log

    def empty(name, schema):
        return {}

    sound = rewrite_log(log, tmp_path / "empty.mcap", schema=empty)
    assert audit.audit_log(sound) == []

    def string(p, k):
        if k == 1:
            p["fitness"] = "0.5"

    path = forged(log, tmp_path / "s.mcap", "/evolution/best", string, schema=empty)
    found = audit.audit_log(path)
    assert found == [
        "/evolution/best message 1 (log time 1000000000): violates the project's schema tdcbim.BestGenome at "
        "fitness: '0.5' is not of type 'number' (the schema the log brings lets it through)"
    ]
    assert bad_line(path, run_cli("audit", path)) == found[0]


def test_a_channel_the_project_does_not_write_is_bad(tmp_path):
    path = tmp_path / "x.mcap"
    with open(path, "wb") as fh:
        w = Writer(fh, enable_data_crcs=True)
        w.start(profile="tdcbim")
        sid = w.register_schema("x", "jsonschema", b"{}")
        w.add_message(w.register_channel("/evolution/secret", "json", sid), log_time=0, publish_time=0, data=b"{}")
        w.finish()
    assert audit.audit_log(path) == [
        "/evolution/secret message 0 (log time 0): not a channel tdcbim writes (the project has no schema for it)"
    ]


@pytest.fixture(scope="module")
def flat_log(tmp_path_factory):
    from helpers import TINY
    from tdcbim.config import Config
    from tdcbim.experiments.jobs import learn

    return learn(Config.from_dict(TINY), "flat", 0, tmp_path_factory.mktemp("learn") / "flat.mcap", progress=None)


def test_a_learning_curve_whose_performance_contradicts_its_rewards_is_bad(flat_log, tmp_path):
    from tdcbim.data.logs import read_messages

    assert numbers(flat_log) == [] and run_cli("audit", flat_log).returncode == 0
    curves = [m.payload for m in read_messages(flat_log, ["/learning/curve"])]
    k, w = next((k, w) for k, c in enumerate(curves) for w, r in enumerate(c["rewards"]) if r == 0)

    def zero(p, j):
        if j == k:
            p["performance"][w] = 0.5

    path = forged(flat_log, tmp_path / "z.mcap", "/learning/curve", zero)
    said = f"/learning/curve message {k} (log time {k * 10**9}): performance[{w}] is 0.5 for rewards[{w}] 0.0"
    assert numbers(path) == [said]
    # windows of one sub-task with rewards: one rate between them (substance)
    task = next(t for t in range(1, 7) if sum(r > 0 for c in curves if c["task"] == t for r in c["rewards"]) > 1)
    k, w = next((k, w) for k, c in enumerate(curves) if c["task"] == task for w, r in enumerate(c["rewards"]) if r)

    def more(p, j):
        if j == k:
            p["performance"][w] *= 1.5

    path = forged(flat_log, tmp_path / "m.mcap", "/learning/curve", more)
    found = numbers(path)
    assert len(found) == 1 and found[0].startswith(f"/learning/curve message {k} (log time ")
    assert f"performance[{w}] is {curves[k]['performance'][w] * 1.5!r}: with its rewards[{w}]" in found[0]
    # every window of every curve at once: the oracle's rate itself (derived, in `tdcbim audit`)

    def all_of_them(p, j):
        p["performance"] = [x * 1.5 for x in p["performance"]]

    path = forged(flat_log, tmp_path / "a.mcap", "/learning/curve", all_of_them)
    assert numbers(path) == []
    said = bad_line(path, run_cli("audit", path))
    k, w = next((k, w) for k, c in enumerate(curves) for w, r in enumerate(c["rewards"]) if r)
    assert said.startswith(f"/learning/curve message {k} (log time {k * 10**9}): performance[{w}] is ")
    assert "over the oracle's " in said and said.endswith(" more curves)")


# the published runs' folders that hold logs, one test each (so that the workers share them)
PUBLISHED_RUNS = sorted({p.relative_to(ROOT / "docs/results").parts[0] for p in ROOT.glob("docs/results/**/*.mcap")})


@pytest.mark.slow
@pytest.mark.parametrize("run", PUBLISHED_RUNS)
def test_the_published_logs_pass_the_checks_of_their_numbers(run):
    """Every log under docs/results/<run>/ (most made before the simulation was
    portable): whole, and its numbers agree with each other (substance)."""
    published = sorted((ROOT / "docs/results" / run).glob("**/*.mcap"))
    assert published and all(audit.audit_log(p) == [] and numbers(p) == [] for p in published)


@pytest.mark.slow
def test_the_paper_scale_s_older_logs_follow_from_their_seeds_by_their_own_code():
    """Each evolution log's genomes of the paper scale published first are rebuilt from
    its seeds with the mutations of its code (derived: NumPy's normals), its curves from
    the oracle's rates."""
    from tdcbim.config import Config
    from tdcbim.data.provenance import log_config, log_meta, read_log
    from tdcbim.experiments import derived
    from tdcbim.experiments.expected import expected

    for path in sorted(ROOT.glob("docs/results/paper/*/*/run0.mcap")):
        meta = log_meta(path)
        meta, messages = read_log(path, meta["kind"], expect=expected)
        assert not derived.portable(meta)
        assert derived.check_log(Config.from_dict(log_config(path)), meta, messages) == [], path

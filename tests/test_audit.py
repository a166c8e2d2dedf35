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
    logs = sorted(ROOT.glob("docs/results/*/*/*.mcap")) + sorted(ROOT.glob("docs/results/*/*.mcap"))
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
    shutil.copy(ROOT / "docs/results" / log, path)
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

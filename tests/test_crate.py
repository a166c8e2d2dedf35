"""Published runs others can load: each folder's Workflow Run RO-Crate (tools/crate.py) lists
every file with its size and sha256, a missing, changed or unlisted file is caught, the
same folder gives the same bytes; its data package (tools/datapackage.py) is the tables of
docs/tables.md, and what the folder holds of them passes frictionless."""

import hashlib
import importlib.util
import json
import shutil
import sys

import frictionless
import pytest
from rocrate.rocrate import ROCrate

from helpers import ROOT

sys.path.insert(0, str(ROOT / "tools"))  # crate.py imports datapackage.py beside it
spec = importlib.util.spec_from_file_location("crate", ROOT / "tools/crate.py")
crate = importlib.util.module_from_spec(spec)
spec.loader.exec_module(crate)
datapackage = crate.datapackage

RUN = ROOT / "docs/results/camera_2x2"  # a small published run: configs, logs, summary, figures


@pytest.fixture
def run(tmp_path):
    """A copy of a published run with its crate written."""
    folder = shutil.copytree(RUN, tmp_path / "run")
    crate.write(folder)
    return folder


def test_the_crate_lists_every_file_with_its_size_and_sha256(run):
    graph = {e["@id"]: e for e in json.loads((run / crate.NAME).read_text())["@graph"]}
    on_disk = sorted(p.relative_to(run).as_posix() for p in run.rglob("*") if p.is_file())
    listed = sorted(i for i, e in graph.items() if e["@type"] == "File" and "://" not in i)
    assert listed == [p for p in on_disk if p != crate.NAME] and "datapackage.json" in listed
    for rel in listed:
        data = (run / rel).read_bytes()
        assert graph[rel]["sha256"] == hashlib.sha256(data).hexdigest() and graph[rel]["contentSize"] == str(len(data))
    action = graph["#run"]
    assert action["@type"] == "CreateAction" and action["instrument"] == graph["./"]["mainEntity"]
    assert sorted(o["@id"] for o in action["object"]) == sorted(p for p in listed if p.endswith(".yaml"))
    assert len(action["object"]) + len(action["result"]) == len(listed)


def test_the_crate_names_the_workflow_its_revision_its_code_and_the_profiles(run):
    metadata = json.loads((run / crate.NAME).read_text())
    graph = {e["@id"]: e for e in metadata["@graph"]}
    root = graph["./"]
    profiles = [p["@id"] for p in root["conformsTo"]]
    assert "https://w3id.org/ro/wfrun/workflow/0.6" in profiles and metadata["@context"].endswith("/crate/1.3/context")
    revision = crate.made_by(run)["git_revision"][0]
    workflow = graph[root["mainEntity"]["@id"]]
    assert "ComputationalWorkflow" in workflow["@type"] and workflow["version"] == revision
    assert root["mainEntity"]["@id"].endswith(f"/blob/{revision}/workflow/Snakefile")
    requirements = {graph[r["@id"]]["name"]: graph[r["@id"]]["version"] for r in workflow["softwareRequirements"]}
    assert requirements["tdcbim"] == "0.1.0" and set(requirements) == {"tdcbim", "Python", "numpy", "numba", "mcap"}
    if crate.git("cat-file", "-t", revision):  # a clone with the run's history: its commit date
        assert root["datePublished"] == crate.git("show", "-s", "--format=%cI", revision).strip()
    loaded = ROCrate(run)  # ro-crate-py reads it back
    assert loaded.mainEntity.id == workflow["@id"] and len(list(loaded.data_entities)) >= 40


def test_the_same_folder_gives_the_same_bytes_wherever_it_lies(run, tmp_path):
    again = shutil.copytree(RUN, tmp_path / "elsewhere" / "other_name")
    crate.write(again)
    for name in (crate.NAME, datapackage.NAME):
        assert (again / name).read_bytes() == (run / name).read_bytes(), name


def test_a_missing_changed_or_unlisted_file_is_caught(run):
    assert crate.main(["--check", str(run)]) == 0 and crate.check(run) == []
    (run / "summary.md").write_text("edited")
    (run / "traces/handmade.mcap").unlink()
    (run / "extra.txt").write_text("new")
    problems = crate.check(run)
    assert [p.split(": ")[1].split(" ")[0] for p in problems] == ["changed", "missing", "not"], problems
    assert "summary.md" in problems[0] and "handmade.mcap" in problems[1] and "extra.txt" in problems[2]
    assert crate.main(["--check", str(run)]) == 1


def test_a_run_within_a_run_is_a_nested_crate_checked_with_it(run, tmp_path):
    outer = tmp_path / "outer"
    shutil.copytree(RUN / "config", outer / "config")
    (outer / "summary.md").write_text("# Outer\n\nScale: none.\n")
    shutil.move(run, outer / "inner")
    assert crate.main(["--revision", crate.made_by(outer / "inner")["git_revision"][0], str(outer)]) == 0
    graph = {e["@id"]: e for e in json.loads((outer / crate.NAME).read_text())["@graph"]}
    assert graph["inner/"]["@type"] == "Dataset" and not any(i.startswith("inner/") and i != "inner/" for i in graph)
    assert crate.check(outer) == []
    (outer / "inner/summary.md").write_text("edited")
    assert [p for p in crate.check(outer) if "inner/summary.md: changed" in p]


def test_a_folder_without_a_revision_is_refused_with_one_line(tmp_path):
    (tmp_path / "claims.csv").write_text("a\n1\n")
    with pytest.raises(SystemExit, match="name no git revision: give it with --revision"):
        crate.build(tmp_path)


def test_the_data_package_is_docs_tables_md(tmp_path):
    """Each resource's fields are the section's columns, `<k>` expanded, with its types; the
    key is the catalog's; the folder's own CSVs pass frictionless."""
    folder = shutil.copytree(RUN, tmp_path / "run")
    package = datapackage.describe(folder)
    tables = datapackage.dictionary()
    assert [r["name"] for r in package["resources"]] == ["metrics", "summary"]  # what the folder holds
    rebuilt = package[datapackage.REBUILT]  # what a rebuild of its logs makes
    assert [r["name"] for r in rebuilt] == ["evolution", "elites", "learning", "childhood", "traces"]
    traces = next(r for r in rebuilt if r["name"] == "traces")
    names = [f["name"] for f in traces["schema"]["fields"]]
    assert names[-6:] == ["prob_1", "prob_2", "prob_3", "reinforcer_1", "reinforcer_2", "reinforcer_3"]
    evolution = rebuilt[0]["schema"]
    assert {f["name"]: f["type"] for f in evolution["fields"]}["best"] == "boolean"
    assert evolution["primaryKey"] == ["condition", "run", "generation", "individual"]
    assert all(kind in datapackage.TYPES for t in tables.values() for _, kind, _ in t["fields"])
    descriptor = frictionless.Package.validate_descriptor(package)  # against the Data Package profile
    assert descriptor.valid, descriptor.flatten(["type", "note"])
    for resource in package["resources"]:
        report = frictionless.Resource(resource, basepath=str(folder)).validate()
        assert report.valid, report.flatten(["rowNumber", "fieldName", "type", "note"])[:5]


@pytest.mark.parametrize(
    "package", sorted(str(p.relative_to(ROOT)) for p in (ROOT / "docs/results").rglob("datapackage.json"))
)
def test_every_published_data_package_validates_as_published(package):
    """`frictionless validate` of a published package: every table it lists is in the
    folder, with its columns and types; the tables of a rebuild are only described."""
    on_disk = json.loads((ROOT / package).read_text())
    assert on_disk == datapackage.describe((ROOT / package).parent)  # as tools/datapackage.py writes it
    report = frictionless.Package(str(ROOT / package)).validate()
    assert report.valid, report.flatten(["resourceName", "type", "note"])[:5]


def test_a_sweep_s_claims_are_its_package_and_a_study_without_documented_tables_has_none(tmp_path):
    """The sweep's package: its claims and each point's claims table and metrics, each
    valid against its columns; the studies' folder has no documented table."""
    folder = ROOT / "docs/results/sweep"
    sweep = datapackage.describe(folder)
    points = sorted(p.name for p in folder.iterdir() if p.is_dir())
    expected = ["claims.csv", *(f"{p}/{name}.csv" for p in points for name in ("metrics", "summary"))]
    assert sorted(r["path"] for r in sweep["resources"]) == sorted(expected) and len(points) >= 2
    for resource in sweep["resources"]:
        report = frictionless.Resource(resource, basepath=str(folder)).validate()
        assert report.valid, (resource["path"], report.flatten(["rowNumber", "fieldName", "type", "note"])[:5])
    assert datapackage.describe(ROOT / "docs/results/beyond") is None


def test_a_column_dropped_or_of_another_type_is_caught(tmp_path):
    import csv

    folder = shutil.copytree(RUN, tmp_path / "run")
    summary = next(r for r in datapackage.describe(folder)["resources"] if r["name"] == "summary")
    with open(folder / "summary.csv", newline="") as fh:
        rows = list(csv.reader(fh))

    def errors(rows):
        with open(folder / "summary.csv", "w", newline="") as fh:
            csv.writer(fh).writerows(rows)
        return {e[0] for e in frictionless.Resource(summary, basepath=str(folder)).validate().flatten(["type"])}

    assert errors(rows) == set()
    assert "missing-label" in errors([row[:-1] for row in rows])  # the verdict column gone
    n = rows[0].index("n")
    assert "type-error" in errors([rows[0], [*rows[1][:n], "two", *rows[1][n + 1 :]]])  # n is an integer


def test_publishing_writes_the_crate_of_what_it_published(tmp_path):
    spec = importlib.util.spec_from_file_location("publish", ROOT / "tools/publish.py")
    publish = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(publish)
    results = shutil.copytree(RUN, tmp_path / "results", ignore=shutil.ignore_patterns("*.png"))
    figures = tmp_path / "figures"
    figures.mkdir()
    for png in RUN.glob("*.png"):
        shutil.copyfile(png, figures / png.name)
    dest = tmp_path / "published"
    written = publish.publish(dest, results, figures)
    assert dest / crate.NAME in written and (dest / datapackage.NAME).is_file() and crate.check(dest) == []
    assert (dest / crate.NAME).read_bytes() == crate.dumps(crate.build(dest)).encode()

"""Describe a run's tables as a Frictionless data package: DIR/datapackage.json.

    python tools/datapackage.py DIR     DIR: a run's results/ folder, or a published run

Each table is a resource with its columns, their types and meanings from docs/tables.md,
and its key. A folder with a learning/ folder is a run of the paper's workflow: its
package names the tables under tables/, which the workflow builds from its logs. Beside
them come the folder's CSVs whose header is a table of docs/tables.md: summary.csv,
metrics.csv, a sweep's claims.csv, an adult sweep's summary.csv (and then its adult_sweep
table, rebuilt from its logs). The package's `resources` are the tables the folder
holds, so that `frictionless validate` checks every one. A published run holds no
tables/: the tables a rebuild makes from its logs are described, with the rebuild's paths,
under REBUILT (`tdcbim:rebuilt`), which validators leave alone. A folder within that holds its own crate
is a run of its own, left out. A folder with none of these gets no package. The bytes
follow from docs/tables.md, the folder's configs and its CSV headers only: the same
folder gives the same file.
"""

from __future__ import annotations

import argparse
import csv
import json
import re
import sys
from pathlib import Path

import yaml

from tdcbim.constants import TASK_IDS
from tdcbim.data.catalog import CATALOG, TABLES

ROOT = Path(__file__).resolve().parents[1]
NAME = "datapackage.json"
CRATE = "ro-crate-metadata.json"  # a folder within that holds one is a run of its own (tools/crate.py)
PROFILE = "https://datapackage.org/profiles/2.0/datapackage.json"
REBUILT = "tdcbim:rebuilt"  # the tables a rebuild of the folder's logs makes, where it holds none
TYPES = {"text": "string", "integer": "integer", "number": "number", "boolean": "boolean"}


def dictionary(path: Path = ROOT / "docs/tables.md") -> dict[str, dict]:
    """Each table of docs/tables.md: {"file", "about", "fields": [(name, type, meaning)]}; `<k>` kept."""
    tables = {}
    for part in path.read_text().split("\n## `")[1:]:
        name, body = part.split("`\n", 1)
        about = next(line for line in body.splitlines() if line.startswith("`results/"))
        fields = []
        for row in (line for line in body.splitlines() if line.startswith("| `")):
            cells = [c.strip() for c in row.strip("|").split("|")]
            for column in re.findall(r"`([^`]+)`", cells[0]):
                fields.append((column, cells[1], cells[2]))
        tables[name] = {"about": about, "fields": fields}
    for table in tables.values():  # "as in `metrics`": the type and meaning of that table's column
        for i, (column, kind, meaning) in enumerate(table["fields"]):
            source = re.fullmatch(r"as in `(\w+)`", meaning)
            if not kind and source:
                table["fields"][i] = next(f for f in tables[source.group(1)]["fields"] if f[0] == column)
    return tables


# the tables a rebuild makes only where the run holds their logs (the others: wherever learning/ is)
LOG_FOLDER = {"traces": "traces", "composition": "composition", "followers": "composition", "best_curve": "best_curve"}


def expand(fields, counts: dict[str, int]) -> list[dict]:
    """The Table Schema fields of `fields`, each `<k>` column repeated k = 1..its count."""
    out = []
    for column, kind, meaning in fields:
        names = [column]
        if "<k>" in column:
            if column not in counts:
                raise SystemExit(
                    f"datapackage: docs/tables.md's column {column} has no count of k (known: {sorted(counts)})"
                )
            names = [column.replace("<k>", str(k)) for k in range(1, counts[column] + 1)]
        out += [{"name": n, "type": TYPES[kind], "description": meaning} for n in names]
    return out


def inner_runs(folder: Path) -> list[Path]:
    """The folders within folder that hold a crate of their own (runs of their own), sorted."""
    return sorted(p.parent for p in folder.rglob(CRATE) if p.parent != folder)


def _experts(folder: Path) -> int:
    """life.n_experts of the folder's resolved configs (3, the default, where none says)."""
    for path in sorted((folder / "config").glob("*.yaml")):
        life = (yaml.safe_load(path.read_text()) or {}).get("life", {})
        if "n_experts" in life:
            return int(life["n_experts"])
    return 3


def _resource(name: str, path: str, table: dict, counts: dict[str, int], key=None) -> dict:
    schema = {"fields": expand(table["fields"], counts), "missingValues": [""]}
    if key:
        schema["primaryKey"] = list(key)
    return {
        "name": name,
        "path": path,
        "type": "table",
        "format": "csv",
        "mediatype": "text/csv",
        "encoding": "utf-8",
        "description": table["about"],
        "schema": schema,
    }


def _header(path: Path) -> list[str]:
    with open(path, newline="") as fh:
        return next(csv.reader(fh), [])


def resources(folder: Path, tables: dict[str, dict] | None = None) -> list[dict]:
    """The tables of folder's package, in a fixed order: the built tables (held or not),
    then its CSVs."""
    tables = tables or dictionary()
    experts = _experts(folder)
    counts = {"perf_<k>": len(TASK_IDS), "perf_upper_<k>": len(TASK_IDS), "prob_<k>": experts}
    counts["reinforcer_<k>"] = experts
    out = []
    if (folder / "learning").is_dir():
        for name in TABLES:
            if name not in LOG_FOLDER or (folder / LOG_FOLDER[name]).is_dir():
                out.append(_resource(name, f"tables/{name}.csv", tables[name], counts, CATALOG[name].key))
    inner = inner_runs(folder)
    for csv_path in sorted(folder.rglob("*.csv")):
        rel = csv_path.relative_to(folder)
        if rel.parts[0] == "tables" or any(csv_path.is_relative_to(i) for i in inner):
            continue
        header = _header(csv_path)
        for name in ("summary", "metrics", "sweep", "adult_summary"):
            if [f["name"] for f in expand(tables[name]["fields"], counts)] == header:
                stem = "-".join(rel.with_suffix("").parts).lower()  # summary, metrics, baseline-summary, claims
                out.append(_resource(stem, rel.as_posix(), tables[name], counts))
                if name == "adult_summary":  # an adult sweep's folder: its table, rebuilt from its logs
                    path = rel.parent / "tables/adult_sweep.csv"
                    key = CATALOG["adult_sweep"].key
                    out.insert(0, _resource("adult_sweep", path.as_posix(), tables["adult_sweep"], counts, key))
                break
    return out


def describe(folder: Path) -> dict | None:
    """The data package of folder's tables; None where it has none. Its resources are the
    tables the folder holds; REBUILT the others, which a rebuild of its logs makes."""
    found = resources(folder)
    if not found:
        return None
    held = [r for r in found if (folder / r["path"]).is_file()]
    package = {
        "$schema": PROFILE,
        "name": "tdcbim-tables",
        "title": "The tables of a tdcbim run",
        "description": (
            "Every table a tdcbim run writes or rebuilds from its MCAP logs. Paths are relative to the run's "
            "results/ folder. Column meanings: docs/tables.md of the tdcbim repository."
        ),
        "licenses": [{"name": "MIT", "path": "https://spdx.org/licenses/MIT"}],
        "resources": held,
    }
    rebuilt = [r for r in found if r not in held]
    return package | ({REBUILT: rebuilt} if rebuilt else {})


def dumps(package: dict) -> str:
    """The descriptor's bytes: sorted keys, two-space indent, one newline at the end."""
    return json.dumps(package, indent=2, sort_keys=True, ensure_ascii=False) + "\n"


def write(folder: Path) -> Path | None:
    """Write folder/datapackage.json; returns its path, or None where folder has no tables."""
    package = describe(folder)
    if package is None:
        return None
    out = folder / NAME
    out.write_text(dumps(package))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folders", type=Path, nargs="+", metavar="DIR", help="a run's results/ or a published run")
    args = ap.parse_args(argv)
    for folder in args.folders:
        out = write(folder)
        names = [r["name"] for r in json.loads(out.read_text())["resources"]] if out else []
        print(f"{folder}: {out.name} ({len(names)} tables)" if out else f"{folder}: no tables", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

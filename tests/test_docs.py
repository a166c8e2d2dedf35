"""The README's links and images point at files that are in git (a fresh clone has them)."""

import re
import subprocess

from helpers import ROOT

LINK = re.compile(r"\]\(([^)#\s]+)\)")  # [text](path) and ![alt](path)


def test_every_local_file_the_readme_links_or_shows_is_in_git():
    tracked = set(subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True).stdout.split())
    local = [p for p in LINK.findall((ROOT / "README.md").read_text()) if "://" not in p]
    assert local, "the README links no local file: the pattern is wrong"
    missing = [p for p in local if p not in tracked]
    assert not missing, f"linked from README.md but not in git: {missing}"


def test_citation_file_is_valid_citation_file_format():
    """CITATION.cff against the Citation File Format 1.2.0 JSON Schema (tests/data), and in
    step with pyproject's version and license."""
    import hashlib
    import json
    import tomllib

    import jsonschema
    import yaml

    path = ROOT / "tests/data/citation-file-format-1.2.0.schema.json"
    digest = "0b8d22140da702d766df318dcff3a91af2f39521298dcf36d76315fd99cc169b"
    assert hashlib.sha256(path.read_bytes()).hexdigest() == digest, "the schema is not the published file"
    schema = json.loads(path.read_text())
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    jsonschema.Draft7Validator(schema, format_checker=jsonschema.FormatChecker()).validate(cff)
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert cff["version"] == project["version"] and cff["license"] == project["license"]["text"]
    assert "MIT License" in (ROOT / "LICENSE").read_text()


def test_every_package_the_code_imports_is_a_declared_dependency():
    """pyproject's dependencies (with its extras: workflow, gym) name every third-party
    package that src/tdcbim imports."""
    import ast
    import sys
    import tomllib

    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    declared = {re.split(r"[<>=\[ ]", d)[0].lower() for d in project["dependencies"]}
    for extra in project["optional-dependencies"].values():
        declared |= {re.split(r"[<>=\[ ]", d)[0].lower() for d in extra}
    imported = set()
    for path in (ROOT / "src/tdcbim").rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                imported |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                imported.add(node.module.split(".")[0])
    third_party = imported - set(sys.stdlib_module_names) - {"tdcbim", "__future__"}
    distribution = {"yaml": "pyyaml"}
    missing = sorted(distribution.get(m, m) for m in third_party if distribution.get(m, m) not in declared)
    assert third_party and not missing, f"imported but not in pyproject's dependencies: {missing}"

"""The documentation: its links point at files in git (a fresh clone has them), the
command-line reference is the parser's, and the site builds without a warning."""

import importlib.util
import posixpath
import re
import subprocess
import sys

from helpers import ROOT, third_party_imports

LINK = re.compile(r"\]\(([^)#\s]+)[^)]*\)")  # [text](path) and ![alt](path), up to an anchor
PAGES = ["README.md", "CHANGELOG.md", *sorted(f"docs/{p.name}" for p in (ROOT / "docs").glob("*.md"))]

spec = importlib.util.spec_from_file_location("cli_reference", ROOT / "tools/cli_reference.py")
cli_reference = importlib.util.module_from_spec(spec)
spec.loader.exec_module(cli_reference)


def _tracked() -> set[str]:
    return set(subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True).stdout.split())


def test_every_local_file_the_pages_link_or_show_is_in_git():
    """README.md, CHANGELOG.md and docs/*.md: each local link, resolved from its page's
    folder, is a tracked file."""
    tracked, missing, links = _tracked(), [], 0
    for page in PAGES:
        for target in LINK.findall((ROOT / page).read_text()):
            if "://" in target:
                continue
            links += 1
            path = posixpath.normpath(posixpath.join(posixpath.dirname(page), target))
            if path not in tracked:
                missing.append(f"{page} -> {target}")
    assert links > 50, "the pages link few local files: the pattern is wrong"
    assert not missing, f"linked but not in git: {missing}"


def test_the_readme_is_a_front_page():
    """At most 150 lines and 15 KB (the manual is in docs/)."""
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) <= 150 and len(text.encode()) <= 15_000


def test_the_command_line_reference_is_the_parsers():
    """docs/cli.md is what tools/cli_reference.py makes from tdcbim.cli.build_parser()."""
    page = (ROOT / "docs/cli.md").read_text()
    assert page == cli_reference.render(), "docs/cli.md is stale: python tools/cli_reference.py > docs/cli.md"
    for command in ("life", "evolve", "learn", "trace", "aggregate", "summarize", "audit"):
        assert f"## `tdcbim {command}`" in page


def test_the_site_builds_strictly_with_the_figures_and_without_the_logs(tmp_path):
    """mkdocs build --strict (mkdocs.yml): no warning (a broken link or anchor is one);
    the README is the home page, the figures are in, the MCAP logs are not."""
    site = tmp_path / "site"
    out = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(site)],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr[-3000:]
    assert "Does it reproduce?" in (site / "index.html").read_text()
    for figure in ("results/paper/fig3a.png", "results/paper/fig3b.png", "results/paper/fig4.png"):
        assert (site / figure).is_file(), figure
    assert (site / "cli/index.html").is_file() and (site / "config/index.html").is_file()
    assert not list(site.rglob("*.mcap")), "MCAP logs in the site"
    missing = re.findall(r'(?:href|src)="/(?!tdcbim/)[^"]*"', (site / "404.html").read_text())
    assert not missing, f"the 404 page links from the server's root: {missing[:3]}"  # site_url's path


def test_citation_file_is_valid_citation_file_format():
    """CITATION.cff against the Citation File Format 1.2.0 JSON Schema (tests/data), and in
    step with pyproject's version, license, authors and keywords."""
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
    assert cff["version"] == project["version"] and cff["license"] == project["license"]
    assert [a["name"] for a in cff["authors"]] == [a["name"] for a in project["authors"]]
    assert cff["keywords"] == project["keywords"]
    assert cff["repository-code"].startswith("https://") and str(cff["date-released"]) >= "2026-12-16"
    assert re.fullmatch(r"\d{4}-\d{2}-\d{2}", cff["date-released"]), "date-released: a quoted YYYY-MM-DD"
    assert "MIT License" in (ROOT / "LICENSE").read_text()


def test_every_package_the_code_imports_is_a_declared_dependency():
    """pyproject's dependencies name every third-party package that src/tdcbim imports,
    but env.py's (the gym extra) and baselines.py's (the baselines extra), each in its
    extra: so `pip install .` gives every command."""
    import tomllib

    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]

    def names(requirements):
        return {re.split(r"[<>=\[ ;]", d)[0].lower() for d in requirements}

    core, extras = names(project["dependencies"]), project["optional-dependencies"]
    extra_of = {"env.py": names(extras["gym"]), "baselines.py": names(extras["baselines"])}
    distribution = {"yaml": "pyyaml", "stable_baselines3": "stable-baselines3"}
    imports = third_party_imports()
    assert {"numpy", "pandas", "mcap", "gymnasium"} <= set(imports), "the imports were not found: the scan is wrong"
    missing = sorted(
        f"{distribution.get(module, module)} ({', '.join(sorted(files))})"
        for module, files in imports.items()
        if distribution.get(module, module) not in core
        and not (files <= set(extra_of) and all(distribution.get(module, module) in extra_of[f] for f in files))
    )
    assert not missing, f"imported but not in pyproject's dependencies (or the module's extra): {missing}"


def _sentences(text: str) -> list[int]:
    """Words per sentence of a page's prose: code, tables and headings left out, a list
    item counted as a sentence of its own."""
    prose, fenced = [], False
    for line in text.splitlines():
        fenced ^= line.lstrip().startswith("```")
        skip = fenced or line.lstrip().startswith(("```", "|", "#", "<!--", "!["))
        prose.append("" if skip else line)
    words = []
    for part in re.split(r"\n\s*\n|\n\s*(?:[-*]|\d+\.) ", "\n".join(prose)):
        part = re.sub(r"\]\([^)]*\)", "]", re.sub(r"`[^`]*`", "CODE", " ".join(part.split())))
        part = re.sub(r"\b(e\.g|i\.e|vs|eq|eqs)\.", r"\1", part)
        for sentence in re.split(r"(?<=[.!?])\s+(?=[A-Z*(\[`\"])", part):
            if n := len(re.findall(r"[A-Za-z0-9][\w'./-]*", sentence)):
                words.append(n)
    return words


def test_the_sentences_are_short():
    """STYLE.md 14: at most ~25 words a sentence, so each page averages at most 20 and
    none runs past 45 (the generated config/README.md and docs/cli.md aside)."""
    for page in [p for p in PAGES if p != "docs/cli.md"]:
        words = _sentences((ROOT / page).read_text())
        assert words, f"{page}: no prose found: the pattern is wrong"
        assert sum(words) / len(words) <= 20, f"{page}: {sum(words) / len(words):.1f} words a sentence"
        assert max(words) <= 45, f"{page}: a sentence of {max(words)} words"


def test_layout_lists_every_module_once():
    """docs/layout.md's table names every module of src/tdcbim (but the packages'
    __init__.py) once, and no module that is not there."""
    package = ROOT / "src/tdcbim"
    modules = sorted(str(p.relative_to(package)) for p in package.rglob("*.py") if p.name != "__init__.py")
    listed = re.findall(r"^\| `([\w/]+\.py)` \|", (ROOT / "docs/layout.md").read_text(), re.M)
    assert sorted(listed) == sorted(set(listed)), "a module listed twice"
    assert sorted(set(listed) - {"cli/__init__.py"}) == modules

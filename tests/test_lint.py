"""Lint, format and layering are kept by tools: the pre-commit hooks pass on the tracked
files, the layering contract refuses an import that runs up a layer, and every import
inside a function says why it is there."""

import ast
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BIN = str(Path(sys.executable).parent)  # ruff, lint-imports, snakefmt, pre-commit


def _env(**extra):
    return {**os.environ, "PATH": BIN + os.pathsep + os.environ.get("PATH", ""), **extra}


@pytest.mark.slow
def test_pre_commit_hooks_pass(tmp_path):
    """ruff check, ruff format --check, lint-imports and snakefmt --check, as pre-commit runs them."""
    out = subprocess.run(
        [sys.executable, "-m", "pre_commit", "run", "--all-files", "--show-diff-on-failure"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env=_env(PRE_COMMIT_HOME=str(tmp_path / "cache")),
    )
    assert out.returncode == 0, out.stdout + out.stderr


@pytest.mark.slow
@pytest.mark.parametrize(
    "module, imports",
    [
        ("model/arena.py", "tdcbim.data.files"),  # across independent layers
        ("analysis/stats.py", "tdcbim.model.arena"),  # the analysis never runs the model
        ("config.py", "tdcbim.model.arena"),  # up a layer
        ("data/audit.py", "tdcbim.data.provenance"),  # up a layer inside data
    ],
)
def test_layering_contracts_refuse_a_forbidden_import(tmp_path, module, imports):
    """An import the contracts forbid makes lint-imports fail, naming it."""
    src = tmp_path / "src"
    shutil.copytree(ROOT / "src/tdcbim", src / "tdcbim", ignore=shutil.ignore_patterns("__pycache__"))
    package, _, name = imports.rpartition(".")
    with open(src / "tdcbim" / module, "a") as f:
        f.write(f"\nfrom {package} import {name}  # noqa: E402, F401\n")
    shutil.copy(ROOT / "pyproject.toml", tmp_path)
    out = subprocess.run(
        [str(Path(BIN) / "lint-imports")], cwd=tmp_path, capture_output=True, text=True, env=_env(PYTHONPATH=str(src))
    )
    assert out.returncode == 1, out.stdout + out.stderr
    importer = "tdcbim." + module.removesuffix(".py").replace("/", ".")
    assert f"{importer} -> {imports}" in out.stdout, out.stdout


def test_every_import_inside_a_function_says_why():
    """An import inside a function carries a comment, on its line or above its block of
    imports, giving its reason (a heavy library loaded lazily, an optional extra, numba's
    cache, what must stay out of a start-up); else it belongs at the module's top."""
    bare = []
    for path in sorted((ROOT / "src/tdcbim").rglob("*.py")):
        name = path.relative_to(ROOT / "src/tdcbim").as_posix()
        lines = path.read_text().splitlines()
        for fn in ast.walk(ast.parse("\n".join(lines))):
            if not isinstance(fn, ast.FunctionDef | ast.AsyncFunctionDef):
                continue
            imports = [n for n in ast.walk(fn) if isinstance(n, ast.Import | ast.ImportFrom)]
            import_lines = {i for n in imports for i in range(n.lineno, n.end_lineno + 1)}
            for node in imports:
                if any("#" in lines[i - 1] for i in range(node.lineno, node.end_lineno + 1)):
                    continue
                above = node.lineno - 1
                while above in import_lines:  # up through the block of imports it is in
                    above -= 1
                if not lines[above - 1].strip().startswith("#"):
                    bare.append(f"{name}:{node.lineno}: {lines[node.lineno - 1].strip()}")
    assert not bare, "imports inside functions with no reason given:\n" + "\n".join(bare)

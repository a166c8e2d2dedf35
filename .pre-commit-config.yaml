# Hooks run by `pre-commit run --all-files` (and on commit after `pre-commit install`).
# Local hooks: they run the tools pinned in environment.lock from the active environment,
# so nothing is downloaded. The test suite runs the same checks (tests/test_lint.py).
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: ruff check
        language: system
        types_or: [python, pyi]
      - id: ruff-format
        name: ruff format --check
        entry: ruff format --check
        language: system
        types_or: [python, pyi]
      - id: lint-imports
        name: lint-imports (the layering contract in pyproject.toml)
        entry: lint-imports
        language: system
        pass_filenames: false
        always_run: true
      - id: snakefmt
        name: snakefmt --check
        entry: snakefmt --check
        language: system
        files: (^Snakefile$|^workflow/Snakefile$|\.smk$)

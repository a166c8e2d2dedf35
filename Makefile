# Two commands do everything on a fresh machine (Python 3.11 on PATH):
#   make run    set up .venv from environment.lock and run the workflow (snakemake --cores 2)
#   make test   set up .venv from environment.lock and run the test suite (on two cores: pytest -n 2)
#   make lint   ruff check, ruff format --check, lint-imports, snakefmt --check and snakemake --lint,
#               stopping at the first that fails (CI's first stage; .ci/run runs it, then make test)
#   make quick  the tests not marked slow, on two cores (pytest -n 2 -m "not slow"): the edit loop
#   make publish  run the workflow, then publish its logs, claims and figures to docs/results/default/
#   make setup-baselines  add the baselines extra (PPO: stable-baselines3, torch's CPU build) to .venv
#   make baselines  then run the workflow's baselines target (docs/baselines.md: its cost)
PYTHON ?= python3.11
VENV   := .venv
BIN    := $(VENV)/bin

.PHONY: run test lint quick bench setup setup-baselines baselines clean publish

$(BIN)/tdcbim: environment.lock pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --require-hashes -r environment.lock
	$(BIN)/python -m pip install --quiet --no-deps --no-build-isolation -e .
	touch $@

setup: $(BIN)/tdcbim

# the baselines extra from its own lock (environment.lock's pins, plus stable-baselines3 and torch)
$(VENV)/.baselines: $(BIN)/tdcbim environment-baselines.lock
	$(BIN)/python -m pip install --quiet --require-hashes -r environment-baselines.lock
	touch $@

setup-baselines: $(VENV)/.baselines

baselines: setup-baselines
	$(BIN)/snakemake --cores 2 baselines

run: setup
	$(BIN)/snakemake --cores 2

test: setup
	$(BIN)/python -m pytest -q -n 2

# what the pre-commit hooks and tests/test_lint.py check, and the workflow's lint through both Snakefiles
lint: setup
	$(BIN)/ruff check src tests tools
	$(BIN)/ruff format --check src tests tools
	$(BIN)/lint-imports
	$(BIN)/snakefmt --check workflow Snakefile
	$(BIN)/snakemake --lint
	$(BIN)/snakemake --lint -s workflow/Snakefile

# the tests that start no workflow or process of their own (the `slow` mark, pyproject.toml)
quick: setup
	$(BIN)/python -m pytest -q -n 2 -m "not slow"

publish: run
	$(BIN)/python tools/publish.py docs/results/default

bench: setup
	$(BIN)/tdcbim bench --json

clean:
	rm -rf $(VENV) .pytest_cache

# Quick start: `make demo` (set up and run the descent and pointing presets), `make test` (set up and test).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
#: the package and what it needs to run (make demo)
RUN_STAMP := $(VENV)/.installed-run
#: the package with the test tools (make test)
STAMP := $(VENV)/.installed

.PHONY: demo test lint bench clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip

$(RUN_STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/pip install --quiet -e .
	touch $(RUN_STAMP)

$(STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/pip install --quiet -e ".[test]"
	touch $(RUN_STAMP) $(STAMP)

# `warmup` compiles the numeric core once, with a message, so that no run waits silently
demo: $(RUN_STAMP)
	$(BIN)/flighttrain warmup
	$(BIN)/flighttrain run descent-fast -o out/descent-fast --overwrite --report
	$(BIN)/flighttrain run descent-slow -o out/descent-slow --overwrite --report
	$(BIN)/flighttrain compare out/descent-fast out/descent-slow -o out/compare --overwrite
	$(BIN)/flighttrain run pointing-gust -o out/pointing-gust --overwrite --report

lint: $(STAMP)
	$(BIN)/ruff check src tests bench studies
	$(BIN)/ruff format --check src tests bench studies
	$(BIN)/mypy

# two workers (the machine's two cores), each taking whole files: the suite in about
# 10 minutes instead of 19 on a fresh checkout (Numba compiling the core included)
test: lint
	$(BIN)/pytest -n 2 --dist loadfile

bench: $(STAMP)
	$(BIN)/pip install --quiet -e ".[test,bench]"
	$(BIN)/python bench/suite.py

clean:
	rm -rf $(VENV) out

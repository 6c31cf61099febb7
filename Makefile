# pdlsym -- two commands do everything on a fresh machine: `make run` and `make test`.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp

.PHONY: run test test-fast generate check-generated lint typecheck format bench check-wheel check-floors clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[all,test]'
	touch $(STAMP)

run: $(STAMP)  ## reproduce the paper's results into out/
	$(BIN)/pdlsym reproduce --out out

test: $(STAMP) check-generated  ## set up and pass the tests
	$(BIN)/python -m pytest -q

test-fast: $(STAMP)  ## runtime and generated-code tests, no symbolic derivation (< 60 s)
	$(BIN)/python -m pytest -q -m "not slow"

generate: $(STAMP)  ## regenerate generated/ from the derivation
	$(BIN)/pdlsym generate

check-generated: $(STAMP)  ## fail with a diff when generated/ is stale
	$(BIN)/pdlsym generate --check

lint: $(STAMP) typecheck
	$(BIN)/ruff check src derivation audit tests bench
	$(BIN)/ruff format --check src derivation audit tests bench

typecheck: $(STAMP)  ## mypy (configuration and per-module overrides in pyproject.toml)
	$(BIN)/mypy

format: $(STAMP)
	$(BIN)/ruff format src derivation audit tests bench

bench: $(STAMP)
	$(BIN)/python bench/run.py

check-wheel: $(STAMP)  ## build the wheel, install it into a fresh venv outside the checkout, run it
	PYTHON=$(PYTHON) .ci/check-wheel

check-floors:  ## the lowest declared versions (.ci/floors.txt) install together and pass test-fast
	PYTHON=$(PYTHON) .ci/check-floors

clean:
	rm -rf $(VENV) out .cache .pytest_cache dist build

# pdlsym -- two commands do everything on a fresh machine: `make run` and `make test`.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp

.PHONY: run test test-fast generate check-generated lint format bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[test,sweep]'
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

lint: $(STAMP)
	$(BIN)/ruff check src derivation audit tests bench
	$(BIN)/ruff format --check src derivation audit tests bench

format: $(STAMP)
	$(BIN)/ruff format src derivation audit tests bench

bench: $(STAMP)
	$(BIN)/python bench/run.py

clean:
	rm -rf $(VENV) out .cache .pytest_cache

# pdlsym -- two commands do everything on a fresh machine: `make run` and `make test`.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp
# pytest-xdist workers: the cores, at most 4; --dist loadgroup keeps the tests sharing an expensive
# fixture (a derivation, the audit, render_all) on one worker (tests/conftest.py: xdist_group)
TEST_JOBS ?= $(shell n=$$(nproc 2>/dev/null || echo 2); [ $$n -gt 4 ] && n=4; echo $$n)

.PHONY: run test test-fast test-long bench-smoke generate check-generated fingerprints browser docs docs-check lint typecheck format bench check-wheel check-floors clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[all,test]'
	touch $(STAMP)

run: $(STAMP)  ## reproduce the paper's results into out/
	$(BIN)/pdlsym reproduce --out out

# generated/ is checked inside the suite, against a fresh render (test_codegen.py): a
# check-generated first would render every spec once more on a cold cache
test: $(STAMP) browser  ## set up and pass the tests (the benchmark smoke test: make bench-smoke)
	$(BIN)/python -m pytest -q -n $(TEST_JOBS) --dist loadgroup -m "not bench and not long"

test-long: $(STAMP)  ## the dense accuracy maps beyond their representative cases (CI runs it)
	$(BIN)/python -m pytest -q -n $(TEST_JOBS) --dist loadgroup -m long

bench-smoke: $(STAMP)  ## every section of bench/run.py --quick runs and reports finite figures
	$(BIN)/python -m pytest -q -m bench tests/test_bench_smoke.py

test-fast: $(STAMP)  ## runtime and generated-code tests, no symbolic derivation (~80 s on 2 cores)
	$(BIN)/python -m pytest -q -n $(TEST_JOBS) --dist loadgroup -m "not slow and not bench and not long"

generate: $(STAMP)  ## regenerate generated/ from the derivation
	$(BIN)/pdlsym generate

check-generated: $(STAMP)  ## fail with a diff when generated/ is stale
	$(BIN)/pdlsym generate --check

fingerprints: $(STAMP)  ## rewrite tests/fingerprints/<spec>.json from the derivation (on request only)
	$(BIN)/python -m pdlsym_derivation.fingerprints --update tests/fingerprints

# Debian's Chromium for the derivation.html render check; never fails (the check skips without it)
browser:
	@if command -v chromium >/dev/null 2>&1; then :; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1 && \
	  { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium; } >/dev/null 2>&1; \
	  then echo "browser: installed $$(chromium --version 2>/dev/null)"; \
	else echo "browser: no Chromium could be installed; the derivation.html render check will be skipped"; fi

DOCS_STAMP := $(VENV)/.docs-stamp
$(DOCS_STAMP): $(STAMP)
	$(BIN)/python -m pip install -q -e '.[all,docs]'
	touch $(DOCS_STAMP)

docs: $(DOCS_STAMP)  ## the documentation site (Sphinx, numpydoc API pages) into build/docs/index.html
	$(BIN)/sphinx-build -q -W --keep-going -b html docs build/docs
	@echo "docs: build/docs/index.html"

docs-check: $(STAMP) browser  ## build derivation.md/.html and check the HTML in headless Chromium
	$(BIN)/python -m pytest -q tests/test_derivation_document.py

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

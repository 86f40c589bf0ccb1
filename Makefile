# The two commands of the README: `make demo` (the main job) and `make test`.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: test test-fast demo setup lint bench clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	@command -v dot >/dev/null 2>&1 || ./scripts/install-graphviz.sh || echo "graphviz 'dot' unavailable: tree pictures fall back to .dot files"
	touch $(STAMP)

setup: $(STAMP)

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks
	$(BIN)/ruff format --check src tests benchmarks
	$(BIN)/mypy src
	$(BIN)/lint-imports

test: $(STAMP) lint
	$(BIN)/pytest -n 2 tests

# the edit loop: everything but the tests marked slow (make test runs them all)
test-fast: $(STAMP)
	$(BIN)/pytest -n 2 -m "not slow" tests

demo: $(STAMP)
	$(BIN)/motiontree demo --out out/demo

bench: $(STAMP)
	for b in tick mg sim check piston faults; do \
	  test ! -f benchmarks/$$b.py || $(BIN)/python benchmarks/$$b.py || exit 1; \
	done

clean:
	rm -rf $(VENV) out .pytest_cache .mypy_cache .ruff_cache

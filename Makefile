# The two commands of the README: `make demo` (the main job) and `make test`.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: test test-fast demo setup lint bench clean

# the compiled 1 kHz path is built by the install: a changed C source reinstalls too
$(STAMP): pyproject.toml src/motiontree/runtime/compiled/_kernels.c
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	@command -v dot >/dev/null 2>&1 || ./scripts/install-graphviz.sh || echo "graphviz 'dot' unavailable: tree pictures fall back to .dot files"
	@./scripts/install-chromium.sh || echo "chromium / chromium-driver unavailable (not root, or no apt): the monitor's browser test will SKIP, saying so"
	touch $(STAMP)

setup: $(STAMP)

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks scripts
	$(BIN)/ruff format --check src tests benchmarks scripts
	$(BIN)/mypy src scripts
	$(BIN)/lint-imports

test: $(STAMP) lint
	$(BIN)/pytest -n 2 tests

# the edit loop: everything but the tests marked slow (make test runs them all)
test-fast: $(STAMP)
	$(BIN)/pytest -n 2 -m "not slow" tests

demo: $(STAMP)
	$(BIN)/motiontree demo --out out/demo

bench: $(STAMP)
	for b in tick loaders mg sim check piston faults monitor btcpp_corpus; do \
	  test ! -f benchmarks/$$b.py || $(BIN)/python benchmarks/$$b.py || exit 1; \
	done

clean:
	rm -rf $(VENV) out .pytest_cache .mypy_cache .ruff_cache

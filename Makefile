# The two commands of the README: `make demo` and `make test`. Both set everything up
# from nothing (a fresh clone on a fresh machine): the virtual environment and the
# package (`make demo`), and for `make test` its test dependencies too (the browser
# driver, the notebook runner, the FMU tools: a demo does not wait for them).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
TEST_STAMP := $(VENV)/.installed-test
export MPLBACKEND := Agg
export MPLCONFIGDIR := $(CURDIR)/.cache/matplotlib
# numba's compiled kernels: the one per-user cache of the package and the command
# (webline.cache.numba_cache_dir, ~/.cache/webline/numba), or NUMBA_CACHE_DIR if set;
# only the tests keep a cache of their own in this checkout (docs/development.md).
test test-quick: export NUMBA_CACHE_DIR ?= $(CURDIR)/.cache/numba

.PHONY: demo test test-quick bench install clean browser

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e .
	mkdir -p .cache/matplotlib
	touch $(STAMP)

$(TEST_STAMP): $(STAMP)
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(TEST_STAMP)

install: $(TEST_STAMP)

demo: $(STAMP)
	$(BIN)/webline run examples/ewl/startup.toml -o out/ewl-startup --overwrite  # a demo replaces its last results

test: $(TEST_STAMP)
	$(BIN)/python -m pytest

# the quick tier: everything but the tests marked slow
test-quick: $(TEST_STAMP)
	$(BIN)/python -m pytest -m 'not slow'

# the headless browser of the report test (tests/test_report_browser.py): Debian's chromium,
# driven by playwright without a browser download of its own; as root, or through sudo
browser:
	@command -v chromium >/dev/null 2>&1 || { command -v apt-get >/dev/null 2>&1 && \
	  $$( [ "$$(id -u)" = 0 ] || echo sudo -n ) env DEBIAN_FRONTEND=noninteractive sh -c 'apt-get update -qq && apt-get install -y -qq chromium'; }

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_engine.py

clean:
	rm -rf $(VENV) .cache out build src/*.egg-info

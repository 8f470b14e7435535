# ttcbench: `make demo` sets up .venv, installs the core and every plugin, runs the paper replica
# and the real suites into out/ (a few minutes); `make results` runs every suite into results/,
# the committed reference; `make test` installs what it needs, then lints, type-checks, builds
# the docs and runs the tests; `make docs` builds the documentation into build/site/.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
PLUGINS := $(wildcard plugins/*/pyproject.toml)
PLUGIN_DIRS := $(patsubst %/pyproject.toml,%,$(PLUGINS))
STAMP  := $(VENV)/.installed

CORE_VENV := .venv-core

.PHONY: install demo results tune-results test test-core checks lint typecheck docs screenshot clean dist \
	fuzz

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

# the distributions' names before they became robot-ttcbench*: an older .venv drops them, or
# every plugin would be registered twice
LEGACY_DISTS := ttcbench ttcbench-arima ttcbench-kalman ttcbench-policies ttcbench-recorded \
	ttcbench-segmenters ttcbench-sysid

$(STAMP): $(BIN)/python pyproject.toml $(PLUGINS)
	@$(BIN)/pip uninstall --quiet --yes $(LEGACY_DISTS) >/dev/null 2>&1 || true
	$(BIN)/pip install --quiet -e ".[dev]" $(addprefix -e ,$(PLUGIN_DIRS))
	touch $(STAMP)

install: $(STAMP)

KITTI_DRIVES := kitti-2011_09_26_drive_0001 kitti-2011_09_26_drive_0005
DATA ?= $(if $(TTCBENCH_DATA),$(TTCBENCH_DATA),../shared/data)
KITTI_SAMPLE := $(DATA)/real/kitti_sfnd/2011_09_26/2011_09_26_drive_0000_sync

# `make demo` writes into out/ (not versioned), so that running it leaves the tree as it was:
# the paper replica, the real spray can and the real KITTI drive (where the data is found)
DEMO_OUT ?= out
TTC := $(BIN)/ttcbench

demo: install
	$(TTC) run configs/paper.yaml --out $(DEMO_OUT)/paper
	@if [ -f "$(DATA)/real/byu_can/gt.csv" ]; then \
		$(TTC) run configs/real.yaml --out $(DEMO_OUT)/real; \
	else echo "skipping configs/real.yaml: no real data under $(DATA) (set TTCBENCH_DATA)"; fi
	@if [ -d "$(KITTI_SAMPLE)" ]; then \
		$(TTC) run configs/kitti-sample.yaml --out $(DEMO_OUT)/kitti-sample; \
	else echo "skipping configs/kitti-sample.yaml: no KITTI sample under $(DATA)/real"; fi

# every suite into results/ (the committed reference): the demo's, the quick start, the hard
# cases, the degraded renders, the KITTI replay, the recommendation over them, then the docs'
# screenshot of report.html
RESULTS ?= results
results:
	$(MAKE) demo DEMO_OUT=$(RESULTS)
	$(TTC) run configs/quick.yaml --out $(RESULTS)/quick --quiet
	$(TTC) synth configs/quick.yaml --sequence red-cylinder-s2 --video $(RESULTS)/media/red-cylinder.mp4
	$(TTC) run configs/hard.yaml --out $(RESULTS)/hard --quiet
	$(TTC) run configs/real-camera.yaml --out $(RESULTS)/real-camera --quiet
	$(TTC) run configs/short.yaml --out $(RESULTS)/short --quiet
	@if [ -d "$(KITTI_SAMPLE)" ]; then \
		$(BIN)/python -m ttcbench_recorded.profile "$(KITTI_SAMPLE)" \
			"$$($(BIN)/python -c 'from ttcbench._paths import data_cache_dir as d; print(d())')/profiles/kitti-sfnd.csv" && \
		$(TTC) run configs/kitti-replay.yaml --out $(RESULTS)/kitti-replay --quiet && \
		$(TTC) run configs/kitti-rates.yaml --out $(RESULTS)/kitti-rates --quiet; \
	else echo "skipping configs/kitti-replay.yaml: no KITTI sample under $(DATA)/real"; fi
	$(TTC) recommend $(RESULTS)/paper $(RESULTS)/hard $(RESULTS)/real-camera $(RESULTS)/short \
		$(if $(wildcard $(KITTI_SAMPLE)),$(RESULTS)/kitti-sample) --out $(RESULTS)/recommendation.md
	$(MAKE) tune-results
	$(TTC) bench --out $(RESULTS)/bench
	@if $(TTC) data path $(KITTI_DRIVES) >/dev/null 2>&1; then \
		$(TTC) run configs/kitti.yaml --out $(RESULTS)/kitti --quiet; \
	else echo "skipping configs/kitti.yaml: fetch the drives with: $(TTC) data fetch $(KITTI_DRIVES)"; fi
	$(MAKE) screenshot

# the tuning protocol on the shipped suites' dev splits (docs/protocol.md), and the interval
# calibration the built-in models' defaults come from (their dev cells only)
TUNE_TRIALS ?= 10
tune-results:
	rm -rf $(RESULTS)/tune  # a tune resumes its studies: the reference ones start afresh
	$(TTC) tune configs/quick.yaml --trials 20 --out $(RESULTS)/tune/quick
	$(TTC) tune configs/short.yaml --trials $(TUNE_TRIALS) --out $(RESULTS)/tune/short
	$(TTC) tune configs/real-camera.yaml --trials $(TUNE_TRIALS) --out $(RESULTS)/tune/real-camera
	$(TTC) calibrate $(RESULTS)/hard $(RESULTS)/real-camera $(RESULTS)/short \
		$(if $(wildcard $(KITTI_SAMPLE)),$(RESULTS)/kitti-sample) \
		$(if $(wildcard $(DATA)/real/byu_can/gt.csv),$(RESULTS)/real) \
		--out $(RESULTS)/calibration.yaml

# the first screen of the paper suite's report.html, for the README (needs Chromium)
CHROMIUM ?= chromium
screenshot:
	$(CHROMIUM) --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1280,1000 \
		--screenshot=docs/images/report.png "file://$(abspath $(RESULTS)/paper/report.html)"

# the documentation: its result tables are read from results/ at build time
docs: install
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict --quiet

# sdists and wheels of the core and every plugin in dist/, checked as PyPI would
dist: install
	rm -rf dist
	$(BIN)/python -m build --sdist --wheel --outdir dist .
	for d in $(PLUGIN_DIRS); do $(BIN)/python -m build --sdist --wheel --outdir dist $$d || exit 1; done
	$(BIN)/twine check --strict dist/*

lint: install
	$(BIN)/ruff check ttcbench plugins tests
	$(BIN)/lint-imports --no-cache

typecheck: install
	$(BIN)/mypy

# the suites run on TEST_WORKERS processes (pytest-xdist), a test file to a process. The
# property tests draw their examples from one seed, so a gate passes or fails on the code, not
# on the draw; `make fuzz` draws them afresh.
TEST_WORKERS ?= 2
HYPOTHESIS_SEED ?= 0
PYTEST_PAR := -n $(TEST_WORKERS) --dist loadfile --hypothesis-seed=$(HYPOTHESIS_SEED)
FUZZ_RUNS ?= 10

# the core's tests run once, in the core's own environment (test-core: the reference plugins
# only); the full environment runs the built-in plugins' tests, the integration tests and the
# core tests that need the built-ins (the README's commands, a selection and a policy of them)
# The longest files come first: pytest-xdist hands out files in the order given, and the
# README's commands and the wheels' venv (over a minute each) would otherwise start last and
# leave the other worker idle at the end.
FULL_TESTS := tests/test_readme.py tests/test_dist.py plugins tests/integration \
	tests/test_select.py tests/test_runner.py
CORE_FIRST := tests/test_tune.py tests/test_processes.py tests/test_interrupt.py \
	tests/test_boards.py tests/test_hostile.py

# the checks and the core's environment are built side by side (the installs wait on the
# network, mypy on one core), then the two suites run one after the other. The sources are
# compiled once first: where PYTHONDONTWRITEBYTECODE is set, every command a test starts would
# otherwise compile the whole package again
test:
	$(MAKE) --no-print-directory -j2 --output-sync=target checks $(CORE_VENV)/.installed
	$(BIN)/python -m compileall -q -j0 ttcbench $(PLUGIN_DIRS) tests >/dev/null
	$(MAKE) --no-print-directory test-core
	$(BIN)/python -m pytest -q $(PYTEST_PAR) $(FULL_TESTS)

checks: lint typecheck docs

# the core's tests again, in an environment without the built-in plugin distributions
$(CORE_VENV)/.installed: pyproject.toml
	$(PYTHON) -m venv $(CORE_VENV)
	$(CORE_VENV)/bin/python -m pip install --quiet --upgrade pip
	@$(CORE_VENV)/bin/pip uninstall --quiet --yes $(LEGACY_DISTS) >/dev/null 2>&1 || true
	$(CORE_VENV)/bin/pip install --quiet -e ".[testing]" "setuptools>=77" "pytest-xdist>=3.5,<4"
	touch $@

test-core: $(CORE_VENV)/.installed
	$(CORE_VENV)/bin/python -m pytest -q $(PYTEST_PAR) -p no:cacheprovider $(CORE_FIRST) tests \
		--ignore=tests/integration \
		--ignore=tests/test_dist.py

# the property tests (hypothesis, and the conformance kit's random streams) FUZZ_RUNS times,
# each from a fresh random seed
fuzz: install
	for i in $$(seq $(FUZZ_RUNS)); do \
		$(BIN)/python -m pytest -q -n $(TEST_WORKERS) --dist loadfile -p no:cacheprovider \
			$$(grep -l -E "hypothesis|ttcbench.testing" tests/*.py plugins/*/tests/*.py) \
			|| exit 1; done

clean:
	rm -rf $(VENV) $(CORE_VENV) .pytest_cache .mypy_cache .ruff_cache

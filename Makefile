# robcutt workspace. The two commands of the README:
#   make run    set up everything, then run the paper's N = 1 experiment
#   make test   set up everything, then the linters (make lint) and the whole test suite
# and, while developing:
#   make lint       `colcon test` of the five packages (ament_flake8, ament_pep257), then
#                   the same two linters, with the packages' configuration, on tests/
#   make test-fast  the suite without the graph and slow tiers (under a minute)
# Set-up is incremental: the virtual environment is rebuilt only when requirements.txt
# or the wheel repair changes, the workspace only when a package source changes.
SHELL := /bin/bash
.ONESHELL:
.SHELLFLAGS := -eu -o pipefail -c

PYTHON ?= python3
VENV := .venv
VENV_STAMP := $(VENV)/.robcutt-installed
BUILD_STAMP := install/.robcutt-built
PACKAGES := robcutt_msgs robcutt_guidance robcutt_control robcutt_sim robcutt_bringup
SOURCES := $(shell find $(PACKAGES) -type f -not -path '*/__pycache__/*' -not -name '*.pyc')
ENTER := set +u; source tools/env.bash; set -u
PYTEST_ARGS ?= tests
# The tiers make test-fast leaves out (markers of pytest.ini).
FAST_MARKERS ?= not graph and not slow
RUN_ARGS ?=

.PHONY: venv build run lint test test-fast clean

venv: $(VENV_STAMP)
build: $(BUILD_STAMP)

$(VENV_STAMP): requirements.txt tools/fix_wheel_cmake.py
	test -x $(VENV)/bin/python || $(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install --quiet --no-input -r requirements.txt
	# The message wheels' exported CMake files name their build host's include
	# folders; point them at this venv's (idempotent, see the script's docstring).
	$(VENV)/bin/python tools/fix_wheel_cmake.py $(VENV)
	touch $@

$(BUILD_STAMP): $(VENV_STAMP) $(SOURCES)
	set +u; source $(VENV)/bin/activate; set -u
	export AMENT_PREFIX_PATH="$$VIRTUAL_ENV" CMAKE_PREFIX_PATH="$$VIRTUAL_ENV"
	colcon --log-base log build --base-paths $(PACKAGES) --event-handlers console_cohesion- summary+
	touch $@

run: $(BUILD_STAMP)
	tools/main_job.sh $(RUN_ARGS)

# colcon test runs each package's linters; colcon test-result prints every result and
# exits non-zero on a failure. Old results are deleted first, so none is read twice.
# tests/ is no package, so its linters run here, configured as each package's
# test/test_flake8.py (ament's default flake8 config) and test/test_pep257.py run them;
# the listings of checked files are left out. Every linter runs; any finding fails lint.
lint: $(BUILD_STAMP)
	set +u; source $(VENV)/bin/activate; set -u
	export AMENT_PREFIX_PATH="$$VIRTUAL_ENV" CMAKE_PREFIX_PATH="$$VIRTUAL_ENV"
	colcon test-result --test-result-base build --delete-yes >/dev/null
	rc=0
	colcon --log-base log test --base-paths $(PACKAGES) --return-code-on-test-failure \
	    --event-handlers console_cohesion- summary+ || rc=$$?
	colcon test-result --test-result-base build --verbose || rc=1
	echo '--- ament_flake8 tests'
	ament_flake8 tests | sed '/^Checked files:$$/,$$d' || rc=1
	echo '--- ament_pep257 tests'
	ament_pep257 tests --add-ignore D213 --add-select D212 | { grep -v '^checking ' || true; } || rc=1
	exit $$rc

test: lint
	$(ENTER)
	python -m pytest $(PYTEST_ARGS)

test-fast: $(BUILD_STAMP)
	$(ENTER)
	python -m pytest -m "$(FAST_MARKERS)" $(PYTEST_ARGS)

clean:
	rm -rf build install log

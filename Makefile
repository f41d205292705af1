# robcutt workspace. The two commands of the README:
#   make run    set up everything, then run the paper's N = 1 experiment
#   make test   set up everything, then run the whole test suite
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
RUN_ARGS ?=

.PHONY: venv build run test clean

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

test: $(BUILD_STAMP)
	$(ENTER)
	python -m pytest $(PYTEST_ARGS)

clean:
	rm -rf build install log

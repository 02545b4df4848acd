# GOLLUM — `make demo` and `make test` each build .venv by themselves.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
PIP := $(BIN)/pip install -q -c constraints.txt
STAMP := $(VENV)/.installed

.PHONY: demo test test-fast lint bench clean browser ros

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip

$(STAMP): $(BIN)/python pyproject.toml constraints.txt
	$(PIP) -e '.[all]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/gollum demo

# Debian's Chromium for the browser check of report.html (installed when missing, as root)
browser:
	@command -v chromium >/dev/null 2>&1 || { \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	    echo "installing Debian's chromium (apt-get, as root) for the browser test of report.html"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; \
	  else echo "note: install Debian's chromium (apt-get install chromium) for the browser test"; fi; }

# ROS 1 from Debian's packages for the robot bridge (installed when missing, as root)
ROS_PACKAGES := ros-core python3-rospy python3-sensor-msgs python3-std-msgs python3-nav-msgs
ros:
	@{ command -v roscore >/dev/null 2>&1 && [ -d /usr/lib/python3/dist-packages/nav_msgs ]; } || { \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	    echo "installing ROS 1 from Debian (apt-get, as root: $(ROS_PACKAGES)) for the ROS tests"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
	      --no-install-recommends $(ROS_PACKAGES) >/dev/null; \
	  else echo "note: install ROS 1 from Debian (apt-get install $(ROS_PACKAGES)) for the ROS tests"; fi; }

# on every core and one worker more (pytest-xdist): the ROS tests run in real time and mostly
# wait; a file's tests stay on one worker, sharing its roscore, Ray session and finished runs,
# and the longest files start first (tests/conftest.py)
WORKERS := $(shell echo $$(( $$(nproc) + 1 )))
TESTS := $(BIN)/python -m pytest -q -n $(WORKERS) --dist loadfile --no-loadscope-reorder

test: $(STAMP) browser ros
	$(TESTS)

test-fast: $(STAMP)
	$(TESTS) -m "not slow"

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks
	$(BIN)/ruff format --check src tests benchmarks
	$(BIN)/mypy src
	$(BIN)/lint-imports

bench: $(STAMP)
	$(BIN)/python benchmarks/network_step.py --json benchmarks/results/network_step.json
	$(BIN)/python benchmarks/sim_speed.py --json benchmarks/results/sim_speed.json
	$(BIN)/python benchmarks/learn_flat.py --seeds 5 --json benchmarks/results/learn_flat.json
	$(BIN)/python benchmarks/robots.py --seeds 5 --json benchmarks/results/robots.json

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache

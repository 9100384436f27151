# attitude_sim: `make demo` runs the main job, `make test` every test, `make bench` the benchmarks.
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
TEST_STAMP := $(VENV)/.installed-test

.PHONY: all venv test test-fast test-reverse demo bench clean

all: test

# the runtime (make demo, the node): requirements.txt
$(STAMP): requirements.txt setup.py package.xml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.txt
	$(PY) -m pip install --quiet --no-deps -e .
	touch $(STAMP)

# the tests' tools and the campaign extra on top (make test, make test-fast)
$(TEST_STAMP): $(STAMP) requirements-campaign.txt requirements-test.txt
	$(PY) -m pip install --quiet -r requirements-campaign.txt -r requirements-test.txt
	touch $(TEST_STAMP)

venv: $(STAMP)

# every test; the names of the failures at the end (-rfE)
test: $(TEST_STAMP)
	$(PY) -m pytest -q -rfE test examples

# the ROS-free core: no ROS, no outside tools, nothing slow (a test that starts ROS fails here)
test-fast: $(TEST_STAMP)
	ATTITUDE_SIM_TEST_FAST=1 $(PY) -m pytest -q -rfE -m 'not ros and not tools and not slow' test

# the ROS tests once more in reverse order (pytest-reverse): they do not depend on their order
test-reverse: $(TEST_STAMP)
	$(PY) -m pytest -q -rfE --reverse -m 'ros and not tools' test examples

demo: $(STAMP)
	$(PY) -m attitude_sim.demo

BENCH_VENV ?= .venv-bench
BENCH_STAMP := $(BENCH_VENV)/.installed

$(BENCH_STAMP): requirements.txt requirements-campaign.txt bench/requirements.txt setup.py
	$(PYTHON) -m venv $(BENCH_VENV)
	$(BENCH_VENV)/bin/python -m pip install --quiet --upgrade pip
	$(BENCH_VENV)/bin/python -m pip install --quiet -r requirements.txt -r requirements-campaign.txt
	$(BENCH_VENV)/bin/python -m pip install --quiet -r bench/requirements.txt
	$(BENCH_VENV)/bin/python -m pip install --quiet --no-deps bsk==2.12.1
	$(BENCH_VENV)/bin/python -m pip install --quiet --no-deps -e .
	touch $(BENCH_STAMP)

bench: $(BENCH_STAMP)
	$(BENCH_VENV)/bin/python bench/run.py
	$(BENCH_VENV)/bin/python bench/campaign.py
	$(BENCH_VENV)/bin/python bench/environment.py
	$(BENCH_VENV)/bin/python bench/lockstep_shapes.py --markdown bench/RESULTS-lockstep.md

clean:
	rm -rf $(VENV) $(BENCH_VENV) build *.egg-info demo_output .cache

# attitude_sim: `make demo` runs the main job, `make test` every test, `make bench` the benchmarks.
PYTHON ?= python3
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: all venv test test-reverse demo bench clean

all: test

$(STAMP): requirements.txt setup.py package.xml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -r requirements.txt
	$(PY) -m pip install --quiet --no-deps -e .
	touch $(STAMP)

venv: $(STAMP)

test: $(STAMP)
	$(PY) -m pytest -q test examples

# the same suite in reverse order (pytest-reverse): proves the tests do not depend on their order
test-reverse: $(STAMP)
	$(PY) -m pytest -q --reverse test examples

demo: $(STAMP)
	$(PY) -m attitude_sim.demo

BENCH_VENV ?= .venv-bench
BENCH_STAMP := $(BENCH_VENV)/.installed

$(BENCH_STAMP): requirements.txt bench/requirements.txt setup.py
	$(PYTHON) -m venv $(BENCH_VENV)
	$(BENCH_VENV)/bin/python -m pip install --quiet --upgrade pip
	$(BENCH_VENV)/bin/python -m pip install --quiet -r requirements.txt
	$(BENCH_VENV)/bin/python -m pip install --quiet -r bench/requirements.txt
	$(BENCH_VENV)/bin/python -m pip install --quiet --no-deps bsk==2.12.1
	$(BENCH_VENV)/bin/python -m pip install --quiet --no-deps -e .
	touch $(BENCH_STAMP)

bench: $(BENCH_STAMP)
	$(BENCH_VENV)/bin/python bench/run.py
	$(BENCH_VENV)/bin/python bench/campaign.py
	$(BENCH_VENV)/bin/python bench/lockstep_shapes.py --markdown bench/RESULTS-lockstep.md

clean:
	rm -rf $(VENV) $(BENCH_VENV) build *.egg-info demo_output .cache

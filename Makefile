# screwgen: `make` sets up .venv, installs, regenerates generated/ and proves the chapter's claims.
# `make test` runs the tests; `make bench` the benchmarks; `make check` the claims alone.
PY      ?= python3
VENV    := .venv
PYTHON  := $(VENV)/bin/python
STAMP   := $(VENV)/.installed

.PHONY: all setup generate check test bench clean

all: generate check

$(STAMP): pyproject.toml setup.py
	$(PY) -m venv $(VENV)
	$(PYTHON) -m pip install --quiet --upgrade pip
	$(PYTHON) -m pip install --quiet -e '.[test]'
	touch $(STAMP)

setup: $(STAMP)

# Regenerates generated/ and compiles screwgen.numpy's batch loops (numpy/_loops.c) in place.
generate: $(STAMP)
	$(PYTHON) -m screwgen.codegen

check: $(STAMP) generate
	$(PYTHON) -m screwgen.codegen.report --out generated/report

test: $(STAMP)
	$(PYTHON) -m pytest -q

bench: $(STAMP)
	$(PYTHON) -m bench

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache .hypothesis generated/numpy/_loops*.so

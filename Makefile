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

# The peers (SymForce, wrenfold) live in their own venv: SymForce would move screwgen's exact SymPy
# pin. Their C++ needs Eigen's headers (apt-get install -y libeigen3-dev); without them the
# section says so and is skipped.
PEERS := .venv-peers/.installed
$(PEERS):
	($(PY) -m venv .venv-peers && .venv-peers/bin/python -m pip install --quiet symforce==0.12.0 \
	  wrenfold==0.5.3 && touch $(PEERS)) || echo "bench: SymForce/wrenfold not installed; their section is skipped"

bench: $(STAMP) $(PEERS)
	$(PYTHON) -m bench

clean:
	rm -rf $(VENV) .venv-peers build *.egg-info .pytest_cache .hypothesis generated/numpy/_loops*.so

# screwgen: `make` sets up .venv, installs, regenerates generated/ and proves the chapter's claims,
# each step only when its inputs changed. `make test` runs the tests; `make bench` the benchmarks;
# `make check` the proofs alone (always).
PY      ?= python3
VENV    := .venv
PYTHON  := $(VENV)/bin/python
STAMP   := $(VENV)/.installed
# The exact versions make and CI install; pyproject.toml holds the ranges the package accepts.
LOCK    := constraints.txt

.PHONY: all setup generate prove check test bench clean

all: generate prove

$(STAMP): pyproject.toml setup.py $(LOCK)
	@echo "make: creating $(VENV) with $(PY) -m venv"
	$(PY) -m venv $(VENV)
	@echo "make: installing pip, then screwgen (editable) with the test oracles, versions from $(LOCK);"
	@echo "make: about 870 MB (CasADi 277, Pinocchio and its libraries 380, SymPy 86, NumPy 73), a minute or more"
	$(PYTHON) -m pip install --quiet --progress-bar off -c $(LOCK) --upgrade pip
	$(PYTHON) -m pip install --quiet --progress-bar off -c $(LOCK) -e '.[test]'
	touch $(STAMP)
	@echo "make: $(VENV) ready"

setup: $(STAMP)

# Digests of a step's inputs and outputs, kept in .venv (a new venv redoes both steps): a step runs
# only when its digest differs from the one recorded after it last succeeded. Contents, not times,
# so a checkout or a touch that changes nothing costs nothing. The sources are every file of
# derivations/ and codegen/ (Python, templates, the C runtime the NumPy loops include), kernels and
# claims alike, with the lock: the output depends on the versions.
SOURCES    = find derivations codegen -name __pycache__ -prune -o -type f ! -name '*.pyc' -print
GENERATED  = find generated -path generated/report -prune -o -name __pycache__ -prune -o -type f ! -path '*/.build-*' ! -name '.screwgen.lock' -print
REPORT     = find generated/report -type f
digest     = { $(SOURCES); echo $(LOCK); $(1); } | LC_ALL=C sort | tr '\n' '\0' | xargs -0 sha256sum | sha256sum | cut -c1-64
GEN_DIGEST := $(VENV)/.generated.sha256
PROOF_DIGEST := $(VENV)/.proven.sha256

# Regenerates generated/ and compiles screwgen.numpy's batch loops (numpy/_loops.c) in place.
generate: $(STAMP)
	@if [ "$$($(call digest,$(GENERATED)))" = "$$(cat $(GEN_DIGEST) 2>/dev/null)" ]; then \
	  echo "make: generated/ is current (sources and outputs unchanged since the last generation)"; \
	else \
	  echo "$(PYTHON) -m screwgen.codegen" && $(PYTHON) -m screwgen.codegen && \
	  $(call digest,$(GENERATED)) > $(GEN_DIGEST); \
	fi

# Re-proves only when a derivation, a claim or the report changed.
prove: $(STAMP) generate
	@if [ "$$($(call digest,$(REPORT)))" = "$$(cat $(PROOF_DIGEST) 2>/dev/null)" ]; then \
	  echo "make: claims are proven (sources and report unchanged since the last proof; make check re-runs them)"; \
	else \
	  $(MAKE) --no-print-directory check; \
	fi

# The proofs, always, in a process per core, a line per claim: writes generated/report/ (claims.md,
# claims.json, claims.html) when every claim reached its status; otherwise fails and leaves it.
check: $(STAMP)
	$(PYTHON) -m screwgen.codegen.report.claims_report --out generated/report
	@$(call digest,$(REPORT)) > $(PROOF_DIGEST)

# The suite on one process per core, at most 4 (pytest-xdist; each holds SymPy, CasADi and Pinocchio):
# each process takes a contiguous share of the tests in file order and one that runs dry takes over
# part of another's (--dist worksteal), so a file's module fixtures (a robot's generated kernels)
# are mostly built once. `make test TEST_PROCESSES=0` runs the suite in one process.
TEST_PROCESSES ?= auto
test: $(STAMP)
	$(PYTHON) -m pytest -q -n $(TEST_PROCESSES) --maxprocesses 4 --dist worksteal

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
	rm -rf $(VENV) .venv-peers build dist *.egg-info .pytest_cache .hypothesis generated/numpy/_loops*.so

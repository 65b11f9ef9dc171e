# Two commands for a newcomer: `make reproduce` (the paper's results and figures) and `make test`.
# Each creates .venv and installs the package with what it needs when missing.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp
DOCS_STAMP := $(VENV)/.docs-stamp
OUT ?= out

MIN_VENV := .venv-min

.PHONY: lint test docs-examples test-all test-min fuzz reproduce reproduce-quick reference reference-unsteady wheel-check derive docs constraints clean

# Installs pinned to the versions CI runs with (constraints/ci.txt; `make constraints` regenerates it).
$(STAMP): pyproject.toml constraints/ci.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -c constraints/ci.txt -e ".[test,reference]"
	touch $(STAMP)

# ruff's rules and format (pyproject.toml [tool.ruff]), at the version CI pins.
lint: $(STAMP)
	$(BIN)/python -m pip install --quiet -c constraints/ci.txt -e ".[lint]"
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

test: $(STAMP)
	$(BIN)/python -m pytest -q -n auto --dist loadfile -m "not slow and not docs"

# Every Python block of README.md and docs/ (its slow ones with make test-all), in subprocesses.
docs-examples: $(STAMP)
	$(BIN)/python -m pytest -q tests/test_docs_examples.py -m "docs and not slow"

# Everything, the slow checks included (the finite-element reference's finer meshes, the long sympy
# derivations, the slow documentation examples).
test-all: $(STAMP)
	$(BIN)/python -m pytest -q -n auto --dist loadfile

# The suite on the declared dependency floors (constraints/minimum.txt, each floor with the reason it is
# the lowest), in its own venv.
test-min:
	$(PYTHON) -m venv $(MIN_VENV)
	$(MIN_VENV)/bin/python -m pip install --quiet --upgrade pip
	$(MIN_VENV)/bin/python -m pip install --quiet -c constraints/minimum.txt -e ".[test,reference]"
	$(MIN_VENV)/bin/python -m pytest -q -n auto --dist loadfile -m "not slow and not docs"

# Record the versions of .venv as CI's constraints (after `make test` passed on them).
constraints: $(STAMP)
	head -9 constraints/ci.txt > constraints/ci.new
	$(BIN)/python -m pip freeze --exclude-editable | grep -v elastoswim >> constraints/ci.new
	mv constraints/ci.new constraints/ci.txt

# Property-based tests at full size: over 10,000 examples (tests/test_fuzz.py, profile "fuzz" in conftest).
fuzz: $(STAMP)
	HYPOTHESIS_PROFILE=fuzz $(BIN)/python -m pytest -q -n auto tests/test_fuzz.py

reproduce: $(STAMP)
	$(BIN)/elastoswim reproduce --out $(OUT)

reproduce-quick: $(STAMP)
	$(BIN)/elastoswim reproduce --quick --out $(OUT)

# Regenerate the stored full-order table (elastoswim/reference/table.json): about 2 h on 2 free cores;
# then refit variant "calibrated" to it (elastoswim/_calibrated_fit.py).
reference: $(STAMP)
	$(BIN)/python -m elastoswim.reference.table
	$(BIN)/python -m elastoswim.calibration

# The nonlinear time-dependent table, Ubar against nu eps (elastoswim/reference/unsteady.json): about 10 h
# on 2 free cores; interrupted, it continues with --resume.
reference-unsteady: $(STAMP)
	OMP_NUM_THREADS=1 $(BIN)/python -m elastoswim.reference.unsteady --resume

# The wheel as a user gets it, in a fresh venv, run from outside the checkout (CI runs it).
wheel-check:
	.ci/wheel-smoke

derive: $(STAMP)
	$(BIN)/python derivation/shape_modes.py
	$(BIN)/python derivation/interactions.py
	$(BIN)/python derivation/elastic_sphere.py
	$(BIN)/python derivation/strain_coupling.py
	$(BIN)/python derivation/dynamic_response.py
	$(BIN)/python derivation/two_elastic.py --derive

# The documentation site (mkdocs.yml, pages in docs/, the API reference from the docstrings) into $(OUT)/site.
# The docs extra only: mkdocstrings reads the source statically, so the build imports no JAX.
$(DOCS_STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -c constraints/ci.txt -e ".[docs]"
	touch $(DOCS_STAMP)

docs: $(DOCS_STAMP)
	$(BIN)/mkdocs build --strict -d $(OUT)/site

clean:
	rm -rf $(OUT) .pytest_cache $(MIN_VENV)

# Two commands for a newcomer: `make reproduce` (the paper's results and figures) and `make test`.
# Each creates .venv and installs the package with what it needs when missing.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp
OUT ?= out

.PHONY: test reproduce reproduce-quick derive clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test]"
	touch $(STAMP)

test: $(STAMP)
	$(BIN)/python -m pytest -q

reproduce: $(STAMP)
	$(BIN)/python experiments/deformed_shape.py --out $(OUT)
	$(BIN)/python experiments/flow_field.py --out $(OUT)

reproduce-quick: $(STAMP)
	$(BIN)/python experiments/deformed_shape.py --quick --out $(OUT)
	$(BIN)/python experiments/flow_field.py --quick --out $(OUT)

derive: $(STAMP)
	$(BIN)/python derivation/shape_modes.py

clean:
	rm -rf $(OUT) .pytest_cache

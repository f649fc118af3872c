# Two commands for a newcomer: `make report` and `make test`.
# Both bootstrap .venv from nothing but python3.11 + pip.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: all report test bench exhaustive precision-exhaustive constraints clean

all: test

# Installs the exact versions in constraints.txt (the set the suite was last verified
# with); pyproject.toml keeps the ranges a user's own install may take.
$(STAMP): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -c constraints.txt -e ".[test]"
	touch $(STAMP)

report: $(STAMP)
	$(PY) -m reports all --out reports/out

test: $(STAMP)
	$(PY) -m pytest

bench: $(STAMP)
	$(PY) -m pip install --quiet -c constraints.txt -e ".[bench]" || echo "apytypes not installable here: its comparison is skipped"
	$(PY) -m benchmarks --out benchmarks/out

exhaustive: $(STAMP)
	$(PY) -m pytest -m exhaustive tests

# Every binary32 input of each function's reduced domain (hours): the precision report, exhaustive.
precision-exhaustive: $(STAMP)
	$(PY) -m reports.precision --exhaustive --out reports/out
	cp reports/out/precision_exhaustive.json reports/precision_exhaustive.json

# Deliberate refresh of constraints.txt: the newest versions pyproject.toml's ranges
# admit, in a scratch venv, kept only if the whole suite passes there.
constraints:
	rm -rf .venv-refresh
	$(PYTHON) -m venv .venv-refresh
	.venv-refresh/bin/python -m pip install --quiet --upgrade pip
	.venv-refresh/bin/python -m pip install --quiet -e ".[test]"
	.venv-refresh/bin/python -m pytest
	{ echo "# Exact versions the suite was last verified with (make test installs with -c this file)."; \
	  echo "# Refreshed deliberately by 'make constraints' (README: 'Dependencies'); pyproject.toml keeps the ranges."; \
	  .venv-refresh/bin/python -m pip freeze --exclude-editable | grep -v '^-e'; } > constraints.txt
	rm -rf .venv-refresh
	@echo "constraints.txt refreshed: review 'git diff constraints.txt' and commit it"

clean:
	rm -rf $(VENV) reports/out benchmarks/out

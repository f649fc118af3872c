# Two commands for a newcomer: `make report` and `make test`.
# Both bootstrap .venv from nothing but python3.11 + pip.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed

.PHONY: all report test bench exhaustive verify-binary16 precision-exhaustive constraints clean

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

# Where verification campaigns run: all local cores by default; e.g.
#   make exhaustive VERIFY_WHERE="--dask tcp://scheduler:8786"    (README: "Verification campaigns")
VERIFY_WHERE ?=
VERIFY := $(PY) -m fixedfloat.verify
VERIFY_OUT := reports/out/verify

# The long checks, as campaigns of python -m fixedfloat.verify (JSON + Markdown in
# $(VERIFY_OUT)); pytest keeps the small versions and the one kernel identity left below.
exhaustive: $(STAMP)
	$(VERIFY) ops --format "binary16,bfloat16,float<4,3>,binary64" --modes all --ftz both --cases 200000 --against int $(VERIFY_WHERE) --out $(VERIFY_OUT)/ops_int.json
	$(VERIFY) ops --format "binary16,bfloat16,float<4,3>,binary64" --modes all --cases 20000 --against rational $(VERIFY_WHERE) --out $(VERIFY_OUT)/ops_rational.json
	$(VERIFY) ops --format binary32,bfloat16,binary16 --modes all --ftz both --cases 524288 --against microcode $(VERIFY_WHERE) --out $(VERIFY_OUT)/ops_microcode.json
	$(VERIFY) ops --format "float<4,3>,float<5,2>,float<3,4>,float<2,3>" --exhaustive --modes all --ftz both --against int $(VERIFY_WHERE) --out $(VERIFY_OUT)/ops_tiny_all_pairs.json
	$(VERIFY) fixed --format "fixed<8,0>,ufixed<8,0>,fixed<6,6>,fixed<5,-2>,ufixed<4,7>,fixed<3,1>" --exhaustive $(VERIFY_WHERE) --out $(VERIFY_OUT)/fixed_small_all_pairs.json
	$(VERIFY) fixed --format "fixed<16,8>,ufixed<12,4>,fixed<16,-3>" --cases 200000 $(VERIFY_WHERE) --out $(VERIFY_OUT)/fixed_16bit.json
	$(VERIFY) math --variants exact --faithful $(VERIFY_WHERE) --out $(VERIFY_OUT)/math_exact.json
	$(PY) -m pytest -m exhaustive tests

# Every binary16 pair for + - * / in nearest-even against numpy float16 (4 x 2^32 cases:
# hours on 2 cores today; README: "Verification campaigns" has the measured rate).
verify-binary16: $(STAMP)
	$(VERIFY) ops --format binary16 --exhaustive --ops add,sub,mul,div --modes half_even --against numpy --checkpoint $(VERIFY_OUT)/binary16.ckpt $(VERIFY_WHERE) --out $(VERIFY_OUT)/binary16_all_pairs.json

# Every binary32 input of each function's reduced domain (hours): the precision report's
# exhaustive rows, one math campaign each (PRECISION_WHERE="--dask tcp://HOST:8786" to scale out).
PRECISION_WHERE ?=
precision-exhaustive: $(STAMP)
	$(PY) -m reports.precision --exhaustive $(PRECISION_WHERE) --out reports/out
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

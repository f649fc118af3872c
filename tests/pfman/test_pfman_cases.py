"""Every .pf and .sl file under tests/pfman/cases/ is a test: its comments say
which errors and warnings the compiler must report (see pfman_expectations.py).
The files they #include live in cases/include/ (searched like -I)."""
from pathlib import Path

import pytest

import pfman
from pfman_expectations import compare, read_expectations

HERE = Path(__file__).parent / "cases"
CASES = sorted(list(HERE.glob("*.pf")) + list(HERE.glob("*.sl")))
INCLUDE = HERE / "include"


@pytest.mark.parametrize("path", CASES, ids=[p.name for p in CASES])
def test_case(path):
    text = path.read_text()
    expectations, expect_ok = read_expectations(text)
    result = pfman.check_source(text, str(path), include_paths=[str(INCLUDE)])
    if expect_ok:
        assert not expectations, "an expect-ok case must not also expect diagnostics"
    else:
        assert expectations, "a case must expect diagnostics or say // expect-ok"
    problems = compare(result, expectations)
    assert not problems, "\n".join(problems)


def test_there_are_many_cases():
    assert len(CASES) >= 50

"""Every .pf file under tests/pfman/cases/ is a test: its comments say which
errors and warnings the compiler must report (see pfman_expectations.py)."""
from pathlib import Path

import pytest

import pfman
from pfman_expectations import compare, read_expectations

CASES = sorted((Path(__file__).parent / "cases").glob("*.pf"))


@pytest.mark.parametrize("path", CASES, ids=[p.stem for p in CASES])
def test_case(path):
    text = path.read_text()
    expectations, expect_ok = read_expectations(text)
    result = pfman.check_source(text, path.name)
    if expect_ok:
        assert not expectations, "an expect-ok case must not also expect diagnostics"
    else:
        assert expectations, "a case must expect diagnostics or say // expect-ok"
    problems = compare(result, expectations)
    assert not problems, "\n".join(problems)


def test_there_are_many_cases():
    assert len(CASES) >= 50

"""Tables 2, 3 and 4 are pinned: cycles, bytes and allocations change only when an issue
says so.  The golden files are the reports' own JSON (`python -m reports tableN --json`)
as committed; to change them on purpose, regenerate with that command and say why in the
commit message."""
import json
from pathlib import Path

import pytest

from reports.__main__ import main as reports_main

GOLDEN = Path(__file__).parent / "golden"


@pytest.mark.parametrize("name", ["table2", "table3", "table4"])
def test_report_matches_golden(name, capsys):
    reports_main([name, "--json"])
    got = json.loads(capsys.readouterr().out)
    got.pop("timings", None)          # wall clock: not golden data (reports/__main__.py)
    want = json.loads((GOLDEN / f"{name}.json").read_text())
    assert got == want

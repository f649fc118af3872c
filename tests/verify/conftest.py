"""The small exhaustive campaign the backend and resume tests share."""
import pytest

from campaigns import ALL_PAIRS
from fixedfloat.verify import report, run


@pytest.fixture(scope="session")
def all_pairs_serial_json():
    doc = run(ALL_PAIRS, workers=1).document
    assert doc["ok"] and doc["cases"] == len(doc["campaign"]["modes"]) * (4 * 65536 + 256)
    assert len(doc["tasks"]) == 5 * len(doc["campaign"]["modes"])
    assert all(r["cycles_agree"] for r in doc["tasks"])
    return report.dumps(doc)

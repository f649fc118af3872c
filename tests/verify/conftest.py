"""The small exhaustive campaign the backend and resume tests share."""
import pytest

from campaigns import ALL_PAIRS
from fixedfloat import SEEDED_MODES
from fixedfloat.verify import report, run


@pytest.fixture(scope="session")
def all_pairs_serial_json():
    doc = run(ALL_PAIRS, workers=1).document
    modes = len(doc["campaign"]["modes"]) - len(SEEDED_MODES)     # seeded modes are skipped
    assert doc["ok"] and doc["cases"] == modes * (4 * 65536 + 256)
    assert len(doc["tasks"]) == 5 * modes
    assert all(r["cycles_agree"] for r in doc["tasks"])
    return report.dumps(doc)

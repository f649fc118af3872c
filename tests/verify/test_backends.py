"""The same document from every backend; a worker that dies; a deliberately broken op."""
import importlib.util

import pytest

from fixedfloat.verify import report, run
from campaigns import ALL_PAIRS
from verify_hooks import BROKEN_A, BROKEN_B, DIE_AT_A

def test_two_local_processes_give_the_serial_bytes(all_pairs_serial_json):
    result = run(ALL_PAIRS, workers=2)
    assert result.timings["backend"] == "processes" and result.timings["workers"] == 2
    assert report.dumps(result.document) == all_pairs_serial_json


@pytest.mark.skipif(importlib.util.find_spec("distributed") is None,
                    reason="dask.distributed not installed (pip install -e '.[dask]')")
def test_a_dask_local_cluster_gives_the_serial_bytes(all_pairs_serial_json):
    result = run(ALL_PAIRS, dask="local:2")
    assert result.timings["backend"] == "dask" and result.timings["workers"] == 2
    assert report.dumps(result.document) == all_pairs_serial_json


def test_a_dead_workers_chunk_is_retried(tmp_path, monkeypatch):
    """The hook SIGKILLs the worker process that first takes the chunk starting at a = 0x80;
    the pool is rebuilt, the chunk runs again, the document equals a run without deaths."""
    marker = tmp_path / "died"
    monkeypatch.setenv("VERIFY_TEST_DIE_MARKER", str(marker))
    spec = {"kind": "ops", "formats": ["float<4,3>"], "exhaustive": True, "ops": ["add", "mul"],
            "modes": ["half_even"], "against": "int", "chunk_size": 4096,
            "under_test": "verify_hooks:dies_once"}
    marker.touch()                                    # nobody dies in the serial run
    want = report.dumps(run(spec, workers=1).document)
    marker.unlink()
    result = run(spec, workers=2)
    assert marker.exists(), "the hook never killed a worker: the test tested nothing"
    assert result.timings["worker_losses"] >= 1
    assert report.dumps(result.document) == want
    assert DIE_AT_A * 256 % 4096 == 0                 # the hook's chunk starts at a = 0x80


@pytest.mark.parametrize("workers", [1, 2])
def test_a_broken_operation_is_caught_with_its_operands(workers):
    spec = {"kind": "ops", "formats": ["float<4,3>"], "exhaustive": True, "ops": ["add", "sub"],
            "modes": ["half_even"], "against": "int", "chunk_size": 4096,
            "under_test": "verify_hooks:broken_add"}
    doc = run(spec, workers=workers).document
    assert not doc["ok"] and doc["mismatches"] == len(BROKEN_B)
    add, sub = doc["tasks"]
    assert sub["mismatches"] == 0 and add["mismatches"] == len(BROKEN_B)
    first = doc["first_failures"][0]
    assert first["task"] == "add float<4,3> half_even ftz=off"
    assert (first["a"], first["b"]) == (f"0x{BROKEN_A:02x}", f"0x{BROKEN_B.start:02x}")
    assert int(first["got"], 16) ^ int(first["want"], 16) == 1
    assert first["case"] == BROKEN_A * 256 + BROKEN_B.start and first["chunk"] == "t0.c3"
    assert len(add["failures"]) == 10


def test_stop_at_first_stops_at_the_first_failing_chunk_whatever_the_workers():
    spec = {"kind": "ops", "formats": ["float<4,3>"], "exhaustive": True, "ops": ["add"],
            "modes": ["half_even", "zero"], "against": "int", "chunk_size": 2048,
            "under_test": "verify_hooks:broken_add"}
    docs = [run(spec, workers=w, stop_at_first=True).document for w in (1, 2)]
    assert report.dumps(docs[0]) == report.dumps(docs[1])
    d = docs[0]
    assert d["stopped_at"] == "t0.c6" and not d["complete"] and not d["ok"]
    assert d["cases"] == 7 * 2048 and d["chunks"]["merged"] == 7

"""Chunking, merge order, the checkpoint file and case generation (in this process)."""
import json

import numpy as np
import pytest

from fixedfloat.verify import cases as C
from fixedfloat.verify import report, run
from fixedfloat.verify.campaign import fingerprint, kind_module, normalize
from fixedfloat.verify.checkpoint import Checkpoint, CheckpointMismatch
from fixedfloat.verify.chunking import Chunk, split

SMALL = {"kind": "ops", "formats": ["float<3,2>"], "exhaustive": True, "modes": ["half_even", "up"],
         "ops": ["add", "sqrt"], "ftz": "both", "against": "int"}


def test_split_covers_every_case_once_in_order():
    tasks = [{"cases": 10}, {"cases": 0}, {"cases": 3}, {"cases": 8}]
    chunks = split(tasks, 4)
    assert [(c.task, c.index, c.start, c.stop) for c in chunks] == [
        (0, 0, 0, 4), (0, 1, 4, 8), (0, 2, 8, 10), (2, 0, 0, 3), (3, 0, 0, 4), (3, 1, 4, 8)]
    assert chunks[1].id == "t0.c1" and chunks[1].cases == 4


def test_exhaustive_cases_are_mixed_radix_with_the_first_operand_slowest():
    a, b = C.exhaustive(5, 12, [3, 4])
    assert list(zip(a.tolist(), b.tolist())) == [(1, 1), (1, 2), (1, 3), (2, 0), (2, 1), (2, 2), (2, 3)]


def test_random_cases_do_not_depend_on_the_chunking():
    make = C.float_random(C.FloatFormat(5, 10), 2)
    whole = C.blocks(7, 99, 0, 10_000, make)
    parts = [C.blocks(7, 99, s, min(s + 3001, 10_000), make) for s in range(0, 10_000, 3001)]
    for k in range(2):
        assert np.array_equal(whole[k], np.concatenate([p[k] for p in parts]))


def test_the_document_does_not_depend_on_the_chunk_size():
    docs = [run({**SMALL, "chunk_size": n}, workers=1).document for n in (37, 1000, 1 << 20)]
    for d in docs:
        assert d["cases"] == 2 * 2 * (64 * 64 + 64) and d["mismatches"] == 0
    strip = lambda d: {k: v for k, v in d.items() if k not in ("campaign", "fingerprint", "chunks")}
    assert strip(docs[0]) == strip(docs[1]) == strip(docs[2])


def test_merge_follows_chunk_order_not_arrival_order():
    spec = normalize({**SMALL, "chunk_size": 100})
    mod = kind_module(spec)
    tasks, skipped = mod.plan(spec)
    chunks = split(tasks, spec["chunk_size"])
    results = {c.id: json.loads(json.dumps(mod.run_chunk(spec, tasks[c.task], c.start, c.stop)))
               for c in chunks}
    # pretend one chunk failed, so failures have an order to keep
    results[chunks[3].id]["failures"] = [{"case": 301, "a": "0x01", "b": "0x02"}]
    results[chunks[2].id]["failures"] = [{"case": 205, "a": "0x03", "b": "0x04"}]
    fp = fingerprint(spec)
    want = report.dumps(report.document(spec, fp, tasks, skipped, chunks, results, None, mod))
    shuffled = dict(reversed(list(results.items())))
    got = report.dumps(report.document(spec, fp, tasks, skipped, chunks, shuffled, None, mod))
    assert got == want
    first = json.loads(want)["tasks"][0]["failures"]
    assert [f["chunk"] for f in first] == [chunks[2].id, chunks[3].id]


def test_checkpoint_drops_a_torn_line_and_refuses_another_campaign(tmp_path):
    path = tmp_path / "c.ckpt"
    ck = Checkpoint(path, {"kind": "x"}, "f1")
    ck.add("t0.c0", {"cases": 3})
    ck.add("t0.c1", {"cases": 4})
    ck.add("t0.c1", {"cases": 99})            # a chunk is recorded once
    ck.close()
    with open(path, "a") as f:
        f.write('{"chunk": "t0.c2", "res')     # SIGKILL in the middle of a write
    again = Checkpoint(path, {"kind": "x"}, "f1")
    assert again.done == {"t0.c0": {"cases": 3}, "t0.c1": {"cases": 4}}
    again.add("t0.c2", {"cases": 5})
    again.close()
    assert len(path.read_text().splitlines()) == 4
    assert Checkpoint(path, {"kind": "x"}, "f1").done["t0.c2"] == {"cases": 5}
    with pytest.raises(CheckpointMismatch, match="belongs to another campaign"):
        Checkpoint(path, {"kind": "y"}, "f2")


def test_modes_are_read_at_run_time_and_seeded_ones_are_skipped(monkeypatch):
    import fixedfloat
    monkeypatch.setattr(fixedfloat, "ROUNDING_MODES",
                        fixedfloat.ROUNDING_MODES + ("stochastic", "sideways"))
    doc = run({"kind": "ops", "formats": ["float<2,1>"], "exhaustive": True, "ops": ["mul"]},
              workers=1).document
    assert doc["campaign"]["modes"][-2:] == ["stochastic", "sideways"]
    reasons = {s["task"]: s["reason"] for s in doc["skipped"]}
    assert "needs a caller-given seed" in reasons["mul float<2,1> stochastic ftz=off"]
    assert "does not know rounding mode 'sideways'" in reasons["mul float<2,1> sideways ftz=off"]
    assert len(doc["tasks"]) == 6 and doc["ok"]


def test_a_campaign_in_slices_equals_one_run(tmp_path):
    spec = {**SMALL, "chunk_size": 500}
    whole = report.dumps(run(spec, workers=1).document)
    ck = tmp_path / "slices.ckpt"
    first = run(spec, workers=1, checkpoint=ck, max_chunks=10)
    assert not first.document["complete"] and not first.ok
    assert first.document["chunks"]["merged"] == 10 and first.document["cases"] == 4096 + 500
    while not (r := run(spec, workers=1, checkpoint=ck, max_chunks=7)).document["complete"]:
        assert r.timings["chunks_run"] == 7
    assert report.dumps(r.document) == whole

"""reports.precision: the error measure on hand-made cases, a deliberately wrong function is
caught, the JSON shape, the exhaustive segments, the plots."""
import json

import numpy as np

import mathlib
from reports import precision as P

F32 = np.float32


def test_errors_on_hand_made_cases():
    one = F32(1.0)
    y = np.array([np.nextafter(one, F32(2)), np.nextafter(one, F32(0)), np.nan, np.nan, np.inf,
                  F32(3.0), F32(-0.0)], dtype=F32)
    f = np.array([1.0, 1.0, np.nan, 2.0, 1e39, 3.0, 0.0])
    e = P.errors(y, f)
    assert list(e["ulp"]) == [1, 1, 0, np.inf, 0, 0, 0]
    # unrounded: 1 + 2^-23 is one ulp of [1, 2) away from 1; 1 - 2^-24 is half of it
    assert e["ulp_f64"][0] == 1.0 and e["ulp_f64"][1] == 0.5
    assert e["rel"][0] == 2.0 ** -23


def test_infinite_errors_become_strict_json(monkeypatch):
    def broken(x, variant="exact"):          # NaN where a number is due
        return mathlib.exp2(x, variant) * F32(np.nan)
    monkeypatch.setitem(mathlib.FUNCTIONS, "exp2", broken)
    row = P.report(names=["exp2"], n=500)["functions"][0]
    assert row["max_ulp"] == "inf" and row["meets_target"] is False
    assert "inf" in P.markdown({"functions": [row], "dense_inputs": 500, "seed": 0})


def test_a_wrong_function_is_caught(monkeypatch):
    def sloppy(x, variant="exact"):
        return mathlib.exp2(x, variant) * F32(1 + 2.0 ** -21)
    monkeypatch.setitem(mathlib.FUNCTIONS, "exp2", sloppy)
    row = P.measure("exp2", "exact", "reduced", n=2000)
    assert row["max_ulp"] >= 3 and row["max_rel"] > 2.0 ** -22


def test_report_shape_and_targets():
    data = P.report(names=["exp2", "log", "pow"], n=2000)
    json.dumps(data, allow_nan=False)
    rows = data["functions"]
    keys = {"name", "variant", "max_ulp", "mean_ulp", "domain", "inputs"}
    assert all(keys <= set(r) for r in rows)
    got = {(r["name"], r["variant"], r["sweep"]) for r in rows}
    assert got == {(n, v, s) for n in ("exp2", "log") for v in ("exact", "fast")
                   for s in ("reduced", "domain")} | {("pow", "exact", "domain"), ("pow", "fast", "domain")}
    for r in rows:
        assert r["inputs"] >= 2000 and r["max_ulp"] >= r["mean_ulp"] >= 0
        assert r["domain"] == list(mathlib.DOMAINS[r["name"]]) or r["sweep"] == "reduced"
        if r["variant"] == "exact":
            assert r["meets_target"] is True, r
        else:
            assert r["max_ulp"] > 100 and r["rel_bits"] < 16
            if r["name"] != "pow":        # pow fast: log2_fast error times |y log2 x|
                assert r["rel_bits"] > 6
    md = P.markdown(data)
    assert "| exp2 | exact | reduced (dense)" in md and "All met." in md


def test_domain_sample_stays_in_domain_and_covers_binades():
    rng = np.random.default_rng(1)
    x = P.domain_sample(-3e38, 3e38, 10_000, rng)
    assert np.all(np.isfinite(x)) and (x < 0).any() and (x > 0).any()
    mags = np.abs(x[x != 0])
    assert mags.min() < 1e-30 and mags.max() > 1e30
    y = P.domain_sample(0.0, 1.0, 1000, rng)
    assert y.min() >= 0 and y.max() <= 1


def test_exhaustive_segments_cover_the_reduced_domain(monkeypatch):
    """The math campaign behind the exhaustive rows sweeps every binary32 of the domain once."""
    from fixedfloat.verify import math_measure, math_sweep
    spec = math_sweep.normalize({"functions": ["log2"], "variants": ["exact"]})
    (task,), _ = math_sweep.plan(spec)
    lo, hi = P.reduced_domains()["log2"]
    x = np.concatenate([math_sweep.inputs(task, s, min(s + (1 << 20), task["cases"]))
                        for s in range(0, task["cases"], 1 << 20)])
    assert x[0] == F32(lo) and x[-1] == F32(hi)
    assert x.size == int(np.float32(hi).view(np.uint32)) - int(np.float32(lo).view(np.uint32)) + 1
    assert np.all(np.diff(x) > 0)
    # a symmetric domain: both halves, +0 once, -0 not repeated
    monkeypatch.setattr(math_measure, "reduced_domains", lambda: {"t": (-2.0 ** -140, 2.0 ** -140)})
    spec = math_sweep.normalize({"functions": ["sin"], "variants": ["exact"]})
    spec["functions"] = ["t"]
    (task,), _ = math_sweep.plan(spec)
    x = math_sweep.inputs(task, 0, task["cases"])
    n_half = int(np.float32(2.0 ** -140).view(np.uint32))
    assert x.size == 2 * n_half + 1 and np.unique(x.view(np.uint32)).size == x.size


def test_exhaustive_row_is_the_math_campaigns_row_and_matches_the_dense_measure():
    """On a small interval, the campaign's row equals the report's own accumulation of the
    error arrays over the same inputs (in one piece: the chunking does not matter)."""
    from fixedfloat import verify
    doc = verify.run({"kind": "math", "functions": ["log2"], "variants": ["fast"],
                      "interval": [0.75, 0.7505], "chunk_size": 1000}, workers=1).document
    (row,) = doc["tasks"]
    lo, hi = row["domain"]
    b = np.arange(int(np.float32(lo).view(np.uint32)), int(np.float32(hi).view(np.uint32)) + 1)
    x = b.astype(np.uint32).view(F32)
    acc = P._Acc()
    acc.add((x,), P.errors(P.evaluate("log2", "fast", (x,)), P.reference("log2", (x,))))
    want = acc.row()
    assert {k: row[k] for k in want} == want and row["inputs"] > 3 * 1000


def test_write_makes_one_png_per_function(tmp_path, monkeypatch):
    monkeypatch.setattr(P, "PLOT_N", 500)
    data = {"functions": [{"name": "log"}, {"name": "pow"}]}
    P.write(tmp_path, data)
    for name in ("log", "pow"):
        png = tmp_path / f"precision_{name}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_markdown_shows_recorded_exhaustive_rows():
    from reports import precision
    row = {"name": "log", "variant": "exact", "sweep": "reduced", "method": "exhaustive",
           "domain": [0.7071, 1.414], "inputs": 12345, "max_ulp": 1, "mean_ulp": 0.03,
           "max_ulp_f64": 0.57, "rel_bits": 23.9, "target_ulp": 1, "meets_target": True}
    text = precision.markdown({"functions": [], "dense_inputs": 1, "seed": 0,
                               "exhaustive_recorded": [row]})
    assert "Exhaustive sweeps of the reduced domains (recorded)" in text
    assert "| log | exact | [0.7071, 1.414] | 12345 | 1 |" in text
    assert "Exhaustive sweeps" not in precision.markdown(
        {"functions": [], "dense_inputs": 1, "seed": 0})

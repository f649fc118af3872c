"""The Figure 4 Mandelbrot report: fixed<32,29> beats binary32 when zoomed in."""

import json

import numpy as np
import pytest

from reports import mandelbrot_report as mr


@pytest.fixture(scope="module")
def zoomed():
    # the default pixel spacing (2e-6 / 128 ~ 1.6e-8, below binary32's ulp
    # ~6e-8 at |c| ~ 0.75) on a 16x8 patch where about half the pixels escape
    # within 200 iterations (the default window's centre stays inside there)
    return mr.compute(16, 8, (-0.743859649122807, 0.14273182957393482), 2e-6 / 8, 200)


def test_zoomed_fixed_beats_binary32(zoomed):
    m, loose = zoomed["mismatch"], zoomed["mismatch_5pct"]
    assert m["float64"] == 0.0
    assert 0.1 < np.mean(zoomed["counts"]["float64"] >= 200) < 0.9
    assert loose["fixed"] <= 0.15             # fixed matches float64 on most pixels (to 5%)
    assert loose["binary32"] >= 0.25          # binary32 does not
    assert m["binary32"] > m["fixed"] + 0.2   # exact counts: binary32 mismatches on many more
    assert zoomed["counts"]["fixed"].shape == (8, 16)
    assert zoomed["counts"]["fixed"].shape == (8, 16)


def test_unzoomed_all_agree():
    r = mr.compute(16, 8, (-0.5, 0.0), 3.0, 50)
    for k in mr.KINDS:
        assert r["mismatch"][k] <= 0.05, (k, r["mismatch"])
    counts = r["counts"]["float64"]
    assert counts.min() < 5 and counts.max() == 50    # both escaping and inside pixels


def test_escape_counts_match_direct_loop():
    cr, ci = mr.grid(8, 4, (-0.5, 0.0), 3.0)
    got = mr.escape_float64(cr, ci, 30)
    for (y, x), n in np.ndenumerate(got):
        c, z, k = complex(cr[y, x], ci[y, x]), 0j, 0
        while k < 30 and abs(z) ** 2 <= 4:
            z, k = z * z + c, k + 1
        assert n == k


def test_report_markdown_and_write(tmp_path, monkeypatch):
    monkeypatch.setattr(mr, "WIDTH", 16)
    monkeypatch.setattr(mr, "HEIGHT", 8)
    monkeypatch.setattr(mr, "DEFAULT_ITERATIONS", 60)
    small = mr.compute.__defaults__
    monkeypatch.setattr(mr.compute, "__defaults__", (16, 8) + small[2:4] + (60,))
    data = mr.report()
    json.dumps(data)
    md = mr.markdown(data)
    assert "binary32" in md and "fixed<32,29>" in md and "| float64" in md
    mr.write(tmp_path, data)
    assert (tmp_path / "mandelbrot.png").stat().st_size > 1000

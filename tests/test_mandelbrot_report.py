"""The Figure 4 report: the library's escape iterations against independent
references, and the sweep of the compiled shaders on the machine (small)."""

import json

import numpy as np
import pytest

import fixedfloat as ff
import sim.gl as gl
from reports import mandelbrot_report as mr
from reports import pictures
from scenes.figure4 import CENTER


def _direct(c: complex, n: int) -> int:
    """The iteration of the module doc, one pixel, Python floats."""
    zr = zi = 0.0
    k = 0
    while k < n and zr * zr + zi * zi <= 4:
        zr2, zi2, p = zr * zr, zi * zi, zr * zi
        zr, zi = zr2 - zi2 + c.real, p + p + c.imag
        k += 1
    return k


def test_float64_counts_match_a_direct_loop():
    cr, ci = mr.grid(8, 4, (-0.5, 0.0), 3.0)
    got = mr.escape_float64(cr, ci, 30)
    for (y, x), n in np.ndenumerate(got):
        assert n == _direct(complex(cr[y, x], ci[y, x]), 30)
    assert got.min() < 5 and got.max() == 30


def test_binary32_counts_match_numpy_float32():
    cr, ci = mr.grid(16, 8, CENTER, 1e-4)
    got = mr.escape_float(cr, ci, 60, ff.FLOAT32)
    f = np.float32
    for (y, x), n in np.ndenumerate(got):
        a, b = f(cr[y, x]), f(ci[y, x])
        zr = zi = f(0)
        k = 0
        while k < 60 and zr * zr + zi * zi <= f(4):
            zr2, zi2, p = zr * zr, zi * zi, zr * zi
            zr, zi = zr2 - zi2 + a, p + p + b
            k += 1
        assert n == k, (y, x)


@pytest.mark.parametrize("fmt, wide", [(mr.FIXED, mr.FIXED_WIDE), (mr.FIXED16, mr.FIXED16_WIDE)])
def test_fixed_counts_match_exact_integers(fmt, wide):
    """Integers in units of 2^-f (z, c) and 2^-F (squares); floor = >>; clamp."""
    f, F = fmt.exp, wide.exp
    lo, hi = fmt.min_raw, fmt.max_raw
    cr, ci = mr.grid(12, 6, CENTER, 3e-3)
    got = mr.escape_fixed(cr, ci, 80, fmt, wide)
    for (y, x), n in np.ndenumerate(got):
        a = int(np.rint(cr[y, x] * 2 ** f))        # half-even from float64 (exact here)
        b = int(np.rint(ci[y, x] * 2 ** f))
        zr, zi, k = a, b, 1
        while k < 80:
            zr2, zi2, p = (zr * zr) >> (2 * f - F), (zi * zi) >> (2 * f - F), (zr * zi) >> (2 * f - F)
            if zr2 + zi2 > 4 << F:
                break
            zr = min(max((zr2 - zi2 + (a << (F - f))) >> (F - f), lo), hi)
            zi = min(max((p + p + (b << (F - f))) >> (F - f), lo), hi)
            k += 1
        assert n == k, (fmt, y, x)


def test_zoomed_fixed_beats_binary32_in_the_library():
    r = mr.compute(32, 16, CENTER, 3e-7, 120)
    m = r["mismatch"]
    assert m["float64"] == 0.0
    assert m["binary32"] > 0.5 > m["fixed"]
    assert r["counts"]["fixed"].shape == (16, 32)


def test_crossover_is_where_fixed_stays_ahead():
    def d(w, b32, fx):
        return {"width": w, "mismatch": {"binary32": b32, "fixed<32,29>": fx}}
    assert mr.crossover([d(4, 0, 0), d(1, 0.01, 0.02), d(0.1, 0.05, 0.01), d(0.01, 0.5, 0.1)]) == 0.1
    assert mr.crossover([d(4, 0, 0), d(1, 0.1, 0.2)]) is None
    assert mr.crossover([d(4, 0.1, 0.0), d(1, 0.1, 0.2), d(0.1, 0.3, 0.2)]) == 0.1


@pytest.fixture(scope="module")
def small_sweep(request):
    mp = pytest.MonkeyPatch()
    mp.setattr(pictures, "EXECUTOR", gl.InlineExecutor())
    mp.setattr(mr, "WIDTHS", (4.0, 1e-7))
    mp.setattr(mr, "STRIP_WIDTHS", (1e-7,))
    mp.setattr(mr, "ITERATIONS", 80)
    request.addfinalizer(mp.undo)
    return mr.report()


def test_machine_sweep(small_sweep):
    shallow, deep = small_sweep["depths"]
    assert shallow["mismatch"]["binary32"] <= 0.02 and shallow["mismatch"]["fixed<32,29>"] <= 0.02
    assert deep["mismatch"]["binary32"] > deep["mismatch"]["fixed<32,29>"] + 0.2
    assert deep["mismatch"]["binary16"] > 0.9 and deep["mismatch"]["fixed<16,13>"] > 0.9
    assert small_sweep["crossover_width"] in (4.0, 1e-7)
    cyc = small_sweep["cycles_per_region"]
    assert cyc["binary32"]["cycles"] > 2 * cyc["fixed<32,29>"]["cycles"] > 0   # fixed is faster
    assert small_sweep["max_interior"] <= 0.5


def test_machine_counts_are_the_shaders(small_sweep):
    """The read-back counts of the fixed shader equal the library model run on
    the c the shader forms (offset in binary32, centre added in fixed point)."""
    got = mr.machine_counts(1e-7, 80)
    f = np.float32
    zoom = f(1e-7 / 2)
    s = (np.arange(128) + 0.5) / 128
    t = 0.25 + (np.arange(64)[::-1] + 0.5) / 128              # row 0 at the top
    one = 2 ** 29
    cr = (np.floor((zoom * (f(2) * s.astype(f) - f(1))).astype(np.float64) * one)
          + round(CENTER[0] * one)) / one
    ci = (np.floor((zoom * (f(2) * t.astype(f) - f(1))).astype(np.float64) * one)
          + round(CENTER[1] * one)) / one
    CR, CI = np.meshgrid(cr, ci)
    want = mr.escape_fixed(CR, CI, 80)
    assert np.array_equal(got["fixed<32,29>"], want)


def test_report_markdown_and_write(small_sweep, tmp_path):
    json.dumps({k: v for k, v in small_sweep.items() if k != "timings"})
    md = mr.markdown(small_sweep)
    assert "fixed<32,29> (machine)" in md and "bfloat16 (library)" in md and "Crossover" in md
    mr.write(tmp_path, small_sweep)
    assert (tmp_path / "mandelbrot_sweep.png").stat().st_size > 1000
    assert (tmp_path / "mandelbrot_strips.png").stat().st_size > 1000

"""The native shortcut (fixedfloat/float_native.py: binary32 and binary64 + - * / sqrt and
comparisons on the CPU's arithmetic, in nearest-even with flush-to-zero and in the FPU's
directed modes with and without it) against the fast engine's integer path (float_fast with
path "int"; test_microcode_modes.py checks the microcode engine against that path), and the
Float operators that take it."""
import numpy as np
import pytest

import fixedfloat as ff
from fixedfloat import FLOAT32, FLOAT64, float_fast
from fixedfloat import float_native as N
from fixedfloat import fpu_rounding
from fixedfloat.floating import _fast_compare

SPECIAL32 = [0, 0x80000000, 1, 0x80000001, 0x007FFFFF, 0x00800000, 0x80800000, 0x00800001,
             0x7F800000, 0xFF800000, 0x7FC00000, 0x7F800001, 0xFFC00001, 0x3F800000, 0x3F7FFFFF,
             0x3F800001, 0x20000000, 0x1F800000, 0x1FFFFFFF, 0x1F7FFFFF, 0x1F000001, 0x7F7FFFFF,
             0x5F800000, 0x00400000, 0x80400000, 0x01000000]


def _specials(fmt):
    if fmt == FLOAT32:
        return np.array(SPECIAL32, np.uint64)
    # the same values in binary64, and binary64's own subnormals and boundaries
    v = float_fast.convert(np.array(SPECIAL32, np.uint64), FLOAT32, FLOAT64, "half_even")
    own = [1, 0x800FFFFFFFFFFFFF, 0x0010000000000000, 0x0010000000000001, 0x000FFFFFFFFFFFFF,
           0x8010000000000000, 0x7FF0000000000001, 0x1FF0000000000000, 0x2000000000000000]
    return np.concatenate([v.astype(np.uint64), np.array(own, np.uint64)])


def _pairs(fmt, seed, n=200_000):
    """Random encodings; pairs whose products and quotients land near 2**emin; every pair of
    special values; products just below 2**emin (kept or flushed by the unbounded rounding)."""
    rng = np.random.default_rng(seed)
    W, m, bias = fmt.width, fmt.man_bits, fmt.bias
    top = fmt.exp_mask
    bits = lambda: rng.integers(0, 2**63, n, dtype=np.uint64) * np.uint64(2) + \
        rng.integers(0, 2, n, dtype=np.uint64)
    mask = np.uint64((1 << W) - 1)
    yield bits() & mask, bits() & mask
    ea = rng.integers(1, top, n)
    sign = lambda: rng.integers(0, 2, n).astype(np.uint64) << np.uint64(W - 1)
    frac = lambda: bits() & np.uint64((1 << m) - 1)
    for eb in (np.clip(bias + 1 - ea + rng.integers(-3, 3, n), 0, top),    # a * b ~ 2**emin
               np.clip(ea + bias - 1 + rng.integers(-3, 3, n), 0, top)):   # a / b ~ 2**emin
        yield (sign() | (ea.astype(np.uint64) << np.uint64(m)) | frac(),
               sign() | (eb.astype(np.uint64) << np.uint64(m)) | frac())
    s = _specials(fmt)
    a, b = np.meshgrid(s, s)
    yield a.ravel(), b.ravel()
    # (1 - 2k ulp) * 2**emin (1 + k ulp) = 2**emin (1 - k ulp - 2 k^2 ulp^2): just below 2**emin
    k = np.arange(1, 3000, dtype=np.uint64)
    one, tiny = np.uint64(bias << m), np.uint64(1 << m)
    for sg in (0, 1 << (W - 1)):
        yield (one - np.uint64(2) * k) | np.uint64(sg), tiny + k


def _store(x, fmt):
    return x.astype(fmt.bits_dtype)


# (mode, ftz): nearest-even with flush-to-zero, the FPU's directions with and without it
RUNS = [("half_even", True)] + [(m, f) for m in fpu_rounding.MODES for f in (False, True)]
needs = lambda mode: pytest.mark.skipif(mode != "half_even" and not fpu_rounding.available(),
                                        reason="the FPU's directed rounding is not available")
RUN_PARAMS = [pytest.param(m, f, marks=needs(m), id=f"{m}-{'ftz' if f else 'ieee'}")
              for m, f in RUNS]


@pytest.mark.parametrize("fmt", [FLOAT32, FLOAT64], ids=lambda f: f.name)
@pytest.mark.parametrize("op", ["add", "sub", "mul", "div"])
@pytest.mark.parametrize("mode,ftz", RUN_PARAMS)
def test_arithmetic_matches_the_integer_path(fmt, op, mode, ftz):
    assert N.handles(fmt, mode, ftz)
    ref_fn = getattr(float_fast, op)
    for i, (a, b) in enumerate(_pairs(fmt, 11 + len(op), 60_000 if fmt == FLOAT64 else 200_000)):
        ref = ref_fn(a, b, fmt, mode, ftz, "int").astype(np.uint64)
        got = N.binary(op, _store(a, fmt), _store(b, fmt), fmt, mode, ftz).astype(np.uint64)
        bad = np.flatnonzero(ref != got)
        assert bad.size == 0, (op, i, [(hex(a[j]), hex(b[j]), hex(ref[j]), hex(got[j]))
                                       for j in bad[:5]])


@pytest.mark.parametrize("fmt", [FLOAT32, FLOAT64], ids=lambda f: f.name)
@pytest.mark.parametrize("mode,ftz", RUN_PARAMS)
def test_sqrt_matches_the_integer_path(fmt, mode, ftz):
    for a, _ in _pairs(fmt, 5, 60_000 if fmt == FLOAT64 else 200_000):
        ref = float_fast.sqrt(a, fmt, mode, ftz, "int").astype(np.uint64)
        got = N.sqrt(_store(a, fmt), fmt, mode, ftz).astype(np.uint64)
        bad = np.flatnonzero(ref != got)
        assert bad.size == 0, [(hex(a[j]), hex(ref[j]), hex(got[j])) for j in bad[:5]]


@pytest.mark.parametrize("fmt", [FLOAT32, FLOAT64], ids=lambda f: f.name)
@pytest.mark.parametrize("op", ["lt", "le", "gt", "ge", "eq", "ne"])
def test_compares_match_the_integer_keys(fmt, op):
    for a, b in _pairs(fmt, 7):
        ref = _fast_compare(a, b, fmt, op, True)
        got = N.compare(_store(a, fmt), _store(b, fmt), fmt, op)
        bad = np.flatnonzero(ref != got)
        assert bad.size == 0, [(hex(a[j]), hex(b[j]), ref[j], got[j]) for j in bad[:5]]


def test_operators_under_ftz_take_the_shortcut_with_broadcasting():
    x = ff.Float.from_bits(np.array([[0x00400000], [0x3F800000]], np.uint32), FLOAT32)
    y = ff.Float.from_bits(np.array([0x00800000, 0x3F000000, 0x80000001], np.uint32), FLOAT32)
    with ff.engine("fast"), ff.rounding("half_even"), ff.flush_to_zero():
        assert (x * x).bits.tolist() == [[0], [0x3F800000]]
        # 2**-127 flushed to 0; 1 * 2**-126 is kept, 1 * 0.5, 1 * (-2**-149 flushed): -0
        assert (x * y).bits.tolist() == [[0, 0, 0x80000000], [0x00800000, 0x3F000000, 0x80000000]]
        assert (x < y).tolist() == [[True, True, False], [False, False, False]]
        assert (x == y).tolist() == [[False, False, True], [False, False, False]]
        assert ff.sqrt(x).bits.tolist() == [[0], [0x3F800000]]

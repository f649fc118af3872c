"""Float <-> Fixed conversions, ldexp, frexp, where: exact Fraction references
(fixedfloat/reference/float_rational.py, independent of the library) and engine agreement."""
from fractions import Fraction

import numpy as np
import pytest

import fixedfloat as ff
from fixedfloat import FixedFormat, Float, FLOAT16, FLOAT32, FLOAT64, BFLOAT16, FloatFormat
from fixedfloat.floating import flush_to_zero

from fixedfloat.reference import float_rational as R

U64 = np.uint64
MODES = ["half_even", "down", "up", "zero", "half_away", "half_up"]
FIXED_FMTS = [FixedFormat(64, 32), FixedFormat(16, 8), FixedFormat(13, 3), FixedFormat(8, 0, False),
              FixedFormat(64, 0, False), FixedFormat(32, 40), FixedFormat(24, -5), FixedFormat(64, 63)]


def _rfmt(fmt):
    return R.Fmt(fmt.exp_bits, fmt.man_bits)


def _rand_bits(rng, fmt, n):
    """Random encodings, half with exponents spread evenly over all fields."""
    b = rng.integers(0, 1 << min(fmt.width, 63), n, dtype=np.uint64)
    if fmt.width == 64:
        b |= rng.integers(0, 2, n, dtype=np.uint64) << U64(63)
    e = rng.integers(0, fmt.exp_mask + 1, n).astype(U64)
    spread = (b & U64(fmt.sign_bit | ((1 << fmt.man_bits) - 1))) | (e << U64(fmt.man_bits))
    return np.where(rng.random(n) < 0.5, b, spread).astype(U64)


def _rand_for_fixed(rng, fmt, fx, n):
    """Encodings whose magnitudes cluster around the fixed format's range."""
    b = _rand_bits(rng, fmt, n)
    lo = min(max(1, fmt.bias - fx.exp - 4), fmt.exp_mask - 1)
    hi = max(min(fmt.exp_mask - 1, fmt.bias + fx.size - fx.exp + 4), lo)
    e = rng.integers(lo, max(lo, hi) + 1, n).astype(U64)
    near = (b & U64(fmt.sign_bit | ((1 << fmt.man_bits) - 1))) | (e << U64(fmt.man_bits))
    return np.where(rng.random(n) < 0.7, near, b).astype(U64)


def _rnd(x: Fraction, mode):
    return R._rnd_int(x, mode)


def ref_to_fixed(bits, fmt, fx, mode, overflow):
    v, s = R.value(int(bits), _rfmt(fmt))
    if v == "nan":
        return 0
    if isinstance(v, str):
        return fx.min_raw if s else fx.max_raw
    n = _rnd(v * Fraction(2) ** fx.exp, mode)
    if overflow == "saturate":
        return min(max(n, fx.min_raw), fx.max_raw)
    n %= 1 << fx.size
    if fx.signed and n > fx.max_raw:
        n -= 1 << fx.size
    return n


def _rand_raw(rng, fx, n):
    lo, hi = fx.min_raw, fx.max_raw
    small = rng.integers(-300, 300, n)
    out = [int(rng.integers(0, 1 << 62)) * 4 + int(rng.integers(0, 4)) for _ in range(n)]
    span = hi - lo + 1
    raw = [lo + (o % span) for o in out]
    for i in range(0, n, 5):
        raw[i] = min(max(int(small[i]), lo), hi)
    raw[:4] = [lo, hi, 0, min(max(1, lo), hi)]
    return np.array(raw, dtype=object).astype(np.uint64 if (fx.size == 64 and not fx.signed) else np.int64)


# -- to_fixed --------------------------------------------------------------------
@pytest.mark.parametrize("fx", FIXED_FMTS, ids=str)
@pytest.mark.parametrize("fmt", [FLOAT32, FLOAT64, FLOAT16], ids=lambda f: f.name)
def test_to_fixed_vs_fraction(fmt, fx):
    rng = np.random.default_rng(fx.size * 131 + fx.exp + fmt.width)
    n = 400
    bits = _rand_for_fixed(rng, fmt, fx, n)
    x = Float.from_bits(bits, fmt)
    for mode in MODES:
        for ov in ("wrap", "saturate"):
            got = x.to_fixed(fx, rounding=mode, overflow=ov).raw
            for i in range(n):
                assert int(got[i]) == ref_to_fixed(bits[i], fmt, fx, mode, ov), \
                    (mode, ov, hex(int(bits[i])), int(got[i]))


def test_binary32_to_fixed64_32_keeps_every_bit():
    rng = np.random.default_rng(1)
    e = rng.integers(127 - 9, 127 + 31, 5000).astype(U64)   # 2**-9 <= |x| < 2**31: lsb >= 2**-32
    bits = (rng.integers(0, 2, 5000).astype(U64) << U64(31)) | (e << U64(23)) | \
        rng.integers(0, 1 << 23, 5000).astype(U64)
    x = Float.from_bits(bits, FLOAT32)
    for mode in MODES:
        r = x.to_fixed(FixedFormat(64, 32), rounding=mode)
        assert r.to_fractions() == [R.value(int(b), R.Fmt(8, 23))[0] for b in bits]


def test_to_fixed_specials():
    x = Float.from_float(np.array([np.nan, np.inf, -np.inf, -0.0, 1e30, -1e30], np.float32))
    f = FixedFormat(16, 4)
    for ov in ("wrap", "saturate"):
        assert list(x.to_fixed(f, overflow=ov).raw[:4]) == [0, f.max_raw, f.min_raw, 0]
    assert list(x.to_fixed(f, overflow="saturate").raw[4:]) == [f.max_raw, f.min_raw]
    u = FixedFormat(8, 0, False)
    assert list(x.to_fixed(u, overflow="saturate").raw) == [0, 255, 0, 0, 255, 0]


# -- from_fixed ------------------------------------------------------------------
@pytest.mark.parametrize("fx", FIXED_FMTS + [FixedFormat(64, 120), FixedFormat(64, -70), FixedFormat(5, 1)],
                         ids=str)
@pytest.mark.parametrize("fmt", [FLOAT32, FLOAT64, FLOAT16, FloatFormat(4, 3)], ids=lambda f: f.name)
def test_from_fixed_vs_fraction(fmt, fx):
    rng = np.random.default_rng(fx.size * 7 + fx.exp + 1000 * fmt.exp_bits)
    n = 300
    raw = _rand_raw(rng, fx, n)
    x = Fixed_from_raw(raw, fx)
    vals = x.to_fractions()
    for mode in MODES:
        got = Float.from_fixed(x, fmt, rounding=mode).bits
        for i in range(n):
            assert int(got[i]) == R.encode(vals[i], _rfmt(fmt), mode), (mode, int(raw[i]), hex(int(got[i])))


def Fixed_from_raw(raw, fx):
    return ff.Fixed.from_raw(raw, fx)


@pytest.mark.parametrize("fx", [FixedFormat(64, 61), FixedFormat(62, 61), FixedFormat(64, 0, False),
                                FixedFormat(57, 90), FixedFormat(64, 63)], ids=str)
def test_from_wide_fixed_near_ties_vs_fraction(fx):
    """Fixed values of 54..64 significant bits (the fast engine rounds them to odd at 53 bits,
    then to binary32): exact binary32 midpoints and their neighbours +-1, +-2^29 raw units,
    in every mode, against the Fraction reference."""
    rng = np.random.default_rng(fx.size + fx.exp)
    top = fx.size - (1 if fx.signed else 0)
    raws = []
    for _ in range(120):
        L = int(rng.integers(54, top + 1))                 # significant bits of the raw value
        sig = int(rng.integers(1 << 23, 1 << 24))
        mid = ((2 * sig + 1) << (L - 25))                   # a binary32 midpoint, L bits
        for d in (0, 1, -1, 1 << 29, -(1 << 29), int(rng.integers(0, 1 << (L - 25)))):
            v = mid + d
            if v <= fx.max_raw:
                raws.append(v)
                if fx.signed:
                    raws.append(-v)
    raw = np.array(raws, dtype=object).astype(np.uint64 if not fx.signed else np.int64)
    x = Fixed_from_raw(raw, fx)
    vals = x.to_fractions()
    for mode in MODES:
        got = Float.from_fixed(x, FLOAT32, rounding=mode).bits
        for i in range(len(raws)):
            assert int(got[i]) == R.encode(vals[i], _rfmt(FLOAT32), mode), (mode, raws[i])


# -- ldexp / frexp -----------------------------------------------------------------
@pytest.mark.parametrize("fmt", [FLOAT32, FLOAT16, BFLOAT16, FloatFormat(4, 3), FLOAT64],
                         ids=lambda f: f.name)
def test_ldexp_vs_fraction(fmt):
    rng = np.random.default_rng(fmt.width)
    n = 1500
    bits = _rand_bits(rng, fmt, n)
    span = fmt.exp_mask + fmt.precision + 4
    k = rng.integers(-span, span + 1, n)
    f = _rfmt(fmt)
    x = Float.from_bits(bits, fmt)
    for mode in MODES:
        with ff.rounding(mode):
            got = ff.ldexp(x, k).bits
        for i in range(n):
            v, s = R.value(int(bits[i]), f)
            g = int(got[i])
            if v == "nan":
                assert g == int(bits[i]) | fmt.quiet_bit
            elif isinstance(v, str) or v == 0:
                assert g == int(bits[i])
            else:
                assert g == R.encode(v * Fraction(2) ** int(k[i]), f, mode, s), (mode, hex(int(bits[i])), k[i])


def test_ldexp_extreme_n_and_fixed_n():
    x = Float.from_float(np.array([1.0, -3.0, 1e-45, 3e38], np.float32))
    big = ff.Fixed.from_raw(np.array([10 ** 12, -10 ** 12, 10 ** 12, -10 ** 12]), FixedFormat(64, 0))
    r = ff.ldexp(x, big).to_numpy()
    assert list(r) == [np.inf, -0.0, np.inf, 0.0] and np.signbit(r[1])
    n8 = ff.Fixed.from_raw(np.array([3, -2, 127, -128], dtype=np.int64), FixedFormat(8, 0))
    assert np.array_equal(ff.ldexp(x, n8).to_numpy(),
                          np.ldexp(x.to_numpy(), np.array([3, -2, 127, -128])))
    with pytest.raises(ValueError, match="exp"):
        ff.ldexp(x, ff.Fixed.from_raw(np.array([1]), FixedFormat(8, 2)))


def test_ldexp_binary32_matches_numpy():
    rng = np.random.default_rng(5)
    bits = rng.integers(0, 1 << 32, 200000, dtype=np.uint64)
    k = rng.integers(-300, 300, 200000)
    x = bits.astype(np.uint32).view(np.float32)
    ok = ~np.isnan(x)
    with np.errstate(all="ignore"):
        want = np.ldexp(x, k.astype(np.int32)).astype(np.float32)
    got = ff.ldexp(Float.from_bits(bits, FLOAT32), k).bits
    assert np.array_equal(got[ok], want.view(np.uint32)[ok])


@pytest.mark.parametrize("fmt", [FLOAT32, FLOAT16, FloatFormat(2, 3), FloatFormat(4, 3), FLOAT64],
                         ids=lambda f: f.name)
def test_frexp_exact(fmt):
    rng = np.random.default_rng(3 + fmt.width)
    bits = _rand_bits(rng, fmt, 3000)
    bits[:4] = [0, fmt.sign_bit, 1, fmt.sign_bit | fmt.inf_bits]
    m, e = ff.frexp(Float.from_bits(bits, fmt))
    f = _rfmt(fmt)
    for b, mb, ee in zip(bits, m.bits, e.raw):
        v, s = R.value(int(b), f)
        mv, ms = R.value(int(mb), f)
        if v == "nan":
            assert int(mb) == int(b) | fmt.quiet_bit and ee == 0
        elif isinstance(v, str) or v == 0:
            assert int(mb) == int(b) and ee == 0
        elif fmt.bias >= 2:
            assert Fraction(1, 2) <= abs(mv) < 1 and mv * Fraction(2) ** int(ee) == v and ms == s
        else:    # 2 exponent bits: 0.5 is subnormal; m is rounded (nearest-even)
            assert R.encode(v / Fraction(2) ** int(ee), f, "half_even") == int(mb)
    assert e.fmt == FixedFormat(16, 0)


# -- engines agree (bits and cycles) ---------------------------------------------------
def _both(fn):
    out = []
    for eng in ("fast", "microcode"):
        with ff.engine(eng), ff.count_cycles() as c:
            r = fn()
        out.append((r, c.cycles))
    return out


def _eq(a, b):
    if isinstance(a, tuple):
        return all(_eq(x, y) for x, y in zip(a, b))
    va = a.bits if isinstance(a, Float) else a.raw
    vb = b.bits if isinstance(b, Float) else b.raw
    return va.dtype == vb.dtype and np.array_equal(va, vb)


@pytest.mark.parametrize("ftz", [False, True])
@pytest.mark.parametrize("fmt", [FLOAT32, FLOAT16, FloatFormat(4, 3), FLOAT64], ids=lambda f: f.name)
def test_engines_agree(fmt, ftz):
    rng = np.random.default_rng(17 + fmt.width + ftz)
    n = 3000
    bits = _rand_bits(rng, fmt, n)
    x = Float.from_bits(bits, fmt)
    span = fmt.exp_mask + fmt.precision + 4
    kk = rng.integers(-span, span + 1, n)
    cases = [lambda: ff.frexp(x), lambda: ff.ldexp(x, kk)]
    for fx in FIXED_FMTS[:6]:
        xb = Float.from_bits(_rand_for_fixed(rng, fmt, fx, n), fmt)
        raw = Fixed_from_raw(_rand_raw(rng, fx, n), fx)
        cases += [lambda xb=xb, fx=fx: xb.to_fixed(fx, "half_even", "saturate"),
                  lambda xb=xb, fx=fx: xb.to_fixed(fx, "down", "wrap"),
                  lambda raw=raw: Float.from_fixed(raw, fmt)]
    for mode in ("half_even", "up", "zero"):
        with ff.rounding(mode), flush_to_zero(ftz):
            for fn in cases:
                (r1, c1), (r2, c2) = _both(fn)
                assert _eq(r1, r2) and c1 == c2 > 0


def test_where_float_and_fixed():
    rng = np.random.default_rng(2)
    a = Float.from_bits(_rand_bits(rng, FLOAT32, 1000), FLOAT32)
    b = Float.from_bits(_rand_bits(rng, FLOAT32, 1000), FLOAT32)
    cond = a < b
    (r1, c1), (r2, c2) = _both(lambda: ff.where(cond, a, b))
    # the enable-masked move: one flag load, one select per byte of binary32
    assert _eq(r1, r2) and c1 == c2 == ff.MICRO_OP_CYCLES["flag"] + 4 * ff.MICRO_OP_CYCLES["select"]
    assert np.array_equal(r1.bits, np.where(cond, a.bits, b.bits))
    s = ff.where(cond[:1], a, 2.5)
    assert np.array_equal(s.bits, np.where(cond[0], a.bits, np.float32(2.5).view(np.uint32)))
    fx = FixedFormat(24, 8)
    p = ff.Fixed.from_raw(rng.integers(fx.min_raw, fx.max_raw, 1000), fx)
    q = ff.Fixed.from_raw(rng.integers(fx.min_raw, fx.max_raw, 1000), fx)
    (r1, c1), (r2, c2) = _both(lambda: ff.where(p > q, p, q))
    assert _eq(r1, r2) and r1.fmt == fx and c1 == c2
    assert np.array_equal(r1.raw, np.maximum(p.raw, q.raw))
    w = ff.where(np.array([[True], [False]]), p[:3], -1.0)
    assert w.shape == (2, 3) and list(w.raw[1]) == [-256] * 3
    with pytest.raises(TypeError, match="formats differ"):
        ff.where(cond, a, a.to_format(FLOAT16))
    with pytest.raises(TypeError, match="convert"):
        ff.where(cond, a, p)


@pytest.mark.parametrize("dtype", [np.uint8, np.int8, np.uint16, np.int16, np.uint32, np.int32,
                                   np.int64, np.uint64])
def test_fast_select_kernel_is_np_where(dtype):
    """The fast engine's select (y + c (x - y) modulo the word on narrow words) equals
    np.where for every dtype, the words' extremes, broadcast scalars and both-scalar
    operands (whose difference is taken on the host)."""
    from fixedfloat.where import _fast
    rng = np.random.default_rng(np.dtype(dtype).itemsize)
    info = np.iinfo(dtype)
    x = rng.integers(info.min, info.max, 3000, dtype=dtype, endpoint=True)
    y = rng.integers(info.min, info.max, 3000, dtype=dtype, endpoint=True)
    x[:4], y[:4] = [info.min, info.max, info.min, info.max], [info.max, info.min, info.min, 0]
    c = rng.random(3000) < 0.5
    for a, b in ((x, y), (x[:1].reshape(()), y), (x, y[5:6]), (x[1:2].reshape(()), y[0:1].reshape(())),
                 (x[:1], y[1:2])):
        got = _fast(c, a, b)
        assert got.dtype == np.dtype(dtype) and np.array_equal(got, np.where(c, a, b))


# -- the fast engine's native (numpy float) paths: edge cases vs Fractions ------------
def _encode_ftz(x: Fraction, f, mode):
    """Flush-to-zero rounding: round with an unbounded exponent (a wider
    exponent field), then a result below 2**emin becomes a signed zero."""
    if x == 0:
        return 0
    wide = R.Fmt(f.e + 3, f.m)
    v, _ = R.value(R.encode(x, wide, mode), wide)
    if abs(v) < Fraction(2) ** f.emin:
        return (1 if x < 0 else 0) << (f.w - 1)
    return R.encode(x, f, mode)


def _tie_raws(rng, n, bits):
    """Signed raws with exactly ``bits`` significant bits (odd: the last one is
    set), some shifted left: halfway cases when ``bits`` = precision + 1."""
    top = np.int64(1) << np.int64(bits - 1)
    r = top | (rng.integers(0, 1 << (bits - 2), n).astype(np.int64) << 1) | 1
    sh = rng.integers(0, 63 - bits, n)
    r = np.where(rng.random(n) < 0.5, r, r << sh)
    return np.where(rng.random(n) < 0.5, r, -r)


@pytest.mark.parametrize("ftz", [False, True])
@pytest.mark.parametrize("fx", [FixedFormat(64, 0), FixedFormat(64, 160), FixedFormat(64, 172),
                                FixedFormat(64, -103), FixedFormat(32, 16), FixedFormat(40, 150)],
                         ids=str)
def test_from_fixed_binary32_ties_subnormals_overflow(fx, ftz):
    rng = np.random.default_rng(fx.exp + 500 + ftz)
    n = 250
    raw = np.concatenate([_tie_raws(rng, n, 25), _tie_raws(rng, n, 26),
                          rng.integers(-(1 << 62), 1 << 62, n)])
    if fx == FixedFormat(64, -103):          # the tie between max binary32 and 2**128
        raw[:4] = [(1 << 25) - 1, -((1 << 25) - 1), (1 << 25) - 2, -((1 << 24) - 1) * 2 - 1]
    if fx == FixedFormat(64, 160):           # just below 2**-126 = 2**34 units (ulp 2**10 units)
        j = np.arange(1, 3 * 1024, 7)
        raw = np.concatenate([raw, (1 << 34) - j, j - (1 << 34)])
    raw = np.clip(raw, fx.min_raw, fx.max_raw)
    x = ff.Fixed.from_raw(raw, fx)
    vals = x.to_fractions()
    f = _rfmt(FLOAT32)
    for mode in MODES:
        with flush_to_zero(ftz):
            got = Float.from_fixed(x, FLOAT32, rounding=mode).bits
        for i in range(len(raw)):
            want = _encode_ftz(vals[i], f, mode) if ftz else R.encode(vals[i], f, mode)
            assert int(got[i]) == want, (mode, int(raw[i]), hex(int(got[i])), hex(want))


def _edge_float_bits(rng, fmt, n):
    """Halves and near-halves after scaling, huge values, specials, subnormals."""
    b = _rand_bits(rng, fmt, n)
    m = fmt.man_bits
    e = rng.integers(fmt.bias - 3, fmt.bias + 70, n).astype(U64)
    b2 = (b & U64(fmt.sign_bit | ((1 << m) - 1))) | (e << U64(m))
    sub = b & U64(fmt.sign_bit | ((1 << m) - 1))                      # subnormals
    pick = rng.integers(0, 3, n)
    out = np.where(pick == 0, b, np.where(pick == 1, b2, sub)).astype(U64)
    out[:6] = [fmt.inf_bits, fmt.inf_bits | fmt.sign_bit, fmt.default_nan, fmt.inf_bits | 1,
               fmt.sign_bit, fmt.max_bits | fmt.sign_bit]
    out[6:10] = [1, fmt.sign_bit | 1, 2, fmt.sign_bit | 3]            # tiniest subnormals
    return out


@pytest.mark.parametrize("ftz", [False, True])
@pytest.mark.parametrize("fx", [FixedFormat(32, 16), FixedFormat(15, 0), FixedFormat(24, 16),
                                FixedFormat(64, 0), FixedFormat(64, 0, False), FixedFormat(63, 0, False),
                                FixedFormat(62, 4, False), FixedFormat(40, 150), FixedFormat(20, -3)],
                         ids=str)
@pytest.mark.parametrize("fmt", [FLOAT32, FLOAT64], ids=lambda f: f.name)
def test_to_fixed_native_edges_vs_fraction(fmt, fx, ftz):
    rng = np.random.default_rng(fx.size * 17 + fx.exp + fmt.width + ftz)
    n = 240
    bits = np.concatenate([_edge_float_bits(rng, fmt, n), _rand_for_fixed(rng, fmt, fx, n)])
    x = Float.from_bits(bits, fmt)
    f = _rfmt(fmt)
    for mode in MODES:
        for ov in ("wrap", "saturate"):
            with flush_to_zero(ftz):
                got = x.to_fixed(fx, rounding=mode, overflow=ov).raw
            for i in range(len(bits)):
                b = int(bits[i])
                if ftz and R.value(b, f)[0] != "nan" and (b >> fmt.man_bits) & fmt.exp_mask == 0:
                    b &= fmt.sign_bit                                   # reads as a signed zero
                assert int(got[i]) == ref_to_fixed(b, fmt, fx, mode, ov), (mode, ov, hex(int(bits[i])))


@pytest.mark.parametrize("ftz", [False, True])
def test_ldexp_binary32_modes_ftz_vs_fraction(ftz):
    rng = np.random.default_rng(77 + ftz)
    n = 1500
    fmt = FLOAT32
    bits = _rand_bits(rng, fmt, n)
    e = rng.integers(0, 30, n).astype(U64)                 # land near the subnormal boundary
    bits[: n // 2] = (bits[: n // 2] & U64(fmt.sign_bit | ((1 << 23) - 1))) | (e[: n // 2] << U64(23))
    k = rng.integers(-60, 30, n)
    k[n // 2:] = rng.integers(-400, 400, n - n // 2)
    f = _rfmt(fmt)
    x = Float.from_bits(bits, fmt)
    for mode in MODES:
        with ff.rounding(mode), flush_to_zero(ftz):
            got = ff.ldexp(x, k).bits
        for i in range(n):
            b = int(bits[i])
            v, s = R.value(b, f)
            if ftz and v != "nan" and (b >> 23) & 0xFF == 0:
                v, b = 0, b & fmt.sign_bit
            g = int(got[i])
            if v == "nan":
                assert g == b | fmt.quiet_bit
            elif isinstance(v, str) or v == 0:
                assert g == b
            else:
                x2 = v * Fraction(2) ** int(k[i])
                assert g == (_encode_ftz(x2, f, mode) if ftz else R.encode(x2, f, mode)), \
                    (mode, hex(b), int(k[i]), hex(g))


@pytest.mark.parametrize("fmt", [FLOAT32, FLOAT64], ids=lambda f: f.name)
def test_frexp_ftz(fmt):
    rng = np.random.default_rng(9 + fmt.width)
    bits = _edge_float_bits(rng, fmt, 600)
    f = _rfmt(fmt)
    with flush_to_zero():
        m, e = ff.frexp(Float.from_bits(bits, fmt))
    for b, mb, ee in zip(bits, m.bits, e.raw):
        b = int(b)
        v, s = R.value(b, f)
        if v != "nan" and (b >> fmt.man_bits) & fmt.exp_mask == 0:
            v, b = 0, b & fmt.sign_bit                          # flushed: a signed zero
        if v == "nan":
            assert int(mb) == b | fmt.quiet_bit and ee == 0
        elif isinstance(v, str) or v == 0:
            assert int(mb) == b and ee == 0
        else:
            mv, ms = R.value(int(mb), f)
            assert Fraction(1, 2) <= abs(mv) < 1 and mv * Fraction(2) ** int(ee) == v and ms == s


@pytest.mark.parametrize("fmt", [FLOAT32, FLOAT64], ids=lambda f: f.name)
def test_native_matches_int_path(fmt):
    """The fast engine's native and exact-integer paths agree on many lanes
    (the integer path is itself checked against Fractions above)."""
    from fixedfloat import float_convert as fc
    rng = np.random.default_rng(2024 + fmt.width)
    n = 20000
    fxs = [FixedFormat(32, 16), FixedFormat(64, 32), FixedFormat(16, 0, False), FixedFormat(64, -20)]
    for ftz in (False, True):
        for fx in fxs:
            bits = np.concatenate([_edge_float_bits(rng, fmt, n), _rand_for_fixed(rng, fmt, fx, n)])
            raw = _rand_raw(rng, fx, 2000)
            for mode in MODES:
                for ov in ("wrap", "saturate"):
                    a = fc._fast_to_fixed(bits, fmt, fx, mode, ov, ftz)
                    b = fc._int_to_fixed(bits, fmt, fx, mode, ov, ftz)
                    assert a.dtype == b.dtype and np.array_equal(a, b), (fx, mode, ov, ftz)
                a = fc._fast_from_fixed(raw, fx, fmt, mode, ftz)
                b = fc._int_from_fixed(raw, fx, fmt, mode, ftz)
                assert np.array_equal(a.astype(U64), b), (fx, mode, ftz)
        k = rng.integers(-1100, 1100, 2 * n)
        for mode in MODES:
            a = fc._fast_ldexp(bits, k, fmt, mode, ftz)
            b = fc._int_ldexp(bits, k, fmt, mode, ftz)
            assert np.array_equal(a.astype(U64), b), (mode, ftz)
            am, ae = fc._fast_frexp(bits, fmt, mode, ftz)
            bm, be = fc._int_frexp(bits, fmt, mode, ftz)
            assert np.array_equal(am.astype(U64), bm) and np.array_equal(ae, be), (mode, ftz)


@pytest.mark.parametrize("ftz", [False, True])
def test_engines_agree_all_modes_binary32(ftz):
    rng = np.random.default_rng(31 + ftz)
    n = 1500
    bits = _edge_float_bits(rng, FLOAT32, n)
    x = Float.from_bits(bits, FLOAT32)
    kk = rng.integers(-300, 300, n)
    cases = [lambda: ff.frexp(x), lambda: ff.ldexp(x, kk)]
    for fx in (FixedFormat(32, 16), FixedFormat(64, 32), FixedFormat(24, 16)):
        raw = Fixed_from_raw(_rand_raw(rng, fx, n), fx)
        for ov in ("wrap", "saturate"):
            cases.append(lambda fx=fx, ov=ov: x.to_fixed(fx, ff.current_rounding(), ov))
        cases.append(lambda raw=raw: Float.from_fixed(raw, FLOAT32))
    for mode in ("down", "half_away", "half_up"):
        with ff.rounding(mode), flush_to_zero(ftz):
            for fn in cases:
                (r1, c1), (r2, c2) = _both(fn)
                assert _eq(r1, r2) and c1 == c2 > 0


def test_direct_int64_to_float32_cast_and_its_fallback_vs_fraction(monkeypatch):
    """from_fixed to binary32 nearest-even takes the CPU's int64 -> float32 cast where
    ``int64_to_float32_rounds_once`` found it a single rounding; with the check failing (a CPU
    rounding through float64) the round-to-odd path runs.  Both give the Fraction
    reference's bits on binary32 ties, their neighbours and the double-rounding traps."""
    from fixedfloat import float_convert as C
    assert C._rn24(-((1 << 60) + (1 << 36) + 1)) == -((1 << 60) + (1 << 37))
    assert C._rn24((1 << 60) + (1 << 36)) == 1 << 60 and C._rn24(7) == 7
    rng = np.random.default_rng(31)
    raws = [v for k in range(25, 63)
            for v in ((1 << k) + (1 << (k - 24)) + 1, (1 << k) + (1 << (k - 24)),
                      (1 << k) + 3 * (1 << (k - 24)), (1 << k) + (1 << (k - 24)) - 1)]
    raws = np.array(raws + [-v for v in raws] + list(rng.integers(-(1 << 62), 1 << 62, 500)),
                    np.int64)
    for fx in (FixedFormat(64, 60), FixedFormat(63, 0), FixedFormat(64, 126), FixedFormat(64, -64)):
        x = ff.Fixed.from_raw(raws >> (64 - fx.size) if fx.size < 64 else raws, fx)
        want = [R.encode(v, _rfmt(FLOAT32), "half_even") for v in x.to_fractions()]
        assert C._direct_f32(fx, FLOAT32, "half_even") == C.int64_to_float32_rounds_once()
        assert Float.from_fixed(x, FLOAT32).bits.tolist() == want, fx
        monkeypatch.setattr(C, "int64_to_float32_rounds_once", lambda: False)
        assert not C._direct_f32(fx, FLOAT32, "half_even")
        assert Float.from_fixed(x, FLOAT32).bits.tolist() == want, fx
        monkeypatch.undo()


@pytest.mark.parametrize("ftz", [False, True])
@pytest.mark.parametrize("mode", ["half_even", "zero", "down", "up"])
def test_binary64_to_binary32_on_the_cpu_vs_fraction(mode, ftz):
    """binary64 -> binary32 in nearest-even and the FPU's directions, with and without
    flush-to-zero (float_native.narrow; the tiny lanes by the integer path), against the
    Fraction reference: binary32 ties and their binary64 neighbours in every binade, the
    flush boundary 2^-126 and its midpoint from below, the overflow edge, binary64
    subnormals and random encodings; NaNs and infinities against the integer path."""
    from fixedfloat import float_fast as F
    rng = np.random.default_rng(64 + ftz)
    vals = []
    for e in list(range(-152, -120)) + list(range(-5, 5)) + list(range(124, 129)):
        sig = rng.integers(1 << 23, 1 << 24, 8)
        for s in sig:
            mid = (2 * int(s) + 1) * 2.0 ** (e - 24)          # a binary32 midpoint
            vals += [mid, np.nextafter(mid, 0), np.nextafter(mid, np.inf)]
    edge = 2.0 ** -126
    vals += [edge, np.nextafter(edge, 0), edge - 2.0 ** -151, np.nextafter(edge - 2.0 ** -151, 0),
             np.nextafter(edge - 2.0 ** -151, 1), 2.0 ** -149, 2.0 ** -150, 5e-324, 2.2e-308,
             float(np.finfo(np.float32).max), 2.0 ** 128 - 2.0 ** 103, 2.0 ** 128, 1e300, 0.0]
    bits = np.array(vals, np.float64).view(np.uint64)
    bits = np.concatenate([bits, bits | np.uint64(1 << 63),
                           rng.integers(0, FLOAT64.inf_bits, 20000, dtype=np.uint64)])
    specials = np.array([FLOAT64.inf_bits, FLOAT64.inf_bits | (1 << 63), FLOAT64.default_nan,
                         FLOAT64.inf_bits + 5, FLOAT64.inf_bits | (1 << 51) | (3 << 29)], np.uint64)
    with ff.rounding(mode), flush_to_zero(ftz):
        got = Float.from_bits(bits, FLOAT64).to_format(FLOAT32).bits
        got_sp = Float.from_bits(specials, FLOAT64).to_format(FLOAT32).bits
    for g, b, v in zip(got, bits, (Fraction(float(x)) for x in bits.view(np.float64))):
        want = _encode_ftz(v, _rfmt(FLOAT32), mode) if ftz else R.encode(v, _rfmt(FLOAT32), mode)
        if v == 0:                                    # a Fraction has no sign: the operand's
            want = int(b >> np.uint64(63)) << 31
        assert int(g) == want, (mode, ftz, v, hex(int(g)), hex(want))
    assert got_sp.tolist() == F._exact_convert(specials, FLOAT64, FLOAT32, mode, ftz).tolist()


@pytest.mark.parametrize("src", [FLOAT16, BFLOAT16], ids=lambda f: f.name)
def test_widening_every_16_bit_encoding_vs_fraction(src):
    """binary16 / bfloat16 -> binary32 / binary64 (exact widenings: the carrier's decoded value
    is the result, float_carrier's ``exact`` kernel) for all 65536 encodings, every rounding
    mode, with and without flush-to-zero: finite values against the Fraction reference (exact,
    so one encoding for every mode; a flushed subnormal is a zero of its sign), infinities
    and NaNs (quieted, top payload bits kept) against the integer path."""
    from fixedfloat import float_fast as F
    bits = np.arange(1 << 16, dtype=np.uint64)
    decoded = [R.value(int(b), _rfmt(src)) for b in bits]
    finite = np.array([not isinstance(v, str) for v, _ in decoded])
    mag = bits & np.uint64((1 << (src.width - 1)) - 1)
    sub = (mag > 0) & (mag < (1 << src.man_bits))
    for dst in (FLOAT32, FLOAT64):
        want = np.array([(s << (dst.width - 1)) if isinstance(v, str) or v == 0
                         else R.encode(v, _rfmt(dst), "half_even") for v, s in decoded], np.uint64)
        signed_zero = (bits >> np.uint64(src.width - 1)) << np.uint64(dst.width - 1)
        for ftz in (False, True):
            w = np.where(sub, signed_zero, want) if ftz else want
            for mode in ("half_even", "zero", "down", "up", "half_away", "half_up", "odd"):
                with ff.rounding(mode), flush_to_zero(ftz):
                    got = Float.from_bits(bits, src).to_format(dst).bits.astype(np.uint64)
                assert np.array_equal(got[finite], w[finite]), (src.name, dst.name, mode, ftz)
                assert np.array_equal(got[~finite], F._exact_convert(bits[~finite], src, dst,
                                                                     mode, ftz))

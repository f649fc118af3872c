"""The rounding modes "odd" and "stochastic" on every Float op and conversion and on Fixed
casts, both engines, against the exact rational references (rational_ref.py,
tests/fixed/reference.py).

For "stochastic" the lanes' random numbers are recomputed here from their documented definition
(fixedfloat/rounding.py: the top 7 bits of splitmix64(splitmix64(splitmix64(seed + g) ^ seq) +
g * (lane + 1)), g = 0x9E3779B97F4A7C15) and handed to the reference, which rounds the magnitude
up iff the number is below ro7 of the discarded fraction.  The expected value of stochastic
rounding is checked exactly (all 128 random numbers, both engines) and, through the public API,
as a mean over many seeds.
"""
import importlib
from fractions import Fraction

import numpy as np
import pytest

import fixedfloat as ff
from fixedfloat import FixedFormat, Float, float_fast as F, float_microcode as M
from fixedfloat import fixed_fast, fixed_microcode
from fixedfloat.float_format import BFLOAT16, FLOAT16, FLOAT32, FLOAT64, FloatFormat
from fixedfloat.floating import flush_to_zero

from fixedfloat.reference import fixed_rational as FXR
from fixedfloat.reference import float_rational as Q
from .test_convert import _rand_bits, _rand_for_fixed, _rand_raw, _rfmt
from .test_microcode_modes import boundary, random_bits


RND = importlib.import_module("fixedfloat.rounding")
U64 = np.uint64
NEW = ["odd", "stochastic"]
OPS = ["add", "sub", "mul", "div", "sqrt"]
# every program family: byte-aligned, right-aligned, raw ftz, generic (binary64, p > 24,
# 9 exponent bits), byte-aligned with a wide exponent (add byte layout, mul/div generic), tiny
FORMATS = [FLOAT32, BFLOAT16, FLOAT16, FloatFormat(6, 17), FLOAT64, FloatFormat(8, 24),
           FloatFormat(9, 14), FloatFormat(11, 15), FloatFormat(4, 3), FloatFormat(3, 4),
           FloatFormat(2, 3)]
_M64 = (1 << 64) - 1
_G = 0x9E3779B97F4A7C15


def _mix(z):
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9 & _M64
    z = (z ^ (z >> 27)) * 0x94D049BB133111EB & _M64
    return z ^ (z >> 31)


def numbers(seed, seq, lanes):
    """The documented random numbers, from Python ints (independent of the library)."""
    key = _mix(_mix((seed + _G) & _M64) ^ seq)
    return [_mix((key + _G * (i + 1)) & _M64) >> 57 for i in range(lanes)]


def test_random_numbers_are_the_documented_ones():
    for seed, seq, lanes in ((0, 0, 5), (7, 3, 300), (2 ** 64 - 1, 12345, 40)):
        assert RND.random_bytes(seed, seq, lanes).tolist() == numbers(seed, seq, lanes)
    u = np.array(numbers(7, 0, 20000))
    assert u.min() == 0 and u.max() == 127 and abs(u.mean() - 63.5) < 1.0


def operands(fmt, seed, n=1500):
    rng = np.random.default_rng(seed)
    c = boundary(fmt)
    pick = rng.integers(0, len(c), (2, n // 3))
    a = np.concatenate([c[pick[0]], random_bits(rng, fmt, n)])
    b = np.concatenate([c[pick[1]], random_bits(rng, fmt, n)])
    return a.astype(U64), b.astype(U64)


def _bound(mode, seed=5, seq=0):
    return RND.Stochastic(seed, seq) if mode == "stochastic" else mode


def _agree(got, refs, fmt, what):
    isnan = np.array([r == "nan" for r in refs])
    want = np.array([0 if r == "nan" else r for r in refs], dtype=U64)
    got_nan = (got & U64(fmt.sign_bit - 1)) > U64(fmt.inf_bits)
    bad = np.flatnonzero(np.where(isnan, ~got_nan, got != want))
    assert bad.size == 0, (what, [(i, hex(int(got[i])), refs[i]) for i in bad[:5]])


@pytest.mark.parametrize("mode", NEW)
@pytest.mark.parametrize("fmt", FORMATS, ids=lambda f: f.name)
def test_arithmetic_vs_rational_reference(fmt, mode):
    a, b = operands(fmt, 17 * fmt.width + NEW.index(mode))
    f = Q.Fmt(fmt.exp_bits, fmt.man_bits)
    u = numbers(5, 0, len(a)) if mode == "stochastic" else [None] * len(a)
    for op in OPS:
        refs = [Q.op(op, int(x), None if op == "sqrt" else int(y), f, mode, r)
                for x, y, r in zip(a, b, u)]
        for engine in (M, F):
            m = _bound(mode)
            got = engine.sqrt(a, fmt, m) if op == "sqrt" else getattr(engine, op)(a, b, fmt, m)
            _agree(np.asarray(got, U64), refs, fmt, (engine.__name__, op))


@pytest.mark.parametrize("mode", NEW)
@pytest.mark.parametrize("fmt", FORMATS, ids=lambda f: f.name)
def test_engines_agree_with_flush_to_zero(fmt, mode):
    a, b = operands(fmt, 3 + fmt.width, 600)
    for op in OPS:
        args = (a,) if op == "sqrt" else (a, b)
        got = getattr(M, op)(*args, fmt, _bound(mode, 9), True)
        want = getattr(F, op)(*args, fmt, _bound(mode, 9), True)
        assert np.array_equal(got, want), (op, np.flatnonzero(got != want)[:5])


# -- through the public API, both engines, one seed --------------------------------------
def _value_bits(got):
    return np.asarray(got).reshape(-1).astype(U64)


@pytest.mark.parametrize("engine", ["microcode", "fast"])
@pytest.mark.parametrize("mode", NEW)
def test_float_ops_in_a_seeded_block(mode, engine):
    """Every op of a block takes the next sequence number: op k of ``rounding("stochastic",
    seed=s)`` reads numbers(s, k, lane)."""
    fmt = FLOAT32
    a, b = operands(fmt, 99, 300)
    x, y = Float.from_bits(a, fmt), Float.from_bits(b, fmt)
    f = Q.Fmt(8, 23)
    block = ff.rounding("stochastic", seed=21) if mode == "stochastic" else ff.rounding(mode)
    with ff.engine(engine), block:
        results = [x + y, x - y, x * y, x / y, ff.sqrt(x)]
    for seq, (op, res) in enumerate(zip(OPS, results)):
        u = numbers(21, seq, len(a)) if mode == "stochastic" else [None] * len(a)
        refs = [Q.op(op, int(p), None if op == "sqrt" else int(q), f, mode, r)
                for p, q, r in zip(a, b, u)]
        _agree(_value_bits(res.bits), refs, fmt, op)


@pytest.mark.parametrize("mode", NEW)
@pytest.mark.parametrize("src,dst", [(FLOAT32, FLOAT16), (FLOAT64, FLOAT32), (FLOAT32, BFLOAT16),
                                     (FLOAT16, FloatFormat(4, 3)), (FLOAT64, FloatFormat(8, 24))],
                         ids=lambda f: f.name)
def test_to_format(src, dst, mode):
    rng = np.random.default_rng(src.width + dst.width)
    bits = _rand_bits(rng, src, 800)
    fs, fd = _rfmt(src), _rfmt(dst)
    u = numbers(8, 0, len(bits))
    for engine in ("microcode", "fast"):
        with ff.engine(engine):
            got = _value_bits(Float.from_bits(bits, src).to_format(
                dst, rounding=mode, seed=8 if mode == "stochastic" else None).bits)
        for i, b in enumerate(bits):
            v, s = Q.value(int(b), fs)
            if v == "nan":
                assert (int(got[i]) & ((1 << (fd.w - 1)) - 1)) > (((1 << fd.e) - 1) << fd.m)
            elif isinstance(v, str):
                assert int(got[i]) == (s << (fd.w - 1)) | (((1 << fd.e) - 1) << fd.m)
            else:
                assert int(got[i]) == Q.encode(v, fd, mode, s, u[i]), (engine, hex(int(b)))


def _ref_to_fixed(bits, fmt, fx, mode, overflow, r):
    v, s = Q.value(int(bits), _rfmt(fmt))
    if v == "nan":
        return 0
    if isinstance(v, str):
        return fx.min_raw if s else fx.max_raw
    n = Q._rnd_int(v * Fraction(2) ** fx.exp, mode, r)
    if overflow == "saturate":
        return min(max(n, fx.min_raw), fx.max_raw)
    n %= 1 << fx.size
    return n - (1 << fx.size) if fx.signed and n > fx.max_raw else n


@pytest.mark.parametrize("mode", NEW)
@pytest.mark.parametrize("fmt,fx", [(FLOAT32, FixedFormat(16, 8)), (FLOAT64, FixedFormat(64, 32)),
                                    (FLOAT16, FixedFormat(13, 3)), (FLOAT32, FixedFormat(24, -5)),
                                    (BFLOAT16, FixedFormat(8, 0, False))], ids=str)
def test_to_fixed(fmt, fx, mode):
    rng = np.random.default_rng(fx.size + fmt.width)
    bits = _rand_for_fixed(rng, fmt, fx, 500)
    u = numbers(4, 0, len(bits))
    for engine in ("microcode", "fast"):
        for ov in ("wrap", "saturate"):
            with ff.engine(engine):
                got = Float.from_bits(bits, fmt).to_fixed(fx, rounding=mode, overflow=ov,
                                                          seed=4 if mode == "stochastic" else None)
            want = [_ref_to_fixed(b, fmt, fx, mode, ov, r) for b, r in zip(bits, u)]
            assert [int(g) for g in got.raw] == want, (engine, ov)


@pytest.mark.parametrize("mode", NEW)
@pytest.mark.parametrize("fmt,fx", [(FLOAT32, FixedFormat(32, 9)), (FLOAT64, FixedFormat(64, 70)),
                                    (FLOAT16, FixedFormat(24, -5)), (FloatFormat(4, 3), FixedFormat(16, 8))],
                         ids=str)
def test_from_fixed(fmt, fx, mode):
    rng = np.random.default_rng(fx.size * 3 + fmt.width)
    x = ff.Fixed.from_raw(_rand_raw(rng, fx, 400), fx)
    vals = x.to_fractions()
    u = numbers(6, 0, len(vals))
    for engine in ("microcode", "fast"):
        with ff.engine(engine):
            got = Float.from_fixed(x, fmt, rounding=mode, seed=6 if mode == "stochastic" else None).bits
        want = [Q.encode(v, _rfmt(fmt), mode, 0, r) for v, r in zip(vals, u)]
        assert [int(g) for g in got] == want, engine


@pytest.mark.parametrize("mode", NEW)
@pytest.mark.parametrize("fmt", [FLOAT32, FLOAT16, FLOAT64, FloatFormat(4, 3)], ids=lambda f: f.name)
def test_ldexp_and_rint(fmt, mode):
    rng = np.random.default_rng(fmt.width + 1)
    bits = _rand_bits(rng, fmt, 600)
    span = fmt.exp_mask + fmt.precision + 4
    k = rng.integers(-span, span + 1, len(bits))
    f = _rfmt(fmt)
    for engine in ("microcode", "fast"):
        block = ff.rounding("stochastic", seed=3) if mode == "stochastic" else ff.rounding(mode)
        with ff.engine(engine), block:
            scaled = _value_bits(ff.ldexp(Float.from_bits(bits, fmt), k).bits)
            integral = _value_bits(ff.rint(Float.from_bits(bits, fmt)).bits)
        u0, u1 = numbers(3, 0, len(bits)), numbers(3, 1, len(bits))
        for i, b in enumerate(bits):
            v, s = Q.value(int(b), f)
            if isinstance(v, str) or v == 0:
                continue                                   # specials: tests/float/test_convert.py
            assert int(scaled[i]) == Q.encode(v * Fraction(2) ** int(k[i]), f, mode, s, u0[i]), \
                (engine, "ldexp", hex(int(b)), k[i])
            assert int(integral[i]) == Q.encode(Fraction(Q._rnd_int(v, mode, u1[i])), f, mode, s), \
                (engine, "rint", hex(int(b)))


@pytest.mark.parametrize("mode", NEW)
def test_from_float(mode):
    rng = np.random.default_rng(11)
    x = np.concatenate([rng.standard_normal(500) * 10.0 ** rng.integers(-8, 8, 500),
                        rng.uniform(-4, 4, 300)])
    for fmt in (FLOAT32, FLOAT16, FloatFormat(4, 3)):
        got = Float.from_float(x, fmt, rounding=mode, seed=2 if mode == "stochastic" else None).bits
        u = numbers(2, 0, len(x))
        want = [Q.encode(Fraction(float(v)), _rfmt(fmt), mode, int(np.signbit(v)), r) for v, r in zip(x, u)]
        assert [int(g) for g in got] == want
    fx = FixedFormat(16, 5)
    got = ff.Fixed.from_float(x, fx, rounding=mode, overflow="saturate",
                              seed=2 if mode == "stochastic" else None)
    want = [FXR.to_fmt(Fraction(float(v)), (16, 5, True), mode, "saturate", r) for v, r in zip(x, u)]
    assert [int(g) for g in got.raw] == want


# -- Fixed casts ------------------------------------------------------------------------
CASTS = [((32, 16, True), (16, 8, True)), ((24, 0, False), (8, -3, True)), ((16, 8, True), (12, 1, False)),
         ((64, 32, True), (20, 6, True)), ((12, -2, True), (20, -9, False)), ((8, 7, True), (8, 1, True))]


@pytest.mark.parametrize("mode", NEW)
@pytest.mark.parametrize("src,dst", CASTS, ids=str)
def test_fixed_cast(src, dst, mode):
    rng = np.random.default_rng(src[0] * 100 + dst[0])
    lo, hi = FXR.lo_of(src), FXR.hi_of(src)
    raws = [lo, hi, 0, 1, lo + 1, hi - 1] + [int(rng.integers(0, 1 << 62)) % (hi - lo + 1) + lo
                                              for _ in range(700)]
    x = ff.Fixed.from_raw(np.array(raws, dtype=object), FixedFormat(*src))
    u = numbers(12, 0, len(raws))
    for engine in ("microcode", "fast"):
        for ov in ("wrap", "saturate"):
            with ff.engine(engine):
                got = ff.cast(x, FixedFormat(*dst), rounding=mode, overflow=ov,
                              seed=12 if mode == "stochastic" else None)
            want = [FXR.to_fmt(FXR.value(r, src), dst, mode, ov, w) for r, w in zip(raws, u)]
            assert [int(g) for g in got.raw] == want, (engine, ov)


# -- the expected value of stochastic rounding ------------------------------------------------
class _AllNumbers(RND.Stochastic):
    """"stochastic" whose lane i reads the number i mod 128: 128 lanes of one operand see
    every random number once (a test input, not the library's draw)."""

    def random(self, lanes):
        return (np.arange(lanes) % 128).astype(np.uint8)


def _ro7(d):
    top = (d * 64).numerator // (d * 64).denominator
    return Fraction(2 * top + (d * 64 != top), 128)


def _expected(x, lo, hi):
    """E[result] under the rule for the exact value x between neighbours lo, hi (|lo| <= |x|)."""
    return lo + _ro7((x - lo) / (hi - lo)) * (hi - lo)


@pytest.mark.parametrize("fmt", [FLOAT32, FLOAT16, FLOAT64, FloatFormat(4, 3)], ids=lambda f: f.name)
def test_stochastic_mean_over_all_numbers_is_exact(fmt):
    """Over the 128 random numbers the mean result is exactly lo + RO7(d) (hi - lo), where lo
    and hi are the exact result's neighbours toward and away from zero and d its place
    between them: + - * / on both engines (finite results)."""
    f = Q.Fmt(fmt.exp_bits, fmt.man_bits)
    pairs = [(int(p), int(q)) for p, q in zip(*operands(fmt, 5, 60))][-40:]
    exact = {"add": lambda x, y: x + y, "sub": lambda x, y: x - y, "mul": lambda x, y: x * y,
             "div": lambda x, y: x / y}
    checked = 0
    for op, fn in exact.items():
        for p, q in pairs:
            x, y = Q.value(p, f)[0], Q.value(q, f)[0]
            if isinstance(x, str) or isinstance(y, str) or (op == "div" and y == 0):
                continue
            v = fn(x, y)
            lo = Q.value(Q.encode(v, f, "zero"), f)[0]
            hi = Q.value(Q.encode(v, f, "up" if v > 0 else "down"), f)[0]
            if isinstance(lo, str) or isinstance(hi, str) or v == 0:
                continue                                   # overflow, or an exact zero
            want = v if lo == hi else _expected(v, lo, hi)
            a, b = np.full(128, p, U64), np.full(128, q, U64)
            for engine in (M, F):
                got = getattr(engine, op)(a, b, fmt, _AllNumbers(0, 0))
                vals = [Q.value(int(g), f)[0] for g in got]
                assert sum(vals, Fraction(0)) / 128 == want, (engine.__name__, op, hex(p), hex(q))
            checked += 1
    assert checked > 60


def test_stochastic_fixed_cast_mean_over_all_numbers_is_exact():
    src, dst = FixedFormat(32, 16), FixedFormat(16, 8)
    raws = np.array([12345, -12345, 7, -1, 0x7FFF00, -0x800000, 0x1280, 0x00C1, 0x7F_FFFF], np.int64)
    for r in raws:
        a = np.full(128, r, np.int64)
        x = Fraction(int(r), 1 << 16)
        lo = Fraction(FXR.round_frac(x * 256, "down"), 256)
        want = x if lo == x else _expected(x, lo, lo + Fraction(1, 256))
        for cast in (fixed_microcode.cast, fixed_fast.cast):
            got = cast(a, src, dst, _AllNumbers(0, 0), "wrap")
            mean = sum((Fraction(int(g), 256) for g in got), Fraction(0)) / 128
            if r == 0x7F_FFFF:                                # rounds up past 127.996: wraps
                assert sorted(set(int(g) for g in got)) == [-32768, 32767]
                continue
            assert mean == want, (cast.__module__, int(r))


def test_stochastic_mean_over_seeds_through_the_api():
    """The public API, many seeds: the mean of the rounded results is the rule's exact
    expectation (Fractions) within 5 standard errors, and that expectation is within 1/128 ulp
    of the exact value (an exact value stays exact)."""
    x = np.array([1.0 + 2.0 ** -25, 1.0 + 3 * 2.0 ** -26, 1.0 + 2.0 ** -24 - 2.0 ** -40,
                  -(1.0 + 0.3 * 2.0 ** -23), 3.0, 2.0 ** -130 * 1.37])
    seeds = range(400)
    sums = [Fraction(0)] * len(x)
    for s in seeds:
        got = Float.from_float(x, FLOAT32, rounding="stochastic", seed=s).to_numpy()
        sums = [t + Fraction(float(g)) for t, g in zip(sums, got)]
    f = Q.Fmt(8, 23)
    for i, v in enumerate(x):
        ex = Fraction(float(v))
        lo = Q.value(Q.encode(ex, f, "zero"), f)[0]
        hi = Q.value(Q.encode(ex, f, "up" if ex > 0 else "down"), f)[0]
        want = ex if lo == hi else _expected(ex, lo, hi)
        ulp = abs(hi - lo) or Fraction(1)
        assert abs(want - ex) < ulp / 128
        p = float(abs((want - lo) / (hi - lo))) if hi != lo else 0.0
        se = float(ulp) * (p * (1 - p) / len(seeds)) ** 0.5
        assert abs(float(sums[i] / len(seeds) - want)) <= 5 * se + 1e-300, (v, p)


# -- seeds ------------------------------------------------------------------------------
def test_seed_rules():
    x = Float.from_float(np.array([1.1, 2.2]), FLOAT32)
    q = ff.Fixed.from_float([1.3, -2.7], FixedFormat(16, 8))
    with pytest.raises(ValueError, match="seed"):
        with ff.rounding("stochastic"):
            pass
    with pytest.raises(ValueError, match="seed"):
        ff.cast(q, FixedFormat(8, 2), rounding="stochastic")
    with pytest.raises(ValueError, match="seed"):
        x.to_format(FLOAT16, rounding="stochastic")
    with pytest.raises(ValueError, match="seed"):
        ff.cast(q, FixedFormat(8, 2), rounding="half_even", seed=3)
    with pytest.raises(ValueError, match="seed"):
        with ff.rounding("zero", seed=3):
            pass
    with pytest.raises(ValueError, match="seed"):
        ff.cast(q, FixedFormat(8, 2), rounding="stochastic", seed=-1)
    a = ff.cast(q, FixedFormat(8, 2), rounding="stochastic", seed=3)
    b = ff.cast(q, FixedFormat(8, 2), rounding="stochastic", seed=3)
    assert np.array_equal(a.raw, b.raw)
    with ff.rounding("stochastic", seed=3):
        c = ff.cast(q, FixedFormat(8, 2), rounding="stochastic")        # the block's op 0
        d = x + x                                                         # op 1
        assert ff.current_rounding() == "stochastic"
    assert np.array_equal(c.raw, a.raw)
    with ff.rounding("stochastic", seed=3):
        ff.cast(q, FixedFormat(8, 2), rounding="stochastic")
        with ff.rounding("half_even"):
            e = x + x                                                     # not stochastic
        f2 = x + x                                                        # op 1 again
    assert np.array_equal(f2.bits, d.bits) and np.array_equal(e.bits, (x + x).bits)


def test_odd_overflow_and_double_rounding():
    """Round to odd overflows to the largest finite number, and rounding to odd at p + 2 bits
    then to nearest-even at p gives the correctly rounded result (Boldo & Melquiond)."""
    big = Float.from_float(np.array([3e38, -3e38]), FLOAT32)
    with ff.rounding("odd"):
        r = (big + big).to_numpy()
    assert list(r) == [np.finfo(np.float32).max, -np.finfo(np.float32).max]
    rng = np.random.default_rng(2)
    a = rng.standard_normal(4000).astype(np.float32)
    b = rng.standard_normal(4000).astype(np.float32) * np.float32(2.0 ** -12)
    wide = FloatFormat(8, 25)                                 # p + 2 = 26 bits
    x, y = Float.from_float(a, FLOAT32).to_format(wide), Float.from_float(b, FLOAT32).to_format(wide)
    with ff.rounding("odd"):
        s = x + y
    twice = s.to_format(FLOAT32, rounding="half_even").to_numpy()
    assert np.array_equal(twice, a + b)

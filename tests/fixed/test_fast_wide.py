"""The fast engine's wide fixed-point paths (fixedfloat/fixed_fast.py on int64 / uint64 words
and fixedfloat/int128.py's two uint64 limbs, no object arrays) against Python ints and the
exact reference (fixedfloat/reference/fixed_rational.py): 64-bit sums whose exact value needs
65 bits (split by parts), 64 x 64-bit products, 128 / 64-bit quotients, wide remainders,
64-bit square roots, comparisons of unsigned and signed 64-bit values, casts of unsigned
64-bit raws in every mode, scaled-up casts that wrap or saturate, and negation of 64-bit
values whose result needs the 64-bit cap."""
from __future__ import annotations

import random

import numpy as np
import pytest

import fixedfloat as ff
from fixedfloat import int128 as W
from fixedfloat.reference import fixed_rational as R
from fxhelp import BINARY, COMPARE, RING_OUT, UNARY, check, check_bool, fmt_id, fx
from fixedfloat.rounding import random_bytes


def numbers(seed, seq, n):
    return random_bytes(seed, seq, n).tolist()

T_, F_ = True, False
N = 12_000
U64 = np.uint64


# -- the two-limb module itself ----------------------------------------------------------------
def _py(v: W.W, unsigned=False):
    hi = [int(h) - (1 << 64) if int(h) >> 63 and not unsigned else int(h) for h in v.hi]
    return [h * (1 << 64) + int(l) for h, l in zip(hi, v.lo)]


def _words(rng, n, signed):
    edge = [0, 1, 2, (1 << 63) - 1, 1 << 63, (1 << 64) - 1, (1 << 32) - 1, 1 << 32]
    vals = edge + [rng.getrandbits(rng.choice((8, 32, 53, 63, 64))) for _ in range(n)]
    if signed:
        vals = [v - (1 << 64) if v >> 63 else v for v in vals]
        return np.array(vals, dtype=np.int64), vals
    return np.array(vals, dtype=U64), vals


def test_int128_arithmetic_vs_python_ints():
    rng = random.Random(5)
    for xs_signed, ys_signed in ((T_, T_), (T_, F_), (F_, T_), (F_, F_)):
        x, xv = _words(rng, 3000, xs_signed)
        y, yv = _words(rng, 3000, ys_signed)
        p = W.mul(x, y)
        assert _py(p, not (xs_signed or ys_signed)) == [a * b for a, b in zip(xv, yv)]
        if not (xs_signed or ys_signed):
            for s in (1, 64, 100):
                assert _py(W.shr(p, s), True) == [a * b >> s for a, b in zip(xv, yv)]
            continue
        a, b = W.from_raw(x), W.from_raw(y)
        assert _py(W.add(a, b)) == [u + v for u, v in zip(xv, yv)]
        assert _py(W.sub(a, b)) == [u - v for u, v in zip(xv, yv)]
        assert _py(W.neg(a)) == [-u for u in xv]
        assert W.compare(a, b).tolist() == [(u > v) - (u < v) for u, v in zip(xv, yv)]
        for s in (0, 1, 31, 63, 64, 65, 100, 127):
            sh = [(u << s) % (1 << 128) for u in _py(p)]
            assert _py(W.shl(p, s)) == [v - (1 << 128) if v >> 127 else v for v in sh]
            assert _py(W.sar(p, s)) == [v >> s for v in _py(p)]
        for c in (0, -1, 1 << 70, -(1 << 100), (1 << 63) - 1):
            assert W.less_const(p, c).tolist() == [v < c for v in _py(p)]
            assert W.greater_const(p, c).tolist() == [v > c for v in _py(p)]


def test_int128_division_vs_python_ints():
    rng = random.Random(7)
    n = 20000
    d = [max(1, rng.getrandbits(rng.choice((1, 8, 32, 53, 63, 64)))) for _ in range(n)]
    hi = [rng.randrange(0, x) for x in d]                # quotients below 2**64
    lo = [rng.getrandbits(64) for _ in range(n)]
    hi[:3], lo[:3] = [d[0] - 1, 0, d[2] - 1], [(1 << 64) - 1, 0, 0]
    q, r = W.divmod_u(W.W(np.array(hi, U64), np.array(lo, U64)), np.array(d, U64))
    nums = [h * (1 << 64) + l for h, l in zip(hi, lo)]
    assert [int(v) for v in q] == [a // b for a, b in zip(nums, d)]
    assert _py(r) == [a % b for a, b in zip(nums, d)]


# -- fixed-point operations on the wide paths --------------------------------------------------
PAIRS = [
    ((64, 32, T_), (64, 32, T_)),       # 65-bit sums (split), 128-bit products, 96/64 quotients
    ((64, 0, F_), (64, 0, F_)),         # unsigned 64-bit words: limbs for every op
    ((64, 0, F_), (64, 0, T_)),         # mixed signedness
    ((48, 16, T_), (48, 16, T_)),       # 96-bit products, 64/48 quotients
    ((63, 10, T_), (20, -5, F_)),
    ((64, 40, T_), (64, 0, T_)),        # aligned operand of 104 bits: sums and remainders in limbs
    ((32, 16, T_), (32, 16, T_)),       # 48-bit numerators: uint64 words
]


def boundaries(t):
    lo, hi = R.lo_of(t), R.hi_of(t)
    vals = {0, 1, -1, lo, hi, lo + 1, hi - 1, 2, hi // 2, lo // 2, hi >> 32, -(hi >> 32)}
    return sorted(v for v in vals if lo <= v <= hi)


def rand_raws(rng, t, n):
    lo, hi = R.lo_of(t), R.hi_of(t)
    out = []
    for i in range(n):
        if i % 3 == 0:
            out.append(rng.randint(lo, hi))
        else:                                # log-uniform magnitudes
            bits = rng.randint(0, t[0] - (1 if t[2] else 0))
            v = rng.getrandbits(bits) if bits else 0
            out.append(min(max(-v if t[2] and rng.random() < 0.5 else v, lo), hi))
    return out


def operands(fa, fb, seed):
    rng = random.Random(seed)
    ba, bb = boundaries(fa), boundaries(fb)
    xs = [x for x in ba for _ in bb] + rand_raws(rng, fa, N)
    ys = [y for _ in ba for y in bb] + rand_raws(rng, fb, N)
    return xs, ys


@pytest.mark.parametrize("fa,fb", PAIRS, ids=[f"{fmt_id(a)}-{fmt_id(b)}" for a, b in PAIRS])
def test_wide_binary_ops_vs_reference(fa, fb):
    xs, ys = operands(fa, fb, fa[0] * 7 + fb[1])
    a, b = fx(xs, fa), fx(ys, fb)
    with ff.engine("fast"):
        for name, (op, rop) in BINARY.items():
            o, ref = R.binary(rop, xs, fa, ys, fb)
            check(op(a, b), o, ref, f"{name}({fa}, {fb})", xs, ys)
        for out in ((64, fa[1], T_), (64, fa[1] + 3, F_), (40, fa[1] - 2, T_)):
            for name, (op, rop) in RING_OUT.items():
                o, ref = R.binary(rop, xs, fa, ys, fb, out)
                check(op(a, b, out=ff.FixedFormat(*out)), o, ref, f"{name} out={out}", xs, ys)
        c = [R.op_cmp(x, fa, y, fb) for x, y in zip(xs, ys)]
        for name, (op, test) in COMPARE.items():
            check_bool(op(a, b), [test(v) for v in c], f"{name}({fa}, {fb})", xs, ys)


WIDE = [(64, 32, T_), (64, 0, F_), (64, 31, F_), (64, -8, T_), (63, 0, T_)]


@pytest.mark.parametrize("fa", WIDE, ids=fmt_id)
def test_wide_unary_ops_and_shifts_vs_reference(fa):
    xs = boundaries(fa) + rand_raws(random.Random(fa[0] + fa[1]), fa, N)
    a = fx(xs, fa)
    with ff.engine("fast"):
        for name, (op, rop) in UNARY.items():
            o, ref = R.unary(rop, xs, fa)
            check(op(a), o, ref, f"{name}({fa})", xs)
        for n in (1, 31, 63, 64, 70):
            o, ref = R.unary(R.op_shl, xs, fa, n)
            check(a << n, o, ref, f"{fa} << {n}", xs)
            o, ref = R.unary(R.op_shr, xs, fa, n)
            check(a >> n, o, ref, f"{fa} >> {n}", xs)


@pytest.mark.parametrize("fa", WIDE, ids=fmt_id)
def test_wide_casts_every_mode_vs_reference(fa):
    """Narrowing casts (rounded on int64 / uint64 words), scale-ups that overflow (wrapped
    modulo 2**64, or saturated before the shift) and 64-bit targets, every rounding mode
    ("stochastic" with the lanes' documented numbers)."""
    xs = boundaries(fa) + rand_raws(random.Random(3 * fa[0] + fa[1]), fa, 3000)
    a = fx(xs, fa)
    u = numbers(3, 0, len(xs))
    targets = [(32, fa[1] - 9, T_), (64, fa[1] - 40, F_), (64, fa[1] + 7, T_),
               (20, fa[1] + 2, F_), (64, fa[1], not fa[2])]
    with ff.engine("fast"):
        for target in targets:
            for mode in R.MODES:
                for overflow in R.OVERFLOWS:
                    res = a.cast(ff.FixedFormat(*target), rounding=mode, overflow=overflow,
                                 seed=3 if mode == "stochastic" else None)
                    ref = [R.to_fmt(R.value(x, fa), target, mode, overflow, r)
                           for x, r in zip(xs, u)]
                    check(res, target, ref, f"cast {fa}->{target} {mode}/{overflow}", xs)


def test_no_object_arrays_on_64_bit_formats(monkeypatch):
    """Every op of 64-bit formats of one exponent (and unsigned ones) runs on int64 / uint64
    words or two limbs: any conversion to Python-int objects fails the test."""
    import fixedfloat.fixed_fast as FF

    def no_objects(x):
        raise AssertionError("object array made")

    monkeypatch.setattr(FF, "_objects", no_objects)
    f, u = ff.FixedFormat(64, 32), ff.FixedFormat(64, 0, False)
    rng = np.random.default_rng(1)
    a = ff.Fixed.from_raw(rng.integers(-2 ** 63, 2 ** 63 - 1, 1000), f)
    b = ff.Fixed.from_raw(rng.integers(-2 ** 63, 2 ** 63 - 1, 1000), f)
    c = ff.Fixed.from_raw(rng.integers(0, 2 ** 63, 1000, dtype=np.uint64) * U64(2) + U64(1), u)
    d = ff.Fixed.from_raw(c.raw, ff.FixedFormat(64, 32, False))
    ops = [lambda p, q: p + q, lambda p, q: p - q, lambda p, q: p * q, lambda p, q: p / q,
           lambda p, q: p % q, lambda p, q: p < q, lambda p, q: p == q,
           lambda p, q: ff.minimum(p, q), lambda p, q: -p, lambda p, q: abs(p),
           lambda p, q: ff.sqrt(p), lambda p, q: p << 5, lambda p, q: p >> 5,
           lambda p, q: ff.add(p, q, out=p.fmt), lambda p, q: ff.mul(p, q, out=p.fmt)]
    with ff.engine("fast"):
        for x, y in ((a, b), (c, c), (a, d), (d, a)):
            for op in ops:
                op(x, y)
            for mode in R.MODES:
                x.cast(ff.FixedFormat(32, 8), mode, seed=1 if mode == "stochastic" else None)
                x.cast(ff.FixedFormat(64, 40, False), mode, "saturate",
                       seed=1 if mode == "stochastic" else None)

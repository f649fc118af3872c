"""The fast engine's two-limb path (fixedfloat.int128): every mul whose exact product
leaves int64, and add / sub / cast (truncating, wrapping) whose aligned values do, against
the Fraction reference -- operand formats up to 64 bits, signed and unsigned, outputs of
every size up to 64 and exponents that shift the 128-bit intermediate both ways."""
from __future__ import annotations

import random

import pytest

import fixedfloat as ff
from fixedfloat.reference import fixed_rational as R
from fxhelp import check, fx

T_, F_ = True, False
FORMATS = [(64, 62, T_), (64, 64, F_), (62, 60, T_), (40, 39, F_), (63, 10, T_), (33, -5, F_),
           (64, 0, T_)]
OUTS = [(64, 62, T_), (64, 55, F_), (62, 60, T_), (32, 30, T_), (48, 90, F_), (64, -20, T_),
        (17, 3, T_)]
N = 3000


def raws(t, rng):
    lo, hi = R.lo_of(t), R.hi_of(t)
    edge = [lo, hi, 0, 1, -1, lo + 1, hi - 1, hi // 3]
    out = [v for v in edge if lo <= v <= hi]
    while len(out) < N:
        bits = rng.randint(1, t[0])
        v = rng.getrandbits(bits) - (rng.getrandbits(bits) if t[2] else 0)
        out.append(min(max(v, lo), hi))
    return out


@pytest.mark.parametrize("fa", FORMATS, ids=str)
@pytest.mark.parametrize("fb", FORMATS[:4], ids=str)
def test_ring_ops_into_every_out(fa, fb):
    rng = random.Random(hash((fa, fb)) & 0xFFFFF)
    xs, ys = raws(fa, rng), raws(fb, rng)
    a, b = fx(xs, fa), fx(ys, fb)
    for out in OUTS:
        for name, op, rop in (("add", ff.add, R.op_add), ("sub", ff.sub, R.op_sub),
                              ("mul", ff.mul, R.op_mul)):
            o, ref = R.binary(rop, xs, fa, ys, fb, out)
            check(op(a, b, out=ff.FixedFormat(*out)), o, ref, f"{name}({fa}, {fb}) -> {out}", xs, ys)


@pytest.mark.parametrize("fa", FORMATS, ids=str)
def test_truncating_wrapping_casts(fa):
    rng = random.Random(fa[0] * 131 + fa[1])
    xs = raws(fa, rng)
    a = fx(xs, fa)
    for out in OUTS + [(64, fa[1] + 40, F_), (64, fa[1] - 1, T_)]:
        o, ref = R.unary(R.op_cast, xs, fa, out, "down", "wrap")
        check(a.cast(ff.FixedFormat(*out)), o, ref, f"cast {fa} -> {out}", xs)


# Products past int64 whose kept bits are all below 2**64 (s + size <= 64 for the shift s =
# ea + eb - out.exp): the fast engine takes numpy's product modulo 2**64 there
# (fixed_fast._mul_words) instead of two limbs.
WORD_PRODUCTS = [((48, 16, T_), (48, 16, T_), (48, 16, T_)), ((40, 20, T_), (40, 30, F_), (14, 0, T_)),
                 ((63, 10, T_), (63, 10, T_), (44, 0, F_)), ((32, 0, F_), (48, 8, T_), (56, 8, T_)),
                 ((60, 30, T_), (60, 30, T_), (4, 60, T_)), ((50, 0, T_), (50, 0, T_), (64, 0, T_))]


@pytest.mark.parametrize("fa,fb,out", WORD_PRODUCTS, ids=str)
def test_products_kept_modulo_2_64(fa, fb, out):
    rng = random.Random(hash((fa, fb, out)) & 0xFFFFF)
    xs, ys = raws(fa, rng), raws(fb, rng)
    o, ref = R.binary(R.op_mul, xs, fa, ys, fb, out)
    check(ff.mul(fx(xs, fa), fx(ys, fb), out=ff.FixedFormat(*out)), o, ref,
          f"mul({fa}, {fb}) -> {out}", xs, ys)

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

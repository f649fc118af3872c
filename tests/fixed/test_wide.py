"""2. Boundary values and 1e5 random pairs for 16..64-bit formats (fast engine)."""

from __future__ import annotations

import random
from functools import lru_cache

import numpy as np
import pytest

import fixedfloat as ff
from fixedfloat.reference import fixed_rational as R
from fxhelp import BINARY, COMPARE, UNARY, check, check_bool, fmt_id, fx

N_PAIRS = 100_000
N_CAST = 5_000           # values per cast mode combination (12 combos per target)
N_FLOAT = 5_000          # floats per rounding/overflow combination (12 combos)

T_, F_ = True, False
WIDE_PAIRS = [
    ((16, 8, F_), (16, -3, T_)),
    ((24, 12, T_), (24, 30, F_)),
    ((32, 16, T_), (32, 0, F_)),
    ((48, 20, T_), (48, -5, F_)),
    ((64, 32, T_), (64, 0, F_)),
    ((64, 70, F_), (64, -8, T_)),
]


def boundaries(t):
    lo, hi = R.lo_of(t), R.hi_of(t)
    vals = {0, 1, -1, lo, hi, lo + 1, hi - 1, 2, hi // 2, lo // 2}
    return sorted(v for v in vals if lo <= v <= hi)


def rand_raws(rng, t, n):
    """Uniform raws, log-uniform magnitudes, and boundary values, mixed."""
    lo, hi = R.lo_of(t), R.hi_of(t)
    bnd = boundaries(t)
    out = []
    for i in range(n):
        k = i % 4
        if k < 2:
            out.append(rng.randint(lo, hi))
        elif k == 2:
            bits = rng.randint(0, t[0] - (1 if t[2] else 0))
            v = rng.getrandbits(bits) if bits else 0
            if t[2] and rng.random() < 0.5:
                v = -v - (rng.random() < 0.1)
            out.append(min(max(v, lo), hi))
        else:
            out.append(rng.choice(bnd))
    return out


@lru_cache(maxsize=None)
def operands(fa, fb):
    rng = random.Random(hash((fa, fb)) & 0xFFFF ^ 12345)
    ba, bb = boundaries(fa), boundaries(fb)
    xs = [x for x in ba for _ in bb] + rand_raws(rng, fa, N_PAIRS)
    ys = [y for _ in ba for y in bb] + rand_raws(rng, fb, N_PAIRS)
    return xs, ys


def pid(p):
    return "-".join(fmt_id(t) for t in p)


@pytest.mark.parametrize("fa,fb", WIDE_PAIRS, ids=[pid(p) for p in WIDE_PAIRS])
def test_binary_random(fa, fb):
    xs, ys = operands(fa, fb)
    a, b = fx(xs, fa), fx(ys, fb)
    failures = []
    for name, (op, rop) in BINARY.items():
        o, ref = R.binary(rop, xs, fa, ys, fb)
        try:
            check(op(a, b), o, ref, f"{name}({fa}, {fb})", xs, ys)
        except Exception as e:          # collect every op's failure, not just the first
            failures.append(f"{name}: {type(e).__name__}: {e}")
    c = [R.op_cmp(x, fa, y, fb) for x, y in zip(xs, ys)]
    for name, (op, pred) in COMPARE.items():
        try:
            check_bool(op(a, b), [pred(v) for v in c], f"{name}({fa}, {fb})", xs, ys)
        except AssertionError as e:
            failures.append(str(e))
    assert not failures, "\n".join(failures)


@pytest.mark.parametrize("fa,fb", WIDE_PAIRS, ids=[pid(p) for p in WIDE_PAIRS])
def test_ring_out_random(fa, fb):
    """Ring ops (and div) into a narrower ``out`` format wrap."""
    xs, ys = operands(fa, fb)
    xs, ys = xs[:N_CAST], ys[:N_CAST]
    a, b = fx(xs, fa), fx(ys, fb)
    out = (fa[0] // 2 + 3, max(fa[1], fb[1]) - 2, True)
    for name, op, rop in (("add", ff.add, R.op_add), ("sub", ff.sub, R.op_sub),
                          ("mul", ff.mul, R.op_mul), ("div", ff.div, R.op_div)):
        o, ref = R.binary(rop, xs, fa, ys, fb, out)
        check(op(a, b, out=ff.FixedFormat(*out)), o, ref, f"{name}(out={out})", xs, ys)


WIDE_FMTS = [(16, 8, F_), (16, -3, T_), (24, 30, F_), (32, 16, T_), (48, 20, T_), (64, 0, F_),
             (64, 70, F_), (64, -8, T_)]


@pytest.mark.parametrize("fa", WIDE_FMTS, ids=fmt_id)
def test_unary_random(fa):
    xs = boundaries(fa) + rand_raws(random.Random(fa[0] * 1000 + fa[1]), fa, N_PAIRS)
    a = fx(xs, fa)
    for name, (op, rop) in UNARY.items():
        o, ref = R.unary(rop, xs, fa)
        check(op(a), o, ref, f"{name}({fa})", xs)
    for n in (0, 1, 7, fa[0] // 2, fa[0] - 1, fa[0]):
        o, ref = R.unary(R.op_shl, xs[:N_CAST], fa, n)
        check(a[:N_CAST] << n, o, ref, f"{fa} << {n}", xs)
        o, ref = R.unary(R.op_shr, xs[:N_CAST], fa, n)
        check(a[:N_CAST] >> n, o, ref, f"{fa} >> {n}", xs)


def cast_targets(fa):
    size, exp, signed = fa
    return [(max(1, size // 2), exp - 3 - size // 4, not signed),    # narrower: rounds + overflows
            (64, exp + 5, True)]                                       # wider, finer


@pytest.mark.parametrize("fa", WIDE_FMTS, ids=fmt_id)
def test_cast_random(fa):
    xs = boundaries(fa) + rand_raws(random.Random(fa[0] * 7 + fa[1]), fa, N_CAST)
    a = fx(xs, fa)
    for target in cast_targets(fa):
        for mode in R.MODES:
            for overflow in R.OVERFLOWS:
                o, ref = R.unary(R.op_cast, xs, fa, target, mode, overflow)
                res = a.cast(ff.FixedFormat(*target), rounding=mode, overflow=overflow)
                check(res, o, ref, f"cast {fa}->{target} {mode}/{overflow}", xs)


def rand_floats(rng, t, n):
    """Floats in and beyond the range of ``t``: random, exact ties, tiny, huge."""
    lo = float(R.value(R.lo_of(t), t)) if t[2] else -1.0
    hi = float(R.value(R.hi_of(t), t))
    ulp = 2.0 ** -t[1]
    out = [0.0, -0.0, ulp, -ulp, ulp / 2, -ulp / 2, 1.5 * ulp, -1.5 * ulp, hi, lo,
           hi + ulp / 2, lo - ulp / 2, 2 * hi, 2 * lo, 5e-324, -5e-324]
    while len(out) < n:
        k = len(out) % 4
        if k == 0:
            out.append(rng.uniform(lo, hi))
        elif k == 1:       # exact ties (and quarter points) at this ulp
            r = rng.randint(-(2 ** 20), 2 ** 20)
            out.append((r + rng.choice((0.5, 0.25, 0.75))) * ulp)
        elif k == 2:       # well outside the range: overflow
            out.append(rng.uniform(-4, 4) * max(hi, 1.0))
        else:              # random magnitudes
            out.append(rng.choice((-1, 1)) * 2.0 ** rng.uniform(-t[1] - 8, t[0] - t[1] + 2))
    return out


@pytest.mark.parametrize("fa", WIDE_FMTS + [(8, 0, True), (4, 7, False)],
                         ids=fmt_id)
def test_from_float(fa):
    xs = rand_floats(random.Random(fa[0] + 31 * fa[1]), fa, N_FLOAT)
    arr = np.array(xs, dtype=np.float64)
    for mode in R.MODES:
        for overflow in R.OVERFLOWS:
            ref = [R.from_float(x, fa, mode, overflow) for x in xs]
            res = ff.Fixed.from_float(arr, ff.FixedFormat(*fa), rounding=mode, overflow=overflow)
            check(res, fa, ref, f"from_float {fa} {mode}/{overflow}",
                  [R.Fraction(x) * 2 ** fa[1] for x in xs])


def test_from_float_infinity_saturates():
    f = (16, 4, True)
    res = ff.Fixed.from_float([np.inf, -np.inf, 1.0], ff.FixedFormat(*f), overflow="saturate")
    assert res.raw.tolist() == [R.hi_of(f), R.lo_of(f), 16]


def test_div_format_cap_unsigned64_over_signed():
    a, b = fx([2 ** 64 - 1], (64, 0, False)), fx([-1], (8, 0, True))
    q = a / b
    assert (q.fmt.size, q.fmt.exp, q.fmt.signed) == R.div_fmt((64, 0, False), (8, 0, True)) == (64, -1, True)


@pytest.mark.parametrize("engine", ["fast", "microcode"])
def test_div_cap_unsigned64_over_signed_values(engine):
    """The capped quotient (exponent lowered by one) truncates toward zero and never wraps."""
    fa, fb = (64, 0, False), (8, 0, True)
    xs = [2 ** 64 - 1, 2 ** 64 - 2, 2 ** 63, 1, 0, 12345678901234567891]
    ys = [-1, -128, 127, -1, 5, 3]
    with ff.engine(engine):
        res = fx(xs, fa) / fx(ys, fb)
    o, ref = R.binary(R.op_div, xs, fa, ys, fb)
    check(res, o, ref, "div cap", xs, ys)


@pytest.mark.parametrize("raws", [[2 ** 64 - 1, 1], [2 ** 63 + 1, 0, 2 ** 63], [[2 ** 64 - 3], [7]]])
def test_from_raw_python_list_keeps_big_ints_exact(raws):
    """A plain list mixing ints >= 2**63 with small ones (numpy would make it float64)."""
    x = ff.Fixed.from_raw(raws, ff.FixedFormat(64, 0, False))
    flat = [v for r in raws for v in (r if isinstance(r, list) else [r])]
    assert [int(v) for v in x.raw.reshape(-1).tolist()] == flat
    assert x.raw.shape == np.array(raws, dtype=object).shape


def test_from_raw_python_list_out_of_range_still_raises():
    with pytest.raises(ValueError, match="does not fit"):
        ff.Fixed.from_raw([2 ** 63, -1], ff.FixedFormat(64, 0, True))

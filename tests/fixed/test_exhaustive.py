"""1. Exhaustive checks: every operand (pair) of small formats, both engines."""

from __future__ import annotations

from functools import lru_cache
from itertools import product

import numpy as np
import pytest

import fixedfloat as ff
from fixedfloat.reference import fixed_rational as R
from fxhelp import BINARY, COMPARE, RING_OUT, UNARY, all_raws, check, check_bool, fmt_id, fx

S8, U8 = (8, 0, True), (8, 0, False)
SMALL = [S8, U8, (6, 6, True), (5, -2, True), (4, 7, False), (3, 1, True)]
TINY = SMALL[2:]
# every ordered pair of formats
PAIRS = [(a, b) for a, b in product(SMALL, SMALL)]
ENGINES = ["fast", "microcode"]
CAST_TARGETS = [(8, 0, True), (8, 0, False), (4, 2, True), (3, -1, False), (6, 6, True),
                (10, 9, False), (5, -3, True), (1, 0, True), (2, 9, False), (12, 4, True)]
OUT_FMTS = [(8, 0, True), (4, 2, False), (6, -1, True), (12, 3, True), (3, 5, False)]


def pid(p):
    return "-".join(fmt_id(t) for t in p)


@lru_cache(maxsize=None)
def pairs(fa, fb):
    """All raw pairs of two formats, as numpy arrays built in one go."""
    xa = np.arange(R.lo_of(fa), R.hi_of(fa) + 1, dtype=np.int64)
    xb = np.arange(R.lo_of(fb), R.hi_of(fb) + 1, dtype=np.int64)
    xs = np.repeat(xa, len(xb))
    ys = np.tile(xb, len(xa))
    return xs, ys, xs.tolist(), ys.tolist()


@lru_cache(maxsize=None)
def ref_binary(name, fa, fb, out=None):
    _, _, xl, yl = pairs(fa, fb)
    fn = BINARY[name][1]
    if out is None:
        return R.binary(fn, xl, fa, yl, fb)
    return R.binary(fn, xl, fa, yl, fb, out)


@lru_cache(maxsize=None)
def ref_cmp(fa, fb):
    _, _, xl, yl = pairs(fa, fb)
    return [R.op_cmp(x, fa, y, fb) for x, y in zip(xl, yl)]


def lib_pair(fa, fb):
    xs, ys, _, _ = pairs(fa, fb)
    return ff.Fixed.from_raw(xs, ff.FixedFormat(*fa)), ff.Fixed.from_raw(ys, ff.FixedFormat(*fb))


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("name", list(BINARY))
@pytest.mark.parametrize("fa,fb", PAIRS, ids=[pid(p) for p in PAIRS])
def test_binary_all_pairs(fa, fb, name, engine):
    a, b = lib_pair(fa, fb)
    o, ref = ref_binary(name, fa, fb)
    with ff.engine(engine):
        res = BINARY[name][0](a, b)
    check(res, o, ref, f"{name}({fa}, {fb}) [{engine}]", a.raw, b.raw)


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("fa,fb", PAIRS, ids=[pid(p) for p in PAIRS])
def test_compare_all_pairs(fa, fb, engine):
    a, b = lib_pair(fa, fb)
    c = ref_cmp(fa, fb)
    with ff.engine(engine):
        for name, (op, pred) in COMPARE.items():
            check_bool(op(a, b), [pred(v) for v in c], f"{name}({fa}, {fb}) [{engine}]",
                       a.raw, b.raw)


RING_PAIRS = [(a, b) for a, b in product(TINY + [S8], TINY + [U8]) if (a, b) != (S8, U8)]


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("out", OUT_FMTS, ids=fmt_id)
@pytest.mark.parametrize("fa,fb", RING_PAIRS, ids=[pid(p) for p in RING_PAIRS])
def test_binary_out_format_wraps(fa, fb, out, engine):
    a, b = lib_pair(fa, fb)
    with ff.engine(engine):
        for name, (op, _) in RING_OUT.items():
            o, ref = ref_binary(name, fa, fb, out)
            res = op(a, b, out=ff.FixedFormat(*out))
            check(res, o, ref, f"{name}({fa}, {fb}, out={out}) [{engine}]", a.raw, b.raw)


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("fa", SMALL, ids=fmt_id)
def test_unary_all_values(fa, engine):
    xs = all_raws(fa)
    a = fx(xs, fa)
    with ff.engine(engine):
        for name, (op, rop) in UNARY.items():
            o, ref = R.unary(rop, xs, fa)
            check(op(a), o, ref, f"{name}({fa}) [{engine}]", xs)
        for out in OUT_FMTS:
            for name, op, rop in (("neg", ff.neg, R.op_neg), ("abs", ff.absolute, R.op_abs)):
                o, ref = R.unary(rop, xs, fa, out)
                check(op(a, out=ff.FixedFormat(*out)), o, ref,
                      f"{name}({fa}, out={out}) [{engine}]", xs)
        for n in range(fa[0] + 2):
            o, ref = R.unary(R.op_shl, xs, fa, n)
            check(a << n, o, ref, f"{fa} << {n} [{engine}]", xs)
            o, ref = R.unary(R.op_shr, xs, fa, n)
            check(a >> n, o, ref, f"{fa} >> {n} [{engine}]", xs)


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("target", CAST_TARGETS, ids=fmt_id)
@pytest.mark.parametrize("fa", SMALL, ids=fmt_id)
def test_cast_all_values(fa, target, engine):
    xs = all_raws(fa)
    a = fx(xs, fa)
    with ff.engine(engine):
        for mode in R.MODES:
            for overflow in R.OVERFLOWS:
                o, ref = R.unary(R.op_cast, xs, fa, target, mode, overflow)
                res = a.cast(ff.FixedFormat(*target), rounding=mode, overflow=overflow)
                check(res, o, ref, f"cast {fa}->{target} {mode}/{overflow} [{engine}]", xs)
                res2 = ff.cast(a, ff.FixedFormat(*target), rounding=mode, overflow=overflow)
                check(res2, o, ref, f"ff.cast {fa}->{target} {mode}/{overflow} [{engine}]", xs)


def test_cast_default_is_down_wrap():
    fa, target = (6, 6, True), (3, 1, True)
    xs = all_raws(fa)
    o, ref = R.unary(R.op_cast, xs, fa, target, "down", "wrap")
    check(fx(xs, fa).cast(ff.FixedFormat(*target)), o, ref, "default cast", xs)

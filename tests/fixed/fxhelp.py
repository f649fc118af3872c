"""Glue between the reference model (tuples, ints) and the library under test."""

from __future__ import annotations

import numpy as np

import fixedfloat as ff
from fixedfloat import Fixed, FixedFormat

from fixedfloat.reference import fixed_rational as R


def F(t) -> FixedFormat:
    return FixedFormat(*t)


def T(f: FixedFormat):
    return (f.size, f.exp, f.signed)


def fx(raws, t) -> Fixed:
    return Fixed.from_raw(np.array([int(r) for r in raws], dtype=object), F(t))


def all_raws(t):
    return list(range(R.lo_of(t), R.hi_of(t) + 1))


def check(res: Fixed, ref_fmt, ref, what, *operands):
    """Assert ``res`` has format ``ref_fmt`` and raw values ``ref``."""
    assert T(res.fmt) == ref_fmt, f"{what}: format {res.fmt} != reference {ref_fmt}"
    got = [int(v) for v in res.raw.reshape(-1).tolist()]
    if got != ref:
        bad = [i for i, (g, r) in enumerate(zip(got, ref)) if g != r]
        lines = []
        for i in bad[:8]:
            ops = ", ".join(str(int(o[i])) for o in operands)
            lines.append(f"  raws ({ops}) -> got {got[i]}, want {ref[i]}")
        raise AssertionError(f"{what} in {ref_fmt}: {len(bad)} of {len(ref)} lanes differ\n"
                             + "\n".join(lines))


def check_bool(res, ref, what, *operands):
    got = [bool(v) for v in np.asarray(res).reshape(-1).tolist()]
    if got != ref:
        bad = [i for i, (g, r) in enumerate(zip(got, ref)) if g != r]
        lines = [f"  raws ({', '.join(str(int(o[i])) for o in operands)}) -> got {got[i]}"
                 for i in bad[:8]]
        raise AssertionError(f"{what}: {len(bad)} lanes differ\n" + "\n".join(lines))


# The library's operations, by the names the reference uses.
BINARY = {
    "add": (lambda a, b: a + b, R.op_add),
    "sub": (lambda a, b: a - b, R.op_sub),
    "mul": (lambda a, b: a * b, R.op_mul),
    "div": (lambda a, b: a / b, R.op_div),
    "mod": (lambda a, b: a % b, R.op_mod),
    "min": (ff.minimum, R.op_min),
    "max": (ff.maximum, R.op_max),
}

RING_OUT = {
    "add": (ff.add, R.op_add),
    "sub": (ff.sub, R.op_sub),
    "mul": (ff.mul, R.op_mul),
    "div": (ff.div, R.op_div),
    "mod": (ff.mod, R.op_mod),
}

COMPARE = {
    "lt": (lambda a, b: a < b, lambda c: c < 0),
    "le": (lambda a, b: a <= b, lambda c: c <= 0),
    "gt": (lambda a, b: a > b, lambda c: c > 0),
    "ge": (lambda a, b: a >= b, lambda c: c >= 0),
    "eq": (lambda a, b: a == b, lambda c: c == 0),
    "ne": (lambda a, b: a != b, lambda c: c != 0),
}

UNARY = {
    "neg": (lambda a: -a, R.op_neg),
    "abs": (lambda a: abs(a), R.op_abs),
    "sqrt": (ff.sqrt, R.op_sqrt),
}


def fmt_id(t):
    return f"{'s' if t[2] else 'u'}{t[0]}e{t[1]}"

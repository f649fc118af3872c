"""The fitted kernels of ``mathlib/polynomials.json`` evaluated in fixed point.

The exact variants evaluate their kernels on fixed-point arguments: on the byte machine a
32-bit fixed multiply-add costs ~220 cycles against ~640 for binary32 (no normalising, no
rounding logic), and the kernels' ranges are known, so fixed formats lose nothing; the
result is rounded once to binary32 by the caller.  (The log kernels showed the way:
``mathlib.exponential._log_fixed``.)  Each product is truncated (floor) into its format;
sums are exact.  The binary32 coefficients of the json are rounded half-even to the Horner
format (``fixed_coefficients``).

Formats (values, ranges): the reduced argument u in ``U_FMT`` = fixed<62,60> (|u| < 2, 60
fraction bits); its truncation u31 (fixed<32,31>) for the products of the small terms; u^2
in fixed<32,32> unsigned (u^2 < 1); Horner values in fixed<32,30> (|P| < 2).  The odd forms'
small term is formed as u31 (u^2 P(u^2)), the inner product truncated to 2^-31: its error
is relative to u -- |u^2 P| error <= 2^-32 (u^2) |P| + 2^-29.3 (Horner) u^2 + 2^-31
(truncation) < 2^-29.2 for u^2 <= 0.62 and |P| <= 0.5 -- so tiny u keep their precision
(down to the caller's threshold, where f(u) = u is already correctly rounded).  Every
product here fits 64 bits (the fast engine stays in int64).
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

import fixedfloat as ff
from fixedfloat import Fixed, FixedFormat, where

from .polynomial import kernel

__all__ = ["U_FMT", "X2_FMT", "Q_FMT", "ONEQ_FMT", "R_FMT", "ONE", "ONE_Q", "fixed_coefficients",
           "horner_fixed", "odd", "odd_ratio", "odd_tail", "one_plus_ratio", "ratio", "sin_or_cos"]

U_FMT = FixedFormat(62, 60)
U31 = FixedFormat(32, 31)
X2_FMT = FixedFormat(32, 32, False)
P_FMT = FixedFormat(32, 30)
Q_FMT = FixedFormat(32, 31)
ONEQ_FMT = FixedFormat(32, 30)        # 1 + Q, Q = u^2 P(u^2) (an odd kernel's ratio)
R_FMT = FixedFormat(62, 59)           # results built on angles, |r| < 4 (pi fits)
ONE = Fixed.from_raw(np.array(1 << 60), U_FMT)
ONE_Q = Fixed.from_raw(np.array(1 << 30), ONEQ_FMT)


@lru_cache(maxsize=None)
def fixed_coefficients(name: str, variant: str, fmt: FixedFormat) -> tuple:
    """The kernel's binary32 coefficients rounded half-even to the fixed-point format ``fmt``
    (scalar ``Fixed`` constants); ValueError if one does not fit ``fmt``."""
    out = []
    for c in kernel(name, variant)["coefficients"]:
        v = float(np.uint32(int(c["bits"], 16)).view(np.float32))
        if not fmt.min_raw <= round(v * 2.0 ** fmt.exp) <= fmt.max_raw:
            raise ValueError(f"kernel {name}/{variant}: coefficient {v!r} does not fit {fmt}")
        out.append(Fixed.from_float(v, fmt, rounding="half_even"))
    return tuple(out)


def horner_fixed(coef: tuple, t: Fixed, fmt: FixedFormat) -> Fixed:
    """p = c[n-1]; p = p*t + c[j] for j = n-2..0 in fixed point: each product truncated
    (floor) into ``fmt``, each sum exact in ``fmt`` (the caller bounds |p| within ``fmt``)."""
    p = coef[-1]
    for c in coef[-2::-1]:
        p = ff.add(ff.mul(p, t, out=fmt), c, out=fmt)
    return p


def _check_form(name: str, form: str) -> None:
    entry = kernel(name, "exact")
    if entry["form"] != form or float.fromhex(entry["shift"]) != 0:
        raise ValueError(f"kernel {name}/exact has form {entry['form']!r} shift "
                         f"{entry['shift']}; the fixed-point evaluation needs {form!r} "
                         f"without shift")


def _square(u: Fixed):
    """(u31, u^2): u truncated to fixed<32,31> and its square truncated to fixed<32,32>."""
    u31 = ff.cast(u, U31)
    return u31, ff.mul(u31, u31, out=X2_FMT)


def ratio(name: str, x2: Fixed) -> Fixed:
    """x2 P(x2) of the exact kernel ``name`` (form "odd": u + u^3 P(u^2) = u (1 + this) at
    x2 = u^2), x2 in fixed<32,32> unsigned, result in fixed<32,31> (absolute error < 2^-29.2,
    module docstring)."""
    _check_form(name, "odd")
    p = horner_fixed(fixed_coefficients(name, "exact", P_FMT), x2, P_FMT)
    return ff.mul(x2, p, out=Q_FMT)


def one_plus_ratio(name: str, x2: Fixed) -> Fixed:
    """1 + x2 P(x2) (``ratio`` plus one) in fixed<32,30>: f(t) = t (this) for an odd kernel."""
    return ff.add(ONE_Q, ratio(name, x2), out=ONEQ_FMT)


def odd_ratio(name: str, u: Fixed) -> Fixed:
    """u^2 P(u^2) of the exact kernel ``name`` (``ratio`` at u^2), for |u| < 1."""
    return ratio(name, _square(u)[1])


def odd_tail(name: str, u: Fixed) -> Fixed:
    """u^3 P(u^2) of the exact kernel ``name`` (form "odd") in ``U_FMT``, for |u| < 1."""
    return ff.mul(ff.cast(u, U31), odd_ratio(name, u), out=U_FMT)


def odd(name: str, u: Fixed) -> Fixed:
    """The exact kernel ``name`` (form "odd") at u, in ``U_FMT`` (truncated; see the module
    docstring for the error, which is relative to u)."""
    return ff.add(u, odd_tail(name, u), out=U_FMT)


def sin_or_cos(u: Fixed, want_sin) -> Fixed:
    """Per lane, the exact sin kernel (u + u^3 P(u^2)) where ``want_sin`` else the exact cos
    kernel (1 - u^2/2 + u^4 Q(u^2)), |u| <= pi/4, in ``U_FMT``, with ONE Horner pass (the
    coefficient set selected per lane first, the shorter one padded with leading zeros;
    SIMD: a single kernel runs on every lane):
    head + m (u^2 P) with head = u or 1 - u^2/2, m = u31 or u^2.  Errors: sin as ``odd``;
    cos absolute, < 2^-29 (cos >= 0.7: 0.03 ulp)."""
    _check_form("sin", "odd")
    _check_form("cos", "cosw")
    sin_c = fixed_coefficients("sin", "exact", P_FMT)
    cos_c = fixed_coefficients("cos", "exact", P_FMT)
    zero = Fixed.from_raw(np.array(0), P_FMT)     # the shorter set's missing top terms: 0
    n = max(len(sin_c), len(cos_c))               # (Horner through a leading 0 is exact)
    sin_c, cos_c = (c + (zero,) * (n - len(c)) for c in (sin_c, cos_c))
    u31, x2 = _square(u)
    p = horner_fixed(tuple(where(want_sin, a, b) for a, b in zip(sin_c, cos_c)), x2, P_FMT)
    m = where(want_sin, u31, ff.cast(x2, U31))
    tail = ff.mul(m, ff.mul(x2, p, out=Q_FMT), out=U_FMT)
    half = Fixed.from_raw(x2.raw, FixedFormat(32, 33, False))      # u^2 / 2: the same bytes
    head = where(want_sin, u, ff.sub(ONE, half, out=U_FMT))
    return ff.add(head, tail, out=U_FMT)

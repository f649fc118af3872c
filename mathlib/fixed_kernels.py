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

from . import word_level as W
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
HALF_X2_FMT = FixedFormat(32, 33, False)   # u^2 / 2: the bytes of u^2 in X2_FMT read at 2^-33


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


def _horner(o, coef, t, fmt):
    """Horner in ``o``'s operations on coefficients already in its form (``o.const``)."""
    p = coef[-1]
    for c in coef[-2::-1]:
        p = o.add(o.mul(p, t, fmt), c, fmt)
    return p


def _lifted(o, coef):
    return tuple(o.const(c) for c in coef)


def horner_fixed(coef: tuple, t: Fixed, fmt: FixedFormat) -> Fixed:
    """p = c[n-1]; p = p*t + c[j] for j = n-2..0 in fixed point: each product truncated
    (floor) into ``fmt``, each sum exact in ``fmt`` (the caller bounds |p| within ``fmt``)."""
    return W.run(lambda o, t: _horner(o, _lifted(o, coef), t, fmt), (t,), fmt)


def _check_form(name: str, form: str) -> None:
    entry = kernel(name, "exact")
    if entry["form"] != form or float.fromhex(entry["shift"]) != 0:
        raise ValueError(f"kernel {name}/exact has form {entry['form']!r} shift "
                         f"{entry['shift']}; the fixed-point evaluation needs {form!r} "
                         f"without shift")


def _square(o, u):
    """(u31, u^2): u truncated to fixed<32,31> and its square truncated to fixed<32,32>."""
    u31 = o.cast(u, U31)
    return u31, o.mul(u31, u31, X2_FMT)


def _ratio(o, coef, x2):
    return o.mul(x2, _horner(o, _lifted(o, coef), x2, P_FMT), Q_FMT)


def _exact_coefficients(name: str, form: str) -> tuple:
    _check_form(name, form)
    return fixed_coefficients(name, "exact", P_FMT)


def ratio(name: str, x2: Fixed) -> Fixed:
    """x2 P(x2) of the exact kernel ``name`` (form "odd": u + u^3 P(u^2) = u (1 + this) at
    x2 = u^2), x2 in fixed<32,32> unsigned, result in fixed<32,31> (absolute error < 2^-29.2,
    module docstring)."""
    coef = _exact_coefficients(name, "odd")
    return W.run(lambda o, x2: _ratio(o, coef, x2), (x2,), Q_FMT)


def one_plus_ratio(name: str, x2: Fixed) -> Fixed:
    """1 + x2 P(x2) (``ratio`` plus one) in fixed<32,30>: f(t) = t (this) for an odd kernel."""
    coef = _exact_coefficients(name, "odd")
    return W.run(lambda o, x2: o.add(o.const(ONE_Q), _ratio(o, coef, x2), ONEQ_FMT),
                 (x2,), ONEQ_FMT)


def _odd_tail(o, coef, u):
    # u31 is cast a second time inside _square (charged twice on the PE, as the cycle counts
    # of Table 3 have it; the words skip nothing either)
    u31 = o.cast(u, U31)
    return o.mul(u31, _ratio(o, coef, _square(o, u)[1]), U_FMT)


def odd_ratio(name: str, u: Fixed) -> Fixed:
    """u^2 P(u^2) of the exact kernel ``name`` (``ratio`` at u^2), for |u| < 1."""
    coef = _exact_coefficients(name, "odd")
    return W.run(lambda o, u: _ratio(o, coef, _square(o, u)[1]), (u,), Q_FMT)


def odd_tail(name: str, u: Fixed) -> Fixed:
    """u^3 P(u^2) of the exact kernel ``name`` (form "odd") in ``U_FMT``, for |u| < 1."""
    coef = _exact_coefficients(name, "odd")
    return W.run(lambda o, u: _odd_tail(o, coef, u), (u,), U_FMT)


def odd(name: str, u: Fixed) -> Fixed:
    """The exact kernel ``name`` (form "odd") at u, in ``U_FMT`` (truncated; see the module
    docstring for the error, which is relative to u)."""
    coef = _exact_coefficients(name, "odd")
    return W.run(lambda o, u: o.add(u, _odd_tail(o, coef, u), U_FMT), (u,), U_FMT)


@lru_cache(maxsize=None)
def _sin_cos_coefficients() -> tuple:
    """The exact sin and cos coefficient sets at 2^-30, the shorter padded with leading zeros
    (the missing top terms: Horner through a leading 0 is exact)."""
    sin_c = _exact_coefficients("sin", "odd")
    cos_c = _exact_coefficients("cos", "cosw")
    zero = Fixed.from_raw(np.array(0), P_FMT)
    n = max(len(sin_c), len(cos_c))
    return tuple(c + (zero,) * (n - len(c)) for c in (sin_c, cos_c))


def _sin_or_cos(o, u, want_sin):
    sin_c, cos_c = _sin_cos_coefficients()
    u31, x2 = _square(o, u)
    coef = tuple(o.select(want_sin, o.const(a), o.const(b)) for a, b in zip(sin_c, cos_c))
    p = _horner(o, coef, x2, P_FMT)
    m = o.select(want_sin, u31, o.cast(x2, U31))
    tail = o.mul(m, o.mul(x2, p, Q_FMT), U_FMT)
    half = o.reinterpret(x2, HALF_X2_FMT)           # u^2 / 2: the same bytes (no PE work)
    head = o.select(want_sin, u, o.sub(o.const(ONE), half, U_FMT))
    return o.add(head, tail, U_FMT)


def sin_or_cos(u: Fixed, want_sin) -> Fixed:
    """Per lane, the exact sin kernel (u + u^3 P(u^2)) where ``want_sin`` else the exact cos
    kernel (1 - u^2/2 + u^4 Q(u^2)), |u| <= pi/4, in ``U_FMT``, with ONE Horner pass (the
    coefficient set selected per lane first, the shorter one padded with leading zeros;
    SIMD: a single kernel runs on every lane):
    head + m (u^2 P) with head = u or 1 - u^2/2, m = u31 or u^2.  Errors: sin as ``odd``;
    cos absolute, < 2^-29 (cos >= 0.7: 0.03 ulp)."""
    want_sin = np.asarray(want_sin)
    return W.run(lambda o, u: _sin_or_cos(o, u, want_sin), (u,), U_FMT)

"""Deterministic float64 series for the elementary functions, on the kernels' reduced domains.

Used by ``python -m fitting`` (the references the kernels are fitted to) and, through
``fixedfloat.reference.libm`` (the full-domain references built on these with exact or
error-free argument reductions), by the precision report and the ``math`` verification
campaigns.  They share no code with mathlib, the code they measure.

Why not numpy's np.sin, np.arctan, ...: their last bits depend on the CPU (numpy runs SVML /
AVX-512 code on some machines and other code elsewhere), and every number the project
writes must be the same on every machine, BLAS kernel and numpy version.  The
functions here evaluate truncated Taylor (or atanh) series whose coefficients are exact
rationals rounded once to float64 (``float(Fraction)`` is correctly rounded), using only
elementwise IEEE float64 ``+ - * /`` -- correctly rounded on every CPU; numpy never fuses
two ufunc calls into a multiply-add -- and no reductions.  So they give the same bits
everywhere.

Truncation: a lane's number of terms is a function of the binade of its own series variable
only (``_Series.terms``), chosen so that the omitted tail is below 2^-62 of the result; tiny
arguments need few terms, which keeps exhaustive sweeps (mostly tiny binary32 inputs) cheap.
Rounding: within 2.5 float64 ulps (measured against exact fixed-point evaluation on 2,000+
points each, tests/reference/test_series.py: sin 0.68, cos 0.93, tan 1.9, arcsin 0.53,
arctan 1.9, exp2 1.07, exp 1.1, log1p 1.6, log2_1p 2.4); as a reference for binary32 errors (ulps of
2^-23) that is below 2^-28 ulp32.

Domains (not checked on the hot path; tests cover them): sin, cos, tan |x| <= 0.8; arcsin
|x| <= 0.5; arctan |x| <= 1; exp2 |x| <= 0.5; exp |x| <= 0.36; log1p, log2_1p v in [-0.3, 0.42] (u = 1 + v
in [0.7, 1.42]); cos_pi t in [0, 1]; log2 of any positive finite float64 (scalar).
"""
from __future__ import annotations

from fractions import Fraction
from math import factorial, frexp

import numpy as np

F64 = np.float64
_TAIL = Fraction(1, 2 ** 62)        # omitted tail / |result| below this
_EXP_FIELD = np.uint64(0x7FF)


def _ln2(bits: int = 256) -> Fraction:
    """ln 2 to within 2^-bits: 2 atanh(1/3) = sum 2 / ((2k+1) 3^(2k+1))."""
    total, k = Fraction(0), 0
    while True:
        term = Fraction(2, (2 * k + 1) * 3 ** (2 * k + 1))
        total += term
        if term < Fraction(1, 2 ** (bits + 4)):
            return total
        k += 1


def _atan_exact(q: Fraction, bits: int = 200) -> Fraction:
    """atan(q) for 0 < q <= 1/2 by its alternating series, to within 2^-bits."""
    total, k = Fraction(0), 0
    while True:
        term = q ** (2 * k + 1) / (2 * k + 1)
        total += term if k % 2 == 0 else -term
        if term < Fraction(1, 2 ** bits):
            return total
        k += 1


LN2 = _ln2()                                            # exact rational, 2^-256
PI_4 = 4 * _atan_exact(Fraction(1, 5)) - _atan_exact(Fraction(1, 239))   # Machin
PI64 = float(4 * PI_4)


class _Series:
    """head + v * u * P(u) style series: ``value(v)`` with u = v*v (``squared``) or u = v.

    result = head(v) + v * sum_{k>=1} c[k] u^k  (odd: head = v), or 1 + sum_{k>=1} c[k] u^k
    (``one``: head = 1, no leading v factor).  ``bound(k, X)`` bounds the omitted tail
    relative to the result when the first omitted term has index k and |v| < X; ``vmax``
    is the largest |v| of the domain (lanes beyond it get the terms of the top binade)."""

    def __init__(self, coef, kind, squared, bound, vmax, kmax=60):
        self.exact = [Fraction(c) for c in coef]         # c[1..kmax], index 0 unused
        self.c = [float(c) for c in self.exact]
        self.kind, self.squared, self.bound = kind, squared, bound
        vmax = Fraction(vmax)
        self._top = frexp(float(vmax))[1]                # vmax < 2^top
        # terms[e]: coefficients needed when |v| < min(2^e, vmax), binade exponents e <= top
        self._terms = {}
        for e in range(self._top, -1100, -1):
            X = min(Fraction(2) ** e, vmax)
            k = 1
            while k <= kmax and self.bound(k, X) > _TAIL:
                k += 1
            if k > kmax:
                raise ValueError(f"series needs more than {kmax} terms at |v| < 2^{e}")
            self._terms[e] = k - 1
            if k == 1:
                self._floor = e
                break

    def terms(self, e: int) -> int:
        """Terms kept for |v| < 2^e (e the binade exponent of |v| plus one)."""
        return self._terms[min(e, self._top)] if e > self._floor else 0

    def value(self, v: np.ndarray, n: int | None = None, head: bool = True) -> np.ndarray:
        """The series at v (float64 array of finite values); ``n`` fixes the number of terms
        for every lane (otherwise each lane keeps ``terms`` of its own binade); ``head=False``
        leaves out the leading v (odd) or 1 (``one``): the small remainder alone, rounded
        relative to itself."""
        v = np.asarray(v, dtype=F64)
        if v.size == 0:
            return np.empty_like(v)
        if n is not None:
            return self._eval(v, n, None, head)
        a = np.abs(v)
        lo, hi = _binade(float(a.min())), _binade(float(a.max()))
        n_lo, n_hi = self.terms(lo), self.terms(hi)
        if n_lo == n_hi:                 # terms() is monotone: every lane needs n_hi
            return self._eval(v, n_hi, None, head)
        field = (a.view(np.uint64) >> np.uint64(52)) & _EXP_FIELD
        e = np.maximum(field.astype(np.int64) - 1022, lo)
        n_lane = np.array([self.terms(x) for x in range(lo, hi + 1)])[e - lo]
        return self._eval(v, n_hi, (n_lane, n_lo), head)

    def _eval(self, v, n, per_lane, with_head=True):
        """Horner with n terms; ``per_lane`` = (n_lane, n_lo): a lane with n_lane < k sees
        c[k] = 0, which gives exactly the bits of its own shorter Horner (0 * u + 0 = 0 until
        its first coefficient, then 0 * u + c = c)."""
        head = (v if self.kind == "odd" else np.ones_like(v)) if with_head else np.zeros_like(v)
        if n == 0:
            return head.copy()
        u = v * v if self.squared else v

        def c(k):
            if per_lane is None or k <= per_lane[1]:
                return self.c[k]
            return np.where(per_lane[0] >= k, self.c[k], 0.0)

        p = np.zeros_like(v)
        p += c(n)
        for k in range(n - 1, 0, -1):
            p *= u
            p += c(k)
        p *= u                      # sum_{k>=1} c_k u^k
        if self.kind == "odd":
            p *= v
        return head + p if with_head else p


def _binade(a: float) -> int:
    """e with |a| < 2^e for the binade of a (subnormals and 0: an exponent below every
    series' floor, so they keep no terms)."""
    return frexp(a)[1] if a >= 2.0 ** -1022 else -1100


# ---------------------------------------------------------------- the series

_SIN = _Series([0] + [Fraction((-1) ** k, factorial(2 * k + 1)) for k in range(1, 61)], "odd",
               True, lambda k, X: X ** (2 * k) / factorial(2 * k + 1) / Fraction(1, 2), 0.8)
_COS = _Series([0] + [Fraction((-1) ** k, factorial(2 * k)) for k in range(1, 61)], "one",
               True, lambda k, X: X ** (2 * k) / factorial(2 * k) / Fraction(1, 2), 0.8)
_ASIN_C = [0] + [Fraction(factorial(2 * k), 4 ** k * factorial(k) ** 2 * (2 * k + 1))
                 for k in range(1, 61)]
_ASIN = _Series(_ASIN_C, "odd", True,
                lambda k, X: 2 * _ASIN_C[k] * X ** (2 * k) if k < len(_ASIN_C) else 1, 0.5)
_ATAN = _Series([0] + [Fraction((-1) ** k, 2 * k + 1) for k in range(1, 61)], "odd", True,
                lambda k, X: X ** (2 * k) / (2 * k + 1) / Fraction(1, 2), Fraction(9, 64))
_EXP2 = _Series([0] + [LN2 ** k / factorial(k) for k in range(1, 61)], "one", False,
                lambda k, X: 2 * (X * LN2) ** k / factorial(k) / Fraction(7, 10), 0.5)
_EXP = _Series([0] + [Fraction(1, factorial(k)) for k in range(1, 61)], "one", False,
               lambda k, X: 2 * X ** k / factorial(k) / Fraction(69, 100), Fraction(36, 100))
# ln(1 + v) = 2 atanh(s), s = v / (2 + v):  2 (s + s^3/3 + s^5/5 + ...)
_ATANH = _Series([0] + [Fraction(1, 2 * k + 1) for k in range(1, 61)], "odd", True,
                 lambda k, X: 2 * X ** (2 * k) / (2 * k + 1), Fraction(9, 50))

# atan(x) = atan(c) + atan((x - c) / (1 + x c)) for the nearest c of 0, 1/4, 1/2, 3/4, 1
_ATAN_CENTRES = [Fraction(0), Fraction(1, 4), Fraction(1, 2), Fraction(3, 4), Fraction(1)]
_ATAN_OF_CENTRE = [0.0, float(_atan_exact(Fraction(1, 4))), float(_atan_exact(Fraction(1, 2))),
                   float(2 * _atan_exact(Fraction(1, 3))), float(PI_4)]
# (atan(3/4) = 2 atan(1/3): tan 2a = (2/3) / (1 - 1/9) = 3/4 for tan a = 1/3.)


def sin(x):
    """sin x, |x| <= 0.8."""
    return _SIN.value(x)


def cos(x):
    """cos x, |x| <= 0.8."""
    return _COS.value(x)


def tan(x):
    """tan x = sin x / cos x, |x| <= 0.8."""
    return _SIN.value(x) / _COS.value(x)


def arcsin(x):
    """asin x, |x| <= 0.5."""
    return _ASIN.value(x)


def _centre(a):
    """Index of the atan centre nearest to a >= 0 (monotone in a)."""
    return np.minimum(np.floor(a * 4.0 + 0.5), 4.0).astype(np.int64)


def _atan_about(a, i):
    """atan(a), a >= 0 all nearest to centre i."""
    if i == 0:
        return _ATAN.value(a)
    c = float(_ATAN_CENTRES[i])
    t = (a - c) / (1.0 + a * c)     # a - c exact (Sterbenz); one rounding each
    return _ATAN_OF_CENTRE[i] + _ATAN.value(t, _ATAN.terms(_ATAN._top))


def arctan(x):
    """atan x, |x| <= 1: reduced to |t| <= 1/8 about the nearest of 0, 1/4, 1/2, 3/4, 1."""
    x = np.asarray(x, dtype=F64)
    if x.size == 0:
        return np.empty_like(x)
    a = np.abs(x)
    lo, hi = (int(i) for i in _centre(np.array([a.min(), a.max()])))
    if lo == hi:
        out = _atan_about(a, lo)
    else:
        idx = _centre(a)
        out = np.empty_like(x)
        for i in range(lo, hi + 1):
            m = idx == i
            if m.any():
                out[m] = _atan_about(a[m], i)
    return np.where(x < 0, -out, out) if x.min() < 0 else out


def exp2(x):
    """2^x, |x| <= 0.5."""
    return _EXP2.value(x)


def exp(x):
    """e^x, |x| <= 0.36."""
    return _EXP.value(x)


def log1p(v):
    """ln(1 + v), v in [-0.3, 0.42]: 2 atanh(v / (2 + v))."""
    v = np.asarray(v, dtype=F64)
    return 2.0 * _ATANH.value(v / (2.0 + v))


def atanh_tail(s):
    """atanh(s) - s = s^3/3 + s^5/5 + ..., |s| <= 0.18, rounded relative to itself (not to s)."""
    return _ATANH.value(np.asarray(s, dtype=F64), head=False)


_INV_LN2_2 = float(2 / LN2)


def log2_1p(v):
    """log2(1 + v), v in [-0.3, 0.42]: (2 / ln 2) atanh(v / (2 + v))."""
    v = np.asarray(v, dtype=F64)
    return _INV_LN2_2 * _ATANH.value(v / (2.0 + v))


def log2(r: float) -> float:
    """log2 of a positive finite float64 scalar: e + log2(m), m in [sqrt(1/2), sqrt(2))."""
    m, e = frexp(float(r))                  # r = m 2^e, 0.5 <= m < 1 (exact)
    if m < 0.7071067811865476:
        m, e = 2 * m, e - 1
    return e + float(log2_1p(np.array([m - 1.0]))[0])


def cos_pi(t):
    """cos(pi t), t in [0, 1]; the argument is reduced exactly to |pi t'| <= pi/4."""
    t = np.asarray(t, dtype=F64)
    out = np.empty_like(t)
    a, b = t <= 0.25, t > 0.75
    mid = ~(a | b)
    out[a] = cos(PI64 * t[a])
    out[mid] = sin(PI64 * (0.5 - t[mid]))        # 0.5 - t exact (Sterbenz)
    out[b] = -cos(PI64 * (1.0 - t[b]))           # 1 - t exact
    return out


# ---------------------------------------------------------------- derivatives
_LN2_64 = float(LN2)
_INV_LN2 = float(1 / LN2)


def d_sin(x):
    return cos(x)


def d_cos(x):
    return -sin(x)


def d_tan(x):
    t = tan(x)
    return 1.0 + t * t


def d_arcsin(x):
    x = np.asarray(x, dtype=F64)
    return 1.0 / np.sqrt(1.0 - x * x)


def d_arctan(x):
    x = np.asarray(x, dtype=F64)
    return 1.0 / (1.0 + x * x)


def d_exp2(x):
    return _LN2_64 * exp2(x)


def d_log1p(v):
    return 1.0 / (1.0 + np.asarray(v, dtype=F64))


def d_log2_1p(v):
    return _INV_LN2 / (1.0 + np.asarray(v, dtype=F64))

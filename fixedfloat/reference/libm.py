"""Deterministic float64 references of the math library's functions on their whole domains.

``REFERENCES[name](*args)`` for sin, cos, tan, asin, acos, atan, atan2, exp, exp2, log, log2,
pow, sqrt: float64 arrays of **binary32 values** in (any float dtype; the reductions rely on
24-bit significands), float64 results within 4 float64 ulps of the exact value (at most 2.9
measured against exact integer evaluation, tests/reference/test_libm.py), the same bits on
every CPU.
As a reference for binary32 results (ulps of 2^-23 relative) that is below 2^-27 ulp32.

Built from ``fixedfloat.reference.series`` (truncated series with exact-rational
coefficients) and only exact or error-free steps around them, in elementwise IEEE float64
``+ - * /`` and ``sqrt`` (correctly rounded everywhere: numpy never fuses a multiply-add),
integer ops and ``frexp``/``ldexp`` (exact) -- never numpy's np.sin, np.arctan2, np.power, ...
whose last bits differ between CPUs.  The error-free steps: Knuth's two-sum, Dekker's split
and exact product (``_two_prod``), Sterbenz subtractions (noted where used).

Reductions:

* sin, cos, tan: |x| < 0.78 is the series' own domain; otherwise a Payne-Hanek reduction in
  exact integers: x = M 2^(be-150), x 2/pi mod 4 = M W 2^-126 mod 4 with W the 128 bits of
  2/pi at the lane's exponent (``_window``), M W formed exactly in 32-bit limbs; k = the
  nearest integer, r = x 2/pi - k in [-1/2, 1/2] converted to float64 with < 3 roundings
  (relative error < 2^-51; the dropped bits of 2/pi cost < 2^-102 absolute), u = r pi/2
  (pi/2 as hi + lo).  pi from Gauss's arctangent formula in integers (not Machin's, which
  the series module and mathlib use).
* asin, acos: the series on |x| <= 1/2; beyond, s = sqrt((1 - |x|)/2) with its exact
  residual s_lo = (z - s^2)/(2s) (Dekker), asin = pi/2 - 2 asin(s + s_lo), acos = 2 asin(.)
  or pi - 2 asin(.) (pi, pi/2 as hi + lo).
* atan: the series' centred reduction on |x| <= 1; beyond, pi/2 - atan(q + q_lo) with
  q = RN(1/|x|) and its exact residual.  atan2: atan of the ratio min/max (exact residual)
  placed in its octant with hi + lo offsets; C99 Annex F special cases.
* exp: k = nearest integer to x/ln2, r = (x - k LN2_HI) - k LN2_LO (k LN2_HI exact: LN2_HI has
  42 bits, |k| < 2^11; the subtraction exact by Sterbenz), e^r (1 + r_lo) by the series,
  ldexp.  exp2: x = k + f exactly, 2^f, ldexp.
* log, log2: x = m 2^e exactly (frexp), m in [sqrt(1/2), sqrt(2)), the log1p series at
  m - 1 (exact), plus e ln2 (hi + lo) or e.
* pow: |x|^y = 2^(y log2|x|) with log2|x| as a double-float (atanh series, the leading term
  and the argument s = (m-1)/(m+1) carried exactly as hi + lo, relative error ~2^-60) and
  y log2|x| as an exact product (|t| <= 150 keeps t's absolute error near 2^-53); C99
  Annex F special cases (F.9.4.4), negative x with integer y.
* sqrt: numpy's float64 sqrt (IEEE 754 requires it correctly rounded, so it is the same
  everywhere).

Special values follow C99 Annex F (NaN in, NaN out; infinities and signed zeros as C's libm).
"""
from __future__ import annotations

from fractions import Fraction

import numpy as np

from . import series as S

F64 = np.float64
U64 = np.uint64
_M32 = U64(0xFFFFFFFF)


# ---------------------------------------------------------------- error-free steps
def _two_sum(a, b):
    """(s, e): s = RN(a + b), s + e = a + b exactly (Knuth)."""
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def _fast_two_sum(a, b):
    """(s, e), s + e = a + b exactly when |a| >= |b| (or a = 0)."""
    s = a + b
    return s, b - (s - a)


_SPLIT = F64(134217729.0)      # 2^27 + 1


def _split(a):
    c = _SPLIT * a
    hi = c - (c - a)
    return hi, a - hi


def _two_prod(a, b):
    """(p, e): p = RN(a b), p + e = a b exactly (Dekker; |a b| well inside the range)."""
    p = a * b
    ah, al = _split(a)
    bh, bl = _split(b)
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


def _hi_lo(q: Fraction) -> tuple:
    hi = float(q)
    return F64(hi), F64(float(q - Fraction(hi)))


# ---------------------------------------------------------------- constants
def _arctan_inv(n: int, bits: int) -> int:
    """arctan(1/n) 2^bits in integers, to within a few units (alternating series)."""
    total, power, k, n2 = 0, (1 << bits) // n, 0, n * n
    while power:
        term = power // (2 * k + 1)
        total += -term if k % 2 else term
        power //= n2
        k += 1
    return total


def _pi_bits(bits: int) -> Fraction:
    """pi to within 2^-bits: Gauss, pi/4 = 12 atan(1/18) + 8 atan(1/57) - 5 atan(1/239)."""
    g = bits + 16
    q = 4 * (12 * _arctan_inv(18, g) + 8 * _arctan_inv(57, g) - 5 * _arctan_inv(239, g))
    return Fraction(q, 1 << g)


PI = _pi_bits(600)
_PI_HI, _PI_LO = _hi_lo(PI)
_PIO2_HI, _PIO2_LO = _hi_lo(PI / 2)
_PIO4_HI, _PIO4_LO = _hi_lo(PI / 4)
_LN2_HI = F64(float(Fraction(round(S.LN2 * 2 ** 42), 2 ** 42)))      # 42 significant bits
_LN2_LO = F64(float(S.LN2 - Fraction(float(_LN2_HI))))
_LN2_HI_FULL, _LN2_LO_FULL = _hi_lo(S.LN2)
_INV_LN2 = F64(float(1 / S.LN2))
_K_HI, _K_LO = _hi_lo(2 / S.LN2)                                     # log2 u = K atanh(s)


def _window_table() -> np.ndarray:
    """W[be] = floor(2/pi 2^(be-24)) mod 2^128 as four 32-bit limbs (least significant
    first), be = 0..255 (only be >= 126 is used)."""
    two_over_pi = 2 / PI
    table = np.zeros((256, 4), dtype=U64)
    for be in range(256):
        w = (two_over_pi * Fraction(2) ** (be - 24)).__floor__() % (1 << 128)
        table[be] = [(w >> (32 * i)) & 0xFFFFFFFF for i in range(4)]
    return table


_WINDOW = _window_table()


# ---------------------------------------------------------------- sin, cos, tan
_DIRECT = 0.78      # |x| below this: the series' own domain (|x| <= 0.8), k = 0


def _reduce_pio2(a: np.ndarray):
    """(k mod 4 as int64, u) with a = k pi/2 + u, |u| <= pi/4 (+ tiny), for a >= 0.5 finite
    binary32 values (see the module docstring)."""
    bits = a.astype(np.float32).view(np.uint32).astype(U64)
    be = (bits >> U64(23)).astype(np.int64)
    m = (bits & U64(0x7FFFFF)) | U64(0x800000)
    w = _WINDOW[be]
    limbs, carry = [], np.zeros_like(m)
    for i in range(4):                                  # M W mod 2^128, exact
        c = m * w[:, i] + carry
        limbs.append(c & _M32)
        carry = c >> U64(32)
    top = (limbs[3] + U64(1 << 29)) & _M32              # + 1/2: k = floor(S + 1/2)
    k = (top >> U64(30)).astype(np.int64)
    t = (top & U64((1 << 30) - 1)).astype(np.int64) - (1 << 29)    # r 2^30, integer part
    # r = (t + l2 2^-32 + l1 2^-64 + l0 2^-96) 2^-30: each sum is exact or has |result|
    # >= half its larger operand, so three roundings of <= 2^-53 relative
    r = t.astype(F64) + limbs[2].astype(F64) * 2.0 ** -32
    r = r + limbs[1].astype(F64) * 2.0 ** -64
    r = (r + limbs[0].astype(F64) * 2.0 ** -96) * 2.0 ** -30
    return k, r * _PIO2_HI + r * _PIO2_LO


def _trig_parts(x):
    """(sign of x, k, sin u, cos u, bad) of |x| = k pi/2 + u; ``bad``: NaN and inf lanes
    (their results are NaN)."""
    x = np.asarray(x, dtype=F64)
    a = np.abs(x)
    bad = ~np.isfinite(a)
    direct = a < _DIRECT
    k = np.zeros(a.shape, dtype=np.int64)
    u = np.where(direct, a, 0.0)
    wide = ~direct & ~bad
    if wide.any():
        k[wide], u[wide] = _reduce_pio2(a[wide])
    return np.signbit(x), k, S.sin(u), S.cos(u), bad


def sin(x):
    neg, k, s, c, bad = _trig_parts(x)
    y = np.where(k % 2 == 0, s, c)
    y = np.where(k >= 2, -y, y)
    return np.where(bad, np.nan, np.where(neg, -y, y))


def cos(x):
    _, k, s, c, bad = _trig_parts(x)
    y = np.where(k % 2 == 0, c, s)
    return np.where(bad, np.nan, np.where((k == 1) | (k == 2), -y, y))


def tan(x):
    neg, k, s, c, bad = _trig_parts(x)
    with np.errstate(divide="ignore", invalid="ignore"):
        y = np.where(k % 2 == 0, s / c, -c / s)
    return np.where(bad, np.nan, np.where(neg, -y, y))


# ---------------------------------------------------------------- asin, acos
def _asin_parts(x):
    """(|x| <= 1/2 mask, asin of the small lanes, (s_asin, s_corr) of the big ones: asin of
    s = sqrt((1-|x|)/2) as asin(s) + corr)."""
    x = np.asarray(x, dtype=F64)
    a = np.abs(x)
    small = a <= 0.5
    z = (1.0 - np.where(small | ~(a <= 1.0), 1.0, a)) * 0.5   # exact (Sterbenz), >= 0
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.sqrt(z)
        p, pe = _two_prod(s, s)
        s_lo = np.where(s > 0, ((z - p) - pe) / (2.0 * s), 0.0)
        corr = s_lo / np.sqrt(1.0 - z)                   # d asin = ds / sqrt(1 - s^2)
    return small, S.arcsin(np.where(small, x, 0.0)), S.arcsin(s), corr


def asin(x):
    x = np.asarray(x, dtype=F64)
    small, ys, b, corr = _asin_parts(x)
    big = _PIO2_HI - 2.0 * b + (_PIO2_LO - 2.0 * corr)
    y = np.where(small, ys, np.where(np.signbit(x), -big, big))
    return np.where(np.abs(x) <= 1.0, y, np.nan)


def acos(x):
    x = np.asarray(x, dtype=F64)
    small, ys, b, corr = _asin_parts(x)
    y_small = _PIO2_HI - ys + _PIO2_LO
    y_pos = 2.0 * b + 2.0 * corr
    y_neg = _PI_HI - 2.0 * b + (_PI_LO - 2.0 * corr)
    y = np.where(small, y_small, np.where(np.signbit(x), y_neg, y_pos))
    return np.where(np.abs(x) <= 1.0, y, np.nan)


# ---------------------------------------------------------------- atan, atan2
def _atan_ratio(num, den):
    """atan(num/den) for 0 <= num <= den (finite, den > 0), with the ratio's exact residual
    entering first-order: q = RN(num/den), q_lo = (num - q den)/den (Dekker)."""
    q = num / den
    p, pe = _two_prod(q, den)
    q_lo = ((num - p) - pe) / den
    return S.arctan(q) + q_lo / (1.0 + q * q)


def atan(x):
    x = np.asarray(x, dtype=F64)
    a = np.abs(x)
    big = a > 1.0
    ok = np.isfinite(a)
    with np.errstate(invalid="ignore", divide="ignore"):
        inner = _atan_ratio(np.where(big & ok, 1.0, np.where(ok, a, 0.0)),
                            np.where(big & ok, a, 1.0))
    inner = np.where(ok, inner, 0.0)                      # atan(+-inf) = +-pi/2
    y = np.where(big, _PIO2_HI - inner + _PIO2_LO, inner)
    return np.where(np.isnan(x), np.nan, np.where(np.signbit(x), -y, y))


def atan2(y, x):
    y, x = np.broadcast_arrays(np.asarray(y, dtype=F64), np.asarray(x, dtype=F64))
    ay, ax = np.abs(y), np.abs(x)
    swap = ay > ax
    num, den = np.where(swap, ax, ay), np.where(swap, ay, ax)
    both_inf = np.isinf(num)
    plain = (num > 0) & np.isfinite(den)               # finite, nonzero ratio (no NaN)
    with np.errstate(invalid="ignore", divide="ignore"):
        b = _atan_ratio(np.where(plain, num, 0.0), np.where(plain, den, 1.0))
    b = np.where(both_inf, _PIO4_HI + _PIO4_LO, np.where(plain, b, 0.0))
    xneg = np.signbit(x)
    # octant: (swap, x<0) -> offset, sign of b: (F,F) 0 +, (F,T) pi -, (T,F) pi/2 -, (T,T) pi/2 +
    off_hi = np.where(swap, _PIO2_HI, np.where(xneg, _PI_HI, 0.0))
    off_lo = np.where(swap, _PIO2_LO, np.where(xneg, _PI_LO, 0.0))
    g = np.where(swap == xneg, 1.0, -1.0)
    r = off_hi + (g * b + off_lo)
    r = np.where(np.isnan(x) | np.isnan(y), np.nan, r)
    return np.where(np.signbit(y), -r, r)


# ---------------------------------------------------------------- exp, exp2
def exp2(x):
    x = np.asarray(x, dtype=F64)
    xc = np.clip(np.nan_to_num(x), -1100.0, 1100.0)
    k = np.rint(xc)
    with np.errstate(over="ignore", under="ignore"):
        y = np.ldexp(S.exp2(xc - k), k.astype(np.int64))          # xc - k exact
    return np.where(np.isnan(x), np.nan, y)


def exp(x):
    x = np.asarray(x, dtype=F64)
    xc = np.clip(np.nan_to_num(x), -800.0, 800.0)
    k = np.rint(xc * _INV_LN2)
    r = xc - k * _LN2_HI                         # k LN2_HI exact, the difference too
    r_lo = -(k * _LN2_LO)
    y = S.exp(r)
    with np.errstate(over="ignore", under="ignore"):
        y = np.ldexp(y + y * r_lo, k.astype(np.int64))
    return np.where(np.isnan(x), np.nan, y)


# ---------------------------------------------------------------- log, log2
_SQRT_HALF = 0.7071067811865476


def _log_reduce(x):
    """(v, e, ok): x = (1 + v) 2^e exactly with 1 + v in [sqrt(1/2), sqrt(2)), for the lanes
    ``ok`` (finite x > 0); other lanes get v = 0, e = 0."""
    x = np.asarray(x, dtype=F64)
    ok = (x > 0) & np.isfinite(x)
    m, e = np.frexp(np.where(ok, x, 1.0))
    low = m < _SQRT_HALF
    m = np.where(low, 2.0 * m, m)
    e = np.where(low, e - 1, e).astype(F64)
    return m - 1.0, e, ok                                  # m - 1 exact (Sterbenz)


def _log_specials(x, y):
    x = np.asarray(x, dtype=F64)
    y = np.where(x == 0.0, -np.inf, y)
    y = np.where(x < 0.0, np.nan, y)
    y = np.where(np.isposinf(x), np.inf, y)
    return np.where(np.isnan(x), np.nan, y)


def log2(x):
    v, e, _ = _log_reduce(x)
    return _log_specials(x, e + S.log2_1p(v))


def log(x):
    v, e, _ = _log_reduce(x)
    return _log_specials(x, (e * _LN2_HI + S.log1p(v)) + e * _LN2_LO)


# ---------------------------------------------------------------- pow
def _log2_hilo(ax):
    """log2(ax) as (hi, lo), relative error ~2^-60, for finite ax > 0 (binary32 values)."""
    v, e, _ = _log_reduce(ax)
    m = 1.0 + v                                      # exact
    f, g = v, m + 1.0                                # both exact (24-bit m)
    s = f / g
    p, pe = _two_prod(s, g)
    s_lo = ((f - p) - pe) / g                        # s + s_lo = f/g to ~2^-106
    # atanh(s) - s = s^3/3 + s^5/5 + ...: the series minus its head, in plain float64
    tail = S.atanh_tail(s)
    a_hi, a_lo = _fast_two_sum(s, s_lo + (tail + s * s * s_lo))
    h, hl = _two_prod(_K_HI, a_hi)
    hl = hl + (_K_HI * a_lo + _K_LO * a_hi)
    h, hl = _fast_two_sum(h, hl)                     # log2(m), |h| <= 1/2
    t, tl = _two_sum(e, h)
    return _fast_two_sum(t, tl + hl)


def _is_odd_integer(y):
    with np.errstate(invalid="ignore"):
        half = y * 0.5
        return (np.floor(y) == y) & (np.floor(half) != half) & np.isfinite(y)


def pow(x, y):
    x, y = np.broadcast_arrays(np.asarray(x, dtype=F64), np.asarray(y, dtype=F64))
    ax = np.abs(x)
    finite = np.isfinite(ax) & (ax > 0)
    lh, ll = _log2_hilo(np.where(finite, ax, 1.0))
    yc = np.where(np.isfinite(y), y, 0.0)
    th, tl = _two_prod(yc, lh)
    tl = tl + yc * ll
    th, tl = _fast_two_sum(th, tl)
    tl = np.where(np.abs(th) > 2000.0, 0.0, tl)        # over/underflows anyway
    th = np.clip(th, -2000.0, 2000.0)
    k = np.rint(th)
    with np.errstate(over="ignore", under="ignore"):
        mag = np.ldexp(S.exp2((th - k) + tl), k.astype(np.int64))
    # special cases (C99 F.9.4.4)
    with np.errstate(invalid="ignore"):
        is_int = (np.floor(y) == y) & np.isfinite(y)
        odd = _is_odd_integer(y)
        mag = np.where(ax == 0.0, np.where(y < 0, np.inf, 0.0), mag)
        mag = np.where(np.isinf(ax), np.where(y < 0, 0.0, np.inf), mag)
        mag = np.where(np.isposinf(y), np.where(ax < 1, 0.0, np.inf), mag)
        mag = np.where(np.isneginf(y), np.where(ax < 1, np.inf, 0.0), mag)
        mag = np.where(ax == 1.0, 1.0, mag)                 # includes (-1)^(+-inf) = 1
        neg = np.signbit(x)
        r = np.where(neg & odd, -mag, mag)
        r = np.where(neg & ~is_int & finite & np.isfinite(y), np.nan, r)
        r = np.where(np.isnan(x) | np.isnan(y), np.nan, r)
    return np.where((y == 0.0) | (x == 1.0), 1.0, r)


# ---------------------------------------------------------------- sqrt
def sqrt(x):
    with np.errstate(invalid="ignore"):
        return np.sqrt(np.asarray(x, dtype=F64))


REFERENCES = {"sin": sin, "cos": cos, "tan": tan, "asin": asin, "acos": acos, "atan": atan,
              "atan2": atan2, "exp": exp, "exp2": exp2, "log": log, "log2": log2, "pow": pow,
              "sqrt": sqrt}

"""asin and acos of binary32 ``Float`` values (seed 6.1.4, Table 3); atan, atan2: ``arctan``.

Reduction (as fitting/functions.py states for the asin kernel of ``mathlib/polynomials.json``):
the asin kernel k(t) = t + t^3 P(t^2) on |x| <= 1/2; beyond, with z = (1 - |x|)/2 (exact)
and s = sqrt(z): asin(x) = sign(x) (pi/2 - 2 k(s)); acos(x) = pi/2 - k(x) on |x| <= 1/2,
2 k(s) for x > 1/2, pi - 2 k(s) for x < -1/2.

exact variants, in fixed point (``mathlib.fixed_kernels``; one Horner pass on T = x^2 or z,
selected per lane, k(t) = t (1 + Q(T)) with Q = T P(T) and T = s^2 = z exactly; one fixed
square root on the PE's integer ALU; one rounding at the end):
* asin, |x| <= 1/2: x + x Q (binary32 head x: relative precision for tiny x); |x| > 1/2:
  pi/2 - 2 s (1 + Q) in fixed point (the result >= pi/6 needs absolute precision only).
* acos, |x| <= 1/2 and x < -1/2: pi/2 - x (1 + Q), pi - 2 s (1 + Q) (results >= pi/3); x > 1/2:
  2 s (1 + Q) with s to *relative* precision (acos(1 - 2^-24) ~ 2^-11.5): the square root of
  z's significand, the exponent to one ldexp.
fast variants: binary32 as before: s = sqrt((1 - |x|)/2) by the float square root, the fast
kernel k(t) in binary32 (x*x and Horner multiplies flushing to zero: ``ftz="horner"``, the
same bits by ``mathlib.polynomial.check_ftz_horner``), then the formulas above.

Every path is computed and selected per lane (cycles independent of the data).
Special values as C's libm: NaN -> NaN (quieted); |x| > 1 (and +-inf) -> the default NaN
0xffc00000 (invalid); asin(+-0) = +-0, acos(1) = +0.  Stated domain: [-1, 1].
"""
from __future__ import annotations

import numpy as np

import fixedfloat as ff
from fixedfloat import Fixed, FixedFormat, from_fixed, to_fixed, where

from . import fixed_kernels as FK
from .bits import bits_as_fixed, quiet_nan, signbit
from .constants import fixed_pi
from .polynomial import as_float32, check_variant, const, evaluate

__all__ = ["asin", "acos"]

_PIO2_HI = const(np.float32(np.pi / 2))       # RN32 of pi/2 and pi (float64 values: exact
_PI_HI = const(np.float32(np.pi))             # to 2^-53, far below binary32's rounding)
_ZERO, _ONE, _HALF = const(0.0), const(1.0), const(0.5)
DEFAULT_NAN = const(0xFFC00000, bits=True)

_A_FMT = FixedFormat(32, 31, False)          # |x| <= 1 (exact for |x| >= 2^-7)
_ONE_A = Fixed.from_raw(np.array(1 << 31), FixedFormat(33, 31, False))
_RAD_FMT = FixedFormat(61, 62, False)        # z = (1 - |x|)/2 <= 1/2 as a sqrt radicand
_RAD_INT = FixedFormat(61, 0, False)         # the same bytes as an integer
_ROOT_FMT = FixedFormat(31, 31, False)       # floor(sqrt(radicand)) 2^-31
_PIO2_R = fixed_pi(1, 2, FK.R_FMT)
_PI_R = fixed_pi(1, 1, FK.R_FMT)
_E8 = FixedFormat(8, 0, False)
_BIT = FixedFormat(1, 0, False)
_M24 = FixedFormat(24, 0, False)
_LOW23 = FixedFormat(23, 0, False)
_N_FMT = FixedFormat(16, 0)                  # ldexp's exponent


def _parts(x):
    """The pieces both exact functions share: (X = bits of |x|, big = |x| > 1/2, a = |x| in
    fixed point, z = (1 - a)/2 exact, 1 + Q at T = z (big) or a^2)."""
    X = bits_as_fixed(abs(x))
    big = X > 0x3F000000
    a = to_fixed(abs(x), _A_FMT)
    z = Fixed.from_raw(ff.sub(_ONE_A, a, out=_A_FMT).raw, FK.X2_FMT)     # (1 - a) / 2
    onep = FK.one_plus_ratio("asin", where(big, z, ff.mul(a, a, out=FK.X2_FMT)))
    return X, big, a, z, onep


def _finish(x, X, y):
    """|x| > 1 (infinities included) -> the default NaN, NaN -> the quieted NaN."""
    return where(X <= 0x3F800000, y, where(X <= 0x7F800000, DEFAULT_NAN, quiet_nan(x)))


def _root(radicand: Fixed) -> Fixed:
    """floor(sqrt(radicand)) read as fixed<31,31> (the radicand's raw bytes as fixed<61,62>:
    the root of a value v <= 1/2 to 2^-31)."""
    return Fixed.from_raw(ff.sqrt(Fixed.from_raw(radicand.raw, _RAD_FMT)).raw, _ROOT_FMT)


def _asin_exact(x):
    """asin (module docstring): |x| <= 1/2: x + x Q (Q's error < 2^-29 relative, two more
    roundings below 0.03 ulp); |x| > 1/2: +-(pi/2 - 2 s (1 + Q)), s = sqrt(z) truncated to
    2^-31: 2.3 2^-31 absolute, 0.02 ulp; one rounding."""
    X, big, a, z, onep = _parts(x)
    s = _root(ff.cast(z, _RAD_FMT))
    K = ff.mul(s, onep, out=FK.R_FMT)                          # asin(s), s^2 = z exactly
    r = from_fixed(ff.sub(_PIO2_R, ff.add(K, K, out=FK.R_FMT), out=FK.R_FMT))
    q = from_fixed(ff.sub(onep, FK.ONE_Q, out=FK.Q_FMT))
    small = x + x * q                                          # IEEE: subnormal x stays x
    return _finish(x, X, where(big, where(signbit(x), -r, r), small))


def _acos_exact(x):
    """acos (module docstring).  On x > 1/2 the radicand is z's significand Mz 2^(36 + parity)
    (z = Mz 2^d exactly; z's encoding read as integers), so the root has 30 significant bits;
    2^((d - 36 - parity)/2 + 31) goes to one ldexp at the end.  One square root for every lane
    (the radicand selected per lane), one conversion, one ldexp (by 0 off that piece)."""
    X, big, a, z, onep = _parts(x)
    neg = signbit(x)
    zb = bits_as_fixed(from_fixed(z))                          # exact: <= 23 significant bits
    rel = ff.flag_and(ff.flag_and(big, ff.flag_not(neg)), zb != 0)   # acos(1) = 0: absolute
    ez = ff.cast(ff.shift(zb, 23, left=False), _E8)            # biased exponent of z
    parity = ff.cast(ez, _BIT)                                 # parity of d = ez - 150
    mz = Fixed.from_raw(ff.add(ff.cast(zb, _LOW23), 1 << 23, out=_M24).raw, _RAD_INT)
    n_rel = where(parity == 1, ff.shift(mz, 37, left=True), ff.shift(mz, 36, left=True))
    s = _root(where(rel, n_rel, Fixed.from_raw(ff.cast(z, _RAD_FMT).raw, _RAD_INT)))
    K = ff.mul(s, onep, out=FK.R_FMT)
    K2 = ff.add(K, K, out=FK.R_FMT)
    ax = ff.mul(a, onep, out=FK.R_FMT)                         # |x| (1 + Q)
    small = ff.sub(_PIO2_R, where(neg, ff.neg(ax, out=FK.R_FMT), ax), out=FK.R_FMT)
    r = where(big, where(neg, ff.sub(_PI_R, K2, out=FK.R_FMT), K2), small)
    # 2^((d - 36 - parity)/2 + 31) with d = ez - 150: ((ez - parity) >> 1) - 62
    e = ff.sub(ff.shift(ff.sub(ez, parity, out=_E8), 1, left=False), 62, out=_N_FMT)
    y = ff.ldexp(from_fixed(r), where(rel, e, Fixed.from_raw(np.array(0), _N_FMT)))
    return _finish(x, X, y)


def _fast_arg(x):
    """(|x|, big = |x| > 1/2, t): t = x on |x| <= 1/2, sqrt((1 - |x|)/2) beyond (binary32)."""
    a = abs(x)
    big = a > _HALF
    s = ff.sqrt(_HALF - _HALF * a)
    return a, big, where(big, s, x)


def asin(x, variant: str = "exact") -> ff.Float:
    """asin(x), binary32, x in [-1, 1] (NaN outside); exact: faithful (module docstring)."""
    check_variant(variant)
    x = as_float32(x)
    if variant == "exact":
        return _asin_exact(x)
    a, big, t = _fast_arg(x)
    neg = signbit(x)
    off = where(neg, -_PIO2_HI, _PIO2_HI)
    y = evaluate("asin", "fast", t, ftz="horner")
    r = where(big, off - where(neg, -(y + y), y + y), y)
    return where(a > _ONE, DEFAULT_NAN, r)


def acos(x, variant: str = "exact") -> ff.Float:
    """acos(x), binary32, x in [-1, 1] (NaN outside); exact: faithful (module docstring)."""
    check_variant(variant)
    x = as_float32(x)
    if variant == "exact":
        return _acos_exact(x)
    a, big, t = _fast_arg(x)
    neg = signbit(x)
    # small: pi/2 - k(x);  x > 1/2: 0 + 2 k(s);  x < -1/2: pi - 2 k(s)
    off_hi = where(big, where(neg, _PI_HI, _ZERO), _PIO2_HI)
    subtract = ff.flag_or(neg, ff.flag_not(big))      # the result is off - k, else off + k
    y = evaluate("asin", "fast", t, ftz="horner")
    yy = where(big, y + y, y)
    return where(a > _ONE, DEFAULT_NAN, off_hi + where(subtract, -yy, yy))


FUNCTIONS = {"asin": asin, "acos": acos}
DOMAINS = {"asin": (-1.0, 1.0), "acos": (-1.0, 1.0)}

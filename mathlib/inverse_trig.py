"""asin, acos, atan, atan2 of binary32 ``Float`` values (seed 6.1.4, Table 3).

Reductions (as fitting/functions.py states for the kernels of ``mathlib/polynomials.json``):

* asin/acos: the asin kernel k on |x| <= 1/2; beyond, with s = sqrt((1 - |x|)/2) (the
  argument 1/2 - |x|/2 is exact on [1/2, 1]):
  asin(x) = sign(x) (pi/2 - 2 k(s)),  acos(x) = 2 k(s) for x > 1/2, pi - 2 k(s) for x < -1/2,
  acos(x) = pi/2 - k(x) on |x| <= 1/2.
* atan, exact: |x| split at 7/16, 11/16, 19/16, 39/16 (FreeBSD's s_atanf.c, after fdlibm),
  t = (|x| - b) / (1 + b|x|) with b = 0, 1/2, 1, 3/2 (t = -1/|x| on the last piece),
  atan(|x|) = atan(b) + k(t) with the short ``atan_r`` kernel on |t| <= 7/16 (5 terms where
  the [-1, 1] kernel needs 11); the sign of x last.
  fast: the fast atan kernel on |x| <= 1, sign(x) pi/2 - k(1/x) beyond.
* atan2(y, x): t = min(|x|,|y|) / max(|x|,|y|) in [0, 1], A(t) = atan(t), then by the octant
  r = A, pi/2 - A, pi - A or pi/2 + A, and the sign of y (C99 Annex F special cases follow
  from the same formula with t = 0 for two zeros and t = 1 for two infinities).  exact: A by
  atan's reduction (three pieces on [0, 1]: a second division), the octant offset and the
  piece angle folded into one constant per lane; fast: the fast atan kernel at t.

exact variants carry the kernel as head + tail (``evaluate_parts``: head = t, tail = t^3 P)
and the constants as hi + lo, so  r = off_hi + (g*head + (off_lo + g*tail))  with
g in {+-1, +-2} (formed exactly by a doubling add and a sign flip): the one
cancellation-prone subtraction happens on the exact head.  fast variants use the fast
kernels' value y in the same formulas without the lo parts.

The kernels' x*x and Horner multiplies flush to zero (``ftz="horner"``: the same bits by
``mathlib.polynomial.check_ftz_horner``; cheaper on this machine).
Every path is computed and selected per lane (cycles independent of the data).
Special values as C's libm: NaN -> NaN; asin, acos of |x| > 1 (and +-inf) -> the default NaN
0xffc00000 (invalid); asin(+-0) = +-0, atan(+-0) = +-0, atan(+-inf) = +-pi/2, acos(1) = +0;
atan2 per C99 F.9.1.4 (signed zeros, infinities).
Stated domains: asin, acos [-1, 1]; atan, atan2 every binary32.
"""
from __future__ import annotations

import numpy as np

import fixedfloat as ff
from fixedfloat import where

from .polynomial import as_float32, check_variant, const, evaluate, evaluate_parts
from .trig import bits_as_fixed, signbit

__all__ = ["asin", "acos", "atan", "atan2"]

# hi = RN32(c), lo = RN32(c - hi), from the float64 values of pi/2 and pi (float64 is
# exact to 2^-53 relative, far below what lo needs: lo's own rounding is 2^-24 of lo).
_PIO2_HI = const(np.float32(np.pi / 2))
_PIO2_LO = const(np.float32(np.pi / 2 - float(np.float32(np.pi / 2))))
_PI_HI = const(np.float32(np.pi))
_PI_LO = const(np.float32(np.pi - float(np.float32(np.pi))))
_ZERO, _ONE, _HALF = const(0.0), const(1.0), const(0.5)
_DEFAULT_NAN = const(0xFFC00000, bits=True)


def _combine(off_hi, off_lo, h, c, minus, double=None):
    """off_hi + (g*h + (off_lo + g*c)) with g = -1 where ``minus`` (a bool array, or True for
    every lane) else +1, doubled where
    ``double`` (a bool array, or True for every lane): g*h and g*c are exact, formed as h + h
    and a sign flip rather than products."""
    if double is not None:
        h2, c2 = h + h, c + c
        h, c = (h2, c2) if double is True else (where(double, h2, h), where(double, c2, c))
    if minus is True:
        return off_hi + (-h + (off_lo + -c))
    return off_hi + (where(minus, -h, h) + (off_lo + where(minus, -c, c)))


def _asin_arg(x):
    """(|x|, big = |x| > 1/2, t): t = x on |x| <= 1/2, sqrt((1 - |x|)/2) beyond."""
    a = abs(x)
    big = a > _HALF
    s = ff.sqrt(_HALF - _HALF * a)
    return a, big, where(big, s, x)


def asin(x, variant: str = "exact") -> ff.Float:
    """asin(x), binary32, x in [-1, 1] (NaN outside)."""
    check_variant(variant)
    x = as_float32(x)
    a, big, t = _asin_arg(x)
    neg = signbit(x)
    off = where(neg, -_PIO2_HI, _PIO2_HI)
    if variant == "exact":
        h, c = evaluate_parts("asin", "exact", t, ftz="horner")
        small = h + c                                   # == evaluate("asin", "exact", x)
        r_big = _combine(off, where(neg, -_PIO2_LO, _PIO2_LO), h, c, ff.flag_not(neg),
                         double=True)
    else:
        y = evaluate("asin", "fast", t, ftz="horner")
        small = y
        r_big = off - where(neg, -(y + y), y + y)
    r = where(big, r_big, small)
    return where(a > _ONE, _DEFAULT_NAN, r)


def acos(x, variant: str = "exact") -> ff.Float:
    """acos(x), binary32, x in [-1, 1] (NaN outside)."""
    check_variant(variant)
    x = as_float32(x)
    a, big, t = _asin_arg(x)
    neg = signbit(x)
    # small: pi/2 - k(x);  x > 1/2: 0 + 2 k(s);  x < -1/2: pi - 2 k(s)
    off_hi = where(big, where(neg, _PI_HI, _ZERO), _PIO2_HI)
    subtract = ff.flag_or(neg, ff.flag_not(big))      # the result is off - k, else off + k
    if variant == "exact":
        h, c = evaluate_parts("asin", "exact", t, ftz="horner")
        off_lo = where(big, where(neg, _PI_LO, _ZERO), _PIO2_LO)
        r = _combine(off_hi, off_lo, h, c, subtract, double=big)
    else:
        y = evaluate("asin", "fast", t, ftz="horner")
        yy = where(big, y + y, y)
        r = off_hi + where(subtract, -yy, yy)
    return where(a > _ONE, _DEFAULT_NAN, r)


# ---------------------------------------------------------------- atan's reduction
# Three pieces of a = |x| (split at 1/2 and 2), each giving |t| <= 1/2, the domain of the
# ``atan_r`` kernel (fitting/functions.py):
#   a < 1/2:        t = a / 1,              atan(a) = atan(t)
#   1/2 <= a < 2:   t = (a - 1) / (a + 1),  atan(a) = pi/4 + atan(t)     (|t| <= 1/3)
#   a >= 2:         t = -1 / a,             atan(a) = pi/2 + atan(t)
# a - 1 is exact by Sterbenz on [1/2, 2], so t carries the roundings of a + 1 and of the one
# division only (numerator and denominator are selected per piece first).
_SPLIT_HI16 = (0x3F00, 0x4000)                     # high halves of 1/2 and 2 (low halves 0)
_PIECE_ANGLE = (0.0, np.pi / 4, np.pi / 2)
_U8 = ff.FixedFormat(8, 0, False)
_U16 = ff.FixedFormat(16, 0, False)
_U32 = ff.FixedFormat(32, 0, False)
_MINUS_ONE = const(-1.0)


def _hi_lo(v: float) -> tuple:
    """(RN32(v), RN32(v - RN32(v))) of a float64 value (as _PIO2_HI/_PIO2_LO above)."""
    hi = np.float32(v)
    return float(hi), float(np.float32(v - float(hi)))


def _pick(pieces, values):
    """values[i] on the lanes of piece i (``pieces``: the bool arrays 'piece >= 1', ...,
    'piece >= n-1'): a chain of selects of uniform constants (Float) or lane values."""
    out = values[0]
    for ge, v in zip(pieces, values[1:]):
        out = where(ge, v, out)
    return out


def _offsets(pieces, angles):
    """(hi, lo) of angles[i] (float64 values) on the lanes of piece i."""
    his, los = zip(*(_hi_lo(v) for v in angles))
    return _pick(pieces, [const(v) for v in his]), _pick(pieces, [const(v) for v in los])


def _atan_reduce(a):
    """(pieces, t) for a = |x| >= 0 or NaN: the flags a >= 1/2, a >= 2 (16-bit integer
    compares of the high half of a's bits: the splits' low halves are 0; NaN and inf land in
    the last piece) and t of the table above (inf: -1/inf = -0; NaN: NaN)."""
    hi16 = ff.cast(ff.shift(bits_as_fixed(a), 16, left=False), _U16)
    mid, big = (hi16 >= v for v in _SPLIT_HI16)
    num = where(big, _MINUS_ONE, where(mid, a - _ONE, a))
    den = where(big, a, where(mid, a + _ONE, _ONE))
    return (mid, big), num / den


def _float_bits(w) -> ff.Float:
    """The 32-bit integer ``w`` read back as binary32 (same bytes: no PE work)."""
    return ff.Float.from_bits(w.raw.astype(np.uint32), ff.FLOAT32)


def _atan2_ratio(num, den):
    """(piece_b, t) for 0 <= num <= den (or NaN): piece A (num < den/2): t = num/den in
    [0, 1/2]; piece B (num >= den/2, den != 0): t = (num - den)/(num + den) in [-1/3, 0]
    (atan(num/den) = pi/4 + atan(t)); one division either way (no quotient num/den first).

    * the test 2 num >= max(den, smallest subnormal) is exact, on the bits: those of 2 num
      are num's + 2^23 (normal; >= inf's when 2 num overflows) or num's << 1 (subnormal);
      two zeros fall in piece A (t = 0/0, replaced by 0 below).
    * num - den is exact (Sterbenz: den/2 <= num <= den).  num + den could overflow: for
      den >= 2^126 (biased exponent 253, 254) both are scaled by 1/4 first, exactly, by
      subtracting 2 from the exponent fields (in piece B num >= 2^125 is normal then; a NaN
      or inf num is left alone).
    * equal magnitudes (two zeros, two infinities, equal finite values) get t = 0 exactly
      (pieces A, B, B: atan2 = 0, pi/4, pi/4 of the octant); NaN makes num == den false and
      t NaN."""
    N, D = bits_as_fixed(num), bits_as_fixed(den)
    nbe = ff.cast(ff.shift(N, 23, left=False), _U8)
    dbe = ff.cast(ff.shift(D, 23, left=False), _U8)
    twice = where(nbe == 0, ff.shift(N, 1, left=True), ff.add(N, 1 << 23, out=_U32))
    piece_b = twice >= ff.maximum(D, 1)
    big = ff.sub(dbe, 253, out=_U8) < 2                       # be(den) in {253, 254}
    finite_num = ff.sub(nbe, 3, out=_U8) < 252                # be(num) in 3..254
    quarter = 1 << 24                                        # 2 in the exponent field
    ns = _float_bits(where(big, where(finite_num, ff.sub(N, quarter, out=_U32), N), N))
    ds = _float_bits(where(big, ff.sub(D, quarter, out=_U32), D))
    t = where(piece_b, ns - ds, num) / where(piece_b, ns + ds, den)
    return piece_b, where(num == den, _ZERO, t)


def atan(x, variant: str = "exact") -> ff.Float:
    """atan(x), binary32, every x (atan(+-inf) = +-pi/2).

    exact: the three-piece reduction above, one division, one short kernel (5 terms on
    |t| <= 1/2), r = off_hi + (t + (off_lo + t^3 P)); the sign of x applied last (atan is
    odd; a NaN keeps its sign, quieted).
    fast: the fast kernel on |x| <= 1 and pi/2 - k(1/x) beyond."""
    check_variant(variant)
    x = as_float32(x)
    neg = signbit(x)
    if variant == "exact":
        pieces, t = _atan_reduce(abs(x))
        h, c = evaluate_parts("atan_r", "exact", t, ftz="horner")
        off_hi, off_lo = _offsets(pieces, _PIECE_ANGLE)
        r = off_hi + (h + (off_lo + c))
        return where(neg, -r, r)
    big = abs(x) > _ONE
    t = where(big, _ONE / x, x)
    off = where(neg, -_PIO2_HI, _PIO2_HI)
    small = evaluate("atan", "fast", t, ftz="horner")
    return where(big, off - small, small)


def atan2(y, x, variant: str = "exact") -> ff.Float:
    """atan2(y, x) in [-pi, pi], binary32, every y and x (C99 Annex F special values).

    num = min(|x|,|y|), den = max(|x|,|y|); by the octant r = A, pi/2 - A, pi - A or pi/2 + A
    with A = atan(num/den), and the sign of y last.
    exact: A = piece angle + atan_r(t) with t from ``_atan2_ratio`` (no quotient num/den
    first: one division); the octant's offset and the piece angle are one constant per
    (octant, piece), carried as hi + lo, so r = K_hi + (g*h + (K_lo + g*c)) rounds once.
    fast: t = num/den (0 for two zeros, 1 for two infinities), the fast atan kernel at t."""
    check_variant(variant)
    y, x = as_float32(y), as_float32(x)
    ay, ax = abs(y), abs(x)
    swap = ay > ax
    num, den = where(swap, ax, ay), where(swap, ay, ax)
    xneg = signbit(x)
    minus = ff.flag_xor(swap, xneg)
    if variant == "exact":
        piece_b, t = _atan2_ratio(num, den)
        h, c = evaluate_parts("atan_r", "exact", t, ftz="horner")
        # octant (swap, x < 0) -> (offset, g): (F,F) 0 +, (F,T) pi -, (T,F) pi/2 -, (T,T) pi/2 +
        cases = [_offsets([piece_b], (off, off + g * np.pi / 4))
                 for off, g in ((0.0, 1.0), (np.pi, -1.0), (np.pi / 2, -1.0), (np.pi / 2, 1.0))]
        k_hi, k_lo = (where(swap, where(xneg, cases[3][i], cases[2][i]),
                            where(xneg, cases[1][i], cases[0][i])) for i in (0, 1))
        r = _combine(k_hi, k_lo, h, c, minus)
    else:
        # num == den: two zeros -> 0, two infinities -> 1 (and finite equal values: 1 anyway);
        # any NaN makes num == den false and the quotient NaN.
        t = where(num == den, where(bits_as_fixed(num) == 0, _ZERO, _ONE), num / den)
        off_hi = where(swap, _PIO2_HI, where(xneg, _PI_HI, _ZERO))
        k = evaluate("atan", "fast", t, ftz="horner")
        r = off_hi + where(minus, -k, k)
    return where(signbit(y), -r, r)


_BIG = float(np.finfo(np.float32).max)
FUNCTIONS = {"asin": asin, "acos": acos, "atan": atan, "atan2": atan2}
DOMAINS = {"asin": (-1.0, 1.0), "acos": (-1.0, 1.0), "atan": (-_BIG, _BIG),
           "atan2": (-_BIG, _BIG)}

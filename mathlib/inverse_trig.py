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
On the fast engine with nothing counting, the exact variants run as word-level twins of
these operations (``mathlib.word_level``; the same bits, tests/mathlib/
test_word_level_inverse_trig.py).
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
from .bits import _QUIET, bits_as_fixed, quiet_nan, signbit
from .constants import fixed_pi
from .polynomial import as_float32, check_variant, const, evaluate
from .word_level import word_level, wrap as wrap_words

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
_MZ_SHIFT = 36                               # acos's relative radicand: Mz 2^(36 + parity)
_E_OFFSET = 62                               # its exponent: ((ez - parity) >> 1) - 62
_ONE_BITS, _HALF_BITS = int(_ONE.bits), int(_HALF.bits)    # encodings of 1 and 1/2
_INF_BITS = 0x7F800000
_SIGN_BIT = 1 << 31
_BIAS = _ONE_BITS >> _LOW23.size             # binary32's exponent bias


def _parts(x):
    """The pieces both exact functions share: (X = bits of |x|, big = |x| > 1/2, a = |x| in
    fixed point, z = (1 - a)/2 exact, 1 + Q at T = z (big) or a^2)."""
    X = bits_as_fixed(abs(x))
    big = X > _HALF_BITS
    a = to_fixed(abs(x), _A_FMT)
    z = Fixed.from_raw(ff.sub(_ONE_A, a, out=_A_FMT).raw, FK.X2_FMT)     # (1 - a) / 2
    onep = FK.one_plus_ratio("asin", where(big, z, ff.mul(a, a, out=FK.X2_FMT)))
    return X, big, a, z, onep


def _finish(x, X, y):
    """|x| > 1 (infinities included) -> the default NaN, NaN -> the quieted NaN."""
    return where(X <= _ONE_BITS, y, where(X <= _INF_BITS, DEFAULT_NAN, quiet_nan(x)))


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
    n_rel = where(parity == 1, ff.shift(mz, _MZ_SHIFT + 1, left=True),
                  ff.shift(mz, _MZ_SHIFT, left=True))
    s = _root(where(rel, n_rel, Fixed.from_raw(ff.cast(z, _RAD_FMT).raw, _RAD_INT)))
    K = ff.mul(s, onep, out=FK.R_FMT)
    K2 = ff.add(K, K, out=FK.R_FMT)
    ax = ff.mul(a, onep, out=FK.R_FMT)                         # |x| (1 + Q)
    small = ff.sub(_PIO2_R, where(neg, ff.neg(ax, out=FK.R_FMT), ax), out=FK.R_FMT)
    r = where(big, where(neg, ff.sub(_PI_R, K2, out=FK.R_FMT), K2), small)
    # 2^((d - 36 - parity)/2 + 31) with d = ez - 150: ((ez - parity) >> 1) - 62
    e = ff.sub(ff.shift(ff.sub(ez, parity, out=_E8), 1, left=False), _E_OFFSET, out=_N_FMT)
    y = ff.ldexp(from_fixed(r), where(rel, e, Fixed.from_raw(np.array(0), _N_FMT)))
    return _finish(x, X, y)


# ------------------------------------------------------------------ word-level twins
# The exact programs above on int64 / uint32 words (mathlib.word_level): the same floors,
# wraps and selects, the same bits; the Float steps (from_fixed, ldexp, x + x q) and the
# fitted kernel (FK.one_plus_ratio) stay calls.  Lanes with |x| > 1 (infinities and NaNs
# included) are evaluated as |x| = 1: ``_finish`` replaces whatever those lanes compute
# (a select; no flags), so their intermediate values never reach a result.  Selects are
# y ^ ((v ^ y) & m) with m = 0 or all ones (the branch-free form of ``where``).

def _select(m: np.ndarray, v: np.ndarray, y: np.ndarray) -> np.ndarray:
    """v where the mask m is all ones, y where it is 0 (into y, in place)."""
    t = v ^ y
    t &= m
    y ^= t
    return y


def _parts_words(xb: np.ndarray):
    """``_parts`` on the encodings xb (uint32): (X = |x|'s encoding, unclamped, for
    ``_finish_words``; then for min(|x|, 1): the mask of big = |x| > 1/2, a, z, onep)."""
    X = xb & np.uint32(_SIGN_BIT - 1)                              # |x|'s encoding (abs)
    # to_fixed(|x|, fixed<32,31>, toward zero): |x| 2^31 is exact in binary32 (a power-of-two
    # scaling of a value <= 1 into the normal range, subnormals included), astype truncates
    a = np.minimum(X, np.uint32(_ONE_BITS)).view(np.float32)
    a = (a * np.float32(2.0 ** _A_FMT.exp)).astype(np.int64)     # 0 <= a <= 2^31
    # |x| > 1/2 <=> a > 2^30 (the binary32 values above 1/2 start at 1/2 + 2^-24)
    big = np.subtract(_ONE_A.raw >> 1, a)
    big >>= 63                                                    # all ones where a > 2^30
    # z = (1 - a) into fixed<32,31> read as fixed<32,32>: 0 <= 2^31 - a <= 2^31, no wrap
    z = np.subtract(_ONE_A.raw, a)
    # a^2 floored into fixed<32,32> (a <= 2^31: the product fits int64); it is selected only
    # where |x| <= 1/2, a <= 2^30, so its wrap at 2^32 never shows
    T = a * a
    T >>= 2 * _A_FMT.exp - FK.X2_FMT.exp
    onep = FK.one_plus_ratio("asin", Fixed(_select(big, z, T), FK.X2_FMT, _trusted=True)).raw
    return X, big, a, z, onep


def _radicand_words(z: np.ndarray) -> np.ndarray:
    """cast(z, fixed<61,62>)'s raw: z << 30, wrapped to 61 bits (a new array)."""
    n = z << (_RAD_FMT.exp - FK.X2_FMT.exp)
    return wrap_words(n, _RAD_FMT)


def _root_words(n: np.ndarray) -> np.ndarray:
    """``_root``'s raw: floor(sqrt(n)) of radicand words 0 <= n < 2^61 (exact, as ``ff.sqrt``),
    from a float64 estimate on int64 words (converted several times faster than uint64):
    float64(n) and its sqrt are within 1.5 2^-53 relative of sqrt(n) < 2^30.5, i.e. within
    2^-21.9; plus 2^-19 (rounded to 2^-23) the estimate lies in (sqrt(n), sqrt(n) + 2^-18),
    so its truncation r is floor(sqrt(n)) or one more, and r^2 > n (r^2 fits int64) tells."""
    r = np.sqrt(n.astype(np.float64))
    r += 2.0 ** -19
    r = r.astype(np.int64)
    t = r * r
    np.subtract(n, t, out=t)
    t >>= 63                                     # -1 where r^2 > n
    r += t
    return r


def _from_fixed_words(raw: np.ndarray, fmt: FixedFormat) -> np.ndarray:
    """from_fixed(Fixed(raw, fmt)).bits (the operation: one rounding in the current mode)."""
    return from_fixed(Fixed(raw, fmt, _trusted=True)).bits


def _times_onep(v: np.ndarray, v_exp: int, onep: np.ndarray) -> np.ndarray:
    """mul(v, onep, out=R_FMT) for 0 <= v <= 2^31 at exponent v_exp: the product (|.| <= 2^62:
    fits int64) floored to R_FMT.exp by >> (floor).  No wrap: the shift (2) leaves
    |.| <= 2^60, inside R_FMT's 62 signed bits."""
    p = v * onep
    p >>= v_exp + FK.ONEQ_FMT.exp - FK.R_FMT.exp
    return p


def _finish_words(x: ff.Float, xb: np.ndarray, X: np.ndarray, y: np.ndarray) -> ff.Float:
    """``_finish`` on encodings (flat), in x's shape: y where |x| <= 1, the default NaN for
    1 < |x| <= inf, x with its quiet bit set (``quiet_nan``: an add of 2^22 where the bit is
    clear = an or) for NaNs."""
    out = xb | np.uint32(_QUIET)
    np.copyto(out, DEFAULT_NAN.bits, where=X <= np.uint32(_INF_BITS))
    np.copyto(out, y, where=X <= np.uint32(_ONE_BITS))
    return ff.Float(out.reshape(x.shape), ff.FLOAT32)


def _asin_exact_words(x: ff.Float) -> ff.Float:
    """``_asin_exact`` on words (twin; the same bits)."""
    xb = x.bits.reshape(-1)
    X, big, a, z, onep = _parts_words(xb)
    K = _times_onep(_root_words(_radicand_words(z)), _ROOT_FMT.exp, onep)
    K += K                                        # K + K: s < 2^30.5, |K| < 2^59.5: no wrap
    r = np.subtract(_PIO2_R.raw, K, out=K)
    r = _from_fixed_words(wrap_words(r, FK.R_FMT), FK.R_FMT)
    q = onep - FK.ONE_Q.raw                       # sub(onep, ONE_Q, out=Q_FMT): exact, then
    q <<= FK.Q_FMT.exp - FK.ONEQ_FMT.exp          # at Q_FMT's exponent, wrapped
    q = ff.Float(_from_fixed_words(wrap_words(q, FK.Q_FMT), FK.Q_FMT), ff.FLOAT32)
    xf = ff.Float(xb, ff.FLOAT32)
    y = (xf + xf * q).bits                        # a new array (selected into below)
    r ^= xb & np.uint32(_SIGN_BIT)                # where(signbit, -r, r): neg flips the sign
    return _finish_words(x, xb, X, _select(big.astype(np.uint32), r, y))


def _acos_exact_words(x: ff.Float) -> ff.Float:
    """``_acos_exact`` on words (twin; the same bits)."""
    xb = x.bits.reshape(-1)
    X, big, a, z, onep = _parts_words(xb)
    neg = (xb.view(np.int32) >> 31).astype(np.int64)              # all ones where signbit(x)
    # rel = big, not neg, zb != 0: on the lanes that reach a result (|x| <= 1; z = 0 only
    # at |x| = 1) that is 1/2 < x < 1, one range test of the encoding (negative x wrap above)
    rel = xb - np.uint32(_HALF_BITS + 1)
    rel = rel < np.uint32(_ONE_BITS - _HALF_BITS - 1)
    rel = rel.astype(np.int64)
    np.negative(rel, out=rel)                     # all ones on rel lanes
    # zb = bits(from_fixed(z)) matters on rel lanes only, where z is exact in binary32 (x > 1/2
    # a multiple of 2^-24: z <= 2^30 a multiple of 2^7) in every mode, and normal: the integer
    # z's encoding has zb's significand Mz and biased exponent E = ez + X2_FMT.exp (that even: the
    # same parity).  Mz 2^(36 + parity) = z 2^(150 - E) 2^(36 + (E & 1)) = z << (186 - (E & ~1))
    # (z in [1, 2^31): a left shift by 30..60; < 2^61 on rel lanes: no wrap)
    E = (z.astype(np.float32).view(np.uint32) >> np.uint32(_LOW23.size)).astype(np.int64)
    n_rel = E & np.int64(~1)
    np.subtract(_BIAS + _LOW23.size + _MZ_SHIFT, n_rel, out=n_rel)
    np.left_shift(z, n_rel, out=n_rel)
    s = _root_words(_select(rel, n_rel, _radicand_words(z)))
    K2 = _times_onep(s, _ROOT_FMT.exp, onep)
    K2 += K2                                      # s < 2^30.5, |K| < 2^59.5: no wrap
    ax = _times_onep(a, _A_FMT.exp, onep)         # |x| (1 + Q), |ax| <= 2^60
    ax ^= neg
    ax -= neg                                     # neg(ax): no wrap (|ax| <= 2^60)
    r = np.subtract(_PIO2_R.raw, ax, out=ax)      # small: |r| < 2^60 + pi/2 2^59 < 2^61,
    far = np.subtract(_PI_R.raw, K2)              # no wrap; x < -1/2: pi - 2 K, wrapped
    r = _select(big, _select(neg, wrap_words(far, FK.R_FMT), K2), r)
    # e = ((ez - parity) >> 1) - 62 = (ez >> 1) - 62 = (E >> 1) - X2_FMT.exp / 2 - 62 in
    # fixed<16,0> (ez - parity >= 0 in 8 bits: no wrap; e in [-62, 65]); 0 off the rel lanes
    E >>= 1
    E -= FK.X2_FMT.exp // 2 + _E_OFFSET
    E &= rel
    y = _from_fixed_words(r, FK.R_FMT)
    # ldexp(y, e) is exact in every mode: y = 0 or normal with 2^-59 <= |y| <= 4 (a nonzero
    # R_FMT value, rounded), e in [-62, 65]: y 2^e stays normal (2^-121 .. 2^67); so an add of e to
    # y's exponent field, where y != 0
    e = E.astype(np.uint32)                       # e mod 2^32: the add wraps the same way
    e <<= _LOW23.size
    np.copyto(e, 0, where=y == 0)
    y += e
    return _finish_words(x, xb, X, y)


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
        return _asin_exact_words(x) if word_level() else _asin_exact(x)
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
        # (the twin leaves out two Float operations that never round here, from_fixed(z) and
        # ldexp; under stochastic rounding each would still take a number of the stream)
        if word_level() and ff.current_rounding() != "stochastic":
            return _acos_exact_words(x)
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

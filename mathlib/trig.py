"""sin, cos, tan of binary32 ``Float`` values (seed 6.1.4, Table 3), valid for every finite input.

Reduction: x = k*pi/2 + u, k = round(x * 2/pi), |u| <= pi/4.

* |x| <= RN32(pi/4) (0x3f490fdb): k = 0, u = x (the kernels' own domain).
* otherwise a multi-byte fixed-point Payne-Hanek reduction on the PE's integer ALU
  (``_payne_hanek``): x = M * 2^E with M the 24-bit significand (from the bit pattern) and
  E = be - 150; only the bits of 2/pi from weight 2^(E-1) down matter mod 4, so a 96-bit
  window F = floor(2^(E+94) * 2/pi) mod 2^96 is cut out of a 230-bit constant
  L = floor(2^230 * 2/pi) (``_window``: a log shifter on 32-bit Fixed words -- whole-word
  select stages of 128, 64, 32 bits, then shift-and-select stages of 16, 8, 4, 2, 1 bits,
  each producing only the bits the later stages read; the shift count and the stage flags
  are 8-bit integers).  S = M * F * 2^-94 mod 4 at 62 fraction bits as three 24x32-bit
  products (two exact, the lowest truncated; F's own truncation costs < M * 2^-94 < 2^-70;
  error < 2^-61), k = round(S) mod 4, r = S - k in [-1/2, 1/2), u = r * pi/2 in fixed<64,61>
  (pi/2 to 40 bits: relative error < 2^-39.6; product truncated: < 2^-61 absolute).  The
  worst binary32 case (x = 16367173 * 2^72, |u| = 1.6148e-9 ~ 2^-29.2; Muller, "Elementary
  Functions", ch. 11) still has u to 2^-30.8 relative.

exact variants: u stays in fixed point (fixed<62,60>; the small lanes' x converted exactly
for |x| >= 2^-36) and the kernels are evaluated there (``mathlib.fixed_kernels``), one
rounding to binary32 at the end -- no rounding of u, which alone cost up to 0.5 ulp: sin/cos
+-sin_k(u) / +-cos_k(u) by k mod 4 in ONE merged pass (``fixed_kernels.sin_or_cos``);
tan t = tan_k(u) for even k and -1/t for odd k, the reciprocal from one binary32 division
corrected by its exact residual (``_minus_reciprocal``).  |x| < 2^-30 (where sin x, tan x
round to x and cos x to 1) returns x itself (cos: the kernel gives 1 there).
fast variants: u rounded once to binary32 (``reduce_pio2``) and the fast kernels in binary32;
sin/cos one merged pass (``polynomial.evaluate_sin_or_cos``), tan's -1/t a plain division.
Cycles do not depend on the data.  Range tests (|x| <= pi/4, finite, inf, zero, sign, tiny)
compare the bit pattern as integers, not as floats (same lanes, fewer cycles).
Where ``word_level.word_level()`` holds (fast engine, nothing counting) the integer parts run
as word-level twins on numpy words, the same bits: ``_payne_hanek_words``, the rest of
``reduce_pio2_fixed`` and ``reduce_pio2`` (``_reduce_pio2_fixed_words``,
``_reduce_pio2_words``; ``_lanes_words``, ``_k_of_words``),
``_specials_words``, and ``_residuals_words`` in ``_minus_reciprocal``; the binary32
operations and conversions stay ``fixedfloat`` calls, in their order (rounding modes).

Special values as C's libm: NaN -> NaN (payload quieted), +-inf -> NaN (0xffc00000, invalid),
sin(+-0) = +-0, tan(+-0) = +-0, cos(+-0) = 1.  Stated domain: every finite binary32
(``DOMAINS`` gives the range the reports sweep).
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

import fixedfloat as ff
from fixedfloat import Fixed, FixedFormat, from_fixed, to_fixed, where

from . import fixed_kernels as FK
from .bits import U8, U32, bits_as_fixed, quiet_nan, signbit
from .constants import pi_scaled
from .polynomial import as_float32, check_variant, const, evaluate, evaluate_sin_or_cos, fmul
from .word_level import word_level, wrap as wrap_words

__all__ = ["sin", "cos", "tan", "on_reduced_domain", "reduce_pio2", "reduce_pio2_fixed",
           "two_over_pi_bits"]

U23 = FixedFormat(23, 0, False)       # low 23 bits of a word (a wrapping cast)
M24 = FixedFormat(24, 0, False)
S4 = FixedFormat(64, 62, False)       # [0, 4) with 62 fraction bits (x*2/pi mod 4)
R62 = FixedFormat(64, 62, True)       # r in [-1/2, 1/2)
Q2 = FixedFormat(8, 6, False)         # the top byte of S4 (a truncating cast)
FRAC62 = FixedFormat(62, 62, False)   # S4 mod 1 (a wrapping cast)
_DEFAULT_NAN = const(0xFFC00000, bits=True)   # x86's default NaN, what libm returns for sin(inf)
PIO4_BITS = 0x3F490FDB                # RN32(pi/4) > pi/4: the kernels' domain bound
TINY_BITS = 0x30800000                # 2^-30: below it sin x and tan x round to x, cos x to 1
_ONE, _MINUS_ONE = const(1.0), const(-1.0)
L_BITS = 230                          # L = floor(2^230 * 2/pi): window for be = 126 .. 254


# ---------------------------------------------------------------- constants (exact integers)
@lru_cache(maxsize=None)
def two_over_pi_bits(bits: int) -> int:
    """floor(2/pi * 2^bits) = floor(2^(bits+1) / pi), divided by pi to G = bits + 128 bits
    (the quotient exceeds the true value by < 2^-127, so the floor is exact unless 2/pi * 2^bits
    were within 2^-127 of an integer)."""
    G = bits + 128
    return (1 << (bits + 1 + G)) // pi_scaled(G)


def _fixed_const(value: int, fmt: FixedFormat) -> Fixed:
    return Fixed.from_raw(np.array(value, dtype=np.uint64 if not fmt.signed else np.int64), fmt)


def _window(be: Fixed) -> list:
    """F = floor(2^(be-56) * 2/pi) mod 2^96 as three 32-bit words (least significant first):
    L' = floor(L / 2^32) shifted right by t = 254 - be (clamped to 0..128, so 128 for every
    be < 126) by a log shifter: word stages 128, 64, 32 (per-lane selects of whole words: no
    shifting), then 16, 8, 4, 2, 1 (shift and merge, then select).  Each stage produces only
    the bits the later ones read: after the stage of k the remaining shifts sum to k - 1, so
    bits [0, 96 + k - 1) suffice, and a word takes the bits of the next one only if some of
    them land in that range (bits above it may be garbage: right shifts never bring them
    down into it)."""
    t = ff.minimum(ff.sub(254, be, out=U8), 128)                   # wraps for be = 255: 128
    lp = two_over_pi_bits(L_BITS) >> 32
    w = [_fixed_const((lp >> (32 * i)) & 0xFFFFFFFF, U32) for i in range(11)]  # same every lane
    for k in (128, 64, 32, 16, 8, 4, 2, 1):
        c = t >= k
        if k > 1:
            t = where(c, ff.sub(t, k, out=U8), t)
        need = 96 + k - 1
        n_out = -(-need // 32)
        if k % 32 == 0:
            w = [where(c, w[i + k // 32], w[i]) for i in range(n_out)]
            continue
        out = []
        for i in range(n_out):
            v = ff.shift(w[i], k, left=False)
            if 32 * i + 32 - k < need:                              # disjoint bits: no carry
                v = ff.add(v, ff.shift(w[i + 1], 32 - k, left=True), out=U32)
            out.append(where(c, v, w[i]))
        w = out
    return w


U61 = FixedFormat(64, 61, True)        # u = r * pi/2 (mul_format of R62 and PIO2_FMT: capped)
PIO2_FMT = FixedFormat(40, 39, False)


def _payne_hanek(X: Fixed, be: Fixed):
    """The wide path for |x| with encoding X and biased exponent be (finite, >= 0.5):
    (k bit 0, k bit 1, u) with |x| = k pi/2 + u, u in fixed<64,61> (module docstring; k's
    bits as flags).  Where ``word_level()`` allows it, the same bits come from the twin
    ``_payne_hanek_words`` (tests/mathlib/test_trig.py checks it against these operations);
    otherwise the PE's operations below run and charge their cycles."""
    if word_level():
        q1, q2, u = _payne_hanek_words(X.raw)
        return q1, q2, Fixed(u, U61, _trusted=True)
    return _payne_hanek_ops(X, be)


@lru_cache(maxsize=None)
def _window_words() -> tuple:
    """What ``_window`` computes for each biased exponent be = 0..255 (its shift t = 254 - be
    wrapped to 8 bits and clamped to 128), F = (L' >> t) mod 2^96, as two tables of uint64
    indexed by be: F's low 32-bit word f0 and its top 64 bits f2:f1."""
    lp = two_over_pi_bits(L_BITS) >> 32
    shifts = [min((254 - be) % 256, 128) for be in range(256)]
    return tuple(np.array([((lp >> t) >> lo) & ((1 << bits) - 1) for t in shifts],
                          dtype=np.uint64) for lo, bits in ((0, 32), (32, 64)))


def _payne_hanek_words(X: np.ndarray):
    """``_payne_hanek_ops``'s (q1, q2, u raw) from the encodings X of |x|, on uint64 / int64
    words: the window is a table lookup by be; M * F's three products fit 64 bits; the 102-bit
    product r * pio2 is split into four products of at most 52 bits and recombined with its
    floor (r = rh 2^32 + rl, P = Ph 2^20 + Pl: floor(rP / 2^40) = rh Ph 2^12 +
    floor((B + floor(rl Pl / 2^20)) / 2^20) with B = rh Pl 2^12 + rl Ph)."""
    U, I = np.uint64, np.int64
    w0, w21 = _window_words()
    shape = np.shape(X)
    M = np.asarray(X).reshape(-1).astype(U)              # (in place from here: a few
    t = np.right_shift(M, U(23))                         # buffers, no per-step temporaries)
    t &= U(255)                                          # be, as _lanes' U8 cast
    ti = t.view(I)
    M &= U(0x7FFFFF)
    M |= U(0x800000)
    S = np.take(w21, ti)                                 # the f2 and f1 products at once:
    S *= M                                               # (f2 2^32 + f1) M mod 2^64, as the
    f = np.take(w0, ti)                                  # f2 product's shift to exp 62 wraps
    f *= M
    f >>= U(32)                                          # the f0 product: truncated
    S += f
    S += U(1 << 61)                                      # + 1/2: round k
    q2 = S >= U(1 << 63)
    np.bitwise_and(S, U(1 << 62), out=t)
    q1 = t != 0
    S &= U((1 << 62) - 1)
    r = S.view(I)
    r -= I(1 << 61)                                      # r in [-1/2, 1/2) at 62 bits
    P = pi_scaled(38)
    ph, pl = I(P >> 20), I(P & 0xFFFFF)
    rh, rl, b = ti, f.view(I), M.view(I)
    np.right_shift(r, I(32), out=rh)
    np.bitwise_and(r, I(0xFFFFFFFF), out=rl)
    np.multiply(rh, pl << I(12), out=b)
    c = r
    np.multiply(rl, ph, out=c)
    b += c
    np.multiply(rl, pl, out=c)
    c >>= I(20)
    b += c
    b >>= I(20)
    np.multiply(rh, ph << I(12), out=c)
    c += b
    return q1.reshape(shape), q2.reshape(shape), c.reshape(shape)


def _payne_hanek_ops(X: Fixed, be: Fixed):
    """``_payne_hanek`` as the PE's operations."""
    M = ff.add(ff.cast(X, U23), 1 << 23, out=M24)                 # significand (normal x)
    f0, f1, f2 = _window(be)                                      # F = f2:f1:f0, 96 bits
    # S = M * F * 2^-94 mod 4 at 62 fraction bits: the f2 and f1 products are exact, the f0
    # product is truncated to 2^-62; the bits of 2/pi below F cost < M * 2^-94 < 2^-70
    parts = [ff.mul(M, Fixed.from_raw(f.raw, FixedFormat(32, e, False)), out=S4)
             for f, e in ((f2, 30), (f1, 62), (f0, 94))]
    S = ff.add(ff.add(ff.add(parts[0], parts[1], out=S4), parts[2], out=S4),
               _fixed_const(1 << 61, S4), out=S4)                # + 1/2: round k
    # k = floor(S) (its bits: the top byte of S read as 2 integer + 6 fraction bits)
    top = ff.cast(S, Q2)
    q2 = top >= 2
    q1 = where(q2, ff.sub(top, 2, out=Q2), top) >= 1
    r = ff.sub(ff.cast(S, FRAC62), _fixed_const(1 << 61, FRAC62), out=R62)  # r in [-1/2, 1/2)
    pio2 = _fixed_const(pi_scaled(38), PIO2_FMT)                  # floor(pi/2 * 2^39)
    return q1, q2, ff.mul(r, pio2)                                # 64 MSBs kept (truncated)


def _lanes(x: ff.Float):
    """(X = bits of |x|, be = its biased exponent, neg, small = |x| <= RN32(pi/4), finite,
    wide = finite and not small) from integer compares of the encoding."""
    X = bits_as_fixed(abs(x))
    be = ff.cast(ff.shift(X, 23, left=False), U8)
    small = X <= PIO4_BITS
    finite = be < 255
    return X, be, signbit(x), small, finite, ff.flag_and(finite, ff.flag_not(small))


_MAG = ff.FLOAT32.sign_bit - 1         # a binary32 encoding without its sign bit
_INF_BITS = 0x7F800000


def _lanes_words(bits: np.ndarray):
    """``_lanes``'s (X raw as uint32, neg, small, wide) from the encodings (uint32), with
    compares on the 32-bit words (``be`` is not needed: finite = be < 255 is X < 0x7f800000,
    as X >> 23 = be; wide, PIO4 < X < INF, is one unsigned compare of X - PIO4 - 1)."""
    b = np.asarray(bits, dtype=np.uint32)
    X = b & np.uint32(_MAG)                # abs: the sign bit cleared
    neg = b > np.uint32(_MAG)              # signbit: the top byte >= 0x80
    small = X <= np.uint32(PIO4_BITS)
    wide = X - np.uint32(PIO4_BITS + 1)
    wide = wide < np.uint32(_INF_BITS - PIO4_BITS - 1)
    return X, neg, small, wide


def _k_of(q1, q2, neg, wide) -> np.ndarray:
    """k mod 4 (uint8, the host's view of the two flags holding its bits: no PE work) of x
    from |x|'s bits q1, q2: -k mod 4 keeps bit 0 and flips bit 1 where bit 0 is set; lanes
    off the wide path get k = 0."""
    q2 = ff.flag_xor(q2, ff.flag_and(neg, q1))
    b0, b1 = ff.flag_and(q1, wide), ff.flag_and(q2, wide)
    return (b1.astype(np.uint8) << 1) | b0.astype(np.uint8)


def _k_of_words(q1, q2, neg, wide) -> np.ndarray:
    """``_k_of``'s flag operations (the reductions' twins call it) on the bytes of the bool
    flags (0 or 1): bit 1 = q2 ^ (neg & q1), bit 0 = q1, both cleared off the wide lanes (a
    product with wide's 0 or 1)."""
    k = np.logical_and(neg, q1)
    k ^= q2
    k = k.view(np.uint8) << np.uint8(1)
    k |= q1.view(np.uint8)
    k *= wide.view(np.uint8)
    return k


def _bits_of_k(k) -> tuple:
    """The two flags holding k's bits (bit 0, bit 1): reading them back is no PE work beyond
    the flag load each ``where`` charges."""
    k = np.asarray(k)
    return (k & 1) != 0, (k & 2) != 0


def reduce_pio2(x) -> tuple:
    """x = k*pi/2 + u for every binary32 x, u rounded once to binary32 (the fast variants'
    reduction): (k mod 4 as a uint8 numpy array, u Float).

    For |x| <= RN32(pi/4): k = 0 and u = x.  Otherwise ``_payne_hanek``'s u (within 2^-60 +
    2^-39.6 |u| of x - k pi/2) rounded to nearest-even.  NaN gives u = x, +-inf the default
    NaN 0xffc00000 (C: invalid), k = 0; the kernels' first op then quiets a NaN, as libm."""
    x = as_float32(x)
    if word_level():
        k, u = _reduce_pio2_words(x.bits)
        return k, ff.Float(u, ff.FLOAT32)
    X, be, neg, small, finite, wide = _lanes(x)
    q1, q2, u_fixed = _payne_hanek(X, be)
    u_big = from_fixed(u_fixed)                                   # |x| = k*pi/2 + u_big
    isinf = X == _INF_BITS
    u = where(small, x, where(finite, where(neg, -u_big, u_big),
                              where(isinf, _DEFAULT_NAN, x)))    # NaN: x, quieted by the kernel
    return _k_of(q1, q2, neg, wide), u


def _reduce_pio2_words(bits: np.ndarray):
    """``reduce_pio2``'s operations from the encodings (uint32): (k uint8, u's encodings),
    the rounding of u still ``from_fixed`` (the current mode); the selects on words: the
    negation flips the sign bit, the small and the non-finite lanes (x, or the default NaN
    for +-inf) are patched by index."""
    shape = np.shape(bits)
    flat = np.asarray(bits).reshape(-1)
    X, neg, small, wide = _lanes_words(flat)
    q1, q2, u = _payne_hanek_words(X)
    u = from_fixed(Fixed(u, U61, _trusted=True)).bits.copy()
    u ^= neg.astype(np.uint32) << np.uint32(31)
    i = np.flatnonzero(small)
    u[i] = flat[i]
    i = np.flatnonzero(X >= np.uint32(_INF_BITS))
    u[i] = np.where(X[i] == np.uint32(_INF_BITS), _DEFAULT_NAN.bits, flat[i])
    return _k_of_words(q1, q2, neg, wide).reshape(shape), u.reshape(shape)


def reduce_pio2_fixed(x) -> tuple:
    """x = k*pi/2 + u for every finite binary32 x with u in fixed point (the exact variants'
    reduction): (k mod 4 as uint8, u in ``fixed_kernels.U_FMT`` = fixed<62,60>).

    |x| <= RN32(pi/4): k = 0, u = x converted exactly (truncated below 2^-60: exact for
    |x| >= 2^-36).  Otherwise ``_payne_hanek``'s u (2^-60 absolute, 2^-39.6 relative),
    truncated to 60 fraction bits.  NaN and inf lanes get a meaningless u (their results are
    replaced)."""
    x = as_float32(x)
    if word_level():
        k, u = _reduce_pio2_fixed_words(x.bits)
        return k, Fixed(u, FK.U_FMT, _trusted=True)
    X, be, neg, small, finite, wide = _lanes(x)
    q1, q2, u_fixed = _payne_hanek(X, be)
    u_wide = ff.cast(u_fixed, FK.U_FMT)
    u = where(small, to_fixed(x, FK.U_FMT), where(neg, ff.neg(u_wide, out=FK.U_FMT), u_wide))
    return _k_of(q1, q2, neg, wide), u


_SCALE_U = np.float32(2.0 ** FK.U_FMT.exp)


def _reduce_pio2_fixed_words(bits: np.ndarray):
    """``reduce_pio2_fixed``'s operations on words, from the encodings (uint32): (k uint8,
    u raw int64 of ``FK.U_FMT``).

    * ``ff.cast(u_fixed, U_FMT)`` (rounding down, wrapping) is u >> 1 (``U61.exp`` -
      ``U_FMT.exp`` = 1 bit floored) and never wraps: |u_fixed| <= 2^61 pi/4 from its
      factors' formats (r in [-1/2, 1/2) by construction, pio2 < 2^40 at 39 bits), so
      |u >> 1| <= 2^60 and so is its negation: inside fixed<62,60>.
    * ``to_fixed(x, U_FMT)`` (toward zero, wrapping) is read only on the small lanes,
      |x| <= RN32(pi/4): there x 2^60 is exact in binary32 (a power-of-two scale, no
      overflow, subnormals land in the normal range) and below 2^60, and the float32 ->
      int64 cast truncates toward zero as the conversion does (only those lanes are
      converted: the select discards the others)."""
    U_EXP = U61.exp - FK.U_FMT.exp
    shape = np.shape(bits)
    flat = np.asarray(bits).reshape(-1)
    X, neg, small, wide = _lanes_words(flat)
    q1, q2, u = _payne_hanek_words(X)
    u >>= np.int64(U_EXP)                                  # the cast: floor, no wrap
    m = neg.astype(np.int64)
    np.negative(m, out=m)                                  # 0 or -1 (all ones)
    u ^= m
    u -= m                                                 # the neg where neg: no wrap
    i = np.flatnonzero(small)
    u[i] = (flat.view(np.float32)[i] * _SCALE_U).astype(np.int64)   # small lanes: to_fixed
    return _k_of_words(q1, q2, neg, wide).reshape(shape), u.reshape(shape)


def _specials(x: ff.Float, y: ff.Float, tiny_x: bool) -> ff.Float:
    """y on finite lanes; NaN quieted (payload kept), +-inf the default NaN; with ``tiny_x``
    (sin, tan) x itself where |x| < 2^-30 (the function rounds to x there; +-0 included)."""
    X = bits_as_fixed(abs(x))
    if tiny_x:
        y = where(X < TINY_BITS, x, y)
    return where(X < _INF_BITS, y, where(X == _INF_BITS, _DEFAULT_NAN, quiet_nan(x)))


_QUIET_BIT = np.uint32(ff.FLOAT32.quiet_bit)


def _specials_words(xb: np.ndarray, y: np.ndarray, tiny_x: bool) -> np.ndarray:
    """``_specials`` on the encodings (uint32; ``y`` is overwritten and returned), which the
    exact variants call where ``word_level()``: lanes are independent, so the selects
    patch the lanes they pick by index (tiny and non-finite lanes: rarely many);
    ``quiet_nan``'s add of 2^22 where the quiet bit is clear is an OR of that bit (no
    carry), a no-op where it is set."""
    shape = np.shape(y)
    xb, yf = np.asarray(xb).reshape(-1), y.reshape(-1)
    X = xb & np.uint32(_MAG)
    if tiny_x:
        tiny = np.flatnonzero(X < np.uint32(TINY_BITS))
        yf[tiny] = xb[tiny]
    bad = np.flatnonzero(X >= np.uint32(_INF_BITS))
    if bad.size:
        yf[bad] = np.where(X[bad] == np.uint32(_INF_BITS), _DEFAULT_NAN.bits,
                           xb[bad] | _QUIET_BIT)
    return yf.reshape(shape)


def _sin_cos_exact(x, k, u, cos_shift):
    """sin (``cos_shift`` 0) or cos (1) of x from the fixed reduction (k, u): the fixed
    merged kernel (sin lanes where k + shift is even), rounded once, signed by (k + shift).
    Where ``word_level()``: the flag operations, the signed select and ``_specials`` on
    words (the negation of a binary32 is a flip of its sign bit)."""
    k1, k2 = _bits_of_k(k)
    if word_level():
        want_sin, negate = (k1, k1 ^ k2) if cos_shift else (~k1, k2)
        y = from_fixed(FK.sin_or_cos(u, want_sin)).bits.copy()
        y ^= negate.astype(np.uint32) << np.uint32(31)
        return ff.Float(_specials_words(x.bits, y, not cos_shift), ff.FLOAT32)
    if cos_shift:               # j = k + 1: even where k is odd; j >= 2 where k is 1 or 2
        want_sin, negate = k1, ff.flag_xor(k1, k2)
    else:
        want_sin, negate = ff.flag_not(k1), k2
    y = from_fixed(FK.sin_or_cos(u, want_sin))
    return _specials(x, where(negate, -y, y), not cos_shift)


def _sin_or_cos_fast(k, u, cos_shift):
    """sin (``cos_shift`` 0) or cos (1) from the binary32 reduction (k, u): +-sin_k(u) or
    +-cos_k(u) by (k + shift) mod 4, one merged fast-kernel pass, the kernel picked per lane;
    its x*x and Horner multiplies flush to zero (``ftz="horner"``: the same bits by
    ``polynomial.check_ftz_horner``, and cheaper)."""
    k1, k2 = _bits_of_k(k)
    if cos_shift:
        want_sin, negate = k1, ff.flag_xor(k1, k2)
    else:
        want_sin, negate = ff.flag_not(k1), k2
    y = evaluate_sin_or_cos("fast", u, want_sin, ftz="horner")
    return where(negate, -y, y)


#: exact tan's reciprocal: significands as integers, their 48-bit product
_M24 = FixedFormat(24, 0, False)
_P48 = FixedFormat(48, 0, False)
_E32 = FixedFormat(32, 0)
_TL_FMT = FixedFormat(40, 61)          # t - RN32(t): |.| <= ulp/2 <= 2^-24, 61 fraction bits


def _significand(b: Fixed) -> Fixed:
    """The 24-bit significand (implicit bit included) of a normal binary32 with encoding b."""
    return ff.add(ff.cast(b, U23), 1 << 23, out=_M24)


def _minus_reciprocal(t: Fixed, th: ff.Float) -> ff.Float:
    """-1/t for the fixed-point t (fixed<62,60>, 2^-29.3 <= |t| <= 1) with th = RN32(t):

    q = RN32(-1/th) (one binary32 division); e1 = 1 + q th exactly from the integer product of
    the significands (|q th| = Mq Mt 2^-47 with Mq Mt = 2^47 (1 +- 2^-23), or 2^-46 with
    Mq Mt near 2^46 where th is a power of two or q rounded up to one), tl = t - th exactly in
    fixed point; -1/t = q (1 + e1)(1 + q tl) up to 2^-46 relative, returned as
    q + q (e1 + q tl): the correction (|.| < 2^-23) carries < 2^-40 of error, so the one
    rounding of the last add makes the result faithful (within 0.51 ulp)."""
    q = _MINUS_ONE / th
    words = word_level()
    if words:
        E, tl = _residuals_words(t.raw, th.bits, q.bits)
    else:
        E, tl = _residuals_ops(t, th, q)
    e1 = from_fixed(Fixed(E, _E1_FMT, _trusted=True))           # exact: |E| < 2^25
    tl = from_fixed(Fixed(tl, _TL_FMT, _trusted=True))
    # q tl, q corr: ~2^-24 |q| or 0, never subnormal, so the flush-to-zero multiply (the PE's
    # cheaper one) gives the plain product's bits on every lane, in every mode: |q| >= 1/2
    # (|th| <= 2) or inf (th = 0, then t = tl = 0 and both give NaN); tl and e1 are 0 or at
    # least 2^-61 (nonzero raws at exponents 61 and 47), so |q tl| >= 2^-62 and corr, a
    # nonzero sum on the grid of 2^-85, gives |q corr| >= 2^-86.  The word level takes the
    # plain multiply, which the fast engine runs natively (the flushing one checks lanes).
    corr = e1 + fmul(q, tl, ftz=not words)
    return q + fmul(q, corr, ftz=not words)


_P_ONE = 1 << 47                        # P of |q th| = 1 where |q th| = P 2^-47
_P_SPLIT = 3 << 45                      # P between 2^46 and 2^47: which scale P has
_E1_FMT = FixedFormat(_E32.size, 47)    # E read as e1 = E 2^-47 (the same bytes)


def _residuals_ops(t: Fixed, th: ff.Float, q: ff.Float) -> tuple:
    """``_minus_reciprocal``'s integer part as PE operations: the raws of E (1 + q th =
    E 2^-47) and of tl = t - th (``_TL_FMT``)."""
    P = ff.mul(_significand(bits_as_fixed(abs(q))), _significand(bits_as_fixed(abs(th))),
               out=_P48)
    hi = P >= _P_SPLIT                  # |q th| = P 2^-47 (P near 2^47), else 2^-46
    E = where(hi, ff.sub(_P_ONE, P, out=_E32), ff.shift(ff.sub(_P_ONE >> 1, P, out=_E32), 1,
                                                        left=True))
    return E.raw, ff.sub(t, to_fixed(th, FK.U_FMT), out=_TL_FMT).raw


def _residuals_words(t: np.ndarray, thb: np.ndarray, qb: np.ndarray) -> tuple:
    """``_residuals_ops`` on int64 words, from t's raws and the encodings of th and q.

    * significands: the low 23 bits (abs only clears bit 31) plus 2^23, no wrap; their
      product P < 2^48 fits ``_P48``.
    * E: sub into ``_E32`` wraps, so does the shift left; both branches are wrap32(2^47 -
      P 2^s), s = 0 where hi, else 1 (wrapping commutes with doubling): the fast engine's
      in-place wrap.
    * tl (the callers' th = RN(t), any mode, of a fixed<62,60> t): |th| <= 2, so
      ``to_fixed``'s trunc(th 2^60) is the float32 -> int64 cast of th 2^60 (exact
      scaling); its wrap to 62 bits changes it by a multiple of 2^62, which the doubling
      to tl's exponent 61 and the 40-bit wrap discard (2^63 = 0 mod 2^40); and that wrap
      of 2 (t - th) 2^60 never acts: |t - th| < ulp(th) <= 2^-23 gives |tl| < 2^38."""
    shape = np.shape(t)
    t, thb, qb = (np.asarray(a).reshape(-1) for a in (t, thb, qb))
    low, one = np.uint32((1 << U23.size) - 1), np.uint32(1 << U23.size)
    mq = qb & low
    mq |= one
    P = thb & low
    P |= one
    P = P.astype(np.int64)
    P *= mq
    lo = P < _P_SPLIT
    P <<= lo.view(np.uint8).astype(np.int64)       # P 2^s
    E = wrap_words(np.subtract(np.int64(_P_ONE), P, out=P), _E32)
    tl = (thb.view(np.float32) * _SCALE_U).astype(np.int64)
    np.subtract(t, tl, out=tl)
    tl <<= np.int64(_TL_FMT.exp - FK.U_FMT.exp)
    return E.reshape(shape), tl.reshape(shape)


def _tan_exact(x, k, u):
    """tan from the fixed reduction: t = tan_k(u) (fixed, ``fixed_kernels.odd``), RN32(t) for
    even k, ``_minus_reciprocal`` for odd k (on every lane: SIMD)."""
    t = FK.odd("tan", u)
    th = from_fixed(t)
    y = _minus_reciprocal(t, th)
    if word_level():                    # the select as th ^ ((y ^ th) & (0 - k bit 0))
        tb = th.bits.reshape(-1)
        m = (np.asarray(k).reshape(-1) & np.uint8(1)).astype(np.uint32)
        np.negative(m, out=m)
        m &= y.bits.reshape(-1) ^ tb
        m ^= tb
        return ff.Float(_specials_words(x.bits, m.reshape(th.shape), True), ff.FLOAT32)
    y = where(_bits_of_k(k)[0], y, th)
    return _specials(x, y, True)


def _tan_fast(x, k, u):
    y = evaluate("tan", "fast", u, ftz="horner")
    return where(_bits_of_k(k)[0], _MINUS_ONE / y, y)


_EXACT = {"sin": lambda x, k, u: _sin_cos_exact(x, k, u, 0),
          "cos": lambda x, k, u: _sin_cos_exact(x, k, u, 1), "tan": _tan_exact}
_FAST = {"sin": lambda x, k, u: _sin_or_cos_fast(k, u, 0),
         "cos": lambda x, k, u: _sin_or_cos_fast(k, u, 1), "tan": _tan_fast}


def _trig(name, x, variant):
    check_variant(variant)
    x = as_float32(x)
    if variant == "exact":
        return _EXACT[name](x, *reduce_pio2_fixed(x))
    return _FAST[name](x, *reduce_pio2(x))


def on_reduced_domain(name: str, x, variant: str = "exact") -> ff.Float:
    """``name``(x) (sin, cos or tan) for |x| <= RN32(pi/4), without running the reduction.

    There the reductions return k = 0 and u = x (fast) or x converted to fixed point (exact),
    so this is the same program after the reduction and gives the same bits as
    ``sin``/``cos``/``tan`` (tests/mathlib/test_trig.py checks it); it exists so the
    exhaustive sweep of the kernels' domain (``python -m reports.precision --exhaustive``)
    does not spend its time in the Payne-Hanek reduction those lanes discard.  Raises
    ValueError for any other x."""
    if name not in _EXACT:
        raise ValueError(f"on_reduced_domain: name must be one of {sorted(_EXACT)}, "
                         f"got {name!r}")
    check_variant(variant)
    x = as_float32(x)
    mag = x.bits.astype(np.uint64) & 0x7FFFFFFF
    if (mag > PIO4_BITS).any():
        bad = x.to_numpy().ravel()[np.argmax((mag > PIO4_BITS).ravel())]
        raise ValueError(f"on_reduced_domain: |x| must be <= RN32(pi/4) = "
                         f"{float(np.uint32(PIO4_BITS).view(np.float32))!r}, got {bad!r}")
    k = np.zeros(x.bits.shape, dtype=np.uint8)
    if variant == "exact":
        return _EXACT[name](x, k, to_fixed(x, FK.U_FMT))
    return _FAST[name](x, k, x)


def sin(x, variant: str = "exact") -> ff.Float:
    """sin(x), binary32, every finite x; exact: faithful (module docstring)."""
    return _trig("sin", x, variant)


def cos(x, variant: str = "exact") -> ff.Float:
    """cos(x), binary32, every finite x; exact: faithful (module docstring)."""
    return _trig("cos", x, variant)


def tan(x, variant: str = "exact") -> ff.Float:
    """tan(x), binary32, every finite x: tan_k(u) for even k, -1/tan_k(u) for odd k (the
    reciprocal runs on every lane; SIMD).

    exact: t = u + u^3 P(u^2) in fixed point, RN32(t) or the corrected reciprocal
    ``_minus_reciprocal``: faithful.  fast: the fast kernel's value t in binary32 (its
    Horner multiplies flushing to zero: the same bits, ``polynomial.check_ftz_horner``), and
    -1/t for odd k."""
    return _trig("tan", x, variant)


# the range the reports sweep densely (the functions hold for every finite binary32)
_BIG = float(np.finfo(np.float32).max)
FUNCTIONS = {"sin": sin, "cos": cos, "tan": tan}
DOMAINS = {"sin": (-_BIG, _BIG), "cos": (-_BIG, _BIG), "tan": (-_BIG, _BIG)}

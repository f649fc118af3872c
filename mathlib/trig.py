"""sin, cos, tan of binary32 ``Float`` values (seed 6.1.4, Table 3), valid for every finite input.

Reduction (``reduce_pio2``): x = k*pi/2 + u, k = round(x * 2/pi), |u| <= pi/4.

* |x| <= RN32(pi/4) (0x3f490fdb): k = 0, u = x (exact; the kernels' own domain).
* otherwise a multi-byte fixed-point Payne-Hanek reduction on the PE's integer ALU:
  x = M * 2^E with M the 24-bit significand (from the bit pattern) and E = be - 150;
  only the bits of 2/pi from weight 2^(E-1) down matter mod 4, so a 96-bit window
  F = floor(2^(E+94) * 2/pi) mod 2^96 is cut out of a 230-bit constant L = floor(2^230 * 2/pi)
  (``_window``: a log shifter on 32-bit Fixed words -- whole-word select stages of 128, 64,
  32 bits, then shift-and-select stages of 16, 8, 4, 2, 1 bits, each producing only the bits
  the later stages read; the shift count and the stage flags are 8-bit integers).
  S = M * F * 2^-94 mod 4 at 62 fraction bits as three 24x32-bit products (two exact, the
  lowest truncated; F's own truncation costs < M * 2^-94 < 2^-70; error < 2^-61),
  k = round(S) mod 4,
  r = S - k in [-1/2, 1/2), u = r * pi/2 (pi/2 to 40 bits: relative error < 2^-38), rounded
  once to binary32.
  The worst binary32 case (x = 16367173 * 2^72, |u| = 1.6148e-9 ~ 2^-29.2; Muller,
  "Elementary Functions", ch. 11) still has u's relative error < 2^-30.8 before rounding, so u
  is the correctly rounded reduced argument except within ~2^-7 ulp of a rounding boundary.

Then sin(x) = +-sin_k(u) / +-cos_k(u) and cos(x) likewise by k mod 4: the kernel's coefficient
set is selected per lane and ONE merged kernel pass runs (``evaluate_sin_or_cos``; SIMD:
both kernels would otherwise run on every lane); tan(x) = tan_k(u) for even k, -1/tan_k(u)
for odd k (one division on every lane).  Cycles do not depend on the data.  Kernels:
``mathlib/polynomials.json`` via ``mathlib.polynomial``.  Range tests (|x| <= pi/4, finite,
inf, zero, sign) compare the bit pattern as integers, not as floats (same lanes, fewer cycles).

Special values as C's libm: NaN -> NaN (payload quieted), +-inf -> NaN (0xffc00000, invalid),
sin(+-0) = +-0, tan(+-0) = +-0, cos(+-0) = 1.  Stated domain: every finite binary32
(``DOMAINS`` gives the range the reports sweep).
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

import fixedfloat as ff
from fixedfloat import Fixed, FixedFormat, from_fixed, to_fixed, where

from .polynomial import (as_float32, check_variant, const, evaluate, evaluate_parts_x2,
                         evaluate_sin_or_cos)

__all__ = ["sin", "cos", "tan", "on_reduced_domain", "reduce_pio2", "two_over_pi_bits", "signbit", "bits_as_fixed",
           "keep_zero"]

U32 = FixedFormat(32, 0, False)
U8 = FixedFormat(8, 0, False)
U23 = FixedFormat(23, 0, False)       # low 23 bits of a word (a wrapping cast)
M24 = FixedFormat(24, 0, False)
S4 = FixedFormat(64, 62, False)       # [0, 4) with 62 fraction bits (x*2/pi mod 4)
R62 = FixedFormat(64, 62, True)       # r in [-1/2, 1/2)
Q2 = FixedFormat(8, 6, False)         # the top byte of S4 (a truncating cast)
FRAC62 = FixedFormat(62, 62, False)   # S4 mod 1 (a wrapping cast)
_DEFAULT_NAN = const(0xFFC00000, bits=True)   # x86's default NaN, what libm returns for sin(inf)
PIO4_BITS = 0x3F490FDB                # RN32(pi/4) > pi/4: the kernels' domain bound
_ONE, _MINUS_ONE = const(1.0), const(-1.0)
L_BITS = 230                          # L = floor(2^230 * 2/pi): window for be = 126 .. 254


# ---------------------------------------------------------------- constants (exact integers)
def _arctan_inv(n: int, scale: int) -> int:
    """floor-ish(arctan(1/n) * 2^scale) by the Taylor series in integers (error < terms)."""
    total, term, k, sign = 0, (1 << scale) // n, 1, 1
    n2 = n * n
    while term:
        total += sign * (term // k)
        term //= n2
        k += 2
        sign = -sign
    return total


@lru_cache(maxsize=None)
def _pi_scaled(bits: int) -> int:
    """floor(pi * 2^bits), from Machin's formula pi = 16 atan(1/5) - 4 atan(1/239) computed
    with 32 guard bits (the truncation error of the series is far below 2^-32)."""
    g = bits + 32
    pi_g = 16 * _arctan_inv(5, g) - 4 * _arctan_inv(239, g)
    return pi_g >> 32


@lru_cache(maxsize=None)
def two_over_pi_bits(bits: int) -> int:
    """floor(2/pi * 2^bits) = floor(2^(bits+1) / pi), divided by pi to G = bits + 128 bits
    (the quotient exceeds the true value by < 2^-127, so the floor is exact unless 2/pi * 2^bits
    were within 2^-127 of an integer)."""
    G = bits + 128
    return (1 << (bits + 1 + G)) // _pi_scaled(G)


# ---------------------------------------------------------------- bit-level helpers
def bits_as_fixed(x: ff.Float) -> Fixed:
    """The binary32 encoding of x read as an unsigned 32-bit integer (same bytes of pixel
    memory, so no PE cycles)."""
    return Fixed.from_raw(x.bits.astype(np.int64), U32)


def signbit(x: ff.Float) -> np.ndarray:
    """Per-lane sign bit of a binary32 Float (an 8-bit compare of the top byte)."""
    return ff.cast(ff.shift(bits_as_fixed(x), 24, left=False), U8) >= 0x80


def keep_zero(x: ff.Float, y: ff.Float) -> ff.Float:
    """y, except x itself where x is +-0 (odd functions: f(+-0) = +-0): an integer compare of
    |x|'s bits with 0 (cheaper than a float compare, same lanes) and a select."""
    return where(bits_as_fixed(abs(x)) == 0, x, y)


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


def _k_of(bit0, bit1) -> np.ndarray:
    """k mod 4 as the uint8 array ``reduce_pio2`` returns: the host's view of the two flags
    that hold k's bits (no PE work)."""
    return (bit1.astype(np.uint8) << 1) | bit0.astype(np.uint8)


def _bits_of_k(k) -> tuple:
    """The two flags holding k's bits (bit 0, bit 1): reading them back is no PE work beyond
    the flag load each ``where`` charges."""
    k = np.asarray(k)
    return (k & 1) != 0, (k & 2) != 0


def reduce_pio2(x, tail: bool = False) -> tuple:
    """x = k*pi/2 + u for every binary32 x: returns (k mod 4 as a uint8 numpy array, u Float),
    and with ``tail=True`` also u_lo, the binary32 rounding of (x - k*pi/2) - u (0 where u is
    exact), for callers that carry the reduced argument as u + u_lo.

    For |x| <= RN32(pi/4): k = 0 and u = x.  Otherwise the fixed-point reduction of the module
    docstring (u + u_lo within 2^-59 + 2^-38 |u| + ulp(u_lo)/2 of x - k*pi/2; u rounded once to
    binary32, nearest-even; u_lo from the exact fixed-point difference, one more rounding).
    NaN gives u = x, +-inf the default NaN 0xffc00000 (C: invalid), k = 0; the kernels' first
    op then quiets a NaN, as libm does."""
    x = as_float32(x)
    ax = abs(x)
    X = bits_as_fixed(ax)
    be = ff.cast(ff.shift(X, 23, left=False), U8)                 # biased exponent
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
    pio2 = _fixed_const(_pi_scaled(38), FixedFormat(40, 39, False))   # floor(pi/2 * 2^39)
    u_fixed = ff.mul(r, pio2)                                     # 64 MSBs kept (truncated)
    u_big = from_fixed(u_fixed, ff.FLOAT32)                       # |x| = k*pi/2 + u_big
    # range tests as integer compares of the bits (same lanes, cheaper than float compares)
    neg = signbit(x)
    small = X <= PIO4_BITS
    finite = be < 255
    isinf = X == 0x7F800000
    # k's bits are the flags q1 (bit 0) and q2 (bit 1); -k mod 4 keeps bit 0 and flips bit 1
    # where bit 0 is set; lanes off the wide path get k = 0
    q2 = ff.flag_xor(q2, ff.flag_and(neg, q1))
    wide = ff.flag_and(finite, ff.flag_not(small))
    k = _k_of(ff.flag_and(q1, wide), ff.flag_and(q2, wide))
    u = where(small, x, where(finite, where(neg, -u_big, u_big),
                              where(isinf, _DEFAULT_NAN, x)))    # NaN: x, quieted by the kernel
    if not tail:
        return k, u
    # u_fixed - u_big is exact and |.| <= ulp(u)/2 <= 2^-25: computed mod 2^-21 in a 40-bit
    # word (the conversion back wraps, the cast takes the low 5 bytes: no PE work)
    t40 = FixedFormat(40, u_fixed.fmt.exp, True)
    lo_fixed = ff.sub(ff.cast(u_fixed, t40), to_fixed(u_big, t40), out=t40)
    lo = from_fixed(lo_fixed, ff.FLOAT32)
    lo = where(wide, where(neg, -lo, lo), const(0.0))
    return k, u, lo


def _sin_or_cos(k, u, variant, cos_shift):
    """sin (``cos_shift`` 0) or cos (1) from the reduction (k, u): +-sin_k(u) or +-cos_k(u) by
    (k + shift) mod 4, one merged kernel pass (``polynomial.evaluate_sin_or_cos``), the kernel
    picked per lane; its x*x and Horner multiplies flush to zero (``ftz="horner"``: the same
    bits by ``polynomial.check_ftz_horner``, and cheaper)."""
    k1, k2 = _bits_of_k(k)
    if cos_shift:               # j = k + 1: even where k is odd; j >= 2 where k is 1 or 2
        want_sin, negate = k1, ff.flag_xor(k1, k2)
    else:
        want_sin, negate = ff.flag_not(k1), k2
    y = evaluate_sin_or_cos(variant, u, want_sin, ftz="horner")
    return where(negate, -y, y)


def _sin_from(x, k, u, ulo, variant):
    y = _sin_or_cos(k, u, variant, 0)
    # sin(-0) = -0: the exact kernel x + x^3 P gives -0 + (+0) = +0 (P(0) < 0)
    return keep_zero(x, y) if variant == "exact" else y


def _cos_from(x, k, u, ulo, variant):
    return _sin_or_cos(k, u, variant, 1)


def _tan_from(x, k, u, ulo, variant):
    if variant == "fast":
        y = evaluate("tan", "fast", u, ftz="horner")
    else:
        head, tail, u2 = evaluate_parts_x2("tan", "exact", u, ftz="horner")
        y = head + (tail + ulo * (_ONE + u2))
    y = where(_bits_of_k(k)[0], _MINUS_ONE / y, y)
    return keep_zero(x, y) if variant == "exact" else y  # tan(+-0) = +-0 (u + (+0) is +0)


_FROM_REDUCTION = {"sin": _sin_from, "cos": _cos_from, "tan": _tan_from}


def _trig(name, x, variant):
    check_variant(variant)
    x = as_float32(x)
    if name == "tan" and variant == "exact":
        k, u, ulo = reduce_pio2(x, tail=True)
    else:
        (k, u), ulo = reduce_pio2(x), None
    return _FROM_REDUCTION[name](x, k, u, ulo, variant)


def on_reduced_domain(name: str, x, variant: str = "exact") -> ff.Float:
    """``name``(x) (sin, cos or tan) for |x| <= RN32(pi/4), without running the reduction.

    There ``reduce_pio2`` returns k = 0, u = x and u_lo = +0 (its first case), so this is the
    same program after the reduction and gives the same bits as ``sin``/``cos``/``tan``
    (tests/mathlib/test_trig.py checks it); it exists so the exhaustive sweep of the kernels'
    domain (``python -m reports.precision --exhaustive``) does not spend its hours in the
    Payne-Hanek reduction those lanes discard.  Raises ValueError for any other x."""
    if name not in _FROM_REDUCTION:
        raise ValueError(f"on_reduced_domain: name must be one of {sorted(_FROM_REDUCTION)}, "
                         f"got {name!r}")
    check_variant(variant)
    x = as_float32(x)
    mag = x.bits.astype(np.uint64) & 0x7FFFFFFF
    if (mag > PIO4_BITS).any():
        bad = x.to_numpy().ravel()[np.argmax((mag > PIO4_BITS).ravel())]
        raise ValueError(f"on_reduced_domain: |x| must be <= RN32(pi/4) = "
                         f"{float(np.uint32(PIO4_BITS).view(np.float32))!r}, got {bad!r}")
    k = np.zeros(x.bits.shape, dtype=np.uint8)
    return _FROM_REDUCTION[name](x, k, x, const(0.0), variant)


def sin(x, variant: str = "exact") -> ff.Float:
    """sin(x), binary32, every finite x; exact: <= 1 ulp on |x| <= pi/4 (kernel error)."""
    return _trig("sin", x, variant)


def cos(x, variant: str = "exact") -> ff.Float:
    """cos(x), binary32, every finite x; exact: <= 1 ulp on |x| <= pi/4 (kernel error)."""
    return _trig("cos", x, variant)


def tan(x, variant: str = "exact") -> ff.Float:
    """tan(x), binary32, every finite x: tan_k(u) for even k, -1/tan_k(u) for odd k (the one
    division runs on every lane; SIMD).

    exact: the kernel is carried as head + tail (``evaluate_parts``: u + u^3 P) and the
    reduction's rounding u_lo enters first-order, y = u + (u^3 P + u_lo (1 + u^2)) (tan' =
    1 + tan^2; using the kernel's u^2 instead of tan^2 changes the correction by less than
    0.4 |u_lo| <= 0.2 ulp(u)); then y for even k, -1/y for odd k.  Max error 1.6 ulp measured
    (tests/mathlib/test_trig.py: at most 2 ulp everywhere).
    fast: the fast kernel's value t, and -1/t for odd k.

    Both kernels run u*u and their Horner multiplies with flush-to-zero (``ftz="horner"``):
    the same bits as IEEE multiplies by the Horner lemma of
    ``mathlib.polynomial.check_ftz_horner`` (a flushed product is absorbed by the next
    coefficient; u2 flushes only for |u| < 2^-63, where u*u2 is +-0 either way and 1 + u2 is
    1 either way).  The products of the head + tail split and of the correction stay IEEE."""
    return _trig("tan", x, variant)


# the range the reports sweep densely (the functions hold for every finite binary32)
_BIG = float(np.finfo(np.float32).max)
FUNCTIONS = {"sin": sin, "cos": cos, "tan": tan}
DOMAINS = {"sin": (-_BIG, _BIG), "cos": (-_BIG, _BIG), "tan": (-_BIG, _BIG)}

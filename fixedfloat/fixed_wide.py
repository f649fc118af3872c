"""Two-limb (128-bit) integers on numpy arrays: the fast fixed-point engine's wide path.

``fixed_fast`` keeps intermediates in int64 when they fit in 62 bits and otherwise fell back
to numpy object arrays of Python ints (exact, ~100x slower).  The ops here cover the common
wide case exactly without objects: results **truncated toward -inf ("down") and wrapped**
into a format of at most 64 bits -- every ``mul`` (products of two <= 64-bit operands, up to
128 bits), and ``add``/``sub``/``cast`` whose aligned operands or result leave int64.

A value is a pair ``(hi, lo)``: ``hi`` int64, ``lo`` uint64, value = hi 2^64 + lo (two's
complement over 128 bits).  Products split each magnitude into 32-bit halves (four exact
uint64 partial products); shifts and sums carry between the limbs.  ``low_bits`` gives the
value modulo 2^64, which is all a <= 64-bit wrapped result keeps.  Semantics are those of
``fixed_fast.finish`` (floor, then wrap); tests compare both paths (tests/fixed/test_wide_limbs.py).
"""
from __future__ import annotations

import numpy as np

from .fixed_format import FixedFormat

U64, I64 = np.uint64, np.int64
_M32 = U64(0xFFFFFFFF)


def limbs(raw: np.ndarray):
    """(hi, lo) of int64 or uint64 raw values (uint64 raw: an unsigned 64-bit format)."""
    if raw.dtype == U64:
        return np.zeros(raw.shape, I64), raw
    r = raw.astype(I64, copy=False)
    return r >> I64(63), r.view(U64)


def shl(hi, lo, k: int):
    """(hi, lo) * 2^k, 0 <= k < 64 (the value must fit in 128 bits)."""
    if k == 0:
        return hi, lo
    return (hi << I64(k)) | (lo >> U64(64 - k)).view(I64), lo << U64(k)


def shr(hi, lo, k: int):
    """floor((hi, lo) / 2^k), 0 <= k < 128."""
    if k == 0:
        return hi, lo
    if k >= 64:
        return hi >> I64(63), (hi >> I64(k - 64)).view(U64)
    return hi >> I64(k), (lo >> U64(k)) | (hi << I64(64 - k)).view(U64)


def add(a, b):
    lo = a[1] + b[1]
    carry = (lo < a[1]).astype(I64)
    return a[0] + b[0] + carry, lo


def neg(a):
    lo = ~a[1] + U64(1)
    return ~a[0] + (lo == 0).astype(I64), lo


def _umul(a: np.ndarray, b: np.ndarray):
    """Exact a * b of uint64 arrays as (hi, lo) uint64."""
    a0, a1 = a & _M32, a >> U64(32)
    b0, b1 = b & _M32, b >> U64(32)
    p00, p01, p10, p11 = a0 * b0, a0 * b1, a1 * b0, a1 * b1
    mid = (p00 >> U64(32)) + (p01 & _M32) + (p10 & _M32)
    lo = (p00 & _M32) | (mid << U64(32))
    hi = p11 + (p01 >> U64(32)) + (p10 >> U64(32)) + (mid >> U64(32))
    return hi, lo


def _magnitude(raw: np.ndarray):
    """(|raw| as uint64, negative mask); |-2^63| = 2^63 is right in uint64."""
    if raw.dtype == U64:
        return raw, None
    r = raw.astype(I64, copy=False)
    return np.abs(r).view(U64), r < 0


def mul(a: np.ndarray, b: np.ndarray):
    """Exact product of two raw arrays (int64 or uint64; |product| < 2^127) as (hi, lo)."""
    ma, na = _magnitude(a)
    mb, nb = _magnitude(b)
    hi, lo = _umul(ma, mb)
    negative = na if nb is None else (nb if na is None else na ^ nb)
    if negative is None:
        return hi.view(I64), lo
    m = -negative.astype(I64)                        # 0 or -1: conditional two's complement
    lo ^= m.view(U64)
    hi = hi.view(I64) ^ m
    inc = (m & I64(1)).view(U64)
    lo += inc
    hi += (lo < inc).astype(I64)                     # the carry out of the low limb
    return hi, lo


def to_format(v, s: int, out: FixedFormat) -> np.ndarray:
    """floor(v / 2^s) (s >= 0) or v * 2^-s (s < 0) wrapped into ``out`` (size <= 64): the
    raw array in ``out``'s dtype (uint64 for an unsigned 64-bit format, else int64)."""
    if s > 0:
        lo = shr(*v, s)[1]
    else:
        lo = v[1] << U64(-s) if -s < 64 else np.zeros_like(v[1])   # only the low bits stay
    return wrap_low(lo, out)


def wrap_low(lo: np.ndarray, out: FixedFormat) -> np.ndarray:
    """The low ``out.size`` bits of the uint64 ``lo``, as ``out``'s raw values."""
    size = out.size
    if not out.signed:
        return lo if size == 64 else (lo & U64((1 << size) - 1)).view(I64)
    sh = I64(64 - size)
    return (lo.view(I64) << sh) >> sh

"""Bit-level helpers on binary32 ``Float`` values: the encoding read as an integer.

A Float and the 32-bit integer of its encoding are the same four bytes of pixel memory, so
reading one as the other (``bits_as_fixed``, ``float_bits``) is no PE work; the tests built
on them (sign, zero, NaN, range) are integer compares, cheaper than float compares and giving
the same lanes.
"""
from __future__ import annotations

import numpy as np

import fixedfloat as ff
from fixedfloat import Fixed, FixedFormat, where

__all__ = ["U32", "U8", "bits_as_fixed", "float_bits", "signbit", "keep_zero", "is_nan",
           "quiet_nan"]

U32 = FixedFormat(32, 0, False)
U8 = FixedFormat(8, 0, False)
_BIT = FixedFormat(1, 0, False)
_QUIET = 1 << 22                   # the quiet bit of a binary32 NaN


def bits_as_fixed(x: ff.Float) -> Fixed:
    """The binary32 encoding of x read as an unsigned 32-bit integer (no PE work)."""
    return Fixed.from_raw(x.bits.astype(np.int64), U32)


def float_bits(w: Fixed) -> ff.Float:
    """The 32-bit integer ``w`` read back as binary32 (the same bytes: no PE work)."""
    return ff.Float.from_bits(w.raw.astype(np.uint32), ff.FLOAT32)


def signbit(x: ff.Float) -> np.ndarray:
    """Per-lane sign bit of a binary32 Float (an 8-bit compare of the top byte)."""
    return ff.cast(ff.shift(bits_as_fixed(x), 24, left=False), U8) >= 0x80


def keep_zero(x: ff.Float, y: ff.Float) -> ff.Float:
    """y, except x itself where x is +-0 (odd functions: f(+-0) = +-0): an integer compare of
    |x|'s bits with 0 (cheaper than a float compare, same lanes) and a select."""
    return where(bits_as_fixed(abs(x)) == 0, x, y)


def is_nan(x: ff.Float) -> np.ndarray:
    """NaN lanes from the encoding: 2*bits (the sign shifted out) > 2*0x7f800000, an integer
    shift and compare (cheaper than the float compare x != x; the same lanes)."""
    return ff.shift(bits_as_fixed(x), 1, left=True) > 0xFF000000


def quiet_nan(x: ff.Float) -> ff.Float:
    """x with its quiet bit set where it is clear (for NaN lanes: the NaN an arithmetic op
    would return, payload and sign kept; other lanes are the caller's to discard): one bit
    test and an integer add of 2^22 on the encoding."""
    b = bits_as_fixed(x)
    clear = ff.cast(ff.shift(b, 22, left=False), _BIT) == 0
    return float_bits(where(clear, ff.add(b, _QUIET, out=U32), b))

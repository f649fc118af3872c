"""The fast engine for fixed point: word-level numpy on the raw integers.

Each function takes raw integer arrays (already broadcast to one shape) and
formats, and returns the raw result in the result format the caller chose
(``fixed_format``).  Intermediates are int64 when every value fits in 62
bits, else numpy object arrays of Python ints (exact, slower).  The
microcode engine (``fixed_microcode``) computes the same bits from bytes.
"""

from __future__ import annotations

import numpy as np

from .fixed_format import FixedFormat
from .rounding import round_shift_right

_SAFE_BITS = 62


def wide(raw: np.ndarray, bits_needed: int) -> np.ndarray:
    """``raw`` as int64 if ``bits_needed`` fit safely, else Python ints."""
    if bits_needed <= _SAFE_BITS and raw.dtype != object:
        return raw.astype(np.int64)
    return raw.astype(object)


def to_raw(v: np.ndarray, fmt: FixedFormat) -> np.ndarray:
    """Store exact in-range integers as the format's raw dtype."""
    if fmt.size == 64 and not fmt.signed:
        return np.asarray(v, dtype=object).astype(np.uint64)
    return np.asarray(v).astype(np.int64)


def wrap(v: np.ndarray, fmt: FixedFormat) -> np.ndarray:
    """``v`` reduced modulo ``2**size`` into the format's range."""
    m = 1 << fmt.size
    if v.dtype != object and fmt.size <= _SAFE_BITS:
        r = v & (m - 1)
        if fmt.signed:
            r = np.where(r > fmt.max_raw, r - m, r)
        return r
    v = v.astype(object)
    r = v % m
    if fmt.signed:
        r = np.where(r > fmt.max_raw, r - m, r)
    return r


def saturate(v: np.ndarray, fmt: FixedFormat) -> np.ndarray:
    """``v`` clamped to the format's range."""
    if v.dtype == object:
        return np.array([min(max(int(x), fmt.min_raw), fmt.max_raw) for x in v.reshape(-1)],
                        dtype=object).reshape(v.shape)
    return np.clip(v, fmt.min_raw, fmt.max_raw)


def rescale(v: np.ndarray, e_in: int, e_out: int, mode: str, bits: int) -> np.ndarray:
    """Integers ``v`` at exponent ``e_in`` re-expressed at ``e_out``, rounded."""
    s = e_in - e_out
    if s <= 0:
        v = wide(v, bits - s)
        return v * (1 << -s) if v.dtype != object else v * (1 << -s)
    return round_shift_right(wide(v, bits), s, mode)


def cast(v: np.ndarray, e_in: int, bits: int, out: FixedFormat, rounding: str,
         overflow: str) -> np.ndarray:
    """The exact value ``v * 2**-e_in`` (``bits`` wide) in format ``out``."""
    r = rescale(v, e_in, out.exp, rounding, bits)
    r = wrap(r, out) if overflow == "wrap" else saturate(r, out)
    return to_raw(r, out)


def _bits(f: FixedFormat) -> int:
    return f.size + 1


def align(raw: np.ndarray, f: FixedFormat, e: int) -> np.ndarray:
    """Exact integers of ``raw`` (format ``f``) at the finer exponent ``e``."""
    return wide(raw, _bits(f) + e - f.exp) * (1 << (e - f.exp)) if e > f.exp else wide(raw, _bits(f))


def add(a, fa, b, fb, out, sign=1):
    e = max(fa.exp, fb.exp)
    bits = max(fa.size - fa.exp, fb.size - fb.exp) + e + 2
    x = wide(align(a, fa, e), bits)
    y = wide(align(b, fb, e), bits)
    return cast(x + y if sign > 0 else x - y, e, bits, out, "down", "wrap")


def neg(a, fa, out):
    return cast(-wide(a, _bits(fa)), fa.exp, _bits(fa) + 1, out, "down", "wrap")


def absolute(a, fa, out):
    x = wide(a, _bits(fa))
    return cast(np.where(x < 0, -x, x), fa.exp, _bits(fa) + 1, out, "down", "wrap")


def mul(a, fa, b, fb, out):
    bits = fa.size + fb.size + 1
    return cast(wide(a, bits) * wide(b, bits), fa.exp + fb.exp, bits, out, "down", "wrap")


def div(a, fa, b, fb, out):
    """Quotient ``trunc(a / b)`` at ``out.exp``, wrapping; ``x/0`` saturates."""
    # a/b = (A / B) * 2**(eb - ea); at out.exp: Q = trunc(A * 2**(out.exp - ea + eb) / B)
    s = out.exp - fa.exp + fb.exp
    bits = fa.size + max(s, 0) + fb.size + 2
    A = wide(a, bits)
    B = wide(b, bits)
    if s >= 0:
        num, den = A * (1 << s), B
    else:
        num, den = A, B * (1 << -s)
    zero = den == 0
    safe = np.where(zero, 1, den)
    q = abs_(num) // abs_(safe)
    q = np.where((num < 0) != (safe < 0), -q, q)
    q = wrap(q, out)
    q = np.where(zero, np.where(A >= 0, out.max_raw, out.min_raw), q)
    return to_raw(q, out)


def abs_(x):
    return np.where(x < 0, -x, x)


def mod(a, fa, b, fb, out):
    """RenderMan ``mod``: ``a - b*floor(a/b)`` (sign of ``b``); ``a % 0 = 0``."""
    e = max(fa.exp, fb.exp)
    bits = max(fa.size - fa.exp, fb.size - fb.exp) + e + 2
    x = wide(align(a, fa, e), bits)
    y = wide(align(b, fb, e), bits)
    zero = y == 0
    r = x % np.where(zero, 1, y)          # numpy/Python % takes the sign of the divisor
    r = np.where(zero, 0, r)
    return cast(r, e, bits, out, "down", "wrap")


def sqrt(a, fa, out):
    """``floor(sqrt(a))`` at ``out.exp``; negative inputs give 0."""
    e2 = 2 * out.exp
    x = wide(a, _bits(fa) + 1)
    x = np.where(x < 0, 0, x)
    x = x * (1 << (e2 - fa.exp))
    flat = x.reshape(-1)
    from math import isqrt
    r = np.array([isqrt(int(v)) for v in flat], dtype=object) if flat.dtype == object else _isqrt64(flat)
    return to_raw(r.reshape(x.shape), out)


def _isqrt64(x: np.ndarray) -> np.ndarray:
    """Exact floor square root of non-negative int64 values."""
    r = np.floor(np.sqrt(x.astype(np.float64))).astype(np.int64)
    r = np.where(r * r > x, r - 1, r)
    r = np.where((r + 1) * (r + 1) <= x, r + 1, r)
    r = np.where(r * r > x, r - 1, r)
    return r


def compare(a, fa, b, fb):
    """Sign of ``a - b`` (-1, 0, 1) as int8."""
    e = max(fa.exp, fb.exp)
    x = align(a, fa, e)
    y = align(b, fb, e)
    if x.dtype == object or y.dtype == object:
        x, y = x.astype(object), y.astype(object)
    return np.sign(x - y).astype(np.int8) if x.dtype != object else np.array(
        [(u > v) - (u < v) for u, v in zip(x.reshape(-1), y.reshape(-1))], dtype=np.int8).reshape(x.shape)


def minmax(a, fa, b, fb, out, take_max):
    c = compare(a, fa, b, fb)
    e = out.exp
    x = align(a, fa, e)
    y = align(b, fb, e)
    pick = (c > 0) if take_max else (c < 0)
    return to_raw(np.where(pick, x, y), out)


def shift(a, fa, k, left):
    """Raw shift within the format: ``a << k`` wraps, ``a >> k`` floors."""
    x = wide(a, fa.size + 1 + (k if left else 0))
    if left:
        return to_raw(wrap(x * (1 << k), fa), fa)
    return to_raw(x >> k if x.dtype != object else np.array([int(v) >> k for v in x.reshape(-1)],
                                                           dtype=object).reshape(x.shape), fa)

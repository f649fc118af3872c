"""The fast engine for fixed point: word-level numpy on the raw integers.

Each function takes raw integer arrays (already broadcast to one shape) and
formats, and returns the raw result in the result format the caller chose
(``fixed_format``).  Intermediates are int64 when every value fits in 62
bits, else numpy object arrays of Python ints (exact, slower).  The
microcode engine (``fixed_microcode``) computes the same bits from bytes.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from . import fixed_wide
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
        if isinstance(v, np.ndarray) and v.dtype in (np.int64, np.uint64):
            return v.astype(np.uint64, copy=False)      # in-range values are >= 0
        return np.asarray(v, dtype=object).astype(np.uint64)
    return np.asarray(v).astype(np.int64, copy=False)


def wrap(v: np.ndarray, fmt: FixedFormat, inplace: bool = False) -> np.ndarray:
    """``v`` reduced modulo ``2**size`` into the format's range.

    ``inplace=True`` (for a fresh int64 array the caller owns) reuses ``v``'s
    memory: a million-lane result then costs two in-place passes instead of
    two freshly allocated (page-faulting) arrays."""
    m = 1 << fmt.size
    if inplace and v.dtype == np.int64 and fmt.size < 64:
        if fmt.signed:
            sh = np.int64(64 - fmt.size)
            v <<= sh                                 # keep the low `size` bits at the top,
            v >>= sh                                 # then sign-extend them back down
        else:
            v &= np.int64(m - 1)
        return v
    if v.dtype != object and fmt.size in (8, 16, 32):
        native = np.dtype(f"{'i' if fmt.signed else 'u'}{fmt.size // 8}")
        return v.astype(native).astype(np.int64)     # C casts truncate: a wrap
    if v.dtype != object and fmt.size <= _SAFE_BITS:
        if fmt.signed:
            h = 1 << (fmt.size - 1)
            return ((v + h) & (m - 1)) - h
        return v & (m - 1)
    v = v.astype(object)
    r = v % m
    if fmt.signed:
        r = np.where(r > fmt.max_raw, r - m, r)
    return r


def finish(v: np.ndarray, lo: int, hi: int, e: int, out: FixedFormat,
           rounding: str = "down", overflow: str = "wrap", fresh: bool = False) -> np.ndarray:
    """Exact integers ``v`` at exponent ``e`` (known range ``[lo, hi]``) stored
    in format ``out``: rescaled with ``rounding``, then wrapped or saturated
    (skipped when the range already fits).  ``fresh=True``: ``v`` is a
    temporary the caller owns and may be overwritten."""
    s = e - out.exp
    if s > 0 and rounding == "down" and v.dtype != object:
        v = v >> np.int64(s)                     # floor: round_shift_right's "down", one pass
        lo, hi = lo >> s, hi >> s
    elif s > 0:
        v = round_shift_right(v, s, rounding)
        lo, hi = lo >> s, (hi >> s) + (0 if rounding == "down" else 1)
    elif s < 0:
        lo, hi = lo << -s, hi << -s
        if v.dtype != object and not (-(1 << 62) <= lo and hi < (1 << 62)):
            v = v.astype(object)
        v = v * (1 << -s)
    if not (out.min_raw <= lo and hi <= out.max_raw):
        v = wrap(v, out, inplace=fresh or s != 0) if overflow == "wrap" else saturate(v, out)
    return to_raw(v, out)


def ints(raw: np.ndarray, lo: int, hi: int) -> np.ndarray:
    """``raw`` as int64 if every value in ``[lo, hi]`` fits int64, else
    Python ints."""
    if -(1 << 63) <= lo and hi < (1 << 63) and raw.dtype != object:
        return raw.astype(np.int64, copy=False)
    return raw.astype(object)


def saturate(v: np.ndarray, fmt: FixedFormat) -> np.ndarray:
    """``v`` clamped to the format's range."""
    if v.dtype == object:
        return np.array([min(max(int(x), fmt.min_raw), fmt.max_raw) for x in v.reshape(-1)],
                        dtype=object).reshape(v.shape)
    return np.clip(v, fmt.min_raw, fmt.max_raw)


def _int64_ok(lo: int, hi: int) -> bool:
    return -(1 << 62) <= lo and hi < (1 << 62)


def cast(a, fa: FixedFormat, out: FixedFormat, rounding: str, overflow: str) -> np.ndarray:
    """Raw ``a`` of format ``fa`` in format ``out``."""
    s = fa.exp - out.exp
    if rounding == "down" and overflow == "wrap" and a.dtype != object and not (
            _int64_ok(fa.min_raw, fa.max_raw) and (s >= 0 or _int64_ok(fa.min_raw << -s,
                                                                       fa.max_raw << -s))):
        return fixed_wide.to_format(fixed_wide.limbs(a), s, out)   # exact, no objects
    return finish(ints(a, fa.min_raw, fa.max_raw), fa.min_raw, fa.max_raw, fa.exp, out,
                  rounding, overflow)


def _bits(f: FixedFormat) -> int:
    return f.size + 1


def align(raw: np.ndarray, f: FixedFormat, e: int) -> np.ndarray:
    """Exact integers of ``raw`` (format ``f``) at the finer exponent ``e``."""
    return wide(raw, _bits(f) + e - f.exp) * (1 << (e - f.exp)) if e > f.exp else wide(raw, _bits(f))


@lru_cache(maxsize=4096)
def _add_ranges(fa: FixedFormat, fb: FixedFormat, sign: int):
    """Format-only part of ``add``: (exponent, operand shifts, result range,
    range every intermediate lies in)."""
    e = max(fa.exp, fb.exp)
    sa, sb = e - fa.exp, e - fb.exp
    if sign > 0:
        lo, hi = (fa.min_raw << sa) + (fb.min_raw << sb), (fa.max_raw << sa) + (fb.max_raw << sb)
    else:
        lo, hi = (fa.min_raw << sa) - (fb.max_raw << sb), (fa.max_raw << sa) - (fb.min_raw << sb)
    wlo = min(lo, fa.min_raw << sa, fb.min_raw << sb, -(fb.max_raw << sb))
    whi = max(hi, fa.max_raw << sa, fb.max_raw << sb, -(fb.min_raw << sb))
    return e, sa, sb, lo, hi, wlo, whi


def add(a, fa, b, fb, out, sign=1):
    e, sa, sb, lo, hi, wlo, whi = _add_ranges(fa, fb, sign)
    if not _int64_ok(wlo, whi) and sa < 64 and sb < 64 and a.dtype != object and b.dtype != object:
        x = fixed_wide.shl(*fixed_wide.limbs(a), sa)
        y = fixed_wide.shl(*fixed_wide.limbs(b), sb)
        v = fixed_wide.add(x, y if sign > 0 else fixed_wide.neg(y))
        return fixed_wide.to_format(v, e - out.exp, out)        # floor + wrap, as finish
    x = ints(a, wlo, whi)
    y = ints(b, wlo, whi)
    if sa:
        x = x * (1 << sa)
    if sb:
        y = y * (1 << sb)
    return finish(x + y if sign > 0 else x - y, lo, hi, e, out, fresh=True)


def neg(a, fa, out):
    return finish(-ints(a, -fa.max_raw, -fa.min_raw), -fa.max_raw, -fa.min_raw, fa.exp, out)


def absolute(a, fa, out):
    x = ints(a, -fa.max_raw, -fa.min_raw)
    return finish(np.abs(x) if x.dtype != object else np.where(x < 0, -x, x),
                  0, max(fa.max_raw, -fa.min_raw), fa.exp, out)


def mul(a, fa, b, fb, out):
    corners = [x * y for x in (fa.min_raw, fa.max_raw) for y in (fb.min_raw, fb.max_raw)]
    lo, hi = min(corners), max(corners)
    if (not (-(1 << 63) <= lo and hi < (1 << 63)) and a.dtype != object and b.dtype != object
            and (fa.signed or fb.signed or fa.size + fb.size < 128)):
        return fixed_wide.to_format(fixed_wide.mul(a, b), fa.exp + fb.exp - out.exp, out)
    return finish(ints(a, lo, hi) * ints(b, lo, hi), lo, hi, fa.exp + fb.exp, out, fresh=True)


def div(a, fa, b, fb, out):
    """Quotient ``trunc(a / b)`` at ``out.exp``, wrapping; ``x/0`` saturates."""
    # a/b = (A / B) * 2**(eb - ea); at out.exp: Q = trunc(A * 2**(out.exp - ea + eb) / B)
    s = out.exp - fa.exp + fb.exp
    if (fa.size - fa.signed + max(s, 0) <= _SAFE_BITS
            and fb.size - fb.signed + max(-s, 0) <= _SAFE_BITS
            and out.max_raw < (1 << 63) and a.dtype != object and b.dtype != object):
        return _div_int64(a.astype(np.int64), b.astype(np.int64), s, out)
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
    sat = np.where(A >= 0, np.array(out.max_raw, dtype=object), np.array(out.min_raw, dtype=object))
    q = np.where(zero, sat, q.astype(object))
    return to_raw(q, out)


def _div_int64(A, B, s, out):
    """``div`` when the scaled dividend and divisor fit int64 (the same rules)."""
    num, den = (A << np.int64(s), B) if s >= 0 else (A, B << np.int64(-s))
    zero = den == 0
    q = np.abs(num) // np.abs(np.where(zero, 1, den))
    q = np.where((num < 0) != (den < 0), -q, q)
    q = wrap(q, out)
    q = np.where(zero, np.where(A >= 0, np.int64(out.max_raw), np.int64(out.min_raw)), q)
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
    lo = min(0, fb.min_raw << (e - fb.exp))
    hi = max(0, fb.max_raw << (e - fb.exp))
    return finish(r, lo, hi, e, out)


def sqrt(a, fa, out):
    """``floor(sqrt(a))`` at ``out.exp``; negative inputs give 0."""
    e2 = 2 * out.exp
    x = wide(a, fa.size - fa.signed + max(e2 - fa.exp, 0))       # the scaled radicand's bits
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
    """The larger (smaller) value, exact at ``max(ea, eb)``, then stored in
    ``out`` (floored when the 64-bit cap lowered its exponent)."""
    c = compare(a, fa, b, fb)
    e = max(fa.exp, fb.exp)
    x = align(a, fa, e)
    y = align(b, fb, e)
    if x.dtype == object or y.dtype == object:
        x, y = x.astype(object), y.astype(object)
    pick = (c > 0) if take_max else (c < 0)
    lo = min(fa.min_raw << (e - fa.exp), fb.min_raw << (e - fb.exp))
    hi = max(fa.max_raw << (e - fa.exp), fb.max_raw << (e - fb.exp))
    return finish(np.where(pick, x, y), lo, hi, e, out)


def shift(a, fa, k, left):
    """Raw shift within the format: ``a << k`` wraps, ``a >> k`` floors."""
    if a.dtype != object:                        # int64 / uint64: shifts are exact mod 2^64
        x = a if a.dtype == np.uint64 else a.astype(np.int64, copy=False)
        if left:
            v = x << x.dtype.type(k) if k < 64 else np.zeros_like(x)
            return fixed_wide.wrap_low(v.view(np.uint64), fa)
        if k >= 64:
            return (x >> x.dtype.type(63)) >> x.dtype.type(1) if x.dtype == np.int64 else np.zeros_like(x)
        return x >> x.dtype.type(k)
    x = wide(a, fa.size + 1 + (k if left else 0))
    if left:
        return to_raw(wrap(x * (1 << k), fa), fa)
    return to_raw(x >> k if x.dtype != object else np.array([int(v) >> k for v in x.reshape(-1)],
                                                           dtype=object).reshape(x.shape), fa)

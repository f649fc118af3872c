"""128-bit two's-complement integers as two numpy uint64 limbs (the fast fixed-point engine's
wide intermediates: sums of aligned 64-bit values, 64 x 64-bit products, 128 / 64-bit
quotients), so that no operation on formats of at most 64 bits needs Python-int object
arrays.

A value is ``W(hi, lo)``: ``hi`` the high limb and ``lo`` the low limb, both uint64 arrays;
the value is ``hi * 2**64 + lo`` read as a 128-bit two's-complement integer (``hi``'s top
bit is the sign), or, where a caller says so (``shr``, ``greater_const(unsigned=True)``),
as an unsigned one (the product of two unsigned 64-bit values needs all 128 bits).  Every function is exact modulo 2**128; callers keep their values inside
[-2**127, 2**127) (the fixed-point engine knows each intermediate's range from the
formats).  Shift amounts are Python ints (constants of an operation's formats).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

U64 = np.uint64
I64 = np.int64
_M32 = U64(0xFFFFFFFF)
_S32 = U64(32)
_S63 = U64(63)


class W(NamedTuple):
    """A 128-bit two's-complement integer per lane: ``hi * 2**64 + lo``."""

    hi: np.ndarray
    lo: np.ndarray


def from_int64(x: np.ndarray) -> W:
    x = np.asarray(x, I64)
    return W((x >> I64(63)).view(U64), x.view(U64).copy())


def from_uint64(x: np.ndarray) -> W:
    x = np.asarray(x, U64)
    return W(np.zeros(x.shape, U64), x.copy())


def from_raw(x: np.ndarray) -> W:
    """A fixed-point raw array (int64, or uint64 for unsigned 64-bit formats)."""
    return from_uint64(x) if x.dtype == U64 else from_int64(x)


def to_object(v: W) -> np.ndarray:
    """Python ints (object array)."""
    hi = v.hi.view(I64).astype(object)
    return hi * (1 << 64) + v.lo.astype(object)


def to_int64(v: W) -> np.ndarray:
    """The low limb as int64 (exact when the value fits int64)."""
    return v.lo.view(I64)


def constant(c: int, shape) -> W:
    c &= (1 << 128) - 1
    return W(np.full(shape, c >> 64, U64), np.full(shape, c & ((1 << 64) - 1), U64))


def add(a: W, b: W) -> W:
    lo = a.lo + b.lo
    hi = a.hi + b.hi
    hi += lo < a.lo                     # the carry
    return W(hi, lo)


def sub(a: W, b: W) -> W:
    hi = a.hi - b.hi
    hi -= a.lo < b.lo                   # the borrow
    return W(hi, a.lo - b.lo)


def neg(a: W) -> W:
    return sub(W(np.zeros_like(a.hi), np.zeros_like(a.lo)), a)


def negative(a: W) -> np.ndarray:
    return (a.hi >> _S63).astype(bool)


def shl(a: W, s: int) -> W:
    """a * 2**s (modulo 2**128), 0 <= s < 128."""
    if s == 0:
        return a
    if s >= 64:
        return W(a.lo << U64(s - 64), np.zeros_like(a.lo))
    return W((a.hi << U64(s)) | (a.lo >> U64(64 - s)), a.lo << U64(s))


def sar(a: W, s: int) -> W:
    """floor(a / 2**s), 0 <= s < 128 (arithmetic shift)."""
    if s == 0:
        return a
    hs = a.hi.view(I64)
    if s >= 64:
        return W((hs >> I64(63)).view(U64), (hs >> I64(s - 64)).view(U64))
    return W((hs >> I64(s)).view(U64), (a.lo >> U64(s)) | (a.hi << U64(64 - s)))


def shr(a: W, s: int) -> W:
    """floor(a / 2**s) of an unsigned reading, 0 <= s < 128 (logical shift)."""
    if s == 0:
        return a
    if s >= 64:
        return W(np.zeros_like(a.hi), a.hi >> U64(s - 64))
    return W(a.hi >> U64(s), (a.lo >> U64(s)) | (a.hi << U64(64 - s)))


def low_bits(a: W, s: int) -> W:
    """a mod 2**s (the bits a shift right by s drops), 0 < s < 128."""
    if s >= 64:
        return W(a.hi & U64((1 << (s - 64)) - 1), a.lo.copy())
    return W(np.zeros_like(a.hi), a.lo & U64((1 << s) - 1))


def less(a: W, b: W) -> np.ndarray:
    """Signed a < b."""
    ah, bh = a.hi.view(I64), b.hi.view(I64)
    return (ah < bh) | ((ah == bh) & (a.lo < b.lo))


def less_const(a: W, c: int) -> np.ndarray:
    ch, cl = c >> 64, c & ((1 << 64) - 1)
    ah = a.hi.view(I64)
    return (ah < I64(ch)) | ((ah == I64(ch)) & (a.lo < U64(cl)))


def greater_const(a: W, c: int, unsigned: bool = False) -> np.ndarray:
    ch, cl = c >> 64, c & ((1 << 64) - 1)
    ah, k = (a.hi, U64(ch)) if unsigned else (a.hi.view(I64), I64(ch))
    return (ah > k) | ((ah == k) & (a.lo > U64(cl)))


def compare(a: W, b: W) -> np.ndarray:
    """Sign of a - b as int8 (-1, 0, 1)."""
    return greater(a, b).view(np.int8) - less(a, b).view(np.int8)


def greater(a: W, b: W) -> np.ndarray:
    return less(b, a)


def where(cond: np.ndarray, a: W, b: W) -> W:
    return W(np.where(cond, a.hi, b.hi), np.where(cond, a.lo, b.lo))


def mul_u64(x: np.ndarray, y: np.ndarray) -> W:
    """The exact product of two uint64 arrays (schoolbook on 32-bit halves)."""
    x, y = np.asarray(x, U64), np.asarray(y, U64)
    x0, x1 = x & _M32, x >> _S32
    y0, y1 = y & _M32, y >> _S32
    p00, p01, p10 = x0 * y0, x0 * y1, x1 * y0
    hi = x1 * y1
    mid = p00 >> _S32
    mid += p01 & _M32
    mid += p10 & _M32
    lo = p00 & _M32
    lo |= mid << _S32
    hi += p01 >> _S32
    hi += p10 >> _S32
    hi += mid >> _S32
    return W(hi, lo)


def mul(x: np.ndarray, y: np.ndarray) -> W:
    """The exact 128-bit product of two fixed-point raw arrays (int64 signed, or uint64)."""
    xu, yu = x.view(U64) if x.dtype == I64 else x, y.view(U64) if y.dtype == I64 else y
    p = mul_u64(xu, yu)
    hi = p.hi
    if x.dtype == I64:                  # x = xu - 2**64 where negative: minus y * 2**64
        hi -= (x >> I64(63)).view(U64) & yu
    if y.dtype == I64:
        hi -= (y >> I64(63)).view(U64) & xu
    return W(hi, p.lo)


def mul_signed(q: np.ndarray, d: np.ndarray) -> W:
    """int64 ``q`` times uint64 ``d``, exactly."""
    p = mul_u64(q.view(U64), d)
    hi = p.hi
    hi -= (q >> I64(63)).view(U64) & d
    return p


def abs_(a: W) -> W:
    n = negative(a)
    if not n.any():
        return a
    b = neg(a)
    return where(n, b, a)


def to_float(a: W) -> np.ndarray:
    """An approximation (a few ulps) of non-negative values as float64."""
    return a.hi.astype(np.float64) * 2.0 ** 64 + a.lo.astype(np.float64)


def divmod_u(n: W, d: np.ndarray) -> tuple[np.ndarray, W]:
    """Quotient and remainder of non-negative ``n`` by uint64 ``d`` >= 1, for quotients
    below 2**64 (the caller ensures ``n < d * 2**64``): a float64 estimate of the quotient,
    the exact remainder it leaves, a second estimate from that, then corrections by one."""
    df = d.astype(np.float64)
    with np.errstate(all="ignore"):
        q = np.floor(to_float(n) / df)
    q = np.clip(q, 0.0, 2.0 ** 64 - 2048.0).astype(U64)
    r = sub(n, mul_u64(q, d))                       # |r| < 2**14 d: a small signed number
    # r as (hi + lo_top) * 2**64 + lo read signed: no cancellation for small negative r
    rf = (r.hi + (r.lo >> _S63)).view(I64).astype(np.float64)
    rf *= 2.0 ** 64
    rf += r.lo.view(I64).astype(np.float64)
    with np.errstate(all="ignore"):
        rf /= df
        q2 = np.floor(rf).astype(I64)               # |q2| < 2**15, within one of the truth
    r = sub(r, mul_signed(q2, d))
    q += q2.view(U64)                               # modulo 2**64 (q2 may be negative)
    zero = np.zeros_like(d)
    for _ in range(2):                              # r in [-d, 2d): one step each way
        low = (r.hi >> _S63).astype(bool)
        if low.any():
            r = add(r, W(zero, d & -low.astype(U64)))
            q -= low
        high = ~less(r, W(zero, d))
        if high.any():
            r = sub(r, W(zero, d & -high.astype(U64)))
            q += high
    return q, r

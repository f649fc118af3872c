"""Independent reference model of fixed<size,exp> arithmetic.

Shares no code with ``fixedfloat``: only Python ints and ``fractions.Fraction``.
A format is a tuple ``(size, exp, signed)``; the value of raw ``r`` is
``r * 2**-exp``.  Result formats follow our own reading of the rules in the
``fixedfloat.fixed_format`` module docstring.
"""

from __future__ import annotations

from fractions import Fraction
from functools import lru_cache
from math import isqrt

CAP = 64
MODES = ("down", "up", "zero", "half_up", "half_even", "half_away")
#: the modes that need no random numbers (the above) and the two that came later
NEW_MODES = ("odd", "stochastic")
OVERFLOWS = ("wrap", "saturate")


# ----------------------------------------------------------------- formats

def lo_of(f):
    size, _, signed = f
    return -(2 ** (size - 1)) if signed else 0


def hi_of(f):
    size, _, signed = f
    return 2 ** (size - 1) - 1 if signed else 2 ** size - 1


def value(r, f):
    """Exact value of raw ``r`` in format ``f``."""
    e = f[1]
    return Fraction(r, 2 ** e) if e >= 0 else Fraction(r * 2 ** (-e))


def scaled(v, e):
    """``v * 2**e`` exactly (a Fraction)."""
    return v * 2 ** e if e >= 0 else v / 2 ** (-e)


def size_for(lo, hi):
    """(size, signed) of the smallest format holding integers lo..hi."""
    if lo < 0:
        # signed n bits hold -2**(n-1) .. 2**(n-1)-1
        need_lo = (-lo - 1).bit_length() + 1
        need_hi = hi.bit_length() + 1 if hi >= 0 else 1
        return max(need_lo, need_hi, 1), True
    return max(hi.bit_length(), 1), False


def capped(size, exp, signed):
    """Apply the 64-bit cap: keep the top 64 bits, lowering the exponent."""
    if size > CAP:
        return (CAP, exp - (size - CAP), signed)
    return (size, exp, signed)


def range_fmt(lo_val, hi_val, exp):
    """Format at exponent ``exp`` (before cap) holding exact values lo..hi
    (Fractions whose scaled values are integers)."""
    lo = scaled(lo_val, exp)
    hi = scaled(hi_val, exp)
    assert lo.denominator == 1 and hi.denominator == 1
    size, signed = size_for(int(lo), int(hi))
    return capped(size, exp, signed)


def vrange(f):
    return value(lo_of(f), f), value(hi_of(f), f)


@lru_cache(maxsize=None)
def add_fmt(a, b):
    e = max(a[1], b[1])
    (al, ah), (bl, bh) = vrange(a), vrange(b)
    return range_fmt(al + bl, ah + bh, e)


@lru_cache(maxsize=None)
def sub_fmt(a, b):
    e = max(a[1], b[1])
    (al, ah), (bl, bh) = vrange(a), vrange(b)
    return range_fmt(al - bh, ah - bl, e)


@lru_cache(maxsize=None)
def minmax_fmt(a, b):
    e = max(a[1], b[1])
    (al, ah), (bl, bh) = vrange(a), vrange(b)
    return range_fmt(min(al, bl), max(ah, bh), e)


@lru_cache(maxsize=None)
def neg_fmt(a):
    al, ah = vrange(a)
    return range_fmt(-ah, -al, a[1])


@lru_cache(maxsize=None)
def abs_fmt(a):
    al, ah = vrange(a)
    return range_fmt(Fraction(0), max(ah, -al), a[1])


@lru_cache(maxsize=None)
def mul_fmt(a, b):
    return capped(a[0] + b[0], a[1] + b[1], a[2] or b[2])


@lru_cache(maxsize=None)
def div_fmt(a, b):
    signed = a[2] or b[2]
    size = a[0] + (1 if (b[2] and not a[2]) else 0)
    return capped(size, a[1], signed)


@lru_cache(maxsize=None)
def mod_fmt(a, b):
    e = max(a[1], b[1])
    int_bits = b[0] - b[1]          # b's integer bits (incl. sign)
    return capped(int_bits + e, e, b[2])


@lru_cache(maxsize=None)
def sqrt_fmt(a):
    e = a[1] if a[1] % 2 == 0 else a[1] + 1
    m = a[0] - (1 if a[2] else 0) + (e - a[1])
    return (max(1, -(-m // 2)), e // 2, False)


# ---------------------------------------------------------------- rounding

def floor_(q):
    return q.numerator // q.denominator


def ceil_(q):
    return -((-q.numerator) // q.denominator)


def ro7(d):
    """The fraction ``0 <= d < 1`` rounded to odd at 7 bits: its top six bits and a
    seventh set iff anything below them is, as an integer 0..127 (the residual the
    stochastic rule compares the random number with; fixedfloat/rounding.py)."""
    d = Fraction(d)
    top = floor_(d * 64)
    return 2 * top + (d * 64 != top)


def round_frac(q, mode, random=None):
    """Integer nearest ``q`` (a Fraction) by ``mode``.  "odd": the odd neighbour of
    an inexact ``q``; "stochastic": ``floor(q) + 1`` iff the lane's random number
    ``random`` (0..127) is below ``ro7(q - floor(q))``."""
    q = Fraction(q)
    f = floor_(q)
    if q == f:
        return f
    if mode == "odd":
        return f if f % 2 else f + 1
    if mode == "stochastic":
        if random is None:
            raise ValueError("stochastic rounding needs the lane's random number")
        return f + (random < ro7(q - f))
    if mode == "down":
        return f
    if mode == "up":
        return f + 1
    if mode == "zero":
        return f if q > 0 else f + 1
    d = q - f
    half = Fraction(1, 2)
    if d > half:
        return f + 1
    if d < half:
        return f
    # exact tie
    if mode == "half_up":
        return f + 1
    if mode == "half_even":
        return f if f % 2 == 0 else f + 1
    if mode == "half_away":
        return f + 1 if q > 0 else f
    raise ValueError(mode)


def wrap(n, f):
    m = 2 ** f[0]
    r = n % m
    if f[2] and r > hi_of(f):
        r -= m
    return r


def saturate(n, f):
    return min(max(n, lo_of(f)), hi_of(f))


def fit(n, f, overflow):
    return wrap(n, f) if overflow == "wrap" else saturate(n, f)


def to_fmt(v, f, mode="down", overflow="wrap", random=None):
    """Raw of exact value ``v`` in ``f`` rounded by ``mode``, wrapped/saturated
    (``random``: the lane's random number, for "stochastic")."""
    return fit(round_frac(scaled(v, f[1]), mode, random), f, overflow)


def exact_in(v, f):
    """Raw of ``v`` in ``f`` rounded down; asserts it fits (no overflow)."""
    n = round_frac(scaled(v, f[1]), "down")
    assert lo_of(f) <= n <= hi_of(f), (v, f, n)
    return n


# -------------------------------------------------------------- operations
# Each takes raw ints and formats and returns (result_format, raw result).

def op_add(x, fa, y, fb, out=None):
    v = value(x, fa) + value(y, fb)
    if out is None:
        o = add_fmt(fa, fb)
        return o, exact_in(v, o)
    return out, to_fmt(v, out)


def op_sub(x, fa, y, fb, out=None):
    v = value(x, fa) - value(y, fb)
    if out is None:
        o = sub_fmt(fa, fb)
        return o, exact_in(v, o)
    return out, to_fmt(v, out)


def op_mul(x, fa, y, fb, out=None):
    v = value(x, fa) * value(y, fb)
    if out is None:
        o = mul_fmt(fa, fb)
        return o, exact_in(v, o)
    return out, to_fmt(v, out)


def op_div(x, fa, y, fb, out=None):
    o = div_fmt(fa, fb) if out is None else out
    if y == 0:
        return o, (hi_of(o) if x >= 0 else lo_of(o))
    q = scaled(value(x, fa) / value(y, fb), o[1])
    return o, wrap(round_frac(q, "zero"), o)


def op_mod(x, fa, y, fb, out=None):
    o = mod_fmt(fa, fb) if out is None else out
    if y == 0:
        return o, 0
    a, b = value(x, fa), value(y, fb)
    r = a - b * floor_(a / b)
    if out is None:
        return o, exact_in(r, o)
    return o, to_fmt(r, o)


def op_min(x, fa, y, fb):
    o = minmax_fmt(fa, fb)
    return o, exact_in(min(value(x, fa), value(y, fb)), o)


def op_max(x, fa, y, fb):
    o = minmax_fmt(fa, fb)
    return o, exact_in(max(value(x, fa), value(y, fb)), o)


def op_neg(x, fa, out=None):
    v = -value(x, fa)
    if out is None:
        o = neg_fmt(fa)
        return o, exact_in(v, o)
    return out, to_fmt(v, out)


def op_abs(x, fa, out=None):
    v = abs(value(x, fa))
    if out is None:
        o = abs_fmt(fa)
        return o, exact_in(v, o)
    return out, to_fmt(v, out)


def op_sqrt(x, fa):
    o = sqrt_fmt(fa)
    v = value(x, fa)
    if v <= 0:
        return o, 0
    s = scaled(v, 2 * o[1])          # value * 2**(2E): an integer here
    assert s.denominator == 1
    r = isqrt(int(s))
    assert r <= hi_of(o)
    return o, r


def op_shl(x, fa, n):
    return fa, wrap(x * 2 ** n, fa)


def op_shr(x, fa, n):
    return fa, x // 2 ** n


def op_cast(x, fa, out, mode, overflow):
    return out, to_fmt(value(x, fa), out, mode, overflow)


def op_cmp(x, fa, y, fb):
    """-1, 0 or 1: the sign of value(x) - value(y)."""
    a, b = value(x, fa), value(y, fb)
    return (a > b) - (a < b)


def from_float(x, f, mode, overflow):
    return to_fmt(Fraction(x), f, mode, overflow)


# ------------------------------------------------------------ batch helpers

def unary(fn, xs, fa, *args):
    o = None
    out = []
    for x in xs:
        o, r = fn(int(x), fa, *args)
        out.append(r)
    return o, out


def binary(fn, xs, fa, ys, fb, *args):
    o = None
    out = []
    for x, y in zip(xs, ys):
        o, r = fn(int(x), fa, int(y), fb, *args)
        out.append(r)
    return o, out

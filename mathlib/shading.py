"""RenderMan shading helpers on binary32 ``Float`` (and on ``Fixed`` where natural).

floor, ceil, mod, step, smoothstep, mix, clamp, min, max, abs, sign -- the RenderMan
Shading Language built-ins of those names (RenderMan Interface Specification 3.1, ch. 15:
``step(min, value)``, ``smoothstep(min, max, value)``, ``mix(x, y, alpha)``,
``clamp(a, min, max)``, ``mod(a, b) = a - b*floor(a/b)``).

Contract for ``Float`` operands (binary32; numbers are converted to the other operand's
format): every helper is a fixed sequence of ``fixedfloat`` ops, each rounded in the current
rounding mode (round-to-nearest-even by default), so the bits equal numpy float32 doing the
same ops in the order written in each docstring, and the cycles come from the cost table.
Conditions are computed on every lane and selected (``fixedfloat.where``): cycles do not depend on
the data.  floor, ceil, min, max, abs, clamp, step and sign are exact.

``Fixed`` operands: floor, ceil, mod, min, max, abs, clamp, step and sign work on Fixed (exact;
result formats as noted).  smoothstep and mix are float-only here (their fixed versions need
a width decision that belongs to the compiler's width inference).
"""
from __future__ import annotations

import builtins

import numpy as np

import fixedfloat as ff
from fixedfloat.where import where as _ff_where

from .polynomial import as_float32

__all__ = ["floor", "ceil", "mod", "step", "smoothstep", "mix", "clamp", "min", "max", "abs",
           "sign"]

# These helpers take several arguments and have no variants: they are not in the
# precision report's registry.
FUNCTIONS: dict = {}
DOMAINS: dict = {}


def _is_fixed(*xs) -> bool:
    return builtins.any(isinstance(x, ff.Fixed) for x in xs)


def _float(x) -> ff.Float:
    if isinstance(x, ff.Float):
        return as_float32(x)
    return as_float32(np.asarray(x, dtype=np.float32))


def _where(cond, a, b):
    """Lane select (both sides already computed)."""
    return _ff_where(cond, a, b)


# -- rounding ----------------------------------------------------------------------
def floor(x):
    """Largest integer <= x.  Float: exact, keeps the sign (floor(-0) = -0), NaN quieted.
    Fixed: exact, an integer format ``fixed<size - exp, 0>`` (at least 1 bit;
    ``fixedfloat.floor``)."""
    return ff.floor(x if _is_fixed(x) else _float(x))


def ceil(x):
    """Smallest integer >= x.  Float: exact (ceil(-0.5) = -0).  Fixed: exact, one more
    integer bit than floor's format (ceil of the largest value may carry; ``fixedfloat.ceil``)."""
    return ff.ceil(x if _is_fixed(x) else _float(x))


def mod(a, b):
    """RenderMan ``mod(a, b) = a - b*floor(a/b)``.  Float: the three ops ``q = a/b``,
    ``f = floor(q)``, ``a - (b*f)``, each rounded (not the exact remainder; ``mod(a, 0)``
    is NaN).  Fixed: exact, the sign of ``b`` (``fixedfloat.mod``; ``mod(a, 0) = 0``)."""
    return ff.mod(*_operands(a, b))


# -- selection ----------------------------------------------------------------------
def _operands(a, b):
    """Fixed operands as they are; otherwise both as binary32 (numbers converted)."""
    return (a, b) if _is_fixed(a, b) else _pair(a, b)


def _pair(a, b):
    if isinstance(a, ff.Float):
        a = as_float32(a)
    if isinstance(b, ff.Float):
        b = as_float32(b)
    if not isinstance(a, ff.Float) and not isinstance(b, ff.Float):
        a = _float(a)
    return a, b


def min(a, b):
    """Smaller of a and b.  Float: IEEE minNum (numpy.fmin: a NaN loses to a number;
    -0 < +0).  Fixed: exact (``fixedfloat.minimum``)."""
    return ff.minimum(*_operands(a, b))


def max(a, b):
    """Larger of a and b.  Float: IEEE maxNum (numpy.fmax).  Fixed: exact."""
    return ff.maximum(*_operands(a, b))


def clamp(x, lo, hi):
    """``min(max(x, lo), hi)`` (RenderMan ``clamp(a, min, max)``); a NaN ``x`` gives ``lo``
    clamped (maxNum ignores the NaN).  Exact for Float and Fixed."""
    return min(max(x, lo), hi)


def abs(x):
    """|x|.  Float: clears the sign bit (NaNs keep their payload).  Fixed: exact, an
    unsigned format for a signed operand (``fixedfloat.absolute``)."""
    return ff.absolute(x if _is_fixed(x) else _float(x))


def step(edge, x):
    """RenderMan ``step(min, value)``: 0 where ``x < edge``, else 1 (so NaN gives 1).
    Float: a compare and a select.  Fixed: 0 or 1 in ``fixed<1,0>`` unsigned."""
    if _is_fixed(edge, x):
        one_bit = ff.FixedFormat(1, 0, False)
        return _where(x < edge, ff.Fixed.from_raw(np.array(0), one_bit),
                      ff.Fixed.from_raw(np.array(1), one_bit))
    e, v = _pair(edge, x)
    if not isinstance(v, ff.Float):
        v = _float(v)
    zero, one = _float(0.0), _float(1.0)
    return _where(v < e, zero, one)


def sign(x):
    """-1, 0 or 1 by the sign of x.  Float: ``sign(+-0) = +-0`` and NaN stays NaN (the
    third choice is ``x * 0``).  Fixed: -1, 0, 1 in signed ``fixed<2,0>``."""
    if _is_fixed(x):
        f2 = ff.FixedFormat(2, 0, True)
        pos = _where(x > 0, ff.Fixed.from_raw(np.array(1), f2), ff.Fixed.from_raw(np.array(0), f2))
        return _where(x < 0, ff.Fixed.from_raw(np.array(-1), f2), pos)
    x = _float(x)
    zero = x * _float(0.0)
    return _where(x > 0, _float(1.0), _where(x < 0, _float(-1.0), zero))


# -- interpolation ------------------------------------------------------------------
def mix(a, b, t):
    """RenderMan ``mix(x, y, alpha) = x*(1-alpha) + y*alpha``, Float only, op order
    ``w = 1 - t``, ``p = a*w``, ``q = b*t``, ``p + q`` (mix(a, b, 0) = a and mix(a, b, 1)
    = b exactly for finite a, b)."""
    if _is_fixed(a, b, t):
        raise TypeError("mix works on Float operands; convert Fixed with Float.from_fixed")
    a, b, t = _float(a), _float(b), _float(t)
    w = _float(1.0) - t
    return a * w + b * t


def smoothstep(e0, e1, x):
    """RenderMan ``smoothstep(min, max, value)``: 0 for x < e0, 1 for x >= e1, else the
    cubic ``s*s*(3 - 2*s)`` with ``s = (x - e0)/(e1 - e0)``.  Float only; op order:
    ``d = x - e0``, ``w = e1 - e0``, ``s = d / w``, ``s = min(max(s, 0), 1)`` (so lanes with
    x < e0 or x >= e1 come out exactly 0 or 1), ``g = 3 - (2*s)``, ``(s*s)*g``; then the
    lanes with ``x < e0`` / ``x >= e1`` are selected to exactly 0 / 1 (this also covers
    e0 == e1, where s is NaN or inf)."""
    if _is_fixed(e0, e1, x):
        raise TypeError("smoothstep works on Float operands; convert Fixed with Float.from_fixed")
    e0, e1, x = _float(e0), _float(e1), _float(x)
    zero, one = _float(0.0), _float(1.0)
    s = (x - e0) / (e1 - e0)
    s = ff.minimum(ff.maximum(s, zero), one)
    g = _float(3.0) - _float(2.0) * s
    y = (s * s) * g
    y = _where(x < e0, zero, y)
    return _where(x >= e1, one, y)

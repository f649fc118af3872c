"""``where``: the per-lane select of a SIMD array (the PE's enable-masked move).

API
---
``where(cond, a, b) -> Float | Fixed``

* ``cond``: anything numpy turns into a bool array (what ``Float`` and
  ``Fixed`` comparisons return); broadcast against ``a`` and ``b``.
* ``a``, ``b``: both ``Float`` of one ``FloatFormat`` or both ``Fixed`` of one
  ``FixedFormat``.  A Python/numpy number (or array) on one side is
  converted to the other operand's format: for ``Float`` rounded in the
  current rounding mode (``Float.from_float``); for ``Fixed`` rounded to
  nearest-even and saturated (``Fixed.from_float``, exact whenever the number
  is representable).  Different formats raise TypeError (convert first).
* Result: ``a`` where ``cond`` is true, else ``b``, in the operands' format,
  broadcast shape.  Bits are copied unchanged (NaN payloads included).

Cost: one ``alu.flag`` (load the enable flag from the stored condition) plus
one ``alu.select`` per byte of the format, from the cost table via
``engine.dispatch``; both engines give the same bits and cycles.
"""

from __future__ import annotations

import numpy as np

from . import alu
from .byteplanes import from_planes, to_planes
from .engine import dispatch
from .fixed import Fixed
from .floating import Float

__all__ = ["where"]


def _microcode(nbytes, signed):
    """The program: load the enable flag, one enable-masked move per byte."""
    def run(c, x, y):
        c, x, y = (v.reshape(-1) for v in np.broadcast_arrays(c, x, y))
        f = alu.flag_from(c.astype(np.uint8))
        out = [alu.select(f, p, q) for p, q in zip(to_planes(x, nbytes), to_planes(y, nbytes))]
        return from_planes(out, signed)
    return run


def _fast(c, x, y):
    """np.where(c, x, y); on integer words narrower than 8 bytes as y + c (x - y) modulo the
    word (the same bits): branch-free with one temporary, where np.where's loop is 2-4x
    slower on a mixed condition (binary32 encodings); on 8-byte words np.where measured as
    fast or faster (one pass against three)."""
    if x.dtype != y.dtype or x.dtype.kind not in "iu" or c.dtype != bool or x.dtype.itemsize == 8:
        return np.where(c, x, y)
    if x.size == 1 and y.size == 1:                # constants: their difference on the host
        mod = 1 << (8 * x.dtype.itemsize)
        d = (int(x.reshape(-1)[0]) - int(y.reshape(-1)[0])) % mod
        if x.dtype.kind == "i" and d >= mod >> 1:
            d -= mod
        d = np.full(np.broadcast_shapes(x.shape, y.shape), d, x.dtype)
    else:
        d = np.subtract(x, y)
    if d.shape == np.broadcast_shapes(d.shape, c.shape):
        np.multiply(d, c, out=d)
    else:
        d = np.multiply(d, c, dtype=x.dtype)
    d += y
    return d


def _fixed_like(x, fmt):
    return Fixed.from_float(x, fmt, rounding="half_even", overflow="saturate")


def _coerce(a, b):
    kinds = {type(a), type(b)}
    if Float in kinds and Fixed in kinds:
        raise TypeError("where(cond, Float, Fixed): convert one operand first "
                        "(Float.from_fixed(...) or Float.to_fixed(...))")
    for cls, conv, hint in ((Float, Float.from_float, ".to_format(...)"),
                            (Fixed, _fixed_like, ".cast(...)")):
        if cls not in kinds:
            continue
        if not isinstance(a, cls):
            return conv(a, b.fmt), b
        if not isinstance(b, cls):
            return a, conv(b, a.fmt)
        if a.fmt != b.fmt:
            raise TypeError(f"where: formats differ ({a.fmt} vs {b.fmt}); convert one with {hint}")
        return a, b
    raise TypeError(f"where needs Float or Fixed operands, got {type(a).__name__} and "
                    f"{type(b).__name__}")


def where(cond, a, b):
    """``a`` where ``cond`` else ``b``, per lane (see the module docstring)."""
    a, b = _coerce(a, b)
    c = np.asarray(cond)
    if c.dtype != bool:
        if c.dtype.kind not in "biu":
            raise TypeError(f"where: cond must be a bool array, got dtype {c.dtype}")
        c = c != 0
    if isinstance(a, Float):
        va, vb = a.bits, b.bits
    else:
        va, vb = a.raw, b.raw
    shape = np.broadcast_shapes(c.shape, va.shape, vb.shape)
    fmt = a.fmt
    label = "float.where" if isinstance(a, Float) else "fixed.where"
    dummies = lambda: (np.zeros(1, bool), np.zeros(1, va.dtype), np.zeros(1, va.dtype))
    out = dispatch(label, (fmt,), _microcode(fmt.nbytes, isinstance(a, Fixed) and fmt.signed),
                   _fast, (c, va, vb), dummies)
    out = np.asarray(out).astype(va.dtype, copy=False).reshape(shape)
    return Float(out, fmt) if isinstance(a, Float) else Fixed(out, fmt, _trusted=True)

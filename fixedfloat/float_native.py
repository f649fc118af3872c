"""binary32 and binary64 on the CPU's own arithmetic beyond plain nearest-even: with
flush-to-zero, and in the directed modes "zero", "down" and "up" (the FPU rounding in that
direction, ``fpu_rounding``) with or without it -- the fast engine's shortcut for ``Float``
+ - * / sqrt and comparisons (``floating`` calls it; ``handles`` says when).

IEEE 754 fixes the result of + - * / sqrt in every one of these directions, so without
flush-to-zero the FPU's result is the answer.  Flush-to-zero means what ``float_fast``'s
integer path does (``round_pack`` with ``ftz=True``, the statement tests/float/test_native.py
checks these against bit for bit): subnormal operands read as zeros of their sign, and a
result whose rounding with an unbounded exponent lies below 2**emin is a zero of its sign.
Why the FPU's result is that, per op:

* ``+ -``: with the operands flushed, a sum below 2**emin in magnitude is exact (both
  operands are multiples of the smallest subnormal), so the FPU's subnormal result is the
  exact value, and it is flushed.  Elsewhere the FPU rounds as with an unbounded exponent.
* ``* /``: where the FPU's result is above 2**emin in magnitude the exact value is too
  (rounding is monotone), so both roundings agree.  A zero result means the exact value
  rounds to zero on the subnormal grid, so it is below 2**emin: flushed either way, with the
  same sign.  The lanes in (0, 2**emin] (subnormal, or 2**emin itself, which the exact value
  may have reached from just below) are recomputed by the integer path.
* ``sqrt``: the operand flushed; the root of a normal number is normal.
* binary64 -> binary32 (``narrow``): IEEE 754 fixes the conversion in every direction (the
  cast is among ``fpu_rounding``'s self-checked operations).  With flush-to-zero the lanes
  whose operand lies below 2**-126 in magnitude (subnormal binary64 operands among them) are
  recomputed by the integer path: above it the result is normal (rounding is monotone and
  2**-126 is a binary32), so nothing flushes there.
* comparisons: nothing lies between a subnormal and a normal number but the zero, so a
  subnormal operand compares with a normal one (or an infinity or NaN) as its zero does; only
  where both are subnormal or zero does the flush change the answer: then they are equal.

NaNs follow the CPU's rule (the first NaN operand, quieted; the default NaN when invalid), as
on the native nearest-even paths.  Operands are the stored encodings (uint32 or uint64, numpy
broadcasting); results keep that dtype.
"""
from __future__ import annotations

import numpy as np

from . import float_fast, fpu_rounding
from .float_carrier import any_magnitude_in, flushed_compare_fix, magnitude_in
from .float_format import FLOAT32, FLOAT64, FloatFormat

__all__ = ["FORMATS", "handles", "binary", "sqrt", "compare", "narrow"]

#: the formats this module computes, and their numpy float types
FORMATS = {FLOAT32: np.float32, FLOAT64: np.float64}
_UFUNC = {"add": np.add, "sub": np.subtract, "mul": np.multiply, "div": np.divide}
_CMP = {"lt": np.less, "le": np.less_equal, "gt": np.greater, "ge": np.greater_equal,
        "eq": np.equal, "ne": np.not_equal}


def handles(fmt: FloatFormat, mode: str, ftz: bool) -> bool:
    """Whether this module computes ``fmt`` in ``mode`` (with ``ftz``): binary32 / binary64,
    nearest-even with flush-to-zero, or a direction the FPU rounds in here."""
    if fmt not in FORMATS:
        return False
    return (mode == "half_even" and ftz) or (mode in fpu_rounding.MODES and
                                             fpu_rounding.available())


def _op(mode: str, fn, *args):
    """``fn(*args)`` rounded in ``mode`` ("half_even" or an FPU direction)."""
    with np.errstate(all="ignore"):
        if mode == "half_even":
            return fn(*args)
        return fpu_rounding.rounded(mode, fn, *args)


def _flush(bits: np.ndarray, fmt: FloatFormat, scratch=None) -> np.ndarray:
    """Subnormal encodings replaced by zeros of their sign (``bits`` itself if there are none)."""
    top = (1 << fmt.man_bits) - 1
    if scratch is None or scratch.shape != bits.shape:
        scratch = np.empty(bits.shape, bits.dtype)
    if not any_magnitude_in(bits, fmt, top, scratch):
        return bits
    return np.where(magnitude_in(bits, fmt, top, scratch), bits & bits.dtype.type(fmt.sign_bit),
                    bits)


def binary(op: str, p: np.ndarray, q: np.ndarray, fmt: FloatFormat, mode: str = "half_even",
           ftz: bool = True) -> np.ndarray:
    """``op`` ("add", "sub", "mul", "div") of encodings ``p``, ``q`` (module docstring)."""
    ft, dt = FORMATS[fmt], p.dtype.type
    if not ftz:
        return _op(mode, _UFUNC[op], p.view(ft), q.view(ft)).view(p.dtype)
    scratch = np.empty(np.broadcast_shapes(p.shape, q.shape), p.dtype)
    r = _op(mode, _UFUNC[op], _flush(p, fmt, scratch).view(ft), _flush(q, fmt, scratch).view(ft))
    r = r.view(p.dtype)
    if op in ("add", "sub"):
        return _flush(r, fmt, scratch)
    top = 1 << fmt.man_bits                                   # (0, 2**emin]
    if any_magnitude_in(r, fmt, top, scratch):
        idx = np.flatnonzero(magnitude_in(r, fmt, top, scratch))
        a, b = (np.broadcast_to(x, r.shape).reshape(-1)[idx].astype(np.uint64) for x in (p, q))
        exact = float_fast.mul if op == "mul" else float_fast.div
        r.reshape(-1)[idx] = exact(a, b, fmt, mode, True, "int").astype(dt)
    return r


def sqrt(p: np.ndarray, fmt: FloatFormat, mode: str = "half_even", ftz: bool = True) -> np.ndarray:
    """Square root of encodings ``p`` (module docstring)."""
    x = _flush(p, fmt) if ftz else p
    return _op(mode, np.sqrt, x.view(FORMATS[fmt])).view(p.dtype)


def narrow(p: np.ndarray, mode: str = "half_even", ftz: bool = False) -> np.ndarray:
    """binary64 encodings ``p`` (uint64) converted to binary32 encodings (uint32) in ``mode``
    ("half_even" or a direction ``handles`` accepts), with or without flush-to-zero (module
    docstring); NaNs quieted with their top payload bits, as the CPU's cast does."""
    x = p.view(np.float64)
    r = _op(mode, np.ndarray.astype, x, np.float32).view(np.uint32)
    if ftz:
        with np.errstate(invalid="ignore"):
            tiny = np.abs(x) < 2.0 ** FLOAT32.emin
        if tiny.any():
            idx = np.flatnonzero(tiny.reshape(-1))
            r.reshape(-1)[idx] = float_fast.convert(p.reshape(-1)[idx].astype(np.uint64), FLOAT64,
                                                    FLOAT32, mode, True).astype(np.uint32)
    return r


def compare(p: np.ndarray, q: np.ndarray, fmt: FloatFormat, op: str) -> np.ndarray:
    """IEEE comparison ``op`` ("lt", "le", "gt", "ge", "eq", "ne") of encodings with their
    subnormals read as zeros (module docstring)."""
    ft = FORMATS[fmt]
    with np.errstate(all="ignore"):
        r = np.asarray(_CMP[op](p.view(ft), q.view(ft)))     # (0-d too: fixed in place)
    a, b = (np.broadcast_to(x, r.shape).reshape(-1) for x in (p, q))
    flushed_compare_fix(r.reshape(-1), a, b, fmt, op)
    return r

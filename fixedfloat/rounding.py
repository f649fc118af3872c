"""Rounding and overflow mode names, shared by fixed and floating point.

Rounding modes (how a value between two representable neighbours is
resolved; "ties" = exactly half-way):

=============  ===========================================================
``"down"``     toward -inf.  For fixed point this is two's-complement
               truncation (drop the low bits) and it is the fixed default.
``"up"``       toward +inf.
``"zero"``     toward zero (truncate the magnitude).
``"half_up"``  to nearest, ties toward +inf.
``"half_even"`` to nearest, ties to the even neighbour (IEEE default; the
               float default).
``"half_away"`` to nearest, ties away from zero.
=============  ===========================================================

Overflow modes (fixed point): ``"wrap"`` (two's-complement wrap-around,
the default; what a PE does when it keeps only the low bytes) and
``"saturate"`` (clamp to the format's min/max).

Floating-point operators use the *current* rounding mode, set with
``with fixedfloat.rounding("zero"): ...``; conversions take ``rounding=``.
"""

from __future__ import annotations

from contextlib import contextmanager

import numpy as np

ROUNDING_MODES = ("down", "up", "zero", "half_up", "half_even", "half_away")
OVERFLOW_MODES = ("wrap", "saturate")

#: The float default.  (Fixed-point casts default to "down".)
FLOAT_DEFAULT_ROUNDING = "half_even"
FIXED_DEFAULT_ROUNDING = "down"

_current = [FLOAT_DEFAULT_ROUNDING]


def check_rounding(mode: str) -> str:
    """Return ``mode`` if it names a rounding mode, else raise ValueError."""
    if mode not in ROUNDING_MODES:
        raise ValueError(f"unknown rounding mode {mode!r}; expected one of {ROUNDING_MODES}")
    return mode


def check_overflow(mode: str) -> str:
    """Return ``mode`` if it names an overflow mode, else raise ValueError."""
    if mode not in OVERFLOW_MODES:
        raise ValueError(f"unknown overflow mode {mode!r}; expected one of {OVERFLOW_MODES}")
    return mode


def current_rounding() -> str:
    """The rounding mode floating-point operators use now."""
    return _current[-1]


@contextmanager
def rounding(mode: str):
    """Floating-point operators in the ``with`` block round with ``mode``."""
    _current.append(check_rounding(mode))
    try:
        yield mode
    finally:
        _current.pop()


def round_shift_right(value, shift: int, mode: str):
    """``value / 2**shift`` rounded to an integer with ``mode``.

    ``value``: a Python int or a numpy integer / object array.  The one
    word-level statement of the rounding rules, used by the fast engines (the
    microcode implements the same rules on bytes; tests check both against
    ``fractions.Fraction`` references of their own)."""
    check_rounding(mode)
    if shift <= 0:
        return value * (1 << -shift)
    v = value
    if isinstance(v, np.ndarray) and v.dtype != object and shift > 60:
        v = v.astype(object)
    q = v >> shift                          # floor
    rem = v - q * (1 << shift)              # 0 <= rem < 2**shift
    if mode == "down":
        return q
    inexact = rem != 0
    if mode == "up":
        return q + inexact
    if mode == "zero":
        return q + (inexact & (v < 0))
    half = 1 << (shift - 1)
    above = rem > half
    tie = rem == half
    if mode == "half_up":
        inc = above | tie
    elif mode == "half_even":
        inc = above | (tie & ((q & 1) == 1))
    else:  # half_away
        inc = above | (tie & (v >= 0))
    return q + inc

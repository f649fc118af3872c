"""Error of binary32 results in ulps, against a float64 reference.

Contract: ``ulp32(f)`` is the binary32 ulp of the *binade of the exact value*:
for |f| in [2^e, 2^(e+1)) it is 2^(e-23); below the normal range (|f| < 2^-126,
including 0) it is the subnormal spacing 2^-149.  This differs from
``np.spacing(np.float32(f))`` only when f lies just below a power of two and rounds
up to it: np.spacing would then report the (twice as large) ulp of the next binade,
while ulp32 keeps the stricter ulp of the binade f really lies in.

``ulp_error(y, f) = |y - f| / ulp32(f)`` with y the binary32 result (any dtype that
converts exactly to float64) and f the float64 reference.  A correctly rounded
result has error <= 0.5; a faithfully rounded one < 1.

The binade is read off f, which is the exact value's binade except where the float64
reference itself rounded onto a power of two from below (2^u = 1 - 5e-17 is 1.0 in float64;
so is cos of a tiny u).  ``below`` (a boolean mask, optional) marks those lanes: their exact
value lies below |f| = 2^e, so their ulp is that of the binade under it.  Which lanes they
are is a fact about the function, stated per kernel (functions.Spec.below).

Both functions work on numpy arrays and are computed with exponent-bit arithmetic
(no log2, no division), so they can be applied to billions of points.
"""
import numpy as np

_EXP_MIN_FIELD = np.uint64(1023 - 126)   # float64 exponent field of 2^-126
_SHIFT = np.uint64(52)


def _binade_field(f):
    """float64 exponent field of |f|, clamped below at that of 2^-126."""
    f = np.asarray(f, dtype=np.float64)
    field = (np.abs(f).view(np.uint64) >> _SHIFT) & np.uint64(0x7FF)
    return np.maximum(field, _EXP_MIN_FIELD)


def _field(f, below):
    field = _binade_field(f)
    if below is not None:
        field = np.maximum(field - np.asarray(below, dtype=np.uint64), _EXP_MIN_FIELD)
    return field


def is_power_of_two(f):
    """|f| is 2^e for some e (float64 array; 0 excluded)."""
    bits = np.abs(np.asarray(f, dtype=np.float64)).view(np.uint64)
    return (bits & np.uint64((1 << 52) - 1) == 0) & (bits != 0)


def ulp32(f, below=None):
    """binary32 ulp of the binade of the exact value f (float64 array; ``below``: module doc)."""
    return ((_field(f, below) - np.uint64(23)) << _SHIFT).view(np.float64)


def inv_ulp32(f, below=None):
    """1 / ulp32(f, below), exactly (a power of two)."""
    # 2^-(e-23) has exponent field 1023 - (field - 1023 - 23) = 2069 - field.
    return ((np.uint64(2069) - _field(f, below)) << _SHIFT).view(np.float64)


def ulp_error(y, f, below=None):
    """|y - f| in ulps of binary32 at f (see module docstring)."""
    f = np.asarray(f, dtype=np.float64)
    y = np.asarray(y).astype(np.float64)
    return np.abs(y - f) * inv_ulp32(f, below)


def relative_error(y, f):
    """|y - f| / |f|, with 0 where both are 0 (inf where only f is 0)."""
    f = np.asarray(f, dtype=np.float64)
    y = np.asarray(y).astype(np.float64)
    d = np.abs(y - f)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = d / np.abs(f)
    return np.where(d == 0, 0.0, r)

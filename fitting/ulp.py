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


def ulp32(f):
    """binary32 ulp of the binade of the exact value f (float64 array)."""
    field = _binade_field(f)
    return ((field - np.uint64(23)) << _SHIFT).view(np.float64)


def inv_ulp32(f):
    """1 / ulp32(f), exactly (a power of two)."""
    field = _binade_field(f)
    # 2^-(e-23) has exponent field 1023 - (field - 1023 - 23) = 2069 - field.
    return ((np.uint64(2069) - field) << _SHIFT).view(np.float64)


def ulp_error(y, f):
    """|y - f| in ulps of binary32 at f (see module docstring)."""
    f = np.asarray(f, dtype=np.float64)
    y = np.asarray(y).astype(np.float64)
    return np.abs(y - f) * inv_ulp32(f)


def relative_error(y, f):
    """|y - f| / |f|, with 0 where both are 0 (inf where only f is 0)."""
    f = np.asarray(f, dtype=np.float64)
    y = np.asarray(y).astype(np.float64)
    d = np.abs(y - f)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = d / np.abs(f)
    return np.where(d == 0, 0.0, r)


def bits_from_relative(r):
    """Correct bits of a maximum relative error r: -log2(r) (inf for r == 0)."""
    return float("inf") if r == 0 else float(-np.log2(r))

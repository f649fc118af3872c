"""Host arithmetic of the API: matrices and the trigonometry of glRotatef,
gluPerspective and gluLookAt, identical on every CPU.

Contract
--------
* Matrices are tuples of 16 Python floats, row-major, acting on column
  vectors (``v' = M v``, OpenGL's convention; ``glMultMatrixf`` and
  ``glLoadMatrixf`` take OpenGL's column-major order and transpose).
* ``mat_mul(a, b)`` is ``a @ b`` as explicit IEEE binary64 products and sums,
  each element summed in the order k = 0, 1, 2, 3 (no BLAS, no fused
  multiply-add: CPython float arithmetic is one rounding per operation).
* ``transform_points(M, xyzw)`` applies ``M`` to an (n, 4) float64 array with
  elementwise numpy products and sums in the same order.
* ``inverse(M)`` and ``inverse3(M)`` are exact: computed with
  ``fractions.Fraction`` (Gauss-Jordan) and rounded once per element to the
  nearest binary64; ``None`` when singular.
* ``sin_cos_degrees(angle)`` returns ``(sin, cos)`` of an angle in degrees,
  each the binary64 nearest to a value within 2**-90 of the true one
  (an exact series in rationals); multiples of 90 degrees give exact 0 and
  +-1.  ``cot_degrees(angle)``: cos / sin, rounded once.  No libm call is
  involved (glibc picks FMA or non-FMA kernels by CPU), so the bits are the
  same everywhere.  These run on the host processor: no PE cycles.
"""
from __future__ import annotations

from fractions import Fraction
import math

import numpy as np

IDENTITY = (1.0, 0.0, 0.0, 0.0,
            0.0, 1.0, 0.0, 0.0,
            0.0, 0.0, 1.0, 0.0,
            0.0, 0.0, 0.0, 1.0)

# pi to 60 decimal digits (a fact: the digits of pi), as a rational.
_PI = Fraction(3141592653589793238462643383279502884197169399375105820974944, 10 ** 60)
_EPS = Fraction(1, 2 ** 100)


def mat_mul(a, b) -> tuple:
    """``a @ b`` (see module doc: fixed summation order, one rounding per op)."""
    out = []
    for i in range(4):
        for j in range(4):
            s = a[4 * i] * b[j]
            s = s + a[4 * i + 1] * b[4 + j]
            s = s + a[4 * i + 2] * b[8 + j]
            s = s + a[4 * i + 3] * b[12 + j]
            out.append(s)
    return tuple(out)


def from_column_major(m) -> tuple:
    """OpenGL's 16 column-major values as our row-major tuple."""
    v = [float(x) for x in m]
    if len(v) != 16:
        raise ValueError(f"a 4x4 matrix has 16 values, got {len(v)}")
    return tuple(v[4 * j + i] for i in range(4) for j in range(4))


def to_column_major(m) -> tuple:
    return tuple(m[4 * i + j] for j in range(4) for i in range(4))


def transform_points(m, xyzw: np.ndarray) -> np.ndarray:
    """``M v`` for every row ``v`` of an (n, 4) float64 array (elementwise)."""
    x, y, z, w = (xyzw[:, k] for k in range(4))
    rows = []
    for i in range(4):
        s = m[4 * i] * x
        s = s + m[4 * i + 1] * y
        s = s + m[4 * i + 2] * z
        s = s + m[4 * i + 3] * w
        rows.append(s)
    return np.stack(rows, axis=1)


def transform_vectors3(m3, v: np.ndarray) -> np.ndarray:
    """The 3x3 matrix ``m3`` (9 values, row-major) applied to an (n, 3) array."""
    rows = []
    for i in range(3):
        s = m3[3 * i] * v[:, 0]
        s = s + m3[3 * i + 1] * v[:, 1]
        s = s + m3[3 * i + 2] * v[:, 2]
        rows.append(s)
    return np.stack(rows, axis=1)


def upper3(m) -> tuple:
    """The upper-left 3x3 of a 4x4 (row-major 9 values)."""
    return tuple(m[4 * i + j] for i in range(3) for j in range(3))


def _inverse_exact(values, n: int):
    a = [[Fraction(values[n * i + j]) for j in range(n)] + [Fraction(int(i == k)) for k in range(n)]
         for i in range(n)]
    for col in range(n):
        pivot = next((r for r in range(col, n) if a[r][col] != 0), None)
        if pivot is None:
            return None
        a[col], a[pivot] = a[pivot], a[col]
        p = a[col][col]
        a[col] = [x / p for x in a[col]]
        for r in range(n):
            if r != col and a[r][col] != 0:
                f = a[r][col]
                a[r] = [x - f * y for x, y in zip(a[r], a[col])]
    return [[a[i][n + j] for j in range(n)] for i in range(n)]


def inverse_exact(m):
    """The exact inverse of a 4x4 as rows of Fractions (None if singular)."""
    return _inverse_exact(m, 4)


def inverse(m):
    """The inverse of a 4x4, exact then rounded per element (None if singular)."""
    inv = _inverse_exact(m, 4)
    return None if inv is None else tuple(float(x) for row in inv for x in row)


def normal_matrix(m):
    """The inverse transpose of the upper 3x3 of ``m`` (how normals transform,
    seed 3.1), exact then rounded; None if singular."""
    inv = _inverse_exact(upper3(m), 3)
    return None if inv is None else tuple(float(inv[j][i]) for i in range(3) for j in range(3))


# ---------------------------------------------------------------- trigonometry

def _series_sin_cos(x: Fraction) -> tuple:
    """sin and cos of 0 <= x <= pi/4 by their Taylor series, to within 2**-100."""
    s, c = Fraction(0), Fraction(0)
    term = x                     # x^(2k+1) / (2k+1)!
    k = 0
    while abs(term) > _EPS:
        s += term if k % 2 == 0 else -term
        term = term * x * x / ((2 * k + 2) * (2 * k + 3))
        k += 1
    term, k = Fraction(1), 0     # x^(2k) / (2k)!
    while abs(term) > _EPS:
        c += term if k % 2 == 0 else -term
        term = term * x * x / ((2 * k + 1) * (2 * k + 2))
        k += 1
    return s, c


def _sin_cos_exact(angle_degrees) -> tuple:
    d = Fraction(angle_degrees) % 360
    sign_s = sign_c = 1
    if d >= 180:
        d -= 180
        sign_s = sign_c = -1
    swap = False
    if d >= 90:                   # sin(d) = cos(d - 90), cos(d) = -sin(d - 90)
        d -= 90
        swap = True
    if d == 0:
        s, c = Fraction(0), Fraction(1)
    elif d > 45:                  # sin(d) = cos(90 - d)
        c, s = _series_sin_cos((90 - d) * _PI / 180)
    else:
        s, c = _series_sin_cos(d * _PI / 180)
    if swap:
        s, c = c, -s
    return sign_s * s, sign_c * c


def sin_cos_degrees(angle_degrees) -> tuple:
    """(sin, cos) of ``angle_degrees`` as binary64 (see module doc)."""
    if not math.isfinite(float(angle_degrees)):
        raise ValueError(f"angle must be finite, got {angle_degrees!r}")
    s, c = _sin_cos_exact(angle_degrees)
    return float(s), float(c)


def cot_degrees(angle_degrees) -> float:
    """cos / sin of ``angle_degrees`` rounded once (ZeroDivisionError at 0 mod 180)."""
    s, c = _sin_cos_exact(angle_degrees)
    if s == 0:
        raise ZeroDivisionError(f"cot({angle_degrees} degrees) is infinite")
    return float(c / s)


def sqrt(x: float) -> float:
    """IEEE square root (correctly rounded, the same on every CPU)."""
    return math.sqrt(x)

"""Evaluation forms: how a kernel y(x) is built from a polynomial P with coefficients c.

Every form is  y = A(x) + B(x) * P(T(x)),  P(T) = c[0] + c[1] T + ... + c[n-1] T^(n-1),
with A, B, T fixed and only c fitted (so minimax fitting stays linear).  The float32
evaluator of each form is the *specification of the op order* mathlib must follow;
every op below is one IEEE binary32 operation, rounded to nearest even, no FMA.

Horner (shared by all forms), for n coefficients and variable T:
    p = c[n-1]
    for j = n-2, ..., 0:   p = p * T  then  p = p + c[j]     (two roundings per step)

Forms (x is the kernel argument after the optional shift, see kernels.py):
    name    y                    op order after Horner
    poly    P(x)                 T = x;               y = p
    one     1 + x P(x)           T = x;               y = 1 + (x * p)
    xp      x P(x)               T = x;               y = x * p
    x_xp    x + x P(x)           T = x;               y = x + (x * p)
    x_x2p   x + x^2 P(x)         x2 = x * x; T = x;   y = x + (x2 * p)
    odd     x + x^3 P(x^2)       x2 = x * x; T = x2;  y = x + ((x * x2) * p)
    oddc    x P(x^2)             x2 = x * x; T = x2;  y = x * p
    even    P(x^2)               x2 = x * x; T = x2;  y = p
    even1   1 + x^2 P(x^2)       x2 = x * x; T = x2;  y = 1 + (x2 * p)
    cosw    1 - x^2/2 + x^4 P(x^2)   x2 = x * x; T = x2; h = 0.5 * x2; w = 1 - h;
                                 e = (1 - w) - h; x4 = x2 * x2;  y = w + (e + (x4 * p))
            (e is the rounding error of w, exact when 1/2 <= w <= 1, as on |x| <= pi/4)
    x15_xp  1.5 x + x P(x)       T = x;  h = 1.5 * x;  y = h + (x * p)
            (1.5 x is exact when x = u - 1 with u binary32 in [2^-1, 2), |x| < 2^-1/2...:
             x then has <= 23 significant bits and so has 3x; checked in the tests)
(x2 is computed before Horner where it is used; products in parentheses are one op.)
"""
from fractions import Fraction

import numpy as np

F32 = np.float32
F64 = np.float64
ONE32 = np.float32(1.0)


def _horner64(coef, x):
    """sum coef[j] x^j in float64 by Horner, elementwise (the same bits on every machine)."""
    p = np.full(np.shape(x), float(coef[-1]), dtype=F64)
    for c in coef[-2::-1]:
        p = p * x + float(c)
    return p


class Piece:
    """A fixed polynomial piece (T, A or B) of a form: exact coefficients in x, c[0] first."""

    def __init__(self, *coef):
        self.coef = tuple(Fraction(c) for c in coef)

    def __call__(self, x):
        """float64 value at the float64 array x (Horner: x*x for x^2, and so on)."""
        return _horner64(self.coef, np.asarray(x, dtype=F64))

    def exact(self, x: Fraction) -> Fraction:
        return sum((c * x ** j for j, c in enumerate(self.coef)), Fraction(0))

    def times(self, other: "Piece") -> "Piece":
        out = [Fraction(0)] * (len(self.coef) + len(other.coef) - 1)
        for i, a in enumerate(self.coef):
            for j, b in enumerate(other.coef):
                out[i + j] += a * b
        return Piece(*out)

    def power(self, j: int) -> "Piece":
        p = Piece(1)
        for _ in range(j):
            p = p.times(self)
        return p

    def derivative(self) -> "Piece":
        return Piece(*([j * c for j, c in enumerate(self.coef)][1:] or [0]))


class Form:
    """One evaluation form: exact pieces T, A, B (float64 for fitting, exact for the Hermite
    conditions) and the float32 evaluator that fixes the PE's op order."""

    def __init__(self, name, formula, T, A, B, odd_symmetric=False, even_symmetric=False):
        self.name = name
        self.formula = formula
        self.T, self.A, self.B = T, A, B
        # Symmetry of the float32 evaluation under x -> -x (exact, bit for bit):
        self.odd_symmetric = odd_symmetric
        self.even_symmetric = even_symmetric

    def column(self, j: int) -> Piece:
        """The exact polynomial B(x) T(x)^j multiplying coefficient c[j]."""
        return self.B.times(self.T.power(j))

    def value64(self, coef, x):
        """float64 value A(x) + B(x) P(T(x)), elementwise Horner (no numpy polynomial code)."""
        x = np.asarray(x, dtype=F64)
        return self.A(x) + self.B(x) * _horner64(coef, self.T(x))

    def eval32(self, coef32, x):
        """binary32 evaluation in the documented op order; x float32 array."""
        return _EVAL32[self.name](np.asarray(coef32, dtype=F32), np.asarray(x, dtype=F32))


def horner32(coef32, t):
    """Horner in binary32: p = c[n-1]; p = p*t + c[j] for j = n-2..0 (two roundings/step)."""
    p = np.full(t.shape, coef32[-1], dtype=F32)
    for c in coef32[-2::-1]:
        p = p * t
        p = p + c
    return p


def _poly(c, x):
    return horner32(c, x)


def _one(c, x):
    return ONE32 + x * horner32(c, x)


def _xp(c, x):
    return x * horner32(c, x)


def _x_xp(c, x):
    return x + x * horner32(c, x)


def _x_x2p(c, x):
    x2 = x * x
    return x + x2 * horner32(c, x)


def _odd(c, x):
    x2 = x * x
    p = horner32(c, x2)
    x3 = x * x2
    return x + x3 * p


def _oddc(c, x):
    x2 = x * x
    return x * horner32(c, x2)


def _even(c, x):
    x2 = x * x
    return horner32(c, x2)


def _even1(c, x):
    x2 = x * x
    return ONE32 + x2 * horner32(c, x2)


def _cosw(c, x):
    x2 = x * x
    p = horner32(c, x2)
    h = F32(0.5) * x2
    w = ONE32 - h
    e = (ONE32 - w) - h
    x4 = x2 * x2
    return w + (e + x4 * p)


def _x15_xp(c, x):
    p = horner32(c, x)
    h = F32(1.5) * x
    return h + x * p


_EVAL32 = {"cosw": _cosw, "x15_xp": _x15_xp, "poly": _poly, "one": _one, "xp": _xp, "x_xp": _x_xp, "x_x2p": _x_x2p,
           "odd": _odd, "oddc": _oddc, "even": _even, "even1": _even1}

_X, _X2, _ZERO, _ONE = Piece(0, 1), Piece(0, 0, 1), Piece(0), Piece(1)

FORMS = {f.name: f for f in [
    Form("poly", "P(x)", _X, _ZERO, _ONE),
    Form("one", "1 + x*P(x)", _X, _ONE, _X),
    Form("xp", "x*P(x)", _X, _ZERO, _X),
    Form("x_xp", "x + x*P(x)", _X, _X, _X),
    Form("x_x2p", "x + x^2*P(x)", _X, _X, _X2),
    Form("odd", "x + x^3*P(x^2)", _X2, _X, Piece(0, 0, 0, 1), odd_symmetric=True),
    Form("oddc", "x*P(x^2)", _X2, _ZERO, _X, odd_symmetric=True),
    Form("even", "P(x^2)", _X2, _ZERO, _ONE, even_symmetric=True),
    Form("even1", "1 + x^2*P(x^2)", _X2, _ONE, _X2, even_symmetric=True),
    Form("cosw", "1 - x^2/2 + x^4*P(x^2)", _X2, Piece(1, 0, Fraction(-1, 2)),
         Piece(0, 0, 0, 0, 1), even_symmetric=True),
    Form("x15_xp", "1.5*x + x*P(x)", _X, Piece(0, Fraction(3, 2)), _X),
]}

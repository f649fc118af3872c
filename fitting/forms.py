"""Evaluation forms: how a kernel y(x) is built from a polynomial P with coefficients c.

Every form is  y = A(x) + B(x) * P(T(x)),  P(T) = c[0] + c[1] T + ... + c[n-1] T^(n-1),
with A, B, T fixed and only c fitted (so minimax fitting stays linear):

    name    y                        T      name    y                        T
    poly    P(x)                     x      oddc    x P(x^2)                 x^2
    one     1 + x P(x)               x      even    P(x^2)                   x^2
    xp      x P(x)                   x      even1   1 + x^2 P(x^2)           x^2
    x_xp    x + x P(x)               x      cosw    1 - x^2/2 + x^4 P(x^2)   x^2
    x_x2p   x + x^2 P(x)             x      x15_xp  1.5 x + x P(x)           x
    odd     x + x^3 P(x^2)           x^2

A ``Form`` holds the exact pieces T, A, B (float64 for fitting, exact Fractions for the
Hermite conditions) and the binary32 evaluator ``eval32``: numpy float32 ops (round to
nearest even, no FMA) in the op order of ``mathlib.kernel_forms``, the one place that
order is written; mathlib runs the same functions on its emulated binary32.
"""
from fractions import Fraction

import numpy as np

from mathlib import kernel_forms

F32 = np.float32
F64 = np.float64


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
        return _eval32(self.name, np.asarray(coef32, dtype=F32), np.asarray(x, dtype=F32))


def horner32(coef32, t):
    """Horner in binary32 (mathlib.kernel_forms.horner), spread to t's shape."""
    return kernel_forms.horner(coef32, t, start=lambda c: np.full(t.shape, c, dtype=F32))


def _eval32(name, c, x):
    """The form's binary32 value in mathlib.kernel_forms' op order (numpy float32 ops)."""
    x2 = x * x if name in kernel_forms.NEEDS_X2 else None
    p = horner32(c, x2 if name in kernel_forms.T_IS_X2 else x)
    return kernel_forms.combine(name, x, x2, p, F32)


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

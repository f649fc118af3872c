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
import numpy as np

F32 = np.float32
ONE32 = np.float32(1.0)


class Form:
    """One evaluation form: float64 pieces for fitting, float32 evaluator for the PE order."""

    def __init__(self, name, formula, T, A, B, odd_symmetric=False, even_symmetric=False):
        self.name = name
        self.formula = formula
        self.T, self.A, self.B = T, A, B
        # Symmetry of the float32 evaluation under x -> -x (exact, bit for bit):
        self.odd_symmetric = odd_symmetric
        self.even_symmetric = even_symmetric

    def value64(self, coef, x):
        """float64 value of the form (exact arithmetic up to float64 rounding)."""
        x = np.asarray(x, dtype=np.float64)
        return self.A(x) + self.B(x) * np.polynomial.polynomial.polyval(self.T(x), coef)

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

_id = lambda x: x
_sq = lambda x: x * x
_zero = lambda x: np.zeros_like(x)
_unit = lambda x: np.ones_like(x)

FORMS = {f.name: f for f in [
    Form("poly", "P(x)", _id, _zero, _unit),
    Form("one", "1 + x*P(x)", _id, _unit, _id),
    Form("xp", "x*P(x)", _id, _zero, _id),
    Form("x_xp", "x + x*P(x)", _id, _id, _id),
    Form("x_x2p", "x + x^2*P(x)", _id, _id, _sq),
    Form("odd", "x + x^3*P(x^2)", _sq, _id, lambda x: x * x * x, odd_symmetric=True),
    Form("oddc", "x*P(x^2)", _sq, _zero, _id, odd_symmetric=True),
    Form("even", "P(x^2)", _sq, _zero, _unit, even_symmetric=True),
    Form("even1", "1 + x^2*P(x^2)", _sq, _unit, _sq, even_symmetric=True),
    Form("cosw", "1 - x^2/2 + x^4*P(x^2)", _sq, lambda x: 1 - 0.5 * x * x,
         lambda x: x ** 4, even_symmetric=True),
    Form("x15_xp", "1.5*x + x*P(x)", _id, lambda x: 1.5 * x, _id),
]}

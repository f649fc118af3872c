"""Fast variants: the polynomial matching value and first derivative at both endpoints.

For a form y = A(x) + B(x) P(T(x)) with n coefficients, the conditions
    y(e) = f(e),  y'(e) = f'(e)   for e in {lo, hi}
are linear in c.  They are solved exactly: the form's pieces are exact polynomials
(forms.Piece), the endpoints are binary32 values, and f(e), f'(e) come from the
deterministic float64 references (functions.Spec.fit_f / .derivative) read as exact
rationals; Gaussian elimination in Fractions then gives the exact solution of those
conditions, so nothing here depends on LAPACK or the CPU.  ``hermite`` returns it rounded to
float64 (the file's ``hermite_f64``); the stored coefficients are it rounded to binary32.

The endpoints are those of the range the exact fit covers: on a symmetric domain that is
[0, hi] (the odd/even form mirrors it onto [-hi, 0]), so the fast polynomial matches the
function's value and slope at 0 as well as at hi.  There an odd form satisfies y(0) = 0 by
itself and an even one y'(0) = 0 (those rows are identically 0 = 0 and drop out), leaving
three conditions: n = 3 ("oddc" c1 x + c3 x^3 + c5 x^5 with c1 = f'(0), "even" c0 + c2 x^2 +
c4 x^4 with c0 = f(0)); matching only at -hi and hi (n = 2) would leave the slope at 0 free --
tan_fast(x) ~ 0.91 x, a 9% error for small x.  Otherwise n = 4 (a cubic, or for log a quartic
through 0, "xp", so that the relative error stays finite at u = 1).
"""
from fractions import Fraction

import numpy as np


def _at(fn, e: float) -> Fraction:
    return Fraction(float(fn(np.array([e], dtype=np.float64))[0]))


def conditions(form, f, df, n, ends):
    """Exact rows (matrix, rhs) of the Hermite conditions at the float64 points ends."""
    rows, rhs = [], []
    cols = [form.column(j) for j in range(n)]
    dcols = [c.derivative() for c in cols]
    dA = form.A.derivative()
    for e in ends:
        x = Fraction(float(e))
        rows.append([c.exact(x) for c in cols])
        rhs.append(_at(f, e) - form.A.exact(x))
        rows.append([c.exact(x) for c in dcols])
        rhs.append(_at(df, e) - dA.exact(x))
    return rows, rhs


def solve_exact(rows, rhs):
    """The unique exact solution of rows c = rhs (more rows than unknowns allowed if
    consistent); ValueError if the system is singular or inconsistent."""
    n = len(rows[0])
    aug = [list(r) + [b] for r, b in zip(rows, rhs)]
    pivots = []
    r = 0
    for col in range(n):
        piv = next((i for i in range(r, len(aug)) if aug[i][col] != 0), None)
        if piv is None:
            raise ValueError(f"Hermite conditions do not determine coefficient {col}")
        aug[r], aug[piv] = aug[piv], aug[r]
        for i in range(len(aug)):
            if i != r and aug[i][col] != 0:
                q = aug[i][col] / aug[r][col]
                aug[i] = [a - q * b for a, b in zip(aug[i], aug[r])]
        pivots.append(r)
        r += 1
    if any(row[-1] != 0 for row in aug[r:]):
        raise ValueError("Hermite conditions are inconsistent")
    return [aug[i][-1] / aug[i][i] for i in pivots]


def hermite_exact(form, f, df, n, lo, hi):
    """Exact (Fraction) monomial coefficients of the Hermite fit; ValueError if the
    conditions cannot be met in ``form`` with ``n`` coefficients."""
    rows, rhs = conditions(form, f, df, n, [lo, hi])
    try:
        return solve_exact(rows, rhs)
    except ValueError as err:
        raise ValueError(f"Hermite conditions not satisfiable in form {form.name} (n={n}): "
                         f"{err}") from None


def hermite(form, f, df, n, lo, hi):
    """float64 monomial coefficients of the Hermite fit (the exact solution, rounded once)."""
    return np.array([float(c) for c in hermite_exact(form, f, df, n, lo, hi)],
                    dtype=np.float64)

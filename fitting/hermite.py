"""Fast variants: the polynomial matching value and first derivative at both endpoints.

For a form y = A(x) + B(x) P(T(x)) with n coefficients, the conditions
    y(e) = f(e),  y'(e) = f'(e)   for e in {lo, hi}
are linear in c.  Derivatives (of the form's pieces and of f) are taken by the complex
step  d/dx g(x) = Im g(x + i h) / h  (exact to float64 rounding for analytic g).
The endpoints are those of the range the exact fit covers: on a symmetric domain that is
[0, hi] (the odd/even form mirrors it onto [-hi, 0]), so the fast polynomial matches the
function's value and slope at 0 as well as at hi.  There an odd form satisfies y(0) = 0 by
itself and an even one y'(0) = 0, leaving three conditions: n = 3 ("oddc" c1 x + c3 x^3 +
c5 x^5 with c1 = f'(0), "even" c0 + c2 x^2 + c4 x^4 with c0 = f(0)); matching only at
-hi and hi (n = 2) would leave the slope at 0 free -- tan_fast(x) ~ 0.91 x, a 9% error
for small x.  Otherwise n = 4 (a cubic, or for log a quartic through 0, "xp", so that the
relative error stays finite at u = 1).
"""
import numpy as np

H = 1e-30


def derivative(g, x):
    """Complex-step derivative of an analytic numpy function g at the float64 points x."""
    x = np.asarray(x, dtype=np.float64)
    return np.imag(g(x + 1j * H)) / H


def conditions(form, f, n, ends):
    """Rows (matrix, rhs) of the Hermite conditions at the points ends (float64)."""
    ends = np.asarray(ends, dtype=np.float64)
    rows, rhs = [], []
    for e in ends:
        col = lambda j: (lambda x: form.B(x) * form.T(x) ** j)
        rows.append([col(j)(np.array([e]))[0] for j in range(n)])
        rhs.append(f(np.array([e]))[0] - form.A(np.array([e]))[0])
        rows.append([derivative(col(j), np.array([e]))[0] for j in range(n)])
        rhs.append(derivative(f, np.array([e]))[0] - derivative(form.A, np.array([e]))[0])
    return np.array(rows, dtype=np.float64), np.array(rhs, dtype=np.float64)


def hermite(form, f, n, lo, hi):
    """float64 monomial coefficients of the Hermite fit; raises if inconsistent."""
    M, r = conditions(form, f, n, [lo, hi])
    c, *_ = np.linalg.lstsq(M, r, rcond=None)
    resid = np.max(np.abs(M @ c - r)) / max(1.0, np.max(np.abs(r)))
    if resid > 1e-12:
        raise ValueError(f"Hermite conditions not satisfiable in form {form.name} (n={n})")
    return c

"""Chebyshev basis on an interval [a, b]: nodes, basis matrix, conversion to monomials.

The float64 minimax fit is expressed in this basis because it is well conditioned;
the published coefficients are monomial (Horner) coefficients in the same variable.
"""
import numpy as np
from numpy.polynomial import Chebyshev, Polynomial


def to_unit(t, a, b):
    """Affine map of [a, b] onto [-1, 1]."""
    return (2.0 * np.asarray(t, dtype=np.float64) - (a + b)) / (b - a)


def nodes(a, b, m):
    """m Chebyshev points of the first kind on (a, b), increasing (endpoints excluded)."""
    k = np.arange(m, dtype=np.float64)
    u = -np.cos(np.pi * (k + 0.5) / m)
    return 0.5 * (a + b) + 0.5 * (b - a) * u


def basis(t, a, b, n):
    """Matrix [T_0(u) ... T_{n-1}(u)] with u = to_unit(t, a, b); shape (len(t), n)."""
    u = to_unit(t, a, b)
    out = np.empty((u.size, n))
    out[:, 0] = 1.0
    if n > 1:
        out[:, 1] = u
    for j in range(2, n):
        out[:, j] = 2.0 * u * out[:, j - 1] - out[:, j - 2]
    return out


def to_monomial(cheb_coef, a, b):
    """Monomial coefficients c_j (of t^j) of sum_k cheb_coef[k] T_k(to_unit(t, a, b))."""
    p = Chebyshev(np.asarray(cheb_coef, dtype=np.float64), domain=[a, b]).convert(kind=Polynomial)
    c = np.zeros(len(cheb_coef))
    c[: len(p.coef)] = p.coef
    return c

"""Chebyshev basis on an interval [a, b]: nodes, basis matrix, conversion to monomials.

The float64 minimax fit is expressed in this basis because it is well conditioned;
the published coefficients are monomial (Horner) coefficients in the same variable.
Machine-independent: the nodes use fixedfloat.reference.series.cos_pi (not np.cos), the basis
elementwise recurrences, and the conversion to monomials is exact (Fractions), each monomial
coefficient rounded once to float64.
"""
from fractions import Fraction

import numpy as np

from fixedfloat.reference.series import cos_pi


def to_unit(t, a, b):
    """Affine map of [a, b] onto [-1, 1]."""
    return (2.0 * np.asarray(t, dtype=np.float64) - (a + b)) / (b - a)


def nodes(a, b, m):
    """m Chebyshev points of the first kind on (a, b), increasing (endpoints excluded)."""
    k = np.arange(m, dtype=np.float64)
    u = -cos_pi((k + 0.5) / m)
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
    """Monomial coefficients c_j (of t^j) of sum_k cheb_coef[k] T_k(to_unit(t, a, b)),
    computed exactly from the float64 inputs and rounded once each to float64."""
    a, b = Fraction(float(a)), Fraction(float(b))
    alpha, beta = 2 / (b - a), -(a + b) / (b - a)          # u = alpha t + beta
    n = len(cheb_coef)
    lin = [beta, alpha]                                    # u as a polynomial in t

    def mul(p, q):
        out = [Fraction(0)] * (len(p) + len(q) - 1)
        for i, x in enumerate(p):
            for j, y in enumerate(q):
                out[i + j] += x * y
        return out

    T = [[Fraction(1)], lin]
    while len(T) < n:
        two_u_t = [2 * c for c in mul(lin, T[-1])]
        prev = T[-2] + [Fraction(0)] * (len(two_u_t) - len(T[-2]))
        T.append([x - y for x, y in zip(two_u_t, prev)])
    total = [Fraction(0)] * n
    for k in range(n):
        ck = Fraction(float(cheb_coef[k]))
        for j, v in enumerate(T[k]):
            total[j] += ck * v
    return np.array([float(v) for v in total], dtype=np.float64)

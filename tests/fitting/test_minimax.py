"""The float64 minimax fits (before rounding) equioscillate: n+1 free coefficients give
at least n+2 alternating extrema of nearly equal magnitude."""
import numpy as np
import pytest

from fitting.forms import FORMS
from fitting.functions import BY_NAME
from fitting.minimax import RelativeProblem, minimax_lp


def alternation(err):
    """Signed extrema of err between its sign changes (one per run of equal sign)."""
    sign = np.sign(err)
    out = []
    start = 0
    for i in range(1, len(err) + 1):
        if i == len(err) or sign[i] != sign[start]:
            seg = err[start:i]
            out.append(seg[np.argmax(np.abs(seg))])
            start = i
    return np.array(out)


@pytest.mark.parametrize("name,form,n", [("sin", "odd", 3), ("cos", "cosw", 3),
                                         ("exp2", "one", 6), ("ln", "x_x2p", 8),
                                         ("atan", "odd", 8)])
def test_equioscillation(name, form, n):
    spec = BY_NAME[name]
    va, vb = spec.fit_interval()
    p = RelativeProblem(FORMS[form], spec.fit_f, va, vb, n)
    coef, emax = p.solve(basis="chebyshev")
    x = np.linspace(va, vb, 400001)[1:]
    # the error is |B/f| (P - g) times sign(B/f); the alternation is that of (P - g)
    err = p.relative_error(coef, x) * np.sign(FORMS[form].B(x) / spec.fit_f(x))
    ext = alternation(err)
    big = ext[np.abs(ext) >= 0.99 * emax]
    # alternating signs among the extrema that reach the maximum
    assert len(big) >= n + 1
    assert np.all(np.sign(big[1:]) != np.sign(big[:-1]))
    assert np.max(np.abs(err)) <= emax * (1 + 1e-4)


def test_minimax_lp_matches_known_optimum():
    # best constant approximation of x on [0, 1] has error 1/2
    x = np.linspace(0, 1, 101)
    c, t = minimax_lp(np.ones((101, 1)), x)
    assert abs(c[0] - 0.5) < 1e-9 and abs(t - 0.5) < 1e-9

"""Fast variants match value and first derivative at both ends.

The conditions are solved exactly (hermite.py): checked here exactly, and against numpy's
own float64 functions and their derivatives (an independent computation) to a tolerance."""
from fractions import Fraction

import numpy as np
import pytest

from fitting.forms import FORMS
from fitting.functions import SPECS
from fitting.hermite import conditions, hermite, hermite_exact

# numpy's float64 functions and their derivatives, of the form variable v (= u - shift)
NUMPY = {
    "sin": (np.sin, np.cos), "cos": (np.cos, lambda x: -np.sin(x)),
    "tan": (np.tan, lambda x: 1 / np.cos(x) ** 2),
    "asin": (np.arcsin, lambda x: 1 / np.sqrt(1 - x * x)),
    "atan": (np.arctan, lambda x: 1 / (1 + x * x)), "atan_r": (np.arctan, lambda x: 1 / (1 + x * x)),
    "exp2": (np.exp2, lambda x: np.log(2) * np.exp2(x)),
    "log2": (lambda v: np.log1p(v) / np.log(2), lambda v: 1 / ((1 + v) * np.log(2))),
    "ln": (np.log1p, lambda v: 1 / (1 + v)),
}


@pytest.mark.parametrize("spec", SPECS, ids=lambda s: s.name)
def test_conditions_hold_exactly(spec):
    form = FORMS[spec.fast_form]
    va, vb = spec.fit_interval()
    c = hermite_exact(form, spec.fit_f, spec.derivative, spec.fast_terms, va, vb)
    rows, rhs = conditions(form, spec.fit_f, spec.derivative, spec.fast_terms, [va, vb])
    for row, b in zip(rows, rhs):
        assert sum((r * x for r, x in zip(row, c)), Fraction(0)) == b


@pytest.mark.parametrize("spec", SPECS, ids=lambda s: s.name)
def test_value_and_derivative_at_ends(spec):
    form = FORMS[spec.fast_form]
    va, vb = spec.fit_interval()            # symmetric domains: [0, hi]
    c = hermite(form, spec.fit_f, spec.derivative, spec.fast_terms, va, vb)
    f, df = NUMPY[spec.name]
    ends = np.array([va, vb])
    y = form.value64(c, ends)
    dy = sum(float(cj) * form.column(j).derivative()(ends) for j, cj in enumerate(c)) \
        + form.A.derivative()(ends)
    np.testing.assert_allclose(y, f(ends), rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(dy, df(ends), rtol=1e-12, atol=1e-15)
    if spec.symmetric:                      # the mirrored end -hi then matches too
        np.testing.assert_allclose(form.value64(c, -ends), f(-ends), rtol=1e-13, atol=1e-15)


def test_inconsistent_conditions_are_refused():
    # a constant (one coefficient of "poly") cannot match value and slope of exp2 at two ends
    spec = next(s for s in SPECS if s.name == "exp2")
    with pytest.raises(ValueError, match="not satisfiable"):
        hermite_exact(FORMS["poly"], spec.fit_f, spec.derivative, 1, -0.5, 0.5)

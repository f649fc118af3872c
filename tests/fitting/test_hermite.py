"""Fast variants match value and first derivative at both ends (float64, before rounding)."""
import numpy as np
import pytest

from fitting.forms import FORMS
from fitting.functions import SPECS
from fitting.hermite import derivative, hermite


@pytest.mark.parametrize("spec", SPECS, ids=lambda s: s.name)
def test_value_and_derivative_at_ends(spec):
    form = FORMS[spec.fast_form]
    va, vb = spec.fit_interval()            # symmetric domains: [0, hi]
    c = hermite(form, spec.fit_f, spec.fast_terms, va, vb)
    ends = np.array([va, vb])
    # complex-safe evaluation of the form (value64 casts to float64)
    y = lambda x: form.A(x) + form.B(x) * np.polynomial.polynomial.polyval(form.T(x), c)
    np.testing.assert_allclose(y(ends), spec.fit_f(ends), rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(derivative(y, ends), derivative(spec.fit_f, ends), rtol=1e-12)
    if spec.symmetric:                      # the mirrored end -hi then matches too
        np.testing.assert_allclose(y(-ends), spec.fit_f(-ends), rtol=1e-13, atol=1e-15)

"""Choosing the form and the fewest terms of each exact kernel; building the fast one.

For every candidate form of a Spec and n = n_min, n_min+1, ...: float64 minimax of the
relative error (Chebyshev basis, minimax.py), coefficient rounding with refit
(rounding.py), then the binary32 error on the deterministic sample (measure.sample).
A form stops growing at the first n whose sampled max error is <= TARGET_ULP, or
when one more term improves it by less than 1% (the form's rounding floor).  The
winner is the fewest terms, then the smaller sampled max error; its coefficients are
then polished on the binary32 error (rounding.polish).  The exhaustive measurement
(measure.exhaustive) is the number that is published.
"""
import numpy as np

from . import hermite, measure
from .datafile import make_entry, sig
from .forms import FORMS
from .kernels import evaluate
from .minimax import RelativeProblem
from .rounding import polish, round32, round_coefficients
from .ulp import ulp_error

TARGET_ULP = 1.0
# A float64 fit with relative error above this cannot reach 1 ulp after rounding.
HOPELESS_REL = 2.0 ** -23


class Sampled:
    """Sample points of a spec with their float64 reference, for scoring candidates."""

    def __init__(self, spec):
        self.spec = spec
        self.u = measure.sample(spec)
        self.f = spec.reference(self.u.astype(np.float64))
        self.below = spec.below(self.u, self.f)

    def max_ulp(self, form, coef32):
        y = evaluate(make_entry(self.spec, "exact", form, coef32), self.u)
        return float(np.max(ulp_error(y, self.f, self.below)))


def candidate(spec, form, n, sampled):
    va, vb = spec.fit_interval()
    problem = RelativeProblem(FORMS[form], spec.fit_f, va, vb, n)
    coef64, rel64 = problem.solve(basis="chebyshev")
    row = {"form": form, "terms": n, "minimax_rel_f64": sig(rel64)}
    if rel64 > HOPELESS_REL:
        return row, None
    coef32, rel_rounded = round_coefficients(problem, coef64)
    row["rounded_rel_f64"] = sig(rel_rounded)
    row["sample_max_ulp"] = sig(sampled.max_ulp(form, coef32))
    return row, (coef32, rel64, rel_rounded)


def search_exact(spec, log=print, only=None):
    """Return the exact entry (without its exhaustive error record), with the search rows.
    ``only`` = (form, n): try just that candidate (a quick re-derivation of a known winner;
    its search rows are then just that candidate's)."""
    sampled = Sampled(spec)
    rows, fits = [], []
    for form in ([only[0]] if only else spec.forms):
        for n in ([only[1]] if only else range(spec.n_min, spec.n_max + 1)):
            met = [f for f in fits if f[1] <= TARGET_ULP]
            if met and n > min(f[0] for f in met):
                break
            row, fit = candidate(spec, form, n, sampled)
            rows.append(row)
            log(f"  {spec.name:5s} {row}")
            if fit is None:
                continue
            fits.append((n, row["sample_max_ulp"], form, fit))
            if row["sample_max_ulp"] <= TARGET_ULP:
                break
            same_form = [f[1] for f in fits if f[2] == form]
            if len(same_form) >= 2 and same_form[-1] > 0.99 * same_form[-2]:
                break  # plateau: the form's rounding floor, more terms do not help
    met = [f for f in fits if f[1] <= TARGET_ULP]
    n, _, form, (coef32, rel64, rel_rounded) = (min(met, key=lambda f: f[:2]) if met
                                                else min(fits, key=lambda f: f[1]))
    coef32, polished = polish(coef32, lambda c: sampled.max_ulp(form, c))
    log(f"  {spec.name:5s} chosen {form} n={n}, sample max after polish {polished:.4f}")
    entry = make_entry(spec, "exact", form, coef32)
    entry["fit"] = {"minimax_rel_f64": sig(rel64), "rounded_rel_f64": sig(rel_rounded),
                    "sample_max_ulp_polished": sig(polished)}
    entry["search"] = rows
    return entry


def build_fast(spec):
    """Hermite entry for spec: the exact solution of the conditions (hermite.py) rounded to
    nearest binary32 for the coefficients, to float64 for ``hermite_f64``."""
    form = FORMS[spec.fast_form]
    va, vb = spec.fit_interval()        # symmetric domains: [0, hi], the exact fit's range
    exact = hermite.hermite_exact(form, spec.fit_f, spec.derivative, spec.fast_terms, va, vb)
    entry = make_entry(spec, "fast", spec.fast_form, np.array([round32(c) for c in exact]))
    entry["hermite_f64"] = [float.hex(float(c)) for c in exact]
    return entry

"""Reference evaluator of a kernel entry of mathlib/polynomials.json, in binary32.

``evaluate(entry, u)``: x = u - shift (only if the entry's shift is nonzero: log2 and ln
use shift 1, exact by Sterbenz on their domain), then the entry's form in the op order of
``mathlib.kernel_forms`` with numpy float32 ops (every op rounds to nearest even, no fused
multiply-add, no reassociation) -- the bits mathlib's emulated binary32 must give.
"""
import numpy as np

from .forms import FORMS

F32 = np.float32


def coefficients(entry):
    """binary32 coefficients c[0..n-1] of an entry, from their bit patterns."""
    bits = np.array([int(c["bits"], 16) for c in entry["coefficients"]], dtype=np.uint32)
    return bits.view(F32)


def shift(entry):
    return F32(float.fromhex(entry["shift"]))


def evaluate(entry, u):
    """binary32 kernel value at the float32 array u, in the op order above."""
    u = np.asarray(u, dtype=F32)
    s = shift(entry)
    x = u - s if s != 0 else u
    return FORMS[entry["form"]].eval32(coefficients(entry), x)

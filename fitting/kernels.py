"""Reference evaluator of a kernel entry of mathlib/polynomials.json, in binary32.

``evaluate(entry, u)`` is the definition of the op order mathlib must reproduce with
its emulated binary32 ops (same bits as numpy float32: every op rounds to nearest
even, no fused multiply-add, no reassociation).  With c[0..n-1] the entry's
coefficients (decoded from their bit patterns) and u the reduced argument:

  0. x = u - shift            only if the entry's shift is nonzero (log2, ln: shift 1,
                              exact by Sterbenz on the domain); otherwise x = u
  1. x2 = x * x               only for forms x_x2p, odd, oddc, even, even1, cosw
  2. Horner in T (T = x2 for odd/oddc/even/even1/cosw, T = x otherwise):
         p = c[n-1]
         for j = n-2 down to 0:  p = p * T;  p = p + c[j]
  3. combine:
         poly  y = p                    one   y = 1 + (x * p)
         xp    y = x * p                x_xp  y = x + (x * p)
         x_x2p y = x + (x2 * p)         odd   x3 = x * x2;  y = x + (x3 * p)
         oddc  y = x * p                even  y = p
         even1 y = 1 + (x2 * p)
         cosw  h = 0.5 * x2;  w = 1 - h;  e = (1 - w) - h;  x4 = x2 * x2;
               y = w + (e + (x4 * p))
         x15_xp  h = 1.5 * x;  y = h + (x * p)
Each line is one binary32 op; "a + (b * c)" is a multiply then an add.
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

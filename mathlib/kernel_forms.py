"""The op order of every kernel form of ``mathlib/polynomials.json``, written once.

A kernel is  y = A(x) + B(x) * P(T(x)),  P(T) = c[0] + c[1] T + ... + c[n-1] T^(n-1).
The functions here are generic over the number type: anything with ``+``, ``-`` and a
multiply, one rounding per op and no fused multiply-add.  The fitting (``fitting.forms``,
numpy float32 arrays, the reference) and mathlib (``mathlib.polynomial``, emulated
binary32 ``ff.Float``, the machine's ops and cycles) both call them, so the order that
the fitted errors were measured with is, by construction, the order mathlib runs.

  0. x = u - shift            only if the entry's shift is nonzero (the caller's step)
  1. x2 = x * x               forms in ``NEEDS_X2``
  2. Horner in T (T = x2 for the forms in ``T_IS_X2``, else T = x):
         p = c[n-1];  for j = n-2 down to 0:  p = p * T;  p = p + c[j]
  3. combine (``combine``):
         poly  y = p                    one   y = 1 + (x * p)
         xp    y = x * p                x_xp  y = x + (x * p)
         x_x2p y = x + (x2 * p)         odd   x3 = x * x2;  y = x + (x3 * p)
         oddc  y = x * p                even  y = p
         even1 y = 1 + (x2 * p)
         cosw  h = 0.5 * x2;  w = 1 - h;  e = (1 - w) - h;  x4 = x2 * x2;
               y = w + (e + (x4 * p))
               (e is the rounding error of w, exact when 1/2 <= w <= 1, as on |x| <= pi/4)
         x15_xp  h = 1.5 * x;  y = h + (x * p)
               (1.5 x is exact when x = u - 1 with u binary32 in [1/2, 2): x then has at
                most 23 significant bits, and so has 3x; checked in the fitting tests)
Each line is one op; "a + (b * c)" is a multiply, then an add.
"""
from __future__ import annotations

import operator

#: forms whose Horner variable T is x2 = x * x (the rest use T = x)
T_IS_X2 = frozenset({"odd", "oddc", "even", "even1", "cosw"})
#: forms that compute x2 = x * x
NEEDS_X2 = T_IS_X2 | {"x_x2p"}
#: every form, in the order of the table above
NAMES = ("poly", "one", "xp", "x_xp", "x_x2p", "odd", "oddc", "even", "even1", "cosw", "x15_xp")


def horner(coef, t, mul=operator.mul, start=None):
    """p = c[n-1]; p = mul(p, t); p = p + c[j] for j = n-2..0 (two roundings a step).
    ``coef``: c[0] first, numbers of the caller's type; ``start(c)``: the first value made
    from c[n-1] (e.g. spread to t's shape), default c[n-1] itself."""
    p = coef[-1] if start is None else start(coef[-1])
    for c in coef[-2::-1]:
        p = mul(p, t)
        p = p + c
    return p


def combine(form: str, x, x2, p, const, mul=operator.mul):
    """Step 3 for ``form``: y from x, x2 (x * x for the forms in ``NEEDS_X2``, else
    unused), the Horner value p and ``const(v)``, the constant v (1, 0.5 or 1.5) in the
    caller's type; ``mul`` runs every multiply of this step.  ValueError for an unknown form."""
    if form in ("poly", "even"):
        return p
    if form == "one":
        return const(1.0) + mul(x, p)
    if form in ("xp", "oddc"):
        return mul(x, p)
    if form == "x_xp":
        return x + mul(x, p)
    if form == "x_x2p":
        return x + mul(x2, p)
    if form == "odd":
        return x + mul(mul(x, x2), p)
    if form == "even1":
        return const(1.0) + mul(x2, p)
    if form == "cosw":
        h = mul(const(0.5), x2)
        w = const(1.0) - h
        e = (const(1.0) - w) - h
        return w + (e + mul(mul(x2, x2), p))
    if form == "x15_xp":
        return mul(const(1.5), x) + mul(x, p)
    raise ValueError(f"unknown kernel form {form!r}; expected one of {', '.join(NAMES)}")

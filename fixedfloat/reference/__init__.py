"""Independent references that the verification campaigns and the tests check fixedfloat against.

They share no code with what they check (only Python ints and fractions.Fraction):
``float_int`` (exact integers, IEEE formats), ``float_rational`` (Fraction, IEEE formats),
``fixed_rational`` (fixed<size,exp> arithmetic).

The math library's references, deterministic float64 (the same bits on every CPU, unlike
numpy's np.sin & co.): ``series`` (truncated series on the kernels' reduced domains, what
``fitting`` fits to) and ``libm`` (every function on its whole domain, built on ``series``
with exact or error-free argument reductions; what ``reports.precision`` and the ``math``
campaigns measure against).  They share no code with mathlib.
"""

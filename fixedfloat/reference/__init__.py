"""Independent references that the verification campaigns and the tests check fixedfloat against.

They share no code with what they check (only Python ints and fractions.Fraction):
``float_int`` (exact integers, IEEE formats), ``float_rational`` (Fraction, IEEE formats),
``fixed_rational`` (fixed<size,exp> arithmetic).
"""

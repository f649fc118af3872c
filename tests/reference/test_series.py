"""fixedfloat.reference.series: deterministic float64 series, against exact evaluation.

The "exact" values are series summed in Python integers in fixed point with 1500 fractional
bits (an absolute error below 2^-1490, far below a float64 ulp of any nonzero result here),
written here independently of the module's own coefficient tables.  The references must be
within a few float64 ulps on their whole stated domains, ends included, and every lane's value
must not depend on the other lanes of the array (the number of terms is a function of the
lane only)."""
from fractions import Fraction

import numpy as np
import pytest

from fixedfloat.reference import series as R

S = 1500
ONE = 1 << S


def fx(x) -> int:
    """float64 x in fixed point (exact: S exceeds every float64's fractional bits)."""
    f = Fraction(float(x))
    return f.numerator * ONE // f.denominator


def mul(a, b):
    return a * b >> S


def div(a, b):
    return (a << S) // b


def series(x, term):
    """sum of term(k, x) for k = 0, 1, ... until a term vanishes (fixed point)."""
    total, k = 0, 0
    while True:
        t = term(k, x)
        if t == 0:
            return total
        total += t
        k += 1


def power_series(x, coef_num_den, odd):
    """sum c_k x^(2k+1) (odd) or sum c_k x^(2k) (even), c_k = num(k) / den(k)."""
    x2 = mul(x, x)
    p = x if odd else ONE
    total, k = 0, 0
    while p != 0 and k < 400:
        num, den = coef_num_den(k)
        total += p * num // den
        p = mul(p, x2)
        k += 1
    return total


def fact(n):
    out = 1
    for i in range(2, n + 1):
        out *= i
    return out


def sin_q(x):
    return power_series(x, lambda k: ((-1) ** k, fact(2 * k + 1)), True)


def cos_q(x):
    return power_series(x, lambda k: ((-1) ** k, fact(2 * k)), False)


def tan_q(x):
    return div(sin_q(x), cos_q(x))


def asin_q(x):
    return power_series(x, lambda k: (fact(2 * k), 4 ** k * fact(k) ** 2 * (2 * k + 1)), True)


def isqrt_fixed(a):
    from math import isqrt
    return isqrt(a << S)


def atan_q(x):
    # atan x = 2 atan(x / (1 + sqrt(1 + x^2))): |t| <= 0.42, then the alternating series
    t = div(x, ONE + isqrt_fixed(ONE + mul(x, x)))
    return 2 * power_series(t, lambda k: ((-1) ** k, 2 * k + 1), True)


LN2_Q = sum(ONE // (k << k) for k in range(1, 1600))          # ln 2 = sum 1/(k 2^k)


def exp2_q(x):
    y = mul(x, LN2_Q)
    total, t, k = 0, ONE, 0
    while t != 0:
        total += t
        k += 1
        t = mul(t, y) // k
    return total


def log1p_q(v):
    s = div(v, 2 * ONE + v)
    return 2 * power_series(s, lambda k: (1, 2 * k + 1), True)


def log2_1p_q(v):
    return div(log1p_q(v), LN2_Q)


CASES = [  # name, function, exact, lo, hi, max float64 ulps
    ("sin", R.sin, sin_q, -0.8, 0.8, 1.0),
    ("cos", R.cos, cos_q, -0.8, 0.8, 1.0),
    ("tan", R.tan, tan_q, -0.8, 0.8, 2.5),
    ("arcsin", R.arcsin, asin_q, -0.5, 0.5, 1.0),
    ("arctan", R.arctan, atan_q, -1.0, 1.0, 2.5),
    ("exp2", R.exp2, exp2_q, -0.5, 0.5, 1.5),
    ("log1p", R.log1p, log1p_q, -0.3, 0.42, 2.0),
    ("log2_1p", R.log2_1p, log2_1p_q, -0.3, 0.42, 2.5),
]


def points(lo, hi):
    rng = np.random.default_rng(11)
    tiny = np.array([0.0, 5e-324, 1e-310, 2.0 ** -60, 1e-9, 3e-5])
    x = np.concatenate([[lo, hi], rng.uniform(lo, hi, 150), tiny, -tiny,
                        np.nextafter(np.array([lo, hi]), 0.0)])
    return x[(x >= lo) & (x <= hi)]


@pytest.mark.parametrize("name,fn,exact,lo,hi,ulps", CASES, ids=[c[0] for c in CASES])
def test_within_a_few_ulps_of_exact(name, fn, exact, lo, hi, ulps):
    x = points(lo, hi)
    got = fn(x)
    for xi, yi in zip(x, got):
        want = Fraction(exact(fx(xi)), ONE)
        if want == 0:
            assert yi == 0
            continue
        ulp = Fraction(float(np.spacing(abs(float(want)))))
        assert abs(Fraction(float(yi)) - want) <= ulps * ulp, (name, float(xi))


@pytest.mark.parametrize("name,fn,exact,lo,hi,ulps", CASES, ids=[c[0] for c in CASES])
def test_each_lane_independent_of_the_others(name, fn, exact, lo, hi, ulps):
    x = points(lo, hi)
    whole = fn(x)
    alone = np.array([fn(x[i:i + 1])[0] for i in range(len(x))])
    assert np.array_equal(whole.view(np.uint64), alone.view(np.uint64))


def test_cos_pi_and_log2():
    t = np.linspace(0, 1, 257)
    np.testing.assert_allclose(R.cos_pi(t), np.cos(np.pi * t), rtol=0, atol=4e-16)
    for r in [1e-30, 0.3, 1.0, 7.5, 2.0 ** -1000]:
        assert abs(R.log2(r) - np.log2(r)) <= 2 * np.spacing(abs(np.log2(r)) or 1.0)


def test_constants():
    assert R.PI64 == 3.141592653589793
    assert float(R.LN2) == 0.6931471805599453

"""Exact evaluation of the elementary functions in Python integers, for the reference tests.

``Fixed(S)``: numbers as integers scaled by 2^S (fixed point with S fraction bits); every
series is summed until its terms vanish, so a value is within a few units of 2^-S of the
truth.  pi comes from the Gauss-Legendre (AGM) iteration in ``decimal`` (independent of the
arctangent formulas the module under test uses), ln 2 from sum 1/(k 2^k).  Written from the
textbook series, independently of fixedfloat.reference."""
from decimal import Decimal, getcontext
from fractions import Fraction
from functools import cached_property
from math import factorial as fact
from math import isqrt


def pi_fraction(digits: int) -> Fraction:
    getcontext().prec = digits + 10
    a, b, t, p = Decimal(1), Decimal(1) / Decimal(2).sqrt(), Decimal(1) / 4, Decimal(1)
    for _ in range(12):                        # quadratic convergence: 12 steps >> 600 digits
        an = (a + b) / 2
        b = (a * b).sqrt()
        t -= p * (a - an) ** 2
        a, p = an, 2 * p
    return Fraction((a + b) ** 2 / (4 * t))




class Fixed:
    """Fixed-point evaluation with ``bits`` fraction bits (see the module docstring)."""

    def __init__(self, bits: int):
        self.S = bits
        self.ONE = 1 << bits

    # -- conversions and arithmetic
    def fx(self, x) -> int:
        """A float or Fraction in fixed point (floor; exact when it has <= S fraction bits)."""
        f = Fraction(x) if not isinstance(x, Fraction) else x
        return f.numerator * self.ONE // f.denominator

    def frac(self, v: int) -> Fraction:
        return Fraction(v, self.ONE)

    def mul(self, a, b):
        return a * b >> self.S

    def div(self, a, b):
        return (a << self.S) // b

    def sqrt(self, a):
        return isqrt(a << self.S)

    # -- constants
    @cached_property
    def PI(self) -> int:
        return self.fx(pi_fraction(self.S // 3 + 40))

    @cached_property
    def LN2(self) -> int:
        return sum(self.ONE // (k << k) for k in range(1, self.S + 100))

    # -- series
    def power_series(self, x, coef_num_den, odd):
        """sum c_k x^(2k+1) (odd) or sum c_k x^(2k) (even), c_k = num(k) / den(k), |x| <= 1
        and |c_k| non-increasing: summed until a term vanishes (all later ones do too)."""
        x2 = self.mul(x, x)
        p = x if odd else self.ONE
        total, k = 0, 0
        while True:
            num, den = coef_num_den(k)
            v = p * num
            term = v // den if v >= 0 else -(-v // den)          # toward zero
            if term == 0:
                return total
            total += term
            p = self.mul(p, x2)
            k += 1

    def sin(self, x):
        return self.power_series(x, lambda k: ((-1) ** k, fact(2 * k + 1)), True)

    def cos(self, x):
        return self.power_series(x, lambda k: ((-1) ** k, fact(2 * k)), False)

    def tan(self, x):
        return self.div(self.sin(x), self.cos(x))

    def asin_series(self, x):
        return self.power_series(x, lambda k: (fact(2 * k), 4 ** k * fact(k) ** 2 * (2 * k + 1)),
                                 True)

    def atan(self, x):
        """atan x for any x: 2 atan(x / (1 + sqrt(1 + x^2))) halves until |t| <= 0.42, then
        the alternating series; 1/x beyond 1."""
        if abs(x) > self.ONE:
            half_pi = self.PI // 2
            return (half_pi if x > 0 else -half_pi) - self.atan(self.div(self.ONE, x))
        t = self.div(x, self.ONE + self.sqrt(self.ONE + self.mul(x, x)))
        return 2 * self.power_series(t, lambda k: ((-1) ** k, 2 * k + 1), True)

    def exp_small(self, x):
        """e^x for |x| <= 1 by its Taylor series."""
        total, t, k = 0, self.ONE, 0
        while t != 0:
            total += t
            k += 1
            t = self.mul(t, x) // k
        return total

    def exp2_small(self, x):
        return self.exp_small(self.mul(x, self.LN2))

    def log1p(self, v):
        s = self.div(v, 2 * self.ONE + v)
        return 2 * self.power_series(s, lambda k: (1, 2 * k + 1), True)

    def log2_1p(self, v):
        return self.div(self.log1p(v), self.LN2)

    # -- whole-domain functions of exact rational arguments, as Fractions
    def _reduce(self, q: Fraction):
        """(k, u) with q = k pi/2 + u, |u| <= pi/4, u in fixed point."""
        half_pi = Fraction(self.PI, 2 * self.ONE)
        k = round(q / half_pi)
        return k, self.fx(q - k * half_pi)

    def sin_q(self, q: Fraction) -> Fraction:
        k, u = self._reduce(q)
        v = [self.sin(u), self.cos(u), -self.sin(u), -self.cos(u)][k % 4]
        return self.frac(v)

    def cos_q(self, q: Fraction) -> Fraction:
        k, u = self._reduce(q)
        v = [self.cos(u), -self.sin(u), -self.cos(u), self.sin(u)][k % 4]
        return self.frac(v)

    def tan_q(self, q: Fraction) -> Fraction:
        k, u = self._reduce(q)
        s, c = self.sin(u), self.cos(u)
        return Fraction(s, c) if k % 2 == 0 else Fraction(-c, s)

    def atan_q(self, q: Fraction) -> Fraction:
        return self.frac(self.atan(self.fx(q)))

    def asin_q(self, q: Fraction) -> Fraction:
        """asin x = atan(x / sqrt(1 - x^2)) (another identity than the module's)."""
        if abs(q) == 1:
            return Fraction(self.PI if q > 0 else -self.PI, 2 * self.ONE)
        if abs(q) <= Fraction(1, 2):
            return self.frac(self.asin_series(self.fx(q)))
        x = self.fx(q)
        return self.frac(self.atan(self.div(x, self.sqrt(self.ONE - self.mul(x, x)))))

    def acos_q(self, q: Fraction) -> Fraction:
        return Fraction(self.PI, 2 * self.ONE) - self.asin_q(q)

    def atan2_q(self, y: Fraction, x: Fraction) -> Fraction:
        """Finite, not both zero."""
        pi = Fraction(self.PI, self.ONE)
        if x == 0:
            return pi / 2 if y > 0 else -pi / 2
        a = self.atan_q(y / x)
        if x > 0:
            return a
        return a + pi if y >= 0 else a - pi

    def exp_q(self, q: Fraction) -> Fraction:
        ln2 = Fraction(self.LN2, self.ONE)
        k = round(q / ln2)
        return self.frac(self.exp_small(self.fx(q - k * ln2))) * Fraction(2) ** k

    def exp2_q(self, q: Fraction) -> Fraction:
        k = round(q)
        return self.frac(self.exp2_small(self.fx(q - k))) * Fraction(2) ** k

    def _frexp(self, q: Fraction):
        """(m, e) with q = m 2^e, m in [2/3, 4/3) (q > 0)."""
        e = q.numerator.bit_length() - q.denominator.bit_length()
        m = q / Fraction(2) ** e
        while m >= Fraction(4, 3):
            m, e = m / 2, e + 1
        while m < Fraction(2, 3):
            m, e = m * 2, e - 1
        return m, e

    def log_q(self, q: Fraction) -> Fraction:
        m, e = self._frexp(q)
        return self.frac(self.log1p(self.fx(m - 1)) + e * self.LN2)

    def log2_q(self, q: Fraction) -> Fraction:
        m, e = self._frexp(q)
        return self.frac(self.log2_1p(self.fx(m - 1))) + e

    def pow_q(self, x: Fraction, y: Fraction) -> Fraction:
        """|x|^y = e^(y ln|x|) for x != 0 (the sign is the caller's)."""
        return self.exp_q(y * self.log_q(abs(x)))

"""Independent exact reference: IEEE binary formats with fractions.Fraction.

Shares no code with fixedfloat: decodes encodings to exact rationals,
computes + - * / exactly (sqrt by integer square root with a remainder
test), and rounds the exact value to the format in a rounding mode.
NaN results are reported as the string "nan" (payload rules are tested
against numpy separately).
"""
from fractions import Fraction
import math


class Fmt:
    def __init__(self, e, m):
        self.e, self.m = e, m
        self.bias = (1 << (e - 1)) - 1
        self.emin = 1 - self.bias
        self.emax = self.bias
        self.w = 1 + e + m


def value(bits, f):
    """Exact value (Fraction), or 'inf'/'-inf'/'nan', and the sign (0/1)."""
    s = bits >> (f.w - 1)
    ef = (bits >> f.m) & ((1 << f.e) - 1)
    fr = bits & ((1 << f.m) - 1)
    if ef == (1 << f.e) - 1:
        return ("nan" if fr else ("-inf" if s else "inf")), s
    if ef == 0:
        v = Fraction(fr) * Fraction(2) ** (f.emin - f.m)
    else:
        v = Fraction(fr + (1 << f.m)) * Fraction(2) ** (ef - f.bias - f.m)
    return (-v if s else v), s


def ro7(d):
    """The fraction 0 <= d < 1 rounded to odd at 7 bits, as an integer 0..127: the
    top six bits of d and a seventh set iff anything below them is."""
    top = math.floor(d * 64)
    return 2 * top + (d * 64 != top)


def _rnd_int(x, mode, random=None):
    """Round the Fraction x to an integer.  "odd": the odd neighbour of an inexact
    x; "stochastic": the magnitude rounded up iff the lane's random number
    ``random`` (0..127) is below ro7 of the magnitude's fraction."""
    fl = math.floor(x)
    r = x - fl
    if r == 0:
        return fl
    if mode == "odd":
        return fl if fl & 1 else fl + 1
    if mode == "stochastic":
        if random is None:
            raise ValueError("stochastic rounding needs the lane's random number")
        a = abs(x)
        m = math.floor(a) + (random < ro7(a - math.floor(a)))
        return m if x > 0 else -m
    if mode == "down":
        return fl
    if mode == "up":
        return fl + 1
    if mode == "zero":
        return fl if x > 0 else fl + 1
    if r > Fraction(1, 2):
        return fl + 1
    if r < Fraction(1, 2):
        return fl
    return {"half_even": fl + (fl & 1), "half_away": fl + 1 if x > 0 else fl,
            "half_up": fl + 1}[mode]


def encode(x, f, mode, sign_if_zero=0, random=None):
    """Encoding of the exact rational x rounded to f in mode (``random``: the
    lane's random number, for "stochastic").  Overflow: infinity in the nearest
    modes and "stochastic", the largest finite in "zero" and "odd", by sign in
    "up" / "down"."""
    if x == 0:
        return sign_if_zero << (f.w - 1)
    s = 1 if x < 0 else 0
    a = abs(x)
    k = a.numerator.bit_length() - a.denominator.bit_length()
    while Fraction(2) ** k > a:
        k -= 1
    while Fraction(2) ** (k + 1) <= a:
        k += 1
    q = max(k, f.emin) - f.m                # quantum exponent
    n = _rnd_int(x / Fraction(2) ** q, mode, random)
    n = abs(n)
    if n >= (1 << (f.m + 1)):
        n >>= 1
        q += 1
    maxbits = (((1 << f.e) - 2) << f.m) | ((1 << f.m) - 1)
    if n == 0:
        return s << (f.w - 1)
    if n >= (1 << f.m):
        ef = q + f.m + f.bias
        body = (ef << f.m) | (n - (1 << f.m))
    else:
        body = n
    if body > maxbits:
        to_inf = mode in ("half_even", "half_away", "half_up", "stochastic") \
            or (mode == "up" and not s) or (mode == "down" and s)
        body = ((1 << f.e) - 1) << f.m if to_inf else maxbits
    return (s << (f.w - 1)) | body


def _inf(s, f):
    return (s << (f.w - 1)) | (((1 << f.e) - 1) << f.m)


def op(name, a, b, f, mode, random=None):
    """Reference result bits (or 'nan'); ``random``: the lane's random number
    (0..127), for "stochastic"."""
    x, sa = value(a, f)
    y, sb = value(b, f) if b is not None else (None, 0)
    if x == "nan" or y == "nan":
        return "nan"
    if name == "sub":
        y = {"inf": "-inf", "-inf": "inf"}.get(y, y) if isinstance(y, str) else -y
        sb ^= 1
        name = "add"
    if name == "add":
        if isinstance(x, str) or isinstance(y, str):
            if isinstance(x, str) and isinstance(y, str) and x != y:
                return "nan"
            inf = x if isinstance(x, str) else y
            return _inf(1 if inf == "-inf" else 0, f)
        r = x + y
        if r == 0:
            z = sa if sa == sb else (1 if mode == "down" else 0)
            return encode(r, f, mode, z)
        return encode(r, f, mode, random=random)
    if name == "mul":
        s = sa ^ sb
        if isinstance(x, str) or isinstance(y, str):
            if x == 0 or y == 0:
                return "nan"
            return _inf(s, f)
        return encode(x * y, f, mode, s, random)
    if name == "div":
        s = sa ^ sb
        if isinstance(x, str):
            return "nan" if isinstance(y, str) else _inf(s, f)
        if isinstance(y, str):
            return s << (f.w - 1)
        if y == 0:
            return "nan" if x == 0 else _inf(s, f)
        return encode(x / y, f, mode, s, random)
    if name == "sqrt":
        if x == "inf":
            return a
        if x == "-inf" or (not isinstance(x, str) and x < 0):
            return "nan"
        if x == 0:
            return a
        # sqrt to 2(p+3) bits plus a sticky bit, then round (exact decision)
        sc = 2 * (f.m + 8) + 2 * max(0, -f.emin + f.m)
        N = x * Fraction(4) ** sc
        n = math.floor(N)
        r = math.isqrt(n)
        exact = (r * r == n) and (N == n)
        v = Fraction(r) + (0 if exact else Fraction(1, 4))
        return encode(v / Fraction(2) ** sc, f, mode, random=random)
    raise ValueError(name)

"""Independent exact reference with Python integers (faster than rational_ref).

Shares no code with fixedfloat.  A finite value is ``(-1)**s * M * 2**E``
with integers; + - * are exact integer operations, / and sqrt compute at
least p+3 quotient/root bits plus a sticky bit (nonzero remainder), and
``round_pack`` rounds ``(N + sticky*eps) * 2**E`` once.  Interface as
``rational_ref.op``: result bits, or "nan".  ``test_int_ref_matches_fraction_ref``
checks it against the Fraction reference.
"""
import math


class Fmt:
    def __init__(self, e, m):
        self.e, self.m, self.p = e, m, m + 1
        self.bias = (1 << (e - 1)) - 1
        self.emin = 1 - self.bias
        self.w = 1 + e + m
        self.mask = (1 << e) - 1
        self.inf = self.mask << m
        self.maxf = self.inf - 1


def decode(bits, f):
    """('nan', s) / ('inf', s) / (M, E, s) with value (-1)**s * M * 2**E."""
    s = bits >> (f.w - 1)
    ef = (bits >> f.m) & f.mask
    fr = bits & ((1 << f.m) - 1)
    if ef == f.mask:
        return ("nan" if fr else "inf"), None, s
    if ef == 0:
        return fr, f.emin - f.m, s
    return fr | (1 << f.m), ef - f.bias - f.m, s


def round_pack(s, N, E, sticky, f, mode):
    """Bits of (-1)**s * (N + t) * 2**E rounded, t = 0 or (if sticky) in (0, 1);
    with sticky, N must carry at least p+3 bits."""
    sign = s << (f.w - 1)
    if N == 0 and not sticky:
        return sign
    L = N.bit_length()
    q = max(E + L - 1, f.emin) - f.m
    sh = q - E
    if sh <= 0:
        assert not sticky
        n, above, tie, inexact = N << -sh, False, False, False
    else:
        n = N >> sh
        rem = N - (n << sh)
        half = 1 << (sh - 1)
        above = rem > half or (rem == half and sticky)
        tie = rem == half and not sticky
        inexact = rem != 0 or sticky
    if mode == "zero":
        inc = False
    elif mode == "down":
        inc = inexact and s == 1
    elif mode == "up":
        inc = inexact and s == 0
    elif mode == "half_even":
        inc = above or (tie and n & 1 == 1)
    elif mode == "half_away":
        inc = above or tie
    elif mode == "half_up":
        inc = above or (tie and s == 0)
    else:
        raise ValueError(mode)
    n += inc
    if n == 1 << f.p:
        n >>= 1
        q += 1
    if n == 0:
        return sign
    if n < (1 << f.m):
        body = n
    else:
        ef = q + f.m + f.bias
        if ef >= f.mask:
            to_inf = mode in ("half_even", "half_away", "half_up") or \
                (mode == "up" and s == 0) or (mode == "down" and s == 1)
            return sign | (f.inf if to_inf else f.maxf)
        body = (ef << f.m) | (n - (1 << f.m))
    return sign | body


def op(name, a, b, f, mode):
    Ma, Ea, sa = decode(a, f)
    if b is not None:
        Mb, Eb, sb = decode(b, f)
    if Ma == "nan" or (b is not None and Mb == "nan"):
        return "nan"
    if name == "sub":
        sb ^= 1
        name = "add"
    if name == "add":
        if Ma == "inf" or Mb == "inf":
            if Ma == "inf" and Mb == "inf" and sa != sb:
                return "nan"
            s = sa if Ma == "inf" else sb
            return (s << (f.w - 1)) | f.inf
        E = min(Ea, Eb)
        A, B = Ma << (Ea - E), Mb << (Eb - E)
        T = (-A if sa else A) + (-B if sb else B)
        if T == 0:
            z = sa if sa == sb else (1 if mode == "down" else 0)
            return z << (f.w - 1)
        return round_pack(1 if T < 0 else 0, abs(T), E, False, f, mode)
    if name == "mul":
        s = sa ^ sb
        if Ma == "inf" or Mb == "inf":
            if Ma == 0 or Mb == 0:
                return "nan"
            return (s << (f.w - 1)) | f.inf
        return round_pack(s, Ma * Mb, Ea + Eb, False, f, mode)
    if name == "div":
        s = sa ^ sb
        if Ma == "inf":
            return "nan" if Mb == "inf" else (s << (f.w - 1)) | f.inf
        if Mb == "inf":
            return s << (f.w - 1)
        if Mb == 0:
            return "nan" if Ma == 0 else (s << (f.w - 1)) | f.inf
        if Ma == 0:
            return s << (f.w - 1)
        k = max(0, f.p + 4 + Mb.bit_length() - Ma.bit_length())
        N, r = divmod(Ma << k, Mb)
        return round_pack(s, N, Ea - Eb - k, r != 0, f, mode)
    if name == "sqrt":
        if Ma == "inf":
            return "nan" if sa else a
        if Ma == 0:
            return a
        if sa:
            return "nan"
        M, E = Ma, Ea
        if E & 1:
            M, E = M << 1, E - 1
        k = max(0, f.p + 4 - M.bit_length() // 2)
        X = M << (2 * k)
        r = math.isqrt(X)
        return round_pack(0, r, E // 2 - k, r * r != X, f, mode)
    raise ValueError(name)

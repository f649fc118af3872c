"""Which functions get a kernel: reference, reduced domain, candidate forms, fast form.

Reductions assumed (mathlib implements them; the kernel sees only the reduced argument u):
  sin, cos  x = k*pi/2 + u, |u| <= pi/4 (u from an extra-precision reduction, rounded to
            binary32, so |u| <= RN32(pi/4) = 0x3f490fdb); sin/cos(x) = +-sin/cos kernel(u)
            by k mod 4.
  tan       same u; tan(x) = tan kernel(u) for even k, -1/tan kernel(u) for odd k.
  asin/acos asin(x) = kernel(x) for |x| <= 1/2; for 1/2 < |x| <= 1:
            asin(x) = sign(x) (pi/2 - 2 kernel(sqrt((1-|x|)/2))); acos(x) = pi/2 - asin(x)
            (mathlib decides how to carry pi/2 for acos near 1).
  atan      |x| <= 1: kernel(x);  |x| > 1: sign(x) pi/2 - kernel(1/x); atan2 from atan.
  atan_r    the exact atan kernel of mathlib (|t| <= 1/2): a = |x| < 1/2: t = a;
            1/2 <= a < 2: t = (a - 1)/(a + 1) (exact numerator, Sterbenz), atan = pi/4 + k(t);
            a >= 2: t = -1/a, atan = pi/2 + k(t).  atan2 uses the same kernel on
            t = num/den or (num - den)/(num + den) (mathlib/inverse_trig.py).
  exp2      x = k + u, k = round(x), u = x - k exact, |u| <= 1/2; 2^x = 2^k * kernel(u).
  exp       exp(x) = exp2(x * log2(e)) with the product carried in extra precision
            (hi + lo; mathlib); the kernel is the exp2 kernel -- there is no separate exp entry.
  log2      x = 2^e * m, m in [1, 2) from the bits; if m >= 0x3fb504f3 (RN32(sqrt 2))
            then m = m/2, e = e+1; so u = m in [0x3f3504f3, 0x3fb504f2] ~ [sqrt(1/2), sqrt(2)).
            The kernel first forms v = u - 1 (exact: Sterbenz) then
            log2(u) = 1.5 v + v P(v)  (1.5 v is exact on this domain, so only the small
            correction v P(v) ~ -0.06 v carries rounding error).
            log2(x) = e + kernel(u).
  log       separate ln kernel on the same u: ln(u) = v + v^2 P(v), v = u - 1;
            log(x) = e*ln2 (ln2 as hi + lo) + kernel(u).
  pow       NOT a kernel here: pow = exp2(y log2 x) needs log2 x to ~2^-30 relative
            (a hi/lo result), which binary32 Horner cannot give; mathlib owns that path.
  sqrt      needs no polynomial.

Term counts: the search takes the fewest terms whose binary32 evaluation meets 1 ulp.  The
exact kernels mathlib evaluates in fixed point (sin, cos, tan, asin, atan_r, exp2, ln, log2:
mathlib/fixed_kernels.py, mathlib/exponential.py) have no binary32 rounding to hide their
approximation error, so their searches start where it is <= 2^-30 with binary32 coefficients
(``n_min``; measured: sin 4 terms 1.6e-10, tan 8 1.2e-10, asin 6 2.9e-10, atan_r 6 2.8e-10,
ln 10 7.7e-10; cos 3, exp2 7 and log2 11 already are), in the one form mathlib implements.

References: fixedfloat.reference.series (deterministic float64 series, the same bits on every CPU),
not numpy's np.sin & co. (whose last bits depend on the CPU); ``derivative`` is fit_f's, for
the Hermite (fast) variants.
"""
import numpy as np

from fixedfloat.reference import series as ref
from .ulp import is_power_of_two

F32 = np.float32


def f32_bits(v):
    """bit pattern (int) of the binary32 value v."""
    return int(np.array(v, dtype=F32).view(np.uint32))


def bits_f32(b):
    """binary32 value (numpy float32) of the bit pattern b."""
    return np.array(b, dtype=np.uint32).view(F32)[()]


LN2 = float(ref.LN2)
PI4_UP = bits_f32(0x3F490FDB)          # RN32(pi/4) > pi/4
SQRT2_M = bits_f32(0x3FB504F3)         # RN32(sqrt(2)) < sqrt(2): threshold for m
LOG_LO = bits_f32(0x3F3504F3)          # SQRT2_M / 2 exactly
LOG_HI = bits_f32(0x3FB504F2)          # largest float below SQRT2_M


class Spec:
    """One kernel to fit.

    reference(u)   float64 function of the kernel argument u (float64 array)
    fit_f(v)       the same function of the form variable v = u - shift (for fitting)
    derivative(v)  d fit_f / dv (float64 array), for the fast variant's Hermite conditions
    below          rule (u, f) -> mask of the lanes whose exact value lies just below |f|
                   where the float64 reference f rounded up onto a power of two (fitting.ulp):
                   sin u < u and atan u < u (u > 0), cos u < 1 (u != 0), 2^u < 1 (u < 0);
                   None where that cannot happen (asin, tan: above u; logs: never 2^e)
    lo, hi         reduced domain of u, binary32 values, inclusive
    symmetric      domain is [-hi, hi] and the forms are odd/even, so the fit and the
                   measurement use u in [0, hi] (the negative half is bitwise mirrored)
    forms          candidate exact forms, searched with n in [n_min, n_max]
    fast_form, fast_terms   the Hermite form of the fast variant
    """

    def __init__(self, name, reference, fit_f, derivative, lo, hi, forms, fast_form, fast_terms,
                 shift=0.0, symmetric=False, n_min=2, n_max=10, below=None):
        self.name, self.reference, self.fit_f = name, reference, fit_f
        self.derivative, self._below = derivative, below
        self.lo, self.hi = F32(lo), F32(hi)
        self.shift = F32(shift)
        self.symmetric = symmetric
        self.forms, self.fast_form, self.fast_terms = forms, fast_form, fast_terms
        self.n_min, self.n_max = n_min, n_max

    def below(self, u, f):
        """Mask for fitting.ulp: exact value below |f|, f a power of two (see ``below``)."""
        if self._below is None:
            return None
        u = np.asarray(u, dtype=np.float64)
        return self._below(u, f) & is_power_of_two(f)

    def fit_interval(self):
        """[va, vb] in the form variable v = u - shift (float64)."""
        lo = 0.0 if self.symmetric else float(self.lo)
        return lo - float(self.shift), float(self.hi) - float(self.shift)


def _tiny_below(u, f):
    return (f == u) & (u != 0)          # sin, atan: |f(u)| < |u|, and f rounded to u


def _one_below_nonzero(u, f):
    return (f == 1.0) & (u != 0)        # cos u < 1


def _one_below_negative(u, f):
    return (f == 1.0) & (u < 0)         # 2^u < 1


def _log2_of_u(u):
    return ref.log2_1p(np.asarray(u, dtype=np.float64) - 1.0)   # u - 1 exact on the domain


def _ln_of_u(u):
    return ref.log1p(np.asarray(u, dtype=np.float64) - 1.0)


SPECS = [
    Spec("sin", ref.sin, ref.sin, ref.d_sin, -PI4_UP, PI4_UP, ["odd"], "oddc", 3,
         symmetric=True, n_min=4, n_max=5, below=_tiny_below),
    Spec("cos", ref.cos, ref.cos, ref.d_cos, -PI4_UP, PI4_UP, ["cosw", "even1"], "even", 3,
         symmetric=True, n_max=6, below=_one_below_nonzero),
    Spec("tan", ref.tan, ref.tan, ref.d_tan, -PI4_UP, PI4_UP, ["odd"], "oddc", 3,
         symmetric=True, n_min=8, n_max=8),
    Spec("asin", ref.arcsin, ref.arcsin, ref.d_arcsin, -0.5, 0.5, ["odd"], "oddc", 3,
         symmetric=True, n_min=6, n_max=9),
    Spec("atan", ref.arctan, ref.arctan, ref.d_arctan, -1.0, 1.0, ["odd"], "oddc", 3,
         symmetric=True, n_min=6, n_max=14, below=_tiny_below),
    Spec("atan_r", ref.arctan, ref.arctan, ref.d_arctan, -0.5, 0.5, ["odd"], "oddc", 3,
         symmetric=True, n_min=6, n_max=8, below=_tiny_below),
    Spec("exp2", ref.exp2, ref.exp2, ref.d_exp2, -0.5, 0.5, ["one", "poly"], "poly", 4,
         n_min=5, n_max=8, below=_one_below_negative),
    Spec("log2", _log2_of_u, ref.log2_1p, ref.d_log2_1p, LOG_LO, LOG_HI, ["x15_xp", "x_xp"],
         "xp", 4, shift=1.0, n_min=6, n_max=11),
    Spec("ln", _ln_of_u, ref.log1p, ref.d_log1p, LOG_LO, LOG_HI, ["x_x2p"], "xp", 4,
         shift=1.0, n_min=10, n_max=10),
]

BY_NAME = {s.name: s for s in SPECS}

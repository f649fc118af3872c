"""exp, exp2, log, log2, pow, sqrt on binary32 ``Float``, from fixedfloat ops (seed 6.1.4).
(One module of about 850 lines on purpose: the functions share one reduction and one fixed
exp2 kernel, and each word-level twin sits beside the operations it mirrors.)

Every function takes a binary32 ``Float`` (or anything numpy converts to float32) and a
``variant`` ("exact" or "fast"; anything else raises ValueError) and returns a binary32
``Float``.  All ops run in round-to-nearest-even (the library sets it; the caller's mode
does not change the results).  Every path is computed on every lane and selected with
``fixedfloat.where``: cycles depend on the variant only, never on the data.

Reductions (the ones ``fitting/functions.py`` assumed for the kernels of
``polynomials.json``; the kernel is evaluated by ``mathlib.polynomial.evaluate``, or in
fixed point for log and log2):

Cycles (Table 3): where an op provably never sees a subnormal operand or result (or a flush
cannot change the final bits) it runs as the cheaper flush-to-zero op (binary32 multiply
254 instead of 461 cycles), each case with its proof at the call; integer ops on the
encodings replace float compares and conversions where they give the same lanes / values.

exp2   x in fixed point (fixed<48,39>, saturated), k = round-half-even(x), u = x - k exactly
       (|u| <= 1/2), 2^x = ldexp(kernel_exp2(u), k) with the kernel evaluated in *fixed
       point* and rounded once (``_exp2_fixed``; exact: faithful, 0.56 ulp before ldexp).
       ldexp rounds once more only for subnormal results, which stay faithful; overflow
       gives inf.
exp    the product t = x * log2(e) is formed in fixed point, the byte machine's cheap extra
       precision: x (saturated to +-128) -> fixed<40,32>, times log2(e) as unsigned
       fixed<40,39>, kept as fixed<48,39> (truncated; total |error| of t < 2^-31.9, 0.03
       ulp of the result), then as exp2 from t.
log2   frexp gives x = m 2^e, m in [1/2, 1); if m < RN32(sqrt(2))/2 then u = 2m, e = e - 1,
       else u = m (u in [0x3f3504f3, 0x3fb504f2] ~ [sqrt(1/2), sqrt(2)), from the bits,
       exact); log2(x) = e + kernel_log2(u), the kernel and the sum evaluated in FIXED
       POINT from the integer x = (u - 1) 2^24 (``_log_fixed``), rounded once to binary32.
log    the same u and e, the ln kernel: log(x) = e ln2 + kernel_ln(u) in fixed point, one
       rounding (``_log_fixed``; ln 2 to 64 bits).  Both variants of both functions: the
       ranges are known (|u - 1| < 0.42), so the microcoder's cheaper 24/32-bit fixed
       multiply-adds replace binary32 ones; the result is also more accurate than the
       binary32 kernel evaluation (mean 0.03 against 0.26 ulp).
pow    exact: log2|x| to about 2^-32 relative as a hi + lo pair of binary32 (the classical
       series log(u) = 2 atanh(s) = 2(s + s^3/3 + s^5/5 + ...), s = (u-1)/(u+1), |s| <=
       0.1716, s, s^3 and the two leading terms carried as hi + lo pairs; the series'
       coefficients are the exact 2/((2j+1) ln 2) rounded to binary32 -- nothing fitted),
       t = y log2|x| as hi + lo (Dekker's exact product, Knuth's two-sum), then
       2^t = ldexp(p + p*(t_lo' ln 2), k) with p = kernel_exp2(u) and t_lo' the rounding
       error of u.  (|y| is clamped to 2^33: beyond it the result over/underflows unless
       |x| = 1, and stays an even integer.)  fast: exp2_fast(y log2_fast|x|)
       in plain binary32.  Special values follow C99 Annex F (F.9.4.4).
sqrt   the correctly rounded binary32 ``fixedfloat.sqrt``; the "fast" variant is the same
       op (a reduction plus a polynomial or a Newton step would cost more than the one
       digit-by-digit square root on this machine, so there is nothing faster to offer).

Special values are C's libm's: exp/exp2 overflow -> +inf, underflow -> subnormal or +0,
exp(-inf) = +0, exp(+inf) = +inf; log(+-0) = -inf, log(x < 0) = NaN (the default NaN),
log(+inf) = +inf; NaN in -> quiet NaN out.

Word-level twins (issue 15, ``mathlib.word_level``): where ``word_level()`` holds, the
integer steps of log/log2 (``_log_exact_words``, ``_log_fast_words``), exp2/exp
(``_exp2_reduce_words``, ``_one_plus_words``, ``_times_log2e_words``), ``_log_reduce`` and
the specials' selects run on numpy int64 / uint32 words, and pow's binary32 steps as numpy
float32 operations (``_NativeArith``, which the fast engine's binary32 nearest-even ops are),
with the same bits (tests/mathlib/test_word_level_exponential.py); elsewhere (microcode, a
cycle count, ``operations_only()``) the PE operations run unchanged.

``DOMAINS`` states each function's valid domain (where the precision targets hold; outside
it results are the overflow/underflow/special values above).  ``FUNCTIONS`` maps each name to
its callable (``pow`` takes ``(x, y)``).
"""
from __future__ import annotations

import functools
import threading
from fractions import Fraction

import numpy as np

import fixedfloat as ff

from fixedfloat.float_fast import path_for
from fixedfloat.floating import ftz_enabled
from fixedfloat.rounding import current_rounding

from . import kernel_forms
from .bits import bits_as_fixed, is_nan as _is_nan
from .fixed_kernels import fixed_coefficients, horner_fixed
from .polynomial import as_float32, check_variant, const, evaluate, horner, kernel
from .word_level import word_level, wrap as wrap_words

__all__ = ["exp", "exp2", "log", "log2", "pow", "sqrt"]

F32 = np.float32
FX = ff.FixedFormat

# -- constants (exact rationals from their decimal expansions, then rounded) ----------------
_LN2 = Fraction("0.6931471805599453094172321214581765680755")
_LOG2E = 1 / _LN2


def _scaled(q: Fraction):
    """e with 2^23 <= |q| 2^e < 2^24 (q != 0)."""
    e = 23 - (abs(q.numerator).bit_length() - q.denominator.bit_length())
    while abs(q) * Fraction(2) ** e >= 2 ** 24:
        e -= 1
    while abs(q) * Fraction(2) ** e < 2 ** 23:
        e += 1
    return e


def _rn32(q: Fraction) -> F32:
    """binary32 nearest to the rational q (ties to even; q in the normal range)."""
    e = _scaled(q)
    return F32(Fraction(round(q * Fraction(2) ** e)) / Fraction(2) ** e)


_K = 2 / _LN2                                           # log2(u) = K atanh(s)
_K_HI = _rn32(_K)
_K_LO = _rn32(_K - Fraction(float(_K_HI)))
_ATANH_TERMS = 5                                        # s^3 .. s^11 (|s| <= 0.1716)
_K_SERIES = tuple(_rn32(_K / (2 * j + 1)) for j in range(1, _ATANH_TERMS + 1))
_K3_LO = _rn32(_K / 3 - Fraction(float(_K_SERIES[0])))

#: log2(e) as unsigned fixed<40,39> (error <= 2^-40) and the fixed formats of exp's reduction.
_X_FMT = FX(40, 32)            # x saturated to |x| <= 128: 7 integer bits + sign
_LOG2E_FMT = FX(40, 39, False)
_T_FMT = FX(48, 39)            # t = x log2(e), |t| < 185: 8 integer bits + sign
_K_FMT = FX(15, 0)             # k, as ldexp takes it without a cast
_U32 = FX(32, 0, False)        # a binary32 encoding read as an integer
_LOG2E_RAW = round(_LOG2E * 2 ** 39)    # exact rational, rounded half-even

_LOG_LO_BITS = 0x3F3504F3      # RN32(sqrt 2) / 2: frexp mantissas below it are doubled
_DEFAULT_NAN = 0xFFC00000      # x86's default NaN (fixedfloat's invalid-operation result)
_NEG_INF_BITS, _POS_INF_BITS = 0xFF800000, 0x7F800000
_TWO_SPLIT = 4097.0            # Dekker's split constant 2^12 + 1 for a 24-bit significand

#: Stated valid domains (binary32 values): where the precision targets hold.
DOMAINS = {
    "exp2": (-150.0, 128.0),
    "exp": (-103.97, 88.72),
    "log2": (float(np.float32(1.4e-45)), float(np.finfo(F32).max)),
    "log": (float(np.float32(1.4e-45)), float(np.finfo(F32).max)),
    "pow": (float(np.float32(1.4e-45)), float(np.finfo(F32).max)),   # x > 0; y with |y log2 x| <= 150
    "sqrt": (0.0, float(np.finfo(F32).max)),
}


# -- word-level twins' shared pieces (mathlib.word_level) ---------------------------------
_I64, _U64 = np.int64, np.uint64


_WORK = threading.local()


def _work(slot: int, shape) -> np.ndarray:
    """A reusable int64 work array of ``shape`` (uninitialised; per thread, by ``slot``) for
    a twin's temporaries that never leave it.  Why: a fresh 2^16-lane int64 array costs its
    page faults on every call (the allocator returns the freed heap top to the system), as
    much as 10-15 in-place passes on this machine, more under load."""
    bufs = getattr(_WORK, "bufs", None)
    if bufs is None:
        bufs = _WORK.bufs = {}
    n = int(np.prod(shape, dtype=np.int64))
    a = bufs.get(slot)
    if a is None or a.size < n:
        a = bufs[slot] = np.empty(n, _I64)
    return a[:n].reshape(shape)


def _nan_select_words(b: np.ndarray, m: np.ndarray, y: np.ndarray) -> np.ndarray:
    """``where(is_nan(x), m, y)`` on encodings: NaN lanes are |b| > 0x7f800000 (the same
    lanes as ``is_nan``'s 2b > 0xff000000); y itself where there is none."""
    nan = (b & np.uint32(0x7FFFFFFF)) > np.uint32(_POS_INF_BITS)
    return np.where(nan, m, y) if nan.any() else y


def _c(v) -> ff.Float:
    return const(v)


def _nearest(fn):
    """Run ``fn`` in round-to-nearest-even whatever the caller's mode is."""
    @functools.wraps(fn)
    def wrapped(*args, **kwargs):
        with ff.rounding("half_even"):
            return fn(*args, **kwargs)
    return wrapped


class _FloatArith:
    """What pow's binary32 program is made of on ``Float``: the PE's operations."""
    const = staticmethod(_c)
    horner = staticmethod(horner)
    where = staticmethod(ff.where)
    flag_and = staticmethod(ff.flag_and)
    flag_or = staticmethod(ff.flag_or)
    flag_not = staticmethod(ff.flag_not)
    floor = staticmethod(ff.floor)
    bits_const = staticmethod(lambda b: const(b, bits=True))
    as_float = staticmethod(lambda v: v)          # a Float for the steps that stay ff ops
    of_float = staticmethod(lambda v: v)


class _NativeArith:
    """The same program on numpy float32 arrays.  Where ``_native_binary32()`` holds the
    fast engine's binary32 + - * / and compares ARE these numpy operations
    (``float_fast.path_for`` "native32"), its floor np.floor, its abs / neg the sign-bit
    and / xor that np.abs / np.negative are, its where a select: every step gives the same
    bits, without the per-op dispatch."""
    const = staticmethod(F32)
    horner = staticmethod(kernel_forms.horner)
    where = staticmethod(np.where)
    flag_and = staticmethod(lambda *a: functools.reduce(np.logical_and, a))
    flag_or = staticmethod(lambda *a: functools.reduce(np.logical_or, a))
    flag_not = staticmethod(np.logical_not)
    floor = staticmethod(np.floor)
    bits_const = staticmethod(lambda b: np.uint32(b).view(F32))
    as_float = staticmethod(lambda v: ff.Float(np.asarray(v, F32).view(np.uint32), ff.FLOAT32))
    of_float = staticmethod(lambda v: v.bits.view(F32))


def _native_binary32() -> bool:
    """True where a twin may run binary32 + - * / as numpy float32 ops (``word_level()``,
    the current mode round-to-nearest-even, no flush-to-zero: the fast engine's native
    path for every one of them)."""
    mode, ftz = current_rounding(), ftz_enabled()
    return word_level() and all(path_for(op, ff.FLOAT32, mode, ftz) == "native32"
                                for op in ("add", "sub", "mul", "div"))


def _clamp_keep_nan(x, lo: float, hi: float, ar=_FloatArith):
    """x clamped to [lo, hi] by compare and select (a NaN stays NaN, unlike fmin/fmax)."""
    x = ar.where(x > hi, ar.const(hi), x)
    return ar.where(x < lo, ar.const(lo), x)


# -- exp2 / exp ------------------------------------------------------------------------------
_MAGIC = 1.5 * 2.0 ** 23          # RN(x + MAGIC) - MAGIC = round-half-even(x) for |x| <= 2^22
_MAGIC_BITS = 0x4B400000          # its encoding: RN(x + MAGIC) has the bits MAGIC_BITS + ar


#: exact exp2/exp: t (= x, or x log2 e) in fixed point, u = t - ar exact, the exp2 kernel
#: evaluated in fixed point (``_exp2_fixed``)
_T2_FMT = FX(48, 39)           # x for exp2, saturated to |x| < 256 (NaN -> 0)
_UK_FMT = FX(32, 31)           # u truncated to 31 fraction bits: the kernel's argument
_PK_FMT = FX(32, 30)           # Horner values and 1 + u P(u), |.| < 2
_ONE_PK = ff.Fixed.from_raw(np.array(1 << 30), _PK_FMT)


_EXP2_FORMS = {"exact": "one", "fast": "poly"}


def _exp2_fixed(t: ff.Fixed, variant: str = "exact"):
    """(2^u rounded once to binary32, k) with k = round-half-even(t), u = t - k in [-1/2, 1/2]
    (exact, fixed<40,39>): the exp2 kernel of ``variant`` evaluated in fixed point (exact:
    1 + u P(u); fast: P(u)).

    u is truncated to 31 fraction bits (2^-31: 0.006 ulp of 2^u), P by Horner in
    fixed<32,30> with the json coefficients rounded to 2^-30 and each product truncated
    (Horner error <= 2^-30 (1 + 1/2 + 1/4 + ...) = 2^-29, coefficients <= 2^-30 |u|), and
    1 + u P truncated to 2^-30: < 2^-28.4 absolute, 0.05 ulp of the result in [2^-1/2, 2^1/2],
    on top of the kernel's approximation error (exact: 2^-32.5, ``fit.rounded_rel_f64``).  So
    exact 2^u is within 0.56 ulp before ldexp, faithful; binary32 Horner gives 1.06
    (``polynomials.json``).  fast: the fast kernel's own error (2^-10.7) dominates."""
    form = _EXP2_FORMS[variant]
    entry = kernel("exp2", variant)
    if entry["form"] != form or float.fromhex(entry["shift"]) != 0:
        raise ValueError(f"exp2/{variant} kernel has form {entry['form']!r}; the fixed-point "
                         f"evaluation needs {form!r} without shift")
    if word_level():
        k, u = _exp2_reduce_words(t)
        p = horner_fixed(fixed_coefficients("exp2", variant, _PK_FMT), u, _PK_FMT)
        if variant == "exact":
            p = ff.Fixed(_one_plus_words(u.raw, p.raw), _PK_FMT, _trusted=True)
        return ff.from_fixed(p), k
    k = ff.cast(t, _K_FMT, rounding="half_even")
    u = ff.cast(ff.sub(t, k, out=_U_FMT), _UK_FMT)
    p = horner_fixed(fixed_coefficients("exp2", variant, _PK_FMT), u, _PK_FMT)
    if variant == "exact":
        p = ff.add(_ONE_PK, ff.mul(u, p, out=_PK_FMT), out=_PK_FMT)
    return ff.from_fixed(p), k


def _exp2_reduce_words(t: ff.Fixed):
    """``_exp2_fixed``'s (k, u) on int64 words, t in a format with ``_U_FMT``'s fraction bits:
    k = round-half-even(t) = floor((t + 1/2 - 2^-39 + (floor(t) & 1) 2^-39)) (with t =
    q + r, r < 1 in units of 2^-39: r > 1/2 carries, r = 1/2 carries exactly when q is odd,
    r < 1/2 does not, and no sum reaches q + 2); u = t - k (exact, |u| <= 1/2 whatever t's
    value: no wrap into ``_U_FMT``), then floored to ``_UK_FMT``.  k: |t| < 256 for
    fixed<48,39>, so k fits ``_K_FMT`` (no wrap).  In place on the two outputs."""
    if t.fmt.exp != _U_FMT.exp or t.fmt.size - t.fmt.exp > _K_FMT.size:
        raise ValueError(f"_exp2_reduce_words: t must have {_U_FMT.exp} fraction bits and at "
                         f"most {_K_FMT.size - 1} integer bits, got {t.fmt}")
    sh = _I64(_U_FMT.exp)
    k = np.right_shift(t.raw, sh, out=np.empty(np.shape(t.raw), _I64))
    k &= _I64(1)
    k += t.raw
    k += _I64((1 << (_U_FMT.exp - 1)) - 1)
    k >>= sh
    u = np.left_shift(k, sh, out=np.empty_like(k))
    np.subtract(t.raw, u, out=u)
    u >>= _I64(_U_FMT.exp - _UK_FMT.exp)
    return ff.Fixed(k, _K_FMT, _trusted=True), ff.Fixed(u, _UK_FMT, _trusted=True)


def _one_plus_words(u: np.ndarray, p: np.ndarray) -> np.ndarray:
    """1 + u P in ``_PK_FMT`` from the raw words of u (``_UK_FMT``) and P (``_PK_FMT``): the
    product floored (|u P| < 2^61 in int64; |floor| <= 2^30 fits 32 bits) and the sum
    wrapped to 32 bits, as ``add(_ONE_PK, mul(u, p, out=_PK_FMT), out=_PK_FMT)``."""
    y = np.multiply(u, p, out=np.empty(np.shape(u), _I64))
    y >>= _I64(_UK_FMT.exp)
    y += _I64(_ONE_PK.raw)
    return wrap_words(y, _PK_FMT)


@_nearest
def exp2(x, variant: str = "exact") -> ff.Float:
    """2^x (see the module docstring).

    x in fixed<48,39> (rounded half-even, saturated: +-inf give k = +-256, hence inf / 0 from
    ldexp; NaN -> 0, the NaN itself selected back), then ``_exp2_fixed`` (the variant's
    kernel in fixed point) and one ldexp (exact for normal results, one more rounding for
    subnormal ones: the first rounding is at most 1/4 of a subnormal ulp there, so an exact
    result stays faithful)."""
    check_variant(variant)
    x = as_float32(x)
    y, k = _exp2_fixed(x.to_fixed(_T2_FMT, rounding="half_even", overflow="saturate"), variant)
    if word_level():
        return ff.ldexp(ff.Float(_nan_select_words(x.bits, x.bits, y.bits), ff.FLOAT32), k)
    return ff.ldexp(ff.where(_is_nan(x), x, y), k)              # ldexp quiets a NaN (k = 0 there)


_U_FMT = FX(40, 39)              # |u| <= 1/2: u = t - k fits 1 sign + 39 fraction bits


@_nearest
def exp(x, variant: str = "exact") -> ff.Float:
    """e^x via 2^(x log2 e) with the product in fixed point (module docstring).

    x is converted to fixed<40,32> rounding half-even and saturating at +-128 (NaN -> 0):
    no other clamp is needed, as |t| <= 128 log2(e) < 185 fits fixed<48,39> and ldexp turns
    k = +-185 into inf / 0.  t = x * log2(e) with log2(e) rounded to unsigned fixed<40,39>,
    truncated to fixed<48,39>: error <= 2^-33 (x) * log2 e + 128 * 2^-40 (log2 e) + 2^-39
    (truncation) < 2^-31.9, i.e. < 0.03 ulp of the result.  Then 2^t by ``_exp2_fixed`` (the
    variant's kernel in fixed point; exact: faithful, as exp2's) and ldexp."""
    check_variant(variant)
    x = as_float32(x)
    xf = x.to_fixed(_X_FMT, rounding="half_even", overflow="saturate")     # NaN -> 0
    if word_level():
        p, k = _exp2_fixed(ff.Fixed(_times_log2e_words(xf.raw), _T_FMT, _trusted=True), variant)
        return ff.ldexp(ff.Float(_nan_select_words(x.bits, x.bits, p.bits), ff.FLOAT32), k)
    t = ff.mul(xf, ff.Fixed.from_raw(np.array(_LOG2E_RAW), _LOG2E_FMT), out=_T_FMT)
    p, k = _exp2_fixed(t, variant)
    return ff.ldexp(ff.where(_is_nan(x), x, p), k)          # ldexp quiets a NaN lane (k = 0 there)


def _times_log2e_words(xf: np.ndarray) -> np.ndarray:
    """``mul(xf, log2e, out=_T_FMT)`` on int64 words: floor(xf L / 2^s), s = 32 + 39 - 39,
    with L = Lh 2^20 + Ll: floor((xf Lh 2^20 + xf Ll) / 2^s) = floor((xf Lh + floor(xf Ll /
    2^20)) / 2^(s - 20)) (|xf| <= 2^39 from _X_FMT, so both products and their sum are below
    2^60); |t| <= 128 log2 e < 2^8, inside _T_FMT: no wrap."""
    s = _X_FMT.exp + _LOG2E_FMT.exp - _T_FMT.exp
    lo = np.multiply(xf, _I64(_LOG2E_RAW & 0xFFFFF), out=_work(4, np.shape(xf)))
    lo >>= _I64(20)
    t = np.multiply(xf, _I64(_LOG2E_RAW >> 20), out=np.empty(np.shape(xf), _I64))
    t += lo
    t >>= _I64(s - 20)
    return t


# -- log2 / log ------------------------------------------------------------------------------
def _int_float(n: ff.Fixed) -> ff.Float:
    """The integer n (|n| < 2^22) as binary32, exactly: the shifter constant read backwards.
    0x4B400000 + n (an integer add, wrapping mod 2^32) encodes 1.5 2^23 + n, so one exact
    float subtract of 1.5 2^23 gives n -- cheaper than the general fixed-to-float
    conversion (its normalising shift)."""
    b = ff.add(ff.cast(n, _U32), ff.Fixed.from_raw(np.array(_MAGIC_BITS), _U32), out=_U32)
    return ff.Float(b.raw.astype(np.uint32), ff.FLOAT32) - _c(_MAGIC)


def _log_reduce(x: ff.Float):
    """(u, e) with x = u 2^e, u in [0x3f3504f3, 0x3fb504f2] for finite x > 0 (exact);
    e as binary32 (an exact integer).  frexp normalises (subnormals included); doubling
    m in [1/2, RN32(sqrt 2)/2) is one integer add of 1 to its exponent field, on the
    encoding read as a 32-bit integer (the same bytes of pixel memory: no conversion).
    The test m < RN32(sqrt 2)/2 is an integer compare of the encodings (the same lanes for
    m >= 0 and NaN m; for x < 0 u differs from a float compare's, but those lanes are
    replaced by the special values); e converts to binary32 by ``_int_float``."""
    m, e = ff.frexp(x)
    if word_level():
        small, ee = _halving_words(m.bits, e)
        # exponent field + small: no wrap (small lanes have bits < 0x3f3504f3)
        ub = m.bits + (small.astype(np.uint32) << np.uint32(ff.FLOAT32.man_bits))
        eb = (ee + _I64(_MAGIC_BITS)).astype(np.uint32)              # mod 2^32, as _int_float
        return ff.Float(ub, ff.FLOAT32), ff.Float(eb, ff.FLOAT32) - _c(_MAGIC)
    small = bits_as_fixed(m) < _LOG_LO_BITS
    n = ff.where(small, ff.Fixed.from_raw(np.array(1), FX(2, 0)),
                 ff.Fixed.from_raw(np.array(0), FX(2, 0)))
    ub = ff.add(bits_as_fixed(m), ff.shift(ff.cast(n, _U32), 23, left=True), out=_U32)
    return ff.Float(ub.raw.astype(np.uint32), ff.FLOAT32), _int_float(ff.sub(e, n, out=e.fmt))


def _log_specials(x: ff.Float, y: ff.Float) -> ff.Float:
    """C's log specials on top of y: log(+-0) = -inf, log(x<0) = NaN, log(+inf) = +inf
    (NaN inputs already give a quiet NaN through the arithmetic).  The lanes come from
    integer compares of the encoding b (cheaper than float compares, the same lanes):
    +-0 is 2b == 0 (mod 2^32), x < 0 is 0x80000000 < b <= 0xff800000 (-inf included,
    negative NaNs excluded), +inf is b == 0x7f800000."""
    if word_level():
        return ff.Float(_log_specials_words(x.bits, y.bits), ff.FLOAT32)
    b = bits_as_fixed(x)
    y = ff.where(ff.shift(b, 1, left=True) == 0, _c(-np.inf), y)
    y = ff.where(ff.flag_and(b > 0x80000000, b <= 0xFF800000), const(_DEFAULT_NAN, bits=True), y)
    return ff.where(b == 0x7F800000, _c(np.inf), y)


def _log_specials_words(b: np.ndarray, y: np.ndarray) -> np.ndarray:
    """``_log_specials``'s result encodings from x's encodings b and y's (uint32 words): y
    itself unless some x is outside 0 < x < inf (bits - 1 < 0x7f7fffff mod 2^32, where no
    test holds); else the same three integer tests, each select a masked store (the lane
    sets are disjoint, so the order of the stores does not matter)."""
    if ((b - np.uint32(1)) < np.uint32(_POS_INF_BITS - 1)).all():
        return y
    out = np.array(y, dtype=np.uint32)
    out[(b << np.uint32(1)) == 0] = _NEG_INF_BITS            # 2b mod 2^32 == 0: +-0
    neg = b > np.uint32(0x80000000)
    neg &= b <= np.uint32(_NEG_INF_BITS)
    out[neg] = _DEFAULT_NAN
    out[b == np.uint32(_POS_INF_BITS)] = _POS_INF_BITS
    return out


# -- log2 / log in fixed point ------------------------------------------------------------
_XI_FMT = FX(26, 0)            # x = u - 1 in units of 2^-24, |x| < 0.42
_XL_FMT = FX(26, 24)           # the same bytes read as a fixed-point fraction
_M_OFFSET = 0x3E800000         # bits(m) - this = m 2^24 for m in [1/2, 1)
#: per variant: Horner format of P (|p| < 2), the sum's format (|log2 x| <= 149: 8 integer
#: bits + sign), ln 2's format (unsigned, rounded half-even)
_LOG_FMTS = {"fast": (FX(24, 21), FX(48, 39), FX(24, 24, False)),
             "exact": (FX(32, 30), FX(64, 55), FX(64, 64, False))}
_LN_TAIL_FMT = FX(64, 62)      # exact ln: X^2 P
_LOG2_HEAD_FMT = FX(27, 25)    # exact log2: 1.5 X
_LOG2_TAIL_FMT = FX(60, 56)    # exact log2: X P
_LOG_FORMS = {("ln", "exact"): "x_x2p", ("log2", "exact"): "x15_xp",
              ("ln", "fast"): "xp", ("log2", "fast"): "xp"}


@functools.lru_cache(maxsize=None)
def _fixed_coefficients(kname: str, variant: str) -> tuple:
    """The kernel's binary32 coefficients rounded half-even to the variant's Horner format
    (fast: 2^-21, exact: 2^-30; every exact-kernel coefficient has |c| >= 2^-5 and so is
    exact in 30 fraction bits).  ValueError if the kernel's form is not the one the fixed
    evaluation implements, or |p| could reach 2 (the format's range)."""
    entry = kernel(kname, variant)
    if entry["form"] != _LOG_FORMS[kname, variant] or float.fromhex(entry["shift"]) != 1.0:
        raise ValueError(f"kernel {kname}/{variant} has form {entry['form']!r} shift "
                         f"{entry['shift']}; the fixed-point log needs "
                         f"{_LOG_FORMS[kname, variant]!r} with shift 1")
    fmt = _LOG_FMTS[variant][0]
    vals = [Fraction(float(np.uint32(int(c["bits"], 16)).view(F32)))
            for c in entry["coefficients"]]
    if sum(abs(v) * Fraction(0.42) ** j for j, v in enumerate(vals)) >= 1.9:
        raise ValueError(f"kernel {kname}/{variant}: Horner values may leave {fmt}")
    return tuple(ff.Fixed.from_raw(np.array(round(v * 2 ** fmt.exp)), fmt) for v in vals)


def _log_fixed(x: ff.Float, kname: str, variant: str) -> ff.Float:
    """log (kernel ``kname`` "ln") or log2 ("log2") of x, the reduction and the kernel
    evaluated in *fixed point*, rounded once to binary32 (specials: ``_log_specials``).

    On the byte machine a fixed multiply-add of 24-32 bits costs 160-210 cycles against
    ~630 for binary32 (and needs no normalising), and the ranges are known: |u - 1| < 0.42,
    |P| < 2.  frexp gives x = m 2^e (subnormals normalised); from m's encoding, integer ops
    only: M = bits(m) - 0x3e800000 = m 2^24, X = (2M or M) - 2^24 = (u - 1) 2^24 exactly (u =
    2m and e - 1 where m < RN32(sqrt 2)/2), read as fixed<26,24>.  P(X) by Horner with the
    json kernel's coefficients (fast: fixed<24,21>, exact: fixed<32,30>, each product
    truncated), then the kernel's form, exactly or truncated, in one wide sum:
      fast  ln, log2:  X P                              + e ln2 (ln) / e (log2)  fixed<48,39>
      exact ln:        X + X^2 P    (X^2 exact)          + e ln2                  fixed<64,55>
      exact log2:      1.5 X + X P  (1.5 X exact)        + e                      fixed<64,55>
    with ln 2 rounded to unsigned fixed<24,24> (fast) / fixed<64,64> (exact).  One rounding
    to binary32 at the end.  Error beyond the kernel's approximation (fast 2^-8.39, exact
    ln 2^-27.8, log2 2^-30.1 relative): exact, P is off by < 2^-27 absolute after 10
    truncations, which moves the result by < |X| 2^-27 <= 2^-28.2 relative (0.06 ulp), the
    sum's truncations by < 2^-54; so <= 0.5 + 0.13 ulp from the exact value (1 ulp from the
    correctly rounded one; mean 0.03 ulp measured, against 0.26 for the binary32 kernel
    evaluation).  NaN lanes take frexp's quieted NaN m."""
    pfmt, yfmt, ln2fmt = _LOG_FMTS[variant]
    coef = _fixed_coefficients(kname, variant)
    m, e = ff.frexp(x)
    if word_level():
        words = _log_exact_words if variant == "exact" else _log_fast_words
        y = ff.Fixed(words(m.bits, e, kname), yfmt, _trusted=True)
        return ff.Float(_nan_select_words(x.bits, m.bits, ff.from_fixed(y).bits), ff.FLOAT32)
    mb = bits_as_fixed(m)
    small = mb < _LOG_LO_BITS
    big_m = ff.sub(mb, ff.Fixed.from_raw(np.array(_M_OFFSET), _U32), out=_XI_FMT)
    xi = ff.sub(ff.where(small, ff.shift(big_m, 1, left=True), big_m),
                ff.Fixed.from_raw(np.array(1 << 24), _XI_FMT), out=_XI_FMT)
    xf = ff.Fixed.from_raw(xi.raw, _XL_FMT)
    n = ff.where(small, ff.Fixed.from_raw(np.array(1), FX(2, 0)),
                 ff.Fixed.from_raw(np.array(0), FX(2, 0)))
    ee = ff.sub(e, n, out=e.fmt)
    p = coef[-1]
    for c in coef[-2::-1]:
        p = ff.add(ff.mul(p, xf, out=pfmt), c, out=pfmt)
    if variant == "fast":
        y = ff.mul(xf, p, out=yfmt)
    elif kname == "ln":
        x2 = ff.mul(xf, xf)                                         # exact, fixed<52,48>
        y = ff.add(xf, ff.mul(x2, p, out=_LN_TAIL_FMT), out=yfmt)
    else:
        half = ff.Fixed.from_raw(xi.raw, FX(26, 25))                # X/2: the same bytes
        y = ff.add(ff.add(xf, half, out=_LOG2_HEAD_FMT), ff.mul(xf, p, out=_LOG2_TAIL_FMT),
                   out=yfmt)
    if kname == "ln":
        ln2 = ff.Fixed.from_raw(np.array(round(_LN2 * 2 ** ln2fmt.exp)), ln2fmt)
        y = ff.add(y, ff.mul(ee, ln2, out=yfmt), out=yfmt)
    else:
        y = ff.add(y, ee, out=yfmt)
    return ff.where(_is_nan(x), m, ff.from_fixed(y))


def _horner_step_words(p: np.ndarray, X: np.ndarray, c: int, sh: int, fmt: FX) -> None:
    """p = wrap(floor(p X / 2^sh) + c) into the signed ``fmt``, in place: one Horner step
    ``add(mul(p, X, out=fmt), c, out=fmt)`` (the mul's and the add's wraps are one).  With
    w = p X + c 2^sh (exact in int64: the caller bounds |p X| < 2^62), floor(w / 2^sh) is
    the sum, and its low ``size`` bits, sign-extended, are w's bits sh .. sh + size - 1:
    w << (64 - size - sh) >> (64 - size)."""
    p *= X
    p += _I64(c << sh)
    p <<= _I64(64 - fmt.size - sh)
    p >>= _I64(64 - fmt.size)


def _halving_words(mb: np.ndarray, e: ff.Fixed):
    """(small, ee) of ``_log_reduce``: small = mb < RN32(sqrt 2)/2's encoding (m's
    encodings mb compared as integers), ee = wrap16(e - small) in frexp's exponent format."""
    small = mb < _LOG_LO_BITS
    ee = np.subtract(e.raw, small, out=_work(1, small.shape), dtype=_I64)
    return small, wrap_words(ee, e.fmt)


def _log_reduce_words(mb: np.ndarray, e: ff.Fixed):
    """(X, ee, small): ``_log_fixed``'s reduction on int64 words from m's encodings mb and
    frexp's exponents e: X = wrap26((mb - 0x3e800000) 2^small - 2^24) (the ops' three 26-bit
    wraps -- sub, << 1, sub -- are one, as reduction mod 2^26 commutes with + - and
    doubling), ee = wrap16(e - small), small = mb < RN32(sqrt 2)/2's encoding."""
    X = _work(0, np.shape(mb))
    np.copyto(X, mb)
    small, ee = _halving_words(X, e)
    X -= _M_OFFSET
    np.left_shift(X, small, out=X)
    X -= _I64(1 << _XL_FMT.exp)
    wrap_words(X, _XI_FMT)
    return X, ee, small


def _log_horner_words(mb: np.ndarray, e: ff.Fixed, kname: str, variant: str):
    """(X, ee, P(X)) of ``_log_fixed`` on words: the reduction and the Horner loop."""
    pfmt = _LOG_FMTS[variant][0]
    coef = [int(c.raw) for c in _fixed_coefficients(kname, variant)]
    X, ee, _ = _log_reduce_words(mb, e)
    p = _work(2, X.shape)
    p.fill(coef[-1])
    for c in coef[-2::-1]:
        _horner_step_words(p, X, c, _XL_FMT.exp, pfmt)
    return X, ee, p


def _log_fast_words(mb: np.ndarray, e: ff.Fixed, kname: str) -> np.ndarray:
    """``_log_fixed``'s fast-variant sum y (raw fixed<48,39>, int64) on words: Horner in
    fixed<24,21> (``_horner_step_words``, |p X| <= 2^48); X P floored from 2^-45 to 2^-39
    (|.| <= 2^42: no wrap); + ee L 2^15 (ln, ln 2 = L 2^-24) or ee 2^39 (log2), exact in
    int64 (< 2^54), and the sum's one 48-bit wrap (the mul's wrap of the term and the add's
    are one)."""
    pfmt, yfmt, ln2fmt = _LOG_FMTS["fast"]
    X, ee, p = _log_horner_words(mb, e, kname, "fast")
    y = np.multiply(p, X, out=np.empty_like(X))
    y >>= _I64(_XL_FMT.exp + pfmt.exp - yfmt.exp)
    if kname == "ln":
        ee *= _I64(round(_LN2 * 2 ** ln2fmt.exp))
        ee <<= _I64(yfmt.exp - ln2fmt.exp)
    else:
        ee <<= _I64(yfmt.exp)
    y += ee
    return wrap_words(y, yfmt)


def _log_exact_words(mb: np.ndarray, e: ff.Fixed, kname: str) -> np.ndarray:
    """``_log_fixed``'s exact-variant sum y (raw fixed<64,55>, int64) on words, the same
    floors and wraps as its ops (``_log_reduce_words`` for X and ee).

    Horner: ``_horner_step_words`` (|p| <= 2^31, |X| <= 2^25: |p X| <= 2^56).  ln: x2 = X^2 exact
    (<= 2^50); floor(x2 p / 2^16) mod 2^64 as h p + floor(l p / 2^16) with x2 = h 2^16 + l
    (h p wraps mod 2^64 like the op); y = X 2^31 + floor(t / 2^7) (X 2^38 has no bits below
    2^7: the floor of the sum is this, |y| < 2^57); + floor(ee L / 2^9) mod 2^64 with
    ln 2 = L 2^-64 split at 2^32 the same way.  log2: wrap27(3X) at 2^-25 (the 1.5 X sum),
    X p 2^2 at 2^-56 (no wrap: |X p| <= 2^56), their sum floored to 2^-55 = wrap27(3X) 2^30
    + X p 2 exactly; + ee 2^55 mod 2^64.  Temporaries in ``_work`` arrays, in place; y
    is the one fresh array."""
    pfmt, yfmt, ln2fmt = _LOG_FMTS["exact"]
    X, ee, p = _log_horner_words(mb, e, kname, "exact")
    if kname == "ln":
        t = np.multiply(X, X, out=_work(3, X.shape))    # x2, fixed<52,48>, exact
        t_sh = _I64(2 * _XL_FMT.exp + pfmt.exp - _LN_TAIL_FMT.exp)   # to fixed<64,62>
        lo = np.bitwise_and(t, _I64((1 << int(t_sh)) - 1), out=_work(4, X.shape))
        t >>= t_sh
        t *= p                                     # h p, wraps mod 2^64 like the op
        lo *= p
        lo >>= t_sh
        t += lo                                    # x2 p, fixed<64,62>
        t >>= _I64(_LN_TAIL_FMT.exp - yfmt.exp)
        y = np.left_shift(X, _I64(yfmt.exp - _XL_FMT.exp), out=np.empty_like(X))
        y += t
        L = round(_LN2 * 2 ** ln2fmt.exp)
        l_sh = ln2fmt.exp - yfmt.exp               # ee L (2^-64) -> 2^-55
        np.multiply(ee, _I64(L & 0xFFFFFFFF), out=lo)   # |.| < 2^47
        lo >>= _I64(l_sh)
        y += lo
        hi = t.view(_U64)
        np.multiply(ee.view(_U64), _U64((L >> 32) << (32 - l_sh)), out=hi)
        y.view(_U64)[...] += hi                    # mod 2^64
    else:
        y = np.multiply(p, X, out=np.empty_like(X))
        y <<= _I64(yfmt.exp - _XL_FMT.exp - pfmt.exp)  # X p 2^2 (2^-56) floored to 2^-55
        X *= _I64(3)                               # 1.5 X at 2^-25 = 3X, fixed<27,25>
        wrap_words(X, _LOG2_HEAD_FMT)
        X <<= _I64(yfmt.exp - _LOG2_HEAD_FMT.exp)
        y += X
        ee.view(_U64)[...] <<= _U64(yfmt.exp)
        y.view(_U64)[...] += ee.view(_U64)
    return y


#: pow's fast log2 keeps the binary32 kernel with flush-to-zero multiplies (evaluate(...,
#: ftz="all")): u lies in [0x3f3504f3, 0x3fb504f2] for finite x > 0, x = u - 1 is 0 or a
#: multiple of 2^-24 of magnitude >= 2^-24, so no product is subnormal;
#: tests/mathlib/test_exponential.py proves the bits unchanged by running all 2^23 reduced
#: arguments both ways (test_log_kernels_flush_to_zero_exhaustive).
_FTZ_LOG = "all"


@_nearest
def log2(x, variant: str = "exact") -> ff.Float:
    """log2(x), fixed-point evaluation of the log2 kernel (``_log_fixed``)."""
    check_variant(variant)
    x = as_float32(x)
    return _log_specials(x, _log_fixed(x, "log2", variant))


@_nearest
def log(x, variant: str = "exact") -> ff.Float:
    """natural log, fixed-point evaluation of the ln kernel (``_log_fixed``)."""
    check_variant(variant)
    x = as_float32(x)
    return _log_specials(x, _log_fixed(x, "ln", variant))


# -- double-binary32 helpers for pow (Knuth's two-sum, Dekker's split and product) ---------
def _two_sum(a, b):
    """(s, err) with s = RN(a + b) and s + err = a + b exactly (6 ops)."""
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def _fast_two_sum(a, b):
    """(s, err), s + err = a + b exactly when |a| >= |b| or a == 0 (3 ops)."""
    s = a + b
    return s, b - (s - a)


def _split(a, ar=_FloatArith):
    """(hi, lo), hi with 12 significant bits, hi + lo = a exactly (|a| < 2^115)."""
    c = a * ar.const(_TWO_SPLIT)
    hi = c - (c - a)
    return hi, a - hi


def _two_prod(a, b, ar=_FloatArith):
    """(p, err) with p = RN(a b) and p + err = a b exactly (no underflow, no overflow)."""
    p = a * b
    ah, al = _split(a, ar)
    bh, bl = _split(b, ar)
    err = (((ah * bh - p) + ah * bl) + al * bh) + al * bl
    return p, err


def _log2_hilo(ax: ff.Float, ar=_FloatArith):
    """log2(ax) as (hi, lo) to about 2^-32 relative (2^-32.7 measured on [1/2, 2]), for
    finite ax > 0.  ``ar``: the arithmetic (``_NativeArith``: u, e and the result as float32
    arrays)."""
    u, e = _log_reduce(ax)
    if ar is _NativeArith:
        u, e = u.bits.view(F32), e.bits.view(F32)
    one = ar.const(1.0)
    f = u - one                                   # exact (Sterbenz)
    g = u + one
    g_lo = u - (g - one)                          # both steps exact: g + g_lo = u + 1
    s = f / g
    p, pe = _two_prod(s, g, ar)
    s_lo = (((f - p) - pe) - s * g_lo) / g        # s + s_lo = f / (u + 1) to ~2^-45
    # log2(u) = K s + K s^3 (1/3 + s^2/5 + ...): the main term and s^3 K/3 exactly as
    # pairs, only the remainder (< 2% of the tail, < 2^-12 of the total) rounded
    z, zl = _two_prod(s, s, ar)
    s3, s3l = _two_prod(s, z, ar)
    s3l = s3l + s * zl                            # s^3 = s3 + s3l
    q = ar.const(_K3_LO) + z * ar.horner(tuple(ar.const(c) for c in _K_SERIES[1:]), z)
    th, tl = _two_prod(s3, ar.const(_K_SERIES[0]), ar)      # s3 * RN32(K/3)
    tl = tl + (s3 * q + s3l * ar.const(_K_SERIES[0]))
    mh, ml = _two_prod(ar.const(_K_HI), s, ar)
    # s_lo enters through the derivative K (1 + s^2) of K (s + s^3/3)
    ds = ar.const(_K_HI) * (s_lo + z * s_lo)
    h, l = _two_sum(mh, th)
    l = l + (ml + ((ds + ar.const(_K_LO) * s) + tl))
    lh, ll = _fast_two_sum(h, l)                  # log2(u), |lh| <= 1/2
    h, l0 = _two_sum(e, lh)
    return _fast_two_sum(h, l0 + ll)


_TL_FMT = FX(48, 47)           # tl, |tl| <= ulp(th) < 2^-16 for |th| <= 256


def _exp2_hilo(th, tl, ar=_FloatArith) -> ff.Float:
    """2^(th + tl) for |tl| <= ulp(th): th (clamped to +-200: beyond, the result is inf or 0
    either way) + tl (truncated to 2^-47) in fixed point, then ``_exp2_fixed`` (faithful) and
    ldexp.  th, tl in the arithmetic ``ar`` (``_pow``); the result a Float."""
    th = ar.as_float(_clamp_keep_nan(th, -200.0, 200.0, ar))
    thf = th.to_fixed(_T2_FMT, rounding="half_even", overflow="saturate")
    tlf = ar.as_float(tl).to_fixed(_TL_FMT, rounding="half_even", overflow="saturate")
    if word_level():
        t = ff.Fixed(_add_low_words(thf.raw, tlf.raw), _T2_FMT, _trusted=True)
    else:
        t = ff.add(thf, tlf, out=_T2_FMT)
    p, k = _exp2_fixed(t)
    return ff.ldexp(p, k)


def _add_low_words(th: np.ndarray, tl: np.ndarray) -> np.ndarray:
    """``add(th, tl, out=_T2_FMT)`` on words, th in _T2_FMT (2^-39), tl in _TL_FMT (2^-47):
    th has no bits below 2^-39, so the sum floored to 2^-39 is th + floor(tl / 2^8);
    wrapped to 48 bits as the op does (the formats allow a sum past 2^47; pow's clamp of
    th to +-200 keeps it inside)."""
    t = np.right_shift(tl, _I64(_TL_FMT.exp - _T2_FMT.exp), out=np.empty(np.shape(tl), _I64))
    t += th
    return wrap_words(t, _T2_FMT)


def _is_int_odd(y, ar=_FloatArith):
    """(integer, odd) lane masks of a finite y (|y| >= 2^24 is an even integer)."""
    is_int = ar.floor(y) == y
    h = y * ar.const(0.5)
    return is_int, ar.flag_and(is_int, ar.floor(h) != h)


@_nearest
def pow(x, y, variant: str = "exact") -> ff.Float:
    """x^y, C99 Annex F special values (module docstring).  Where ``_native_binary32()``
    holds, the binary32 steps run as numpy float32 operations (``_NativeArith``: the same
    bits), the integer and conversion steps as before."""
    check_variant(variant)
    x, y = as_float32(x), as_float32(y)
    x, y = _broadcast(x, y)
    if not _native_binary32():
        return _pow(x, y, variant, _FloatArith)
    with np.errstate(all="ignore"):        # (1-d: numpy turns 0-d results into scalars)
        r = _pow(np.atleast_1d(x.bits).view(F32), np.atleast_1d(y.bits).view(F32), variant,
                 _NativeArith)
    return ff.Float(r.view(np.uint32).reshape(x.shape), ff.FLOAT32)


def _pow(x, y, variant: str, ar):
    """pow's program on x, y in the arithmetic ``ar`` (``_FloatArith`` or ``_NativeArith``)."""
    ax = abs(x)
    big = 2.0 ** 33                               # |y| >= 2^33 over/underflows unless |x| == 1
    yc = _clamp_keep_nan(y, -big, big, ar)
    finite = ar.flag_and(ax > 0.0, ax < np.inf)
    axs = ar.as_float(ar.where(finite, ax, ar.const(1.0)))   # the special lanes kept tame
    if variant == "exact":
        lh, ll = _log2_hilo(axs, ar)
        th, tl = _two_prod(yc, lh, ar)
        tl = tl + yc * ll
        th, tl = _fast_two_sum(th, tl)
        mag = ar.of_float(_exp2_hilo(th, tl, ar))
    else:
        mag = ar.of_float(exp2(ar.as_float(yc) * _log2_fast(axs), "fast"))
    if ar is _NativeArith:
        return _pow_specials_sparse(x, y, yc, ax, finite, mag)
    return _pow_specials(x, y, yc, ax, finite, mag, ar)


def _pow_specials(x, y, yc, ax, finite, mag, ar):
    """C99 Annex F's special cases of pow on top of the magnitude ``mag`` (``_pow``'s names)."""
    is_int, odd = _is_int_odd(yc, ar)
    one = ar.const(1.0)
    mag = ar.where(ax == 1.0, one, mag)            # pow(-1, +-inf) = 1, (-1)^n = +-1 exactly
    mag = ar.where(ax == 0.0, ar.where(yc < 0.0, ar.const(np.inf), ar.const(0.0)), mag)
    mag = ar.where(ax == np.inf, ar.where(yc < 0.0, ar.const(0.0), ar.const(np.inf)), mag)
    sx = ar.where(x == 0.0, one / x, x)            # the sign of -0 shows as 1/-0 = -inf
    neg = sx < 0.0
    r = ar.where(ar.flag_and(neg, odd), -mag, mag)
    r = ar.where(ar.flag_and(neg, ar.flag_not(is_int), finite), ar.bits_const(_DEFAULT_NAN), r)
    r = ar.where(ar.flag_or(x != x, y != y), x + y, r)    # a quiet NaN (the first NaN operand)
    return ar.where(ar.flag_or(y == 0.0, x == 1.0), one, r)


def _pow_specials_sparse(x, y, yc, ax, finite, mag):
    """``_pow_specials`` on float32 arrays, run only on the lanes where it can differ from
    ``mag`` (mag's own array receives them): every other lane has 0 < x < inf, x != 1 and
    y neither 0 nor NaN, where each select keeps mag (|x| is not 0, 1 or inf; x > 0 so the
    sign tests are false; no NaN; no y == 0 or x == 1).  Those lanes from the encodings:
    bits(x) - 1 < 0x7f7fffff (mod 2^32) and |bits(y)| - 1 < 0x7f800000."""
    xb, yb = x.view(np.uint32), y.view(np.uint32)
    keep = (xb - np.uint32(1)) < np.uint32(0x7F7FFFFF)
    keep &= xb != np.uint32(0x3F800000)
    ya = yb & np.uint32(0x7FFFFFFF)
    ya -= np.uint32(1)
    keep &= ya < np.uint32(_POS_INF_BITS)
    sel = ~keep
    if sel.any():
        mag[sel] = _pow_specials(x[sel], y[sel], yc[sel], ax[sel], finite[sel], mag[sel],
                                 _NativeArith)
    return mag


def _log2_fast(ax):
    u, e = _log_reduce(ax)
    return e + evaluate("log2", "fast", u, ftz=_FTZ_LOG)


def _broadcast(x: ff.Float, y: ff.Float):
    shape = np.broadcast_shapes(x.shape, y.shape)
    return (ff.Float(np.broadcast_to(x.bits, shape), ff.FLOAT32),
            ff.Float(np.broadcast_to(y.bits, shape), ff.FLOAT32))


# -- sqrt --------------------------------------------------------------------------------------
@_nearest
def sqrt(x, variant: str = "exact") -> ff.Float:
    """Correctly rounded sqrt (``fixedfloat.sqrt``); "fast" is the same op (module doc)."""
    check_variant(variant)
    return ff.sqrt(as_float32(x))


FUNCTIONS = {"exp": exp, "exp2": exp2, "log": log, "log2": log2, "pow": pow, "sqrt": sqrt}

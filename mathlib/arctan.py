"""atan and atan2 of binary32 ``Float`` values (seed 6.1.4, Table 3).

Reductions (as fitting/functions.py states for the ``atan_r`` kernel of
``mathlib/polynomials.json``, k(t) = t + t^3 P(t^2) on |t| <= 1/2):

* atan, a = |x| in three pieces split at 1/2 and 2: t = a (a < 1/2), t = (a - 1)/(a + 1) and
  atan = pi/4 + k(t) (1/2 <= a < 2, |t| <= 1/3), t = -1/a and atan = pi/2 + k(t) (a >= 2);
  the sign of x last.
* atan2(y, x): num = min(|x|,|y|) <= den = max(|x|,|y|), A = atan(num/den) in two pieces
  (num/den below 1/2: k(num/den); above: pi/4 + k((num - den)/(num + den))), then by the
  octant r = A, pi/2 - A, pi - A or pi/2 + A, and the sign of y (C99 Annex F special cases
  from the same formula with A = 0 for zeros and A = pi/4 for two infinities).

exact variants, in fixed point (``mathlib.fixed_kernels``): the one division each needs is
a fixed-point division of exact integers (significands), k(t) = t (1 + Q(t^2)) with
Q = t^2 P(t^2), offsets as fixed-point angles, one rounding at the end; where the result
is the kernel itself near 0 (atan's first piece, atan2's first octant and piece) the head
keeps relative precision (a binary32 head, or the quotient's significand and an ldexp).
fast variants: binary32: the fast atan kernel (on [-1, 1]) at x or 1/x, resp. at num/den,
x*x and Horner multiplies flushing to zero (``ftz="horner"``: the same bits by
``mathlib.polynomial.check_ftz_horner``).

Every path is computed and selected per lane (cycles independent of the data).  On the fast
engine, where ``mathlib.word_level.word_level()`` allows it, the exact variants' integer parts
run as word-level twins (``_atan_exact_words``, ``_atan2_exact_words``: the same bits on int64
words; tests/mathlib/test_word_level_arctan.py compares them with the operations).
Special values as C's libm: NaN -> NaN (quieted); atan(+-0) = +-0, atan(+-inf) = +-pi/2;
atan2 per C99 F.9.1.4 (signed zeros, infinities).  Stated domain: every binary32.
"""
from __future__ import annotations

import numpy as np

import fixedfloat as ff
from fixedfloat import Fixed, FixedFormat, from_fixed, to_fixed, where

from . import fixed_kernels as FK
from .bits import bits_as_fixed, quiet_nan, signbit
from .constants import fixed_pi
from .polynomial import as_float32, check_variant, const, evaluate
from .word_level import word_level, wrap as wrap_words

__all__ = ["atan", "atan2", "shift_right_by"]

_SIGN_BIT = 1 << 31                          # binary32 encodings (sign, exponent, quiet bit)
_INF_BITS = 0x7F800000
_QUIET_BIT = 1 << 22
_FRAC_BITS = 23
_FRAC_MASK = (1 << _FRAC_BITS) - 1
_HIDDEN = 1 << _FRAC_BITS
_BIAS = 127
_I64 = np.int64

_PIO2_HI = const(np.float32(np.pi / 2))       # RN32 of pi/2 and pi (float64 values: exact
_PI_HI = const(np.float32(np.pi))             # to 2^-53, far below binary32's rounding)
_ZERO, _ONE = const(0.0), const(1.0)

_U16 = FixedFormat(16, 0, False)
_SPLIT_HI16 = (0x3F00, 0x4000)               # high halves of 1/2 and 2 (low halves 0)
_A_FMT = FixedFormat(32, 31, False)          # a in [0, 2), exact for a >= 2^-7
_T_FMT = FixedFormat(32, 31)                 # t, |t| < 1
_NUM_FMT = FixedFormat(32, 30)               # a - 1 in [-1/2, 1), or -1 (exact: a's ulp >= 2^-24)
_DEN_FMT = FixedFormat(32, 30, False)        # a + 1 in [3/2, 3), or Ma 2^-23 in [1, 2)
_ONE_NUM = Fixed.from_raw(np.array(1 << 30), _NUM_FMT)
_MINUS_ONE_NUM = Fixed.from_raw(np.array(-(1 << 30)), _NUM_FMT)
_E8 = FixedFormat(8, 0, False)
_M24 = FixedFormat(24, 0, False)
_LOW23 = FixedFormat(_FRAC_BITS, 0, False)
_PIO4_U = fixed_pi(1, 4, FK.U_FMT)
_PIO2_U = fixed_pi(1, 2, FK.U_FMT)
_ZERO_U = Fixed.from_raw(np.array(0), FK.U_FMT)
_ZERO_R = Fixed.from_raw(np.array(0), FK.R_FMT)
_PIO4_R = fixed_pi(1, 4, FK.R_FMT)
_PIO2_R = fixed_pi(1, 2, FK.R_FMT)
_PI_R = fixed_pi(1, 1, FK.R_FMT)


def _trunc_div(num: np.ndarray, den: np.ndarray, s: int) -> np.ndarray:
    """trunc(num 2^s / den) for int64 words, den > 0 and |num| 2^s < 2^63 (``ff.div``'s
    quotient toward zero, before its wrap): the magnitude floored, the sign put back.  In
    place: the quotient in num's buffer, den's overwritten."""
    neg = num < 0
    q = np.abs(num, out=num)
    q <<= _I64(s)
    q //= den
    sign = np.negative(neg, out=den, dtype=_I64)             # all ones where negative
    q ^= sign
    q -= sign
    return q


def _trusted(raw: np.ndarray, fmt: FixedFormat) -> Fixed:
    """Words already in ``fmt``'s range (the caller's wrap or range argument) as a Fixed."""
    return Fixed(raw, fmt, _trusted=True)


def _pick(c: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``where(c, a, b)`` for integer words (c: bool or 0/1), as b ^ c (a ^ b): cheaper than a
    masked select on unpredictable lanes.  Overwrites ``a``."""
    a ^= b
    a *= c
    a ^= b
    return a


def _log_shift_total(stages) -> int | None:
    """sum(stages) when ``stages`` are the descending powers of two 2^j, ..., 2, 1: then
    ``shift_right_by``'s stages shift by min(n, sum) in all (n < 2^(j+1): its binary digits;
    larger n: every stage fires, n - (2^(j+1) - 2^(i+1)) >= 2^(i+1) is left at stage 2^i);
    else None."""
    j = len(stages) - 1
    return sum(stages) if tuple(stages) == tuple(1 << i for i in range(j, -1, -1)) else None


def shift_right_by(v: Fixed, n: Fixed, stages=(16, 8, 4, 2, 1)) -> Fixed:
    """v >> n (floor) for a per-lane shift count n (an unsigned 8-bit Fixed, 0 <= n <
    2 * stages[0]): a log shifter, one shift-and-select per stage, the count's bits taken
    off by compare-and-subtract (no data-dependent control flow).  Where ``word_level()``
    allows it and the stages are descending powers of two, one numpy ``>>`` by
    min(n, sum(stages)) gives the same bits (``_log_shift_total``)."""
    total = _log_shift_total(stages)
    if total is not None and word_level():
        raw = v.raw
        k = np.clip(np.asarray(n.raw), 0, total).astype(raw.dtype)   # n < 0: no stage fires
        return _trusted(np.right_shift(raw, k), v.fmt)   # a floor stays in v's format
    for k in stages:
        c = n >= k
        v = where(c, ff.shift(v, k, left=False), v)
        if k > 1:
            n = where(c, ff.sub(n, k, out=n.fmt), n)
    return v


def _atan_exact(x):
    """atan(x), the pieces of ``_atan_reduce`` in fixed point: a = |x|;
    a < 1/2: a + a Q(a^2) (binary32 head a: relative precision for tiny a);
    1/2 <= a < 2: pi/4 + t (1 + Q(t^2)), t = (a - 1)/(a + 1) by one fixed-point division
    (both operands exact, t truncated to 2^-31);
    a >= 2: pi/2 + t (1 + Q(t^2)), t = -1/a = (-2^23/Ma) 2^(127 - be) from a's significand
    Ma and biased exponent be: the same division (its operands selected per lane), then a
    log shift (t = 0 for be > 158, where |t| < 2^-31).
    Q = t^2 P(t^2) of the atan_r kernel in fixed point.  Pieces 1 and 2 need absolute
    precision only (results >= 0.46): t's 2^-31 truncation costs < 0.02 ulp.  One rounding
    (piece 0: two, head and x Q, < 0.03 ulp for the second).  Where ``word_level()`` allows
    it, ``_atan_exact_words`` gives the same bits."""
    if word_level():
        return _atan_exact_words(x)
    ax = abs(x)
    X = bits_as_fixed(ax)
    hi16 = ff.cast(ff.shift(X, 16, left=False), _U16)
    mid, big = (hi16 >= v for v in _SPLIT_HI16)
    a = to_fixed(ax, _A_FMT, overflow="saturate")              # exact for 2^-7 <= a < 2
    ma = ff.add(ff.cast(X, _LOW23), _HIDDEN, out=_M24)          # a's significand (a >= 2)
    num = where(big, _MINUS_ONE_NUM, ff.sub(a, _ONE_NUM, out=_NUM_FMT))
    den = where(big, Fixed.from_raw(ma.raw << 7, _DEN_FMT), ff.add(a, _ONE_NUM, out=_DEN_FMT))
    q = ff.div(num, den, out=_T_FMT)
    be = ff.cast(ff.shift(X, _FRAC_BITS, left=False), _E8)
    n = ff.sub(be, 127, out=_E8)                               # 1..128 on the a >= 2 lanes
    far = n >= 32
    t2 = where(far, Fixed.from_raw(np.array(0), _T_FMT), shift_right_by(q, n))
    t = where(big, t2, where(mid, q, ff.cast(a, _T_FMT)))
    onep = FK.one_plus_ratio("atan_r", ff.mul(t, t, out=FK.X2_FMT))
    off = where(big, _PIO2_U, where(mid, _PIO4_U, _ZERO_U))
    r = from_fixed(ff.add(off, ff.mul(t, onep, out=FK.U_FMT), out=FK.U_FMT))
    qf = from_fixed(ff.sub(onep, FK.ONE_Q, out=FK.Q_FMT))
    y = where(mid, r, ax + ax * qf)                           # IEEE: subnormal a stays a
    y = where(signbit(x), -y, y)
    return where(X <= _INF_BITS, y, quiet_nan(x))


def _atan_exact_words(x):
    """``_atan_exact``'s operations with their integer part on int64 words (the same bits):
    the pieces' flags, a, num, den, the division, the shift and t as words; the kernel
    (``FK.one_plus_ratio``), the conversions and the binary32 head as the operations.
    Four int64 buffers carry the program (``w`` holds X, then Ma 2^8, then den, ...): a
    fresh 2^16-lane array costs this machine several passes in page faults."""
    shape = x.shape
    (x,) = _flat(shape, x)
    ax = abs(x)
    w = ax.bits.astype(_I64)                                  # X = bits_as_fixed(ax)
    mid = w >= _SPLIT_HI16[0] << 16                           # hi16 >= v: the low halves are 0
    big = w >= _SPLIT_HI16[1] << 16
    small = ~mid
    kept = w < (_BIAS + 32) << _FRAC_BITS                     # not far: be - 127 < 32
    nan = w > _INF_BITS
    e = w >> _I64(_FRAC_BITS)                                 # 127 - be (be < 256)
    np.subtract(_I64(_BIAS), e, out=e)
    w &= _I64(_FRAC_MASK)                                     # Ma = M + 2^23, 2^8 Ma
    w |= _I64(_HIDDEN)
    w <<= _I64(_A_FMT.exp - _FRAC_BITS)
    # a = to_fixed(ax) on the lanes that use it (a < 2, be <= 127; rounding "zero" = floor
    # for a >= 0): Ma 2^(be - 150 + 31) = (2^8 Ma) 2^-(127 - be) (subnormals: 0 either way)
    a = np.clip(e, 0, 63)
    np.right_shift(w, a, out=a)
    one = _I64(int(_ONE_NUM.raw))
    num = a >> _I64(_A_FMT.exp - _NUM_FMT.exp)                # a at 2^-30: floor
    num *= ~big                                               # 0 on the a >= 2 lanes: there
    num -= one                                                # num = -1 (a - 1 elsewhere, in
    den = w                                                   # [-2^30, 2^30)) and den =
    den >>= _I64(_A_FMT.exp - _DEN_FMT.exp)                   # Ma 2^-23 (< 2 at 2^-30, else
    den -= one                                                # a + 1 < 3 2^30): no wrap
    den *= big
    den += num
    den += 2 * one
    # den >= 2^30 (no x/0); |num| <= den: |q| <= 2^31 at 2^-31, and q = 2^31 needs num = den
    # > 0, which no lane has (num < den): q fits _T_FMT, no wrap
    q = _trunc_div(num, den, _T_FMT.exp - _NUM_FMT.exp + _DEN_FMT.exp)
    # t: q >> (be - 127) on the a >= 2 lanes (be - 127 in 1..128, shift_right_by's floor;
    # 0 from be - 127 >= 32 on: the far lanes), q on 1/2 <= a < 2 (shift 0: be <= 127),
    # a (< 2^30: the cast keeps it) below
    np.negative(e, out=e)
    np.clip(e, 0, 31, out=e)
    t = q
    t >>= e
    t *= kept
    t = _pick(small, a, t)
    # off + t (1 + Q) at 2^-60: the product's wrap and the sum's are one wrap of the exact
    # sum (|t onep| <= 2^62: the floored product and off stay below 2^62 in int64)
    onep, r = _times_one_plus_q(t, e, w, FK.U_FMT)
    off = np.multiply(mid, _I64(int(_PIO4_U.raw)), out=e)     # off: pi/4 on 1/2 <= a < 2,
    r += off                                                  # pi/2 on a >= 2
    r += np.multiply(big, _I64(int(_PIO2_U.raw) - int(_PIO4_U.raw)), out=off)
    wrap_words(r, FK.U_FMT)
    rf = from_fixed(_trusted(r, FK.U_FMT))
    qr = np.subtract(onep, _I64(int(FK.ONE_Q.raw)), out=t)    # exact at 2^-30, then 2^-31
    qr <<= _I64(FK.Q_FMT.exp - FK.ONEQ_FMT.exp)
    qf = from_fixed(_trusted(wrap_words(qr, FK.Q_FMT), FK.Q_FMT))
    y = _pick(small, (ax + ax * qf).bits, rf.bits)
    return _finish_sign_nan(y, x.bits, ((nan, x.bits),), shape)


def _times_one_plus_q(t: np.ndarray, scratch: np.ndarray, out: np.ndarray,
                      fmt: FixedFormat) -> tuple:
    """(1 + Q(t^2) raw, t (1 + Q) at 2^-fmt.exp floored, in ``out``) for words t of _T_FMT:
    ``ff.mul(t, t, out=FK.X2_FMT)`` (floored, wrapped), ``FK.one_plus_ratio`` of it, and
    the product's floor (its wrap into ``fmt`` is the caller's)."""
    x2 = np.multiply(t, t, out=scratch)                       # |t| <= 2^31: t^2 <= 2^62
    x2 >>= _I64(2 * _T_FMT.exp - FK.X2_FMT.exp)
    wrap_words(x2, FK.X2_FMT)
    onep = FK.one_plus_ratio("atan_r", _trusted(x2, FK.X2_FMT)).raw
    p = np.multiply(t, onep, out=out)
    p >>= _I64(_T_FMT.exp + FK.ONEQ_FMT.exp - fmt.exp)
    return onep, p


def _flat(shape, *xs) -> list:
    """The binary32 ``xs`` broadcast to ``shape`` as rows of lanes (the twins work on 1-d
    words; the operations broadcast the same way)."""
    return [ff.Float(np.broadcast_to(x.bits, shape).reshape(-1), x.fmt) for x in xs]


def _finish_sign_nan(y: np.ndarray, s: np.ndarray, nans, shape) -> ff.Float:
    """The binary32 encodings ``y`` (in place) with the sign bit of the encodings ``s``
    applied (``where(signbit(s), -y, y)``: a negation flips the sign bit), then for each
    (lanes, encodings n) of ``nans`` in turn ``quiet_nan(n)`` on those lanes (the quiet bit
    set), as a Float of ``shape``."""
    w = y.dtype.type
    y ^= s & w(_SIGN_BIT)
    for lanes, n in nans:
        np.copyto(y, n | w(_QUIET_BIT), where=lanes)
    return ff.Float(y.reshape(shape), ff.FLOAT32)


_Q30 = FixedFormat(32, 30)                   # Mn/Md in (1/2, 2)
_INT27 = FixedFormat(27, 0)                  # significand sums and differences (< 3 2^24)
_SIG27 = FixedFormat(27, 24)                 # the same integers as division operands
_D_FMT = FixedFormat(16, 0)                  # frexp's exponent difference
_ATAN2_STAGES = (32, 16, 8, 4, 2, 1)         # the log shifter of q 2^d
_ND_CLAMP = 40                               # -d beyond: q 2^d < 2^-39, t = 0 anyway


def _atan2_exact(y, x, ay, ax, swap, num, den):
    """atan2 with A = atan(num/den), num = min(|x|,|y|) <= den = max, in fixed point: num and
    den normalised by frexp (subnormals included), num/den = (Mn/Md) 2^d with the 24-bit
    significands Mn, Md and d = en - ed <= 0;
    piece A (num/den < 1/2): q = Mn/Md (one fixed division), A = q 2^d (1 + Q((q 2^d)^2));
    piece B (num/den >= 1/2: d = 0, or d = -1 with Mn >= Md): t = (Mn 2^d - Md)/(Mn 2^d + Md)
    in [-1/3, 0] exactly from the integers (the same division), A = pi/4 + t (1 + Q(t^2)).
    Q = t^2 P(t^2) of the atan_r kernel (t = q 2^d by a log shift: 0 below 2^-31).
    The octant gives r = K + g A (K = 0, pi/2, pi; g = +-1) in fixed point (absolute
    precision: r >= 0.46 or r = A of piece B), except for K = 0, g = +1, piece A, where
    r = A = (q (1 + Q)) 2^d keeps q's relative precision (tiny quotients too): one
    conversion, one ldexp by d there (0 elsewhere).  Zeros, infinities: A = 0, or pi/4 for
    two infinities; NaN in, quiet NaN out.  Where ``word_level()`` allows it,
    ``_atan2_exact_words`` gives the same bits."""
    if word_level():
        return _atan2_exact_words(y, x, ay, ax, swap, num, den)
    (mn, en), (md, ed) = ff.frexp(num), ff.frexp(den)
    Mn = ff.add(ff.cast(bits_as_fixed(mn), _LOW23), _HIDDEN, out=_INT27)
    Md = ff.add(ff.cast(bits_as_fixed(md), _LOW23), _HIDDEN, out=_INT27)
    d = ff.sub(en, ed, out=_D_FMT)                              # <= 0 (0 for zeros, infs)
    same = d == 0
    near = ff.flag_or(same, ff.flag_and(d == -1, Mn >= Md))     # num/den >= 1/2: piece B
    md2 = where(same, Md, ff.shift(Md, 1, left=True))           # Md 2^-d on B lanes
    N = where(near, ff.sub(Mn, md2, out=_INT27), Mn)
    D = where(near, ff.add(Mn, md2, out=_INT27), Md)
    q = ff.div(Fixed.from_raw(N.raw, _SIG27), Fixed.from_raw(D.raw, _SIG27), out=_Q30)
    nd = ff.cast(ff.minimum(ff.neg(d, out=_D_FMT), _ND_CLAMP), _E8)    # -d, clamped
    qa = ff.cast(shift_right_by(q, nd, stages=_ATAN2_STAGES), _T_FMT)   # q 2^d < 1/2
    nb = bits_as_fixed(num)
    zero = ff.flag_or(nb == 0, ff.flag_and(nb < _INF_BITS, bits_as_fixed(den) == _INF_BITS))
    both_inf = ff.flag_and(nb == _INF_BITS, bits_as_fixed(den) == _INF_BITS)
    t0 = Fixed.from_raw(np.array(0), _T_FMT)
    t = where(ff.flag_or(zero, both_inf), t0, where(near, ff.cast(q, _T_FMT), qa))
    onep = FK.one_plus_ratio("atan_r", ff.mul(t, t, out=FK.X2_FMT))
    piece_b = ff.flag_or(ff.flag_and(near, ff.flag_not(zero)), both_inf)
    A = ff.add(where(piece_b, _PIO4_R, _ZERO_R), ff.mul(t, onep, out=FK.R_FMT), out=FK.R_FMT)
    xneg = signbit(x)
    # octant (swap, x < 0) -> K, g: (F,F) 0 +, (F,T) pi -, (T,F) pi/2 -, (T,T) pi/2 +
    K = where(swap, _PIO2_R, where(xneg, _PI_R, _ZERO_R))
    r = ff.add(K, where(ff.flag_xor(swap, xneg), ff.neg(A, out=FK.R_FMT), A), out=FK.R_FMT)
    rel = ff.flag_and(ff.flag_not(ff.flag_or(swap, xneg)),
                      ff.flag_not(ff.flag_or(near, ff.flag_or(zero, both_inf))))
    v = where(rel, ff.mul(q, onep, out=FK.R_FMT), r)
    out = ff.ldexp(from_fixed(v), where(rel, d, Fixed.from_raw(np.array(0), _D_FMT)))
    out = where(signbit(y), -out, out)
    nan_y = bits_as_fixed(ay) > _INF_BITS
    nan = ff.flag_or(nan_y, bits_as_fixed(ax) > _INF_BITS)
    return where(nan, quiet_nan(where(nan_y, y, x)), out)


def _atan2_exact_words(y, x, ay, ax, swap, num, den):
    """``_atan2_exact``'s operations with their integer part on int64 words (the same bits):
    the significands, d, the pieces, the division, the shift, t, A, the octant and v as
    words; frexp, the kernel (``FK.one_plus_ratio``) and the conversion as the operations;
    the ldexp by d as an exponent add where its input and result are normal (exact: the
    same binary32 in every mode), ``ff.ldexp`` on the other lanes.  Five int64 buffers
    carry the program (fresh arrays cost page faults: ``_atan_exact_words``)."""
    shape = np.broadcast_shapes(y.shape, x.shape, swap.shape)
    y, x, ay, ax, num, den = _flat(shape, y, x, ay, ax, num, den)
    swap = np.broadcast_to(swap, shape).reshape(-1)
    (mn, en), (md, ed) = ff.frexp(num), ff.frexp(den)
    Mn = mn.bits.astype(_I64)                                 # cast to 23 bits (the low ones)
    Mn &= _I64(_FRAC_MASK)                                    # + 2^23 (< 2^24: no wrap)
    Mn |= _I64(_HIDDEN)
    Md = md.bits.astype(_I64)
    Md &= _I64(_FRAC_MASK)
    Md |= _I64(_HIDDEN)
    d = en.raw.astype(_I64)
    d -= ed.raw
    wrap_words(d, _D_FMT)
    same = d == 0
    near = d == -1
    near &= Mn >= Md
    near |= same                                              # num/den >= 1/2: piece B
    md2 = np.left_shift(Md, ~same)                            # Md 2^-d on B lanes (< 2^25)
    md2 *= near
    D = _pick(near, np.add(Mn, md2), Md)                      # N = Mn - md2, D = Mn + md2 on
    N = Mn                                                    # B lanes, Mn, Md else: |N|,
    N -= md2                                                  # D < 3 2^24, INT27, no wrap
    # D >= 2^23 (no x/0); |N/D| < 2 on every lane (B: |Mn - md2| <= Mn + md2; else Mn/Md):
    # |q| < 2^31, q fits _Q30 (no wrap)
    q = _trunc_div(N, D, _Q30.exp - _SIG27.exp + _SIG27.exp)
    # t: q (B lanes) or q >> nd, nd = min(-d, 40) as 8 bits (shift_right_by's floor: a shift
    # by min(nd, 63)), both cast to 2^-31 (wrapped); 0 for zeros and two infinities
    nd = wrap_words(np.negative(d, out=md2), _D_FMT)
    np.minimum(nd, _ND_CLAMP, out=nd)
    wrap_words(nd, _E8)
    np.minimum(nd, _log_shift_total(_ATAN2_STAGES), out=nd)
    nd *= ~near
    t = np.right_shift(q, nd, out=Md)
    t <<= _I64(_T_FMT.exp - _Q30.exp)
    wrap_words(t, _T_FMT)
    nb, db = num.bits, den.bits
    dinf = db == _INF_BITS
    zero = nb < _INF_BITS
    zero &= dinf
    zero |= nb == 0
    both_inf = nb == _INF_BITS
    both_inf &= dinf
    t *= ~(zero | both_inf)
    # A = off + t (1 + Q) at 2^-59: |t onep| <= 2^62, at 2^-59 <= 2^60, plus pi/4: below
    # 2^61, A fits R_FMT (no wrap), and so does -A
    onep, A = _times_one_plus_q(t, nd, D, FK.R_FMT)
    piece_b = near & ~zero
    piece_b |= both_inf
    tmp = nd
    A += np.multiply(piece_b, _I64(int(_PIO4_R.raw)), out=tmp)
    xneg = x.bits >= _SIGN_BIT
    m = np.negative(swap ^ xneg, out=tmp, dtype=_I64)         # all ones where g = -1
    A ^= m
    A -= m
    A += np.multiply(swap, _I64(int(_PIO2_R.raw)), out=tmp)   # + K: pi/2 (swap), pi (x < 0),
    A += np.multiply(xneg & ~swap, _I64(int(_PI_R.raw)), out=tmp)   # 0
    rel = swap | xneg
    rel |= near
    rel |= zero
    rel |= both_inf
    rel = ~rel
    v = np.multiply(q, onep, out=q)                           # |q onep| < 2^62
    v >>= _I64(_Q30.exp + FK.ONEQ_FMT.exp - FK.R_FMT.exp)
    v = wrap_words(_pick(rel, v, A), FK.R_FMT)                     # r's wrap (|K + g A| < 2^62)
    d *= rel
    # v >= 0.45 or v = 0 where it is used (r = K + g A, or q (1 + Q) with q > 1/2)
    f = from_fixed(_trusted(v, FK.R_FMT)).bits
    out = _ldexp_words(f, d, tmp, A)
    return _finish_sign_nan(out, y.bits, ((ax.bits > _INF_BITS, x.bits),
                                          (ay.bits > _INF_BITS, y.bits)), shape)


def _ldexp_words(f: np.ndarray, n: np.ndarray, e: np.ndarray, w: np.ndarray) -> np.ndarray:
    """The encodings of ``ff.ldexp`` of the finite binary32 encodings ``f`` by the int64
    ``n`` (``_D_FMT`` values): where f and f 2^n are normal, f 2^n is exact -- the same in
    every mode and with flush-to-zero -- and its encoding is f's with n added to the
    exponent field; ``ff.ldexp`` itself on the other lanes.  ``e``, ``w``: int64 scratch."""
    e = np.right_shift(f, f.dtype.type(_FRAC_BITS), out=e)    # sign and exponent field
    e += n
    slow = e < 1
    slow |= e > (_INF_BITS >> _FRAC_BITS) - 1                 # 254: the largest normal
    slow |= f < _HIDDEN                                       # f zero (or subnormal)
    w = np.left_shift(n, _I64(_FRAC_BITS), out=w)
    w += f
    i = np.flatnonzero(slow)
    if i.size:
        w[i] = ff.ldexp(ff.Float(f[i], ff.FLOAT32), _trusted(n[i], _D_FMT)).bits
    return w.astype(f.dtype)


def atan(x, variant: str = "exact") -> ff.Float:
    """atan(x), binary32, every x (atan(+-inf) = +-pi/2); exact: faithful (``_atan_exact``).
    fast: the fast kernel on |x| <= 1 and pi/2 - k(1/x) beyond."""
    check_variant(variant)
    x = as_float32(x)
    if variant == "exact":
        return _atan_exact(x)
    neg = signbit(x)
    big = abs(x) > _ONE
    t = where(big, _ONE / x, x)
    off = where(neg, -_PIO2_HI, _PIO2_HI)
    small = evaluate("atan", "fast", t, ftz="horner")
    return where(big, off - small, small)


def atan2(y, x, variant: str = "exact") -> ff.Float:
    """atan2(y, x) in [-pi, pi], binary32, every y and x (C99 Annex F special values).

    num = min(|x|,|y|), den = max(|x|,|y|); by the octant r = A, pi/2 - A, pi - A or pi/2 + A
    with A = atan(num/den), and the sign of y last.  exact: faithful (``_atan2_exact``).
    fast: t = num/den (0 for two zeros, 1 for two infinities), the fast atan kernel at t."""
    check_variant(variant)
    y, x = as_float32(y), as_float32(x)
    ay, ax = abs(y), abs(x)
    swap = ay > ax
    num, den = where(swap, ax, ay), where(swap, ay, ax)
    if variant == "exact":
        return _atan2_exact(y, x, ay, ax, swap, num, den)
    xneg = signbit(x)
    minus = ff.flag_xor(swap, xneg)
    # num == den: two zeros -> 0, two infinities -> 1 (and finite equal values: 1 anyway);
    # any NaN makes num == den false and the quotient NaN.
    t = where(num == den, where(bits_as_fixed(num) == 0, _ZERO, _ONE), num / den)
    off_hi = where(swap, _PIO2_HI, where(xneg, _PI_HI, _ZERO))
    k = evaluate("atan", "fast", t, ftz="horner")
    r = off_hi + where(minus, -k, k)
    return where(signbit(y), -r, r)


_BIG = float(np.finfo(np.float32).max)
FUNCTIONS = {"atan": atan, "atan2": atan2}
DOMAINS = {"atan": (-_BIG, _BIG), "atan2": (-_BIG, _BIG)}

"""The layout-free float programs: sign operations, comparisons, min/max and
round-to-integral.  ``rint`` runs ``add``/``sub`` (so it gets whichever
program the table in ``programs`` picks for the format) and, for formats too
narrow for its sum, ``convert``."""

from __future__ import annotations

from .. import alu, words
from ..byteplanes import encoding_planes, from_encoding_planes
from ..float_format import FloatFormat
from ..words import Consts
from .common import Unpacked, put_sign, quiet
from .programs import add, convert, sub

__all__ = ["neg", "abs_", "compare", "minmax", "rint"]


def neg(a_bits, fmt):
    K = Consts(len(a_bits))
    X = encoding_planes(a_bits, fmt.nbytes)
    X[-1] = alu.xor(X[-1], K(1 << ((fmt.width - 1) % 8)))
    return from_encoding_planes(X)


def abs_(a_bits, fmt):
    K = Consts(len(a_bits))
    X = encoding_planes(a_bits, fmt.nbytes)
    X[-1] = alu.and_(X[-1], K((1 << ((fmt.width - 1) % 8)) - 1))
    return from_encoding_planes(X)


def _classify(bits, fmt, K, ftz):
    nb = fmt.nbytes
    X = encoding_planes(bits, nb)
    tb = (fmt.width - 1) % 8
    u = Unpacked()
    u.X = X
    u.sf = words.bit_flag(X[-1], tb, K)
    u.mag = X[:-1] + [alu.and_(X[-1], K((1 << tb) - 1))]
    if ftz:
        ef = words.shr_bytes(u.mag, fmt.man_bits, 2, K)
        sub = alu.flag_not(words.any_set(ef, K))
        u.mag = [alu.select(sub, K(0), x) for x in u.mag]
    u.nan = words.less(K.word(fmt.inf_bits, nb), u.mag, K)
    u.zero = alu.flag_not(words.any_set(u.mag, K))
    return u


def _less(A, B, K, strict: bool):
    """Ordered a < b (strict) or a <= b, ignoring NaN; -0 == +0."""
    m_lt = words.less(A.mag, B.mag, K)      # |a| < |b|
    m_gt = words.less(B.mag, A.mag, K)      # |a| > |b|
    both0 = alu.flag_and(A.zero, B.zero)
    # a<b: (a neg, b pos, not both zero) | (both pos, |a|<|b|) | (both neg, |a|>|b|)
    an, bn = A.sf & 1, B.sf & 1
    ap, bp = alu.flag_not(an), alu.flag_not(bn)
    lt = alu.flag_or(alu.flag_and(alu.flag_and(an, bp), alu.flag_not(both0)),
                     alu.flag_or(alu.flag_and(alu.flag_and(ap, bp), m_lt),
                                 alu.flag_and(alu.flag_and(an, bn), m_gt)))
    if strict:
        return lt
    eq = alu.flag_or(both0, alu.flag_and(alu.flag_not(alu.flag_or(m_lt, m_gt)),
                                         alu.flag_not(alu.xor(an, bn) & 1)))
    return alu.flag_or(lt, eq), eq


def compare(a_bits, b_bits, fmt, op, ftz=False):
    """IEEE comparison -> bool array (NaN unordered)."""
    K = Consts(len(a_bits))
    A, B = _classify(a_bits, fmt, K, ftz), _classify(b_bits, fmt, K, ftz)
    unord = alu.flag_or(A.nan, B.nan)
    if op in ("lt", "gt"):
        r = _less(A, B, K, True) if op == "lt" else _less(B, A, K, True)
    else:
        le, eq = _less(A, B, K, False) if op != "ge" else _less(B, A, K, False)
        r = {"le": le, "ge": le, "eq": eq, "ne": alu.flag_not(eq)}[op]
    if op == "ne":
        r = alu.flag_or(r, unord)
    else:
        r = alu.flag_and(r, alu.flag_not(unord))
    return r.astype(bool)


def minmax(a_bits, b_bits, fmt, op, ftz=False):
    """IEEE minNum/maxNum (numpy fmin/fmax), -0 < +0; see floating.minimum."""
    K = Consts(len(a_bits))
    A, B = _classify(a_bits, fmt, K, ftz), _classify(b_bits, fmt, K, ftz)
    Xa = put_sign(A.mag, A.sf, fmt, K) if ftz else A.X
    Xb = put_sign(B.mag, B.sf, fmt, K) if ftz else B.X
    lt_ab = _less(A, B, K, True)
    lt_ba = _less(B, A, K, True)
    # signed zeros: -0 < +0
    zz = alu.flag_and(A.zero, B.zero)
    lt_ab = alu.flag_or(lt_ab, alu.flag_and(zz, alu.flag_and(A.sf, alu.flag_not(B.sf))))
    lt_ba = alu.flag_or(lt_ba, alu.flag_and(zz, alu.flag_and(B.sf, alu.flag_not(A.sf))))
    pick_b = lt_ba if op == "min" else lt_ab
    out = words.select_changed(pick_b, Xb, Xa)
    out = words.select_changed(alu.flag_and(A.nan, alu.flag_not(B.nan)), Xb, out)
    out = words.select_changed(alu.flag_and(B.nan, alu.flag_not(A.nan)), Xa, out)
    out = words.select_changed(alu.flag_and(A.nan, B.nan), quiet(Xa, fmt, K), out)
    return from_encoding_planes(out)


def rint(a_bits, fmt, mode, ftz=False):
    """Round to integral in ``mode``: t = (x + c) - c with c = copysign(2**(p-1), x),
    the add rounded in ``mode`` (ulp 1 there), the subtract exact; the sign of x
    is OR-ed back (zero results keep it).  |x| >= 2**(p-1) and inf: x; NaN: quieted.
    Formats too narrow for the sum (x + c can reach 2**p, so 2**p must be finite: not so
    when bias + p >= the all-ones exponent, as in float<2,3>, float<3,4>, ...) convert to ``_rint_format(fmt)`` (same significand, exponent range
    wide enough), round there and convert back: exact, except that an integral value
    above the largest finite number overflows as in any rounding (to +-inf)."""
    if fmt.bias + fmt.precision >= fmt.exp_mask:
        wide = _rint_format(fmt)
        w = rint(convert(a_bits, fmt, wide, mode, ftz), wide, mode, ftz)
        return convert(w, wide, fmt, mode, ftz)
    K = Consts(len(a_bits))
    nb = fmt.nbytes
    A = _classify(a_bits, fmt, K, ftz)
    X = put_sign(A.mag, A.sf, fmt, K) if ftz else A.X
    x = from_encoding_planes(X)
    cw = (fmt.bias + fmt.precision - 1) << fmt.man_bits
    C = put_sign(K.word(cw, nb), A.sf, fmt, K)
    c = from_encoding_planes(C)
    t = sub(add(x, c, fmt, mode, ftz), c, fmt, mode, ftz)
    T = encoding_planes(t, nb)
    T[-1] = alu.and_(T[-1], K((1 << ((fmt.width - 1) % 8)) - 1))
    T = put_sign(T, A.sf, fmt, K)
    big = alu.flag_not(words.less(A.mag, K.word(cw, nb), K))
    big = alu.flag_and(big, alu.flag_not(A.nan))
    out = words.select_changed(big, X, T)
    out = words.select_changed(A.nan, quiet(X, fmt, K), out)
    return from_encoding_planes(out)


def _rint_format(fmt: FloatFormat) -> FloatFormat:
    """The format ``rint`` rounds a too-narrow ``fmt`` in: same fraction bits, the fewest
    exponent bits (more than fmt's) whose range holds 2**p as a finite number."""
    e = fmt.exp_bits + 1
    while (1 << (e - 1)) - 1 + fmt.precision >= (1 << e) - 1:
        e += 1
    return FloatFormat(e, fmt.man_bits)

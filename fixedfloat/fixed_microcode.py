"""The microcode engine for fixed point: every op a program of ALU micro-ops.

Same signatures and results as ``fixed_fast`` (raw integer arrays in, raw
integers of the chosen result format out), computed from byte planes with
``fixedfloat.words`` so that every cycle is charged from the cost table.
The programs depend only on formats and modes, never on lane values.

Ring operations (+, -, *, negation) compute only the bytes the result format
keeps: modulo ``256**n`` arithmetic gives the low bytes exactly, so a 16-bit
add into a 16-bit destination touches two bytes (7 cycles, Table 2).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from . import alu
from . import rounding as R
from . import words as W
from .fixed_format import FixedFormat, bits_for
from .byteplanes import from_planes
from .fixed_fast import to_raw

Word = W.Word


class Exact:
    """What a program knows about a word's value: raw range at an exponent."""

    __slots__ = ("lo", "hi", "exp")

    def __init__(self, lo: int, hi: int, exp: int):
        self.lo, self.hi, self.exp = lo, hi, exp

    @classmethod
    def of(cls, f: FixedFormat) -> "Exact":
        return cls(f.min_raw, f.max_raw, f.exp)

    @classmethod
    def modular(cls, nbytes: int, exp: int) -> "Exact":
        """Nothing known but the bytes (a value computed modulo 256**n)."""
        return cls(-(1 << (8 * nbytes - 1)), (1 << (8 * nbytes - 1)) - 1, exp)

    @property
    def signed(self) -> bool:
        return self.lo < 0

    @property
    def nbytes(self) -> int:
        return (bits_for(self.lo, self.hi, self.signed) + 7) // 8


def load(raw: np.ndarray, f: FixedFormat) -> Word:
    return W.load(raw, f.nbytes, f.signed)


def store(w: Word, f: FixedFormat) -> np.ndarray:
    v = from_planes(w.b, f.signed)
    return v if v.dtype == np.int64 else to_raw(v, f)


def _nbytes_for(out: FixedFormat, exp: int) -> int:
    """Bytes of a value at exponent ``exp`` reaching up to ``out``'s top bit."""
    return max(1, (out.size + max(exp - out.exp, 0) + 7) // 8)


def _wrap_top(w: Word, out: FixedFormat, k: W.Consts) -> Word:
    """Keep ``out.size`` bits: re-extend the top byte from bit ``size - 1``."""
    w = W.extend(w, out.nbytes, k)
    r = out.size % 8
    if r:
        top = w.b[-1]
        if out.signed:
            t = alu.funnel(top, k(0), r)                    # top << (8 - r)
            top = alu.funnel(alu.sign(t), t, 8 - r)         # arithmetic >> (8 - r)
        else:
            top = alu.and_(top, k((1 << r) - 1))
        w = Word(w.b[:-1] + [top], out.signed)
    return Word(w.b, out.signed)


def _round_increment(x: Word, s: int, floor_lsb: np.ndarray, signed: bool, mode: str,
                     k: W.Consts) -> np.ndarray | None:
    """The flag that rounds ``floor(x / 2**s)`` to ``mode`` (None: never):
    ``rounding.micro_increment`` in floor form, from the round bit (bit s-1)
    and the sticky of the bits below it."""
    if not R.may_increment(mode, floor=True):
        return None
    if R.needs_random(mode):
        return R.micro_increment(mode, R.RoundSticky(None, None, residual=_residual7(x, s, k)),
                                 None, None, floor=True)
    lanes = x.lanes
    g = alu.flag_from(W.shr(x, s - 1, 1, k).b[0])                  # guard: bit s-1
    # sticky: bits below it
    sticky = W.low_nonzero(x, s - 1, k) if s > 1 else alu.flag_const(0, lanes)
    neg = W.negative(x) if signed else alu.flag_const(0, lanes)
    return R.micro_increment(mode, R.RoundSticky(g, sticky), neg, lambda: alu.flag_from(floor_lsb),
                             floor=True)


def _residual7(x: Word, s: int, k: W.Consts) -> np.ndarray:
    """RO7 of the dropped bits s-1..0 of ``x`` as a byte (``rounding.residual7``):
    bits s-1..s-6 on bits 6..1, bit 0 set iff any of bits s-7..0 is."""
    if s <= 7:                           # no bit below the sixth: the bits themselves
        return alu.and_(W.shl(Word(x.b, False), 7 - s, 1, k).b[0], k(0x7F))
    xe = W.extend(x, max(x.nbytes, (s + 7) // 8 + 1), k)     # dropped bits may lie in the extension
    j = alu.and_(W.shr(xe, s - 7, 1, k).b[0], k(0x7E))
    return alu.or_masked(W.low_nonzero(xe, s - 6, k), j, k(1))


@lru_cache(maxsize=4096)
def _cast_plan(lo: int, hi: int, exp: int, out: FixedFormat, rounding: str, overflow: str):
    """Format-only part of ``cast_word``: (right shift, raw range after it,
    bytes to compute)."""
    s = exp - out.exp
    if s <= 0:
        lo, hi = lo << -s, hi << -s
    else:
        lo, hi = lo >> s, (hi >> s) + R.may_increment(rounding, floor=True)
    nb = (bits_for(lo, hi, lo < 0) + 7) // 8
    if overflow == "wrap":
        nb = min(nb, out.nbytes)
    return s, lo, hi, nb


def cast_word(x: Word, xe: Exact, out: FixedFormat, rounding: str, overflow: str,
              k: W.Consts) -> Word:
    """The value of ``x`` (known range ``xe``) in format ``out``."""
    s, lo, hi, nb = _cast_plan(xe.lo, xe.hi, xe.exp, out, rounding, overflow)
    if s <= 0:
        v = Word(W.shl(Word(x.b, xe.signed), -s, nb, k).b, lo < 0)
    else:
        v = W.shr(Word(x.b, xe.signed), s, nb, k)
        inc = _round_increment(Word(x.b, xe.signed), s, v.b[0], xe.signed, rounding, k)
        if inc is not None:
            v = W.add_flag(v, inc, k)
        v = Word(v.b, lo < 0)
    if out.min_raw <= lo and hi <= out.max_raw and v.nbytes >= 1:
        return Word(W.extend(v, out.nbytes, k).b, out.signed)
    if overflow == "wrap":
        return _wrap_top(v, out, k)
    nb = v.nbytes + 1
    kept = W.extend(v, out.nbytes, k)
    result = kept
    if hi > out.max_raw:
        over = W.negative(W.sub(W.const_word(out.max_raw, nb, k), v, nb, k))
        result = W.select(over, W.const_word(out.max_raw, out.nbytes, k), result, out.nbytes, k)
    if lo < out.min_raw:
        under = W.negative(W.sub(v, W.const_word(out.min_raw, nb, k), nb, k))
        result = W.select(under, W.const_word(out.min_raw, out.nbytes, k), result, out.nbytes, k)
    return Word(result.b, out.signed)


# ---------------------------------------------------------------- operations

def cast(a, fa: FixedFormat, out: FixedFormat, rounding: str, overflow: str):
    k = W.Consts(a.shape[0])
    return store(cast_word(load(a, fa), Exact.of(fa), out, rounding, overflow, k), out)


@lru_cache(maxsize=4096)
def _add_plan(fa: FixedFormat, fb: FixedFormat, out: FixedFormat, sign: int):
    """Format-only decisions of ``add``: (operand shifts, bytes computed, what
    is known of the sum).  Cached: they depend on nothing but the formats."""
    e = max(fa.exp, fb.exp)
    sa, sb = e - fa.exp, e - fb.exp
    if sign > 0:
        lo, hi = (fa.min_raw << sa) + (fb.min_raw << sb), (fa.max_raw << sa) + (fb.max_raw << sb)
    else:
        lo, hi = (fa.min_raw << sa) - (fb.max_raw << sb), (fa.max_raw << sa) - (fb.min_raw << sb)
    exact = Exact(lo, hi, e)
    nb = min(exact.nbytes, _nbytes_for(out, e))
    if nb < exact.nbytes:
        exact = Exact.modular(nb, e)
    # the final cast_word runs no micro-op and keeps the low bytes when no shift is
    # needed, the range fits ``out`` and no byte has to be added on the way
    s, clo, chi, cnb = _cast_plan(exact.lo, exact.hi, exact.exp, out, "down", "wrap")
    trivial = (s == 0 and out.min_raw <= clo and chi <= out.max_raw
               and out.nbytes <= cnb <= nb)
    return sa, sb, nb, exact, trivial


def add(a, fa, b, fb, out, sign=1):
    k = W.Consts(a.shape[0])
    sa, sb, nb, exact, trivial = _add_plan(fa, fb, out, sign)
    x = W.shl(load(a, fa), sa, nb, k)
    y = W.shl(load(b, fb), sb, nb, k)
    z = (W.add if sign > 0 else W.sub)(x, y, nb, k, signed=exact.signed)
    if trivial:
        return store(Word(z.b[:out.nbytes], out.signed), out)
    return store(cast_word(z, exact, out, "down", "wrap", k), out)


def neg(a, fa, out):
    zero = np.zeros_like(a)
    return add(zero, FixedFormat(1, fa.exp, False), a, fa, out, sign=-1)


def absolute(a, fa, out):
    k = W.Consts(a.shape[0])
    x = load(a, fa)
    if fa.signed:
        x = W.cond_neg(x, W.negative(x), fa.nbytes, k)
    exact = Exact(0, max(fa.max_raw, -fa.min_raw), fa.exp)
    return store(cast_word(Word(x.b, False), exact, out, "down", "wrap", k), out)


def mul(a, fa, b, fb, out):
    k = W.Consts(a.shape[0])
    e = fa.exp + fb.exp
    corners = [x * y for x in (fa.min_raw, fa.max_raw) for y in (fb.min_raw, fb.max_raw)]
    exact = Exact(min(corners), max(corners), e)
    nb = min(exact.nbytes, _nbytes_for(out, e))
    if nb < exact.nbytes:
        exact = Exact.modular(nb, e)
    z = W.mul(load(a, fa), load(b, fb), nb, k)
    return store(cast_word(Word(z.b, exact.signed), exact, out, "down", "wrap", k), out)


def _magnitude(x: Word, signed: bool, k: W.Consts) -> tuple[Word, np.ndarray | None]:
    """(|x| as an unsigned word of the same bytes, the sign flag or None)."""
    if not signed:
        return Word(x.b, False), None
    s = W.negative(x)
    return Word(W.cond_neg(x, s, x.nbytes, k).b, False), s


def div(a, fa, b, fb, out):
    k = W.Consts(a.shape[0])
    s = out.exp - fa.exp + fb.exp
    A, sa = _magnitude(load(a, fa), fa.signed, k)
    B, sb = _magnitude(load(b, fb), fb.signed, k)
    if s >= 0:
        num = W.shl(A, s, (fa.size + s + 7) // 8, k)
        den = B
    else:
        num = A
        den = W.shl(B, -s, (fb.size - s + 7) // 8, k)
    num, den = Word(num.b, False), Word(den.b, False)
    q, _ = W.udivmod(num, den, k)
    qmax = (1 << (8 * q.nbytes)) - 1
    if sa is not None or sb is not None:
        sign = sa if sb is None else (sb if sa is None else alu.flag_or(
            alu.flag_and(sa, alu.flag_not(sb)), alu.flag_and(sb, alu.flag_not(sa))))
        nb = max(q.nbytes, out.nbytes)
        q = W.cond_neg(q, sign, nb, k)
        qe = Exact.modular(nb, out.exp)
    else:
        qe = Exact(0, qmax, out.exp)
    res = cast_word(q, qe, out, "down", "wrap", k)
    natural = (sa is None and sb is None and not out.signed and num.nbytes <= den.nbytes
               and 8 * q.nbytes >= out.size)
    if not natural:
        zero = alu.flag_not(W.nonzero(den, k))
        if sa is None:
            sat = W.const_word(out.max_raw, out.nbytes, k)
        else:
            sat = W.select(sa, W.const_word(out.min_raw, out.nbytes, k),
                           W.const_word(out.max_raw, out.nbytes, k), out.nbytes, k)
        res = W.select(zero, sat, res, out.nbytes, k)
    return store(res, out)


def mod(a, fa, b, fb, out):
    k = W.Consts(a.shape[0])
    e = max(fa.exp, fb.exp)
    nbx = (fa.size + e - fa.exp + 7) // 8
    nby = (fb.size + e - fb.exp + 7) // 8
    x = W.shl(load(a, fa), e - fa.exp, nbx, k)
    y = W.shl(load(b, fb), e - fb.exp, nby, k)
    X, sx = _magnitude(x, fa.signed, k)
    Y, sy = _magnitude(y, fb.signed, k)
    _, r = W.udivmod(X, Y, k, want_remainder=True)
    r = Word(r.b, False)
    if sx is not None or sy is not None:
        differ = sx if sy is None else (sy if sx is None else alu.flag_or(
            alu.flag_and(sx, alu.flag_not(sy)), alu.flag_and(sy, alu.flag_not(sx))))
        fix = alu.flag_and(differ, W.nonzero(r, k))
        r = Word(W.select(fix, W.sub(Y, r, nby, k, signed=False), r, nby, k).b, False)
        if sy is not None:
            r = W.cond_neg(r, sy, nby + 1, k)
    re = Exact(min(0, fb.min_raw << (e - fb.exp)), max(0, fb.max_raw << (e - fb.exp)), e)
    res = cast_word(Word(r.b, re.signed), re, out, "down", "wrap", k)
    zero = alu.flag_not(W.nonzero(Y, k))
    res = W.select(zero, W.const_word(0, out.nbytes, k), res, out.nbytes, k)
    return store(res, out)


def sqrt(a, fa, out):
    alu.sqrt_setup()
    k = W.Consts(a.shape[0])
    x = load(a, fa)
    if fa.signed:
        x = W.select(W.negative(x), W.const_word(0, fa.nbytes, k), x, fa.nbytes, k)
    sh = 2 * out.exp - fa.exp
    nb = (fa.size + sh + 7) // 8
    x = Word(W.shl(Word(x.b, fa.signed), sh, nb, k).b, False)
    r = W.usqrt(x, k)
    return store(W.extend(r, out.nbytes, k), out)


def _difference(a, fa, b, fb, k):
    e = max(fa.exp, fb.exp)
    sa, sb = e - fa.exp, e - fb.exp
    lo = (fa.min_raw << sa) - (fb.max_raw << sb)
    hi = (fa.max_raw << sa) - (fb.min_raw << sb)
    nb = (bits_for(lo, hi, True) + 7) // 8
    x = W.shl(load(a, fa), sa, nb, k)
    y = W.shl(load(b, fb), sb, nb, k)
    return W.sub(x, y, nb, k), x, y, e


def compare(a, fa, b, fb):
    """Sign of ``a - b`` as int8: the borrow chain of one exact subtract."""
    k = W.Consts(a.shape[0])
    d, _, _, _ = _difference(a, fa, b, fb, k)
    lt = W.negative(d)
    nz = W.nonzero(d, k)
    return nz.astype(np.int8) - 2 * lt.astype(np.int8)


def minmax(a, fa, b, fb, out, take_max):
    k = W.Consts(a.shape[0])
    d, _, _, e = _difference(a, fa, b, fb, k)
    lt = W.negative(d)                                  # a < b
    pick_b = lt if take_max else alu.flag_not(lt)       # max: b where a < b
    lo = min(fa.min_raw << (e - fa.exp), fb.min_raw << (e - fb.exp))
    hi = max(fa.max_raw << (e - fa.exp), fb.max_raw << (e - fb.exp))
    exact = Exact(lo, hi, e)
    x = W.shl(load(a, fa), e - fa.exp, exact.nbytes, k)
    y = W.shl(load(b, fb), e - fb.exp, exact.nbytes, k)
    if not take_max:
        pick_b = alu.flag_and(pick_b, W.nonzero(d, k))  # min: b where a > b
    z = W.select(pick_b, y, x, exact.nbytes, k)
    return store(cast_word(Word(z.b, exact.signed), exact, out, "down", "wrap", k), out)


def shift(a, fa, n, left):
    k = W.Consts(a.shape[0])
    x = load(a, fa)
    if left:
        y = W.shl(x, n, fa.nbytes, k)
        return store(_wrap_top(y, fa, k), fa)
    return store(W.shr(x, n, fa.nbytes, k), fa)

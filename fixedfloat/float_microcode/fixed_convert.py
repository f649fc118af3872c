"""The conversion programs between Float and Fixed, and ldexp / frexp, on the
PE (the microcode half of ``fixedfloat.float_convert``, which states the
operations' contracts and holds the fast engine).

Generic over formats, written with ``fixedfloat.words`` Words: unpack
(sign, exponent field, significand with the hidden bit), normalise by masked
leading-zero steps, shift by a per-lane amount in masked power-of-two steps
collecting a sticky, round with ``rounding.micro_increment`` on the round and
sticky bits kept below the integer (``_guard(mode)`` bits: 2, or 7 for
"stochastic", whose RO7 byte is the low seven), pack with the overflow choice
of ``rounding.micro_overflow_to_inf``.  No Python control flow depends on lane
values.
"""

from __future__ import annotations

import numpy as np

from .. import alu
from .. import rounding as R
from .. import words as W
from ..fixed_format import FixedFormat
from ..float_format import FloatFormat

__all__ = ["to_fixed", "from_fixed", "ldexp", "frexp"]

U64 = np.uint64
I64 = np.int64


def _and_const(w: W.Word, mask: int, k: W.Consts) -> W.Word:
    out = []
    for i, x in enumerate(w.b):
        mb = (mask >> (8 * i)) & 0xFF
        out.append(x if mb == 0xFF else (k(0) if mb == 0 else alu.and_(x, k(mb))))
    return W.Word(out, False)


def _word_bit(w: W.Word, j: int, k: W.Consts) -> np.ndarray:
    return W.bit_flag(w.b[j // 8], j % 8, k)


def _slt(a: W.Word, value: int, k: W.Consts) -> np.ndarray:
    """Flag: signed word ``a < value`` (constant): compare with the sign bits
    flipped (offset binary turns the signed order into the unsigned one)."""
    n = a.nbytes
    top = 1 << (8 * n - 1)
    flip = W.Word(a.b[:-1] + [alu.xor(a.b[-1], k(0x80))], False)
    v = (value + top) & ((1 << (8 * n)) - 1)
    return W.less_unsigned(flip, W.const_word(v, n, k, False), k)


def _is_zero(w: W.Word, k: W.Consts) -> np.ndarray:
    return alu.flag_not(W.nonzero(w, k))


def _or_flag_bit(w: W.Word, flag: np.ndarray, j: int, k: W.Consts) -> W.Word:
    """Set bit j of ``w`` where ``flag``."""
    b = list(w.b)
    b[j // 8] = alu.or_(b[j // 8], alu.select(flag, k(1 << (j % 8)), k(0)))
    return W.Word(b, w.signed)


def _shr_sticky(w: W.Word, amt: np.ndarray, max_amt: int, k: W.Consts):
    """Logical ``w >> amt`` for a per-lane byte ``0 <= amt <= max_amt``, by
    masked power-of-two steps; returns (word, sticky flag of the bits lost)."""
    n = w.nbytes
    sticky = alu.flag_const(0, w.lanes)
    j = 0
    while (1 << j) <= max_amt:
        s = 1 << j
        f = W.bit_flag(amt, j, k)
        lost = W.low_nonzero(w, min(s, 8 * n), k)
        sticky = alu.flag_or(sticky, alu.flag_and(f, lost))
        w = W.select(f, W.shr(W.Word(w.b, False), s, n, k), w, n, k)
        j += 1
    return W.Word(w.b, False), sticky


def _normalise(w: W.Word, e: W.Word, k: W.Consts, max_lz: int):
    """Shift ``w`` left until its top bit is set (at most ``max_lz`` places,
    masked steps) and subtract the shift from the signed word ``e``."""
    n = w.nbytes
    steps = []
    s = 1
    while s <= max_lz:
        steps.append(s)
        s <<= 1
    for s in reversed(steps):
        q, r = divmod(s, 8)
        top = list(w.b[n - q:]) if q else []
        if r:
            top.append(alu.and_(w.b[n - 1 - q], k((0xFF << (8 - r)) & 0xFF)))
        f = _is_zero(W.Word(top, False), k)
        w = W.select(f, W.shl(w, s, n, k), w, n, k)
        e = W.select(f, W.sub(e, W.const_word(s, e.nbytes, k), e.nbytes, k), e, e.nbytes, k)
    return W.Word(w.b, False), e


def _guard(mode) -> int:
    """Bits below the integer the conversion programs keep exact: the round
    bit and ``rounding.exact_bits(mode) - 1`` more, over a sticky bit."""
    return 1 + R.exact_bits(mode)


def _round_word(T: W.Word, extra_sticky, sf, mode, nbytes, k):
    """``T`` holds the magnitude times ``2**g`` (``g = _guard(mode)``: bit g-1
    the round bit, bits below exact, ``extra_sticky`` a flag for anything
    below T); return it rounded to an integer in ``mode`` (``sf``: the value's
    sign) as ``nbytes`` bytes."""
    g = _guard(mode)
    if R.needs_random(mode):       # the rule reads the RO7 byte: bits 6..0, sticky jammed
        j = alu.and_(T.b[0], k(0x7F))
        j = j if extra_sticky is None else alu.or_masked(extra_sticky, j, k(1))
        inc = R.micro_increment(mode, R.RoundSticky(None, None, residual=j), sf, None)
    else:
        lsb = _word_bit(T, g, k)
        rnd = _word_bit(T, g - 1, k)
        stk = _word_bit(T, 0, k)
        if extra_sticky is not None:
            stk = alu.flag_or(stk, extra_sticky)
        # the conversion programs form rnd | stk whenever the rule looks below the round
        # bit (kept though half_even / half_up do not use it: it is in their cycle counts)
        inexact = alu.flag_or(rnd, stk) if R.reads_sticky(mode) else None
        inc = R.micro_increment(mode, R.RoundSticky(rnd, stk, inexact), sf, lsb)
        if inc is False:
            inc = alu.flag_const(0, T.lanes)
    return W.add_flag(W.shr(W.Word(T.b, False), g, nbytes, k), inc, k)


def _to_inf_flag(sf, mode, lanes):
    """``rounding.micro_overflow_to_inf`` as a flag (a constant one loaded)."""
    to_inf = R.micro_overflow_to_inf(mode, sf)
    return alu.flag_const(int(to_inf), lanes) if isinstance(to_inf, bool) else to_inf


def _pack(sf, eb: W.Word, Mn: W.Word, fmt: FloatFormat, mode: str, ftz: bool, k: W.Consts):
    """Encoding of ``(-1)**sf * 0.Mn * 2**(eb - bias + 1)`` rounded in ``mode``:
    ``Mn`` an unsigned word with its top bit set (nonzero values), ``eb`` a
    2-byte signed biased exponent of that top bit (any value).  Subnormal
    results are denormalised with a sticky shift (``ftz``: flushed instead);
    overflow gives inf or the largest finite number by mode."""
    p, m, nf, g = fmt.precision, fmt.man_bits, fmt.nbytes, _guard(mode)
    pad = max(0, (p + g - 8 * Mn.nbytes + 7) // 8)
    Mn = W.Word([k(0)] * pad + list(Mn.b), False)
    B = Mn.nbytes
    lanes = Mn.lanes
    lt1 = _slt(eb, 1, k)
    extra = None
    if not ftz:
        # d = clamp(1 - eb, 0, p + g): the denormalising shift
        d = W.sub(W.const_word(1, 2, k), eb, 2, k)
        big = alu.flag_not(_slt(d, p + g + 1, k))
        amt = alu.select(big, k(p + g), d.b[0])
        amt = alu.select(lt1, amt, k(0))
        Mn, extra = _shr_sticky(Mn, amt, p + g, k)
    # constant shift to p significand bits + g guard bits (a sticky below)
    c = 8 * B - p - g
    lost = W.low_nonzero(Mn, c, k) if c > 0 else None
    if lost is not None:
        extra = lost if extra is None else alu.flag_or(extra, lost)
    T = W.shr(Mn, c, (p + g + 7) // 8 + 1, k) if c > 0 else Mn
    rounded = _round_word(T, extra, sf, mode, nf, k)                    # <= 2**p
    # biased exponent field base: clamp(eb, 1, exp_mask) (ftz: no lower clamp)
    e = eb
    if not ftz:
        e = W.select(lt1, W.const_word(1, 2, k), e, 2, k)
    e_over = alu.flag_not(_slt(e, fmt.exp_mask, k))
    e = W.select(e_over, W.const_word(fmt.exp_mask, 2, k), e, 2, k)
    base = W.shl(W.sub(e, W.const_word(1, 2, k), 2, k), m, nf, k)
    enc = W.add(base, rounded, nf, k, signed=False)
    over = alu.flag_not(W.less_unsigned(enc, W.const_word(fmt.inf_bits, nf, k), k))
    lim = W.select(_to_inf_flag(sf, mode, lanes), W.const_word(fmt.inf_bits, nf, k),
                   W.const_word(fmt.max_bits, nf, k), nf, k)
    enc = W.select(over, lim, enc, nf, k)
    if ftz:
        carry = _word_bit(rounded, p, k)
        eq0 = _is_zero(eb, k)
        tiny = alu.flag_and(lt1, alu.flag_not(alu.flag_and(eq0, carry)))
        enc = W.select(tiny, W.const_word(0, nf, k), enc, nf, k)
    return _or_flag_bit(W.Word(enc.b, False), sf, fmt.width - 1, k)


def _unpack(bits: np.ndarray, fmt: FloatFormat, ftz: bool, k: W.Consts):
    """(sign flag, ef word (2 bytes, unsigned), significand word with the hidden
    bit, zero flag, inf flag, nan flag) of encodings in pixel memory."""
    m, nf = fmt.man_bits, fmt.nbytes
    X = W.load(bits.astype(U64), nf, False)
    sf = _word_bit(X, fmt.width - 1, k)
    ef = _and_const(W.shr(X, m, 2, k), fmt.exp_mask, k)
    frac = _and_const(X, (1 << m) - 1, k)
    ef0 = _is_zero(ef, k)
    if ftz:
        frac = W.select(ef0, W.const_word(0, nf, k), frac, nf, k)
    fz = _is_zero(frac, k)
    allones = alu.flag_not(W.less_unsigned(ef, W.const_word(fmt.exp_mask, 2, k), k))
    nan = alu.flag_and(allones, alu.flag_not(fz))
    inf = alu.flag_and(allones, fz)
    zero = alu.flag_and(ef0, fz)
    sig = _or_flag_bit(frac, alu.flag_not(ef0), m, k)
    return X, sf, ef, ef0, sig, zero, inf, nan


def _normalised(fmt, ef, ef0, sig, ftz, k):
    """(Mn, eb): the significand at the top of ``ceil(p/8)`` bytes and the
    biased exponent of its top bit (below 1 for subnormals)."""
    p = fmt.precision
    B = (p + 7) // 8
    Mn = W.shl(W.Word(sig.b, False), 8 * B - p, B, k)
    eb = W.select(ef0, W.const_word(1, 2, k), W.Word(ef.b, True), 2, k)
    if not ftz:
        Mn, eb = _normalise(Mn, eb, k, p - 1)
    return Mn, eb


def to_fixed(bits, src: FloatFormat, out: FixedFormat, mode, overflow, ftz):
    k = W.Consts(len(bits))
    p, size = src.precision, out.size
    X, sf, ef, ef0, sig, zero, inf, nan = _unpack(bits, src, ftz, k)
    ef1 = W.select(ef0, W.const_word(1, 2, k), W.Word(ef.b, True), 2, k)
    # value * 2**g = sig * 2**(t+g), t = ef1 - bias - m + exp; X0 = sig << (size+g),
    # so shift X0 right by r = size - t, clamped to [0, size + p + g]
    g = _guard(mode)
    Lsh = size + g
    C = size - (out.exp - src.bias - src.man_bits)
    C = max(min(C, 1 << 14), -(1 << 14))
    r = W.sub(W.const_word(C, 2, k), ef1, 2, k)
    rmax = size + p + g
    rneg = _slt(r, 0, k)
    rbig = alu.flag_not(_slt(r, rmax + 1, k))
    amt = alu.select(rbig, k(rmax), r.b[0])
    amt = alu.select(rneg, k(0), amt)
    NB = (Lsh + p + 7) // 8
    X0 = W.shl(W.Word(sig.b, False), Lsh, NB, k)
    T, sticky = _shr_sticky(X0, amt, rmax, k)
    NQ = (p + size + 1 + 7) // 8
    mag = _round_word(T, sticky, sf, mode, NQ, k)
    no = out.nbytes
    raw = W.cond_neg(mag, sf, max(no, 1), k)
    rb = list(raw.b[:no])
    rr = size % 8
    if rr:
        top = rb[-1]
        if out.signed:
            x = alu.funnel(top, k(0), rr)
            rb[-1] = alu.funnel(alu.sign(x), x, 8 - rr)
        else:
            rb[-1] = alu.and_(top, k((1 << rr) - 1))
    raw = W.Word(rb, out.signed)
    sat = W.select(sf, W.const_word(out.min_raw, no, k), W.const_word(out.max_raw, no, k), no, k)
    if overflow == "saturate":
        lim = W.select(sf, W.const_word(-out.min_raw, NQ, k, False),
                       W.const_word(out.max_raw, NQ, k, False), NQ, k)
        raw = W.select(W.less_unsigned(lim, mag, k), sat, raw, no, k)
    raw = W.select(inf, sat, raw, no, k)
    raw = W.select(nan, W.const_word(0, no, k), raw, no, k)
    return W.value(W.Word(raw.b, out.signed))


def from_fixed(raw, src: FixedFormat, dst: FloatFormat, mode, ftz):
    k = W.Consts(len(raw))
    n = src.nbytes
    w = W.load(raw, n, src.signed)
    if src.signed:
        sf = W.negative(w)
        mag = W.cond_neg(w, sf, n, k)
    else:
        sf = alu.flag_const(0, len(raw))
        mag = w
    mag = W.Word(mag.b, False)
    zero = _is_zero(mag, k)
    C = 8 * n - 1 - src.exp + dst.bias
    C = max(min(C, 1 << 14), -(1 << 14))
    Mn, eb = _normalise(mag, W.const_word(C, 2, k), k, 8 * n - 1)
    enc = _pack(sf, eb, Mn, dst, mode, ftz, k)
    enc = W.select(zero, W.const_word(0, dst.nbytes, k), enc, dst.nbytes, k)
    return W.value(W.Word(enc.b, False)).astype(U64)


def _special_result(X, enc, zero, inf, nan, sf, fmt, ftz, k):
    nf = fmt.nbytes
    keep = X
    if ftz:      # a flushed subnormal reads as a signed zero
        keep = W.select(zero, _or_flag_bit(W.const_word(0, nf, k), sf, fmt.width - 1, k), X, nf, k)
    enc = W.select(alu.flag_or(zero, inf), keep, enc, nf, k)
    qn = _or_flag_bit(X, alu.flag_const(1, X.lanes), fmt.man_bits - 1, k)
    return W.select(nan, qn, enc, nf, k)


def ldexp(bits, n, nfmt: FixedFormat, fmt: FloatFormat, mode, ftz):
    k = W.Consts(len(bits))
    X, sf, ef, ef0, sig, zero, inf, nan = _unpack(bits, fmt, ftz, k)
    Mn, eb = _normalised(fmt, ef, ef0, sig, ftz, k)
    nw = W.extend(W.load(n, nfmt.nbytes, nfmt.signed), 2, k)
    eb = W.add(eb, nw, 2, k)
    enc = _pack(sf, eb, Mn, fmt, mode, ftz, k)
    enc = _special_result(X, enc, zero, inf, nan, sf, fmt, ftz, k)
    return W.value(W.Word(enc.b, False)).astype(U64)


def frexp(bits, fmt: FloatFormat, mode, ftz):
    k = W.Consts(len(bits))
    nf, p, m = fmt.nbytes, fmt.precision, fmt.man_bits
    X, sf, ef, ef0, sig, zero, inf, nan = _unpack(bits, fmt, ftz, k)
    Mn, eb = _normalised(fmt, ef, ef0, sig, ftz, k)
    if fmt.bias >= 2:        # 0.5 is normal: exponent field bias - 1, no rounding
        s = W.shr(Mn, 8 * Mn.nbytes - p, nf, k)                # p bits, hidden bit set
        enc = W.add(s, W.const_word((fmt.bias - 2) << m, nf, k), nf, k, signed=False)
        enc = _or_flag_bit(W.Word(enc.b, False), sf, fmt.width - 1, k)
    else:
        enc = _pack(sf, W.const_word(fmt.bias - 1, 2, k), Mn, fmt, mode, ftz, k)
    enc = _special_result(X, enc, zero, inf, nan, sf, fmt, ftz, k)
    e = W.sub(eb, W.const_word(fmt.bias - 1, 2, k), 2, k)
    special = alu.flag_or(alu.flag_or(zero, inf), nan)
    e = W.select(special, W.const_word(0, 2, k), e, 2, k)
    return (W.value(W.Word(enc.b, False)).astype(U64),
            W.value(W.Word(e.b, True)).astype(I64))

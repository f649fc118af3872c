"""The generic float programs: any precision and exponent width.

They run every format the byte-layout programs do not take (binary64, any
with p > 24 and p % 8 != 0, any with p % 8 != 0 and more than 8 exponent
bits; mul and div of any with more than 8 exponent bits: the table in
``programs``) and every conversion between float formats.  Same ideas as the
byte-layout programs, with funnel shifts, a significand of ``W =
ceil((p+2+e)/8)`` bytes and a guard field of ``8W - p >= e + 2`` bits (e =
``rounding.exact_bits(mode)``: 1, or 6 for "stochastic"):

* add/sub: order the operands by magnitude (one compare over the encodings),
  align the smaller by a variable right shift done in masked power-of-two
  steps collecting a sticky byte, add or subtract (complement + carry-in),
  renormalise (1-bit right on carry; leading-zero steps left, each capped so
  the exponent stays >= 1, which makes subnormal results exact), round, pack.
* mul: schoolbook product of the significands from ``alu.mac`` byte partial
  products, 1-bit normalisation, sticky from the low bytes.
* div: non-restoring division, one ``alu.divstep`` per remainder byte and one
  ``alu.shift1`` per quotient byte per quotient bit (p+1+e bits), sticky
  from the final remainder.
* sqrt: non-restoring digit recurrence with a fixed-position partial root:
  the residual shifts left one bit per step (``divstep``), the operand is
  ``2*root`` with the new bit's constant pattern OR-ed in (p+e root bits).
* convert: unpack, normalise, re-bias, round-pack; NaNs keep their sign and
  top payload bits, quieted.
* Subnormal operands of mul/div/sqrt are normalised first (leading-zero
  steps); subnormal results are denormalised by a variable right shift with
  sticky before rounding.  With ``ftz`` both are skipped (that is the cycle
  saving of flush-to-zero) and tiny results (below 2**emin after rounding to
  p bits) become signed zeros.
* Rounding (``_round_pack``): the guard field is the discarded part of
  ``rounding.micro_increment`` (a ``GuardField``: add a mode-dependent
  constant below the last significand bit, with the lsb or the sign as
  carry-in, and truncate); carry-out bumps the exponent.  Overflow gives inf
  or the largest finite number by ``rounding.micro_overflow_to_inf``.
"""

from __future__ import annotations

from .. import alu, words
from .. import rounding as R_
from ..byteplanes import encoding_planes, from_encoding_planes
from ..float_format import FloatFormat
from ..words import Consts
from .common import Unpacked, power_steps, put_sign, quiet, sqrt_digits

__all__ = ["addsub", "mul", "div", "sqrt", "convert"]


def _W(fmt, mode):
    """Significand bytes: p bits over a guard field of >= e + 2 bits (e =
    ``rounding.exact_bits(mode)``: e exact bits survive a one-place
    normalisation after the sticky was jammed into bit 0)."""
    return (fmt.precision + 2 + R_.exact_bits(mode) + 7) // 8


def _shr_var(S, amt, K):
    """S >> amt (amt a byte, 0..8W-1) with the shifted-out bits jammed into bit 0."""
    W = len(S)
    st = None
    for k in power_steps(8 * W - 1):
        f = words.bit_flag(amt, k.bit_length() - 1, K)
        q, r = divmod(k, 8)
        outb = list(S[:q]) + ([alu.and_(S[q], K((1 << r) - 1))] if r else [])
        o = words.or_all(outb)
        st = alu.select(f, o, K(0)) if st is None else alu.select(f, alu.or_(st, o), st)
        S = words.select_changed(f, words.shr_bytes(S, k, W, K), S)
    j = words.any_set([st], K)
    S = [alu.select(j, alu.or_(S[0], K(1)), S[0])] + S[1:]
    return S


def _top_zero(R, k, K):
    """Flag: the top k bits of R are zero."""
    W = len(R)
    q, r = divmod(k, 8)
    if r == 0:
        return alu.flag_not(words.any_set(R[W - q:], K))
    if q == 0:
        return alu.compare(R[-1], K(1 << (8 - r)), K.f0())
    return words.less(R, K.word(1 << (8 * W - k), W), K)


def _norm_left(R, e, K, cap):
    """Shift R left until its top bit is set; e -= shift.  With ``cap`` the
    shift stops where e would drop below 1 (subnormal results stay exact)."""
    W = len(R)
    for k in power_steps(8 * W - 1):
        f = _top_zero(R, k, K)
        if cap:
            f = alu.flag_and(f, words.less(K.word(k, 2), e, K))   # k < e (e >= 1 here)
        R = words.select_changed(f, words.shl_bytes(R, k, W, K), R)
        e = words.select_changed(f, words.sub_chain(e, K.word(k, 2), K.f0())[0], e)
    return R, e


def _unpack(bits, fmt: FloatFormat, K, ftz: bool, W: int):
    """Sign flag, magnitude bytes, biased exponent max(ef,1) (2 bytes), and the
    significand left-aligned in W bytes (hidden bit on top)."""
    nb, m = fmt.nbytes, fmt.man_bits
    X = encoding_planes(bits, nb)
    u = Unpacked()
    u.X = X
    tb = (fmt.width - 1) % 8
    u.sf = words.bit_flag(X[-1], tb, K)
    u.mag = X[:-1] + [alu.and_(X[-1], K((1 << tb) - 1))]
    ef = words.shr_bytes(u.mag, m, 2, K)
    u.nze = words.any_set(ef, K)
    u.e = [alu.select(u.nze, ef[0], K(1)), ef[1]]
    sig = words.shl_bytes(u.mag, 8 * W - 1 - m, W, K)
    top = alu.and_(sig[-1], K(0x7F))
    sig[-1] = alu.select(u.nze, alu.or_(top, K(0x80)), top)
    if ftz:
        sig = [alu.select(u.nze, s, K(0)) for s in sig]
        u.zero = alu.flag_not(u.nze)
    else:
        u.zero = alu.flag_not(words.any_set(u.mag, K))
    INF = K.word(fmt.inf_bits, nb)
    u.nan = words.less(INF, u.mag, K)
    u.inf = alu.flag_and(alu.flag_not(words.less(u.mag, INF, K)), alu.flag_not(u.nan))
    u.sig = sig
    return u


def _signed_lt_one(e, K):
    """Flag: signed 2-byte e < 1."""
    neg = alu.flag_from(alu.sign(e[1]))
    return alu.flag_or(neg, alu.flag_not(words.any_set(e, K)))


def _round_pack(sf, e, R, fmt: FloatFormat, mode: str, ftz: bool, denorm: bool, K):
    """Encode (-1)**sf * R * 2**(e - bias - (8W-1)) rounded (module doc)."""
    W, p, m, nb = len(R), fmt.precision, fmt.man_bits, fmt.nbytes
    G = 8 * W - p
    if denorm and not ftz:
        t, _ = words.sub_chain(K.word(1, 2), e, K.f0())
        tneg = alu.flag_from(alu.sign(t[1]))
        cap = 8 * W - 1
        big = words.less(K.word(cap, 2), t, K)
        amt = alu.select(big, K(cap), t[0])
        amt = alu.select(tneg, K(0), amt)
        R = _shr_var(R, amt, K)
        e = words.select_changed(tneg, e, K.word(1, 2))
    lsb = words.bit_flag(R[G // 8], G % 8, K)
    rounded = R_.micro_increment(mode, R_.GuardField(R, G, K), sf, lsb)
    if rounded is not False:
        R, c = rounded
        R = R[:-1] + [alu.select(c, K(0x80), R[-1])]
        e, _ = words.add_chain(e, K.word(0, 2), c)
    hb = words.bit_flag(R[-1], 7, K)
    ef = [alu.select(hb, x, K(0)) for x in e]
    over = alu.flag_and(alu.flag_not(words.less(e, K.word(fmt.exp_mask, 2), K)), hb)
    if ftz:
        tiny = _signed_lt_one(e, K)
        over = alu.flag_and(over, alu.flag_not(tiny))
    frac = words.shr_bytes(R, G, nb, K)
    hp = m // 8
    frac[hp] = alu.and_(frac[hp], K((1 << (m % 8)) - 1))
    efs = words.shl_bytes(ef, m, nb, K)
    out = [x if y is K(0) else (y if x is K(0) else alu.or_(x, y)) for x, y in zip(frac, efs)]
    to_inf = R_.micro_overflow_to_inf(mode, sf)
    if isinstance(to_inf, bool):
        ob = K.word(fmt.inf_bits if to_inf else fmt.max_bits, nb)
    else:
        ob = words.select_changed(to_inf, K.word(fmt.inf_bits, nb), K.word(fmt.max_bits, nb))
    out = words.select_changed(over, ob, out)
    if ftz:
        out = [alu.select(tiny, K(0), x) for x in out]
    return put_sign(out, sf, fmt, K)


def _finish(out, a, b, invalid, fmt, K):
    """NaN rule: first NaN operand quieted, else default NaN if invalid."""
    nb = fmt.nbytes
    out = words.select_changed(invalid, K.word(fmt.default_nan, nb), out)
    if b is not None:
        out = words.select_changed(b.nan, quiet(b.X, fmt, K), out)
    out = words.select_changed(a.nan, quiet(a.X, fmt, K), out)
    return from_encoding_planes(out)


def _norm_input(u, W, K, ftz):
    if not ftz:
        u.sig, u.e = _norm_left(u.sig, u.e, K, cap=False)


def addsub(a_bits, b_bits, fmt, mode, ftz, negate_b):
    K = Consts(len(a_bits))
    nb, W = fmt.nbytes, _W(fmt, mode)
    A = _unpack(a_bits, fmt, K, ftz, W)
    B = _unpack(b_bits, fmt, K, ftz, W)
    bsf = alu.flag_not(B.sf) if negate_b else B.sf
    swap = words.less(A.mag, B.mag, K)
    sfB, sfS = alu.select(swap, bsf, A.sf), alu.select(swap, A.sf, bsf)
    sfB, sfS = sfB & 1, sfS & 1
    sig_b, sig_s = words.select_changed(swap, B.sig, A.sig), words.select_changed(swap, A.sig, B.sig)
    e_b, e_s = words.select_changed(swap, B.e, A.e), words.select_changed(swap, A.e, B.e)
    d, _ = words.sub_chain(e_b, e_s, K.f0())
    cap = 8 * W - 1
    big = words.less(K.word(cap, 2), d, K)
    amt = alu.select(big, K(cap), d[0])
    sig_s = _shr_var(sig_s, amt, K)
    subf = alu.flag_from(alu.xor(sfB, sfS))
    mask = alu.select(subf, K(0xFF), K(0))
    R, c = words.add_chain(sig_b, [alu.xor(x, mask) for x in sig_s], subf)
    ovf = alu.flag_and(c, alu.flag_not(subf))
    sh, out_bit = [], ovf
    for x in reversed(R):
        y, out_bit = alu.shift1(x, out_bit, left=False)
        sh.append(y)
    sh = sh[::-1]
    sh[0] = alu.or_(sh[0], out_bit)
    R = words.select_changed(ovf, sh, R)
    e, _ = words.add_chain(e_b, K.word(0, 2), ovf)
    R, e = _norm_left(R, e, K, cap=not ftz)
    zero = alu.flag_not(words.any_set(R, K))
    zs = alu.flag_and(zero, subf)
    sf = alu.select(zs, K(int(R_.zero_sum_negative(mode))), sfB) & 1
    out = _round_pack(sf, e, R, fmt, mode, ftz, False, K)
    infb = alu.flag_or(A.inf, B.inf)
    big_bits = put_sign(words.select_changed(swap, B.mag, A.mag), sfB, fmt, K)
    out = words.select_changed(infb, big_bits, out)
    invalid = alu.flag_and(alu.flag_and(A.inf, B.inf), subf)
    return _finish(out, A, B, invalid, fmt, K)


def mul(a_bits, b_bits, fmt, mode, ftz=False):
    K = Consts(len(a_bits))
    P, W = (fmt.precision + 7) // 8, _W(fmt, mode)
    A = _unpack(a_bits, fmt, K, ftz, P)
    B = _unpack(b_bits, fmt, K, ftz, P)
    _norm_input(A, P, K, ftz)
    _norm_input(B, P, K, ftz)
    acc = [K(0)] * (2 * P)
    for i in range(P):
        carry = K(0)
        for j in range(P):
            acc[i + j], carry = alu.mac(acc[i + j], A.sig[i], B.sig[j], carry)
        acc[i + P] = alu.move(carry)
    f = alu.flag_not(words.bit_flag(acc[-1], 7, K))
    ext = [K(0)] + acc
    top, low = ext[len(ext) - W - 1:], ext[:len(ext) - W - 1]
    R = words.select_changed(f, words.shl_bytes(top, 1, W + 1, K)[1:], top[1:])
    st = alu.select(f, alu.and_(top[0], K(0x7F)), top[0])
    if low:
        st = alu.or_(words.or_all(low), st)
    R[0] = alu.select(words.any_set([st], K), alu.or_(R[0], K(1)), R[0])
    s1, _ = words.add_chain(A.e, B.e, K.f0())
    e, _ = words.sub_chain(s1, K.word(fmt.bias - 1, 2), K.f0())
    e, _ = words.sub_chain(e, [alu.select(f, K(1), K(0)), K(0)], K.f0())
    sf = alu.flag_from(alu.xor(A.sf, B.sf))
    out = _round_pack(sf, e, R, fmt, mode, ftz, True, K)
    zero = alu.flag_or(A.zero, B.zero)
    sx = put_sign(K.word(0, fmt.nbytes), sf, fmt, K)
    out = words.select_changed(zero, sx, out)
    infb = alu.flag_or(A.inf, B.inf)
    out = words.select_changed(infb, put_sign(K.word(fmt.inf_bits, fmt.nbytes), sf, fmt, K), out)
    invalid = alu.flag_or(alu.flag_and(A.inf, B.zero), alu.flag_and(B.inf, A.zero))
    return _finish(out, A, B, invalid, fmt, K)


def div(a_bits, b_bits, fmt, mode, ftz=False):
    K = Consts(len(a_bits))
    p = fmt.precision
    P, W = (p + 7) // 8, _W(fmt, mode)
    A = _unpack(a_bits, fmt, K, ftz, P)
    B = _unpack(b_bits, fmt, K, ftz, P)
    _norm_input(A, P, K, ftz)
    _norm_input(B, P, K, ftz)
    RB = P + 1
    Bw = B.sig + [K(0)]
    r, _ = words.sub_chain(A.sig + [K(0)], Bw, K.f0())
    k = p + R_.exact_bits(mode)          # k + 1 quotient bits: e (+1) exact below the last
    QB = (k + 1 + 7) // 8
    q = alu.flag_not(alu.flag_from(alu.sign(r[-1])))
    Q = [K(0)] * QB
    Q = words.shift_in(Q, q)
    for _ in range(k):
        c, sin, nr = q, K(0), []
        for x, y in zip(r, Bw):
            v, c, sin = alu.divstep(x, sin, y, c, q)
            nr.append(v)
        r = nr
        q = alu.flag_not(alu.flag_from(alu.sign(r[-1])))
        Q = words.shift_in(Q, q)
    rb, _ = words.add_chain(r, Bw, K.f0())
    sticky = alu.flag_and(words.any_set(r, K), words.any_set(rb, K))
    f = alu.flag_not(words.bit_flag(Q[k // 8], k % 8, K))     # top quotient bit clear
    R = words.select_changed(f, words.shl_bytes(Q, 8 * W - k, W, K), words.shl_bytes(Q, 8 * W - 1 - k, W, K))
    R[0] = alu.select(sticky, alu.or_(R[0], K(1)), R[0])
    e, _ = words.sub_chain(A.e, B.e, K.f0())
    e, _ = words.add_chain(e, K.word(fmt.bias, 2), K.f0())
    e, _ = words.sub_chain(e, [alu.select(f, K(1), K(0)), K(0)], K.f0())
    sf = alu.flag_from(alu.xor(A.sf, B.sf))
    out = _round_pack(sf, e, R, fmt, mode, ftz, True, K)
    nb = fmt.nbytes
    sx = put_sign(K.word(0, nb), sf, fmt, K)
    six = put_sign(K.word(fmt.inf_bits, nb), sf, fmt, K)
    out = words.select_changed(alu.flag_or(A.zero, B.inf), sx, out)
    out = words.select_changed(alu.flag_or(A.inf, B.zero), six, out)
    invalid = alu.flag_or(alu.flag_and(A.inf, B.inf), alu.flag_and(A.zero, B.zero))
    return _finish(out, A, B, invalid, fmt, K)


def sqrt(a_bits, fmt, mode, ftz=False):
    K = Consts(len(a_bits))
    p = fmt.precision
    P, W = (p + 7) // 8, _W(fmt, mode)
    A = _unpack(a_bits, fmt, K, ftz, P)
    _norm_input(A, P, K, ftz)
    # unbiased exponent parity: ue = e - bias; odd -> significand doubled
    ue, _ = words.sub_chain(A.e, K.word(fmt.bias, 2), K.f0())
    odd = alu.flag_from(ue[0])
    # Kr = p + e root bits (e = exact_bits); the recurrence gives floor(sqrt(V * 2**Kr)),
    # so V is the p-bit integer significand times 2**(e-1)
    e = R_.exact_bits(mode)
    Kr = p + e
    RB = (Kr + 3 + 7) // 8
    down = 8 * P - p - (e - 1)
    base = (words.shr_bytes(A.sig, down, RB, K) if down >= 0
            else words.shl_bytes(A.sig, -down, RB, K))
    V = words.select_changed(odd, words.shl_bytes(base, 1, RB, K), base)
    F, V, q = sqrt_digits(V, Kr, K)
    vb, _ = words.add_chain(V, F, K.f1())
    sticky = alu.flag_and(words.any_set(V, K), words.any_set(vb, K))
    S = words.shr_bytes(F, 1, RB, K)
    R = words.shl_bytes(S, 8 * W - Kr, W, K)
    R[0] = alu.select(sticky, alu.or_(R[0], K(1)), R[0])
    # result exponent: floor(ue / 2) + bias  (arithmetic shift of a 2-byte word)
    h = [alu.funnel(ue[1], ue[0], 1), alu.funnel(alu.sign(ue[1]), ue[1], 1)]
    e, _ = words.add_chain(h, K.word(fmt.bias, 2), K.f0())
    # bias < p: the square root of a subnormal can be subnormal (denormalise)
    out = _round_pack(K.f0(), e, R, fmt, mode, ftz, fmt.bias < p, K)
    nb = fmt.nbytes
    out = words.select_changed(alu.flag_or(A.zero, A.inf), A.X if not ftz else put_sign(
        words.select_changed(A.zero, K.word(0, nb), A.X), A.sf, fmt, K), out)
    invalid = alu.flag_and(A.sf, alu.flag_not(A.zero)) & 1
    invalid = alu.flag_and(invalid, alu.flag_not(A.nan))
    return _finish(out, A, None, invalid, fmt, K)


def convert(bits, src: FloatFormat, dst: FloatFormat, mode: str, ftz=False):
    """Convert between float formats: unpack, normalise, re-bias, round-pack."""
    K = Consts(len(bits))
    Wd = _W(dst, mode)
    Ws = max((src.precision + 7) // 8, 1)
    A = _unpack(bits, src, K, ftz, Ws)
    _norm_input(A, Ws, K, ftz)
    # place the source significand (Ws bytes, left-aligned) into Wd bytes
    if Ws <= Wd:
        R = [K(0)] * (Wd - Ws) + A.sig
    else:
        R = A.sig[Ws - Wd:]
        st = words.any_set(A.sig[:Ws - Wd], K)
        R[0] = alu.select(st, alu.or_(R[0], K(1)), R[0])
    e, _ = words.add_chain(A.e, K.word((dst.bias - src.bias) & 0xFFFF, 2), K.f0())
    out = _round_pack(A.sf, e, R, dst, mode, ftz, True, K)
    nb = dst.nbytes
    out = words.select_changed(A.zero, put_sign(K.word(0, nb), A.sf, dst, K), out)
    out = words.select_changed(A.inf, put_sign(K.word(dst.inf_bits, nb), A.sf, dst, K), out)
    d = dst.man_bits - src.man_bits
    fr = A.mag
    payload = words.shl_bytes(fr, d, nb, K) if d >= 0 else words.shr_bytes(fr, -d, nb, K)
    mk = (1 << dst.man_bits) - 1
    payload = [alu.and_(x, K((mk >> (8 * i)) & 0xFF)) for i, x in enumerate(payload)]
    nanw = [alu.or_(x, y) for x, y in zip(payload, K.word(dst.inf_bits | dst.quiet_bit, nb))]
    out = words.select_changed(A.nan, put_sign(nanw, A.sf, dst, K), out)
    return from_encoding_planes(out)

"""The microcode floating-point engine: IEEE-754 on the PE's 8-bit ALU.

Every function takes and returns 1-D ``uint64`` arrays of encodings (loading
them into byte planes is the host's job and costs nothing) and computes with
``fixedfloat.alu`` micro-ops only, so its cycles come from the cost table.
No Python control flow depends on lane values: every lane runs every step,
conditions are flags feeding enable-masked selects.  Results equal
``float_fast`` bit for bit (tests check it).

Internal form: a significand is a word of ``W = ceil((p+3)/8)`` bytes with
the leading (hidden) bit at the top bit and ``G = 8W - p >= 3`` guard bits
below the last significand bit; a sticky bit is OR-ed ("jammed") into bit 0.
Exponents are 2-byte signed words, biased, naming the weight of the top bit.

* add/sub: order the operands by magnitude (one compare over the encodings),
  align the smaller by a variable right shift done in masked power-of-two
  steps collecting a sticky byte, add or subtract (complement + carry-in),
  renormalise (1-bit right on carry; leading-zero steps left, each capped so
  the exponent stays >= 1, which makes subnormal results exact), round, pack.
* mul: schoolbook product of the significands from ``alu.mac`` byte partial
  products, 1-bit normalisation, sticky from the low bytes.
* div: non-restoring division, one ``alu.divstep`` per remainder byte and one
  ``alu.shift1`` per quotient byte per quotient bit (p+2 bits), sticky from
  the final remainder.
* sqrt: non-restoring digit recurrence with a fixed-position partial root:
  the residual shifts left one bit per step (``divstep``), the operand is
  ``2*root`` with the new bit's constant pattern OR-ed in (p+1 root bits).
* Subnormal operands of mul/div/sqrt are normalised first (leading-zero
  steps); subnormal results are denormalised by a variable right shift with
  sticky before rounding.  With ``ftz`` both are skipped (that is the cycle
  saving of flush-to-zero) and tiny results (below 2**emin after rounding to
  p bits) become signed zeros.
* Rounding: add a mode-dependent constant below the last significand bit
  (with the lsb or the sign as carry-in), truncate; carry-out bumps the
  exponent.  Overflow gives inf or the largest finite number by mode.
"""

from __future__ import annotations

import numpy as np

from . import alu
from .float_format import FloatFormat

U64 = np.uint64


# -- byte planes ----------------------------------------------------------------
def _planes(bits: np.ndarray, nb: int) -> list:
    u = bits.astype(U64)
    return [((u >> U64(8 * i)) & U64(0xFF)).astype(np.uint8) for i in range(nb)]


def _unplanes(planes: list) -> np.ndarray:
    acc = np.zeros(len(planes[0]), U64)
    for i, p in enumerate(planes):
        acc |= p.astype(U64) << U64(8 * i)
    return acc


class _K:
    """Constant bytes of one operation, each written once (1 cycle)."""

    def __init__(self, lanes: int):
        self.n = lanes
        self.c: dict = {}

    def __call__(self, v: int):
        v &= 0xFF
        if v not in self.c:
            self.c[v] = alu.const(v, self.n)
        return self.c[v]

    def word(self, v: int, nb: int) -> list:
        return [self((v >> (8 * i)) & 0xFF) for i in range(nb)]

    def f0(self):
        return alu.flag_const(0, self.n)

    def f1(self):
        return alu.flag_const(1, self.n)


# -- word helpers (lists of byte planes, LSB first) --------------------------------
def _add(a, b, cin):
    out, c = [], cin
    for x, y in zip(a, b):
        r, c = alu.add(x, y, c)
        out.append(r)
    return out, c


def _sub(a, b, K):
    out, c = [], K.f0()
    for x, y in zip(a, b):
        r, c = alu.sub(x, y, c)
        out.append(r)
    return out, c


def _sel(f, a, b):
    return [x if x is y else alu.select(f, x, y) for x, y in zip(a, b)]


def _lt(a, b, K):
    """Unsigned a < b (flag)."""
    c = K.f0()
    for x, y in zip(a, b):
        c = alu.compare(x, y, c)
    return c


def _or_all(a):
    x = a[0]
    for y in a[1:]:
        x = alu.or_(x, y)
    return x


def _nz(a, K):
    """Flag: the word is nonzero."""
    return alu.compare(K(0), _or_all(a), K.f0())


def _byte(a, i, K):
    return a[i] if 0 <= i < len(a) else K(0)


def _shr(a, k, n, K):
    """Constant logical right shift by k bits -> n bytes."""
    q, r = divmod(k, 8)
    out = []
    for j in range(n):
        lo, hi = j + q, j + q + 1
        if r == 0:
            out.append(_byte(a, lo, K))
        elif lo >= len(a):
            out.append(K(0))
        else:
            out.append(alu.funnel(_byte(a, hi, K), a[lo], r))
    return out


def _shl(a, k, n, K):
    """Constant left shift by k bits -> n bytes (high bits dropped)."""
    q, r = divmod(k, 8)
    out = []
    for j in range(n):
        hi, lo = j - q, j - q - 1
        if r == 0:
            out.append(_byte(a, hi, K))
        elif not (0 <= hi < len(a) or 0 <= lo < len(a)):
            out.append(K(0))
        else:
            out.append(alu.funnel(_byte(a, hi, K), _byte(a, lo, K), 8 - r))
    return out


def _bit(x, j, K):
    """Flag = bit j of byte x."""
    return alu.flag_from(x if j == 0 else alu.funnel(K(0), x, j))


def _steps(limit):
    k, out = 1, []
    while k <= limit:
        out.append(k)
        k <<= 1
    return out[::-1]


def _shr_var(S, amt, K):
    """S >> amt (amt a byte, 0..8W-1) with the shifted-out bits jammed into bit 0."""
    W = len(S)
    st = None
    for k in _steps(8 * W - 1):
        f = _bit(amt, k.bit_length() - 1, K)
        q, r = divmod(k, 8)
        outb = list(S[:q]) + ([alu.and_(S[q], K((1 << r) - 1))] if r else [])
        o = _or_all(outb)
        st = alu.select(f, o, K(0)) if st is None else alu.select(f, alu.or_(st, o), st)
        S = _sel(f, _shr(S, k, W, K), S)
    j = _nz([st], K)
    S = [alu.select(j, alu.or_(S[0], K(1)), S[0])] + S[1:]
    return S


def _top_zero(R, k, K):
    """Flag: the top k bits of R are zero."""
    W = len(R)
    q, r = divmod(k, 8)
    if r == 0:
        return alu.flag_not(_nz(R[W - q:], K))
    if q == 0:
        return alu.compare(R[-1], K(1 << (8 - r)), K.f0())
    return _lt(R, K.word(1 << (8 * W - k), W), K)


def _norm_left(R, e, K, cap):
    """Shift R left until its top bit is set; e -= shift.  With ``cap`` the
    shift stops where e would drop below 1 (subnormal results stay exact)."""
    W = len(R)
    for k in _steps(8 * W - 1):
        f = _top_zero(R, k, K)
        if cap:
            f = alu.flag_and(f, _lt(K.word(k, 2), e, K))   # k < e (e >= 1 here)
        R = _sel(f, _shl(R, k, W, K), R)
        e = _sel(f, _sub(e, K.word(k, 2), K)[0], e)
    return R, e


# -- unpack / round-pack ---------------------------------------------------------
class _U:
    pass


def _unpack(bits, fmt: FloatFormat, K, ftz: bool, W: int):
    """Sign flag, magnitude bytes, biased exponent max(ef,1) (2 bytes), and the
    significand left-aligned in W bytes (hidden bit on top)."""
    nb, m = fmt.nbytes, fmt.man_bits
    X = _planes(bits, nb)
    u = _U()
    u.X = X
    tb = (fmt.width - 1) % 8
    u.sf = _bit(X[-1], tb, K)
    u.mag = X[:-1] + [alu.and_(X[-1], K((1 << tb) - 1))]
    ef = _shr(u.mag, m, 2, K)
    u.nze = _nz(ef, K)
    u.e = [alu.select(u.nze, ef[0], K(1)), ef[1]]
    sig = _shl(u.mag, 8 * W - 1 - m, W, K)
    top = alu.and_(sig[-1], K(0x7F))
    sig[-1] = alu.select(u.nze, alu.or_(top, K(0x80)), top)
    if ftz:
        sig = [alu.select(u.nze, s, K(0)) for s in sig]
        u.zero = alu.flag_not(u.nze)
    else:
        u.zero = alu.flag_not(_nz(u.mag, K))
    INF = K.word(fmt.inf_bits, nb)
    u.nan = _lt(INF, u.mag, K)
    u.inf = alu.flag_and(alu.flag_not(_lt(u.mag, INF, K)), alu.flag_not(u.nan))
    u.sig = sig
    return u


def _signed_lt_one(e, K):
    """Flag: signed 2-byte e < 1."""
    neg = alu.flag_from(alu.sign(e[1]))
    return alu.flag_or(neg, alu.flag_not(_nz(e, K)))


def _round_pack(sf, e, R, fmt: FloatFormat, mode: str, ftz: bool, denorm: bool, K):
    """Encode (-1)**sf * R * 2**(e - bias - (8W-1)) rounded (module doc)."""
    W, p, m, nb = len(R), fmt.precision, fmt.man_bits, fmt.nbytes
    G = 8 * W - p
    if denorm and not ftz:
        t, _ = _sub(K.word(1, 2), e, K)
        tneg = alu.flag_from(alu.sign(t[1]))
        cap = 8 * W - 1
        big = _lt(K.word(cap, 2), t, K)
        amt = alu.select(big, K(cap), t[0])
        amt = alu.select(tneg, K(0), amt)
        R = _shr_var(R, amt, K)
        e = _sel(tneg, e, K.word(1, 2))
    lsb = _bit(R[G // 8], G % 8, K)
    if mode in ("half_even", "half_away", "half_up"):
        C = K.word((1 << (G - 1)) - (0 if mode == "half_away" else 1), W)
        cin = {"half_even": lsb, "half_away": K.f0(), "half_up": None}[mode]
        if cin is None:
            cin = alu.flag_not(sf)
        R, c = _add(R, C, cin)
    elif mode in ("up", "down"):
        f = sf if mode == "down" else alu.flag_not(sf)
        C = [alu.select(f, x, K(0)) if x is not K(0) else x for x in K.word((1 << G) - 1, W)]
        R, c = _add(R, C, K.f0())
    else:
        c = None
    if c is not None:
        R = R[:-1] + [alu.select(c, K(0x80), R[-1])]
        e, _ = _add(e, K.word(0, 2), c)
    hb = _bit(R[-1], 7, K)
    ef = [alu.select(hb, x, K(0)) for x in e]
    over = alu.flag_and(alu.flag_not(_lt(e, K.word(fmt.exp_mask, 2), K)), hb)
    if ftz:
        tiny = _signed_lt_one(e, K)
        over = alu.flag_and(over, alu.flag_not(tiny))
    frac = _shr(R, G, nb, K)
    hp = m // 8
    frac[hp] = alu.and_(frac[hp], K((1 << (m % 8)) - 1))
    efs = _shl(ef, m, nb, K)
    out = [x if y is K(0) else (y if x is K(0) else alu.or_(x, y)) for x, y in zip(frac, efs)]
    if mode in ("half_even", "half_away", "half_up"):
        ob = K.word(fmt.inf_bits, nb)
    elif mode == "zero":
        ob = K.word(fmt.max_bits, nb)
    else:
        to_inf = alu.flag_not(sf) if mode == "up" else sf
        ob = _sel(to_inf, K.word(fmt.inf_bits, nb), K.word(fmt.max_bits, nb))
    out = _sel(over, ob, out)
    if ftz:
        out = [alu.select(tiny, K(0), x) for x in out]
    return _put_sign(out, sf, fmt, K)


def _put_sign(out, sf, fmt, K):
    tb = (fmt.width - 1) % 8
    out = list(out)
    out[-1] = alu.select(sf, alu.or_(out[-1], K(1 << tb)), out[-1])
    return out


def _quiet(X, fmt, K):
    qb = fmt.man_bits - 1
    X = list(X)
    X[qb // 8] = alu.or_(X[qb // 8], K(1 << (qb % 8)))
    return X


def _finish(out, a, b, invalid, fmt, K):
    """NaN rule: first NaN operand quieted, else default NaN if invalid."""
    nb = fmt.nbytes
    out = _sel(invalid, K.word(fmt.default_nan, nb), out)
    if b is not None:
        out = _sel(b.nan, _quiet(b.X, fmt, K), out)
    out = _sel(a.nan, _quiet(a.X, fmt, K), out)
    return _unplanes(out)


def _W(fmt):
    return (fmt.precision + 3 + 7) // 8


# -- operations ------------------------------------------------------------------------
def add(a_bits, b_bits, fmt, mode, ftz=False):
    return _addsub(a_bits, b_bits, fmt, mode, ftz, False)


def sub(a_bits, b_bits, fmt, mode, ftz=False):
    return _addsub(a_bits, b_bits, fmt, mode, ftz, True)


def _addsub(a_bits, b_bits, fmt, mode, ftz, negate_b):
    K = _K(len(a_bits))
    nb, W = fmt.nbytes, _W(fmt)
    A = _unpack(a_bits, fmt, K, ftz, W)
    B = _unpack(b_bits, fmt, K, ftz, W)
    bsf = alu.flag_not(B.sf) if negate_b else B.sf
    swap = _lt(A.mag, B.mag, K)
    sfB, sfS = alu.select(swap, bsf, A.sf), alu.select(swap, A.sf, bsf)
    sfB, sfS = sfB & 1, sfS & 1
    sig_b, sig_s = _sel(swap, B.sig, A.sig), _sel(swap, A.sig, B.sig)
    e_b, e_s = _sel(swap, B.e, A.e), _sel(swap, A.e, B.e)
    d, _ = _sub(e_b, e_s, K)
    cap = 8 * W - 1
    big = _lt(K.word(cap, 2), d, K)
    amt = alu.select(big, K(cap), d[0])
    sig_s = _shr_var(sig_s, amt, K)
    subf = alu.flag_from(alu.xor(sfB, sfS))
    mask = alu.select(subf, K(0xFF), K(0))
    R, c = _add(sig_b, [alu.xor(x, mask) for x in sig_s], subf)
    ovf = alu.flag_and(c, alu.flag_not(subf))
    sh, out_bit = [], ovf
    for x in reversed(R):
        y, out_bit = alu.shift1(x, out_bit, left=False)
        sh.append(y)
    sh = sh[::-1]
    sh[0] = alu.or_(sh[0], out_bit)
    R = _sel(ovf, sh, R)
    e, _ = _add(e_b, K.word(0, 2), ovf)
    R, e = _norm_left(R, e, K, cap=not ftz)
    zero = alu.flag_not(_nz(R, K))
    zs = alu.flag_and(zero, subf)
    sf = alu.select(zs, K(1 if mode == "down" else 0), sfB) & 1
    out = _round_pack(sf, e, R, fmt, mode, ftz, False, K)
    infb = alu.flag_or(A.inf, B.inf)
    big_bits = _put_sign(_sel(swap, B.mag, A.mag), sfB, fmt, K)
    out = _sel(infb, big_bits, out)
    invalid = alu.flag_and(alu.flag_and(A.inf, B.inf), subf)
    return _finish(out, A, B, invalid, fmt, K)


def _norm_input(u, W, K, ftz):
    if not ftz:
        u.sig, u.e = _norm_left(u.sig, u.e, K, cap=False)


def mul(a_bits, b_bits, fmt, mode, ftz=False):
    K = _K(len(a_bits))
    P, W = (fmt.precision + 7) // 8, _W(fmt)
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
    f = alu.flag_not(_bit(acc[-1], 7, K))
    ext = [K(0)] + acc
    top, low = ext[len(ext) - W - 1:], ext[:len(ext) - W - 1]
    R = _sel(f, _shl(top, 1, W + 1, K)[1:], top[1:])
    st = alu.select(f, alu.and_(top[0], K(0x7F)), top[0])
    if low:
        st = alu.or_(_or_all(low), st)
    R[0] = alu.select(_nz([st], K), alu.or_(R[0], K(1)), R[0])
    s1, _ = _add(A.e, B.e, K.f0())
    e, _ = _sub(s1, K.word(fmt.bias - 1, 2), K)
    e, _ = _sub(e, [alu.select(f, K(1), K(0)), K(0)], K)
    sf = alu.flag_from(alu.xor(A.sf, B.sf))
    out = _round_pack(sf, e, R, fmt, mode, ftz, True, K)
    zero = alu.flag_or(A.zero, B.zero)
    sx = _put_sign(K.word(0, fmt.nbytes), sf, fmt, K)
    out = _sel(zero, sx, out)
    infb = alu.flag_or(A.inf, B.inf)
    out = _sel(infb, _put_sign(K.word(fmt.inf_bits, fmt.nbytes), sf, fmt, K), out)
    invalid = alu.flag_or(alu.flag_and(A.inf, B.zero), alu.flag_and(B.inf, A.zero))
    return _finish(out, A, B, invalid, fmt, K)


def div(a_bits, b_bits, fmt, mode, ftz=False):
    K = _K(len(a_bits))
    p = fmt.precision
    P, W = (p + 7) // 8, _W(fmt)
    A = _unpack(a_bits, fmt, K, ftz, P)
    B = _unpack(b_bits, fmt, K, ftz, P)
    _norm_input(A, P, K, ftz)
    _norm_input(B, P, K, ftz)
    RB = P + 1
    Bw = B.sig + [K(0)]
    r, _ = _sub(A.sig + [K(0)], Bw, K)
    k = p + 1
    QB = (k + 1 + 7) // 8
    q = alu.flag_not(alu.flag_from(alu.sign(r[-1])))
    Q = [K(0)] * QB
    Q = _shift_in(Q, q)
    for _ in range(k):
        c, sin, nr = q, K(0), []
        for x, y in zip(r, Bw):
            v, c, sin = alu.divstep(x, sin, y, c, q)
            nr.append(v)
        r = nr
        q = alu.flag_not(alu.flag_from(alu.sign(r[-1])))
        Q = _shift_in(Q, q)
    rb, _ = _add(r, Bw, K.f0())
    sticky = alu.flag_and(_nz(r, K), _nz(rb, K))
    f = alu.flag_not(_bit(Q[k // 8], k % 8, K))     # top quotient bit clear
    R = _sel(f, _shl(Q, 8 * W - k, W, K), _shl(Q, 8 * W - 1 - k, W, K))
    R[0] = alu.select(sticky, alu.or_(R[0], K(1)), R[0])
    e, _ = _sub(A.e, B.e, K)
    e, _ = _add(e, K.word(fmt.bias, 2), K.f0())
    e, _ = _sub(e, [alu.select(f, K(1), K(0)), K(0)], K)
    sf = alu.flag_from(alu.xor(A.sf, B.sf))
    out = _round_pack(sf, e, R, fmt, mode, ftz, True, K)
    nb = fmt.nbytes
    sx = _put_sign(K.word(0, nb), sf, fmt, K)
    six = _put_sign(K.word(fmt.inf_bits, nb), sf, fmt, K)
    out = _sel(alu.flag_or(A.zero, B.inf), sx, out)
    out = _sel(alu.flag_or(A.inf, B.zero), six, out)
    invalid = alu.flag_or(alu.flag_and(A.inf, B.inf), alu.flag_and(A.zero, B.zero))
    return _finish(out, A, B, invalid, fmt, K)


def _shift_in(Q, bit):
    out, c = [], bit
    for x in Q:
        y, c = alu.shift1(x, c, left=True)
        out.append(y)
    return out


def sqrt(a_bits, fmt, mode, ftz=False):
    K = _K(len(a_bits))
    p = fmt.precision
    P, W = (p + 7) // 8, _W(fmt)
    A = _unpack(a_bits, fmt, K, ftz, P)
    _norm_input(A, P, K, ftz)
    # unbiased exponent parity: ue = e - bias; odd -> significand doubled
    ue, _ = _sub(A.e, K.word(fmt.bias, 2), K)
    odd = alu.flag_from(ue[0])
    Kr = p + 1
    RB = (Kr + 3 + 7) // 8
    base = _shr(A.sig, 8 * P - p, RB, K)          # p-bit integer significand
    V = _sel(odd, _shl(base, 1, RB, K), base)
    F = [K(0)] * RB
    q = K.f1()
    for t in range(Kr - 1, -1, -1):
        op = list(F)
        b0, b1 = divmod(t, 8)
        if b1 < 7:
            op[b0] = alu.or_(F[b0], alu.select(q, K(1 << b1), K(3 << b1)))
        else:
            op[b0] = alu.or_(F[b0], K(0x80))
            op[b0 + 1] = alu.select(q, F[b0 + 1], alu.or_(F[b0 + 1], K(1)))
        c, sin, nv = q, K(0), []
        for x, y in zip(V, op):
            v, c, sin = alu.divstep(x, sin, y, c, q)
            nv.append(v)
        V = nv
        q = alu.flag_not(alu.flag_from(alu.sign(V[-1])))
        c0, c1 = divmod(t + 1, 8)
        F[c0] = alu.select(q, alu.or_(F[c0], K(1 << c1)), F[c0])
    vb, _ = _add(V, F, K.f1())
    sticky = alu.flag_and(_nz(V, K), _nz(vb, K))
    S = _shr(F, 1, RB, K)
    R = _shl(S, 8 * W - Kr, W, K)
    R[0] = alu.select(sticky, alu.or_(R[0], K(1)), R[0])
    # result exponent: floor(ue / 2) + bias  (arithmetic shift of a 2-byte word)
    h = [alu.funnel(ue[1], ue[0], 1), alu.funnel(alu.sign(ue[1]), ue[1], 1)]
    e, _ = _add(h, K.word(fmt.bias, 2), K.f0())
    out = _round_pack(K.f0(), e, R, fmt, mode, ftz, False, K)
    nb = fmt.nbytes
    out = _sel(alu.flag_or(A.zero, A.inf), A.X if not ftz else _put_sign(
        _sel(A.zero, K.word(0, nb), A.X), A.sf, fmt, K), out)
    invalid = alu.flag_and(A.sf, alu.flag_not(A.zero)) & 1
    invalid = alu.flag_and(invalid, alu.flag_not(A.nan))
    return _finish(out, A, None, invalid, fmt, K)


# -- sign, compare, select-based ops ----------------------------------------------------
def neg(a_bits, fmt):
    K = _K(len(a_bits))
    X = _planes(a_bits, fmt.nbytes)
    X[-1] = alu.xor(X[-1], K(1 << ((fmt.width - 1) % 8)))
    return _unplanes(X)


def abs_(a_bits, fmt):
    K = _K(len(a_bits))
    X = _planes(a_bits, fmt.nbytes)
    X[-1] = alu.and_(X[-1], K((1 << ((fmt.width - 1) % 8)) - 1))
    return _unplanes(X)


def _classify(bits, fmt, K, ftz):
    nb = fmt.nbytes
    X = _planes(bits, nb)
    tb = (fmt.width - 1) % 8
    u = _U()
    u.X = X
    u.sf = _bit(X[-1], tb, K)
    u.mag = X[:-1] + [alu.and_(X[-1], K((1 << tb) - 1))]
    if ftz:
        ef = _shr(u.mag, fmt.man_bits, 2, K)
        sub = alu.flag_not(_nz(ef, K))
        u.mag = [alu.select(sub, K(0), x) for x in u.mag]
    u.nan = _lt(K.word(fmt.inf_bits, nb), u.mag, K)
    u.zero = alu.flag_not(_nz(u.mag, K))
    return u


def _less(A, B, K, strict: bool):
    """Ordered a < b (strict) or a <= b, ignoring NaN; -0 == +0."""
    m_lt = _lt(A.mag, B.mag, K)      # |a| < |b|
    m_gt = _lt(B.mag, A.mag, K)      # |a| > |b|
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
    K = _K(len(a_bits))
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
    K = _K(len(a_bits))
    A, B = _classify(a_bits, fmt, K, ftz), _classify(b_bits, fmt, K, ftz)
    Xa = _put_sign(A.mag, A.sf, fmt, K) if ftz else A.X
    Xb = _put_sign(B.mag, B.sf, fmt, K) if ftz else B.X
    lt_ab = _less(A, B, K, True)
    lt_ba = _less(B, A, K, True)
    # signed zeros: -0 < +0
    zz = alu.flag_and(A.zero, B.zero)
    lt_ab = alu.flag_or(lt_ab, alu.flag_and(zz, alu.flag_and(A.sf, alu.flag_not(B.sf))))
    lt_ba = alu.flag_or(lt_ba, alu.flag_and(zz, alu.flag_and(B.sf, alu.flag_not(A.sf))))
    pick_b = lt_ba if op == "min" else lt_ab
    out = _sel(pick_b, Xb, Xa)
    out = _sel(alu.flag_and(A.nan, alu.flag_not(B.nan)), Xb, out)
    out = _sel(alu.flag_and(B.nan, alu.flag_not(A.nan)), Xa, out)
    out = _sel(alu.flag_and(A.nan, B.nan), _quiet(Xa, fmt, K), out)
    return _unplanes(out)


def rint(a_bits, fmt, mode, ftz=False):
    """Round to integral in ``mode``: t = (x + c) - c with c = copysign(2**(p-1), x),
    the add rounded in ``mode`` (ulp 1 there), the subtract exact; the sign of x
    is OR-ed back (zero results keep it).  |x| >= 2**(p-1) and inf: x; NaN: quieted."""
    K = _K(len(a_bits))
    nb = fmt.nbytes
    A = _classify(a_bits, fmt, K, ftz)
    X = _put_sign(A.mag, A.sf, fmt, K) if ftz else A.X
    x = _unplanes(X)
    cw = (fmt.bias + fmt.precision - 1) << fmt.man_bits
    C = _put_sign(K.word(cw, nb), A.sf, fmt, K)
    c = _unplanes(C)
    t = sub(add(x, c, fmt, mode, ftz), c, fmt, mode, ftz)
    T = _planes(t, nb)
    T[-1] = alu.and_(T[-1], K((1 << ((fmt.width - 1) % 8)) - 1))
    T = _put_sign(T, A.sf, fmt, K)
    big = alu.flag_not(_lt(A.mag, K.word(cw, nb), K))
    big = alu.flag_and(big, alu.flag_not(A.nan))
    out = _sel(big, X, T)
    out = _sel(A.nan, _quiet(X, fmt, K), out)
    return _unplanes(out)


def convert(bits, src: FloatFormat, dst: FloatFormat, mode: str, ftz=False):
    """Convert between float formats: unpack, normalise, re-bias, round-pack."""
    K = _K(len(bits))
    Wd = _W(dst)
    Ws = max((src.precision + 7) // 8, 1)
    A = _unpack(bits, src, K, ftz, Ws)
    _norm_input(A, Ws, K, ftz)
    # place the source significand (Ws bytes, left-aligned) into Wd bytes
    if Ws <= Wd:
        R = [K(0)] * (Wd - Ws) + A.sig
    else:
        R = A.sig[Ws - Wd:]
        st = _nz(A.sig[:Ws - Wd], K)
        R[0] = alu.select(st, alu.or_(R[0], K(1)), R[0])
    e, _ = _add(A.e, K.word((dst.bias - src.bias) & 0xFFFF, 2), K.f0())
    out = _round_pack(A.sf, e, R, dst, mode, ftz, True, K)
    nb = dst.nbytes
    out = _sel(A.zero, _put_sign(K.word(0, nb), A.sf, dst, K), out)
    out = _sel(A.inf, _put_sign(K.word(dst.inf_bits, nb), A.sf, dst, K), out)
    d = dst.man_bits - src.man_bits
    fr = A.mag
    payload = _shl(fr, d, nb, K) if d >= 0 else _shr(fr, -d, nb, K)
    mk = (1 << dst.man_bits) - 1
    payload = [alu.and_(x, K((mk >> (8 * i)) & 0xFF)) for i, x in enumerate(payload)]
    nanw = [alu.or_(x, y) for x, y in zip(payload, K.word(dst.inf_bits | dst.quiet_bit, nb))]
    out = _sel(A.nan, _put_sign(nanw, A.sf, dst, K), out)
    return _unplanes(out)

"""The byte-layout float programs: add, sub, mul, div, sqrt as a PixelFlow
microcoder would write them (seed 5.1: an 8-bit ALU with an 8x8 multiplier
and an enable flag; 6.1.3: floats are integer ops plus shifts), on the layout
of ``byte_layout`` (significand bytes over one guard byte, e1 packed by one
add chain).  Which formats run them: the table in ``programs``.

* add/sub: order by magnitude with one compare chain over an order key (the
  low encoding bytes and the exponent byte), select big/small significands,
  align the small one (``align``: the bit steps 1, 2, 4 go first and lose
  nothing, since the small operand's guard byte is zero; only the byte steps
  collect sticky bytes: 74 -> 63 cycles), add or subtract (xor mask +
  carry-in), 1-bit right shift on carry out, normalise left by masked steps
  (16, 8, 4, 2, 1; the leading-zero count is the step flags read as a binary
  number).  IEEE mode caps each step by a "room" byte (``normalise_room``: on
  the one-byte e1 itself, no min(e1, 31) setup, each step's e1 update a
  masked ``sub`` of k-1 with the step flag as borrow-in) so subnormal results
  come out exact with e1 = 0; flush-to-zero skips the cap and flushes
  results with e1 < 0 (tiny sums are exact).  Flush-to-zero zeroes no operand
  bytes: a subnormal small operand is shifted out whole (it has no hidden
  bit) with its sticky suppressed, and a subnormal big operand forces a zero
  result.  (The spec lanes' e1 stays >= 254 - 31, so the flush-to-zero tiny
  test cannot cancel their forced overflow.)  Right-aligned: the normaliser
  targets bit T; the sum's carry is bit T + 1 inside the word (a compare on
  the top byte; a difference never reaches it), and the 1-bit right shift
  brings in ``subf`` (0 where it shifts).  The alignment cap is the least
  2**k - 1 >= p + 1 + e (a small operand whose top bit is at or below bit
  6 - e rounds like any longer shift: bit 5 for the round bit, e.g. 15 for
  binary16 instead of 23, one byte step fewer; "stochastic" needs bit 0);
  with flush-to-zero a cap below T no longer shifts a subnormal small operand
  out whole, so its P bytes are zeroed by masked moves instead.  The guard
  byte keeps its top six bits exact (a jam on bit 0, or on bit 1 after a
  one-place normalisation), what "stochastic" reads.
* mul: P x P byte partial products with ``alu.mac`` (all of them: the low
  ones feed carries and the sticky), a 1-bit masked normalisation, the low
  bytes OR-ed into the sticky.  One operand has its hidden bit on the top bit
  of its P bytes (IEEE: the normalised operand; its lz counts s extra places,
  folded into the bias constant; ftz: operand a unpacked left-aligned by one
  funnel per byte), the other right-aligned: the product's top bit is then
  8(P-1) + T (+1), so R = acc[P-1:] in every layout.  IEEE mode normalises
  only the operand that can be subnormal (b's significand if a is normal,
  else a's: if both are subnormal the product underflows anyway) and
  denormalises tiny results with the masked-step right shifter (cap: the
  least 2**k - 1 >= p + 1 when right-aligned).  That costs about 75 + 90
  cycles (the lz subtraction is folded into the bias constant, the zero test
  reads only the product bytes a normalised operand can reach, the
  denormaliser's amount is one byte): no shared-shifter scheme we found
  brings binary32 near 255, because the product must move left (subnormal
  operand) or right (tiny result) and a one-way shifter covering both needs a
  pre-offset word of 7+ bytes.  (Flush-to-zero multiplies of binary32,
  bfloat16, binary16 and other widths of whole bytes run ``raw_ftz``.)
* div: non-restoring division, one ``alu.divstep`` per remainder byte per
  quotient bit (p + 1 + e bits, e = ``rounding.exact_bits(mode)``: 1, or 6
  for "stochastic"); the remainder is P bytes with its extra sign bit
  in the flag (``divstep(top=True)``), and the quotient register shifts only
  the bytes that already hold bits.  Sticky: the corrected remainder != 0.
  IEEE normalises both operands to the top (the quotient only sees their
  ratio), ftz divides the right-aligned ones; R = Q << (7 - e) puts quotient
  bit p+e on bit T.
* sqrt: non-restoring digit recurrence with a fixed-position partial root
  (p + e bits), the new root bit set by a masked OR.  The radicand is the
  p-bit integer significand (IEEE: normalised to bit p-1; times 2**(e-1));
  R = F << (7 - e).  Small
  biases need care (decided per format, from constants): with bias < p
  (float<3,4>, float<4,7>, float<5,15>, ...) the square root of a subnormal
  can be subnormal, so IEEE sqrt runs the denormaliser; otherwise, where a
  zero operand's e1 goes negative (its normalisation takes every step:
  binary16, ...), the overflow test is masked with "operand nonzero" (1
  cycle).  binary32, bfloat16 and binary64 have bias >= p.

Current counts: ``fixedfloat.floating.table2_float_rows(fmt)``; the paper's
binary32 column beside them: ``python -m reports table2``.
tests/float/test_microcode_modes.py checks that each right-aligned format
costs no more than the byte-aligned format of the same exponent width.
"""

from __future__ import annotations

from .. import alu, words
from .. import rounding as R_
from ..byteplanes import from_encoding_planes
from ..words import Consts
from . import byte_layout as L
from .common import power_steps, product_bytes, spare, sqrt_digits, step_cap

__all__ = ["addsub", "mul", "div", "sqrt"]


def _sizes(fmt):
    """(p, s, P, W): precision, spare bits above the hidden bit, significand
    bytes, and those plus the guard byte."""
    p = fmt.precision
    return p, spare(fmt), (p + 7) // 8, (p + 7) // 8 + 1


def _finish(out, invalid, A, B, fmt, K):
    """The default NaN where ``invalid``, then the first NaN operand quieted;
    the encodings."""
    out = L.invalid_out(out, invalid, fmt, K)
    return from_encoding_planes(L.nan_out(out, A, B, fmt, K))


def addsub(a_bits, b_bits, fmt, mode, ftz, negate_b):
    K = Consts(len(a_bits))
    p, sp_, P, W = _sizes(fmt)
    T = 8 * W - 1 - sp_                        # the hidden bit's place
    tb = (fmt.width - 1) % 8
    A, B = L.unpack(a_bits, fmt, K, key=True), L.unpack(b_bits, fmt, K, key=True)
    btop = alu.xor(B.top, K(1 << tb)) if negate_b else B.top
    swap = words.less(A.key, B.key, K)
    if ftz:
        # flush-to-zero without zeroing operand bytes: a subnormal small
        # operand is shifted out whole (no hidden bit, so nothing survives a
        # full-width shift) with its sticky suppressed (right-aligned formats,
        # whose cap is below T: its bytes are zeroed instead, see ``flush``);
        # a subnormal big operand means both are: the result is a zero
        # (forced below)
        keep_s = words.select_byte(swap, A.nze, B.nze)          # small operand is normal
        big_z = alu.flag_not(words.select_byte(swap, B.nze, A.nze))
    sig_b, sig_s = words.select_changed(swap, B.sig, A.sig), words.select_changed(swap, A.sig, B.sig)
    e_b, e_s = words.select_changed(swap, B.e1, A.e1), words.select_changed(swap, A.e1, B.e1)
    s_top = words.select_byte(swap, btop, A.top)
    x = alu.xor(A.top, btop)
    if tb == 7:
        mask = alu.sign(x)
        subf = alu.flag_from(mask)
    else:
        subf = words.bit_flag(x, tb, K)
        mask = words.select_byte(subf, K(0xFF), K(0))
    spec = alu.flag_or(A.sp, B.sp)             # the larger operand is inf or NaN
    if e_b[1] is e_s[1]:
        d = [alu.sub(e_b[0], e_s[0], K.f0())[0], K(0)]
    else:
        d, _ = words.sub_chain(e_b, e_s, K.f0())
    # shift cap: the small operand's top bit at or below bit 6 - e of the guard
    # byte (T - C <= 6 - e, e = exact_bits: 5 for the round bit) rounds like any
    # longer shift (the top e bits stay exact through a 1-bit normalisation)
    C = 8 * W - 1 if sp_ == 0 else step_cap(p + 1 + R_.exact_bits(mode))
    big = words.less(K.word(C, 2), d, K) if d[1] is not K(0) else alu.compare(K(C), d[0], K.f0())
    full = alu.flag_or(big, spec)
    flush = ftz and C < T       # a C-place shift leaves a subnormal's bits: zero them
    if ftz and not flush:
        full = alu.flag_or(full, alu.flag_not(keep_s))
    elif flush:
        sig_s = sig_s[:1] + words.move_changed(alu.flag_not(keep_s), [K(0)] * P, sig_s[1:])
    amt = words.select_byte(full, K(C), d[0])
    sig_s = L.align(sig_s, amt, K, C.bit_length(), spec,   # spec lanes: overridden
                    keep=keep_s if ftz and not flush else None)
    R, c = words.add_chain(sig_b, words.xor_word(sig_s, mask), subf)
    if sp_ == 0:
        ovf = alu.flag_and(c, alu.flag_not(subf))
        R, cin = words.shift1_masked_word(ovf, R, ovf, left=False, bits=1)
    else:
        # the carry lands on bit T+1 inside the word (a difference stays below
        # it); the bit shifted in is subf, 0 where ovf (spec lanes: overridden)
        ovf = alu.compare(K((1 << (p % 8)) - 1), R[-1], spec)
        R, cin = words.shift1_masked_word(ovf, R, subf, left=False, bits=1)
    R[0] = alu.or_(R[0], cin)
    e0, c2 = alu.add(e_b[0], K(0), ovf)
    e1 = [e0, K(0) if e_b[1] is K(0) else alu.add(e_b[1], K(0), c2)[0]]
    nbits = T + 1
    if ftz:
        R, flags, _ = L.normalise(R, K, p, seed=spec, nbits=nbits)   # spec lanes: overridden
        e1, _ = words.sub_chain(e1, [L.step_count(flags, K), K(0)], K.f0())
        zr = alu.compare(R[-1], K(1), spec)                   # top byte 0: exact zero
        zr = alu.flag_and(alu.flag_or(zr, big_z), alu.flag_not(spec))
    elif e1[1] is K(0):
        # the room cap works on e1 itself (a byte here); spec lanes are
        # overridden, so spec seeds the compare chains
        R, e0 = L.normalise_room(R, e1[0], K, p, spec, nbits)
        # R < 1: exact zero (spec lanes may have shifted: keep them out)
        zr = words.compare_chain(R, [K(1)] + [K(0)] * (W - 1), spec)
        zr = alu.flag_and(zr, alu.flag_not(spec))
        e1 = [alu.move_masked(zr, K(0), e0), K(0)]
    else:
        S = (1 << len(power_steps(p))) - 1
        if e1[1] is K(0):
            bigr = alu.compare(K(S), e1[0], K.f0())
            room0 = words.select_byte(bigr, K(S), e1[0])
            base = [alu.sub(e1[0], room0, K.f0())[0], K(0)]
        else:
            bigr = words.less(K.word(S, 2), e1, K)
            room0 = words.select_byte(bigr, K(S), e1[0])
            base, _ = words.sub_chain(e1, [room0, K(0)], K.f0())
        R, flags, room = L.normalise(R, K, p, room0, nbits=nbits)
        if base[1] is K(0):
            e1 = [alu.add(base[0], room, K.f0())[0], K(0)]
        else:
            e1, _ = words.add_chain(base, [room, K(0)], K.f0())
        zr = words.lt_pow2(R, 0, K)                         # R < 1: exact zero
        e1 = words.move_changed(zr, [K(0), K(0)], e1)
    sgn = L.sign_of(s_top, fmt, K)
    zs = alu.flag_and(zr, subf)
    sgn = alu.move_masked(zs, K((1 << tb) if R_.zero_sum_negative(mode) else 0), sgn)
    out = L.pack_sum(sgn, e1, R, fmt, mode, ftz, K, zero=zr, spec=spec)
    invalid = alu.flag_and(alu.flag_and(A.sp, B.sp), subf)
    return _finish(out, invalid, A, B, fmt, K)


def mul(a_bits, b_bits, fmt, mode, ftz):
    K = Consts(len(a_bits))
    p, sp_, P, W = _sizes(fmt)
    # one operand with its hidden bit on the top bit of P bytes (the
    # normalised one, or a left-aligned unpack), the other right-aligned:
    # the product's top bit is then 8(P-1) + T (+1), so R is acc[P-1:] as in
    # the byte-aligned case
    A = L.unpack(a_bits, fmt, K, not ftz, left=ftz)
    B = L.unpack(b_bits, fmt, K, not ftz)
    sgn = L.sign_of(alu.xor(A.top, B.top), fmt, K)
    sa, sb = A.sig[1:], B.sig[1:]
    lz = None
    if not ftz:
        # only one operand can need normalising for a representable product:
        # normalise b's significand if a is normal, else a's (to the top bit
        # of its P bytes: lz counts s extra places, folded into cst)
        N, O = words.select_changed(A.nze, sb, sa), words.select_changed(A.nze, sa, sb)
        N, flags, _ = L.normalise(N, K, 8 * P - 1)
        lz = L.step_count(flags, K)
    else:
        N, O = sa, sb
    acc = product_bytes(N, O, K)
    f = alu.compare(acc[-1], K(0x80 >> sp_), K.f0())    # top product bit clear
    low = acc[:P - 1]                             # below the guard byte: sticky only
    st = words.or_all(low) if low else None
    R, _ = words.shift1_masked_word(f, acc[P - 1:], K.f0(), left=True, bits=1)
    if st is not None:
        R[0] = alu.or_masked(alu.compare(K(0), st, K.f0()), R[0], K(1))
    # e1 = ea1 + eb1 + 2 - bias - f (- lz); with ftz ea1 = efa - 1 (normal lanes)
    ea, eb = (A.ef, B.ef) if ftz else (A.e1, B.e1)
    spec = alu.flag_or(A.sp, B.sp)
    lo, c = alu.add(ea[0], eb[0], K.f0())
    hi = c            # the exponents are one byte: mul runs here only with <= 8 exponent bits
    cs = fmt.bias - (0 if ftz else 2 + sp_)
    cst = cs & 0xFFFF
    # cst + lz lies in [cs + s, cs + 8P - 1] (lz >= s: the hidden bit starts at p-1)
    fold = lz is not None and cs + sp_ >= 0 and cs + 8 * P - 1 < 256
    if fold:                   # subtract cst + lz in one chain (spec lanes: e1 forced below)
        cl, _ = alu.add(K(cst), lz, spec)
        lo, b = alu.sub(lo, cl, f)
        cst = 0
    else:
        lo, b = alu.sub(lo, K(cst & 0xFF), f)
    hi, _ = alu.sub(hi, K(cst >> 8), b)
    e1 = [lo, hi]
    if not ftz:
        if not fold:
            e1, _ = words.sub_chain(e1, [lz, K(0)], K.f0())
        # N is normalised, so a nonzero product has a bit at or above 8(P-1)
        zero = words.lt_pow2(acc[P - 1:], 0, K)
        e1 = L.force_huge(e1, spec, K)
        R, e1 = L.denormalise(R, e1, K, L.denorm_cap(fmt, mode))
    else:
        zero = alu.flag_or(alu.flag_not(A.nze), alu.flag_not(B.nze))
        e1 = L.force_huge(e1, spec, K)
    # zero lanes that are also special (inf * 0) get the infinity, then the NaN
    out = L.pack_scaled(sgn, e1, R, fmt, mode, ftz, K, zero=zero, force_inf=spec)
    return _finish(out, alu.flag_and(spec, zero), A, B, fmt, K)


def div(a_bits, b_bits, fmt, mode, ftz):
    K = Consts(len(a_bits))
    p, sp_, P, W = _sizes(fmt)
    # IEEE: both significands normalised to the top bit of P bytes; ftz: both
    # right-aligned (hidden bit at p-1): either way the same quotient
    A, B = L.unpack(a_bits, fmt, K, not ftz), L.unpack(b_bits, fmt, K, not ftz)
    sgn = L.sign_of(alu.xor(A.top, B.top), fmt, K)
    sa, sb = A.sig[1:], B.sig[1:]
    e1, _ = words.sub_chain(A.ef, B.ef, K.f0()) if ftz else words.sub_chain(A.e1, B.e1, K.f0())     # ea1 - eb1
    if not ftz:
        sa, fa, _ = L.normalise(sa, K, 8 * P - 1)
        sb, fb, _ = L.normalise(sb, K, 8 * P - 1)
        e1, _ = words.sub_chain(e1, [L.step_count(fa, K), K(0)], K.f0())
        e1, _ = words.add_chain(e1, [L.step_count(fb, K), K(0)], K.f0())
        zero_a = alu.flag_not(alu.flag_from(alu.sign(sa[-1])))
        zero_b = alu.flag_not(alu.flag_from(alu.sign(sb[-1])))
    else:
        zero_a, zero_b = alu.flag_not(A.nze), alu.flag_not(B.nze)
    # non-restoring division: remainder = P bytes + its sign in the flag;
    # p + 1 + e quotient bits (e = exact_bits: e exact bits below the last one)
    e = R_.exact_bits(mode)
    r, bo = words.sub_chain(sa, sb, K.f0())
    nonneg = alu.flag_not(bo)
    QB = (p + 1 + e + 7) // 8
    Q = [K(0)] * QB
    Q[:1] = words.shift_in(Q[:1], nonneg)
    for t in range(2, p + 2 + e):
        c, sin, nr = nonneg, K(0), []
        for i, (x, y) in enumerate(zip(r, sb)):
            v, c, sin = alu.divstep(x, sin, y, c, nonneg, top=(i == P - 1))
            nr.append(v)
        r, nonneg = nr, c
        # after t quotient bits only the low ceil(t/8) bytes can be nonzero
        live = (t + 7) // 8
        Q[:live] = words.shift_in(Q[:live], nonneg)
    # sticky: the true remainder (r, or r + sb when negative) is nonzero
    back = [alu.move_masked(nonneg, K(0), y) for y in sb]
    rb, _ = words.add_chain(r, back, K.f0())
    sticky = alu.flag_not(words.lt_pow2(rb, 0, K))
    T = 8 * W - 1 - sp_
    R = words.shl_bytes(Q, T - p - e, W, K)                # quotient bit p+e -> bit T (7-e places)
    f = alu.compare(R[-1], K(0x80 >> sp_), K.f0())
    R, _ = words.shift1_masked_word(f, R, K.f0(), left=True, bits=1)
    R[0] = alu.or_masked(sticky, R[0], K(1))
    # e1 = ea1 - eb1 + bias - 1 - f
    cst = (fmt.bias - 2) & 0xFFFF
    e1, _ = words.add_chain(e1, [K(cst & 0xFF), K(cst >> 8)], alu.flag_not(f))
    zero_res = alu.flag_or(zero_a, B.sp)
    inf_res = alu.flag_or(A.sp, zero_b)
    e1 = L.force_huge(e1, inf_res, K)
    if not ftz:
        R, e1 = L.denormalise(R, e1, K, L.denorm_cap(fmt, mode))
    out = L.pack_scaled(sgn, e1, R, fmt, mode, ftz, K, zero=zero_res, force_inf=inf_res)
    invalid = alu.flag_or(alu.flag_and(zero_a, zero_b), alu.flag_and(A.sp, B.sp))
    return _finish(out, invalid, A, B, fmt, K)


def sqrt(a_bits, fmt, mode, ftz):
    K = Consts(len(a_bits))
    p, sp_, P, W = _sizes(fmt)
    A = L.unpack(a_bits, fmt, K, not ftz)
    sa = A.sig[1:]                               # the p-bit integer significand
    e1 = A.e1 if not ftz else A.ef               # ftz: e1 + 1 = ef (normal lanes)
    if not ftz:
        sa, fa, _ = L.normalise(sa, K, p - 1, nbits=p)
        e1, _ = words.sub_chain(e1, [L.step_count(fa, K), K(0)], K.f0())
        if sp_ == 0:
            zero_a = alu.flag_not(alu.flag_from(alu.sign(sa[-1])))
        else:
            zero_a = alu.compare(sa[-1], K(0x80 >> sp_), K.f0())
    else:
        zero_a = alu.flag_not(A.nze)
    # unbiased exponent ue = e1 + 1 - bias; odd -> significand doubled
    cst = ((0 if ftz else 1) - fmt.bias) & 0xFFFF
    ue, _ = words.add_chain(e1, [K(cst & 0xFF), K(cst >> 8)], K.f0())
    odd = alu.flag_from(ue[0])
    # Kr = p + e root bits (e = exact_bits: e exact bits below the last one): the
    # recurrence gives floor(sqrt(V * 2**Kr)), so V is the radicand times 2**(e-1)
    e = R_.exact_bits(mode)
    Kr = p + e
    RB = (Kr + 3 + 7) // 8
    V, _ = words.shift1_masked_word(odd, list(sa) + [K(0)] * (RB - P), K.f0(), left=True, bits=1)
    if e > 1:
        V = words.shl_bytes(V, e - 1, RB, K)
    F, V, q = sqrt_digits(V, Kr, K)
    # true remainder: V, or V + F + 1 when negative
    back = [alu.move_masked(q, K(0), y) for y in F]
    vb, _ = words.add_chain(V, back, alu.flag_not(q))
    sticky = alu.flag_not(words.lt_pow2(vb, 0, K))
    R = words.shl_bytes(F, 8 * W - 1 - sp_ - Kr, W, K)     # F = 2*root: root bit Kr-1 -> bit T
    R[0] = alu.or_masked(sticky, R[0], K(1))
    # result e1 = floor(ue / 2) + bias - 1
    h = [alu.funnel(ue[1], ue[0], 1), alu.funnel(alu.sign(ue[1]), ue[1], 1)]
    cst = (fmt.bias - 1) & 0xFFFF
    e1, _ = words.add_chain(h, [K(cst & 0xFF), K(cst >> 8)], K.f0())
    # small-exponent formats (bias < p or so): the e1 of a zero operand (its
    # normalisation shifted every step) or of a subnormal result is negative
    b = fmt.bias
    e1_zero = ((1 - b - sum(power_steps(p - 1))) >> 1) + b - 1
    e1_sub = ((1 - b - (p - 1)) >> 1) + b - 1       # the smallest subnormal's root
    denorm = not ftz and e1_sub < 0
    keep = None
    nza = alu.flag_not(zero_a)
    if not ftz and not denorm and e1_zero < 0:
        keep = nza                     # a zero operand's negative e1: no overflow
    neg = alu.flag_and(alu.flag_from(alu.sign(A.top)) if (fmt.width - 1) % 8 == 7
                       else words.bit_flag(A.top, (fmt.width - 1) % 8, K), nza)
    inf_res = alu.flag_or(A.sp, neg)
    e1 = L.force_huge(e1, inf_res, K)
    if denorm:
        R, e1 = L.denormalise(R, e1, K, L.denorm_cap(fmt, mode))
    sgn = alu.move_masked(nza if keep is not None else alu.flag_not(zero_a), K(0),
                          L.sign_of(A.top, fmt, K))
    out = L.pack_scaled(sgn, e1, R, fmt, mode, ftz, K, zero=zero_a, force_inf=inf_res,
                        ovf_lanes=keep)
    return _finish(out, neg, A, None, fmt, K)

"""The byte layout of the float programs: a significand of whole bytes over
one guard byte, and the steps the byte-layout programs (``byte_ops``) share.

Formats: p % 8 == 0 (binary32, bfloat16: the significand left-aligned, hidden
bit on the top bit) and p % 8 != 0 with p <= 24 and at most 8 exponent bits
(binary16, float<4,3>, ...: the significand right-aligned); mul and div only
with at most 8 exponent bits (``denormalise`` and the packing of a product or
quotient assume |e1| < 256).  binary64 and the rest run ``generic``; the
table in ``programs`` says which runs where.

* Layout: a significand is W = ceil(p/8) + 1 bytes, the p bits at bits
  [8, 8+p) with the hidden bit at T = p + 7 (the top bit when p % 8 == 0; the
  s = -p mod 8 bits above it are zero), and one whole guard byte R[0] below
  the last significand bit (round bit = bit 7, sticky jammed into the low
  bits).  The exponent register holds ``e1 = biased exponent - 1`` (0 for
  zeros and subnormals) as a 2-byte signed word, so packing is ONE add chain
  ``(e1 << m) + (R >> 8) + round_carry``: the hidden bit carries into the
  exponent field (a subnormal with e1 = 0 packs with field 0), and a rounding
  carry out of the significand bumps the exponent for free.  For p % 8 != 0
  e1 is funnel-shifted to bit m = p - 1 (whole bytes when m % 8 == 0).  The
  round carry of nearest-even is a single compare: ``R0 + lsb > 0x80``.
* Unpacking (``unpack``): the exponent is funnelled down from bit m % 8 (and
  masked); the top significand byte is the fraction bits plus the hidden bit
  (``and`` + masked ``or``; a flag byte alone when m % 8 == 0).  Where the
  exponent lies in the top byte, add reads it off the order-key byte (one
  shift, no mask); mul/div/sqrt build no key.  ``unpack`` tests sp first
  (``mask-1 < ef``) and seeds the nonzero test with it.
* Conditional work is *enable-masked* (``alu.move_masked``,
  ``words.shift1_masked_word``, ``or_masked``, ``sub_masked``): the plain
  instruction's cost, no select.
* Variable shifts are binary masked steps.  Whole-byte steps (16, 8) are
  masked byte moves (no funnels; bytes falling off are OR-ed into a sticky
  byte); bit steps (4, 2, 1) are one masked ``shift1`` chain each.  We
  evaluated doing the 0..7-bit part with the 8x8 multiplier (multiply each
  byte by a per-lane 2**k, OR the hi/lo halves): by our count, building 2**k
  per lane (~20 cycles) plus the multiplies and ORs (~18) costs about what
  the three masked chains cost (~36 on 4 bytes), so the simpler chains stay.
* Specials ride the datapath: an infinite operand forces a huge exponent
  (``force_huge``), so the overflow override (needed anyway) produces the
  infinity; invalid lanes then get the default-NaN bits OR-ed in
  (``invalid_out``); finally the first NaN operand, quieted, is moved in
  (``nan_out``, enable-masked).
* "Don't-care seeds": a compare chain's borrow-in, or the bit a masked shift
  brings in, is a flag already at hand that is 0 in every lane whose result
  is used (spec lanes are overridden later; na lanes take a's NaN), saving
  the 1-cycle flag clear.
"""

from __future__ import annotations

import numpy as np

from .. import alu, words
from .. import rounding as R_
from ..byteplanes import encoding_planes
from ..float_format import FloatFormat
from .common import Unpacked, aligned, power_steps, step_cap


def key_shape(fmt):
    """How the top byte of the order key is formed (see ``unpack``)."""
    tb = (fmt.width - 1) % 8
    if fmt.exp_bits == 8 and fmt.man_bits // 8 == fmt.nbytes - 2:
        return "ef"
    return "shl" if tb == 7 else "and"


def key_const(v, fmt):
    """The order key (list of byte values) of the encoding magnitude ``v``."""
    nb, tb = fmt.nbytes, (fmt.width - 1) % 8
    b = [(v >> (8 * i)) & 0xFF for i in range(nb)]
    shape = key_shape(fmt)
    if shape == "ef":
        b[-1] = (v >> fmt.man_bits) & 0xFF
    elif shape == "shl":
        b[-1] = (b[-1] << 1) & 0xFF
    else:
        b[-1] &= (1 << tb) - 1
    return b


def unpack(bits, fmt: FloatFormat, K, e1=True, left=False, key=False):
    """Exponent field ``ef``, flags ``nze`` (ef != 0) and ``sp`` (ef all ones),
    ``e1`` = ef - nze, the significand ``sig`` (W bytes, byte 0 the zero guard
    byte, hidden bit at bit p-1 of sig[1:]; with ``left`` at the top bit of
    sig[1:] instead), ``hb`` the hidden bit's value in the top byte, the top
    encoding byte ``top`` (holds the sign) and, with ``key``, an order key
    (bytes whose unsigned order is the order of the magnitudes)."""
    nb, m, eb = fmt.nbytes, fmt.man_bits, fmt.exp_bits
    j, r = divmod(m, 8)                          # exponent lsb: byte j, bit r
    X = encoding_planes(bits, nb)
    u = Unpacked()
    u.X, u.top = X, X[-1]
    EB = (eb + 7) // 8
    shape = key_shape(fmt)
    tb = (fmt.width - 1) % 8
    kt = None
    if key and shape == "shl":
        kt = alu.funnel(X[-1], K(0), 7)
    elif key and shape == "and":
        kt = alu.and_(X[-1], K((1 << tb) - 1))
    if kt is not None and EB == 1 and j == nb - 1:
        # the exponent lies in the top byte: the key byte is it without the
        # sign, so one shift reads it off
        sh = r + (shape == "shl")
        ef = [kt if sh == 0 else alu.funnel(K(0), kt, sh)]
    else:
        ef = [X[j + i] if r == 0 else
              alu.funnel(X[j + 1 + i] if j + 1 + i < nb else K(0), X[j + i], r)
              for i in range(EB)]
        rest = eb - 8 * (EB - 1)
        if rest < 8:
            ef[-1] = alu.and_(ef[-1], K((1 << rest) - 1))
    if EB == 1:
        u.sp = alu.compare(K(fmt.exp_mask - 1), ef[0], K.f0())     # ef > mask - 1
        u.nze = alu.compare(K(0), ef[0], u.sp)                      # ef > 0 (sp lanes: ef > 0)
    else:
        c = K.f0()
        for x in ef:
            c = alu.compare(K(0), x, c)
        u.nze = c
        c = K.f0()
        for i, x in enumerate(ef):
            c = alu.compare(x, K((fmt.exp_mask >> (8 * i)) & 0xFF), c)
        u.sp = alu.flag_not(c)
    u.ef = ef + [K(0)] if EB == 1 else ef
    if e1:                                       # e1 = ef - nze (flush-to-zero
        e1, b = [], u.nze                        # callers use ef - 1 instead:
        for x in ef:                             # subnormal lanes become zeros)
            y, b = alu.sub(x, K(0), b)
            e1.append(y)
        u.e1 = e1 + [K(0)] if EB == 1 else e1
    if r == 7:
        u.sig, u.hb = [K(0)] + X[:j] + [alu.or_masked(u.nze, X[j], K(0x80))], 0x80
    elif left:
        # (X[i]:X[i-1]) >> (r+1): the fraction moved to the top; the exponent
        # lsb lands on bit 7 and becomes the hidden bit (ef = 0: it is 0)
        lo = [K(0)] + X[:j]
        sig = [alu.funnel(X[i], lo[i], r + 1) for i in range(j + 1)]
        sig[-1] = alu.or_masked(u.nze, sig[-1], K(0x80))
        u.sig, u.hb = [K(0)] + sig, 0x80
    elif r == 0:
        u.sig, u.hb = [K(0)] + X[:j] + [u.nze], 1       # the flag is a 0/1 byte
    else:
        t = alu.and_(X[j], K((2 << r) - 1))              # fraction + exponent lsb
        u.sig, u.hb = [K(0)] + X[:j] + [alu.or_masked(u.nze, t, K(1 << r))], 1 << r
    if key:
        u.key = X[:-1] + [ef[0] if shape == "ef" else kt]
    return u


def isnan(u, fmt, K, seed=None):
    """Flag: exponent all ones and fraction nonzero (sig > hidden bit alone).
    ``seed`` (default a cleared flag): the chain's borrow-in; a flag that is 1
    only in lanes where the caller ignores the answer."""
    c = K.f0() if seed is None else seed
    for x in u.sig[1:-1]:
        c = alu.compare(K(0), x, c)
    return alu.flag_and(u.sp, alu.compare(K(u.hb), u.sig[-1], c))


def shift_right(S, amt, K, nbits):
    """S >> amt (amt a byte < 2**nbits) with the bits shifted out jammed into bit 0."""
    W = len(S)
    flags = words.bits_of(amt, nbits)
    z = K(0)
    st = z
    A, known0 = words.as_rows(S, K)
    for j in reversed(range(nbits)):
        k, f = 1 << j, flags[j]
        q, r = divmod(k, 8)
        if r == 0:
            for i in range(min(q, W)):
                if not known0[i]:
                    st = alu.move_masked(f, A[i], st) if st is z else alu.or_masked(f, st, A[i])
            src = np.zeros_like(A)
            src[:W - q] = A[q:]
            rows = [i for i in range(W) if not (known0[i] and (i + q >= W or known0[i + q]))]
            A = words.move_masked_rows(f, src, A, rows)
            known0 = [known0[i] and (i + q >= W or known0[i + q]) for i in range(W)]
        else:
            A, cin = words.shift1_masked_rows(f, A, K.f0(), left=False, bits=r)
            st = alu.or_masked(f, st, cin)
            known0 = [False] * W
    nz = alu.compare(z, st, K.f0())
    S = list(A)
    S[0] = alu.or_masked(nz, S[0], K(1))
    return S


def align(S, amt, K, nbits, fill=None, keep=None):
    """S >> amt (amt a byte < 2**nbits) with the bits shifted out jammed into
    bit 0, for a word whose low (guard) byte S[0] is zero: the bit steps
    (1, 2, 4) go first and land in the guard byte whole, so only the byte
    steps (8, 16, ...) collect sticky bytes.  ``fill`` (default a cleared
    flag): the bit shifted in at the top and the seed of the sticky test; a
    flag that is 1 only in lanes whose result the caller discards.  ``keep``:
    where 0, no sticky bit is jammed (flush-to-zero of a subnormal operand)."""
    W = len(S)
    flags = words.bits_of(amt, nbits)
    A, known0 = words.as_rows(S, K)
    if not known0[0]:
        raise ValueError("align needs a word whose low byte is the constant 0")
    for j in range(min(3, nbits)):
        A, _ = words.shift1_masked_rows(flags[j], A, K.f0() if fill is None else fill,
                                      left=False, bits=1 << j)
    z = K(0)
    st = z
    for j in reversed(range(3, nbits)):
        k, f = 1 << j, flags[j]
        q = k // 8
        for i in range(min(q, W)):
            st = alu.move_masked(f, A[i], st) if st is z else alu.or_masked(f, st, A[i])
        src = np.zeros_like(A)
        src[:W - q] = A[q:]
        A = words.move_masked_rows(f, src, A, range(W))
    S = list(A)
    if st is not z:
        jam = alu.compare(z, st, K.f0() if fill is None else fill)
        if keep is not None:
            jam = alu.flag_and(jam, keep)
        S[0] = alu.or_masked(jam, S[0], K(1))
    return S


def normalise(R, K, maxshift, room=None, seed=None, nbits=None):
    """Shift R left until its top bit (bit ``nbits`` - 1, default the word's
    top bit; the bits above it must be 0) is set, at most ``maxshift`` places in
    all (binary masked steps); with ``room`` (a byte) each step also needs
    room >= its size and takes it from room.  ``seed`` (default a cleared
    flag): the borrow-in of the zero tests and the bit shifted in, a flag that
    is 1 only in lanes whose result the caller discards.  Returns (R, step
    flags, room)."""
    W = len(R)
    nbits = 8 * W if nbits is None else nbits
    A, known0 = words.as_rows(R, K)
    flags = []
    for k in power_steps(maxshift):
        if seed is None:
            f = words.lt_pow2(list(A), nbits - k, K)
        else:
            q, r = divmod(nbits - k, 8)
            f = words.compare_chain(list(A[q:]), [K(1 << r)] + [K(0)] * (W - q - 1), seed)
        if room is not None:
            ok = alu.compare(K(k - 1), room, K.f0())           # k - 1 < room
            f = alu.flag_and(f, ok)
            room = alu.sub_masked(f, room, K(k - 1), ok)     # room - (k-1) - 1
        A, known0 = left_step(f, A, known0, k, seed, K)
        flags.append(f)
    return list(A), flags, room


def normalise_room(R, e1, K, maxshift, borrow, nbits=None):
    """Shift R left until its top bit is set or the one-byte exponent ``e1``
    would go below 0 (binary masked steps: a step of k is taken where the top
    k bits are zero and e1 >= k, and takes k from e1).  That is a shift of
    min(leading zeros, e1), so subnormal results come out exact with e1 = 0.
    ``borrow``: a flag that is 0 in every lane whose result is used (it seeds
    the compare chains and is the bit shifted in, instead of a cleared flag;
    where it is 1, R and e1 come out as garbage).  Returns (R, e1)."""
    W = len(R)
    nbits = 8 * W if nbits is None else nbits      # the top bit's place + 1
    A, known0 = words.as_rows(R, K)
    for k in power_steps(maxshift):
        q, r = divmod(nbits - k, 8)
        tz = words.compare_chain(list(A[q:]), [K(1 << r)] + [K(0)] * (W - q - 1), borrow)
        ok = alu.compare(K(k), e1, tz)                      # k < e1 + tz: e1 >= k where tz
        f = alu.flag_and(tz, ok)
        e1 = alu.sub_masked(f, e1, K(k - 1), f)   # e1 - (k-1) - 1 where f
        A, known0 = left_step(f, A, known0, k, borrow, K)
    return list(A), e1


def left_step(f, A, known0, k, fill, K):
    """One masked step of a left shifter on a 2-D word: where ``f``, shift by
    k (whole bytes: masked byte moves, skipping rows known to stay 0; else a
    masked ``shift1`` chain bringing in ``fill``, None: a cleared flag).
    Returns (A, known0)."""
    W = len(A)
    q, r = divmod(k, 8)
    if r == 0:
        src = np.zeros_like(A)
        src[q:] = A[:W - q]
        rows = [i for i in range(W) if not (known0[i] and (i - q < 0 or known0[i - q]))]
        A = words.move_masked_rows(f, src, A, rows)
        return A, [known0[i] and (i - q < 0 or known0[i - q]) for i in range(W)]
    A, _ = words.shift1_masked_rows(f, A, K.f0() if fill is None else fill, left=True, bits=r)
    return A, [False] * W


def step_count(flags, K):
    """The byte sum of k over the taken steps (flags of steps 2**n .. 1)."""
    lz = flags[0]                       # a flag is a 0/1 byte already
    for f in flags[1:]:
        lz, _ = alu.shift1(lz, f, left=True, bits=1)
    return lz


def round_carry(R0, R1, sflag, mode, K):
    """Carry into the last significand bit: the guard byte R0 rounded by mode
    (``rounding.micro_increment`` on a ``GuardByte``; the lsb, bit 0 of R1,
    is loaded only when the mode reads it; a never-increment is a cleared
    flag, the packing add chain's carry-in)."""
    rc = R_.micro_increment(mode, R_.GuardByte(R0, K), sflag, lambda: alu.flag_from(R1))
    return K.f0() if rc is False else rc


def sign_flag(sgn, K):
    """Flag: the sign byte ``sgn`` (only the sign bit possibly set) is nonzero."""
    return alu.compare(K(0), sgn, K.f0())


def _round_and_add(sgn, e1, R, fmt, mode, K):
    """Round R at its guard byte and pack with e1: the one add chain
    ``(e1 << m) + (R >> 8) + round_carry``.  Returns (encoding bytes without
    the sign, the sign flag or None where the mode does not read it)."""
    nb, m, W = fmt.nbytes, fmt.man_bits, len(R)
    j, r = divmod(m, 8)
    # the sign flag, for the modes whose rounding or overflow reads it, and (as the
    # programs always have: it is in their cycle counts) for "zero", which never rounds up
    sflag = sign_flag(sgn, K) if R_.reads_sign(mode) or not R_.may_increment(mode) else None
    rc = round_carry(R[0], R[1], sflag, mode, K)
    ext = alu.sign(e1[1]) if nb - j > 3 else K(0)
    ee = list(e1) + [ext]
    if r == 0:                                   # e1 << m: whole bytes
        E = [K(0)] * j + [ee[i - j] if i - j < len(ee) else ext for i in range(j, nb)]
    else:
        E = [K(0)] * j + [alu.funnel(e1[0], K(0), 8 - r)]
        for i in range(j + 1, nb):
            E.append(alu.funnel(ee[i - j] if i - j < len(ee) else ext, ee[i - j - 1], 8 - r))
    out, _ = words.add_chain([R[i + 1] if i + 1 < W else K(0) for i in range(nb)], E, rc)
    return out, sflag


def _e1_overflow(e1, fmt, K):
    """Flag: e1 >= the all-ones field - 1 (the result overflows; read as
    unsigned, so a negative e1 counts as overflow too)."""
    mx = fmt.exp_mask - 1
    if e1[1] is K(0) and mx < 0xFF:
        return alu.compare(K(mx - 1), e1[0], K.f0())          # e1 > mx - 1
    return alu.flag_not(words.compare_chain(list(e1), [K(mx & 0xFF), K(mx >> 8)], K.f0()))


def _e1_negative(e1):
    return alu.flag_from(alu.sign(e1[1]))


def _tiny_packed(out, fmt, K):
    """Flag: the packed encoding (sign not yet in) has exponent field 0."""
    tb = (fmt.width - 1) % 8
    lo = words.lt_pow2(out, fmt.man_bits, K)
    hi = (alu.flag_from(alu.sign(out[-1])) if tb == 7
          else alu.flag_not(alu.compare(out[-1], K(1 << tb), K.f0())))
    return alu.flag_or(lo, hi)


def _override(out, sgn, zf, ovf, force_inf, sflag, fmt, mode, K):
    """Signed zero where ``zf`` (None: nowhere), the overflow result where
    ``ovf`` (infinity or the largest finite by mode; infinity where
    ``force_inf``), then the sign byte OR-ed in."""
    nb = fmt.nbytes
    if zf is not None:
        out = words.move_changed(zf, [K(0)] * nb, out)
    inf, mxb = K.word(fmt.inf_bits, nb), K.word(fmt.max_bits, nb)
    positive = one = None
    if sflag is not None:
        # where the program holds the sign it forms both overflow flags up front, "toward
        # +inf" and "always" (as it always has: they are in its cycle counts)
        positive, one = alu.flag_not(sflag), K.f1()
    to_inf = R_.micro_overflow_to_inf(mode, sflag, positive)
    if to_inf is True and one is not None:
        to_inf = one                   # half_up: selected by the set flag
    if to_inf is True:
        ob = inf
    else:
        to_inf = force_inf if to_inf is False else alu.flag_or(to_inf, force_inf)
        ob = words.select_changed(to_inf, inf, mxb)
    out = words.move_changed(ovf, ob, out)
    out[-1] = alu.or_(out[-1], sgn)
    return out


def pack_sum(sgn, e1, R, fmt, mode, ftz, K, zero, spec):
    """Encoding of the sum (-1)**s * R * 2**(e1 + 1 - bias - (8W-1)), rounded
    (add/sub).  ``sgn``: a byte holding only the sign bit.  A sum below
    2**emin is a multiple of the smallest subnormal, hence exact: with ``ftz``
    the tiny results are those with e1 < 0 (flushed to signed zero, with the
    ``zero`` lanes: exact zero sums; ``zero`` is unused without ftz).
    ``spec`` (an infinite or NaN operand): forced to overflow, to infinity in
    every mode, whatever e1 holds there."""
    out, sflag = _round_and_add(sgn, e1, R, fmt, mode, K)
    ovf = _e1_overflow(e1, fmt, K)
    zf = None
    if ftz:
        neg = _e1_negative(e1)
        ovf = alu.flag_and(ovf, alu.flag_not(neg))
        zf = alu.flag_or(zero, neg)
    ovf = alu.flag_or(ovf, spec)
    return _override(out, sgn, zf, ovf, spec, sflag, fmt, mode, K)


def pack_scaled(sgn, e1, R, fmt, mode, ftz, K, zero, force_inf, ovf_lanes=None):
    """Encoding of the product, quotient or root (-1)**s * R * 2**(e1 + 1 -
    bias - (8W-1)), rounded (mul/div/sqrt).  ``zero``: lanes forced to signed
    zero; ``force_inf``: lanes whose overflow result is infinity in every mode
    (their e1 forced huge: ``force_huge``); ``ovf_lanes`` (None: all): the
    lanes where the e1 overflow test counts (elsewhere e1 may be negative).
    With ``ftz`` e1 may be negative: results tiny after rounding (exponent
    field 0 once packed) become signed zeros."""
    out, sflag = _round_and_add(sgn, e1, R, fmt, mode, K)
    ovf = _e1_overflow(e1, fmt, K)
    if ovf_lanes is not None:
        ovf = alu.flag_and(ovf, ovf_lanes)
    zf = zero
    if ftz:
        ovf = alu.flag_and(ovf, alu.flag_not(_e1_negative(e1)))
        zf = alu.flag_or(zf, _tiny_packed(out, fmt, K))
    return _override(out, sgn, zf, ovf, force_inf, sflag, fmt, mode, K)


def nan_out(out, A, B, fmt, K):
    qb = fmt.man_bits - 1
    qi, qv = qb // 8, 1 << (qb % 8)
    na = isnan(A, fmt, K)
    anyn = na
    if B is not None:
        nbf = isnan(B, fmt, K, na)             # na lanes: a's NaN wins anyway
        out = words.move_changed(nbf, B.X, out)
        anyn = alu.flag_or(na, nbf)
    out = words.move_changed(na, A.X, out)
    out[qi] = alu.or_masked(anyn, out[qi], K(qv))
    return out


def invalid_out(out, invalid, fmt, K):
    tb = (fmt.width - 1) % 8
    qb = fmt.man_bits - 1
    out[-1] = alu.or_masked(invalid, out[-1], K(1 << tb))
    out[qb // 8] = alu.or_masked(invalid, out[qb // 8], K(1 << (qb % 8)))
    return out


def sign_of(top, fmt, K):
    return alu.and_(top, K(1 << ((fmt.width - 1) % 8)))


def force_huge(e1, f, K):
    """e1 := a huge positive value in lanes f (forces the overflow path)."""
    return [e1[0], alu.move_masked(f, K(0x7F), e1[1])]


def denorm_cap(fmt, mode):
    """``denormalise``'s cap: 8W - 1 (byte-aligned), else the least all-ones
    cap >= p + e (the hidden bit at p + 7; e = ``rounding.exact_bits(mode)``:
    a longer shift leaves the guard byte's top e bits 0, as the true one)."""
    p = fmt.precision
    return 8 * (p // 8 + 1) - 1 if aligned(fmt) else step_cap(p + R_.exact_bits(mode))


def denormalise(R, e1, K, C=None):
    """IEEE: e1 < 0 -> shift R right by -e1 (sticky), e1 = 0.  ``C``: the
    shift cap (default 8W - 1); any cap with (top bit of R) - C <= 6 leaves a
    nonzero R below the round bit, which rounds like any longer shift."""
    W = len(R)
    C = 8 * W - 1 if C is None else C
    neg = alu.flag_from(alu.sign(e1[1]))
    # callers' e1 > -256 (mul, div: |e1| < 256), so -e1 is its low byte negated
    t, _ = alu.sub(K(0), e1[0], K.f0())
    big = alu.compare(K(C), t, K.f0())
    amt = words.select_byte(big, K(C), t)
    amt = words.select_byte(neg, amt, K(0))
    R = shift_right(R, amt, K, C.bit_length())
    return R, [alu.move_masked(neg, K(0), e1[0]), alu.move_masked(neg, K(0), e1[1])]

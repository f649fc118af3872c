"""The microcode floating-point engine: IEEE-754 on the PE's 8-bit ALU.

Every function takes and returns 1-D ``uint64`` arrays of encodings (loading
them into byte planes is the host's job and costs nothing) and computes with
``fixedfloat.alu`` micro-ops only, so its cycles come from the cost table.
No Python control flow depends on lane values: every lane runs every step,
conditions are flags feeding enable-masked writes or selects.  Results equal
``float_fast`` bit for bit (tests check it).

Two sets of programs
--------------------
*Byte-aligned formats* (``p % 8 == 0``: binary32, bfloat16; for mul and div
only with at most 8 exponent bits) run the programs written the SIMD way, as
a PixelFlow microcoder would (seed 5.1: an 8-bit ALU with an 8x8 multiplier
and an enable flag; 6.1.3: floats are integer ops plus shifts):

* Layout: the significand is W = p/8 + 1 bytes -- the p bits in the top
  bytes, hidden bit on top, one whole guard byte below (round bit = bit 7,
  sticky jammed into the low bits).  The exponent register holds
  ``e1 = biased exponent - 1`` (0 for zeros and subnormals), so packing is
  ONE add chain ``(e1 << m) + (R >> 8) + round_carry``: the hidden bit carries
  into the exponent field (a subnormal with e1 = 0 packs with field 0), and a
  rounding carry out of the significand bumps the exponent for free.  The
  round carry of nearest-even is a single compare: ``R0 + lsb > 0x80``.
* Conditional work is *enable-masked* (``alu.move_masked``, ``shift1_masked_word``,
  ``or_masked``, ``sub_masked``): the plain instruction's cost, no select.
* Variable shifts are binary masked steps.  Whole-byte steps (16, 8) are
  masked byte moves (no funnels; bytes falling off are OR-ed into a sticky
  byte); bit steps (4, 2, 1) are one masked ``shift1`` chain each.  We
  evaluated doing the 0..7-bit part with the 8x8 multiplier (multiply each
  byte by a per-lane 2**k, OR the hi/lo halves): by our count, building
  2**k per lane (~20 cycles) plus the multiplies and ORs (~18) costs about
  what the three masked chains cost (~36 on 4 bytes), so the simpler chains
  stay.
* add/sub: order by magnitude with one compare chain over an order key (the
  low encoding bytes and the exponent byte), select big/small significands,
  align the small one (shift capped at 8W-1, sticky), add or subtract (xor
  mask + carry-in), 1-bit right shift on carry out, normalise left by masked
  steps (16, 8, 4, 2, 1; the leading-zero count is the step flags read as a
  binary number).  IEEE mode caps each step by a "room" byte (= e1, at most
  31) so subnormal results come out exact with e1 = 0; flush-to-zero skips
  the cap and flushes results with e1 < 0 (tiny sums are exact).
* mul: 3x3 (P x P) byte partial products with ``alu.mac`` (all of them: the
  low ones feed carries and the sticky), a 1-bit masked normalisation, the
  two low bytes OR-ed into the sticky.  IEEE mode normalises only the operand
  that can be subnormal (b's significand if a is normal, else a's: if both
  are subnormal the product underflows anyway) and denormalises tiny results
  with the masked-step right shifter.
* div: non-restoring division, one ``alu.divstep`` per remainder byte per
  quotient bit (p + 2 bits); the remainder is P bytes with its extra sign bit
  in the flag (``divstep(top=True)``), and the quotient register shifts only
  the bytes that already hold bits.  Sticky: the corrected remainder != 0.
* sqrt: non-restoring digit recurrence with a fixed-position partial root
  (p + 1 bits), the new root bit set by a masked OR.
* Specials ride the datapath: an infinite operand forces a huge exponent, so
  the overflow override (needed anyway) produces the infinity; invalid lanes
  then get the default-NaN bits OR-ed in; finally the first NaN operand,
  quieted, is moved in (enable-masked).

*Right-aligned formats* (``p % 8 != 0``, ``p <= 24``, at most 8 exponent
bits: binary16, float<4,3>, ...) run the same byte-layout programs with the
significand right-aligned (see "Right-aligned significands" below).

*Other formats* (binary64, any with p > 24 and p % 8 != 0, any with p % 8 != 0
and more than 8 exponent bits; mul and div of any with more than 8 exponent
bits) run the generic programs below (any p and exponent width): same ideas
with funnel shifts, ``W = ceil((p+3)/8)`` bytes and a guard field of
``8W - p >= 3`` bits:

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

Wall-clock: multi-byte chains use the word-wide forms in ``alu`` (one call =
``len(word)`` byte micro-ops, same cycles) to keep Python overhead down.

Where the cycles of the byte-layout programs are saved
------------------------------------------------------
(Current counts: ``fixedfloat.floating.table2_float_rows(fmt)``; the paper's
binary32 column beside them: ``python -m reports table2``.)

* add alignment (``_align8``): the small operand's guard byte is zero, so the
  bit steps (1, 2, 4) go first and lose nothing; only the byte steps collect
  sticky bytes (74 -> 63).
* add normalisation, IEEE (``_norm8_room``): the room cap runs on the
  one-byte e1 itself (no min(e1, 31) setup, no recombination); each step's
  e1 update is a masked ``sub`` of k-1 with the step flag as borrow-in.
* flush-to-zero add: no operand bytes are zeroed; a subnormal small operand
  is shifted out whole (it has no hidden bit) with its sticky suppressed, and
  a subnormal big operand forces a zero result.
* "Don't-care seeds": a compare chain's borrow-in, or the bit a masked shift
  brings in, is a flag already at hand that is 0 in every lane whose result
  is used (spec lanes are overridden later; na lanes take a's NaN), saving
  the 1-cycle flag clear.  (In add the spec lanes' e1 stays >= 254 - 31, so
  the flush-to-zero tiny test cannot cancel their forced overflow.)  ``_unpack8`` tests sp first (``mask-1 < ef``) and
  seeds the nonzero test with it.
* mul with flush-to-zero (``_mul_b32_ftz``, exp_bits == 8): raw exponent
  word (tiny/overflow read off the packed word after rounding, bias and sign
  in one ``sub``), sticky as a flag, overrides as per-byte masked moves.
  The nine ``mac`` partial products (108 + 3 stores) stay: the bytes below
  the guard byte feed the round bit through carries, so they cannot be
  replaced by an OR-reduction.  IEEE mul keeps the operand normaliser and the
  tiny-result denormaliser (about 75 + 90 cycles; the lz subtraction is
  folded into the bias constant, the zero test reads only the product bytes
  a normalised operand can reach, the denormaliser's amount is one byte):
  no shared-shifter scheme we found brings it near 255, because the product
  must move left (subnormal operand) or right (tiny result) and a one-way
  shifter covering both needs a pre-offset word of 7+ bytes.

Right-aligned significands (p % 8 != 0)
---------------------------------------
Formats with p % 8 != 0 and p <= 24 run the byte-layout programs with the same
word, W = ceil(p/8) + 1 bytes, but the significand *right-aligned*: the p
bits occupy bits [8, 8+p) (hidden bit at T = p + 7), the s = -p mod 8 bits
above are zero, and the guard byte is still the whole byte 0, so the round
boundary is still the byte boundary above it and the packing add chain
``(e1 << m) + (R >> 8) + round_carry`` is unchanged except that e1 is
funnel-shifted to bit m = p - 1 (whole bytes when m % 8 == 0).  Per program:

* unpack: the exponent is funnelled down from bit m % 8 (and masked); the top
  significand byte is the fraction bits plus the hidden bit (``and`` +
  masked ``or``; a flag byte alone when m % 8 == 0).  Where the exponent
  lies in the top byte, add reads it off the order-key byte (one shift, no
  mask), and mul/div/sqrt build no key.
* add/sub: the normaliser targets bit T; the sum's carry is bit T + 1 inside
  the word (a compare on the top byte; a difference never reaches it), and
  the 1-bit right shift brings in ``subf`` (0 where it shifts).  The
  alignment cap is the least 2**k - 1 >= p + 2 (a small operand whose top
  bit is at or below bit 5 rounds like any longer shift), e.g. 15 for
  binary16 instead of 23: one byte step fewer.  With flush-to-zero that cap
  no longer shifts a subnormal small operand out whole, so its P bytes are
  zeroed by masked moves instead.
* mul: one operand with its hidden bit on the top bit of its P bytes (IEEE:
  the normalised operand, normalised to the top as before; its lz counts s
  extra places, folded into the bias constant; ftz: operand a unpacked
  left-aligned by one funnel per byte), the other right-aligned: the product
  then has its top bit at 8(P-1) + T (+1), so R = acc[P-1:] exactly as in
  the byte-aligned program.  Flush-to-zero with the sign on bit 7 of the top
  byte (width % 8 == 0: binary16, 8-bit formats) runs ``_mul_raw_ftz``, the
  raw-exponent scheme of ``_mul_b32_ftz``.  The IEEE denormaliser's cap is
  the least 2**k - 1 >= p + 1.
* div: IEEE normalises both operands to the top (the quotient only sees their
  ratio), ftz divides the right-aligned ones; p + 2 quotient bits; R = Q << 6
  puts quotient bit p+1 on bit T.
* sqrt: the radicand is the p-bit integer significand (IEEE: normalised to
  bit p-1); R = F << 6.  Small biases need care (decided per format, from
  constants): with bias < p (float<3,4>, float<4,7>, float<5,15>, ...) the
  square root of a subnormal can be subnormal, so IEEE sqrt runs the
  denormaliser; otherwise, where a zero operand's e1 goes negative (its
  normalisation takes every step: binary16, ...), the overflow test is
  masked with "operand nonzero" (1 cycle).  The same bias < p rule holds
  for the byte-aligned formats (float<4,7>, float<5,15>) and for the generic
  sqrt (float<5,30>, ...); binary32, bfloat16 and binary64 have bias >= p.
* compare/minmax/rint/convert are layout-free (rint runs add/sub and so
  gets the new programs; convert still uses the generic round-pack).

binary64 (p = 53) stays on the generic programs: ``_denorm8`` and the packing
of products and quotients assume |e1| < 256 (at most 8 exponent bits), and
the right-aligned layout is only set up for p <= 24.  For the same reason mul
and div of the byte-aligned formats with 9..11 exponent bits (float<11,15>,
...) run the generic programs.  tests/float/test_microcode_modes.py checks
that each right-aligned format costs no more than the byte-aligned format of
the same exponent width.
"""

from __future__ import annotations

import numpy as np

from . import alu
from .float_format import FloatFormat

U64 = np.uint64


# -- byte planes ----------------------------------------------------------------
# (host work, no cycles: the bytes of each encoding, least significant first,
# read through a little-endian uint64 view and transposed in one copy)
_LE64 = np.dtype("<u8")


def _planes(bits: np.ndarray, nb: int) -> list:
    u = np.ascontiguousarray(bits, dtype=_LE64)
    rows = u.view(np.uint8).reshape(-1, 8)[:, :nb].T.copy()
    return list(rows)


def _unplanes(planes: list) -> np.ndarray:
    n, nb = len(planes[0]), len(planes)
    w = 4 if nb <= 4 else 8
    out = np.zeros((n, w), np.uint8) if nb < w else np.empty((n, w), np.uint8)
    for i, p in enumerate(planes):
        out[:, i] = p
    return out.view("<u%d" % w).reshape(n).astype(U64)


class _K:
    """Constant bytes of one operation, each written once (1 cycle)."""

    def __init__(self, lanes: int):
        self.n = lanes
        self.c: dict = {}

    def __call__(self, v: int):
        v &= 0xFF
        if v not in self.c:
            self.c[v] = alu.const_shared(v, self.n)
        return self.c[v]

    def word(self, v: int, nb: int) -> list:
        return [self((v >> (8 * i)) & 0xFF) for i in range(nb)]

    def f0(self):
        return alu.flag_set(0, self.n)

    def f1(self):
        return alu.flag_set(1, self.n)


# -- word helpers (lists of byte planes, LSB first) --------------------------------
def _add(a, b, cin):
    return alu.add_chain(list(a), list(b), cin)


def _sub(a, b, K):
    out, c = [], K.f0()
    for x, y in zip(a, b):
        r, c = alu.sub(x, y, c)
        out.append(r)
    return out, c


def _pairwise(op, f, a, b):
    """``op(f, a', b')`` on the byte pairs that differ (a byte paired with
    itself needs no instruction); the other positions keep ``b``'s byte."""
    idx = [i for i, (x, y) in enumerate(zip(a, b)) if x is not y]
    out = list(b)
    if idx:
        for i, v in zip(idx, op(f, [a[i] for i in idx], [b[i] for i in idx])):
            out[i] = v
    return out


def _sel(f, a, b):
    """a where f else b, bytewise (``select``)."""
    return _pairwise(alu.select_word, f, a, b)


def _mmove(f, src, dst):
    """Enable-masked moves dst[i] = src[i] where f (``move``)."""
    return _pairwise(alu.move_masked_word, f, src, dst)


def _lt(a, b, K):
    """Unsigned a < b (flag)."""
    return alu.compare_chain(list(a), list(b), K.f0())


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


# == byte-layout programs (p % 8 == 0: binary32, bfloat16; right-aligned: =====
# == p % 8 != 0, p <= 24, exp_bits <= 8: binary16, ...) ==========================
# Layout: a significand is W = ceil(p/8) + 1 bytes, hidden bit at bit
# T = p + 7 (the top bit when p % 8 == 0; the s = -p mod 8 bits above it are
# zero), one whole guard byte R[0] below the last significand bit (round bit =
# bit 7, bits 0..6 sticky).  The exponent register holds e1 = biased exponent - 1
# (0 for subnormals and zeros) as a 2-byte signed word, so the packed result
# is the single add chain ``(e1 << m) + (R >> 8) + round_carry``: the hidden
# bit carries into the exponent field, a subnormal (hidden bit 0, e1 = 0)
# packs with field 0, and a rounding carry out of the significand bumps the
# exponent for free.  Conditional work is enable-masked (``alu.*_masked``:
# the plain op's cost, no select), and variable shifts are binary masked steps
# where whole-byte steps are byte moves (no funnels) and bit steps are one
# masked ``shift1`` chain per step.
def _cmp(a, b, borrow):
    """One ``compare`` (borrow of a - b - borrow)."""
    return alu.compare1(a, b, borrow)


def _select1(f, a, b):
    """One ``select`` (a where f else b)."""
    return alu.select_word(f, [a], [b])[0]


def _aligned(fmt: FloatFormat) -> bool:
    return fmt.precision % 8 == 0


def _byte_layout(fmt: FloatFormat, wide=True) -> bool:
    """Formats run by the byte-layout programs: p % 8 == 0, or p <= 24 with at
    most 8 exponent bits (binary16, ...: the significand right-aligned, see
    "Right-aligned significands" above).  ``wide=False`` (mul, div): at most 8
    exponent bits in every case -- ``_denorm8`` and the packing of a product
    or quotient assume |e1| < 256, and byte-aligned formats with 9..11
    exponent bits gave wrong results there; they run the generic programs."""
    if fmt.exp_bits > 8:
        return wide and _aligned(fmt)
    return _aligned(fmt) or fmt.precision <= 24


def _spare(fmt: FloatFormat) -> int:
    """s: the zero bits above the hidden bit in the top significand byte."""
    return -fmt.precision % 8


def _cap(need: int) -> int:
    """The smallest all-ones shift cap >= ``need`` (a binary step count)."""
    return (1 << need.bit_length()) - 1


def _lt_pow2(R, t, K):
    """Flag: the unsigned word R < 2**t (0 <= t < 8*len(R))."""
    q, r = divmod(t, 8)
    return alu.compare_chain(R[q:], [K(1 << r)] + [K(0)] * (len(R) - q - 1), K.f0())


def _key_shape(fmt):
    """How the top byte of the order key is formed (see ``_unpack8``)."""
    tb = (fmt.width - 1) % 8
    if fmt.exp_bits == 8 and fmt.man_bits // 8 == fmt.nbytes - 2:
        return "ef"
    return "shl" if tb == 7 else "and"


def _key_const(v, fmt):
    """The order key (list of byte values) of the encoding magnitude ``v``."""
    nb, tb = fmt.nbytes, (fmt.width - 1) % 8
    b = [(v >> (8 * i)) & 0xFF for i in range(nb)]
    shape = _key_shape(fmt)
    if shape == "ef":
        b[-1] = (v >> fmt.man_bits) & 0xFF
    elif shape == "shl":
        b[-1] = (b[-1] << 1) & 0xFF
    else:
        b[-1] &= (1 << tb) - 1
    return b


def _unpack8(bits, fmt: FloatFormat, K, e1=True, left=False, key=False):
    """Exponent field ``ef``, flags ``nze`` (ef != 0) and ``sp`` (ef all ones),
    ``e1`` = ef - nze, the significand ``sig`` (W bytes, byte 0 the zero guard
    byte, hidden bit at bit p-1 of sig[1:]; with ``left`` at the top bit of
    sig[1:] instead), ``hb`` the hidden bit's value in the top byte, the top
    encoding byte ``top`` (holds the sign) and, with ``key``, an order key
    (bytes whose unsigned order is the order of the magnitudes)."""
    nb, m, eb = fmt.nbytes, fmt.man_bits, fmt.exp_bits
    j, r = divmod(m, 8)                          # exponent lsb: byte j, bit r
    X = _planes(bits, nb)
    u = _U()
    u.X, u.top = X, X[-1]
    EB = (eb + 7) // 8
    shape = _key_shape(fmt)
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
        u.sp = _cmp(K(fmt.exp_mask - 1), ef[0], K.f0())     # ef > mask - 1
        u.nze = _cmp(K(0), ef[0], u.sp)                      # ef > 0 (sp lanes: ef > 0)
    else:
        c = K.f0()
        for x in ef:
            c = _cmp(K(0), x, c)
        u.nze = c
        c = K.f0()
        for i, x in enumerate(ef):
            c = _cmp(x, K((fmt.exp_mask >> (8 * i)) & 0xFF), c)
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


def _isnan8(u, fmt, K, seed=None):
    """Flag: exponent all ones and fraction nonzero (sig > hidden bit alone).
    ``seed`` (default a cleared flag): the chain's borrow-in; a flag that is 1
    only in lanes where the caller ignores the answer."""
    c = K.f0() if seed is None else seed
    for x in u.sig[1:-1]:
        c = _cmp(K(0), x, c)
    return alu.flag_and(u.sp, _cmp(K(u.hb), u.sig[-1], c))


def _rows(word, K):
    """A word as a 2-D array (bytes x lanes) and which rows are the constant 0."""
    return np.stack([w.astype(np.uint8, copy=False) for w in word]), [w is K(0) for w in word]


def _shr8(S, amt, K, nbits):
    """S >> amt (amt a byte < 2**nbits) with the bits shifted out jammed into bit 0."""
    W = len(S)
    flags = alu.bits_of(amt, nbits)
    z = K(0)
    st = z
    A, known0 = _rows(S, K)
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
            A = alu.move_masked_rows(f, src, A, rows)
            known0 = [known0[i] and (i + q >= W or known0[i + q]) for i in range(W)]
        else:
            A, cin = alu.shift1_masked_rows(f, A, K.f0(), left=False, bits=r)
            st = alu.or_masked(f, st, cin)
            known0 = [False] * W
    nz = _cmp(z, st, K.f0())
    S = list(A)
    S[0] = alu.or_masked(nz, S[0], K(1))
    return S


def _norm8(R, K, maxshift, room=None, seed=None, nbits=None):
    """Shift R left until its top bit (bit ``nbits`` - 1, default the word's
    top bit; the bits above it must be 0) is set, at most ``maxshift`` places in
    all (binary masked steps); with ``room`` (a byte) each step also needs
    room >= its size and takes it from room.  ``seed`` (default a cleared
    flag): the borrow-in of the zero tests and the bit shifted in, a flag that
    is 1 only in lanes whose result the caller discards.  Returns (R, step
    flags, room)."""
    W = len(R)
    nbits = 8 * W if nbits is None else nbits
    A, known0 = _rows(R, K)
    flags = []
    for k in _steps(maxshift):
        if seed is None:
            f = _lt_pow2(list(A), nbits - k, K)
        else:
            q, r = divmod(nbits - k, 8)
            f = alu.compare_chain(list(A[q:]), [K(1 << r)] + [K(0)] * (W - q - 1), seed)
        if room is not None:
            ok = _cmp(K(k - 1), room, K.f0())           # k - 1 < room
            f = alu.flag_and(f, ok)
            room, _ = alu.sub_masked(f, room, K(k - 1), ok)     # room - (k-1) - 1
        A, known0 = _left_step(f, A, known0, k, seed, K)
        flags.append(f)
    return list(A), flags, room


def _left_step(f, A, known0, k, fill, K):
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
        A = alu.move_masked_rows(f, src, A, rows)
        return A, [known0[i] and (i - q < 0 or known0[i - q]) for i in range(W)]
    A, _ = alu.shift1_masked_rows(f, A, K.f0() if fill is None else fill, left=True, bits=r)
    return A, [False] * W


def _count(flags, K):
    """The byte sum of k over the taken steps (flags of steps 2**n .. 1)."""
    lz = flags[0]                       # a flag is a 0/1 byte already
    for f in flags[1:]:
        lz, _ = alu.shift1(lz, f, left=True, bits=1)
    return lz


def _round_carry8(R0, R1, sflag, mode, K):
    """Carry into the last significand bit: the guard byte R0 rounded by mode."""
    if mode == "half_even":
        return _cmp(K(0x80), R0, alu.flag_from(R1))
    if mode == "half_away":
        return _cmp(K(0x7F), R0, K.f0())
    if mode == "half_up":
        return _cmp(K(0x80), R0, alu.flag_not(sflag))
    if mode == "zero":
        return K.f0()
    nz = _cmp(K(0), R0, K.f0())
    return alu.flag_and(nz, sflag if mode == "down" else alu.flag_not(sflag))


def _sflag(sgn, K):
    return _cmp(K(0), sgn, K.f0())


def _pack8(sgn, e1, R, fmt, mode, ftz, K, zero=None, force_inf=None, force_ovf=None,
           exact_tiny=False, keep_ovf=None):
    """Encoding of (-1)**s * R * 2**(e1 + 1 - bias - (8W-1)), rounded.

    ``sgn``: a byte holding only the sign bit.  With ``ftz`` e1 may be
    negative: results tiny after rounding become signed zeros.  ``zero``:
    lanes forced to signed zero; ``force_inf``: lanes whose overflow result is
    infinity in every mode (e1 must be huge there); ``keep_ovf``: the lanes
    where the e1 overflow test counts (elsewhere e1 may be negative)."""
    nb, m, W = fmt.nbytes, fmt.man_bits, len(R)
    j, r = divmod(m, 8)
    tb = (fmt.width - 1) % 8
    directed = mode in ("up", "down", "zero", "half_up")
    sflag = _sflag(sgn, K) if directed else None
    rc = _round_carry8(R[0], R[1], sflag, mode, K)
    ext = alu.sign(e1[1]) if nb - j > 3 else K(0)
    ee = list(e1) + [ext]
    if r == 0:                                   # e1 << m: whole bytes
        E = [K(0)] * j + [ee[i - j] if i - j < len(ee) else ext for i in range(j, nb)]
    else:
        E = [K(0)] * j + [alu.funnel(e1[0], K(0), 8 - r)]
        for i in range(j + 1, nb):
            E.append(alu.funnel(ee[i - j] if i - j < len(ee) else ext, ee[i - j - 1], 8 - r))
    out, _ = alu.add_chain([R[i + 1] if i + 1 < W else K(0) for i in range(nb)], E, rc)
    mx = fmt.exp_mask - 1
    if e1[1] is K(0) and mx < 0xFF:
        ovf = _cmp(K(mx - 1), e1[0], K.f0())          # e1 > mx - 1
    else:
        ovf = alu.flag_not(alu.compare_chain(list(e1), [K(mx & 0xFF), K(mx >> 8)], K.f0()))
    if keep_ovf is not None:
        ovf = alu.flag_and(ovf, keep_ovf)
    zf = zero
    if ftz:
        neg = alu.flag_from(alu.sign(e1[1]))
        ovf = alu.flag_and(ovf, alu.flag_not(neg))
    if force_ovf is not None:            # after the tiny test: forced lanes may have any e1
        ovf = alu.flag_or(ovf, force_ovf)
    if ftz:
        if exact_tiny:
            tiny = neg          # tiny results are exact (no rounding can lift them)
        else:
            lo = _lt_pow2(out, m, K)
            hi = (alu.flag_from(alu.sign(out[-1])) if tb == 7
                  else alu.flag_not(_cmp(out[-1], K(1 << tb), K.f0())))
            tiny = alu.flag_or(lo, hi)
        zf = tiny if zf is None else alu.flag_or(zf, tiny)
    if zf is not None:
        out = _mmove(zf, [K(0)] * nb, out)
    inf, mxb = K.word(fmt.inf_bits, nb), K.word(fmt.max_bits, nb)
    if mode in ("half_even", "half_away"):
        ob = inf
    else:
        to_inf = {"zero": None, "up": alu.flag_not(sflag), "down": sflag,
                  "half_up": K.f1()}[mode]
        if force_inf is not None:
            to_inf = force_inf if to_inf is None else alu.flag_or(to_inf, force_inf)
        ob = mxb if to_inf is None else _sel(to_inf, inf, mxb)
    out = _mmove(ovf, ob, out)
    out[-1] = alu.or_(out[-1], sgn)
    return out


def _nan_out8(out, A, B, fmt, K):
    qb = fmt.man_bits - 1
    qi, qv = qb // 8, 1 << (qb % 8)
    na = _isnan8(A, fmt, K)
    anyn = na
    if B is not None:
        nbf = _isnan8(B, fmt, K, na)             # na lanes: a's NaN wins anyway
        out = _mmove(nbf, B.X, out)
        anyn = alu.flag_or(na, nbf)
    out = _mmove(na, A.X, out)
    out[qi] = alu.or_masked(anyn, out[qi], K(qv))
    return out


def _invalid8(out, invalid, fmt, K):
    tb = (fmt.width - 1) % 8
    qb = fmt.man_bits - 1
    out[-1] = alu.or_masked(invalid, out[-1], K(1 << tb))
    out[qb // 8] = alu.or_masked(invalid, out[qb // 8], K(1 << (qb % 8)))
    return out


def _sign_of(top, fmt, K):
    return alu.and_(top, K(1 << ((fmt.width - 1) % 8)))


def _e_hi_huge(e1, f, K):
    """e1 := a huge positive value in lanes f (forces the overflow path)."""
    return [e1[0], alu.move_masked(f, K(0x7F), e1[1])]


def _denorm_cap(fmt):
    """``_denorm8``'s cap: 8W - 1 (byte-aligned), else the least all-ones
    cap >= p + 1 (the hidden bit at p + 7)."""
    p = fmt.precision
    return 8 * (p // 8 + 1) - 1 if _aligned(fmt) else _cap(p + 1)


def _denorm8(R, e1, K, C=None):
    """IEEE: e1 < 0 -> shift R right by -e1 (sticky), e1 = 0.  ``C``: the
    shift cap (default 8W - 1); any cap with (top bit of R) - C <= 6 leaves a
    nonzero R below the round bit, which rounds like any longer shift."""
    W = len(R)
    C = 8 * W - 1 if C is None else C
    neg = alu.flag_from(alu.sign(e1[1]))
    # callers' e1 > -256 (mul, div: |e1| < 256), so -e1 is its low byte negated
    t, _ = alu.sub(K(0), e1[0], K.f0())
    big = _cmp(K(C), t, K.f0())
    amt = _select1(big, K(C), t)
    amt = _select1(neg, amt, K(0))
    R = _shr8(R, amt, K, C.bit_length())
    return R, [alu.move_masked(neg, K(0), e1[0]), alu.move_masked(neg, K(0), e1[1])]


def _addsub8(a_bits, b_bits, fmt, mode, ftz, negate_b):
    K = _K(len(a_bits))
    p, sp_ = fmt.precision, _spare(fmt)
    P = (p + 7) // 8
    W = P + 1
    T = 8 * W - 1 - sp_                        # the hidden bit's place
    tb = (fmt.width - 1) % 8
    A, B = _unpack8(a_bits, fmt, K, key=True), _unpack8(b_bits, fmt, K, key=True)
    btop = alu.xor(B.top, K(1 << tb)) if negate_b else B.top
    swap = _lt(A.key, B.key, K)
    if ftz:
        # flush-to-zero without zeroing operand bytes: a subnormal small
        # operand is shifted out whole (no hidden bit, so nothing survives a
        # full-width shift) with its sticky suppressed (right-aligned formats,
        # whose cap is below T: its bytes are zeroed instead, see ``flush``);
        # a subnormal big operand means both are: the result is a zero
        # (forced below)
        keep_s = _select1(swap, A.nze, B.nze)          # small operand is normal
        big_z = alu.flag_not(_select1(swap, B.nze, A.nze))
    sig_b, sig_s = _sel(swap, B.sig, A.sig), _sel(swap, A.sig, B.sig)
    e_b, e_s = _sel(swap, B.e1, A.e1), _sel(swap, A.e1, B.e1)
    s_top = _select1(swap, btop, A.top)
    x = alu.xor(A.top, btop)
    if tb == 7:
        mask = alu.sign(x)
        subf = alu.flag_from(mask)
    else:
        subf = _bit(x, tb, K)
        mask = _select1(subf, K(0xFF), K(0))
    spec = alu.flag_or(A.sp, B.sp)             # the larger operand is inf or NaN
    if e_b[1] is e_s[1]:
        d = [alu.sub(e_b[0], e_s[0], K.f0())[0], K(0)]
    else:
        d, _ = _sub(e_b, e_s, K)
    # shift cap: the small operand's top bit at or below bit 5 of the guard
    # byte (T - C <= 5) rounds like any longer shift (sticky only)
    C = 8 * W - 1 if sp_ == 0 else _cap(p + 2)
    big = _lt(K.word(C, 2), d, K) if d[1] is not K(0) else _cmp(K(C), d[0], K.f0())
    full = alu.flag_or(big, spec)
    flush = ftz and C < T       # a C-place shift leaves a subnormal's bits: zero them
    if ftz and not flush:
        full = alu.flag_or(full, alu.flag_not(keep_s))
    elif flush:
        sig_s = sig_s[:1] + _mmove(alu.flag_not(keep_s), [K(0)] * P, sig_s[1:])
    amt = _select1(full, K(C), d[0])
    sig_s = _align8(sig_s, amt, K, C.bit_length(), spec,   # spec lanes: overridden
                    keep=keep_s if ftz and not flush else None)
    R, c = _add(sig_b, alu.xor_word(sig_s, mask), subf)
    if sp_ == 0:
        ovf = alu.flag_and(c, alu.flag_not(subf))
        R, cin = alu.shift1_masked_word(ovf, R, ovf, left=False, bits=1)
    else:
        # the carry lands on bit T+1 inside the word (a difference stays below
        # it); the bit shifted in is subf, 0 where ovf (spec lanes: overridden)
        ovf = _cmp(K((1 << (p % 8)) - 1), R[-1], spec)
        R, cin = alu.shift1_masked_word(ovf, R, subf, left=False, bits=1)
    R[0] = alu.or_(R[0], cin)
    e0, c2 = alu.add(e_b[0], K(0), ovf)
    e1 = [e0, K(0) if e_b[1] is K(0) else alu.add(e_b[1], K(0), c2)[0]]
    nbits = T + 1
    if ftz:
        R, flags, _ = _norm8(R, K, p, seed=spec, nbits=nbits)   # spec lanes: overridden
        e1, _ = _sub(e1, [_count(flags, K), K(0)], K)
        zr = _cmp(R[-1], K(1), spec)                   # top byte 0: exact zero
        zr = alu.flag_and(alu.flag_or(zr, big_z), alu.flag_not(spec))
    elif e1[1] is K(0):
        # the room cap works on e1 itself (a byte here); spec lanes are
        # overridden, so spec seeds the compare chains
        R, e0 = _norm8_room(R, e1[0], K, p, spec, nbits)
        # R < 1: exact zero (spec lanes may have shifted: keep them out)
        zr = alu.compare_chain(R, [K(1)] + [K(0)] * (W - 1), spec)
        zr = alu.flag_and(zr, alu.flag_not(spec))
        e1 = [alu.move_masked(zr, K(0), e0), K(0)]
    else:
        S = (1 << len(_steps(p))) - 1
        if e1[1] is K(0):
            bigr = _cmp(K(S), e1[0], K.f0())
            room0 = _select1(bigr, K(S), e1[0])
            base = [alu.sub(e1[0], room0, K.f0())[0], K(0)]
        else:
            bigr = _lt(K.word(S, 2), e1, K)
            room0 = _select1(bigr, K(S), e1[0])
            base, _ = _sub(e1, [room0, K(0)], K)
        R, flags, room = _norm8(R, K, p, room0, nbits=nbits)
        if base[1] is K(0):
            e1 = [alu.add(base[0], room, K.f0())[0], K(0)]
        else:
            e1, _ = _add(base, [room, K(0)], K.f0())
        zr = _lt_pow2(R, 0, K)                         # R < 1: exact zero
        e1 = _mmove(zr, [K(0), K(0)], e1)
    sgn = _sign_of(s_top, fmt, K)
    zs = alu.flag_and(zr, subf)
    sgn = alu.move_masked(zs, K((1 << tb) if mode == "down" else 0), sgn)
    # a sum below 2**emin is a multiple of the smallest subnormal: exact
    out = _pack8(sgn, e1, R, fmt, mode, ftz, K, zero=zr if ftz else None, force_inf=spec,
                 force_ovf=spec, exact_tiny=True)
    invalid = alu.flag_and(alu.flag_and(A.sp, B.sp), subf)
    out = _invalid8(out, invalid, fmt, K)
    out = _nan_out8(out, A, B, fmt, K)
    return _unplanes(out)


def _mac_rows(N, O, K):
    P = len(N)
    acc = [K(0)] * (2 * P)
    for i in range(P):
        carry = K(0)
        for j in range(P):
            acc[i + j], carry = alu.mac(acc[i + j], N[i], O[j], carry)
        acc[i + P] = alu.store(carry)
    return acc


def _mul8(a_bits, b_bits, fmt, mode, ftz):
    K = _K(len(a_bits))
    if ftz and _b32(fmt):
        return _mul_b32_ftz(a_bits, b_bits, fmt, mode, K)
    if ftz and _raw_right(fmt):
        return _mul_raw_ftz(a_bits, b_bits, fmt, mode, K)
    p, sp_ = fmt.precision, _spare(fmt)
    P = (p + 7) // 8
    W = P + 1
    # one operand with its hidden bit on the top bit of P bytes (the
    # normalised one, or a left-aligned unpack), the other right-aligned:
    # the product's top bit is then 8(P-1) + T (+1), so R is acc[P-1:] as in
    # the byte-aligned case
    A = _unpack8(a_bits, fmt, K, not ftz, left=ftz)
    B = _unpack8(b_bits, fmt, K, not ftz)
    sgn = _sign_of(alu.xor(A.top, B.top), fmt, K)
    sa, sb = A.sig[1:], B.sig[1:]
    lz = None
    if not ftz:
        # only one operand can need normalising for a representable product:
        # normalise b's significand if a is normal, else a's (to the top bit
        # of its P bytes: lz counts s extra places, folded into cst)
        N, O = _sel(A.nze, sb, sa), _sel(A.nze, sa, sb)
        N, flags, _ = _norm8(N, K, 8 * P - 1)
        lz = _count(flags, K)
    else:
        N, O = sa, sb
    acc = _mac_rows(N, O, K)
    f = _cmp(acc[-1], K(0x80 >> sp_), K.f0())    # top product bit clear
    low = acc[:P - 1]                             # below the guard byte: sticky only
    st = _or_all(low) if low else None
    R, _ = alu.shift1_masked_word(f, acc[P - 1:], K.f0(), left=True, bits=1)
    if st is not None:
        R[0] = alu.or_masked(_cmp(K(0), st, K.f0()), R[0], K(1))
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
            e1, _ = _sub(e1, [lz, K(0)], K)
        # N is normalised, so a nonzero product has a bit at or above 8(P-1)
        zero = _lt_pow2(acc[P - 1:], 0, K)
        e1 = _e_hi_huge(e1, spec, K)
        R, e1 = _denorm8(R, e1, K, _denorm_cap(fmt))
    else:
        zero = alu.flag_or(alu.flag_not(A.nze), alu.flag_not(B.nze))
        e1 = _e_hi_huge(e1, spec, K)
    # zero lanes that are also special (inf * 0) get the infinity, then the NaN
    out = _pack8(sgn, e1, R, fmt, mode, ftz, K, zero=zero, force_inf=spec)
    out = _invalid8(out, alu.flag_and(spec, zero), fmt, K)
    out = _nan_out8(out, A, B, fmt, K)
    return _unplanes(out)


def _div8(a_bits, b_bits, fmt, mode, ftz):
    K = _K(len(a_bits))
    p, sp_ = fmt.precision, _spare(fmt)
    P = (p + 7) // 8
    W = P + 1
    # IEEE: both significands normalised to the top bit of P bytes; ftz: both
    # right-aligned (hidden bit at p-1): either way the same quotient
    A, B = _unpack8(a_bits, fmt, K, not ftz), _unpack8(b_bits, fmt, K, not ftz)
    sgn = _sign_of(alu.xor(A.top, B.top), fmt, K)
    sa, sb = A.sig[1:], B.sig[1:]
    e1, _ = _sub(A.ef, B.ef, K) if ftz else _sub(A.e1, B.e1, K)     # ea1 - eb1
    if not ftz:
        sa, fa, _ = _norm8(sa, K, 8 * P - 1)
        sb, fb, _ = _norm8(sb, K, 8 * P - 1)
        e1, _ = _sub(e1, [_count(fa, K), K(0)], K)
        e1, _ = _add(e1, [_count(fb, K), K(0)], K.f0())
        zero_a = alu.flag_not(alu.flag_from(alu.sign(sa[-1])))
        zero_b = alu.flag_not(alu.flag_from(alu.sign(sb[-1])))
    else:
        zero_a, zero_b = alu.flag_not(A.nze), alu.flag_not(B.nze)
    # non-restoring division: remainder = P bytes + its sign in the flag
    r, bo = _sub(sa, sb, K)
    nonneg = alu.flag_not(bo)
    QB = (p + 2 + 7) // 8
    Q = [K(0)] * QB
    Q[:1] = _shift_in(Q[:1], nonneg)
    for t in range(2, p + 3):
        c, sin, nr = nonneg, K(0), []
        for i, (x, y) in enumerate(zip(r, sb)):
            v, c, sin = alu.divstep(x, sin, y, c, nonneg, top=(i == P - 1))
            nr.append(v)
        r, nonneg = nr, c
        # after t quotient bits only the low ceil(t/8) bytes can be nonzero
        live = (t + 7) // 8
        Q[:live] = _shift_in(Q[:live], nonneg)
    # sticky: the true remainder (r, or r + sb when negative) is nonzero
    back = [alu.move_masked(nonneg, K(0), y) for y in sb]
    rb, _ = _add(r, back, K.f0())
    sticky = alu.flag_not(_lt_pow2(rb, 0, K))
    T = 8 * W - 1 - sp_
    R = _shl(Q, T - 1 - p, W, K)                # quotient bit p+1 -> bit T (6 places)
    f = _cmp(R[-1], K(0x80 >> sp_), K.f0())
    R, _ = alu.shift1_masked_word(f, R, K.f0(), left=True, bits=1)
    R[0] = alu.or_masked(sticky, R[0], K(1))
    # e1 = ea1 - eb1 + bias - 1 - f
    cst = (fmt.bias - 2) & 0xFFFF
    e1, _ = _add(e1, [K(cst & 0xFF), K(cst >> 8)], alu.flag_not(f))
    zero_res = alu.flag_or(zero_a, B.sp)
    inf_res = alu.flag_or(A.sp, zero_b)
    e1 = _e_hi_huge(e1, inf_res, K)
    if not ftz:
        R, e1 = _denorm8(R, e1, K, _denorm_cap(fmt))
    out = _pack8(sgn, e1, R, fmt, mode, ftz, K, zero=zero_res, force_inf=inf_res)
    invalid = alu.flag_or(alu.flag_and(zero_a, zero_b), alu.flag_and(A.sp, B.sp))
    out = _invalid8(out, invalid, fmt, K)
    out = _nan_out8(out, A, B, fmt, K)
    return _unplanes(out)


def _sqrt_digits(V, Kr, K):
    """Non-restoring square-root digit recurrence with a fixed-position partial
    root: ``Kr`` steps over the residual ``V`` (spare top bits; each step one
    ``divstep`` per byte, its top flag = residual non-negative) against the
    operand ``2*root`` with the trial bits OR-ed in; the new root bit is set by
    a masked OR.  Returns (F = 2*root, final residual, its non-negative flag)."""
    RB = len(V)
    F = [K(0)] * RB
    q = K.f1()
    for t in range(Kr - 1, -1, -1):
        op = list(F)
        b0, b1 = divmod(t, 8)
        if b1 < 7:
            op[b0] = alu.or_(F[b0], _select1(q, K(1 << b1), K(3 << b1)))
        else:
            op[b0] = alu.or_(F[b0], K(0x80))
            op[b0 + 1] = _select1(q, F[b0 + 1], alu.or_(F[b0 + 1], K(1)))
        c, sin, nv = q, K(0), []
        for i, (x, y) in enumerate(zip(V, op)):
            v, c, sin = alu.divstep(x, sin, y, c, q, top=(i == RB - 1))
            nv.append(v)
        V, q = nv, c
        c0, c1 = divmod(t + 1, 8)
        F[c0] = alu.or_masked(q, F[c0], K(1 << c1))
    return F, V, q


def _sqrt8(a_bits, fmt, mode, ftz):
    K = _K(len(a_bits))
    p, sp_ = fmt.precision, _spare(fmt)
    P = (p + 7) // 8
    W = P + 1
    A = _unpack8(a_bits, fmt, K, not ftz)
    sa = A.sig[1:]                               # the p-bit integer significand
    e1 = A.e1 if not ftz else A.ef               # ftz: e1 + 1 = ef (normal lanes)
    if not ftz:
        sa, fa, _ = _norm8(sa, K, p - 1, nbits=p)
        e1, _ = _sub(e1, [_count(fa, K), K(0)], K)
        if sp_ == 0:
            zero_a = alu.flag_not(alu.flag_from(alu.sign(sa[-1])))
        else:
            zero_a = _cmp(sa[-1], K(0x80 >> sp_), K.f0())
    else:
        zero_a = alu.flag_not(A.nze)
    # unbiased exponent ue = e1 + 1 - bias; odd -> significand doubled
    cst = ((0 if ftz else 1) - fmt.bias) & 0xFFFF
    ue, _ = _add(e1, [K(cst & 0xFF), K(cst >> 8)], K.f0())
    odd = alu.flag_from(ue[0])
    Kr = p + 1
    RB = (Kr + 3 + 7) // 8
    V, _ = alu.shift1_masked_word(odd, list(sa) + [K(0)] * (RB - P), K.f0(), left=True, bits=1)
    F, V, q = _sqrt_digits(V, Kr, K)
    # true remainder: V, or V + F + 1 when negative
    back = [alu.move_masked(q, K(0), y) for y in F]
    vb, _ = _add(V, back, alu.flag_not(q))
    sticky = alu.flag_not(_lt_pow2(vb, 0, K))
    R = _shl(F, 8 * W - 1 - sp_ - Kr, W, K)     # F = 2*root: root bit Kr-1 -> bit T
    R[0] = alu.or_masked(sticky, R[0], K(1))
    # result e1 = floor(ue / 2) + bias - 1
    h = [alu.funnel(ue[1], ue[0], 1), alu.funnel(alu.sign(ue[1]), ue[1], 1)]
    cst = (fmt.bias - 1) & 0xFFFF
    e1, _ = _add(h, [K(cst & 0xFF), K(cst >> 8)], K.f0())
    # small-exponent formats (bias < p or so): the e1 of a zero operand (its
    # normalisation shifted every step) or of a subnormal result is negative
    b = fmt.bias
    e1_zero = ((1 - b - sum(_steps(p - 1))) >> 1) + b - 1
    e1_sub = ((1 - b - (p - 1)) >> 1) + b - 1       # the smallest subnormal's root
    denorm = not ftz and e1_sub < 0
    keep = None
    nza = alu.flag_not(zero_a)
    if not ftz and not denorm and e1_zero < 0:
        keep = nza                     # a zero operand's negative e1: no overflow
    neg = alu.flag_and(alu.flag_from(alu.sign(A.top)) if (fmt.width - 1) % 8 == 7
                       else _bit(A.top, (fmt.width - 1) % 8, K), nza)
    inf_res = alu.flag_or(A.sp, neg)
    e1 = _e_hi_huge(e1, inf_res, K)
    if denorm:
        R, e1 = _denorm8(R, e1, K, _denorm_cap(fmt))
    sgn = alu.move_masked(nza if keep is not None else alu.flag_not(zero_a), K(0),
                          _sign_of(A.top, fmt, K))
    out = _pack8(sgn, e1, R, fmt, mode, ftz, K, zero=zero_a, force_inf=inf_res,
                 keep_ovf=keep)
    out = _invalid8(out, neg, fmt, K)
    out = _nan_out8(out, A, None, fmt, K)
    return _unplanes(out)


# -- operations ------------------------------------------------------------------------
def add(a_bits, b_bits, fmt, mode, ftz=False):
    return _addsub(a_bits, b_bits, fmt, mode, ftz, False)


def sub(a_bits, b_bits, fmt, mode, ftz=False):
    return _addsub(a_bits, b_bits, fmt, mode, ftz, True)


def _addsub(a_bits, b_bits, fmt, mode, ftz, negate_b):
    if _byte_layout(fmt):
        return _addsub8(a_bits, b_bits, fmt, mode, ftz, negate_b)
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
    if _byte_layout(fmt, wide=False):
        return _mul8(a_bits, b_bits, fmt, mode, ftz)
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
    if _byte_layout(fmt, wide=False):
        return _div8(a_bits, b_bits, fmt, mode, ftz)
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
    if _byte_layout(fmt):
        return _sqrt8(a_bits, fmt, mode, ftz)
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
    F, V, q = _sqrt_digits(V, Kr, K)
    vb, _ = _add(V, F, K.f1())
    sticky = alu.flag_and(_nz(V, K), _nz(vb, K))
    S = _shr(F, 1, RB, K)
    R = _shl(S, 8 * W - Kr, W, K)
    R[0] = alu.select(sticky, alu.or_(R[0], K(1)), R[0])
    # result exponent: floor(ue / 2) + bias  (arithmetic shift of a 2-byte word)
    h = [alu.funnel(ue[1], ue[0], 1), alu.funnel(alu.sign(ue[1]), ue[1], 1)]
    e, _ = _add(h, K.word(fmt.bias, 2), K.f0())
    # bias < p: the square root of a subnormal can be subnormal (denormalise)
    out = _round_pack(K.f0(), e, R, fmt, mode, ftz, fmt.bias < p, K)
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
    is OR-ed back (zero results keep it).  |x| >= 2**(p-1) and inf: x; NaN: quieted.
    Formats too narrow for the sum (x + c can reach 2**p, so 2**p must be finite: not so
    when bias + p >= the all-ones exponent, as in float<2,3>, float<3,4>, ...) convert to ``_rint_format(fmt)`` (same significand, exponent range
    wide enough), round there and convert back: exact, except that an integral value
    above the largest finite number overflows as in any rounding (to +-inf)."""
    if fmt.bias + fmt.precision >= fmt.exp_mask:
        wide = _rint_format(fmt)
        w = rint(convert(a_bits, fmt, wide, mode, ftz), wide, mode, ftz)
        return convert(w, wide, fmt, mode, ftz)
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


def _rint_format(fmt: FloatFormat) -> FloatFormat:
    """The format ``rint`` rounds a too-narrow ``fmt`` in: same fraction bits, the fewest
    exponent bits (more than fmt's) whose range holds 2**p as a finite number."""
    e = fmt.exp_bits + 1
    while (1 << (e - 1)) - 1 + fmt.precision >= (1 << e) - 1:
        e += 1
    return FloatFormat(e, fmt.man_bits)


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


# == binary32-shaped programs (byte-aligned, exp_bits == 8) ======================
# With an 8-bit exponent field the top byte is sign | ef >> 1 and byte j = m // 8
# holds the exponent lsb at bit 7, so ``funnel(top, X[j], 7)`` is the whole
# field and nb = j + 2.  These programs (mul with flush-to-zero) use tricks the
# generic byte-aligned ones do not:
#
# * Exponent in "raw" form.  The packed word is built from s = efa + efb + nf
#   (nf = the product's top bit, the carry-in of the one add) as
#   ``(s << (m+1)) + (R >> 8) + round_carry``; the true encoding is that minus
#   2**(width-2) (s = e1 + 128).  The 9 bits v' above the fraction of the raw
#   word are (biased result exponent + 128) mod 512; for operands with fields
#   1..254 the biased exponent lies in [-125, 383] (a span of 509 < 512), so
#   tiny (<= 0) is v' <= 128 and overflow (>= 255) is v' >= 383: two 2-byte
#   compares on the raw word, after rounding, with no 2-byte exponent.  The
#   bias and the sign go in with one ``sub`` of 0x40 | (sign << 7)... i.e.
#   ``funnel(sign(ta ^ tb), 0x80, 1)`` = 0x40 or 0xC0 (mod 256).
# * Sticky is a flag (a compare chain over the product bytes below the guard
#   byte) folded into the round compare, not jammed into the guard byte.
# * Flags whose value only matters in lanes where another flag is 0 serve as
#   that compare chain's borrow-in (no separate flag clear): e.g. za = ef < 1
#   + sp is exactly "ef == 0" (sp lanes have ef = 255).
# * Overrides (zero / overflow / special) are enable-masked moves of raw
#   constant bytes, one move per byte where the override values agree.
def _b32(fmt) -> bool:
    return _aligned(fmt) and fmt.exp_bits == 8


def _raw_unpack(bits, fmt, K, sp_borrow=None):
    """Planes X, exponent field ef, sp (ef == 255), z (ef == 0), significand
    (P bytes, hidden bit OR-ed in unconditionally).  ``sp_borrow`` (default:
    a cleared flag) is the borrow-in of the sp compare: passing the other
    operand's sp makes sp also 1 where that is set and ef == 254, which no
    caller can see (``spec`` is the OR of both; z and the NaN test stay exact
    there, see ``_raw_isnan``)."""
    nb, j = fmt.nbytes, fmt.man_bits // 8
    u = _U()
    u.X = X = _planes(bits, nb)
    u.top = X[-1]
    u.ef = alu.funnel(X[j + 1], X[j], 7)
    u.sp = _cmp(K(0xFE), u.ef, K.f0() if sp_borrow is None else sp_borrow)
    u.z = _cmp(u.ef, K(1), u.sp)                      # ef < 1 + sp: ef == 0
    u.sig = X[:j] + [alu.or_(X[j], K(0x80))]
    return u


def _raw_isnan(u, K):
    """sp and fraction != 0: (X[j] : X[j-1] ...) > (0x80 : 0 ...), a compare
    chain starting from z (0 where ef >= 254).  On the raw byte X[j] (exponent
    lsb at bit 7) the chain is also 0 where ef == 254 (even: bit 7 clear)."""
    c = u.z
    for x in u.X[:len(u.sig) - 1]:
        c = _cmp(K(0), x, c)
    return alu.flag_and(u.sp, _cmp(K(0x80), u.X[len(u.sig) - 1], c))


def _overrides(out, pairs, K):
    """Apply (flag, constant word) overrides in order with masked moves; a
    byte position where every override writes the same value takes one move
    under the union of the flags."""
    union = None
    out = list(out)
    for i in range(len(out)):
        vals = {w[i] for _, w in pairs}
        if len(vals) == 1:
            if union is None:
                union = pairs[0][0]
                for f, _ in pairs[1:]:
                    union = alu.flag_or(union, f)
            out[i] = alu.move_masked(union, K(vals.pop()), out[i])
        else:
            for f, w in pairs:
                out[i] = alu.move_masked(f, K(w[i]), out[i])
    return out


def _raw_round_carry(R0, lsb, st, sflag, mode, K):
    """Round carry from the guard byte R0, the lsb flag, the sticky flag ``st``
    (None: no bits below the guard byte) and the sign flag."""
    def orf(a, b):
        return a if b is None else alu.flag_or(a, b)
    if mode == "half_even":
        return _cmp(K(0x80), R0, orf(lsb, st))
    if mode == "half_away":
        return _cmp(K(0x7F), R0, K.f0())
    if mode == "half_up":
        return _cmp(K(0x80), R0, orf(alu.flag_not(sflag), st))
    if mode == "zero":
        return K.f0()
    nz = _cmp(K(0), R0, st if st is not None else K.f0())
    return alu.flag_and(nz, sflag if mode == "down" else alu.flag_not(sflag))


def _raw_product(A, B, fmt, mode, K):
    """The shared front of the raw-exponent flush-to-zero multiplies: the sign byte
    (0xFF / 0x00), the zero and special flags, the P x P byte product normalised by one bit
    (R = its top W bytes, nf = 1 where it was already normalised) and the round carry (sticky
    from the bytes below the guard byte).  Returns (sgn, zero, spec, R, nf, sflag, rc)."""
    P = len(A.sig)
    sgn = alu.sign(alu.xor(A.top, B.top))             # 0xFF / 0x00
    zero = alu.flag_or(A.z, B.z)
    spec = alu.flag_or(A.sp, B.sp)
    acc = _mac_rows(A.sig, B.sig, K)
    f = _cmp(acc[-1], K(0x80 >> _spare(fmt)), zero)   # top bit clear (zero lanes: any)
    nf = alu.flag_not(f)
    R, _ = alu.shift1_masked_word(f, acc[P - 1:], zero, left=True, bits=1)  # zero lanes: any
    st = None
    if P > 1:
        st = zero
        for x in acc[:P - 1]:
            st = _cmp(K(0), x, st)                    # bytes below the guard: sticky
    directed = mode in ("up", "down", "half_up")
    sflag = alu.flag_from(sgn) if directed else None
    rc = _raw_round_carry(R[0], alu.flag_from(R[1]), st, sflag, mode, K)
    return sgn, zero, spec, R, nf, sflag, rc


def _raw_finish(out, tiny, ovf, zero, spec, sgn, sflag, A, B, isnan, fmt, mode, K):
    """The shared back of the raw-exponent flush-to-zero multiplies: zero / overflow /
    special overrides on the raw word, the bias and sign taken off in one ``sub``, invalid
    (0 * inf) and NaN operands (``isnan(u)``: the flag of an unpacked operand)."""
    nb, m = fmt.nbytes, fmt.man_bits
    zf = alu.flag_or(tiny, zero)
    raw = 1 << (8 * nb - 2)                         # raw word = encoding + raw
    ZERO = _key_bytes(raw, nb)
    INF = _key_bytes(fmt.inf_bits + raw, nb)
    MAX = _key_bytes(fmt.max_bits + raw, nb)
    pairs = [(zf, ZERO)]
    if mode in ("half_even", "half_away", "half_up"):
        pairs.append((alu.flag_or(ovf, spec), INF))
    elif mode == "zero":
        pairs += [(ovf, MAX), (spec, INF)]
    else:
        to_inf = alu.flag_not(sflag) if mode == "up" else sflag
        pairs += [(ovf, MAX), (alu.flag_or(alu.flag_and(ovf, to_inf), spec), INF)]
    out = _overrides(out, pairs, K)
    na, nbn = isnan(A), isnan(B)
    # - raw + sign (the borrow-in is na: those lanes are overwritten below)
    out[-1], _ = alu.sub(out[-1], alu.funnel(sgn, K(0x80), 1), na)
    invalid = alu.flag_and(spec, zero)
    out[-1] = alu.or_masked(invalid, out[-1], K(0x80))
    out = _mmove(nbn, B.X, out)
    out = _mmove(na, A.X, out)
    qb = m - 1
    q = alu.flag_or(alu.flag_or(na, nbn), invalid)
    out[qb // 8] = alu.or_masked(q, out[qb // 8], K(1 << (qb % 8)))
    return _unplanes(out)


def _mul_b32_ftz(a_bits, b_bits, fmt, mode, K):
    j = fmt.man_bits // 8
    A = _raw_unpack(a_bits, fmt, K)
    B = _raw_unpack(b_bits, fmt, K, A.sp)
    sgn, zero, spec, R, nf, sflag, rc = _raw_product(A, B, fmt, mode, K)
    lo, c1 = alu.add(A.ef, B.ef, nf)                  # s = efa + efb + nf (9 bits)
    E = [K(0)] * j + [alu.funnel(lo, K(0), 1), alu.funnel(c1, lo, 1)]
    out, _ = alu.add_chain(R[1:] + [K(0)], E, rc)
    # raw v' = (out[j+1] : bit 7 of out[j]); tiny: v' <= 128; overflow: v' >= 383
    tiny = _cmp(out[j + 1], K(0x40), _cmp(out[j], K(0x80), zero))
    ovf = _cmp(K(0xBF), out[j + 1], _cmp(K(0x7F), out[j], spec))
    return _raw_finish(out, tiny, ovf, zero, spec, sgn, sflag, A, B,
                       lambda u: _raw_isnan(u, K), fmt, mode, K)


def _key_bytes(v, nb):
    return tuple((v >> (8 * i)) & 0xFF for i in range(nb))


def _align8(S, amt, K, nbits, fill=None, keep=None):
    """S >> amt (amt a byte < 2**nbits) with the bits shifted out jammed into
    bit 0, for a word whose low (guard) byte S[0] is zero: the bit steps
    (1, 2, 4) go first and land in the guard byte whole, so only the byte
    steps (8, 16, ...) collect sticky bytes.  ``fill`` (default a cleared
    flag): the bit shifted in at the top and the seed of the sticky test; a
    flag that is 1 only in lanes whose result the caller discards.  ``keep``:
    where 0, no sticky bit is jammed (flush-to-zero of a subnormal operand)."""
    W = len(S)
    flags = alu.bits_of(amt, nbits)
    A, known0 = _rows(S, K)
    if not known0[0]:
        raise ValueError("_align8 needs a word whose low byte is the constant 0")
    for j in range(min(3, nbits)):
        A, _ = alu.shift1_masked_rows(flags[j], A, K.f0() if fill is None else fill,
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
        A = alu.move_masked_rows(f, src, A, range(W))
    S = list(A)
    if st is not z:
        jam = _cmp(z, st, K.f0() if fill is None else fill)
        if keep is not None:
            jam = alu.flag_and(jam, keep)
        S[0] = alu.or_masked(jam, S[0], K(1))
    return S


def _norm8_room(R, e1, K, maxshift, borrow, nbits=None):
    """Shift R left until its top bit is set or the one-byte exponent ``e1``
    would go below 0 (binary masked steps: a step of k is taken where the top
    k bits are zero and e1 >= k, and takes k from e1).  That is a shift of
    min(leading zeros, e1), so subnormal results come out exact with e1 = 0.
    ``borrow``: a flag that is 0 in every lane whose result is used (it seeds
    the compare chains and is the bit shifted in, instead of a cleared flag;
    where it is 1, R and e1 come out as garbage).  Returns (R, e1)."""
    W = len(R)
    nbits = 8 * W if nbits is None else nbits      # the top bit's place + 1
    A, known0 = _rows(R, K)
    for k in _steps(maxshift):
        q, r = divmod(nbits - k, 8)
        tz = alu.compare_chain(list(A[q:]), [K(1 << r)] + [K(0)] * (W - q - 1), borrow)
        ok = _cmp(K(k), e1, tz)                      # k < e1 + tz: e1 >= k where tz
        f = alu.flag_and(tz, ok)
        e1, _ = alu.sub_masked(f, e1, K(k - 1), f)   # e1 - (k-1) - 1 where f
        A, known0 = _left_step(f, A, known0, k, borrow, K)
    return list(A), e1


# == right-aligned mul with flush-to-zero, sign on bit 7 (binary16, ...) =========
# ``_mul_b32_ftz``'s raw-exponent scheme for a right-aligned format whose width
# is a multiple of 8 (so the exponent sits in the top byte under the sign:
# j = nb - 1, exp_bits <= 7).  With s = efa + efb + nf the packed word
# ``(s << m) + (R >> 8) + round_carry`` is the encoding plus 2**(width-2), and
# its top exp_bits+1 bits v' are the biased result exponent F plus
# 2**(exp_bits-1), in [3, 2**(exp_bits+1) - 1] for operand fields 1..mask-1:
# no wrap, so tiny (F <= 0) and overflow (F >= mask) are one compare each on
# the top byte.  Operand a is unpacked left-aligned (hidden bit on top of its
# P bytes) and b right-aligned, so R is the product bytes from P-1 up.
def _raw_right(fmt) -> bool:
    return _byte_layout(fmt) and not _aligned(fmt) and fmt.width % 8 == 0


def _raw_unpack_r(bits, fmt, K, left, sp_borrow=None):
    """Planes X, the top byte without the sign ``t`` (= ef << r | the top
    fraction bits), ef, sp (ef all ones), z (ef == 0), the significand (P
    bytes, hidden bit set unconditionally; ``left``: on the top bit, else on
    bit p-1), ``hb`` its value in the top byte.  ``sp_borrow`` (default a
    cleared flag): the sp compare's borrow-in; the other operand's sp makes sp
    also 1 where that is set and t == (mask << r) - 1, which no caller sees
    (z and the NaN test read t, not sp)."""
    nb = fmt.nbytes
    j, r = divmod(fmt.man_bits, 8)                    # j == nb - 1
    u = _U()
    u.X = X = _planes(bits, nb)
    u.top = X[-1]
    u.t = alu.and_(X[j], K(0x7F))
    u.ef = u.t if r == 0 else alu.funnel(K(0), u.t, r)
    u.sp = _cmp(K((fmt.exp_mask << r) - 1), u.t, K.f0() if sp_borrow is None else sp_borrow)
    u.z = _cmp(u.t, K(1 << r), u.sp)                  # t < 2**r + sp: ef == 0
    if left:
        lo = [K(0)] + X[:j]
        sig = [alu.funnel(X[i], lo[i], r + 1) for i in range(j + 1)]
        sig[-1] = alu.or_(sig[-1], K(0x80))
        u.sig, u.hb = sig, 0x80
    elif r == 0:
        u.sig, u.hb = X[:j] + [K(1)], 1
    else:
        u.sig = X[:j] + [alu.or_(alu.and_(X[j], K((1 << r) - 1)), K(1 << r))]
        u.hb = 1 << r
    return u


def _raw_isnan_r(u, fmt, K):
    """(t : X[j-1] ... X[0]) > (mask << r : 0 ...): ef all ones and fraction
    != 0, exact whatever sp says; the chain starts from z (0 where ef > 0)."""
    j, r = divmod(fmt.man_bits, 8)
    c = u.z
    for x in u.X[:j]:
        c = _cmp(K(0), x, c)
    return _cmp(K(fmt.exp_mask << r), u.t, c)


def _mul_raw_ftz(a_bits, b_bits, fmt, mode, K):
    nb, m, eb = fmt.nbytes, fmt.man_bits, fmt.exp_bits
    j, r = divmod(m, 8)
    A = _raw_unpack_r(a_bits, fmt, K, True)
    B = _raw_unpack_r(b_bits, fmt, K, False, A.sp)
    sgn, zero, spec, R, nf, sflag, rc = _raw_product(A, B, fmt, mode, K)
    lo, _ = alu.add(A.ef, B.ef, nf)                   # s = efa + efb + nf (eb + 1 bits)
    E = [K(0)] * j + [lo if r == 0 else alu.funnel(lo, K(0), 8 - r)]
    out, _ = alu.add_chain([R[i + 1] if i + 1 < len(R) else K(0) for i in range(nb)], E, rc)
    # v' = out[j] >> r: tiny v' <= 2**(eb-1), overflow v' >= mask + 2**(eb-1)
    h = 1 << (eb - 1)
    tiny = _cmp(out[j], K((h + 1) << r), zero)
    ovf = _cmp(K(((fmt.exp_mask + h) << r) - 1), out[j], spec)
    return _raw_finish(out, tiny, ovf, zero, spec, sgn, sflag, A, B,
                       lambda u: _raw_isnan_r(u, fmt, K), fmt, mode, K)

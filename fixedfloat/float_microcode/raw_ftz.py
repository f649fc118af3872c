"""The raw-exponent flush-to-zero multiply (binary32, bfloat16; binary16 and
the other right-aligned formats whose width is a multiple of 8).

With flush-to-zero a product needs no operand normaliser and no result
denormaliser, and these programs go further than the byte-layout multiply:
the nine ``mac`` partial products of binary32 (108 + 3 stores) stay -- the
bytes below the guard byte feed the round bit through carries, so they
cannot be replaced by an OR-reduction -- but the exponent never becomes a
2-byte word:

* Exponent in "raw" form (byte-aligned, exp_bits == 8: the top byte is
  sign | ef >> 1 and byte j = m // 8 holds the exponent lsb at bit 7, so
  ``funnel(top, X[j], 7)`` is the whole field and nb = j + 2).  The packed
  word is built from s = efa + efb + nf (nf = the product's top bit, the
  carry-in of the one add) as ``(s << (m+1)) + (R >> 8) + round_carry``; the
  true encoding is that minus 2**(width-2) (s = e1 + 128).  The 9 bits v'
  above the fraction of the raw word are (biased result exponent + 128) mod
  512; for operands with fields 1..254 the biased exponent lies in [-125,
  383] (a span of 509 < 512), so tiny (<= 0) is v' <= 128 and overflow
  (>= 255) is v' >= 383: two 2-byte compares on the raw word, after
  rounding.  The bias and the sign go in with one ``sub`` of
  ``funnel(sign(ta ^ tb), 0x80, 1)`` = 0x40 or 0xC0 (mod 256).
* Right-aligned, width % 8 == 0 (the exponent sits in the top byte under the
  sign: j = nb - 1, exp_bits <= 7).  With s = efa + efb + nf the packed word
  ``(s << m) + (R >> 8) + round_carry`` is the encoding plus 2**(width-2),
  and its top exp_bits+1 bits v' are the biased result exponent F plus
  2**(exp_bits-1), in [3, 2**(exp_bits+1) - 1] for operand fields
  1..mask-1: no wrap, so tiny (F <= 0) and overflow (F >= mask) are one
  compare each on the top byte.  Operand a is unpacked left-aligned (hidden
  bit on top of its P bytes) and b right-aligned, so R is the product bytes
  from P-1 up.
* Sticky is a flag (a compare chain over the product bytes below the guard
  byte) folded into the round compare, not jammed into the guard byte.
* Flags whose value only matters in lanes where another flag is 0 serve as
  that compare chain's borrow-in (no separate flag clear): e.g. za = ef < 1
  + sp is exactly "ef == 0" (sp lanes have ef = 255).
* Overrides (zero / overflow / special) are enable-masked moves of raw
  constant bytes, one move per byte where the override values agree.
"""

from __future__ import annotations

from .. import alu, words
from .. import rounding as R_
from ..byteplanes import encoding_planes, from_encoding_planes
from ..words import Consts
from .common import Unpacked, product_bytes, spare

__all__ = ["mul_aligned", "mul_right"]


def _raw_unpack(bits, fmt, K, sp_borrow=None):
    """Planes X, exponent field ef, sp (ef == 255), z (ef == 0), significand
    (P bytes, hidden bit OR-ed in unconditionally).  ``sp_borrow`` (default:
    a cleared flag) is the borrow-in of the sp compare: passing the other
    operand's sp makes sp also 1 where that is set and ef == 254, which no
    caller can see (``spec`` is the OR of both; z and the NaN test stay exact
    there, see ``_raw_isnan``)."""
    nb, j = fmt.nbytes, fmt.man_bits // 8
    u = Unpacked()
    u.X = X = encoding_planes(bits, nb)
    u.top = X[-1]
    u.ef = alu.funnel(X[j + 1], X[j], 7)
    u.sp = alu.compare(K(0xFE), u.ef, K.f0() if sp_borrow is None else sp_borrow)
    u.z = alu.compare(u.ef, K(1), u.sp)                      # ef < 1 + sp: ef == 0
    u.sig = X[:j] + [alu.or_(X[j], K(0x80))]
    return u


def _raw_isnan(u, K):
    """sp and fraction != 0: (X[j] : X[j-1] ...) > (0x80 : 0 ...), a compare
    chain starting from z (0 where ef >= 254).  On the raw byte X[j] (exponent
    lsb at bit 7) the chain is also 0 where ef == 254 (even: bit 7 clear)."""
    c = u.z
    for x in u.X[:len(u.sig) - 1]:
        c = alu.compare(K(0), x, c)
    return alu.flag_and(u.sp, alu.compare(K(0x80), u.X[len(u.sig) - 1], c))


def _key_bytes(v, nb):
    return tuple((v >> (8 * i)) & 0xFF for i in range(nb))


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
    (None: no bits below the guard byte) and the sign flag:
    ``rounding.micro_increment`` on a ``GuardByte`` with a separate sticky (a
    never-increment is a cleared flag, the packing add chain's carry-in)."""
    rc = R_.micro_increment(mode, R_.GuardByte(R0, K, sticky=st), sflag, lsb)
    return K.f0() if rc is False else rc


def _raw_product(A, B, fmt, mode, K):
    """The shared front of the raw-exponent flush-to-zero multiplies: the sign byte
    (0xFF / 0x00), the zero and special flags, the P x P byte product normalised by one bit
    (R = its top W bytes, nf = 1 where it was already normalised) and the round carry (sticky
    from the bytes below the guard byte).  Returns (sgn, zero, spec, R, nf, sflag, rc)."""
    P = len(A.sig)
    sgn = alu.sign(alu.xor(A.top, B.top))             # 0xFF / 0x00
    zero = alu.flag_or(A.z, B.z)
    spec = alu.flag_or(A.sp, B.sp)
    acc = product_bytes(A.sig, B.sig, K)
    f = alu.compare(acc[-1], K(0x80 >> spare(fmt)), zero)   # top bit clear (zero lanes: any)
    nf = alu.flag_not(f)
    R, _ = words.shift1_masked_word(f, acc[P - 1:], zero, left=True, bits=1)  # zero lanes: any
    st = None
    if P > 1:
        st = zero
        for x in acc[:P - 1]:
            st = alu.compare(K(0), x, st)                    # bytes below the guard: sticky
    sflag = alu.flag_from(sgn) if R_.reads_sign(mode) else None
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
    to_inf = R_.micro_overflow_to_inf(mode, sflag)
    if to_inf is True:
        pairs.append((alu.flag_or(ovf, spec), INF))
    elif to_inf is False:
        pairs += [(ovf, MAX), (spec, INF)]
    else:
        pairs += [(ovf, MAX), (alu.flag_or(alu.flag_and(ovf, to_inf), spec), INF)]
    out = _overrides(out, pairs, K)
    na, nbn = isnan(A), isnan(B)
    # - raw + sign (the borrow-in is na: those lanes are overwritten below)
    out[-1], _ = alu.sub(out[-1], alu.funnel(sgn, K(0x80), 1), na)
    invalid = alu.flag_and(spec, zero)
    out[-1] = alu.or_masked(invalid, out[-1], K(0x80))
    out = words.move_changed(nbn, B.X, out)
    out = words.move_changed(na, A.X, out)
    qb = m - 1
    q = alu.flag_or(alu.flag_or(na, nbn), invalid)
    out[qb // 8] = alu.or_masked(q, out[qb // 8], K(1 << (qb % 8)))
    return from_encoding_planes(out)


def mul_aligned(a_bits, b_bits, fmt, mode, ftz=True):
    """Flush-to-zero multiply of a byte-aligned format with 8 exponent bits
    (binary32, bfloat16)."""
    K = Consts(len(a_bits))
    j = fmt.man_bits // 8
    A = _raw_unpack(a_bits, fmt, K)
    B = _raw_unpack(b_bits, fmt, K, A.sp)
    sgn, zero, spec, R, nf, sflag, rc = _raw_product(A, B, fmt, mode, K)
    lo, c1 = alu.add(A.ef, B.ef, nf)                  # s = efa + efb + nf (9 bits)
    E = [K(0)] * j + [alu.funnel(lo, K(0), 1), alu.funnel(c1, lo, 1)]
    out, _ = words.add_chain(R[1:] + [K(0)], E, rc)
    # raw v' = (out[j+1] : bit 7 of out[j]); tiny: v' <= 128; overflow: v' >= 383
    tiny = alu.compare(out[j + 1], K(0x40), alu.compare(out[j], K(0x80), zero))
    ovf = alu.compare(K(0xBF), out[j + 1], alu.compare(K(0x7F), out[j], spec))
    return _raw_finish(out, tiny, ovf, zero, spec, sgn, sflag, A, B,
                       lambda u: _raw_isnan(u, K), fmt, mode, K)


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
    u = Unpacked()
    u.X = X = encoding_planes(bits, nb)
    u.top = X[-1]
    u.t = alu.and_(X[j], K(0x7F))
    u.ef = u.t if r == 0 else alu.funnel(K(0), u.t, r)
    u.sp = alu.compare(K((fmt.exp_mask << r) - 1), u.t, K.f0() if sp_borrow is None else sp_borrow)
    u.z = alu.compare(u.t, K(1 << r), u.sp)                  # t < 2**r + sp: ef == 0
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
        c = alu.compare(K(0), x, c)
    return alu.compare(K(fmt.exp_mask << r), u.t, c)


def mul_right(a_bits, b_bits, fmt, mode, ftz=True):
    """Flush-to-zero multiply of a right-aligned format whose width is a multiple
    of 8 (binary16, 8-bit formats)."""
    K = Consts(len(a_bits))
    nb, m, eb = fmt.nbytes, fmt.man_bits, fmt.exp_bits
    j, r = divmod(m, 8)
    A = _raw_unpack_r(a_bits, fmt, K, True)
    B = _raw_unpack_r(b_bits, fmt, K, False, A.sp)
    sgn, zero, spec, R, nf, sflag, rc = _raw_product(A, B, fmt, mode, K)
    lo, _ = alu.add(A.ef, B.ef, nf)                   # s = efa + efb + nf (eb + 1 bits)
    E = [K(0)] * j + [lo if r == 0 else alu.funnel(lo, K(0), 8 - r)]
    out, _ = words.add_chain([R[i + 1] if i + 1 < len(R) else K(0) for i in range(nb)], E, rc)
    # v' = out[j] >> r: tiny v' <= 2**(eb-1), overflow v' >= mask + 2**(eb-1)
    h = 1 << (eb - 1)
    tiny = alu.compare(out[j], K((h + 1) << r), zero)
    ovf = alu.compare(K(((fmt.exp_mask + h) << r) - 1), out[j], spec)
    return _raw_finish(out, tiny, ovf, zero, spec, sgn, sflag, A, B,
                       lambda u: _raw_isnan_r(u, fmt, K), fmt, mode, K)

"""Multi-byte words built from ALU micro-operations (the microcode toolkit).

Every function here is a short, data-independent chain of ``fixedfloat.alu``
micro-ops over several bytes; the fixed-point, floating-point and conversion
microcode is written with them (``alu`` holds the single-byte micro-ops only).
Two levels:

* **Byte lists** (the first half): a number is a list of byte planes, least
  significant first, with no signedness attached -- what the float programs
  juggle.  ``Consts`` gives a program its constant bytes.  The *fused chains*
  (``add_chain``, ``compare_chain``, ``select_word``, ``move_masked_word``,
  ``shift1_masked_rows``, ...) compute ``n`` byte micro-ops in one numpy pass
  and charge exactly ``n`` times the micro-op's cost-table entry
  (``alu.charge``): the same results and cycles as ``n`` separate calls.
* **Words** (the second half): a ``Word`` is a byte list plus a signedness that
  says how its top byte extends -- what the fixed-point programs use.

Conventions
-----------
* Arithmetic is modulo ``256**nbytes`` of the result; Word operands shorter
  than the result are sign- or zero-extended (one ``alu.sign`` or
  ``alu.const`` for the extension byte, read as often as needed).
* Whole-byte shifts cost nothing (the program just addresses other bytes);
  a sub-byte constant shift costs one ``alu.funnel`` per result byte.
* Flags are uint8 0/1 arrays per lane.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import alu
from .byteplanes import Packed, from_planes, packed, to_planes, word_of

U8 = np.uint8
U16 = np.uint16


@dataclass(slots=True)
class Word:
    """``b``: byte planes, least significant first; ``signed``: top byte is
    two's complement."""

    b: list
    signed: bool

    @property
    def nbytes(self) -> int:
        return len(self.b)

    @property
    def lanes(self) -> int:
        return self.b[0].shape[0]


def load(raw: np.ndarray, nbytes: int, signed: bool) -> Word:
    """The word holding ``raw`` (already in pixel memory: no cycles)."""
    return Word(to_planes(raw, nbytes), signed)


def value(w: Word) -> np.ndarray:
    """The integers a word holds (reading pixel memory: no cycles)."""
    return from_planes(w.b, w.signed)


class Consts:
    """Constant bytes of one program, each written once (``alu.const``: 1 cycle
    the first time a value is asked for), as shared read-only arrays: ``k(v)``
    is the byte ``v``; ``k.word(v, n)`` the ``n`` bytes of ``v``; ``k.f0()`` /
    ``k.f1()`` a cleared / set carry flag (one ``flag`` cycle each call)."""

    def __init__(self, lanes: int):
        self.lanes = lanes
        self._c: dict[int, np.ndarray] = {}

    def __call__(self, v: int) -> np.ndarray:
        c = self._c.get(v)
        if c is None:
            c = self._c.get(v & 0xFF)
            if c is None:
                c = self._c[v & 0xFF] = alu.const_shared(v, self.lanes)
            self._c[v] = c
        return c

    def word(self, v: int, nbytes: int) -> list:
        return [self((v >> (8 * i)) & 0xFF) for i in range(nbytes)]

    def f0(self) -> np.ndarray:
        return alu.flag_set(0, self.lanes)

    def f1(self) -> np.ndarray:
        return alu.flag_set(1, self.lanes)


# == byte lists ================================================================
# -- fused chains: one call = n byte micro-ops (same results, carries and cycles) --
def move_masked_word(en: np.ndarray, src: list, dst: list) -> list:
    """``move_masked`` of each byte pair (``len(dst)`` moves)."""
    alu.charge("move", len(dst))
    m = np.negative(en.astype(U8, copy=False))
    return [d ^ ((s ^ d) & m) for s, d in zip(src, dst)]


def shift1_masked_word(en: np.ndarray, word: list, carry_in: np.ndarray, left: bool = True,
                       bits: int = 1) -> tuple[list, np.ndarray]:
    """A ``shift1`` chain written only in enabled lanes, through all bytes of
    ``word`` (low byte first for a left shift, high byte first for a right
    shift; each 1 read + 1 write): returns (bytes, the bits that leave the last
    byte, for every lane)."""
    rows, carry = shift1_masked_rows(en, _stacked(word), carry_in, left, bits)
    return list(rows), carry


def compare_chain(a: list, b: list, borrow: np.ndarray) -> np.ndarray:
    """``compare`` chained from the low byte up (``len(a)`` compares): the
    final borrow, i.e. 1 where the unsigned multi-byte ``a < b`` (or equal and
    ``borrow``)."""
    alu.charge("compare", len(a))
    zero = alu.const_zero(a[0].shape[0]) if a else None
    if a and alu.is_cleared_flag(borrow):
        c = a[0] < b[0]                    # borrow-in 0: skip the equality term
        a, b = a[1:], b[1:]
    else:
        c = borrow.view(bool) if borrow.dtype == U8 else borrow.astype(bool)
    for x, y in zip(a, b):
        if y is zero:                      # x < 0 never: borrow through where x == 0
            c = (x == y) & c
        elif x is zero:                    # 0 < y, or y == 0 and the borrow
            c = (y != x) | c
        else:
            c = (x < y) | ((x == y) & c)
    return c.view(U8)


def select_word(flag: np.ndarray, a: list, b: list) -> list:
    """``select`` of each byte pair (``len(a)`` selects)."""
    alu.charge("select", len(a))
    m = np.negative(flag.astype(U8, copy=False))
    zero = alu.const_zero(m.shape[0])
    return [x & m if y is zero else y ^ ((x ^ y) & m) for x, y in zip(a, b)]


def add_chain(a: list, b: list, carry: np.ndarray, carry_out: bool = True
              ) -> tuple[list, np.ndarray]:
    """``add`` chained from the low byte up (``len(a)`` adds): (bytes, carry out; None
    without ``carry_out``).  Packed operands (``byteplanes.Packed``) of at most 7 bytes are
    added as integers in one pass (the same bytes and carry)."""
    alu.charge("add", len(a))
    n = len(a)
    if not carry_out and _same_words(a, b, n):
        x = a.word + b.word                        # modulo the word: the low n bytes exact
        if not alu.is_cleared_flag(carry):
            x += carry
        return packed(x, n), None
    if 0 < n <= 7 and n == len(b):
        x, y = word_of(a, n), word_of(b, n)
        if x is not None and y is not None:
            x += y
            x += carry
            return packed(x, n), (x >> np.uint64(8 * n)).astype(U8) if carry_out else None
    out, c = [], carry.astype(U16)
    for x, y in zip(a, b):
        t = x.astype(U16) + y + c
        out.append(t.astype(U8))
        c = t >> 8
    return out, c.astype(U8)


def _same_words(a: list, b: list, n: int) -> bool:
    """Both ``n`` planes packed in words of one dtype holding at least ``n`` bytes."""
    return (isinstance(a, Packed) and isinstance(b, Packed) and a.word is not None
            and b.word is not None and n == len(b) and a.word.dtype == b.word.dtype
            and n <= a.word.dtype.itemsize)


def xor_word(a: list, b: np.ndarray) -> list:
    """``xor`` of each byte of ``a`` with the byte ``b`` (``len(a)`` logic ops)."""
    alu.charge("logic", len(a))
    return [x ^ b for x in a]


def bits_of(a: np.ndarray, nbits: int) -> list:
    """The low ``nbits`` bits of ``a`` as flags, low bit first: what a chain of
    ``nbits`` right shifts by one through the carry (``shift1``) peels off."""
    alu.charge("shift1", nbits)
    a = a.astype(U8, copy=False)
    return [(a >> U8(i)) & U8(1) for i in range(nbits)]


def shift1_masked_rows(en: np.ndarray, A: np.ndarray, carry_in: np.ndarray, left: bool = True,
                       bits: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """``shift1_masked_word`` on a word held as a 2-D array (bytes x lanes,
    least significant row first): ``A.shape[0]`` shift1 micro-ops."""
    if not 1 <= bits <= 7:
        raise ValueError(f"shift1_masked_rows amount {bits} outside 1..7")
    alu.charge("shift1", A.shape[0])
    cin = carry_in.astype(U8, copy=False)
    if left:
        out = A >> U8(8 - bits)
        Y = A * U8(1 << bits)
        Y[1:] |= out[:-1]
        Y[0] |= cin
        carry = out[-1]
    else:
        up = U8(1 << (8 - bits))
        Y = A >> U8(bits)
        Y[:-1] |= A[1:] * up                  # each byte's low bits, moved to the top (wraps)
        Y[-1] |= cin * up
        carry = A[0] & U8((1 << bits) - 1)
    m = np.negative(en.astype(U8, copy=False))
    Y ^= A
    Y &= m
    Y ^= A
    return Y, carry


def move_masked_rows(en: np.ndarray, S: np.ndarray, D: np.ndarray, rows) -> np.ndarray:
    """``move_masked`` of rows ``rows`` of 2-D words (``len(rows)`` moves):
    D[i] = S[i] where enabled, for i in rows; other rows of D unchanged."""
    rows = list(rows)
    alu.charge("move", len(rows))
    m = np.negative(en.astype(U8, copy=False))
    out = D.copy()
    if rows:
        lo, hi = rows[0], rows[-1] + 1
        if rows == list(range(lo, hi)):
            d = out[lo:hi]
            d ^= (S[lo:hi] ^ d) & m
        else:
            for i in rows:
                out[i] ^= (S[i] ^ out[i]) & m
    return out



def sub_chain(a: list, b: list, borrow: np.ndarray, borrow_out: bool = True
              ) -> tuple[list, np.ndarray]:
    """``sub`` chained from the low byte up (one per byte pair): (bytes of
    ``a - b - borrow``, borrow out; None without ``borrow_out``).  Packed operands of at
    most 7 bytes: one integer pass."""
    alu.charge("sub", min(len(a), len(b)))
    n = len(a)
    if not borrow_out and _same_words(a, b, n):
        x = a.word - b.word                        # modulo the word: the low n bytes exact
        if not alu.is_cleared_flag(borrow):
            x -= borrow
        return packed(x, n), None
    if 0 < n <= 7 and n == len(b):
        x, y = word_of(a, n), word_of(b, n)
        if x is not None and y is not None:
            t = x.view(np.int64)
            t -= y.view(np.int64)
            t -= borrow
            bo = (t < 0).view(U8) if borrow_out else None
            t &= np.int64((1 << (8 * n)) - 1)
            return packed(t.view(np.uint64), n), bo
    out, c = [], borrow.astype(np.int16)
    for x, y in zip(a, b):
        t = x.astype(np.int16) - y - c
        out.append(t.astype(U8))
        c = (t < 0).astype(np.int16)
    return out, c.astype(U8)


def select_byte(flag: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """One ``select`` (``a`` where ``flag``, else ``b``) by the fused path."""
    return select_word(flag, [a], [b])[0]


def shift_in(word: list, bit: np.ndarray) -> list:
    """``word`` shifted left one place with ``bit`` entering at the bottom (a
    ``shift1`` per byte; the bit leaving the top is dropped)."""
    out, c = [], bit
    for x in word:
        y, c = alu.shift1(x, c, left=True)
        out.append(y)
    return out


# -- byte-list helpers ------------------------------------------------------------
def _pairwise(op, f, a, b):
    """``op(f, a', b')`` on the byte pairs that differ (a byte paired with
    itself needs no instruction); the other positions keep ``b``'s byte."""
    idx = [i for i, (x, y) in enumerate(zip(a, b)) if x is not y]
    out = list(b)
    if idx:
        for i, v in zip(idx, op(f, [a[i] for i in idx], [b[i] for i in idx])):
            out[i] = v
    return out


def select_changed(f: np.ndarray, a: list, b: list) -> list:
    """``a`` where ``f`` else ``b``, bytewise: one ``select`` per position
    whose two bytes are not the same array."""
    return _pairwise(select_word, f, a, b)


def move_changed(f: np.ndarray, src: list, dst: list) -> list:
    """Enable-masked moves ``dst[i] = src[i]`` where ``f``: one ``move`` per
    position whose two bytes are not the same array."""
    return _pairwise(move_masked_word, f, src, dst)


def less(a: list, b: list, k: Consts) -> np.ndarray:
    """Flag: unsigned ``a < b`` (a compare chain seeded with a cleared flag)."""
    return compare_chain(list(a), list(b), k.f0())


def or_all(a: list) -> np.ndarray:
    """OR of all bytes (nonzero iff the number is): ``len(a) - 1`` logic ops."""
    x = a[0]
    for y in a[1:]:
        x = alu.or_(x, y)
    return x


def any_set(a: list, k: Consts) -> np.ndarray:
    """Flag: the number is nonzero (``0 < or_all(a)``: one compare)."""
    return alu.compare(k(0), or_all(a), k.f0())


def byte_at(a: list, i: int, k: Consts) -> np.ndarray:
    """Byte ``i`` of ``a``; the constant 0 outside it."""
    return a[i] if 0 <= i < len(a) else k(0)


def shr_bytes(a: list, bits: int, nbytes: int, k: Consts) -> list:
    """Logical ``a >> bits`` (a constant) as ``nbytes`` bytes; bytes above
    ``a`` are zero, and a result byte fed only by them costs nothing."""
    q, r = divmod(bits, 8)
    out = []
    for j in range(nbytes):
        lo, hi = j + q, j + q + 1
        if r == 0:
            out.append(byte_at(a, lo, k))
        elif lo >= len(a):
            out.append(k(0))
        else:
            out.append(alu.funnel(byte_at(a, hi, k), a[lo], r))
    return out


def shl_bytes(a: list, bits: int, nbytes: int, k: Consts) -> list:
    """``a << bits`` (a constant) as ``nbytes`` bytes (high bits dropped);
    bytes outside ``a`` are zero, and a result byte fed only by them costs
    nothing."""
    q, r = divmod(bits, 8)
    out = []
    for j in range(nbytes):
        hi, lo = j - q, j - q - 1
        if r == 0:
            out.append(byte_at(a, hi, k))
        elif not (0 <= hi < len(a) or 0 <= lo < len(a)):
            out.append(k(0))
        else:
            out.append(alu.funnel(byte_at(a, hi, k), byte_at(a, lo, k), 8 - r))
    return out


def bit_flag(x: np.ndarray, j: int, k: Consts) -> np.ndarray:
    """Flag = bit ``j`` (0..7) of the byte ``x`` (a funnel, unless j = 0, and a
    flag load)."""
    return alu.flag_from(x if j == 0 else alu.funnel(k(0), x, j))


def as_rows(word: list, k: Consts) -> tuple[np.ndarray, list]:
    """A byte list as a 2-D array (bytes x lanes) for the ``*_rows`` chains,
    and which rows are the constant 0."""
    return _stacked(word), [w is k(0) for w in word]


def _stacked(word: list) -> np.ndarray:
    """The bytes of ``word`` as the rows of a new 2-D uint8 array."""
    out = np.empty((len(word), word[0].shape[0]), U8)
    for i, w in enumerate(word):
        out[i] = w
    return out


def lt_pow2(a: list, t: int, k: Consts) -> np.ndarray:
    """Flag: the unsigned number ``a < 2**t`` (0 <= t < 8*len(a)): a compare
    chain over the bytes from t's byte up."""
    q, r = divmod(t, 8)
    return compare_chain(a[q:], [k(1 << r)] + [k(0)] * (len(a) - q - 1), k.f0())


# == words =====================================================================
def const_word(value_: int, nbytes: int, k: Consts, signed: bool = True) -> Word:
    """A word of immediates (one ``const`` per distinct byte value)."""
    return Word(k.word(value_, nbytes), signed)


def ext_byte(w: Word, k: Consts) -> np.ndarray:
    """The byte that extends ``w`` upward: its sign byte, or zero."""
    return alu.sign(w.b[-1]) if w.signed else k(0)


def extend(w: Word, nbytes: int, k: Consts) -> Word:
    """``w`` as ``nbytes`` bytes: truncated (free) or extended."""
    if nbytes <= w.nbytes:
        return Word(w.b[:nbytes], w.signed)
    e = ext_byte(w, k)
    return Word(w.b + [e] * (nbytes - w.nbytes), w.signed)


def add(a: Word, b: Word, nbytes: int, k: Consts, signed: bool = True) -> Word:
    """``a + b`` modulo ``256**nbytes``."""
    a, b = extend(a, nbytes, k), extend(b, nbytes, k)
    out, _ = add_chain(a.b, b.b, alu.flag_set(0, a.lanes), carry_out=False)
    return Word(out, signed)


def sub(a: Word, b: Word, nbytes: int, k: Consts, signed: bool = True) -> Word:
    """``a - b`` modulo ``256**nbytes``."""
    a, b = extend(a, nbytes, k), extend(b, nbytes, k)
    out, _ = sub_chain(a.b, b.b, alu.flag_set(0, a.lanes), borrow_out=False)
    return Word(out, signed)


def neg(a: Word, nbytes: int, k: Consts) -> Word:
    """``-a`` modulo ``256**nbytes`` (subtract from a zero constant)."""
    return sub(const_word(0, 1, k, signed=False), a, nbytes, k, signed=True)


def cond_neg(a: Word, flag: np.ndarray, nbytes: int, k: Consts) -> Word:
    """``-a`` where ``flag`` is 1, ``a`` elsewhere: ``(a xor m) + flag`` with
    ``m`` = 0xFF per flagged lane (one ``select`` for the mask)."""
    a = extend(a, nbytes, k)
    m = alu.select(flag, k(0xFF), k(0))
    c = flag
    out = []
    for x in a.b:
        s, c = alu.add(alu.xor(x, m), k(0), c)
        out.append(s)
    return Word(out, True)


def shl(a: Word, bits: int, nbytes: int, k: Consts) -> Word:
    """``a * 2**bits`` modulo ``256**nbytes`` for a constant ``bits`` >= 0."""
    if bits == 0:
        return extend(a, nbytes, k)              # the same micro-ops as the general path
    q = bits // 8
    src = extend(a, max(nbytes - q, 1), k).b if nbytes > q else []
    return Word(shl_bytes(src, bits, nbytes, k), a.signed)


def shr(a: Word, bits: int, nbytes: int, k: Consts) -> Word:
    """``floor(a / 2**bits)`` (arithmetic for signed, logical for unsigned)
    as ``nbytes`` bytes, for a constant ``bits`` >= 0."""
    q, r = divmod(bits, 8)
    src = extend(a, nbytes + q + (1 if r else 0), k).b
    return Word(shr_bytes(src, bits, nbytes, k), a.signed)


def select(flag: np.ndarray, a: Word, b: Word, nbytes: int, k: Consts) -> Word:
    """``a`` where ``flag`` is 1, else ``b`` (enable-masked moves)."""
    a, b = extend(a, nbytes, k), extend(b, nbytes, k)
    return Word(select_word(flag, a.b, b.b), a.signed or b.signed)


def or_bytes(w: Word) -> np.ndarray:
    """OR of all bytes of ``w`` (nonzero iff ``w`` is nonzero)."""
    return or_all(w.b)


def nonzero(w: Word, k: Consts) -> np.ndarray:
    """Flag: ``w != 0``."""
    # x != 0  <=>  not (x < 1): the borrow of x - 1 is 1 exactly for x == 0
    return alu.flag_not(alu.compare(or_bytes(w), k(1), alu.flag_const(0, w.lanes)))


def low_nonzero(w: Word, nbits: int, k: Consts) -> np.ndarray:
    """Flag: the low ``nbits`` (>= 1) bits of ``w`` are not all zero (an
    ``and`` for a partial byte, then ``nonzero``)."""
    q, r = divmod(nbits, 8)
    parts = list(w.b[:q])
    if r:
        parts.append(alu.and_(extend(w, q + 1, k).b[q], k((1 << r) - 1)))
    return nonzero(Word(parts, False), k)


def less_unsigned(a: Word, b: Word, k: Consts) -> np.ndarray:
    """Flag: unsigned ``a < b`` (zero-extended to one length; a compare chain
    seeded with a cleared flag)."""
    n = max(a.nbytes, b.nbytes)
    a, b = extend(Word(a.b, False), n, k), extend(Word(b.b, False), n, k)
    return compare_chain(a.b, b.b, alu.flag_const(0, a.lanes))


def add_flag(w: Word, flag: np.ndarray, k: Consts) -> Word:
    """``w + flag`` (the flag as the carry-in of an add chain of zero bytes),
    modulo the word: a rounding increment."""
    out, _ = add_chain(w.b, [k(0)] * w.nbytes, flag)
    return Word(out, w.signed)


def negative(w: Word) -> np.ndarray:
    """Flag: the top bit of ``w`` (its sign, when ``w`` is signed)."""
    return alu.flag_from(alu.sign(w.b[-1]))


def mul(a: Word, b: Word, nbytes: int, k: Consts) -> Word:
    """``a * b`` modulo ``256**nbytes``: schoolbook rows of ``alu.mac``.

    Row ``i`` adds ``a_i * b`` (``a_i`` the i-th byte, signed for the top byte
    of a signed ``a``) into the accumulator at byte ``i`` and writes its final
    carry into the fresh byte ``i + len(b)``.  The running sum's top byte is
    read as signed when ``b`` is signed, so no sign-extension passes are
    needed: the cost is one ``mac`` per partial product that reaches a kept
    byte plus one ``store`` per row carry.
    """
    n, m = a.nbytes, b.nbytes
    zero = k(0)
    acc: list = [None] * nbytes
    for i in range(min(n, nbytes)):
        a_top = a.signed and i == n - 1
        carry = zero
        for j in range(m):
            kk = i + j
            if kk >= nbytes:
                break
            lo, carry = alu.mac(
                acc[kk] if acc[kk] is not None else zero, a.b[i], b.b[j], carry,
                a_signed=a_top, b_signed=b.signed and j == m - 1,
                acc_signed=b.signed and i >= 1 and kk == i + m - 1,
                carry_signed=a_top and j > 0)
            acc[kk] = lo
        else:
            if i + m < nbytes:
                acc[i + m] = alu.store(carry)
    result_signed = a.signed or b.signed
    used = [x for x in acc if x is not None]
    w = Word(used if used else [zero], result_signed)
    if len(used) < nbytes:
        w = extend(w, nbytes, k)
    return w


def udivmod(x: Word, d: Word, k: Consts, want_remainder: bool = False
            ) -> tuple[Word, Word | None]:
    """Unsigned ``x // d`` (and ``x % d``) by non-restoring division.

    ``x`` and ``d`` are read as unsigned.  The partial remainder ``R``
    (``d.nbytes`` bytes, its extra sign bit in the flag) and the dividend /
    quotient ``X`` form one shift register: each of the ``8 * x.nbytes``
    steps shifts ``X`` left one bit (quotient bit in, dividend bit out into
    ``R``) and adds or subtracts ``d`` as ``R``'s sign says.  The quotient is
    exact for ``d > 0``; for ``d == 0`` it is all ones and the remainder is
    ``x``'s low bytes (callers define what they return).
    """
    lanes = x.lanes
    xb = list(x.b)
    rb = [k(0) for _ in range(d.nbytes)]
    nonneg = alu.flag_const(1, lanes)          # R = 0 >= 0: first step subtracts
    qbit = None
    for _ in range(8 * len(xb)):
        c = qbit if qbit is not None else alu.flag_const(0, lanes)
        for i in range(len(xb)):
            xb[i], c = alu.shift1(xb[i], c)
        shift_in, carry = c, nonneg
        for i in range(len(rb)):
            rb[i], carry, shift_in = alu.divstep(rb[i], shift_in, d.b[i], carry, nonneg,
                                                 top=(i == len(rb) - 1))
        nonneg = carry
        qbit = nonneg
    c = qbit
    for i in range(len(xb)):
        xb[i], c = alu.shift1(xb[i], c)
    rem = None
    if want_remainder:
        # R < 0: add d back (masked): R + (d where negative else 0)
        neg_flag = alu.flag_not(nonneg)
        back = Word([alu.select(neg_flag, y, k(0)) for y in d.b], False)
        rem = add(Word(rb, False), back, len(rb), k, signed=False)
    return Word(xb, False), rem


def usqrt(x: Word, k: Consts) -> Word:
    """``floor(sqrt(x))`` of an unsigned word, by non-restoring digit steps.

    ``x`` (``n`` bytes) is consumed two bits per step from the top
    (``alu.shift1`` by 2 per byte); the remainder has ``ceil((4n + 4) / 8)``
    bytes (a spare sign bit) and the root ``ceil(n / 2)`` bytes; each of the
    ``4n`` steps is one ``alu.sqrtstep`` per remainder byte and one
    ``alu.shift1`` per root byte.  Result: ``ceil(n / 2)`` bytes, unsigned.
    """
    lanes = x.lanes
    n = x.nbytes
    xb = list(x.b)
    nr = (4 * n + 4 + 7) // 8
    nq = (n + 1) // 2
    rb = [k(0) for _ in range(nr)]
    qb = [k(0) for _ in range(nq)]
    nonneg = alu.flag_const(1, lanes)
    zero = k(0)
    for _ in range(4 * n):
        c = zero
        for i in range(n):
            xb[i], c = alu.shift1(xb[i], c, bits=2)
        shift_in, carry = c, nonneg
        for i in range(nr):
            root = qb[i] if i < nq else zero
            below = qb[i - 1] if 1 <= i <= nq else zero
            rb[i], carry, shift_in = alu.sqrtstep(rb[i], shift_in, root, below, carry, nonneg,
                                                  low=(i == 0), top=(i == nr - 1))
        nonneg = carry
        c = nonneg
        for i in range(nq):
            qb[i], c = alu.shift1(qb[i], c)
    return Word(qb, False)

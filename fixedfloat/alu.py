"""The PE's 8-bit ALU: micro-operations over lanes.

A *byte* here is a numpy ``uint8`` array with one element per processing
element (PE); a *flag* is a ``uint8`` array of 0/1 per PE (the carry/borrow
flag or the enable flag).  Every function below is one micro-operation: it
computes its result for all lanes at once and charges
``MICRO_OP_CYCLES[name]`` cycles once (a SIMD array pays per instruction, not
per lane).  Multi-byte numbers are lists of bytes, least significant first
(``fixedfloat.byteplanes``); the chains of micro-ops over them (add chains,
compare chains, masked word moves and shifts) live in ``fixedfloat.words``.

Semantics are exact integer semantics on bytes; none of them depends on
anything but its arguments.  The enable flag is modelled by ``select``: an
enable-masked move writes ``a`` where the flag is set and keeps ``b``
elsewhere, which is what a PE whose enable bit is clear does by not writing.
"""

from __future__ import annotations

import numpy as np

from .costs import MICRO_OP_CYCLES as _COST
from .cycles import _counters, _frames, charge_micro


def charge(name: str, count: int = 1) -> None:
    """Charge ``count`` instructions of micro-op ``name`` (its cost-table entry
    each).  Every micro-op below charges through here, and so do the fused
    chains of ``fixedfloat.words`` (``count`` byte micro-ops computed in one
    numpy pass): nothing else reads the cost table.  (With no counter and no
    recording frame a charge reaches nobody: skipped here, a call saved.)"""
    if _frames or _counters:
        charge_micro(name, count * _COST[name])


U8 = np.uint8
U16 = np.uint16
I32 = np.int32


def _u8(x: np.ndarray) -> np.ndarray:
    return (x & 0xFF).astype(U8)


def const(value: int, lanes: int) -> np.ndarray:
    """Broadcast the immediate byte ``value`` (0..255) to every lane."""
    charge("const")
    return np.full(lanes, value & 0xFF, dtype=U8)


def move(a: np.ndarray) -> np.ndarray:
    """Copy a byte."""
    charge("move")
    return a.copy()


def flag_const(value: int, lanes: int) -> np.ndarray:
    """Set (1) or clear (0) the carry flag in every lane."""
    charge("flag")
    return np.full(lanes, 1 if value else 0, dtype=U8)


def add(a: np.ndarray, b: np.ndarray, carry: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``a + b + carry`` -> (low byte, carry out)."""
    charge("add")
    if a.dtype == U8 and b.dtype == U8:          # bytes: wrap in uint8, carries by compare
        s = a + b
        c = s < a
        s += carry
        c |= s < carry
        return s, c.view(U8)
    t = a.astype(U16)
    t += b
    t += carry
    return t.astype(U8), (t >> 8).astype(U8)


def sub(a: np.ndarray, b: np.ndarray, borrow: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``a - b - borrow`` -> (low byte, borrow out: 1 if it went below 0)."""
    charge("sub")
    t = a.astype(np.int16)
    t -= b
    t -= borrow
    return t.astype(U8), (t < 0).view(U8)            # astype keeps the low byte


def compare(a: np.ndarray, b: np.ndarray, borrow: np.ndarray) -> np.ndarray:
    """Borrow out of ``a - b - borrow`` (flag only; nothing written): 1 where
    ``a < b + borrow``.

    Chained from the low byte up, the final borrow is 1 exactly when the
    unsigned multi-byte ``a < b`` (``fixedfloat.words.compare_chain``)."""
    charge("compare")
    if a.dtype == U8 and b.dtype == U8 and borrow.dtype == U8:
        if is_cleared_flag(borrow):
            return (a < b).view(U8)
        zero = _CONST_CACHE.get((0, a.shape[0]))
        if a is zero:                                # 0 < b, or b == 0 and the borrow
            return ((b != a) | borrow.view(bool)).view(U8)
        if b is zero:                                # a < 0 never
            return ((a == b) & borrow.view(bool)).view(U8)
        return ((a < b) | ((a == b) & borrow.view(bool))).view(U8)
    return ((a.astype(I32) - b - borrow) < 0).astype(U8)

def and_(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    charge("logic")
    return a & b


def or_(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    charge("logic")
    return a | b


def xor(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    charge("logic")
    return a ^ b


def not_(a: np.ndarray) -> np.ndarray:
    charge("not")
    return ~a


def sign(a: np.ndarray) -> np.ndarray:
    """0xFF where bit 7 of ``a`` is set, else 0x00 (arithmetic shift by 7)."""
    charge("sign")
    if a.dtype == U8:
        return (a.view(np.int8) >> np.int8(7)).view(U8)
    return _u8(-(a.astype(I32) >> 7))


def funnel(hi: np.ndarray, lo: np.ndarray, k: int) -> np.ndarray:
    """Low byte of the 16-bit ``(hi:lo) >> k`` for a constant 0 <= k <= 8.

    Shifting a multi-byte number by a constant number of bits is one funnel
    per result byte; whole-byte shifts are free (a different byte address)."""
    if not 0 <= k <= 8:
        raise ValueError(f"funnel shift amount {k} outside 0..8")
    charge("funnel")
    if hi.dtype == U8 and lo.dtype == U8:            # bytes: two shifts wrapping in uint8
        if k == 0:
            return lo.copy()
        if k == 8:
            return hi.copy()
        out = lo >> U8(k)
        out |= hi << U8(8 - k)
        return out
    return _u8(((hi.astype(I32) << 8) | lo) >> k)


def select(flag: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a`` where ``flag`` is 1, else ``b``: an enable-masked move."""
    charge("select")
    return np.where(flag.astype(bool), a, b).astype(U8)


def flag_from(cond: np.ndarray) -> np.ndarray:
    """Load the enable/carry flag from bit 0 of a byte."""
    charge("flag")
    return cond & U8(1) if cond.dtype == U8 else (cond & 1).astype(U8)


def flag_not(f: np.ndarray) -> np.ndarray:
    """Invert a flag (flip the enable bits, as an ``else`` does)."""
    charge("flag")
    return f ^ U8(1) if f.dtype == U8 else (f ^ 1).astype(U8)


def flag_and(f: np.ndarray, g: np.ndarray) -> np.ndarray:
    charge("flag")
    return f & g


def flag_or(f: np.ndarray, g: np.ndarray) -> np.ndarray:
    charge("flag")
    return f | g


def flag_xor(f: np.ndarray, g: np.ndarray) -> np.ndarray:
    charge("flag")
    return f ^ g


def mul(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unsigned 8x8 -> 16 multiply: (low byte, high byte)."""
    charge("mul")
    t = a.astype(I32) * b
    return _u8(t), _u8(t >> 8)


def _as_int(x: np.ndarray, signed: bool) -> np.ndarray:
    v = x.astype(I32)
    return v - ((v & 0x80) << 1) if signed else v


def mac(acc: np.ndarray, a: np.ndarray, b: np.ndarray, carry: np.ndarray, *,
        a_signed: bool = False, b_signed: bool = False, acc_signed: bool = False,
        carry_signed: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """One schoolbook multiply step: ``t = acc + a*b + carry``.

    Returns (``t mod 256``, ``floor(t / 256)`` as a byte).  Each operand is
    read as an unsigned byte, or as a two's-complement byte when its
    ``*_signed`` flag is set (the multiplier supports signed operands; the
    top byte of a signed number is its signed digit).  The caller guarantees
    the carry fits a byte in the interpretation it next reads it with.
    """
    charge("mac")
    t = (_as_int(acc, acc_signed) + _as_int(a, a_signed) * _as_int(b, b_signed)
         + _as_int(carry, carry_signed))
    return _u8(t), _u8(t >> 8)


def store(carry: np.ndarray) -> np.ndarray:
    """Write a byte held in the ALU (a multiply row's final carry) to memory."""
    charge("store")
    return carry.astype(U8)


def shift1(a: np.ndarray, carry_in: np.ndarray, left: bool = True, bits: int = 1
           ) -> tuple[np.ndarray, np.ndarray]:
    """Shift a byte ``bits`` (1..7) places through the carry.

    Left: ``(a << bits) | carry_in`` -> (byte, the ``bits`` top bits out).
    Right: ``(a >> bits) | (carry_in << (8 - bits))`` -> (byte, the low bits out)."""
    if not 1 <= bits <= 7:
        raise ValueError(f"shift1 amount {bits} outside 1..7")
    charge("shift1")
    a32 = a.astype(I32)
    if left:
        return _u8((a32 << bits) | carry_in), (a32 >> (8 - bits)).astype(U8)
    return (_u8((a32 >> bits) | (carry_in.astype(I32) << (8 - bits))),
            (a32 & ((1 << bits) - 1)).astype(U8))


def divstep(rem: np.ndarray, shift_in: np.ndarray, d: np.ndarray, carry: np.ndarray,
            subtract: np.ndarray, *, top: bool = False, bits: int = 1
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One byte of a non-restoring divide (``bits`` = 1) or square-root
    (``bits`` = 2) step.

    The remainder byte is shifted left ``bits`` places with ``shift_in`` (the
    top bits of the byte below, or the next dividend bits) entering at the
    bottom, then ``d`` is added (``subtract`` = 0) or its complement is added
    (``subtract`` = 1; the caller's low-byte carry is then 1).  Returns
    (result byte, carry out, the bits shifted out of the top).

    With ``top=True`` (the remainder's most significant byte) the carry out is
    replaced by the *non-negative* flag of the widened remainder: the partial
    remainder of a non-restoring step lies in [-D, D), one bit wider than its
    bytes, and that extra sign bit is (carry out) xor (top bit shifted out)
    xor (subtract) -- the ALU sets the flag from it at no extra cost.  For
    ``bits`` = 2 the caller guarantees the remainder bytes have a spare top
    bit, so the sign is bit 7 of the result.
    """
    charge("divstep")
    r32 = rem.astype(I32)
    shifted = ((r32 << bits) | shift_in) & 0xFF
    dd = np.where(subtract.astype(bool), (~d.astype(I32)) & 0xFF, d)
    t = shifted + dd + carry
    out_bits = (r32 >> (8 - bits)).astype(U8)
    if top:
        if bits == 1:
            sign = ((t >> 8) ^ (r32 >> 7) ^ subtract) & 1
        else:
            sign = (t >> 7) & 1
        return _u8(t), (1 - sign).astype(U8), out_bits
    return _u8(t), (t >> 8).astype(U8), out_bits


def sqrtstep(rem: np.ndarray, shift_in: np.ndarray, root: np.ndarray, root_below: np.ndarray,
             carry: np.ndarray, subtract: np.ndarray, *, low: bool = False, top: bool = False
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One byte of a non-restoring square-root step.

    Shifts the remainder byte left two places (``shift_in``: the two bits
    entering from below) and adds or subtracts one byte of the trial value
    ``4*Q + 1`` (subtract) / ``4*Q + 3`` (add).  The ALU forms the trial byte
    from the root byte ``root`` and the top two bits of ``root_below`` (for
    the ``low`` byte: the constant 01 / 11), so only the remainder byte and the
    root byte are read: the same memory traffic as ``divstep``, the same cost.
    With ``top=True`` the carry out is replaced by the non-negative flag
    (bit 7 of the result; the caller keeps a spare top bit in the remainder).
    Returns (result byte, carry out or flag, the two bits shifted out).
    """
    charge("divstep")
    r32 = rem.astype(I32)
    shifted = ((r32 << 2) | shift_in) & 0xFF
    if low:
        below = np.where(subtract.astype(bool), 1, 3).astype(I32)
    else:
        below = root_below.astype(I32) >> 6
    trial = ((root.astype(I32) << 2) | below) & 0xFF
    dd = np.where(subtract.astype(bool), (~trial) & 0xFF, trial)
    t = shifted + dd + carry
    out_bits = (r32 >> 6).astype(U8)
    if top:
        return _u8(t), (1 - ((t >> 7) & 1)).astype(U8), out_bits
    return _u8(t), (t >> 8).astype(U8), out_bits


# -- enable-masked forms --------------------------------------------------------
# Seed 5.1: every PE has "an enable flag indicating the active processors"; a
# disabled PE computes but does not write.  So "if (f) x = op(x, ...)" on the
# array is the plain instruction issued with the enable flag loaded from ``f``:
# it costs exactly what the unmasked instruction costs (the same memory reads
# and the one write), and disabled lanes keep the destination byte.  These
# helpers charge the unmasked op's cost-table entry; the destination is the
# first byte operand (``dst`` for ``move_masked``), which the caller must treat
# as overwritten.  (Before these existed the only way was ``select``: 2 reads +
# 1 write on top of computing the new value.)  ``en`` is a flag (uint8 0/1).
def _blend(en: np.ndarray, new: np.ndarray, old: np.ndarray) -> np.ndarray:
    """``new`` where ``en`` (0/1) is 1, else ``old`` (bytes; branch-free)."""
    m = np.negative(en if en.dtype == U8 else en.astype(U8))
    if old.dtype != U8:
        old = old.astype(U8)
    t = new ^ old if new.dtype == U8 else new.astype(U8) ^ old
    t &= m
    t ^= old
    return t


def move_masked(en: np.ndarray, src: np.ndarray, dst: np.ndarray) -> np.ndarray:
    """``dst = src`` in enabled lanes (a ``move``: 1 read + 1 write)."""
    charge("move")
    return _blend(en, src, dst)


def or_masked(en: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a |= b`` in enabled lanes (a ``logic`` op: 2 reads + 1 write)."""
    charge("logic")
    m = np.negative(en if en.dtype == U8 else en.astype(U8))
    if b.dtype != U8:
        b = b.astype(U8)
    t = b & m                                     # a | b where enabled, a elsewhere
    t |= a if a.dtype == U8 else a.astype(U8)
    return t


def sub_masked(en: np.ndarray, a: np.ndarray, b: np.ndarray, borrow: np.ndarray
               ) -> np.ndarray:
    """``a -= b + borrow`` in enabled lanes (a ``sub``); returns the byte (the
    borrow out is left unread: no program reads it)."""
    charge("sub")
    if a.dtype == U8 and b.dtype == U8:
        t = a - b                                    # modulo 256
        t -= borrow
        return _blend(en, t, a)
    t = a.astype(np.int16) - b - borrow
    return _blend(en, t.astype(U8), a)


def random(plane: np.ndarray) -> np.ndarray:
    """The host's per-lane random byte for this operation (stochastic
    rounding), written into pixel memory: one write (``fixedfloat.rounding``
    describes the random plane).  Returns it."""
    charge("random")
    return plane.astype(U8, copy=False)


def sqrt_setup() -> None:
    """The fixed per-operation cost of a fixed-point square root (a calibrated
    entry of the cost table: see ``fixedfloat.costs``).  Touches no data."""
    charge("sqrt_setup")



# -- shared read-only constants --------------------------------------------------
# Shared read-only constants: a flag or immediate that the PE re-creates for
# 1 cycle each time is the same array every time (nothing ever writes one).
_FLAG_CACHE: dict = {}
_CONST_CACHE: dict = {}


def _shared(cache: dict, value: int, lanes: int) -> np.ndarray:
    """A read-only array of ``value`` per lane, made once per (value, lanes)."""
    arr = cache.get((value, lanes))
    if arr is None:
        arr = np.full(lanes, value, dtype=U8)
        arr.setflags(write=False)
        cache[(value, lanes)] = arr
    return arr


def flag_set(value: int, lanes: int) -> np.ndarray:
    """``flag_const``: set (1) or clear (0) the carry flag in every lane (1
    cycle), returning a shared read-only array (callers never write flags)."""
    charge("flag")
    return _shared(_FLAG_CACHE, 1 if value else 0, lanes)



def const_shared(value: int, lanes: int) -> np.ndarray:
    """``const``: broadcast the immediate byte ``value`` (1 cycle: 1 write),
    returning a shared read-only array (callers never write it)."""
    charge("const")
    return _shared(_CONST_CACHE, value & 0xFF, lanes)



def const_zero(lanes: int):
    """The shared constant byte 0 of ``const_shared(0, lanes)`` if it exists (None
    otherwise), so fused chains can tell a constant-zero operand; no cycles."""
    return _CONST_CACHE.get((0, lanes))


def is_cleared_flag(f: np.ndarray) -> bool:
    """True if ``f`` is the shared cleared flag of ``flag_set(0, ...)`` (a chain
    seeded with it may skip the equality term of its first step)."""
    return f is _FLAG_CACHE.get((0, f.shape[0]))

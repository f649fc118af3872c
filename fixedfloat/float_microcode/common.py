"""Pieces shared by the float microcode's program families (byte layout,
generic, raw-exponent flush-to-zero multiply, miscellaneous ops): format
layout facts, the unpacked-operand record, sign and quiet-bit helpers, the
byte product and the square-root digit recurrence."""

from __future__ import annotations

from types import SimpleNamespace as Unpacked   # an unpacked operand: attributes set per program

from .. import alu, words
from ..float_format import FloatFormat

__all__ = ["Unpacked", "aligned", "spare", "step_cap", "power_steps", "put_sign", "quiet",
           "product_bytes", "sqrt_digits"]


def aligned(fmt: FloatFormat) -> bool:
    """p % 8 == 0: the significand fills whole bytes (binary32, bfloat16)."""
    return fmt.precision % 8 == 0


def spare(fmt: FloatFormat) -> int:
    """s: the zero bits above the hidden bit in the top significand byte."""
    return -fmt.precision % 8


def step_cap(need: int) -> int:
    """The smallest all-ones shift cap >= ``need`` (a binary step count)."""
    return (1 << need.bit_length()) - 1


def power_steps(limit: int) -> list:
    """The powers of two <= ``limit``, largest first (the steps of a masked
    binary shifter)."""
    k, out = 1, []
    while k <= limit:
        out.append(k)
        k <<= 1
    return out[::-1]


def put_sign(out, sf, fmt, K):
    """The encoding bytes ``out`` with the sign bit set where the flag ``sf`` is
    (an OR and a select on the top byte)."""
    tb = (fmt.width - 1) % 8
    out = list(out)
    out[-1] = alu.select(sf, alu.or_(out[-1], K(1 << tb)), out[-1])
    return out


def quiet(X, fmt, K):
    """The encoding bytes ``X`` with the quiet bit set (one OR)."""
    qb = fmt.man_bits - 1
    X = list(X)
    X[qb // 8] = alu.or_(X[qb // 8], K(1 << (qb % 8)))
    return X


def product_bytes(N, O, K):
    """The 2P bytes of the unsigned P x P byte product ``N * O``: schoolbook
    rows of ``alu.mac``, one ``store`` per row carry (``words.mul``)."""
    return words.mul(words.Word(list(N), False), words.Word(list(O), False), 2 * len(N), K).b


def sqrt_digits(V, Kr, K):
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
            op[b0] = alu.or_(F[b0], words.select_byte(q, K(1 << b1), K(3 << b1)))
        else:
            op[b0] = alu.or_(F[b0], K(0x80))
            op[b0 + 1] = words.select_byte(q, F[b0 + 1], alu.or_(F[b0 + 1], K(1)))
        c, sin, nv = q, K(0), []
        for i, (x, y) in enumerate(zip(V, op)):
            v, c, sin = alu.divstep(x, sin, y, c, q, top=(i == RB - 1))
            nv.append(v)
        V, q = nv, c
        c0, c1 = divmod(t + 1, 8)
        F[c0] = alu.or_masked(q, F[c0], K(1 << c1))
    return F, V, q

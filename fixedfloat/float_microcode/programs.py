"""Which float program runs for which operation and format: the one table.

``PROGRAMS[op]`` lists (condition, program) rows; the first row whose
condition holds for the format and the flush-to-zero setting runs.  The
conditions are facts of the layouts the programs are written for
(``byte_layout``: whole significand bytes over a guard byte, exponent below
256; ``raw_ftz``: an exponent field that packs raw; ``generic``: anything).
"""

from __future__ import annotations

from functools import partial

from ..float_format import FloatFormat
from . import byte_ops, generic, raw_ftz
from .common import aligned

__all__ = ["PROGRAMS", "program", "add", "sub", "mul", "div", "sqrt", "convert"]


def byte_layout(fmt: FloatFormat, ftz: bool = False) -> bool:
    """The byte layout fits: p % 8 == 0 (binary32, bfloat16), or p <= 24 with at
    most 8 exponent bits (binary16, ...: the significand right-aligned)."""
    if fmt.exp_bits > 8:
        return aligned(fmt)
    return aligned(fmt) or fmt.precision <= 24


def byte_layout_narrow(fmt: FloatFormat, ftz: bool = False) -> bool:
    """The byte layout with at most 8 exponent bits (mul, div: the packing of a
    product or quotient and the denormaliser assume |e1| < 256; byte-aligned
    formats with 9..11 exponent bits gave wrong results there)."""
    return fmt.exp_bits <= 8 and byte_layout(fmt)


def raw_aligned(fmt: FloatFormat, ftz: bool) -> bool:
    """Flush-to-zero, p % 8 == 0, 8 exponent bits (binary32, bfloat16)."""
    return ftz and aligned(fmt) and fmt.exp_bits == 8


def raw_right(fmt: FloatFormat, ftz: bool) -> bool:
    """Flush-to-zero, right-aligned byte layout, width a multiple of 8 (the sign
    on bit 7 of the top byte: binary16, 8-bit formats)."""
    return ftz and byte_layout(fmt) and not aligned(fmt) and fmt.width % 8 == 0


def anything(fmt: FloatFormat, ftz: bool = False) -> bool:
    return True


PROGRAMS = {
    "add":     ((byte_layout, partial(byte_ops.addsub, negate_b=False)),
                (anything, partial(generic.addsub, negate_b=False))),
    "sub":     ((byte_layout, partial(byte_ops.addsub, negate_b=True)),
                (anything, partial(generic.addsub, negate_b=True))),
    "mul":     ((raw_aligned, raw_ftz.mul_aligned),
                (raw_right, raw_ftz.mul_right),
                (byte_layout_narrow, byte_ops.mul),
                (anything, generic.mul)),
    "div":     ((byte_layout_narrow, byte_ops.div),
                (anything, generic.div)),
    "sqrt":    ((byte_layout, byte_ops.sqrt),
                (anything, generic.sqrt)),
    "convert": ((anything, generic.convert),),
}


def program(op: str, fmt: FloatFormat, ftz: bool):
    """The program that runs ``op`` on ``fmt`` (``PROGRAMS``: first row that holds)."""
    for applies, prog in PROGRAMS[op]:
        if applies(fmt, ftz):
            return prog
    raise AssertionError(f"no program for {op} on {fmt}")   # the last row always applies


def add(a_bits, b_bits, fmt, mode, ftz=False):
    return program("add", fmt, ftz)(a_bits, b_bits, fmt, mode, ftz)


def sub(a_bits, b_bits, fmt, mode, ftz=False):
    return program("sub", fmt, ftz)(a_bits, b_bits, fmt, mode, ftz)


def mul(a_bits, b_bits, fmt, mode, ftz=False):
    return program("mul", fmt, ftz)(a_bits, b_bits, fmt, mode, ftz)


def div(a_bits, b_bits, fmt, mode, ftz=False):
    return program("div", fmt, ftz)(a_bits, b_bits, fmt, mode, ftz)


def sqrt(a_bits, fmt, mode, ftz=False):
    return program("sqrt", fmt, ftz)(a_bits, fmt, mode, ftz)


def convert(bits, src: FloatFormat, dst: FloatFormat, mode: str, ftz=False):
    """Convert encodings of ``src`` to ``dst`` (``generic.convert``)."""
    return program("convert", src, ftz)(bits, src, dst, mode, ftz)

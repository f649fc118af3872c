"""The SIMD instruction set: what the microprocessor sends to the PE array.

The microprocessor runs a shader's uniform code and all uniform control flow
and emits a *stream* of SIMD instructions (seed 6.1.6); a ``Stream`` is a
list of the instructions below.  Operands are byte addresses in pixel
memory; every instruction runs on all PEs at once and writes only the
enabled ones (``sim.memory.Region.store``).  Costs are per instruction, the
same whatever the enable mask (a disabled PE still spends the time), and
come from ``fixedfloat.costs`` via the micro-operations listed here.

=====================  =====================================================
instruction            effect / cost
=====================  =====================================================
``FixedBinary``        ``dst = a op b`` for op in add, sub, mul, div, mod,
                       min, max.  Result format ``out_fmt`` (default: the
                       op's bottom-up format, ``result_format()``).  add /
                       sub / mul / div / mod compute directly into
                       ``out_fmt`` (wrapping, like ``fixedfloat.add(out=)``);
                       min / max compute in ``minmax_format`` and, if
                       ``out_fmt`` differs, are followed by a charged
                       ``cast``.  Cost: the fixedfloat op (+ cast).
``FixedUnary``         ``dst = op(a)`` for op in neg, abs, sqrt; same
                       ``out_fmt`` rule (sqrt: natural format + cast).
``Cast``               ``dst = cast(src, dst_fmt, rounding, overflow)``.
``Compare``            ``enable &= (a op b)`` for op in lt, le, gt, ge, eq,
                       ne.  Cost: ``fixed.compare`` + one ``flag`` (AND
                       into the enable flag).
``EnablePush``         save the enable set (the enclosing set of an ``if``).
                       Cost: one ``store`` (the flag byte to the stack).
``EnableElse``         ``enable = top & ~enable``: flip within the
                       enclosing set.  Cost: two ``flag``.
``EnablePop``          restore the saved set.  Cost: one ``flag`` (load the
                       enable flag from the stack byte).
``Broadcast``          ``dst = uniform`` (a host memory name or a constant,
                       converted on the host to ``fmt``): one ``const``
                       per byte.
``Move``               copy ``nbytes`` bytes: one ``move`` per byte.
``TextureLookup``      ``dst = texture[t, s]`` (nearest texel, repeat
                       wrap); see ``TEXTURE_ACCESS_CYCLES``.
=====================  =====================================================

An if/else is ``EnablePush, Compare, <true part>, EnableElse, <false part>,
EnablePop`` (seed 6.1.4: both parts are executed, the second with the
enable set flipped).  Conditions may nest; ``Compare`` may be repeated to
AND several conditions.

Extension point (floating point)
--------------------------------
Emulated IEEE instructions (``fixedfloat.floating``) are not defined here
yet.  To add them: subclass ``Instruction`` with a dataclass (e.g.
``FloatBinary(op, dst, a, b, fmt)``) whose ``touches()`` lists its memory
ranges, and register its executor with ``sim.execute.register(cls)``; the
executor loads/stores the raw encodings as unsigned fixed-point words of
``fmt`` width (``FixedFormat(bits, 0, False)``) and calls the Float ops so
that the cost table charges them.  Nothing else in ``sim`` needs to change.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Union

from fixedfloat import FixedFormat
from fixedfloat.fixed_format import (abs_format, add_format, div_format, minmax_format,
                                     mod_format, mul_format, neg_format, sqrt_format, sub_format)
from fixedfloat.costs import MICRO_OP_CYCLES
from fixedfloat.rounding import FIXED_DEFAULT_ROUNDING, check_overflow, check_rounding

#: Cycles of the texture-memory access itself (request out, texel back),
#: charged per ``TextureLookup`` as micro-op ``"texture"`` in addition to one
#: cycle per coordinate byte read and one ``store`` per result byte written.
#: The value lives in the one cost table (an uncalibrated placeholder there).
TEXTURE_ACCESS_CYCLES = MICRO_OP_CYCLES["texture"]

BINARY_OPS = ("add", "sub", "mul", "div", "mod", "min", "max")
UNARY_OPS = ("neg", "abs", "sqrt")
COMPARE_OPS = ("lt", "le", "gt", "ge", "eq", "ne")

_NATURAL_BINARY = {"add": add_format, "sub": sub_format, "mul": mul_format,
                   "div": div_format, "mod": mod_format, "min": minmax_format,
                   "max": minmax_format}
_NATURAL_UNARY = {"neg": neg_format, "abs": abs_format, "sqrt": sqrt_format}


def _fmt(name: str, f) -> None:
    if not isinstance(f, FixedFormat):
        raise TypeError(f"{name} must be a FixedFormat, got {type(f).__name__}")


def _addr(name: str, a) -> None:
    if isinstance(a, bool) or not isinstance(a, int) or a < 0:
        raise ValueError(f"{name} must be a non-negative byte address, got {a!r}")


class Instruction:
    """Base of every SIMD instruction.  ``touches()`` -> ``[(addr, nbytes)]``
    of the pixel memory it reads or writes (checked before it runs)."""

    def touches(self) -> list[tuple[int, int]]:
        return []


@dataclass(frozen=True)
class FixedBinary(Instruction):
    """``dst = a <op> b`` on fixed-point values (see module table)."""

    op: str
    dst: int
    a: int
    b: int
    a_fmt: FixedFormat
    b_fmt: FixedFormat
    out_fmt: FixedFormat | None = None

    def __post_init__(self):
        if self.op not in BINARY_OPS:
            raise ValueError(f"unknown fixed binary op {self.op!r}; expected one of {BINARY_OPS}")
        for n in ("dst", "a", "b"):
            _addr(n, getattr(self, n))
        _fmt("a_fmt", self.a_fmt)
        _fmt("b_fmt", self.b_fmt)
        if self.out_fmt is not None:
            _fmt("out_fmt", self.out_fmt)

    def natural_format(self) -> FixedFormat:
        """The op's bottom-up (full-precision) result format."""
        return _NATURAL_BINARY[self.op](self.a_fmt, self.b_fmt)

    def result_format(self) -> FixedFormat:
        """The format written at ``dst``."""
        return self.out_fmt or self.natural_format()

    def touches(self):
        return [(self.a, self.a_fmt.nbytes), (self.b, self.b_fmt.nbytes),
                (self.dst, self.result_format().nbytes)]


@dataclass(frozen=True)
class FixedUnary(Instruction):
    """``dst = <op>(a)`` for op in neg, abs, sqrt."""

    op: str
    dst: int
    a: int
    a_fmt: FixedFormat
    out_fmt: FixedFormat | None = None

    def __post_init__(self):
        if self.op not in UNARY_OPS:
            raise ValueError(f"unknown fixed unary op {self.op!r}; expected one of {UNARY_OPS}")
        _addr("dst", self.dst)
        _addr("a", self.a)
        _fmt("a_fmt", self.a_fmt)
        if self.out_fmt is not None:
            _fmt("out_fmt", self.out_fmt)

    def natural_format(self) -> FixedFormat:
        return _NATURAL_UNARY[self.op](self.a_fmt)

    def result_format(self) -> FixedFormat:
        return self.out_fmt or self.natural_format()

    def touches(self):
        return [(self.a, self.a_fmt.nbytes), (self.dst, self.result_format().nbytes)]


@dataclass(frozen=True)
class Cast(Instruction):
    """``dst = cast(src, dst_fmt)`` with ``rounding`` and ``overflow`` modes."""

    dst: int
    src: int
    src_fmt: FixedFormat
    dst_fmt: FixedFormat
    rounding: str = FIXED_DEFAULT_ROUNDING
    overflow: str = "wrap"

    def __post_init__(self):
        _addr("dst", self.dst)
        _addr("src", self.src)
        _fmt("src_fmt", self.src_fmt)
        _fmt("dst_fmt", self.dst_fmt)
        check_rounding(self.rounding)
        check_overflow(self.overflow)

    def touches(self):
        return [(self.src, self.src_fmt.nbytes), (self.dst, self.dst_fmt.nbytes)]


@dataclass(frozen=True)
class Compare(Instruction):
    """``enable &= (a <op> b)``; op in lt, le, gt, ge, eq, ne."""

    op: str
    a: int
    b: int
    a_fmt: FixedFormat
    b_fmt: FixedFormat

    def __post_init__(self):
        if self.op not in COMPARE_OPS:
            raise ValueError(f"unknown compare op {self.op!r}; expected one of {COMPARE_OPS}")
        _addr("a", self.a)
        _addr("b", self.b)
        _fmt("a_fmt", self.a_fmt)
        _fmt("b_fmt", self.b_fmt)

    def touches(self):
        return [(self.a, self.a_fmt.nbytes), (self.b, self.b_fmt.nbytes)]


@dataclass(frozen=True)
class EnablePush(Instruction):
    """Save the current enable set on the enable stack."""


@dataclass(frozen=True)
class EnableElse(Instruction):
    """``enable = saved & ~enable`` (the false part of the innermost ``if``)."""


@dataclass(frozen=True)
class EnablePop(Instruction):
    """Restore the enable set saved by the matching ``EnablePush``."""


@dataclass(frozen=True)
class Broadcast(Instruction):
    """``dst = value`` in every enabled PE.

    ``value`` is a host memory name (``str``, looked up at run time) or a
    constant (int, float or scalar ``Fixed``).  The host converts it to
    ``fmt`` with ``rounding``; ``overflow`` is "wrap", "saturate" or
    "error" (the default: a value outside ``fmt`` raises ``ValueError``)."""

    dst: int
    fmt: FixedFormat
    value: Union[str, int, float, Any]
    rounding: str = "half_even"
    overflow: str = "error"

    def __post_init__(self):
        _addr("dst", self.dst)
        _fmt("fmt", self.fmt)
        check_rounding(self.rounding)
        if self.overflow != "error":
            check_overflow(self.overflow)

    def touches(self):
        return [(self.dst, self.fmt.nbytes)]


@dataclass(frozen=True)
class Move(Instruction):
    """Copy ``nbytes`` bytes from ``src`` to ``dst`` (overlap-safe)."""

    dst: int
    src: int
    nbytes: int

    def __post_init__(self):
        _addr("dst", self.dst)
        _addr("src", self.src)
        if isinstance(self.nbytes, bool) or not isinstance(self.nbytes, int) or self.nbytes < 1:
            raise ValueError(f"nbytes must be a positive integer, got {self.nbytes!r}")

    def touches(self):
        return [(self.src, self.nbytes), (self.dst, self.nbytes)]


@dataclass(frozen=True)
class TextureLookup(Instruction):
    """``dst = texture[t, s]``: nearest-texel lookup with repeat wrap.

    ``s`` and ``t`` (format ``coord_fmt``) are texture coordinates, one
    period = 1.0; texel column ``floor(s * tex_width) mod tex_width``, row
    ``floor(t * tex_height) mod tex_height``.  The texel is stored at ``dst``
    in ``fmt``: a ``Fixed`` texture must already have format ``fmt``; a numpy
    image is converted (half_even, saturating) -- texture memory holds it in
    ``fmt``.  Cost: ``TEXTURE_ACCESS_CYCLES`` + one cycle per coordinate
    byte (micro-op ``"texture"``) + one ``store`` per result byte."""

    dst: int
    s: int
    t: int
    texture: str
    fmt: FixedFormat
    coord_fmt: FixedFormat

    def __post_init__(self):
        for n in ("dst", "s", "t"):
            _addr(n, getattr(self, n))
        _fmt("fmt", self.fmt)
        _fmt("coord_fmt", self.coord_fmt)

    def touches(self):
        n = self.coord_fmt.nbytes
        return [(self.s, n), (self.t, n), (self.dst, self.fmt.nbytes)]


#: A stream of SIMD instructions (what the microprocessor buffers, seed 6.1.6).
Stream = list[Instruction]

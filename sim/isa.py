"""The SIMD instruction set: what the microprocessor sends to the PE array.

(One module of about 900 lines on purpose: the instruction set is one concept,
this docstring is its reference table, and the rest is one small frozen
dataclass per instruction with its operand checks and ``touches()``; split
by family, the table would be parted from the classes it documents.)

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

Floating point, calls and loops
-------------------------------
Emulated IEEE binary floating point (``fixedfloat.floating``) is stored in
pixel memory as its raw encoding, ``fmt.nbytes`` bytes little-endian (the
bytes of an unsigned ``FixedFormat(fmt.width, 0, False)``).

=====================  =====================================================
``FloatBinary``        ``dst = a op b``, op in add, sub, mul, div, min, max,
                       mod (RenderMan ``a - b*floor(a/b)``); rounding
                       half_even (the current fixedfloat mode).  Cost: the
                       ``fixedfloat`` Float op(s).
``FloatUnary``         ``dst = op(a)``, op in neg, abs, sqrt, floor, ceil,
                       trunc.
``FloatCompare``       ``enable &= (a op b)``: Float compare + one ``flag``.
``FloatToFixed``       ``dst = Float.to_fixed(src, dst_fmt, rounding, overflow)``.
``FixedToFloat``       ``dst = Float.from_fixed(src, dst_fmt)``.
``FloatConvert``       ``dst = src.to_format(dst_fmt)`` (Float -> Float).
``Broadcast``          also takes a ``FloatFormat``: the host rounds the
                       uniform to it (nearest-even) and sends the encoding,
                       one ``const`` per byte.
``MathCall``           ``dst = mathlib.<func>(*args, variant=variant)`` on
                       binary32 ``Float`` operands; cycles are whatever the
                       mathlib composition of fixedfloat ops charges.
``ExternalCall``       ``dst = fn(*args)`` for a Python callable registered
                       with ``sim.externals.register(name, fn)``; ``fn`` gets
                       ``Fixed``/``Float`` per-lane values and must return
                       one of ``out_fmt``; its cycles are the fixedfloat ops
                       it runs.
``CompareTo``          ``dst = (a op b)`` as a 0/1 byte (a varying bool) for
                       Fixed (``a_fmt``/``b_fmt``) or Float operands.  Cost:
                       the compare + one ``store``.
``EnableAnd``          ``enable &= byte at src`` (a stored condition): one
                       ``flag`` to load it, one to AND it.
``BoolLogic``          ``dst = a and/or b``, ``not a`` on 0/1 bytes: one
                       ``logic`` (``not``: ``xor`` with a ``const`` 1).
``VectorCall``         ``dst = func(args)`` for the vector builtins of
                       ``sim.vector`` (dot, cross, length, distance, normalize,
                       faceforward, reflect) on binary32 components.
``LightModel``         one light's contribution to ambient / diffuse /
                       specular / phong (``sim.vector.light_model``).
``ConeTest``           ``enable &= normalize(L).normalize(axis) > cos_angle``
                       (illuminance / illuminate with an axis and angle).
``IndexedLoad``        ``dst = array[index]`` with a varying integer index
                       (compare with each element number + selects).
``IndexedStore``       ``array[index] = src`` with a varying index.
``FixedMathCall``      ``dst = mathlib.<func>(*args)`` on Fixed operands
                       (the shading helpers that are exact on fixed point).
``WhileAny``           a varying loop: repeat ``cond`` (ending in compares
                       that AND into the enable flag), then the host reads
                       the array's global "any PE enabled" line (one
                       ``flag``, a modelling choice: the wired-OR of the
                       enable flags read by the microprocessor), stop if
                       none is enabled, else run ``body``.  At most
                       ``max_iterations`` iterations (error beyond).  The
                       codegen wraps it in ``EnablePush`` / ``EnablePop``.
=====================  =====================================================

Neighbours, tables, random numbers and maps (pfman's RenderMan built-ins)
------------------------------------------------------------------------
=======================  ===================================================
``NeighbourDifference``  ``dst = f(neighbour) - f(self)`` along the region's x
                         or y axis: the forward difference, the backward one
                         in the last column / row (``sim.neighbours`` states
                         the model and its cost).
``TableLookup``          ``dst = table[index]`` with a varying integer index
                         and a uniform table the host holds: per entry one
                         compare of the index with k and, per byte, one
                         ``const`` (the host sends it) and one ``select``.
``PixelRandom``          ``dst = a pseudo-random binary32 in [0, 1)``, from the
                         PE's position in the region and ``seed``
                         (mathlib.cellnoise's hash; two ``store``s bring in the
                         position bytes).
``ShadowLookup``         the fraction of ``samples`` shadow-map taps that see
                         the point ``P`` behind the map's depth (``sim.maps``).
``EnvironmentLookup``    an environment map's texel in the direction ``R``
                         (``sim.maps``).
=======================  ===================================================

Adding an instruction: subclass ``Instruction`` with a frozen dataclass whose
``touches()`` lists its memory ranges and register its executor with
``sim.execute.register(cls)``.  Nothing else in ``sim`` needs to change.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Union

from fixedfloat import FLOAT32, FixedFormat, FloatFormat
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
    constant (int, float, scalar ``Fixed`` or, for a ``FloatFormat``
    ``fmt``, scalar ``Float``; floats are rounded with ``rounding`` and
    never overflow -- out of range becomes infinity, as IEEE says).  The host converts it to
    ``fmt`` with ``rounding``; ``overflow`` is "wrap", "saturate" or
    "error" (the default: a value outside ``fmt`` raises ``ValueError``)."""

    dst: int
    fmt: FixedFormat
    value: Union[str, int, float, Any]
    rounding: str = "half_even"
    overflow: str = "error"

    def __post_init__(self):
        _addr("dst", self.dst)
        if not isinstance(self.fmt, FloatFormat):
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
    image is converted (half_even, saturating; binary32 nearest-even for a
    FloatFormat) -- texture memory holds it in ``fmt``.  ``fmt`` and
    ``coord_fmt`` may be Fixed or Float formats; ``channel >= 0`` picks one
    channel of an ``(h, w, c)`` image (a colour texture is three lookups); a
    2-D image is a luminance texture, whose every channel is its value
    (OpenGL's GL_LUMINANCE).  Cost: ``TEXTURE_ACCESS_CYCLES`` + one cycle per coordinate
    byte (micro-op ``"texture"``) + one ``store`` per result byte."""

    dst: int
    s: int
    t: int
    texture: str
    fmt: Any
    coord_fmt: Any
    channel: int = -1

    def __post_init__(self):
        for n in ("dst", "s", "t"):
            _addr(n, getattr(self, n))
        _operand_fmt("fmt", self.fmt)
        _operand_fmt("coord_fmt", self.coord_fmt)
        if isinstance(self.channel, bool) or not isinstance(self.channel, int) or self.channel < -1:
            raise ValueError(f"channel must be -1 (a 2-D image) or a channel index, "
                             f"got {self.channel!r}")

    def touches(self):
        n = self.coord_fmt.nbytes
        return [(self.s, n), (self.t, n), (self.dst, self.fmt.nbytes)]





# ------------------------------------------------------------------ floating point

FLOAT_BINARY_OPS = ("add", "sub", "mul", "div", "min", "max", "mod")
FLOAT_UNARY_OPS = ("neg", "abs", "sqrt", "floor", "ceil", "trunc")


def _ffmt(name: str, f) -> None:
    if not isinstance(f, FloatFormat):
        raise TypeError(f"{name} must be a FloatFormat, got {type(f).__name__}")


@dataclass(frozen=True)
class FloatBinary(Instruction):
    """``dst = a <op> b`` on Floats of ``fmt`` (see module table)."""

    op: str
    dst: int
    a: int
    b: int
    fmt: FloatFormat

    def __post_init__(self):
        if self.op not in FLOAT_BINARY_OPS:
            raise ValueError(f"unknown float binary op {self.op!r}; "
                             f"expected one of {FLOAT_BINARY_OPS}")
        for n in ("dst", "a", "b"):
            _addr(n, getattr(self, n))
        _ffmt("fmt", self.fmt)

    def touches(self):
        n = self.fmt.nbytes
        return [(self.a, n), (self.b, n), (self.dst, n)]


@dataclass(frozen=True)
class FloatUnary(Instruction):
    """``dst = <op>(a)`` on a Float of ``fmt``."""

    op: str
    dst: int
    a: int
    fmt: FloatFormat

    def __post_init__(self):
        if self.op not in FLOAT_UNARY_OPS:
            raise ValueError(f"unknown float unary op {self.op!r}; "
                             f"expected one of {FLOAT_UNARY_OPS}")
        _addr("dst", self.dst)
        _addr("a", self.a)
        _ffmt("fmt", self.fmt)

    def touches(self):
        return [(self.a, self.fmt.nbytes), (self.dst, self.fmt.nbytes)]


@dataclass(frozen=True)
class FloatCompare(Instruction):
    """``enable &= (a <op> b)`` on Floats (NaN unordered: only ``ne`` holds)."""

    op: str
    a: int
    b: int
    fmt: FloatFormat

    def __post_init__(self):
        if self.op not in COMPARE_OPS:
            raise ValueError(f"unknown compare op {self.op!r}; expected one of {COMPARE_OPS}")
        _addr("a", self.a)
        _addr("b", self.b)
        _ffmt("fmt", self.fmt)

    def touches(self):
        return [(self.a, self.fmt.nbytes), (self.b, self.fmt.nbytes)]


def _conversion(ins, src_check, dst_check) -> None:
    """Common checks of the conversion instructions."""
    _addr("dst", ins.dst)
    _addr("src", ins.src)
    src_check("src_fmt", ins.src_fmt)
    dst_check("dst_fmt", ins.dst_fmt)


def _conversion_touches(ins) -> list:
    return [(ins.src, ins.src_fmt.nbytes), (ins.dst, ins.dst_fmt.nbytes)]


@dataclass(frozen=True)
class FloatToFixed(Instruction):
    """``dst = src`` converted from Float ``src_fmt`` to Fixed ``dst_fmt``."""

    dst: int
    src: int
    src_fmt: FloatFormat
    dst_fmt: FixedFormat
    rounding: str = FIXED_DEFAULT_ROUNDING
    overflow: str = "saturate"

    def __post_init__(self):
        _conversion(self, _ffmt, _fmt)
        check_rounding(self.rounding)
        check_overflow(self.overflow)

    touches = _conversion_touches


@dataclass(frozen=True)
class FixedToFloat(Instruction):
    """``dst = src`` converted from Fixed ``src_fmt`` to Float ``dst_fmt``
    (rounded to nearest even when it does not fit the significand)."""

    dst: int
    src: int
    src_fmt: FixedFormat
    dst_fmt: FloatFormat

    def __post_init__(self):
        _conversion(self, _fmt, _ffmt)

    touches = _conversion_touches


@dataclass(frozen=True)
class FloatConvert(Instruction):
    """``dst = src`` converted between two Float formats (nearest even)."""

    dst: int
    src: int
    src_fmt: FloatFormat
    dst_fmt: FloatFormat

    def __post_init__(self):
        _conversion(self, _ffmt, _ffmt)

    touches = _conversion_touches


# ------------------------------------------------------------------ calls

def _operand_fmt(name, f) -> None:
    if not isinstance(f, (FixedFormat, FloatFormat)):
        raise TypeError(f"{name} must be a FixedFormat or FloatFormat, got {type(f).__name__}")


def _args(name, args) -> tuple:
    if not isinstance(args, tuple):
        raise TypeError(f"{name} must be a tuple of (address, format) pairs, got {args!r}")
    for i, pair in enumerate(args):
        if not (isinstance(pair, tuple) and len(pair) == 2):
            raise TypeError(f"{name}[{i}] must be an (address, format) pair, got {pair!r}")
        _addr(f"{name}[{i}] address", pair[0])
        _operand_fmt(f"{name}[{i}] format", pair[1])
    return args


@dataclass(frozen=True)
class MathCall(Instruction):
    """``dst = mathlib.<func>(*args, variant=variant)`` on binary32 Floats.

    ``args`` are byte addresses of ``fmt`` Floats.  ``variant`` is "exact"
    or "fast" (seed 6.1.4)."""

    func: str
    dst: int
    args: tuple
    variant: str = "exact"
    fmt: FloatFormat = None

    def __post_init__(self):
        if not isinstance(self.func, str) or not self.func.isidentifier():
            raise ValueError(f"MathCall func must be a mathlib function name, got {self.func!r}")
        _addr("dst", self.dst)
        if not isinstance(self.args, tuple) or not self.args:
            raise TypeError(f"MathCall args must be a non-empty tuple of addresses, got {self.args!r}")
        for i, a in enumerate(self.args):
            _addr(f"args[{i}]", a)
        if self.variant not in ("exact", "fast"):
            raise ValueError(f"MathCall variant must be 'exact' or 'fast', got {self.variant!r}")
        if self.fmt is None:
            object.__setattr__(self, "fmt", FLOAT32)
        _ffmt("fmt", self.fmt)

    def touches(self):
        n = self.fmt.nbytes
        return [(a, n) for a in self.args] + [(self.dst, n)]


@dataclass(frozen=True)
class ExternalCall(Instruction):
    """``dst = fn(*args)`` for the Python callable registered as ``name``
    (``sim.externals``).  ``args``: ``((addr, fmt), ...)``; ``out_fmt``: the
    format the callable must return (checked, clear error if not)."""

    name: str
    dst: int
    args: tuple
    out_fmt: Any

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"ExternalCall name must be a non-empty string, got {self.name!r}")
        _addr("dst", self.dst)
        _args("args", self.args)
        _operand_fmt("out_fmt", self.out_fmt)

    def touches(self):
        return [(a, f.nbytes) for a, f in self.args] + [(self.dst, self.out_fmt.nbytes)]


# ------------------------------------------------------------------ loops

@dataclass(frozen=True)
class WhileAny(Instruction):
    """A varying loop (see module table): ``cond`` then, while any PE is
    enabled, ``body`` and ``cond`` again.  ``max_iterations`` bounds it."""

    cond: tuple
    body: tuple
    max_iterations: int = 1 << 16

    def __post_init__(self):
        for n in ("cond", "body"):
            v = getattr(self, n)
            if not isinstance(v, tuple) or not all(isinstance(i, Instruction) for i in v):
                raise TypeError(f"WhileAny {n} must be a tuple of Instructions, got {v!r}")
        if isinstance(self.max_iterations, bool) or not isinstance(self.max_iterations, int) \
                or self.max_iterations < 1:
            raise ValueError(f"max_iterations must be a positive integer, "
                             f"got {self.max_iterations!r}")

    def touches(self):
        return [t for i in self.cond + self.body for t in i.touches()]


# ------------------------------------------------------------------ varying booleans

@dataclass(frozen=True)
class CompareTo(Instruction):
    """``dst = 1 if (a <op> b) else 0`` (one byte) on Fixed or Float operands."""

    op: str
    dst: int
    a: int
    b: int
    a_fmt: Any
    b_fmt: Any

    def __post_init__(self):
        if self.op not in COMPARE_OPS:
            raise ValueError(f"unknown compare op {self.op!r}; expected one of {COMPARE_OPS}")
        for n in ("dst", "a", "b"):
            _addr(n, getattr(self, n))
        _operand_fmt("a_fmt", self.a_fmt)
        _operand_fmt("b_fmt", self.b_fmt)
        if isinstance(self.a_fmt, FloatFormat) != isinstance(self.b_fmt, FloatFormat) or (
                isinstance(self.a_fmt, FloatFormat) and self.a_fmt != self.b_fmt):
            raise TypeError(f"CompareTo operands must both be Fixed or both the same Float "
                            f"format, got {self.a_fmt} and {self.b_fmt}")

    def touches(self):
        return [(self.a, self.a_fmt.nbytes), (self.b, self.b_fmt.nbytes), (self.dst, 1)]


@dataclass(frozen=True)
class EnableAnd(Instruction):
    """``enable &= (byte at src) & 1``."""

    src: int

    def __post_init__(self):
        _addr("src", self.src)

    def touches(self):
        return [(self.src, 1)]


BOOL_OPS = ("and", "or", "not")


@dataclass(frozen=True)
class BoolLogic(Instruction):
    """``dst = a and b`` / ``a or b`` / ``not a`` on 0/1 bytes (``b`` unused for not)."""

    op: str
    dst: int
    a: int
    b: int = 0

    def __post_init__(self):
        if self.op not in BOOL_OPS:
            raise ValueError(f"unknown bool op {self.op!r}; expected one of {BOOL_OPS}")
        for n in ("dst", "a", "b"):
            _addr(n, getattr(self, n))

    def touches(self):
        return [(self.a, 1), (self.b, 1), (self.dst, 1)]


# ------------------------------------------------------------------ vectors and lights

def _components(name, args) -> None:
    if not isinstance(args, tuple):
        raise TypeError(f"{name} must be a tuple of byte addresses, got {args!r}")
    for i, a in enumerate(args):
        _addr(f"{name}[{i}]", a)


#: The vector builtins (``sim.vector``): name -> (triple arguments, result
#: components).  The arities are part of the instruction set; ``sim.vector``
#: implements the functions.
VECTOR_FUNCTIONS = {"dot": (2, 1), "cross": (2, 3), "length": (1, 1), "distance": (2, 1),
                    "normalize": (1, 3), "faceforward": (2, 3), "reflect": (2, 3)}

#: The light models (``sim.vector.light_model``): name -> the number of Float
#: argument components it takes before L and Cl.
LIGHT_MODEL_ARGS = {"ambient": 0, "diffuse": 3, "specular": 7, "phong": 7}


@dataclass(frozen=True)
class VectorCall(Instruction):
    """``dst.. = sim.vector.<func>(args)``: ``args`` are the addresses of the
    binary32 components (3 per triple argument, in order); the result's
    components are written at ``dst, dst+4, ...``."""

    func: str
    dst: int
    args: tuple
    fmt: FloatFormat = None

    def __post_init__(self):
        if self.func not in VECTOR_FUNCTIONS:
            raise ValueError(f"unknown vector function {self.func!r}; expected one of "
                             f"{sorted(VECTOR_FUNCTIONS)}")
        _addr("dst", self.dst)
        _components("args", self.args)
        n = self.triple_arguments() * 3
        if len(self.args) != n:
            raise ValueError(f"{self.func} takes {n} component addresses, got {len(self.args)}")
        if self.fmt is None:
            object.__setattr__(self, "fmt", FLOAT32)
        _ffmt("fmt", self.fmt)

    def triple_arguments(self) -> int:
        return VECTOR_FUNCTIONS[self.func][0]

    def result_components(self) -> int:
        return VECTOR_FUNCTIONS[self.func][1]

    def touches(self):
        n = self.fmt.nbytes
        return [(a, n) for a in self.args] + [(self.dst, n * self.result_components())]


@dataclass(frozen=True)
class LightModel(Instruction):
    """``dst.. = sim.vector.light_model(model, args, L, Cl, ambient_light,
    variant)``: ``args``/``L``/``Cl`` are component addresses (binary32); the
    colour is written at ``dst, dst+4, dst+8``; ``variant`` is mathlib's
    "exact" or "fast" pow."""

    model: str
    dst: int
    args: tuple
    L: tuple
    Cl: tuple
    ambient_light: bool
    fmt: FloatFormat = None
    variant: str = "exact"

    def __post_init__(self):
        if self.variant not in ("exact", "fast"):
            raise ValueError(f"LightModel variant must be 'exact' or 'fast', got {self.variant!r}")
        if self.model not in LIGHT_MODEL_ARGS:
            raise ValueError(f"unknown light model {self.model!r}; expected one of "
                             f"{sorted(LIGHT_MODEL_ARGS)}")
        _addr("dst", self.dst)
        for n in ("args", "L", "Cl"):
            _components(n, getattr(self, n))
        n = LIGHT_MODEL_ARGS[self.model]
        if len(self.args) != n or len(self.L) != 3 or len(self.Cl) != 3:
            raise ValueError(f"{self.model} takes {n} argument components "
                             f"and 3 each for L and Cl, got {len(self.args)}, {len(self.L)}, "
                             f"{len(self.Cl)}")
        if self.fmt is None:
            object.__setattr__(self, "fmt", FLOAT32)
        _ffmt("fmt", self.fmt)

    def touches(self):
        n = self.fmt.nbytes
        return [(a, n) for a in self.args + self.L + self.Cl] + [(self.dst, 3 * n)]


@dataclass(frozen=True)
class ConeTest(Instruction):
    """``enable &= normalize(L) . normalize(axis) > cos_angle`` (binary32
    components; ``cos_angle`` a host number, broadcast; a uniform axis is
    given as ``axis=()`` and ``axis_value``, three host numbers)."""

    L: tuple
    axis: tuple
    cos_angle: float
    fmt: FloatFormat = None
    axis_value: tuple | None = None

    def __post_init__(self):
        _components("L", self.L)
        _components("axis", self.axis)
        if self.axis == () and self.axis_value is not None:
            if len(self.axis_value) != 3:
                raise ValueError(f"ConeTest axis_value must be 3 numbers, got {self.axis_value!r}")
            object.__setattr__(self, "axis_value", tuple(float(v) for v in self.axis_value))
        elif len(self.axis) != 3 or self.axis_value is not None:
            raise ValueError("ConeTest takes 3 component addresses for the axis, or axis=() "
                             "and a uniform axis_value")
        if len(self.L) != 3:
            raise ValueError("ConeTest takes 3 component addresses for L")
        if self.fmt is None:
            object.__setattr__(self, "fmt", FLOAT32)
        _ffmt("fmt", self.fmt)

    def touches(self):
        return [(a, self.fmt.nbytes) for a in self.L + self.axis]


#: A stream of SIMD instructions (what the microprocessor buffers, seed 6.1.6).
Stream = list[Instruction]


# ------------------------------------------------------------------ indexed access and fixed calls
# (pfman: varying array indices, shading helpers on fixed point, bool -> number)

@dataclass(frozen=True)
class IndexedLoad(Instruction):
    """``dst = element index of the array at base``, per lane.

    The array has ``count`` elements of ``elem_bytes`` bytes at ``base``; the
    index is a Fixed integer (``index_fmt``, exp 0) at ``index``.  A lane
    whose index is outside ``0 .. count-1`` gets all-zero bytes.  Cost, per
    element k: one fixedfloat compare of the index with the constant k
    (``fixed.compare``) and one ``select`` per byte; plus one ``const`` per
    byte to clear ``dst``'s working copy."""

    dst: int
    base: int
    index: int
    index_fmt: FixedFormat
    elem_bytes: int
    count: int

    def __post_init__(self):
        for n in ("dst", "base", "index"):
            _addr(n, getattr(self, n))
        _indexed_checks(self)

    def touches(self):
        return [(self.base, self.elem_bytes * self.count), (self.index, self.index_fmt.nbytes),
                (self.dst, self.elem_bytes)]


@dataclass(frozen=True)
class IndexedStore(Instruction):
    """``element index of the array at base = src`` per enabled lane (a lane
    whose index is outside ``0 .. count-1`` stores nothing).  Cost, per
    element: the compare of ``IndexedLoad``, one ``flag`` (AND with the
    enable flag) and one ``select`` per byte."""

    base: int
    index: int
    index_fmt: FixedFormat
    src: int
    elem_bytes: int
    count: int

    def __post_init__(self):
        for n in ("base", "index", "src"):
            _addr(n, getattr(self, n))
        _indexed_checks(self)

    def touches(self):
        return [(self.base, self.elem_bytes * self.count), (self.index, self.index_fmt.nbytes),
                (self.src, self.elem_bytes)]


def _indexed_checks(ins) -> None:
    _fmt("index_fmt", ins.index_fmt)
    if ins.index_fmt.exp != 0:
        raise ValueError(f"index_fmt must be an integer format (exp 0), got {ins.index_fmt}")
    for n in ("elem_bytes", "count"):
        v = getattr(ins, n)
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            raise ValueError(f"{n} must be a positive integer, got {v!r}")


@dataclass(frozen=True)
class FixedMathCall(Instruction):
    """``dst = mathlib.<func>(*args)`` on Fixed operands (``args``: (address,
    FixedFormat) pairs) for the shading helpers that work on fixed point
    (floor, ceil, mod, min, max, abs, clamp, step, sign: exact, see
    mathlib.shading); the result is cast to ``out_fmt`` (rounding down,
    wrapping: the width pass's store rule) when its format differs.  Cost:
    the fixedfloat ops of the mathlib function (+ the cast)."""

    func: str
    dst: int
    args: tuple
    out_fmt: FixedFormat

    def __post_init__(self):
        if not isinstance(self.func, str) or not self.func.isidentifier():
            raise ValueError(f"FixedMathCall func must be a mathlib function name, "
                             f"got {self.func!r}")
        _addr("dst", self.dst)
        _args("args", self.args)
        for i, (_, f) in enumerate(self.args):
            _fmt(f"args[{i}] format", f)
        _fmt("out_fmt", self.out_fmt)

    def touches(self):
        return [(a, f.nbytes) for a, f in self.args] + [(self.dst, self.out_fmt.nbytes)]


# ------------------------------------------------------------------ neighbours, tables, random, maps

NEIGHBOUR_AXES = ("x", "y")


@dataclass(frozen=True)
class NeighbourDifference(Instruction):
    """``dst = f(x+1) - f(x)`` (axis "x"; "y": the sample below), the
    backward difference ``f(x) - f(x-1)`` in the region's last column (row);
    ``fmt`` is the values' Float format (sim.neighbours)."""

    dst: int
    src: int
    axis: str
    fmt: FloatFormat = None

    def __post_init__(self):
        _addr("dst", self.dst)
        _addr("src", self.src)
        if self.axis not in NEIGHBOUR_AXES:
            raise ValueError(f"axis must be one of {NEIGHBOUR_AXES}, got {self.axis!r}")
        if self.fmt is None:
            object.__setattr__(self, "fmt", FLOAT32)
        _ffmt("fmt", self.fmt)

    def touches(self):
        return [(self.src, self.fmt.nbytes), (self.dst, self.fmt.nbytes)]


@dataclass(frozen=True)
class TableLookup(Instruction):
    """``dst = values[index]`` per lane: ``values`` is a tuple of host entries,
    each a tuple of ``components`` numbers of ``fmt`` (converted on the host,
    like a Broadcast); the index is a Fixed integer (``index_fmt``, exp 0) at
    ``index``; a lane whose index is outside the table gets zero bytes."""

    dst: int
    index: int
    index_fmt: FixedFormat
    values: tuple
    fmt: Any
    components: int = 1

    def __post_init__(self):
        _addr("dst", self.dst)
        _addr("index", self.index)
        _fmt("index_fmt", self.index_fmt)
        if self.index_fmt.exp != 0:
            raise ValueError(f"index_fmt must be an integer format (exp 0), got {self.index_fmt}")
        _operand_fmt("fmt", self.fmt)
        if not isinstance(self.values, tuple) or not self.values or any(
                not isinstance(v, tuple) or len(v) != self.components for v in self.values):
            raise ValueError(f"values must be a non-empty tuple of {self.components}-tuples")

    @property
    def count(self) -> int:
        """Entries in the table."""
        return len(self.values)

    def touches(self):
        return [(self.index, self.index_fmt.nbytes),
                (self.dst, self.fmt.nbytes * self.components)]


@dataclass(frozen=True)
class PixelRandom(Instruction):
    """``dst = random number in [0, 1)`` (binary32) of the PE's position and
    ``seed`` (0..255; one per random() call in the stream)."""

    dst: int
    seed: int

    def __post_init__(self):
        _addr("dst", self.dst)
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or not 0 <= self.seed < 256:
            raise ValueError(f"seed must be an integer 0..255, got {self.seed!r}")

    def touches(self):
        return [(self.dst, 4)]


def _map_checks(ins, point: str, counts: tuple = ()) -> None:
    """The operand checks of a map lookup: dst, 3 component addresses, and
    positive integers (samples; channels) -- channel may be 0."""
    _addr("dst", ins.dst)
    _components(point, getattr(ins, point))
    if len(getattr(ins, point)) != 3:
        raise ValueError(f"{type(ins).__name__} takes 3 component addresses for {point}")
    for n in counts + ("samples",):
        v = getattr(ins, n)
        if isinstance(v, bool) or not isinstance(v, int) or v < (0 if n == "channel" else 1):
            raise ValueError(f"{n} must be a {'non-negative' if n == 'channel' else 'positive'} "
                             f"integer, got {v!r}")


@dataclass(frozen=True)
class ShadowLookup(Instruction):
    """``dst = the fraction of taps in shadow`` (binary32, 0 lit .. 1 dark):
    the point at ``P`` (3 component addresses, binary32) goes through the
    shadow map's matrix to its map coordinates and depth; each of ``samples``
    taps (a square pattern ``blur`` wide, in map units) reads the map's depth
    and counts when the point is more than ``bias`` behind it (sim.maps)."""

    dst: int
    P: tuple
    texture: str
    samples: int = 1
    blur: float = 0.0
    bias: float = 0.0

    def __post_init__(self):
        _map_checks(self, "P")

    def touches(self):
        return [(a, 4) for a in self.P] + [(self.dst, 4)]


@dataclass(frozen=True)
class EnvironmentLookup(Instruction):
    """``dst.. = the environment map's texel in direction R`` (binary32: the
    ``channels`` channels from ``channel`` on, at dst, dst+4, ...; ``fill``
    for a channel the map does not have), averaged over ``samples`` taps
    ``blur`` wide (sim.maps)."""

    dst: int
    R: tuple
    texture: str
    channel: int = 0
    channels: int = 3
    samples: int = 1
    blur: float = 0.0
    fill: float = 0.0

    def __post_init__(self):
        _map_checks(self, "R", ("channel", "channels"))

    def touches(self):
        return [(a, 4) for a in self.R] + [(self.dst, 4 * self.channels)]

"""Executing an instruction stream on a region, counting cycles.

    result = run(stream, region)          # mutates region; current fixedfloat engine
    result.total, result.us, result.cycles[i], result.by_op

Contracts:

* Every instruction runs through ``fixedfloat`` ops or ``fixedfloat.alu``
  micro-ops, so its cycles come from ``fixedfloat.costs`` (the one cost
  table) and both engines ("microcode", "fast") give identical memory and
  cycles.
* Cycles never depend on the data or on the enable mask: all lanes compute,
  only enabled lanes are written (SIMD).
* ``run`` first checks the whole stream (address ranges, host and texture
  names) and raises before changing anything; a failure while running
  carries a note naming the instruction index.
* Cycles charged by ``run`` are also seen by any enclosing
  ``fixedfloat.count_cycles()``.
"""

from __future__ import annotations

import operator
from collections import Counter
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

import fixedfloat as ff
from fixedfloat import Fixed, FixedFormat, Float, FloatFormat, alu, words
from fixedfloat.byteplanes import to_planes
from fixedfloat.costs import CLOCK_HZ, cycles_to_us
from fixedfloat.cycles import charge_micro, muted
from fixedfloat.engine import dispatch

from . import isa
from . import externals
from . import vector
from .isa import (BoolLogic, CompareTo, ConeTest, EnableAnd, LightModel, VectorCall)
from .isa import FixedMathCall, IndexedLoad, IndexedStore
from .isa import (Broadcast, Cast, Compare, EnableElse, EnablePop, EnablePush, ExternalCall,
                  FixedBinary, FixedToFloat, FixedUnary, FloatBinary, FloatCompare, FloatConvert,
                  FloatToFixed, FloatUnary, Instruction, MathCall, Move, TextureLookup, WhileAny)
from .mathcalls import MathFunctionError, call_math, math_function  # noqa: F401 (re-exported)
from .memory import EnableStackError, Region

_EXECUTORS: dict[type, Callable[[Instruction, Region], None]] = {}


def register(cls: type):
    """Decorator: register ``fn(instr, region)`` as the executor of ``cls``
    (the extension point for new instructions, e.g. Float ones)."""
    def deco(fn):
        _EXECUTORS[cls] = fn
        return fn
    return deco


@dataclass
class StreamResult:
    """Cycles of one ``run``: ``cycles[i]`` for ``instructions[i]``, ``total``,
    ``us`` at ``fixedfloat.CLOCK_HZ``, and the ``by_op`` / ``by_micro``
    breakdowns of ``fixedfloat.count_cycles``."""

    instructions: list
    cycles: list[int]
    by_op: Counter = field(default_factory=Counter)
    by_micro: Counter = field(default_factory=Counter)

    @property
    def total(self) -> int:
        return sum(self.cycles)

    @property
    def us(self) -> float:
        return cycles_to_us(self.total, CLOCK_HZ)

    def __repr__(self) -> str:
        return (f"StreamResult({len(self.cycles)} instructions, {self.total} cycles, "
                f"{self.us:.3f} us)")


def check(stream, region: Region) -> None:
    """Raise (``MemoryRangeError``, ``HostNameError``, ``TextureNameError``,
    ``TypeError``) if any instruction of ``stream`` cannot run on ``region``."""
    for i, ins in enumerate(stream):
        try:
            if type(ins) not in _EXECUTORS:
                raise TypeError(f"no executor for {type(ins).__name__}; "
                                f"register one with sim.execute.register")
            for addr, n in ins.touches():
                region.check_range(addr, n)
            if isinstance(ins, Broadcast) and isinstance(ins.value, str):
                region.host_value(ins.value)
            if isinstance(ins, TextureLookup):
                region.texture(ins.texture)
            if isinstance(ins, ExternalCall):
                externals.lookup(ins.name)
            if isinstance(ins, MathCall):
                math_function(ins.func)
            if isinstance(ins, WhileAny):
                check(list(ins.cond + ins.body), region)
        except Exception as e:
            e.add_note(f"in instruction {i}: {ins!r}")
            raise


def run(stream, region: Region, engine: str | None = None,
        checked: bool = False) -> StreamResult:
    """Execute ``stream`` on ``region`` (in place) and return its cycles.

    ``engine`` selects a fixedfloat engine for the run; default: the
    current one.  ``checked=True`` skips ``check`` (the caller ran it for
    this stream on a region of the same size, host and texture names)."""
    stream = list(stream)
    if not checked:
        check(stream, region)
    if engine is not None:
        with ff.engine(engine):
            return run(stream, region, checked=True)
    result = StreamResult(instructions=stream, cycles=[])
    with ff.count_cycles() as c:
        # fixedfloat.count_cycles removes its counter by *equality* (a
        # dataclass), so a counter equal to an enclosing one would remove
        # that one instead; this marker keeps ours distinct.
        c.calls[_MARKER] = 1
        for i, ins in enumerate(stream):
            before = c.cycles
            try:
                _EXECUTORS[type(ins)](ins, region)
            except Exception as e:
                e.add_note(f"in instruction {i}: {ins!r}")
                raise
            result.cycles.append(c.cycles - before)
    result.by_op.update(c.by_op)
    result.by_micro.update(c.by_micro)
    return result


_MARKER = "sim.run (counter marker)"


# ------------------------------------------------------------------ executors

_BINARY_OUT = {"add": ff.add, "sub": ff.sub, "mul": ff.mul, "div": ff.div, "mod": ff.mod}
_MINMAX = {"min": ff.minimum, "max": ff.maximum}
_COMPARE = {"lt": operator.lt, "le": operator.le, "gt": operator.gt, "ge": operator.ge,
            "eq": operator.eq, "ne": operator.ne}


def _to(x: Fixed, fmt: FixedFormat) -> Fixed:
    """``x`` in ``fmt`` (a charged cast only if the formats differ)."""
    return x if x.fmt == fmt else ff.cast(x, fmt)


@register(FixedBinary)
def _fixed_binary(ins: FixedBinary, region: Region) -> None:
    a, b = region.load(ins.a, ins.a_fmt), region.load(ins.b, ins.b_fmt)
    o = ins.result_format()
    if ins.op in _BINARY_OUT:
        r = _BINARY_OUT[ins.op](a, b, out=o)
    else:
        r = _to(_MINMAX[ins.op](a, b), o)
    region.store(ins.dst, r)


@register(FixedUnary)
def _fixed_unary(ins: FixedUnary, region: Region) -> None:
    a = region.load(ins.a, ins.a_fmt)
    o = ins.result_format()
    if ins.op == "neg":
        r = ff.neg(a, out=o)
    elif ins.op == "abs":
        r = ff.absolute(a, out=o)
    else:
        r = _to(ff.sqrt(a), o)
    region.store(ins.dst, r)


@register(Cast)
def _cast(ins: Cast, region: Region) -> None:
    x = region.load(ins.src, ins.src_fmt)
    region.store(ins.dst, ff.cast(x, ins.dst_fmt, rounding=ins.rounding, overflow=ins.overflow))


@register(Compare)
def _compare(ins: Compare, region: Region) -> None:
    a, b = region.load(ins.a, ins.a_fmt), region.load(ins.b, ins.b_fmt)
    cond = np.asarray(_COMPARE[ins.op](a, b)).astype(np.uint8)   # charged: fixed.compare
    region.enable = alu.flag_and(region.enable, cond)


@register(EnablePush)
def _push(ins: EnablePush, region: Region) -> None:
    region.enable_stack.append(alu.store(region.enable))


@register(EnableElse)
def _else(ins: EnableElse, region: Region) -> None:
    if not region.enable_stack:
        raise EnableStackError("EnableElse with an empty enable stack (no enclosing EnablePush)")
    region.enable = alu.flag_and(region.enable_stack[-1], alu.flag_not(region.enable))


@register(EnablePop)
def _pop(ins: EnablePop, region: Region) -> None:
    if not region.enable_stack:
        raise EnableStackError("EnablePop with an empty enable stack (no matching EnablePush)")
    region.enable = alu.flag_from(region.enable_stack.pop())


def uniform_value(ins: Broadcast, region: Region) -> Fixed:
    """The host-side conversion of a ``Broadcast`` value to a scalar
    ``Fixed`` of ``ins.fmt`` (a ``Float`` for a FloatFormat; no PE cycles)."""
    v = region.host_value(ins.value) if isinstance(ins.value, str) else ins.value
    what = f"host name {ins.value!r}" if isinstance(ins.value, str) else "constant"
    if isinstance(ins.fmt, FloatFormat):
        return _uniform_float(v, ins, what)
    if isinstance(v, Fixed):
        if v.raw.size != 1:
            raise ValueError(f"Broadcast {what} is a Fixed of {v.raw.size} values; "
                             f"a uniform must be a scalar")
        v = v[()] if v.shape == () else Fixed.from_raw(v.raw.reshape(()), v.fmt)
        with muted():
            if ins.overflow == "error":
                sat = ff.cast(v, ins.fmt, rounding=ins.rounding, overflow="saturate")
                wrp = ff.cast(v, ins.fmt, rounding=ins.rounding, overflow="wrap")
            else:
                return ff.cast(v, ins.fmt, rounding=ins.rounding, overflow=ins.overflow)
    else:
        arr = np.asarray(v)
        if arr.ndim != 0 or arr.dtype.kind not in "biuf":
            raise ValueError(f"Broadcast {what} must be a scalar number or Fixed, got {v!r}")
        x = float(arr)
        if ins.overflow != "error":
            return Fixed.from_float(x, ins.fmt, rounding=ins.rounding, overflow=ins.overflow)
        sat = Fixed.from_float(x, ins.fmt, rounding=ins.rounding, overflow="saturate")
        wrp = Fixed.from_float(x, ins.fmt, rounding=ins.rounding, overflow="wrap") \
            if np.isfinite(x) else None
    if wrp is None or int(sat.raw) != int(wrp.raw):
        raise ValueError(f"Broadcast {what} value {v!r} does not fit {ins.fmt}; "
                         f"use overflow='saturate' or 'wrap'")
    return sat


def _uniform_float(v, ins: Broadcast, what: str) -> Float:
    if isinstance(v, Float):
        if v.bits.size != 1:
            raise ValueError(f"Broadcast {what} is a Float of {v.bits.size} values; "
                             f"a uniform must be a scalar")
        if v.fmt == ins.fmt:
            return Float(v.bits.reshape(()), v.fmt)
        with muted(), ff.rounding(ins.rounding):
            return v.to_format(ins.fmt)
    if isinstance(v, Fixed):
        v = float(v.to_float().reshape(-1)[0]) if v.raw.size == 1 else v
    arr = np.asarray(v)
    if arr.ndim != 0 or arr.dtype.kind not in "biuf":
        raise ValueError(f"Broadcast {what} must be a scalar number, Fixed or Float "
                         f"for {ins.fmt.name}, got {v!r}")
    return Float.from_float(float(arr), ins.fmt, rounding=ins.rounding)


_CONST_BYTES: dict = {}


def _broadcast_bytes(ins: Broadcast, region: Region) -> list:
    """The bytes the host sends for ``ins`` (constants are converted once)."""
    key = None
    if isinstance(ins.value, (int, float, np.number)) and not isinstance(ins.value, bool):
        # repr keeps -0.0 apart from 0.0 (equal and equally hashed as numbers)
        key = (type(ins.value), repr(ins.value), ins.fmt, ins.rounding, ins.overflow)
        if key in _CONST_BYTES:
            return _CONST_BYTES[key]
    val = uniform_value(ins, region)
    raw = np.asarray(val.bits, dtype=np.uint64).reshape(1) if isinstance(val, Float) \
        else np.asarray(val.raw).reshape(1)
    out = [int((int(raw[0]) >> (8 * i)) & 0xFF) for i in range(ins.fmt.nbytes)]
    if key is not None:
        _CONST_BYTES[key] = out
    return out


#: Word sizes the fast engine moves as whole words (``Region.word``): 4
#: first, the size of the binary32 components the loads will ask for.
_WORD_BYTES = (4, 2, 1)
_WORD_SIZES = (1, 2, 4, 8)
_ONE_LANE = np.zeros(1, dtype=np.uint8)


def _word_chunks(nbytes: int) -> list:
    """``nbytes`` split into word sizes, largest first: [(offset, size)]."""
    out, off = [], 0
    for size in _WORD_BYTES:
        while nbytes - off >= size:
            out.append((off, size))
            off += size
    return out


@register(Broadcast)
def _broadcast(ins: Broadcast, region: Region) -> None:
    """One ``const`` micro-op per byte (``fixedfloat.engine.dispatch``: the
    microcode engine writes its byte planes; the fast engine charges their
    cost and writes the word whole)."""
    raw_bytes = _broadcast_bytes(ins, region)
    n = len(raw_bytes)

    def micro(lanes):
        return [alu.const(b, lanes) for b in raw_bytes]

    def fast(lanes):            # no charges here: dispatch charges micro's cost
        if n in _WORD_SIZES:
            return None
        return [np.full(lanes, b, dtype=np.uint8) for b in raw_bytes]

    planes = dispatch("sim.broadcast", n, micro, fast, (region.lanes,), lambda: (1,))
    if planes is None:
        region.store_word(ins.dst, sum(b << (8 * i) for i, b in enumerate(raw_bytes)), n)
    else:
        region.write_planes(ins.dst, planes)


@register(Move)
def _move(ins: Move, region: Region) -> None:
    """One ``move`` micro-op per byte (dispatched like ``Broadcast``: the fast
    engine copies non-overlapping words whole)."""
    n = ins.nbytes

    def micro(planes):
        return [alu.move(p) for p in planes]

    def dummies():
        return ([_ONE_LANE] * n,)

    if ff.current_engine() == "fast" and abs(ins.dst - ins.src) >= n:
        dispatch("sim.move", n, micro, lambda planes: None, (None,), dummies)
        for off, k in _word_chunks(n):
            region.copy_word(ins.dst + off, ins.src + off, k)
        return
    out = dispatch("sim.move", n, micro, lambda planes: [p.copy() for p in planes],
                   (region.planes(ins.src, n),), dummies)
    region.write_planes(ins.dst, out)


def texture_texels(tex, fmt: FixedFormat) -> Fixed:
    """Texture memory contents as a 2-D ``Fixed`` of ``fmt``."""
    if isinstance(tex, Fixed):
        if tex.fmt != fmt:
            raise ValueError(f"texture holds {tex.fmt}, lookup asks for {fmt}")
        out = tex
    else:
        arr = np.asarray(tex)
        if arr.dtype.kind not in "biuf":
            raise ValueError(f"texture must be numeric, got dtype {arr.dtype}")
        out = Fixed.from_float(arr.astype(np.float64), fmt, rounding="half_even",
                               overflow="saturate")
    if out.raw.ndim != 2 or 0 in out.raw.shape:
        raise ValueError(f"texture must be a non-empty 2-D image, got shape {out.raw.shape}")
    return out


def _coords(region: Region, addr: int, fmt) -> np.ndarray:
    x = region.load_any(addr, fmt)
    return x.to_numpy().astype(np.float64) if isinstance(x, Float) else x.to_float()


@register(TextureLookup)
def _texture(ins: TextureLookup, region: Region) -> None:
    image = region.texture(ins.texture)
    if ins.channel >= 0 and np.ndim(image) != 2:     # a 2-D image is luminance: every
        arr = np.asarray(image)                       # channel reads it (GL_LUMINANCE)
        if arr.ndim != 3 or ins.channel >= arr.shape[2]:
            raise ValueError(f"texture {ins.texture!r} has shape {arr.shape}; channel "
                             f"{ins.channel} needs an (h, w, c) image with c > {ins.channel}, "
                             f"or a 2-D (luminance) image")
        image = arr[:, :, ins.channel]
    s = _coords(region, ins.s, ins.coord_fmt)
    t = _coords(region, ins.t, ins.coord_fmt)
    charge_micro("texture", isa.TEXTURE_ACCESS_CYCLES + 2 * ins.coord_fmt.nbytes)
    if isinstance(ins.fmt, FloatFormat):
        arr = np.asarray(image, dtype=np.float64)
        if arr.ndim != 2 or 0 in arr.shape:
            raise ValueError(f"texture must be a non-empty 2-D image, got shape {arr.shape}")
        th, tw = arr.shape
        texel = arr[np.floor(t * th).astype(np.int64) % th, np.floor(s * tw).astype(np.int64) % tw]
        bits = Float.from_float(texel, ins.fmt, rounding="half_even").bits.astype(np.uint64)
        planes = [((bits >> np.uint64(8 * i)) & np.uint64(0xFF)).astype(np.uint8)
                  for i in range(ins.fmt.nbytes)]
    else:
        texels = texture_texels(image, ins.fmt)
        th, tw = texels.raw.shape
        col = np.floor(s * tw).astype(np.int64) % tw
        row = np.floor(t * th).astype(np.int64) % th
        planes = to_planes(Fixed.from_raw(texels.raw[row, col], ins.fmt).raw, ins.fmt.nbytes)
    region.write_planes(ins.dst, [alu.store(p) for p in planes])


# ------------------------------------------------------------------ floating point

_FLOAT_BINARY = {"add": operator.add, "sub": operator.sub, "mul": operator.mul,
                 "div": operator.truediv, "min": ff.minimum, "max": ff.maximum,
                 "mod": ff.mod}
_FLOAT_UNARY = {"neg": operator.neg, "abs": operator.abs, "sqrt": ff.sqrt,
                "floor": ff.floor, "ceil": ff.ceil, "trunc": ff.trunc}

#: Rounding of every Float instruction (IEEE default; the host never changes it).
FLOAT_ROUNDING = "half_even"


@register(FloatBinary)
def _float_binary(ins: FloatBinary, region: Region) -> None:
    a, b = region.load_float(ins.a, ins.fmt), region.load_float(ins.b, ins.fmt)
    with ff.rounding(FLOAT_ROUNDING):
        region.store_float(ins.dst, _FLOAT_BINARY[ins.op](a, b))


@register(FloatUnary)
def _float_unary(ins: FloatUnary, region: Region) -> None:
    a = region.load_float(ins.a, ins.fmt)
    with ff.rounding(FLOAT_ROUNDING):
        region.store_float(ins.dst, _FLOAT_UNARY[ins.op](a))


@register(FloatCompare)
def _float_compare(ins: FloatCompare, region: Region) -> None:
    a, b = region.load_float(ins.a, ins.fmt), region.load_float(ins.b, ins.fmt)
    cond = np.asarray(_COMPARE[ins.op](a, b)).astype(np.uint8)   # charged: float.cmp
    region.enable = alu.flag_and(region.enable, cond)


def _need(owner, attr: str, what: str):
    fn = getattr(owner, attr, None)
    if fn is None:
        raise NotImplementedError(f"{what} needs fixedfloat's {attr}, which this fixedfloat "
                                  f"does not provide yet")
    return fn


@register(FloatToFixed)
def _float_to_fixed(ins: FloatToFixed, region: Region) -> None:
    x = region.load_float(ins.src, ins.src_fmt)
    _need(Float, "to_fixed", "FloatToFixed")
    region.store(ins.dst, x.to_fixed(ins.dst_fmt, rounding=ins.rounding, overflow=ins.overflow))


@register(FixedToFloat)
def _fixed_to_float(ins: FixedToFloat, region: Region) -> None:
    x = region.load(ins.src, ins.src_fmt)
    from_fixed = _need(Float, "from_fixed", "FixedToFloat")
    with ff.rounding(FLOAT_ROUNDING):
        region.store_float(ins.dst, from_fixed(x, ins.dst_fmt))


@register(FloatConvert)
def _float_convert(ins: FloatConvert, region: Region) -> None:
    x = region.load_float(ins.src, ins.src_fmt)
    with ff.rounding(FLOAT_ROUNDING):
        region.store_float(ins.dst, x.to_format(ins.dst_fmt))


# ------------------------------------------------------------------ calls

@register(MathCall)
def _math_call(ins: MathCall, region: Region) -> None:
    args = [region.load_float(a, ins.fmt) for a in ins.args]
    with ff.rounding(FLOAT_ROUNDING):
        out = call_math(ins.func, *args, variant=ins.variant)
    if not isinstance(out, Float) or out.fmt != ins.fmt:
        raise TypeError(f"mathlib.{ins.func} returned {type(out).__name__}"
                        f"{'' if not isinstance(out, Float) else ' of ' + out.fmt.name}; "
                        f"expected a Float of {ins.fmt.name}")
    region.store_float(ins.dst, out)


def _describe(fmt) -> str:
    return fmt.name if isinstance(fmt, FloatFormat) else str(fmt)


@register(ExternalCall)
def _external_call(ins: ExternalCall, region: Region) -> None:
    fn = externals.lookup(ins.name)
    args = [region.load_any(a, f) for a, f in ins.args]
    out = fn(*args)
    want = Float if isinstance(ins.out_fmt, FloatFormat) else Fixed
    if not isinstance(out, want) or out.fmt != ins.out_fmt:
        got = type(out).__name__ + (f" of {_describe(out.fmt)}" if hasattr(out, "fmt") else "")
        raise TypeError(f"external function {ins.name!r} returned {got}; expected a "
                        f"{want.__name__} of {_describe(ins.out_fmt)}")
    region.store_any(ins.dst, out)


# ------------------------------------------------------------------ loops

class LoopLimitError(RuntimeError):
    """A ``WhileAny`` loop still had enabled PEs after ``max_iterations``."""


def any_enabled(region: Region) -> bool:
    """The host reads the array's "any PE enabled" line: one ``flag``."""
    return bool(alu.flag_from(region.enable).any())


@register(WhileAny)
def _while_any(ins: WhileAny, region: Region) -> None:
    for _ in range(ins.max_iterations):
        for sub in ins.cond:
            _EXECUTORS[type(sub)](sub, region)
        if not any_enabled(region):
            return
        for sub in ins.body:
            _EXECUTORS[type(sub)](sub, region)
    raise LoopLimitError(f"varying loop still has {int(region.enable.sum())} enabled PE(s) "
                         f"after max_iterations={ins.max_iterations}")


# ------------------------------------------------------------------ varying booleans

@register(CompareTo)
def _compare_to(ins: CompareTo, region: Region) -> None:
    a, b = region.load_any(ins.a, ins.a_fmt), region.load_any(ins.b, ins.b_fmt)
    cond = np.asarray(_COMPARE[ins.op](a, b)).astype(np.uint8)   # charged: the compare
    region.store_word(ins.dst, alu.store(cond), 1)


@register(EnableAnd)
def _enable_and(ins: EnableAnd, region: Region) -> None:
    byte = region.word(ins.src, 1)
    region.enable = alu.flag_and(region.enable, alu.flag_from(byte))


@register(BoolLogic)
def _bool_logic(ins: BoolLogic, region: Region) -> None:
    a = region.word(ins.a, 1)
    if ins.op == "not":
        out = alu.xor(a, alu.const(1, region.lanes))
    else:
        b = region.word(ins.b, 1)
        out = alu.and_(a, b) if ins.op == "and" else alu.or_(a, b)
    region.store_word(ins.dst, out, 1)


# ------------------------------------------------------------------ vectors and lights

def _floats(region: Region, addrs, fmt) -> list:
    return [region.load_float(a, fmt) for a in addrs]


def _store_components(region: Region, dst: int, comps, fmt) -> None:
    for i, c in enumerate(comps):
        region.store_float(dst + i * fmt.nbytes, c)


@register(VectorCall)
def _vector_call(ins: VectorCall, region: Region) -> None:
    fn = vector.FUNCTIONS[ins.func]
    x = _floats(region, ins.args, ins.fmt)
    with ff.rounding(FLOAT_ROUNDING):
        out = fn(*[x[3 * k:3 * k + 3] for k in range(ins.triple_arguments())])
    _store_components(region, ins.dst, out, ins.fmt)


@register(LightModel)
def _light_model(ins: LightModel, region: Region) -> None:
    args = _floats(region, ins.args, ins.fmt)
    L, Cl = _floats(region, ins.L, ins.fmt), _floats(region, ins.Cl, ins.fmt)
    with ff.rounding(FLOAT_ROUNDING):
        out = vector.light_model(ins.model, args, L, Cl, ins.ambient_light, ins.variant)
    _store_components(region, ins.dst, out, ins.fmt)


@register(ConeTest)
def _cone_test(ins: ConeTest, region: Region) -> None:
    L = _floats(region, ins.L, ins.fmt)
    if ins.axis:
        axis = _floats(region, ins.axis, ins.fmt)
    else:
        axis = [Float.from_float(np.full(region.lanes, v), ins.fmt) for v in ins.axis_value]
    with ff.rounding(FLOAT_ROUNDING):
        inside = vector.cone(L, axis, Float.from_float(ins.cos_angle, ins.fmt))
    region.enable = alu.flag_and(region.enable, np.asarray(inside).astype(np.uint8))


# ------------------------------------------------------------------ indexed access, fixed calls

#: The format of the element numbers an index is compared with.
_ELEMENT_NUMBER = FixedFormat(32, 0)


def _index_flags(ins, region: Region) -> list:
    """Per element k, the 0/1 flag "index == k" (one charged compare each)."""
    idx = region.load(ins.index, ins.index_fmt)
    flags = []
    for k in range(ins.count):
        kk = Fixed.from_raw(np.full(region.lanes, k, dtype=np.int64), _ELEMENT_NUMBER)
        flags.append(np.asarray(idx == kk).astype(np.uint8))
    return flags


@register(IndexedLoad)
def _indexed_load(ins: IndexedLoad, region: Region) -> None:
    flags = _index_flags(ins, region)
    out = [alu.const(0, region.lanes) for _ in range(ins.elem_bytes)]
    for k, flag in enumerate(flags):
        src = region.planes(ins.base + k * ins.elem_bytes, ins.elem_bytes)
        out = words.select_word(flag, src, out)
    region.write_planes(ins.dst, out)


@register(IndexedStore)
def _indexed_store(ins: IndexedStore, region: Region) -> None:
    flags = _index_flags(ins, region)
    src = region.planes(ins.src, ins.elem_bytes)
    for k, flag in enumerate(flags):
        at = ins.base + k * ins.elem_bytes
        flag = alu.flag_and(flag, region.enable)
        old = region.planes(at, ins.elem_bytes)
        region.write_planes(at, words.select_word(flag, src, old), masked=False)


@register(FixedMathCall)
def _fixed_math_call(ins: FixedMathCall, region: Region) -> None:
    out = call_math(ins.func, *[region.load(a, f) for a, f in ins.args])
    if not isinstance(out, Fixed):
        raise TypeError(f"mathlib.{ins.func} returned {type(out).__name__} for Fixed "
                        f"operands; expected a Fixed")
    if out.fmt != ins.out_fmt:
        out = ff.cast(out, ins.out_fmt, rounding="down", overflow="wrap")
    region.store(ins.dst, out)


# ------------------------------------------------------------------ uniform tables, random numbers

def _host_bytes(value, fmt) -> list:
    """The bytes the host sends for one table entry component (as a Broadcast)."""
    return _broadcast_bytes(Broadcast(0, fmt, value, overflow="saturate"), None)


@register(isa.TableLookup)
def _table_lookup(ins: isa.TableLookup, region: Region) -> None:
    flags = _index_flags(ins, region)                   # one compare per entry
    size = ins.fmt.nbytes
    out = [alu.const(0, region.lanes) for _ in range(size * ins.components)]
    for flag, entry in zip(flags, ins.values):
        sent = [b for v in entry for b in _host_bytes(v, ins.fmt)]
        planes = [alu.const(b, region.lanes) for b in sent]
        out = words.select_word(flag, planes, out)
    region.write_planes(ins.dst, out)


@register(isa.PixelRandom)
def _pixel_random(ins: isa.PixelRandom, region: Region) -> None:
    from mathlib.cellnoise import cell_bytes
    x, y = region.pixel_xy()
    u8 = FixedFormat(8, 0, False)
    lattice = [Fixed.from_raw(alu.store((v & 0xFF).astype(np.uint8)).astype(np.int64), u8)
               for v in (x, y)]
    lattice.append(Fixed.from_raw(np.full(region.lanes, ins.seed, dtype=np.int64), u8))
    with ff.rounding(FLOAT_ROUNDING):
        value = Float.from_fixed(cell_bytes(lattice), ff.FLOAT32)
    region.store_float(ins.dst, value)

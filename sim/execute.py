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
from fixedfloat import Fixed, FixedFormat, alu
from fixedfloat.byteplanes import to_planes
from fixedfloat.costs import CLOCK_HZ, cycles_to_us
from fixedfloat.cycles import charge_micro, muted

from . import isa
from .isa import (Broadcast, Cast, Compare, EnableElse, EnablePop, EnablePush, FixedBinary,
                  FixedUnary, Instruction, Move, TextureLookup)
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
        except Exception as e:
            e.add_note(f"in instruction {i}: {ins!r}")
            raise


def run(stream, region: Region, engine: str | None = None) -> StreamResult:
    """Execute ``stream`` on ``region`` (in place) and return its cycles.

    ``engine`` selects a fixedfloat engine for the run; default: the
    current one."""
    stream = list(stream)
    check(stream, region)
    if engine is not None:
        with ff.engine(engine):
            return run(stream, region)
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
    ``Fixed`` of ``ins.fmt`` (no PE cycles)."""
    v = region.host_value(ins.value) if isinstance(ins.value, str) else ins.value
    what = f"host name {ins.value!r}" if isinstance(ins.value, str) else "constant"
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


@register(Broadcast)
def _broadcast(ins: Broadcast, region: Region) -> None:
    val = uniform_value(ins, region)
    raw_bytes = [int(p[0]) for p in to_planes(np.asarray(val.raw).reshape(1), ins.fmt.nbytes)]
    planes = [alu.const(b, region.lanes) for b in raw_bytes]
    region.write_planes(ins.dst, planes)


@register(Move)
def _move(ins: Move, region: Region) -> None:
    src = region.planes(ins.src, ins.nbytes)
    region.write_planes(ins.dst, [alu.move(p) for p in src])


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


@register(TextureLookup)
def _texture(ins: TextureLookup, region: Region) -> None:
    texels = texture_texels(region.texture(ins.texture), ins.fmt)
    th, tw = texels.raw.shape
    s = region.load(ins.s, ins.coord_fmt).to_float()
    t = region.load(ins.t, ins.coord_fmt).to_float()
    col = np.floor(s * tw).astype(np.int64) % tw
    row = np.floor(t * th).astype(np.int64) % th
    value = Fixed.from_raw(texels.raw[row, col], ins.fmt)
    charge_micro("texture", isa.TEXTURE_ACCESS_CYCLES + 2 * ins.coord_fmt.nbytes)
    planes = [alu.store(p) for p in to_planes(value.raw, ins.fmt.nbytes)]
    region.write_planes(ins.dst, planes)

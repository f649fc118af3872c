"""Pixel-memory allocation (seed 6.3.3): a linear pass over the live intervals.

Contract: `allocate(shader, lifetimes=None, memory_bytes=256) -> Allocation`.

Layout of one PE's pixel memory:

    [0, fixed_bytes)            the *fixed area*: every varying shader parameter
                                and standard global the shader uses (inputs
                                from the transfer map, outputs Ci/Oi, and L/Cl
                                of the light communication area), in parameter
                                order then first use; resident for the whole run
    [fixed_bytes, + peak)       the *working area*: varying locals and
                                temporaries, one location per phi web
                                (pfman.liveness), mapped when the web becomes
                                live and freed after its last use

A web's bytes are taken when it becomes live (its first definition) and given
back after its last use, scanning the webs in program order (the paper's
"linear pass through the code").  Calls into mathlib and builtins that need
temporaries take `pfman.scratch.call_scratch_bytes` for the duration of the
call.  Holes are reused best-fit or first-fit; the scan is run with a few tie-break
orders, and also compared with a greedy placement (largest / longest-lived
webs first, each at the lowest offset free over its whole interval -- the
addresses are the same kind of live-range map, only chosen with foresight);
the smallest result is kept.  Uniform values never take pixel memory: each uniform
web gets a Python host-memory name (``host_names``).

`Allocation` fields: ``address[value]`` (byte address, every varying
local/temporary and fixed-area value), ``size[value]``, ``host_names[value]``,
``fixed`` (list of (name, Value, address, nbytes)), ``fixed_bytes``,
``peak`` (working-area bytes used), ``max_live`` (the lower bound: most
bytes live at one point), ``scratch`` (point -> (address, nbytes)),
``lifetimes``.  ``used_bytes = fixed_bytes + peak``; ``bytes_free =
memory_bytes - used_bytes``.

If ``fixed_bytes + peak > memory_bytes``, `MemoryBudgetError` (a
`pfman.lower.CompileError`) names the source line where the most bytes are
live, the bytes needed and the live variables there.
"""
from __future__ import annotations

import bisect
from dataclasses import dataclass, field

from .ir import IRShader
from .liveness import Lifetimes, analyze
from .lower import CompileError

DEFAULT_PIXEL_MEMORY = 256      # bytes per PE (seed 6.3)

class MemoryBudgetError(CompileError):
    """The shader needs more pixel memory than the budget."""


@dataclass
class Allocation:
    shader: IRShader
    lifetimes: Lifetimes
    memory_bytes: int
    address: dict = field(default_factory=dict)
    size: dict = field(default_factory=dict)
    host_names: dict = field(default_factory=dict)
    fixed: list = field(default_factory=list)
    fixed_bytes: int = 0
    peak: int = 0
    max_live: int = 0
    max_live_point: int = 0
    web_address: dict = field(default_factory=dict)      # web -> address
    scratch: dict = field(default_factory=dict)          # point -> (address, nbytes)

    @property
    def used_bytes(self) -> int:
        return self.fixed_bytes + self.peak

    @property
    def bytes_free(self) -> int:
        return self.memory_bytes - self.used_bytes


def _fixed_area(shader: IRShader) -> list:
    out, seen, at = [], set(), 0
    candidates = [p.value for p in shader.params] + list(shader.globals.values())
    for v in candidates:
        if id(v) in seen or v.uniform or v.nbytes == 0:
            continue
        seen.add(id(v))
        out.append((v.var, v, at, v.nbytes))
        at += v.nbytes
    return out


def _scan(items, best_fit: bool) -> tuple:
    """items: [(start, end, nbytes, key)] sorted by start.  Returns (peak, {key: offset})."""
    holes: list = []          # sorted [(offset, size)]
    top = 0
    active: list = []         # sorted [(end, offset, size)]
    where = {}
    for start, end, nbytes, key in items:
        while active and active[0][0] < start:
            _, off, size = active.pop(0)
            _free(holes, off, size)
        holes_fit = [(size, off) for off, size in holes if size >= nbytes]
        if holes_fit:
            size, off = min(holes_fit) if best_fit else min(holes_fit, key=lambda h: h[1])
            holes.remove((off, size))
            if size > nbytes:
                bisect.insort(holes, (off + nbytes, size - nbytes))
        else:
            if holes and holes[-1][0] + holes[-1][1] == top:     # grow the last hole
                off, size = holes.pop()
            else:
                off = top
            top = max(top, off + nbytes)
        where[key] = off
        bisect.insort(active, (end, off, nbytes))
    return top, where


def _place(items) -> tuple:
    """Greedy placement in the given order: each interval at the lowest offset
    free over its whole lifetime.  Returns (peak, {key: offset})."""
    placed: list = []
    where = {}
    top = 0
    for start, end, nbytes, key in items:
        busy = sorted((off, off + size) for s, e, off, size in placed if s <= end and start <= e)
        at = 0
        for lo, hi in busy:
            if at + nbytes <= lo:
                break
            at = max(at, hi)
        placed.append((start, end, at, nbytes))
        where[key] = at
        top = max(top, at + nbytes)
    return top, where


def _free(holes: list, off: int, size: int) -> None:
    bisect.insort(holes, (off, size))
    merged: list = []
    for o, s in holes:
        if merged and merged[-1][0] + merged[-1][1] == o:
            merged[-1] = (merged[-1][0], merged[-1][1] + s)
        else:
            merged.append((o, s))
    holes[:] = merged


def allocate(shader: IRShader, lifetimes: Lifetimes | None = None,
             memory_bytes: int = DEFAULT_PIXEL_MEMORY) -> Allocation:
    """Map every varying value to pixel memory (see the module docstring)."""
    if isinstance(memory_bytes, bool) or not isinstance(memory_bytes, int) or memory_bytes < 1:
        raise ValueError(f"memory_bytes must be a positive integer, got {memory_bytes!r}")
    lt = lifetimes if lifetimes is not None else analyze(shader)
    result = Allocation(shader, lt, memory_bytes)
    result.fixed = _fixed_area(shader)
    result.fixed_bytes = sum(f[3] for f in result.fixed)
    for name, v, at, nbytes in result.fixed:
        result.address[v] = at
        result.size[v] = nbytes
    # host names for uniforms
    taken = set()
    for p in shader.params:
        if p.value.uniform:
            result.host_names[p.value] = p.name
            taken.add(p.name)
    for name, v in shader.globals.items():
        if v.uniform and v not in result.host_names:
            result.host_names[v] = name
            taken.add(name)
    for web in lt.webs:
        if web.uniform:
            base = "".join(ch if ch.isalnum() else "_" for ch in (web.members[0].var or "t"))
            k = 1
            while f"{base}_{k}" in taken:
                k += 1
            taken.add(f"{base}_{k}")
            for m in web.members:
                result.host_names[m] = f"{base}_{k}"
    # the linear pass
    webs = [w for w in lt.webs if w.in_pixel_memory]
    items = [(w.start, w.end, w.nbytes, ("web", i)) for i, w in enumerate(webs)]
    items += [(p, p, n, ("scratch", p)) for p, n in lt.scratch.items()]
    best = None
    for order in (lambda it: (it[0], -it[2]), lambda it: (it[0], it[2]), lambda it: (it[0], -it[1])):
        for best_fit in (True, False):
            peak, where = _scan(sorted(items, key=order), best_fit)
            if best is None or peak < best[0]:
                best = (peak, where)
    for order in (lambda it: (-it[2], it[0]), lambda it: (-(it[1] - it[0]), it[0]),
                  lambda it: (-it[2] * (it[1] - it[0] + 1), it[0])):
        peak, where = _place(sorted(items, key=order))
        if peak < best[0]:
            best = (peak, where)
    peak, where = best
    base = result.fixed_bytes
    for i, w in enumerate(webs):
        address = base + where[("web", i)]
        result.web_address[w] = address
        for m in w.members:
            result.address[m] = address
            result.size[m] = m.nbytes
    for p, n in lt.scratch.items():
        result.scratch[p] = (base + where[("scratch", p)], n)
    result.peak = peak
    result.max_live, result.max_live_point = lt.max_live()
    if result.used_bytes > memory_bytes:
        raise _over_budget(result)
    return result


def _over_budget(result: Allocation) -> MemoryBudgetError:
    lt = result.lifetimes
    point = result.max_live_point
    live = sorted(lt.live_webs(point), key=lambda w: -w.nbytes)
    parts = [f"{'/'.join(w.variables)} ({w.nbytes})" for w in live]
    if lt.scratch.get(point):
        parts.append(f"call scratch ({lt.scratch[point]})")
    message = (f"shader '{result.shader.name}' needs {result.used_bytes} bytes of pixel memory but "
               f"only {result.memory_bytes} are available: {result.fixed_bytes} for parameters and "
               f"globals plus {result.peak} for values live at once; at the peak here "
               f"{lt.live_bytes(point)} bytes are live: " + ", ".join(parts))
    return MemoryBudgetError(message, lt.point_span.get(point))


def memory_map(allocation: Allocation) -> str:
    """A text memory map: address ranges, names, live ranges (source lines)."""
    lt = allocation.lifetimes
    lines = [f"pixel memory map of {allocation.shader.kind} '{allocation.shader.name}' "
             f"({allocation.memory_bytes} bytes per PE)",
             f"  fixed area: {allocation.fixed_bytes} bytes (parameters and globals)"]
    for name, v, at, n in allocation.fixed:
        lines.append(f"    [{at:3d}, {at + n:3d})  {n:3d}  {name}: {v.type}")
    lines.append(f"  working area: {allocation.peak} bytes at [{allocation.fixed_bytes}, "
                 f"{allocation.used_bytes}) (lower bound max_live = {allocation.max_live})")
    rows = []
    for web, at in allocation.web_address.items():
        rows.append((at, web.start, f"    [{at:3d}, {at + web.nbytes:3d})  {web.nbytes:3d}  "
                     f"{', '.join(m.name for m in web.members)}  live {_where(lt, web.start)}"
                     f"..{_where(lt, web.end)}"))
    for p, (at, n) in allocation.scratch.items():
        rows.append((at, p, f"    [{at:3d}, {at + n:3d})  {n:3d}  (call scratch)  at {_where(lt, p)}"))
    lines += [r[2] for r in sorted(rows, key=lambda r: (r[1], r[0]))]
    hosts = sorted(set(allocation.host_names.values()))
    lines.append(f"  host memory (uniform): {len(hosts)} names: " + ", ".join(hosts))
    lines.append(f"  bytes used {allocation.used_bytes}, free {allocation.bytes_free} "
                 f"of {allocation.memory_bytes}")
    return "\n".join(lines) + "\n"


def _where(lt: Lifetimes, point: int) -> str:
    span = lt.point_span.get(point)
    if span is None:
        return f"@{point}"
    return f"{span.line}:{span.col}(@{point})"

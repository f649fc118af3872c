"""Lifetime analysis of SSA IR (seed 6.3.3): phi webs and live intervals.

Contract: `analyze(shader) -> Lifetimes` for an IRShader after pfman.ssa.

Program points.  Ops are numbered in program order (pfman.ir.walk order:
loop-header phis at the region's start point, if-join phis at the If's end
point); each region also gets a start and an end point (reported at the
region's last character, e.g. its closing brace), and a Loop a test point
after its cond_block.  Program order is the
SIMD stream order, so one linear numbering serves both arms of a varying if
(both run, one after the other).

Webs.  The Values joined by phi functions form one *web* (union-find over
each phi's result and operands): the merge of Figure 10c.  A web is the unit
of storage: one location for its whole life, so a source variable moves only
where its SSA name changes to one outside the web.  Because pfman.ssa's SSA
is conventional, web members never interfere.  In addition an ``insert``
(replace one array element) joins its result to its array operand's web when
that operand's web ends there: the element is updated in place.

Intervals.  A web is live on [first definition, last use] (closed; an op's
operands and its result are both live at the op's point, so they never share
bytes unless they are in the same web).  A value defined but never used is
live at its definition only.  Loops (`Loop`, `Illuminance`, `Illuminate`):
a web that starts at or before the loop's start point and is defined or used
inside the loop is live to the loop's end point (it is carried around the
back edge).  Webs of temporaries defined and used inside one iteration are
not extended.

Results: ``webs`` (list of `Web`: members, uniform, nbytes, start, end,
name), ``web_of[id(value)]``, ``points`` (number of points), ``op_point``
(id(op) -> point), ``point_span`` (point -> source span), ``scratch``
(point -> bytes that a call at that point needs, from
pfman.scratch.call_scratch_bytes), and `live_bytes(point)`, `max_live()`.
Only varying local/temporary webs are pixel-memory webs (``in_pixel_memory``);
parameters and standard globals live in the fixed area, uniforms on the host.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from .source import Span
from .ir import Block, If, IRShader, Loop, Op, Value
from .scratch import op_scratch_bytes


@dataclass(eq=False)
class Web:
    members: list
    uniform: bool
    nbytes: int
    start: int = -1
    end: int = -1
    name: str = ""

    @property
    def in_pixel_memory(self) -> bool:
        return not self.uniform and self.nbytes > 0

    @property
    def variables(self) -> list:
        """Source names of the members (a temporary as `temporary@line:col`)."""
        seen = []
        for m in self.members:
            label = m.var or (f"temporary@{m.span.line}:{m.span.col}" if m.span else m.name)
            if label not in seen:
                seen.append(label)
        return seen


@dataclass
class Lifetimes:
    shader: IRShader
    webs: list
    web_of: dict
    points: int
    op_point: dict
    point_span: dict
    scratch: dict = field(default_factory=dict)
    loops: list = field(default_factory=list)       # (start, end) of every loop region

    def live_webs(self, point: int) -> list:
        return [w for w in self.webs if w.in_pixel_memory and w.start <= point <= w.end]

    def live_bytes(self, point: int) -> int:
        return sum(w.nbytes for w in self.live_webs(point)) + self.scratch.get(point, 0)

    def max_live(self) -> tuple:
        """(bytes, point): the most pixel-memory bytes live at one point."""
        best, where = 0, 0
        deltas = [0] * (self.points + 2)
        for w in self.webs:
            if w.in_pixel_memory:
                deltas[w.start] += w.nbytes
                deltas[w.end + 1] -= w.nbytes
        running = 0
        for p in range(self.points):
            running += deltas[p]
            total = running + self.scratch.get(p, 0)
            if total > best:
                best, where = total, p
        return best, where


class _UnionFind:
    def __init__(self):
        self.parent: dict = {}

    def find(self, key):
        self.parent.setdefault(key, key)
        root = key
        while self.parent[root] != root:
            root = self.parent[root]
        while self.parent[key] != root:
            self.parent[key], key = root, self.parent[key]
        return root

    def union(self, a, b) -> None:
        ra, rb = self.find(a), self.find(b)
        if ra != rb:
            self.parent[rb] = ra


def _storage(value) -> bool:
    """True for Values that get storage from the allocator (locals and temporaries)."""
    return isinstance(value, Value) and value.kind in ("var", "temp")


class _Numberer:
    def __init__(self):
        self.point = 0
        self.defs: dict = {}        # id(value) -> point
        self.uses: dict = {}        # id(value) -> [points]
        self.values: dict = {}
        self.op_point: dict = {}
        self.point_span: dict = {}
        self.loops: list = []
        self.phis: list = []
        self.inserts: list = []
        self.calls: list = []

    def next(self, span) -> int:
        p = self.point
        self.point += 1
        self.point_span[p] = span
        return p

    def define(self, value, p) -> None:
        if _storage(value):
            self.values[id(value)] = value
            self.defs[id(value)] = p

    def use(self, value, p) -> None:
        if _storage(value):
            self.values[id(value)] = value
            self.uses.setdefault(id(value), []).append(p)

    def op(self, op: Op, p=None) -> None:
        p = self.next(op.span) if p is None else p
        self.op_point[id(op)] = p
        for a in op.args:
            if op.opcode != "phi":
                self.use(a, p)
        if op.opcode == "phi":
            self.phis.append(op)
        if op.opcode == "insert":
            self.inserts.append((op, p))
        if op.opcode == "call":
            self.calls.append((op, p))
        if op.result is not None:
            self.define(op.result, p)

    def block(self, block: Block) -> None:
        for item in block.items:
            if isinstance(item, Op):
                self.op(item)
            elif isinstance(item, If):
                start = self.next(item.span)
                self.use(item.cond, start)
                self.block(item.then)
                self.block(item.else_)
                end = self.next(_end(item.span))
                for phi in item.phis:
                    self.op(phi, end)
                    for a in phi.args:
                        self.use(a, end)
            else:
                start = self.next(item.span)
                for a in getattr(item, "args", []):
                    self.use(a, start)
                if getattr(item, "category", None) is not None:
                    self.use(item.category, start)
                for phi in item.phis:
                    self.op(phi, start)
                    self.use(phi.args[0], start)
                if isinstance(item, Loop):
                    self.block(item.cond_block)
                    test = self.next(item.span)       # the condition masks / ends the loop here
                    self.use(item.cond, test)
                    self.block(item.body)
                    self.block(item.step)
                else:
                    self.block(item.body)
                end = self.next(_end(item.span))
                for a in getattr(item, "args", []):   # the cone test runs once per light
                    self.use(a, end)
                for phi in item.phis:
                    self.use(phi.args[1], end)
                self.loops.append((start, end))


def _end(span):
    """The last character of a region's span: where its end point is reported."""
    if span is None or span.end <= span.start:
        return span
    return Span(span.source, span.end - 1, span.end)


def analyze(shader: IRShader, scratch_of=None) -> Lifetimes:
    """Webs and live intervals of an SSA shader (see the module docstring).
    `scratch_of(op) -> bytes` gives a call's scratch need (default:
    pfman.scratch.call_scratch_bytes for varying calls)."""
    if scratch_of is None:
        scratch_of = op_scratch_bytes
    n = _Numberer()
    n.block(shader.body)
    uf = _UnionFind()
    for key in n.values:
        uf.find(key)
    for phi in n.phis:
        for a in phi.args:
            if _storage(a):
                uf.union(id(phi.result), id(a))
    # group members
    groups: dict = {}
    for key, value in n.values.items():
        groups.setdefault(uf.find(key), []).append(value)

    def bounds(members):
        points = []
        for m in members:
            if id(m) in n.defs:
                points.append(n.defs[id(m)])
            points += n.uses.get(id(m), [])
        return min(points), max(points)

    # in-place inserts: the array operand's web ends at the insert
    for op, p in n.inserts:
        base = op.args[0]
        if _storage(base) and op.result is not None and not op.result.uniform:
            rb, rr = uf.find(id(base)), uf.find(id(op.result))
            if rb != rr and bounds(groups[rb])[1] == p:
                uf.union(rb, rr)
                merged = groups.pop(rb) + groups.pop(rr)
                groups[uf.find(rb)] = merged

    webs, web_of = [], {}
    for root, members in groups.items():
        members.sort(key=lambda m: n.defs.get(id(m), 1 << 30))
        first = members[0]
        web = Web(members, first.uniform, max(m.nbytes for m in members))
        web.start, web.end = bounds(members)
        web.name = first.var or first.name
        webs.append(web)
        for m in members:
            web_of[id(m)] = web
    # loop extension (innermost first is not needed: extend until stable)
    changed = True
    while changed:
        changed = False
        for start, end in n.loops:
            for web in webs:
                if web.start <= start < web.end < end:
                    web.end = end
                    changed = True
    webs.sort(key=lambda w: (w.start, -w.nbytes))
    scratch = {}
    for op, p in n.calls:
        need = scratch_of(op)
        if need:
            scratch[p] = scratch.get(p, 0) + need
    return Lifetimes(shader, webs, web_of, n.point, n.op_point, n.point_span, scratch, n.loops)

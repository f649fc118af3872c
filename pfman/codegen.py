"""Code generation: allocated SSA IR -> host Python that emits SIMD streams.

Contract
--------
``emit_python(compiled, base=0, ps_addr=None) -> str``: Python source defining
``generate(U, AMBIENT=False) -> list[(stream name, [Instruction])]``.  Run
with the uniform parameter values ``U`` (name -> value) it computes every
uniform expression and all uniform control flow on the host, like the C++
that the seed's pfman generated (seed 6.1.2, 6.1.6), and emits the
instructions of the SIMD array (``sim.isa``) for the varying ones:

* surface streams: ``pre_illum``, then per top-level ``Illuminance`` an
  ``illum`` stream (its body, run once per light) and a ``post_illum``
  stream (seed 6.1.5.1); a light has one ``light`` stream.
* ``AMBIENT`` tells the illum streams whether the light they will run with
  is an ambient light (no ``illuminate``/``solar``): the host knows it, so
  the light-model instructions are specialised for it.  An explicit
  ``illuminance`` ignores ambient lights (RenderMan) and tests the cone of
  its axis and angle; an implicit one (from ambient()/diffuse()/specular())
  runs for every light and each model applies its own rule.
* varying ``if``: ``EnablePush, EnableAnd(cond), then, EnableElse, else,
  EnablePop``; varying loop: ``EnablePush, WhileAny(cond, body + step),
  EnablePop`` (the host reads the array's "any enabled" flag each pass).
* lights: ``Cl`` and ``L`` start at 0; ``illuminate(from[, axis, angle])``
  sets ``L = Ps - from`` (``Ps`` read at ``ps_addr``, the communication
  area the runtime fills) and masks by the cone; ``solar(axis, angle)`` sets
  ``L = axis`` (the angle is not tested: every point is lit).  A light whose
  body never reads ``L`` has none allocated: it is written to ``l_addr``.

``stream(compiled, uniforms, ambient=False) -> list[Instruction]``: all
streams of one generation concatenated (in order); ``streams(...)`` keeps
them apart.

Host arithmetic is pfman.host's (the generated code sees it as ``h``, in an
explicit namespace): float uniforms are binary32, fixed ones exact on their
format's grid, and uniform math runs the array's own mathlib / sim.vector
definitions with the shader's ``variant``, charging no PE cycles -- a uniform
expression gives the bits the same expression computed varying gives.
``load_generator`` registers the generated source with ``linecache``: a
traceback through ``generate`` shows the generated lines.

Addresses: every varying value's byte address is the allocation's plus
``base``, except the fixed-area globals named in ``fixed_at`` (name ->
absolute address): a light's ``Ps``, ``L`` and ``Cl`` are placed in the
surface's communication area that way, its working area above the surface's
high-water mark.  Coordinate spaces are all identical in this issue:
``transform`` family calls copy.
Fixed-point arguments of builtins with a float result (mix, smoothstep,
step, the vector builtins, mathlib calls) arrive converted to float
(pfman.lower); the shading helpers with a fixed result (min, max, clamp,
abs, sign, floor, ceil, mod) run as ``FixedMathCall``.  A varying array
index (lowered to ``fixed<16,0>``) becomes ``IndexedLoad`` / ``IndexedStore``.
``texture(name, s, t)``: lowering passes the implicit s and t of
``texture(name)``.  Errors name the source line (``CodegenError`` renders
like a pfman diagnostic).  ``variant`` ("exact", the default, or
"fast") picks mathlib's variant for every math call and the light models'
pow (seed 6.1.4: the language has no per-call syntax for it).
"""
from __future__ import annotations

import hashlib
import linecache
from fractions import Fraction

import fixedfloat as ff
from fixedfloat import FLOAT32
from sim import isa as _isa

from . import host, ir
from .codegen_maps import MapsCodegen
from .diagnostics import Diagnostic
from .host import Source, count
from .ir import Const, If, Illuminance, Illuminate, Loop, Op
from .types import BOOL, FLOAT, STRING

F32 = FLOAT32
BOOL_FMT = ff.FixedFormat(8, 0, False)       # a varying bool: one 0/1 byte
#: mathlib.shading helpers run on the array as MathCall (componentwise).
SHADING_HELPERS = ("min", "max", "clamp", "mix", "step", "smoothstep", "abs", "sign", "floor",
                   "ceil", "mod")
VECTOR_BUILTINS = ("normalize", "length", "distance", "faceforward", "reflect")


class CodegenError(Exception):
    """An IR construct the code generator cannot emit.  With a ``span`` the
    message renders like a pfman diagnostic (``file:line:col: error: ...``,
    the source line and a caret); ``.diagnostic`` holds it."""

    def __init__(self, message: str, span=None):
        self.message, self.span = message, span
        self.diagnostic = Diagnostic("error", message, span)
        super().__init__(self.diagnostic.render() if span is not None else message)


# ============================================================== compiled parts

def parts(compiled):
    """``(shader, allocation)`` of a compiled shader (pfman.compile_* result)."""
    shader = getattr(compiled, "ssa", None) or getattr(compiled, "shader", None)
    alloc = getattr(compiled, "allocation", None)
    if shader is None or alloc is None:
        raise TypeError(f"expected a compiled shader with .shader and .allocation, "
                        f"got {type(compiled).__name__}")
    return shader, alloc


def _lookup(mapping, value):
    if value in mapping:
        return mapping[value]
    return mapping.get(id(value))


# ============================================================== types

def elem_fmt(t):
    """The fixedfloat format of one element of IR type ``t``."""
    if t.base == FLOAT:
        return F32
    if isinstance(t.base, ff.FixedFormat):      # pfman's fixed types are fixedfloat's formats
        return t.base
    if t.base == BOOL:
        return BOOL_FMT
    raise CodegenError(f"no pixel-memory format for {t}")


def is_float(t) -> bool:
    return t.base == FLOAT


def is_fixed(t) -> bool:
    return isinstance(t.base, ff.FixedFormat)


# ============================================================== generator

class _Gen(MapsCodegen):
    elem_format = staticmethod(lambda t: elem_fmt(t))

    def fail(self, message: str, span=None):
        raise CodegenError(message, span=span)

    def __init__(self, shader, alloc, base: int, ps_addr, l_addr=None, fixed_at=None,
                 variant: str = "exact"):
        self.shader, self.alloc, self.base, self.ps_addr = shader, alloc, base, ps_addr
        self.l_addr = l_addr
        if variant not in ("exact", "fast"):
            raise ValueError(f"math variant must be 'exact' or 'fast', got {variant!r}")
        self.variant = variant
        self.moved = {}
        for name, v, _, _ in alloc.fixed:
            if fixed_at and name in fixed_at:
                self.moved[id(v)] = int(fixed_at[name])
        self.lines: list = []
        self.depth = 1
        self.tmp = 0

    # -- helpers ------------------------------------------------------
    def w(self, text: str) -> None:
        self.lines.append("    " * self.depth + text)

    def addr(self, v) -> int:
        if isinstance(v, Const):
            raise CodegenError(f"a constant reached a varying op without a broadcast ({v!r})")
        if id(v) in self.moved:
            return self.moved[id(v)]
        a = _lookup(self.alloc.address, v)
        if a is None:
            raise CodegenError(f"value {v.name} has no pixel-memory address in the allocation",
                               span=v.span)
        return int(a) + self.base

    def host(self, v) -> str:
        if isinstance(v, Const):
            return f"h.value({_const_src(v.value)}, T[{self.typ(v.type)}])"
        name = _lookup(self.alloc.host_names, v)
        if name is None:
            name = v.name
        return f"H[{name!r}]"

    def typ(self, t) -> int:
        if t not in self.types:
            self.types.append(t)
        return self.types.index(t)

    def elem(self, v, i: int) -> int:
        """Address of element ``i`` of varying ``v`` (a scalar repeats)."""
        a = self.addr(v)
        if not v.type.shape:
            return a
        return a + i * elem_fmt(v.type).nbytes

    def comps(self, v) -> tuple:
        n = count(v.type)
        if not is_float(v.type):
            raise CodegenError(f"{v.name}: fixed-point operands of vector builtins and calls are "
                               f"not supported yet (convert to float)", span=v.span)
        return tuple(self.elem(v, i) for i in range(n))

    def e(self, ins) -> None:
        self.w(f"E({ins!r})")

    # -- program -------------------------------------------------------
    def generate(self) -> str:
        self.types: list = []
        sh = self.shader
        self.w("H = {}")
        for p in sh.params:
            v = p.value
            if v.uniform:
                self.w(f"{self.host(v)} = h.value(U[{p.name!r}], T[{self.typ(v.type)}])")
                if p.default_space is not None:        # a default given in a named space
                    space, how = p.default_space
                    self.w(f"if {p.name!r} in U.get('__defaulted__', ()):")
                    self.w(f"    {self.host(v)} = h.transform(CTX, {how!r}, T[{self.typ(v.type)}], "
                           f"{space!r}, 'current', {self.host(v)})")
        for name, v in sh.globals.items():
            if v.uniform:
                default = _const_src(host.UNIFORM_GLOBAL_DEFAULTS.get(name, 0))
                self.w(f"{self.host(v)} = h.value(U.get({name!r}, {default}), T[{self.typ(v.type)}])")
        if sh.kind == "light":
            self.w("E.begin('light')")
            self.light_prologue()
            self.block(sh.body.items)
        else:
            for name, part in sh.streams():
                self.w(f"E.begin({name!r})")
                if name == "illum":
                    self.illuminance(part)
                else:
                    self.block(part)
        self.w("return E.streams")
        head = [f"# generated by pfman.codegen from {sh.kind} {sh.name} (do not edit)",
                "def generate(U, AMBIENT=False, ENV=None):",
                "    E = Emitter()",
                "    CTX = h.Context(ENV)"]
        return "\n".join(head + self.lines) + "\n", self.types

    def block(self, items) -> None:
        for item in items:
            if isinstance(item, Op):
                self.op(item)
            elif isinstance(item, If):
                self.if_(item)
            elif isinstance(item, Loop):
                self.loop(item)
            elif isinstance(item, Illuminate):
                self.illuminate(item)
            elif isinstance(item, Illuminance):
                raise CodegenError("illuminance inside control flow is not supported yet",
                                   span=item.span)
            else:
                raise CodegenError(f"unknown IR item {type(item).__name__}")

    # -- regions -------------------------------------------------------
    def if_(self, r: If) -> None:
        if not r.varying:
            self.w(f"if h.truth({self.host(r.cond)}):")
            self.sub(r.then.items)
            if r.else_.items:
                self.w("else:")
                self.sub(r.else_.items)
            return
        self.e(_isa.EnablePush())
        self.e(_isa.EnableAnd(self.addr(r.cond)))
        self.block(r.then.items)
        if r.else_.items:
            self.e(_isa.EnableElse())
            self.block(r.else_.items)
        self.e(_isa.EnablePop())

    def sub(self, items) -> None:
        self.depth += 1
        n = len(self.lines)
        self.block(items)
        if len(self.lines) == n:
            self.w("pass")
        self.depth -= 1

    def loop(self, r: Loop) -> None:
        if not r.varying:
            self.w("while True:")
            self.depth += 1
            self.block(r.cond_block.items)
            if r.cond is not None:
                self.w(f"if not h.truth({self.host(r.cond)}):")
                self.w("    break")
            self.block(r.body.items)
            self.block(r.step.items)
            self.depth -= 1
            return
        # each varying loop gets its own host names: an inner loop's must not
        # replace the outer loop's condition while the outer body is collected
        self.tmp += 1
        cond, body = f"_cond{self.tmp}", f"_body{self.tmp}"
        self.e(_isa.EnablePush())
        self.w("E.open()")
        self.block(r.cond_block.items)
        if r.cond is not None:
            self.e(_isa.EnableAnd(self.addr(r.cond)))
        self.w(f"{cond} = E.close()")
        self.w("E.open()")
        self.block(r.body.items)
        self.block(r.step.items)
        self.w(f"{body} = E.close()")
        self.w(f"E(WhileAny({cond}, {body}))")
        self.e(_isa.EnablePop())

    def illuminance(self, r: Illuminance) -> None:
        if not r.args:                       # implicit: every light, models decide
            self.block(r.body.items)
            return
        L, axis = self.shader.globals.get("L"), r.args[1] if len(r.args) > 1 else None
        self.w("if not AMBIENT:")
        self.depth += 1
        self.w("pass")
        if axis is not None:
            angle = self.host(r.args[2]) if len(r.args) > 2 else "h.value(3.141592653589793, " \
                f"T[{self.typ(ir.Type(FLOAT))}])"
            self.e(_isa.EnablePush())
            self.cone(L, axis, angle)
        self.block(r.body.items)
        if axis is not None:
            self.e(_isa.EnablePop())
        self.depth -= 1

    def cone(self, L, axis, angle: str) -> None:
        self.cone_at(self.comps(L), axis, angle)

    def cone_at(self, L: tuple, axis, angle: str) -> None:
        cos = f"h.cone_cosine({angle}, {self.variant!r})"
        if isinstance(axis, Const) or axis.uniform:
            self.w(f"E(ConeTest({L!r}, (), {cos}, "
                   f"axis_value=tuple(float(v) for v in {self.host(axis)})))")
        else:
            self.w(f"E(ConeTest({L!r}, {self.comps(axis)!r}, {cos}))")

    def light_prologue(self) -> None:
        g = self.shader.globals
        if "Cl" in g and not g["Cl"].uniform:
            for i in range(3):
                self.e(_isa.Broadcast(self.elem(g["Cl"], i), F32, 0.0))
        if self.light_L() is not None:
            for i in range(3):
                self.e(_isa.Broadcast(self.light_L()[i], F32, 0.0))

    def light_L(self):
        """Component addresses of the light's L: its own if allocated, else
        the communication slot ``l_addr`` the runtime provides."""
        L = self.shader.globals.get("L")
        if L is not None and not L.uniform:
            return self.comps(L)
        if self.l_addr is not None:
            return tuple(self.l_addr + 4 * i for i in range(3))
        return None

    def illuminate(self, r: Illuminate) -> None:
        args = list(r.args)
        L = self.light_L()
        if L is None:
            raise CodegenError("a light needs an address for L: pass l_addr to the code "
                               "generator", span=r.span)
        if r.solar:                          # L = axis (the direction the light travels)
            if args:
                self._put(L, args[0])
            self.block(r.body.items)
            return
        if self.ps_addr is None:
            raise CodegenError("a light needs the address of Ps (the surface position); "
                               "pass ps_addr to the code generator")
        frm = args[0]
        # L = Ps - from (a uniform `from` is broadcast into L first: L = Ps - L)
        if isinstance(frm, Const) or frm.uniform:
            self._put(L, frm)
            src = L
        else:
            src = self.comps(frm)
        for i in range(3):
            self.e(_isa.FloatBinary("sub", L[i], self.ps_addr + 4 * i, src[i], F32))
        if len(args) > 1:
            angle = self.host(args[2]) if len(args) > 2 else "3.141592653589793"
            self.e(_isa.EnablePush())
            self.cone_at(L, args[1], angle)
            self.block(r.body.items)
            self.e(_isa.EnablePop())
        else:
            self.block(r.body.items)

    def _put(self, dst: tuple, src) -> None:
        """Component addresses ``dst`` = the triple ``src`` (uniform: broadcast)."""
        if isinstance(src, Const) or src.uniform:
            for i in range(3):
                self.w(f"E(Broadcast({dst[i]}, F32, h.broadcast_value({self.host(src)}, {i})))")
        else:
            for i, a in enumerate(self.comps(src)):
                if a != dst[i]:
                    self.e(_isa.Move(dst[i], a, 4))

    def _set_from(self, dst, src, negate):
        if isinstance(src, Const) or src.uniform:
            for i in range(3):
                self.w(f"E(Broadcast({self.elem(dst, i)}, F32, "
                       f"h.broadcast_value({self.host(src)}, {i})))")
        else:
            for i in range(3):
                if negate:
                    self.e(_isa.FloatUnary("neg", self.elem(dst, i), self.elem(src, i), F32))
                elif self.elem(dst, i) != self.elem(src, i):
                    self.e(_isa.Move(self.elem(dst, i), self.elem(src, i), 4))

    # -- ops -----------------------------------------------------------
    def op(self, op: Op) -> None:
        if op.opcode in ("phi", "declare"):
            return
        if op.opcode in ("copy", "broadcast", "convert") and op.args[0] is ir.UNDEF:
            return              # an undefined value passed on (an output argument's input)
        if op.uniform and op.opcode != "broadcast" and (op.result is None or op.result.uniform):
            return self.host_op(op)
        fn = getattr(self, "v_" + op.opcode, None)
        if fn is None:
            raise CodegenError(f"varying op {op.opcode!r} is not supported yet", span=op.span)
        fn(op)

    def host_op(self, op: Op) -> None:
        r = op.result
        if r is None:
            if op.opcode == "output":
                return
            raise CodegenError(f"uniform op {op.opcode} without a result", span=op.span)
        t = Source(f"T[{self.typ(r.type)}]")
        try:
            call = host.form(op.opcode, op.attrs, t, [Source(self.host(x)) for x in op.args],
                             self.variant)
        except NotImplementedError as e:
            raise CodegenError(str(e), span=op.span) from None
        self.w(f"{self.host(r)} = {host.render(*call)}")

    # varying ops ----------------------------------------------------------
    def _move(self, dst: int, src: int, n: int) -> None:
        if dst != src:
            self.e(_isa.Move(dst, src, n))

    def v_copy(self, op):
        self._move(self.addr(op.result), self.addr(op.args[0]), op.result.nbytes)

    def v_output(self, op):
        src = op.args[0]
        if isinstance(src, Const) or src.uniform:
            return self.v_broadcast(op)
        self._move(self.addr(op.result), self.addr(src), op.result.nbytes)

    def v_broadcast(self, op):
        r, src = op.result, op.args[0]
        fmt = elem_fmt(r.type)
        for i in range(count(r.type)):
            if isinstance(src, Const):
                val = host.broadcast_value(src.value, i)
                self.e(_isa.Broadcast(self.elem(r, i), fmt, val, overflow="saturate"))
            else:
                self.w(f"E(Broadcast({self.elem(r, i)}, {fmt!r}, "
                       f"h.broadcast_value({self.host(src)}, {i}), overflow='saturate'))")

    def v_convert(self, op):
        r, a = op.result, op.args[0]
        if isinstance(a, Const) or a.uniform:
            return self.v_broadcast(op)
        rf, af = elem_fmt(r.type), elem_fmt(a.type)
        if r.type.base == BOOL or a.type.base == BOOL:
            # the checker rejects bool <-> number ("write (condition) ? 1 : 0") and
            # lowering tests numbers with `ne 0` (pfman.lower.to_bool): not reachable
            other = a.type if r.type.base == BOOL else r.type
            raise CodegenError(f"conversion between bool and {other} is not part of the "
                               f"language (use c ? 1 : 0, or x != 0)",
                               span=op.span)
        for i in range(count(r.type)):
            d, s = self.elem(r, i), self.elem(a, i)
            if is_float(r.type) and is_float(a.type):
                self._move(d, s, 4)
            elif is_float(r.type):
                self.e(_isa.FixedToFloat(d, s, af, F32))
            elif is_float(a.type):
                self.e(_isa.FloatToFixed(d, s, F32, rf, rounding="down", overflow="wrap"))
            elif rf == af:
                self._move(d, s, rf.nbytes)
            else:
                self.e(_isa.Cast(d, s, af, rf, rounding="down", overflow="wrap"))

    def _binary(self, op, name):
        r, (a, b) = op.result, op.args
        for i in range(count(r.type)):
            d, x, y = self.elem(r, i), self.elem(a, i), self.elem(b, i)
            if is_float(r.type):
                if not (is_float(a.type) and is_float(b.type)):
                    raise CodegenError(f"{name} of mixed float/fixed operands", span=op.span)
                self.e(_isa.FloatBinary(name, d, x, y, F32))
            else:
                self.e(_isa.FixedBinary(name, d, x, y, elem_fmt(a.type), elem_fmt(b.type),
                                        elem_fmt(r.type)))

    def v_add(self, op): self._binary(op, "add")
    def v_sub(self, op): self._binary(op, "sub")
    def v_mul(self, op): self._binary(op, "mul")
    def v_div(self, op): self._binary(op, "div")
    def v_mod(self, op): self._binary(op, "mod")

    def v_neg(self, op):
        r, a = op.result, op.args[0]
        for i in range(count(r.type)):
            if is_float(r.type):
                self.e(_isa.FloatUnary("neg", self.elem(r, i), self.elem(a, i), F32))
            else:
                self.e(_isa.FixedUnary("neg", self.elem(r, i), self.elem(a, i),
                                       elem_fmt(a.type), elem_fmt(r.type)))

    def v_dot(self, op):
        a, b = op.args
        self.e(_isa.VectorCall("dot", self.addr(op.result), self.comps(a) + self.comps(b)))

    def v_cross(self, op):
        a, b = op.args
        self.e(_isa.VectorCall("cross", self.addr(op.result), self.comps(a) + self.comps(b)))

    def _compare(self, op):
        a, b = op.args
        self.e(_isa.CompareTo(op.opcode, self.addr(op.result), self.addr(a), self.addr(b),
                              elem_fmt(a.type), elem_fmt(b.type)))

    v_lt = v_le = v_gt = v_ge = v_eq = v_ne = _compare

    def _logic(self, op):
        a = op.args
        b = self.addr(a[1]) if len(a) > 1 else 0
        self.e(_isa.BoolLogic(op.opcode, self.addr(op.result), self.addr(a[0]), b))

    v_and = v_or = v_not = _logic

    def v_select(self, op):
        c, a, b = op.args
        r = op.result
        self.e(_isa.EnablePush())
        self.e(_isa.EnableAnd(self.addr(c)))
        self._move(self.addr(r), self.addr(a), r.nbytes)
        self.e(_isa.EnableElse())
        self._move(self.addr(r), self.addr(b), r.nbytes)
        self.e(_isa.EnablePop())

    def v_index(self, op):
        a, i = op.args
        n = elem_fmt(a.type).nbytes * (count(a.type) // a.type.shape[0])
        if isinstance(i, Const):
            self._move(self.addr(op.result), self.addr(a) + n * int(i.value), n)
        elif i.uniform:
            self.w(f"E(Move({self.addr(op.result)}, {self.addr(a)} + {n} * int({self.host(i)}), "
                   f"{n}))")
        elif isinstance(a, Const) or a.uniform:      # a uniform table (pfman.codegen_maps)
            self.table_index(op)
        else:
            self.e(_isa.IndexedLoad(self.addr(op.result), self.addr(a), self.addr(i),
                                    self.index_fmt(i, op), n, a.type.shape[0]))

    def v_insert(self, op):
        a, i, x = op.args
        r = op.result
        n = elem_fmt(r.type).nbytes * (count(r.type) // r.type.shape[0])
        if isinstance(a, Const) or a.uniform:
            self.v_broadcast(Op("broadcast", r, [a]))
        else:
            self._move(self.addr(r), self.addr(a), r.nbytes)
        if isinstance(i, Const):
            self._move(self.addr(r) + n * int(i.value), self.addr(x), n)
        elif i.uniform:
            self.w(f"E(Move({self.addr(r)} + {n} * int({self.host(i)}), {self.addr(x)}, {n}))")
        else:
            self.e(_isa.IndexedStore(self.addr(r), self.addr(i), self.index_fmt(i, op),
                                     self.addr(x), n, r.type.shape[0]))

    def index_fmt(self, i, op):
        """The integer format of a varying index (pfman.lower.varying_index)."""
        if not is_fixed(i.type) or i.type.base.exp != 0:
            raise CodegenError("a varying array index must be an integer on the array "
                               f"(lowering converts it), got {i.type}", span=op.span)
        return elem_fmt(i.type)

    def fixed_helper(self, op, name, args) -> None:
        """A shading helper with a fixed-point result (min, max, clamp, abs,
        sign, floor, ceil, mod: mathlib.shading is exact on Fixed), one
        ``FixedMathCall`` per element, cast to the result's format."""
        r = op.result
        bad = [a for a in args if not is_fixed(a.type)]
        if bad:
            raise CodegenError(f"{name}() with a fixed-point result needs fixed-point operands; "
                               f"{bad[0].name} is {bad[0].type}", span=op.span)
        if name in ("min", "max") and len(args) > 2:
            raise CodegenError(f"{name}() with more than two arguments", span=op.span)
        for i in range(count(r.type)):
            operands = tuple((self.elem(a, i), elem_fmt(a.type)) for a in args)
            self.e(_isa.FixedMathCall(name, self.elem(r, i), operands, elem_fmt(r.type)))

    def texture(self, op):
        """``texture(name, s, t)`` (lowering passes the implicit s and t of
        ``texture(name)``): one nearest-texel lookup per channel; coordinates
        and result binary32.  The four-corner form is not supported."""
        r = op.result
        if len(op.args) != 3:
            raise CodegenError("texture() with four coordinate pairs (filtered lookup) is not "
                               "supported yet", span=op.span)
        tex, s, t = op.args
        s, t = (self.comps(x)[0] for x in (s, t))
        name = self.host(tex)
        for i in range(count(r.type)):
            ch = i if r.type.shape else -1
            self.w(f"E(TextureLookup({self.elem(r, i)}, {s}, {t}, {name}, F32, F32, "
                   f"channel={ch}))")

    def v_call(self, op):
        kind, name = op.attrs.get("callee_kind"), op.attrs.get("callee")
        r = op.result
        if self.special_call(op):                  # pfman.codegen_maps
            return
        if kind == "light":
            *args, L, Cl = op.args
            comps = tuple(c for a in args for c in self.comps(a))
            self.w(f"E(LightModel({op.attrs['model']!r}, {self.addr(r)}, {comps!r}, "
                   f"{self.comps(L)!r}, {self.comps(Cl)!r}, AMBIENT, variant={self.variant!r}))")
        elif kind == "extern":
            args = tuple((self.addr(a), elem_fmt(a.type)) for a in op.args)
            self.e(_isa.ExternalCall(name, self.addr(r), args, elem_fmt(r.type)))
        elif kind == "mathlib":
            if count(r.type) != 1:
                raise CodegenError(f"{name}() with a {r.type} result is not supported yet",
                                   span=op.span)
            comps = tuple(c for a in op.args for c in self.comps(a))
            if name == "atan" and len(comps) == 2:       # atan(y, x) is mathlib's atan2
                name = "atan2"
            self.e(_isa.MathCall(name, self.addr(r), comps, variant=self.variant))
        elif name == "texture":
            self.texture(op)
        elif name in VECTOR_BUILTINS:
            comps = tuple(c for a in op.args for c in self.comps(a))
            self.e(_isa.VectorCall(name, self.addr(r), comps))
        elif name in ("transform", "vtransform", "ntransform"):
            src = op.args[-1]
            if isinstance(src, Const) or src.uniform:
                return self.v_broadcast(Op("broadcast", r, [src]))
            self._move(self.addr(r), self.addr(src), r.nbytes)
        elif name in ("xcomp", "ycomp", "zcomp", "comp"):
            k = {"xcomp": 0, "ycomp": 1, "zcomp": 2}.get(name)
            if k is None:
                if not isinstance(op.args[1], Const):
                    raise CodegenError("comp() with a computed index", span=op.span)
                k = int(op.args[1].value)
            self._move(self.addr(r), self.elem(op.args[0], k), 4)
        elif name in SHADING_HELPERS:
            args = list(op.args)
            if not is_float(r.type):
                return self.fixed_helper(op, name, args)

            if name in ("min", "max") and len(args) > 2:
                raise CodegenError(f"{name}() with more than two arguments", span=op.span)
            for i in range(count(r.type)):
                comps = tuple(self.elem(a, i) for a in args)
                self.e(_isa.MathCall(name, self.elem(r, i), comps))
        else:
            raise CodegenError(f"varying {name}() is not supported yet", span=op.span)




def _const_src(v) -> str:
    if isinstance(v, tuple):
        return "(" + "".join(_const_src(x) + ", " for x in v) + ")"
    if isinstance(v, Fraction):
        return f"Fraction({v.numerator}, {v.denominator})"
    return repr(v)


# ============================================================== public API

def _generated(compiled, base=0, ps_addr=None, l_addr=None, fixed_at=None, variant="exact"):
    shader, alloc = parts(compiled)
    if shader.kind == "light" and ps_addr is None:
        # standalone light: Ps (and L when it has none) just above its own memory
        ps_addr = base + alloc.used_bytes
        if l_addr is None:
            l_addr = ps_addr + 12
    return _Gen(shader, alloc, base, ps_addr, l_addr, fixed_at, variant).generate()


def emit_python(compiled, base: int = 0, ps_addr: int | None = None,
                l_addr: int | None = None, fixed_at: dict | None = None,
                variant: str = "exact") -> str:
    """The host Python for ``compiled`` (see module doc).  ``T[k]`` in it
    are the IR types listed in a trailing comment; ``load_generator`` binds
    them."""
    src, types = _generated(compiled, base, ps_addr, l_addr, fixed_at, variant)
    listing = "\n".join(f"#   T[{k}] = {t}" for k, t in enumerate(types))
    return src + "# types:\n" + listing + "\n"


def load_generator(compiled, base: int = 0, ps_addr: int | None = None,
                   l_addr: int | None = None, fixed_at: dict | None = None,
                   variant: str = "exact"):
    """``generate(U, AMBIENT=False)`` compiled from ``emit_python``'s source and
    run in ``pfman.host.namespace`` (nothing else is visible to it).  The source
    is registered with ``linecache`` under its ``filename`` (``<pfman generated
    KIND NAME DIGEST>``), so a traceback through generated code shows its lines."""
    src, types = _generated(compiled, base, ps_addr, l_addr, fixed_at, variant)
    shader, _ = parts(compiled)
    digest = hashlib.sha1(src.encode()).hexdigest()[:12]
    filename = f"<pfman generated {shader.kind} {shader.name} {digest}>"
    # mtime None: linecache.checkcache keeps the entry (there is no file to re-read)
    linecache.cache[filename] = (len(src), None, src.splitlines(True), filename)
    ns = host.namespace(types)
    exec(compile(src, filename, "exec"), ns)
    fn = ns["generate"]
    fn.source = src
    fn.filename = filename
    return fn


def uniform_values(compiled, uniforms: dict | None = None) -> dict:
    """Every uniform parameter's value: ``uniforms`` over the constant defaults.
    A uniform parameter with no constant default must be given."""
    shader, _ = parts(compiled)
    out = {}
    given = dict(uniforms or {})
    names = {p.name for p in shader.params}
    for name, v in shader.globals.items():      # uniform standard parameters (time, a light's P...)
        if v.uniform and name in given and name not in names:
            out[name] = given.pop(name)
    unknown = sorted(set(given) - names)
    if unknown:
        raise KeyError(f"{shader.name} has no parameter {', '.join(map(repr, unknown))}; "
                       f"its parameters: {', '.join(sorted(names))}")
    defaulted = []
    for p in shader.params:
        if not p.value.uniform:
            continue
        if p.name in given:
            out[p.name] = given[p.name]
        elif isinstance(p.default, Const):
            out[p.name] = p.default.value
            if p.default_space is not None:
                defaulted.append(p.name)
        elif p.value.type.base == STRING:
            out[p.name] = ""
        else:
            raise ValueError(f"uniform parameter {p.name!r} of {shader.name} has no "
                             f"constant default; give its value")
    if defaulted:                  # defaults given in a named space: see generate()
        out["__defaulted__"] = tuple(defaulted)
    return out


def streams(compiled, uniforms: dict | None = None, ambient: bool = False, base: int = 0,
            ps_addr: int | None = None, l_addr: int | None = None,
            variant: str = "exact", env=None) -> list:
    """``[(stream name, [Instruction])]`` for the uniform values ``uniforms``
    in the frame ``env`` (pfman.environment; None: the default frame)."""
    gen = load_generator(compiled, base, ps_addr, l_addr, variant=variant)
    return gen(uniform_values(compiled, uniforms), ambient, env)


def stream(compiled, uniforms: dict | None = None, ambient: bool = False,
           variant: str = "exact", env=None) -> list:
    """All instructions of one generation, streams concatenated in order."""
    return [ins for _, part in streams(compiled, uniforms, ambient, variant=variant, env=env)
            for ins in part]

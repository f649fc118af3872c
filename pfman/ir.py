"""The pfman intermediate representation (IR): what the back end passes around.

Pipeline: checked AST --pfman.lower--> IR (variables assigned many times)
--pfman.ssa--> SSA IR (every value assigned once, phi functions at joins)
--pfman.liveness--> live intervals --pfman.allocate--> `Allocation`
(value -> pixel-memory bytes or host-memory name) --pfman.codegen--> host Python.

Values
------
`Value` is one storage item: a source variable, a temporary, a shader
parameter or a standard global.  Fields:

* ``type``    a `pfman.types.Type`: ``base`` is FLOAT (IEEE binary32, 4 bytes
  per element), a `pfman.types.FixedFormat` (fixed<size,exp>, signed or
  unsigned, ceil(size/8) bytes per element: for fixed expressions this is the
  width pass's ``fixed_final`` format), BOOL (1 byte when varying) or STRING
  (host only, never in pixel memory); ``shape`` () for a scalar, (3,) for a
  color/point/vector/normal, (n,) / (n, 3) for arrays.  `value_bytes(type)`
  gives the pixel-memory size.
* ``uniform`` True: lives in host ("microprocessor") memory under
  ``Allocation.host_names[value]``; False: lives in pixel memory.
* ``kind``    "temp" (an expression result), "var" (a source variable),
  "param" (a shader parameter), "global" (a standard parameter such as s, N,
  Ci, or L/Cl inside illuminance).
* ``var``     the source variable name for "var"/"param"/"global" values
  (None for temporaries); ``symbol`` the checker's Symbol (identity of the
  variable; two variables may share a name through shadowing).
* ``name``    display name: ``ss`` before SSA, ``ss.2`` after, ``%7`` for a
  temporary.
* ``span``    the source span of the definition.

`Const` is an immediate operand (exact `Fraction`, a tuple of them for an
array, or a str); it needs no storage.  A *varying* op never takes a `Const` or
a uniform `Value` directly: lowering inserts a "broadcast" op that copies the
host value into a varying temporary first (so its bytes are accounted).

Ops
---
`Op(opcode, result, args, attrs, span)`; ``result`` is a Value or None.
``op.uniform`` is the result's flag (ops without result: the flag of the
control they sit in).  Arithmetic is componentwise on arrays, with scalars
broadcast to the other operand's shape.  Opcodes:

=================  ===========================================================
``copy``           result = args[0] (same type; a plain assignment ``y = x``)
``convert``        result = args[0] converted to result.type (fixed<->float,
                   fixed->fixed (truncate low bits, wrap high bits: the width
                   pass's store rule), scalar->array broadcast, float->bool)
``broadcast``      varying result = uniform args[0] (Value or Const), converted
                   to result.type on the host (sim ``Broadcast``)
``add sub mul div mod neg``   arithmetic (result format = result.type)
``dot cross``      ``a . b`` and ``a ^ b`` on triples
``lt le gt ge eq ne``  comparisons, BOOL result
``and or not``     logical ops on BOOL values (both sides evaluated)
``select``         result = args[0] ? args[1] : args[2] (varying: masked,
                   both sides evaluated)
``index``          result = args[0][args[1]] (a varying index is an integer
                   fixed<16,0>: pfman.lower.varying_index floors a float)
``insert``         result = args[0] with element args[1] replaced by args[2]
``call``           result = attrs["callee"](*args); attrs["callee_kind"] is
                   "mathlib" (sin, sqrt, noise, ... evaluated on the array;
                   its scratch memory is `pfman.scratch.call_scratch_bytes`),
                   "builtin" (min, clamp, normalize, faceforward, texture
                   (args: name, s, t -- lowering adds the implicit s and t),
                   transform (args: space name, value), ... expanded by
                   codegen), "extern" (a registered Python callable; user
                   functions never reach the IR: lowering inlines them),
                   "light" (one light's contribution inside an implicit light
                   loop: attrs["model"] is "ambient", "diffuse", "specular" or
                   "phong",
                   args are the model's arguments then L and Cl).
                   String arguments stay on the host (Const or uniform).
``phi``            SSA only: result = the args[i] that reached the join along
                   predecessor i (If: [from then, from else]; loop header:
                   [from before the loop, from the end of the body])
``output``         write args[0] into the parameter / standard global
                   attrs["name"] (its fixed-storage Value is op.result: e.g.
                   Ci, Oi, Cl); parameters and globals are never renamed
``declare``        no result; args[0] is a local declared without initialiser
                   (SSA: "undefined here", the `UNDEF` Const; emits nothing)
=================  ===========================================================

Control: blocks and regions
---------------------------
A body is a `Block`: an ordered list of items, each an `Op` or a structured
region.  Runs of consecutive ops are *basic blocks* (`basic_blocks(body)`
lists them with labels).  Program order is the order the SIMD stream is
emitted in, and the order liveness numbers ops.

* `If(cond, then, else_, varying, phis)`: ``cond`` is a BOOL Value computed by
  the ops just before the region.  ``varying=False``: a host ``if``.
  ``varying=True``: enable-masked -- push the enable set, AND the condition,
  run ``then``, flip (else), run ``else_``, pop: both sides always run.
  ``phis`` (SSA) are the joins after the region.
* `Loop(cond_block, cond, body, step, varying, phis)`: ``while``/``for``
  (the ``for`` init is lowered before the region).  Each iteration runs
  ``cond_block`` (ops computing ``cond``), then ``body``, then ``step``.
  ``varying=False``: a host loop while cond is true.  ``varying=True``: push,
  and repeat {cond_block; AND cond into enable; stop when no PE is enabled;
  body; step}; pop.  ``phis`` (SSA) are header phis, evaluated before each
  ``cond_block``: args [value before the loop, value at the end of ``step``].
* `Illuminance(args, body, phis, implicit, category)`: a loop over the lights;
  ``body`` is the *illum* stream, run once per light with L and Cl set (seed
  6.1.5.1).  ``args`` are the position[, axis, angle] Values (or Consts).
  ``implicit`` names the shading models (ambient/diffuse/specular) whose light
  loop lowering made into this region (such a region has no args: it visits
  every light, and each "light" call applies its own model's cone test).  ``phis`` as for `Loop`.
* `Illuminate(args, body, solar)` (lights): ``body`` runs where the light
  reaches (varying masked by the cone test when axis/angle are given).

Early exits (break, continue, return)
-------------------------------------
There is no jump in the IR.  pfman.lower turns ``break [n]``, ``continue [n]``
and a ``return`` before the end of an inlined function (or of the shader)
into *exit flags*: BOOL variables (kind "var") named ``loop@LINE.running``,
``loop@LINE.go`` (``f.loop@LINE...`` inside an inlined function f;
``loop@LINE:COL`` for a second loop on one line), ``<function>.go`` and
``shader.go``; a function's value is the variable ``<function>.result``.
They are assigned with ``copy`` (uniform) or ``broadcast`` (varying) of the
constants 1 and 0:

* a loop that some exit leaves has ``running``: set to 1 before the loop,
  ANDed into the loop condition (``cond = and(c, running)``; the condition is
  ``running`` itself for ``for (;;)``), and the step runs inside
  ``If(running)``; a loop targeted by a ``continue`` has ``go``, set to 1 at
  the start of its body;
* an exit writes 0 into the flags of every context it leaves (break: the
  loops' ``running`` and ``go``; continue: the target's ``go``; return: the
  result, then the flags of the loops crossed and of the function);
* the statements after a statement that may exit are nested in an
  ``If(flag)`` with an empty else (``go`` if the loop has one, else
  ``running``; the function's ``go``).

Varying flags (any exit under varying control, and every exit of a varying
loop) make these Ifs enable-mask updates: a PE that breaks is disabled for
the rest of the body, the step, and -- through the condition -- every later
iteration, and the varying loop ends when no PE is enabled.  Uniform flags are
host control flow.  Codegen needs nothing beyond If and Loop; SSA, liveness
and allocation treat the flags as ordinary variables (1 byte each when
varying).

Shaders and streams
-------------------
`IRShader`: ``name``, ``kind`` (surface, light, displacement, volume, imager), ``params`` (list of
`IRParam`: name, Value, default Const or None, output flag), ``globals``
(name -> Value for each standard parameter used), ``body`` (a Block).
`IRShader.streams()` splits a surface's top-level items into
[("pre_illum", items), ("illum", region), ("post_illum", items)] around its
top-level `Illuminance` regions (seed 6.1.5.1); any other kind has one
stream named after it: ("light", items), ("displacement", items)...  Lowering hoists and fuses the shading models' light
loops so that most surfaces have exactly one illum stream; a shader with two
illuminance regions that cannot be fused yields pre, illum, post, illum, post.

Allocation result
-----------------
`Allocation` (from pfman.allocate): ``address[value]`` -> byte address in pixel
memory (every varying value; values in one phi web share an address),
``size[value]`` bytes, ``host_names[value]`` for uniform values (one Python
name per web), ``fixed_area`` (inputs/outputs at fixed addresses), ``peak``
(highest byte used + 1), ``max_live``, ``intervals``.  After allocation a
phi's args and result have the same location, so phis emit nothing; an op's
result may share its location with an operand from the same web (the
simulator reads all operands before writing).
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Iterator, Union

from .source import Span
from .types import BOOL, FLOAT, STRING, FixedFormat, Type

FLOAT_BYTES = 4      # pfman `float` is IEEE binary32 (seed 6.1.3)
BOOL_BYTES = 1       # a varying boolean is kept in one byte of pixel memory


def element_bytes(base) -> int:
    """Pixel-memory bytes of one element of `base` (FixedFormat, FLOAT, BOOL, STRING)."""
    if isinstance(base, FixedFormat):
        return (base.size + 7) // 8
    if base == FLOAT:
        return FLOAT_BYTES
    if base == BOOL:
        return BOOL_BYTES
    if base == STRING:
        return 0
    raise ValueError(f"no pixel-memory size for base type {base!r}; expected fixed, float, bool or string")


def value_bytes(type_: Type) -> int:
    """Bytes a value of `type_` takes in pixel memory (0 for strings)."""
    count = 1
    for n in type_.shape:
        count *= n
    return count * element_bytes(type_.base)


_ids = itertools.count(1)


@dataclass(eq=False)
class Value:
    type: Type
    uniform: bool
    kind: str = "temp"            # temp, var, param, global
    var: str | None = None
    symbol: Any = None
    span: Span | None = None
    name: str = ""
    id: int = field(default_factory=lambda: next(_ids))

    def __post_init__(self):
        if not self.name:
            self.name = self.var if self.var else f"%{self.id}"

    @property
    def nbytes(self) -> int:
        return value_bytes(self.type)

    def __repr__(self) -> str:
        return self.name


@dataclass(frozen=True)
class Const:
    value: Any                    # Fraction, tuple of Fractions, or str
    type: Type

    uniform = True

    def __repr__(self) -> str:
        return _show_const(self.value)


def _show_const(value) -> str:
    if value is None:
        return "undef"
    if isinstance(value, tuple):
        return "{" + ", ".join(_show_const(v) for v in value) + "}"
    if isinstance(value, str):
        return repr(value)
    if isinstance(value, Fraction):
        if value.denominator == 1:
            return str(value.numerator)
        f = float(value)
        return repr(f) if Fraction(f) == value else f"{value.numerator}/{value.denominator}"
    return str(value)


#: The SSA operand for "no definition reaches here" (a declared, unassigned local).
UNDEF = Const(None, Type(STRING))

Operand = Union[Value, Const]


@dataclass(eq=False)
class Op:
    opcode: str
    result: Value | None
    args: list
    attrs: dict = field(default_factory=dict)
    span: Span | None = None

    @property
    def uniform(self) -> bool:
        if self.result is not None:
            return self.result.uniform
        return self.attrs.get("uniform", False)


@dataclass(eq=False)
class Block:
    items: list = field(default_factory=list)

    def append(self, item) -> None:
        self.items.append(item)


@dataclass(eq=False)
class If:
    cond: Value
    then: Block
    else_: Block
    varying: bool
    phis: list = field(default_factory=list)
    span: Span | None = None


@dataclass(eq=False)
class Loop:
    cond_block: Block
    cond: Operand | None
    body: Block
    step: Block
    varying: bool
    phis: list = field(default_factory=list)
    span: Span | None = None


@dataclass(eq=False)
class Illuminance:
    args: list
    body: Block
    phis: list = field(default_factory=list)
    implicit: tuple = ()
    category: Operand | None = None
    span: Span | None = None


@dataclass(eq=False)
class Illuminate:
    args: list
    body: Block
    solar: bool = False
    phis: list = field(default_factory=list)
    span: Span | None = None


Region = Union[If, Loop, Illuminance, Illuminate]


@dataclass(eq=False)
class IRParam:
    name: str
    value: Value
    default: Any = None           # Const, or a Block computing it (non-constant default), or None
    output: bool = False
    default_space: tuple | None = None   # (space, how): the default is given in that space


@dataclass(eq=False)
class IRShader:
    name: str
    kind: str
    params: list
    globals: dict
    body: Block
    filename: str = "<input>"
    source: Any = None            # pfman.source.SourceFile, for diagnostics

    def streams(self) -> list:
        """[(stream name, items or region)]: see the module docstring."""
        if self.kind != "surface":
            return [(self.kind, list(self.body.items))]
        out, pending = [], []
        first = True
        for item in self.body.items:
            if isinstance(item, Illuminance):
                out.append(("pre_illum" if first else "post_illum", pending))
                out.append(("illum", item))
                pending, first = [], False
            else:
                pending.append(item)
        out.append(("pre_illum" if first else "post_illum", pending))
        return out


# ----------------------------------------------------------------------------
# walking
def sub_blocks(region) -> list:
    """The Blocks inside a region, in program order."""
    if isinstance(region, If):
        return [region.then, region.else_]
    if isinstance(region, Loop):
        return [region.cond_block, region.body, region.step]
    return [region.body]


def walk_ops(block: Block) -> Iterator[Op]:
    """Every Op in program order, phis included (loop header phis before the
    loop's blocks, if-join phis after the region)."""
    for item in block.items:
        if isinstance(item, Op):
            yield item
            continue
        if not isinstance(item, If):
            yield from item.phis
        for sub in sub_blocks(item):
            yield from walk_ops(sub)
        if isinstance(item, If):
            yield from item.phis


def basic_blocks(block: Block, prefix: str = "B") -> list:
    """[(label, [ops])]: maximal runs of consecutive ops, in program order."""
    out: list = []
    counter = itertools.count()

    def visit(b: Block) -> None:
        run: list = []
        for item in b.items:
            if isinstance(item, Op):
                run.append(item)
                continue
            if run:
                out.append((f"{prefix}{next(counter)}", run))
                run = []
            for sub in sub_blocks(item):
                visit(sub)
        if run:
            out.append((f"{prefix}{next(counter)}", run))

    visit(block)
    return out


# ----------------------------------------------------------------------------
# printing (`pfman compile --emit ir|ssa`)
def format_type(value: Value) -> str:
    detail = "uniform" if value.uniform else "varying"
    return f"{detail} {value.type}"


def format_op(op: Op) -> str:
    args = ", ".join(repr(a) for a in op.args)
    extra = ""
    for key in ("callee", "name", "model"):
        if key in op.attrs:
            extra += f" {key}={op.attrs[key]}"
    if op.result is None:
        return f"{op.opcode}{extra} {args}"
    return f"{op.result.name} = {op.opcode}{extra} {args}    : {format_type(op.result)}"


def format_block(block: Block, indent: int = 1) -> list:
    pad = "  " * indent
    lines = []
    for item in block.items:
        if isinstance(item, Op):
            lines.append(pad + format_op(item))
        elif isinstance(item, If):
            kind = "varying" if item.varying else "uniform"
            lines.append(f"{pad}if {kind} {item.cond!r} {{")
            lines += format_block(item.then, indent + 1)
            lines.append(f"{pad}}} else {{")
            lines += format_block(item.else_, indent + 1)
            lines.append(f"{pad}}}")
            lines += [pad + "join: " + format_op(p) for p in item.phis]
        else:
            head = type(item).__name__.lower()
            if isinstance(item, Loop):
                head = ("varying " if item.varying else "uniform ") + "loop"
            elif isinstance(item, Illuminance) and item.implicit:
                head += " (implicit: " + ", ".join(item.implicit) + ")"
            args = ""
            if not isinstance(item, Loop):
                args = "(" + ", ".join(repr(a) for a in item.args) + ")"
            lines.append(f"{pad}{head}{args} {{")
            lines += [pad + "  header: " + format_op(p) for p in item.phis]
            if isinstance(item, Loop):
                lines.append(pad + "  cond:")
                lines += format_block(item.cond_block, indent + 2)
                lines.append(f"{pad}    -> {item.cond!r}")
                lines.append(pad + "  body:")
                lines += format_block(item.body, indent + 2)
                if item.step.items:
                    lines.append(pad + "  step:")
                    lines += format_block(item.step, indent + 2)
            else:
                lines += format_block(item.body, indent + 1)
            lines.append(pad + "}")
    return lines


def format_shader(shader: IRShader) -> str:
    lines = [f"{shader.kind} {shader.name}"]
    for p in shader.params:
        default = f" = {p.default!r}" if isinstance(p.default, Const) else ""
        out = "output " if p.output else ""
        lines.append(f"  param {out}{p.value.name}: {format_type(p.value)}{default}")
    for name, v in shader.globals.items():
        lines.append(f"  global {name}: {format_type(v)}")
    lines.append("  body:")
    lines += format_block(shader.body, 2)
    return "\n".join(lines) + "\n"

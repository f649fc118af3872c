"""The names a shader sees and what the checker records about them.

Contract: data and records only, shared by the checker's two halves
(pfman.checker: declarations and statements; pfman.check_expressions:
expressions and calls) and read by later passes:

* ``SURFACE_GLOBALS``, ``LIGHT_GLOBALS``, ``DISPLACEMENT_GLOBALS``,
  ``VOLUME_GLOBALS``, ``IMAGER_GLOBALS``, ``FUNCTION_GLOBALS``,
  ``GLOBALS_BY_KIND``, ``SHADER_KINDS``: the standard parameters of each
  shader kind (``StandardParam``); ``CONSTANTS`` (PI);
* ``Symbol`` (what a name resolves to), ``FunctionSignature``, ``GlobalUse``
  (how a shader uses one standard parameter), ``BodyContext`` (the state of
  checking one body);
* ``ERROR_T`` / ``is_error``: the type of an expression that failed to check;
  ``literal_value``: a literal, -literal or PI as a Fraction.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

from . import ast
from .diagnostics import Note
from .source import Span
from .types import COLOR_T, FLOAT_T, NORMAL_T, POINT_T, VECTOR_T, NamedScalar, Type

ERROR = NamedScalar("<error>")
ERROR_T = Type(ERROR)


def is_error(t: Type | None) -> bool:
    return t is None or t.base == ERROR


# ---------------------------------------------------------------------------
# standard parameters ("globals")
@dataclass(frozen=True)
class StandardParam:
    name: str
    type: Type
    uniform: bool = False
    writable: bool = False
    only_inside: str | None = None   # "illuminance" (surfaces) or "illuminate" (lights)


def _std(*entries) -> dict[str, StandardParam]:
    return {e.name: e for e in entries}


# The RenderMan Interface's predefined variables of each shader type (RI 3.2,
# chapter 12).  Every shader also has the uniform ncomps (3: colours are RGB
# here), time and dtime (the frame's time and its shutter interval, given with
# the uniforms; default 0).
_COMMON = (StandardParam("ncomps", FLOAT_T, uniform=True), StandardParam("time", FLOAT_T, uniform=True),
           StandardParam("dtime", FLOAT_T, uniform=True))

#: The geometry a surface sample carries (surfaces and displacements).
_SURFACE_GEOMETRY = (
    StandardParam("Ng", NORMAL_T), StandardParam("I", VECTOR_T),
    StandardParam("E", POINT_T, uniform=True),
    StandardParam("s", FLOAT_T), StandardParam("t", FLOAT_T),
    StandardParam("u", FLOAT_T), StandardParam("v", FLOAT_T),
    StandardParam("du", FLOAT_T), StandardParam("dv", FLOAT_T),
    StandardParam("dPdu", VECTOR_T), StandardParam("dPdv", VECTOR_T),
    StandardParam("dPdtime", VECTOR_T),
)

# A surface may write P (the position its illuminance loops hand the lights),
# N and I (its own copies), and Ci and Oi.
SURFACE_GLOBALS = _std(
    StandardParam("P", POINT_T, writable=True), StandardParam("N", NORMAL_T, writable=True),
    *_SURFACE_GEOMETRY[:1],
    StandardParam("I", VECTOR_T, writable=True), *_SURFACE_GEOMETRY[2:],
    StandardParam("Cs", COLOR_T), StandardParam("Os", COLOR_T),
    StandardParam("Ci", COLOR_T, writable=True), StandardParam("Oi", COLOR_T, writable=True),
    StandardParam("L", VECTOR_T, only_inside="illuminance"),
    StandardParam("Cl", COLOR_T, only_inside="illuminance"),
    StandardParam("Ol", COLOR_T, only_inside="illuminance"),
    *_COMMON,
)

# A light runs once per region (seed 6.1.5.1) at the surface points Ps.  P, N
# and the parametric values are those of a point on an area light's own
# surface: one sample of the light's geometry, given with the light's
# uniforms like its parameters (default P = (0,0,0), N = (0,0,1)), so they are
# uniform here; the light may change its own copies.  L may also be set
# outside illuminate/solar (it has no effect there: such a light is ambient).
LIGHT_GLOBALS = _std(
    StandardParam("Ps", POINT_T), StandardParam("E", POINT_T, uniform=True),
    StandardParam("P", POINT_T, uniform=True, writable=True),
    StandardParam("N", NORMAL_T, uniform=True, writable=True),
    StandardParam("Ng", NORMAL_T, uniform=True),
    StandardParam("s", FLOAT_T, uniform=True), StandardParam("t", FLOAT_T, uniform=True),
    StandardParam("u", FLOAT_T, uniform=True), StandardParam("v", FLOAT_T, uniform=True),
    StandardParam("du", FLOAT_T, uniform=True), StandardParam("dv", FLOAT_T, uniform=True),
    StandardParam("dPdu", VECTOR_T, uniform=True), StandardParam("dPdv", VECTOR_T, uniform=True),
    StandardParam("L", VECTOR_T, only_inside="illuminate"),
    StandardParam("Cl", COLOR_T, writable=True), StandardParam("Ol", COLOR_T, writable=True),
    *_COMMON,
)

# A displacement runs before the surface on the same samples (pfman.stages):
# it may move P and N for shading (not what is visible: visibility was decided
# by the rendering nodes before any shading, seed 6.1.1).
DISPLACEMENT_GLOBALS = _std(
    StandardParam("P", POINT_T, writable=True), StandardParam("N", NORMAL_T, writable=True),
    *_SURFACE_GEOMETRY, *_COMMON,
)

# A volume (atmosphere) shader runs on each sample after its surface: Ci and
# Oi come in as the surface left them; P is the surface point, I the ray to it.
VOLUME_GLOBALS = _std(
    StandardParam("P", POINT_T), StandardParam("I", VECTOR_T),
    StandardParam("E", POINT_T, uniform=True),
    StandardParam("Ci", COLOR_T, writable=True), StandardParam("Oi", COLOR_T, writable=True),
    *_COMMON,
)

# An imager runs once per pixel of the final image: P is the pixel's raster
# position (x + 1/2, y + 1/2, 0), alpha its coverage.
IMAGER_GLOBALS = _std(
    StandardParam("P", POINT_T),
    StandardParam("Ci", COLOR_T, writable=True), StandardParam("Oi", COLOR_T, writable=True),
    StandardParam("alpha", FLOAT_T, writable=True),
    *_COMMON,
)

# Functions may be called from any kind; they see every set (a call checks
# that the caller's kind has what the function used).
FUNCTION_GLOBALS = {**IMAGER_GLOBALS, **VOLUME_GLOBALS, **DISPLACEMENT_GLOBALS, **LIGHT_GLOBALS,
                    **SURFACE_GLOBALS}

GLOBALS_BY_KIND = {"surface": SURFACE_GLOBALS, "light": LIGHT_GLOBALS,
                   "displacement": DISPLACEMENT_GLOBALS, "volume": VOLUME_GLOBALS,
                   "imager": IMAGER_GLOBALS, None: FUNCTION_GLOBALS}
SHADER_KINDS = tuple(k for k in GLOBALS_BY_KIND if k is not None)

CONSTANTS = {"PI": Fraction(314159265358979323846, 10 ** 20)}


@dataclass
class GlobalUse:
    """How a shader or function uses one standard parameter."""
    name: str
    type: Type
    uniform: bool
    read: bool = False
    written: bool = False
    explicit: bool = False        # declared in the parameter list (pfman style)
    first_use: Span | None = None
    via: str | None = None        # builtin or function through which it is used


@dataclass(eq=False)
class Symbol:
    name: str
    kind: str                     # local, shader_param, function_param, global, constant
    type: Type
    uniform: bool
    decl_span: Span | None
    detail: str                   # "uniform", "varying", "inferred", "standard"
    writable: bool = True
    output: bool = False
    reads: int = 0
    writes: int = 0
    varying_notes: tuple = ()     # why it is varying (for notes)
    constant: Fraction | None = None
    standard: StandardParam | None = None
    decl_key: object = None
    resizable: bool = False       # declared a[]: push/pop/resize change `count` (pfman.check_builtins)
    count: int = 0                # a resizable array's length here (the walk's program point)
    max_count: int = 0            # ... and the most it reaches: its size


@dataclass
class FunctionSignature:
    name: str
    kind: str                     # "function" or "extern"
    return_type: Type
    return_varying: bool
    params: list[tuple[str, Type, str | None, bool]]   # name, type, detail, output
    node: ast.Node
    globals_used: dict[str, GlobalUse] = field(default_factory=dict)
    uses_illuminance: bool = False
    calls: list[tuple[str, Span]] = field(default_factory=list)


# ---------------------------------------------------------------------------
@dataclass
class BodyContext:
    owner: ast.Node
    kind: str | None                      # a shader kind (SHADER_KINDS) or None (a function)
    inferred_varying: dict                # decl_key -> notes (from earlier iterations)
    varying_loops: set                    # id(loop) known to exit under varying control
    new_varying: dict = field(default_factory=dict)
    new_varying_loops: set = field(default_factory=set)
    scopes: list = field(default_factory=list)
    control: list = field(default_factory=list)      # stack of (notes) for varying control
    loops: list = field(default_factory=list)        # stack of loop nodes
    inside: list = field(default_factory=list)       # "illuminance"/"illuminate" stack
    return_type: Type | None = None
    returned_under_varying: tuple | None = None
    globals_used: dict = field(default_factory=dict)
    all_locals: list = field(default_factory=list)
    calls: list = field(default_factory=list)
    uses_illuminance: bool = False
    saw_return_value: bool = False
    uniform_target: bool = False          # checking a value stored into a declared-uniform variable
    array_sizes: dict = field(default_factory=dict)    # decl_key -> size of a resizable array
    new_sizes: dict = field(default_factory=dict)      # sizes found this iteration that differ
    branches: int = 0                     # depth of if/loop statements (uniform or varying)


def describe_varying_symbol(symbol: Symbol, span: Span) -> tuple:
    if symbol.kind == "global":
        return (Note(f"'{symbol.name}' is varying: a standard parameter that differs from pixel to pixel", span),)
    if symbol.detail == "varying":
        return (Note(f"'{symbol.name}' is declared varying", span),)
    if symbol.kind == "function_param":
        return (Note(f"'{symbol.name}' is a function parameter without 'uniform', so it is varying", span),)
    notes = [Note(f"'{symbol.name}' is varying", span)]
    notes.extend(symbol.varying_notes[:1])
    return tuple(notes)


def literal_value(expr: ast.Expr) -> Fraction | None:
    """The value of a numeric literal, a negated literal or PI; None otherwise."""
    if isinstance(expr, ast.NumberLit):
        return expr.value
    if isinstance(expr, ast.Unary) and expr.op in "-+":
        inner = literal_value(expr.operand)
        if inner is not None:
            return -inner if expr.op == "-" else inner
    return None


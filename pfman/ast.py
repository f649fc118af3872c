"""AST node classes for pfman.

Contract: the parser builds these; the checker annotates them in place.
Every node has a `span`.  After checking, every `Expr` has

* `type`     -- a `pfman.types.Type` (fixed-point expressions carry the
                bottom-up format of seed 6.3.2 as their base; past 64 bits its
                64 most significant, the exact width being `fixed_bottom_up`),
* `uniform`  -- True if the value is the same at every pixel,
* `varying_origin` -- for varying expressions, the span of the leaf that made
                it varying (used for `note:` diagnostics),
* `fixed_bottom_up` (a `pfman.widths.FixedInfo`: the bottom-up width and
                value range, any size), `value_range` (its (lo, hi)) and
                `fixed_final` (the stored FixedFormat, at most 64 bits, from the
                top-down pass) -- on fixed-point expressions (None elsewhere).

`Name` and `Declarator` carry the resolved `Symbol`; `Call` carries `callee`
(a builtin or user/extern function signature).  Fields named `type`,
`uniform`, `symbol`, `callee`... are "annotations": the AST dump prints them
only when asked.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from .source import Span


@dataclass(eq=False)
class Node:
    span: Span


# --------------------------------------------------------------------------
# Types as written
@dataclass(eq=False)
class TypeSpec(Node):
    base: str                 # float fixed string void color point vector normal matrix
    fixed_size: int | None = None
    fixed_exp: int | None = None
    signed: bool = True
    attributes: tuple[str, ...] = ()   # transform_as_* and unit, in written order
    detail: str | None = None          # "uniform", "varying" or None (default rule)
    output: bool = False


# --------------------------------------------------------------------------
# Expressions
@dataclass(eq=False)
class Expr(Node):
    def __post_init__(self) -> None:
        self.type = None
        self.uniform = None
        self.varying_origin = None
        self.fixed_bottom_up = None
        self.fixed_final = None
        self.value_range = None


@dataclass(eq=False)
class NumberLit(Expr):
    text: str
    value: Fraction


@dataclass(eq=False)
class StringLit(Expr):
    value: str


@dataclass(eq=False)
class Name(Expr):
    name: str

    def __post_init__(self) -> None:
        super().__post_init__()
        self.symbol = None


@dataclass(eq=False)
class Unary(Expr):
    op: str          # "-" "+" "!"
    operand: Expr


@dataclass(eq=False)
class Binary(Expr):
    op: str          # + - * / % . ^ < > <= >= == != && ||
    left: Expr
    right: Expr


@dataclass(eq=False)
class Conditional(Expr):
    condition: Expr
    if_true: Expr
    if_false: Expr


@dataclass(eq=False)
class Call(Expr):
    name: str
    name_span: Span
    args: list[Expr]

    def __post_init__(self) -> None:
        super().__post_init__()
        self.callee = None


@dataclass(eq=False)
class Index(Expr):
    base: Expr
    index: Expr


@dataclass(eq=False)
class Constructor(Expr):
    """`color(1,0,0)`, `point "shader" (0,0,0)`, `float(x)`, `fixed<8,0>(x)`."""
    typespec: TypeSpec
    space: str | None
    args: list[Expr]


@dataclass(eq=False)
class Cast(Expr):
    """`color noise(P)`: a type name in front of an expression (RenderMan typecast)."""
    typespec: TypeSpec
    space: str | None
    operand: Expr


@dataclass(eq=False)
class ArrayLit(Expr):
    elements: list[Expr]


@dataclass(eq=False)
class Tuple(Expr):
    """``(a, b, c)``: an untyped triple (or ``(m00, ..., m33)``), which takes
    the type its context gives: ``color c = (1, 0, 0)``, ``P + (0, 0, 1)``."""
    elements: list[Expr]


@dataclass(eq=False)
class ErrorExpr(Expr):
    """Placeholder where the parser could not read an expression."""


#: ``array_size`` of a declaration written ``a[]`` (RenderMan's resizable
#: arrays): the checker takes the size from the initialiser.
UNSIZED = -1


# --------------------------------------------------------------------------
# Statements
@dataclass(eq=False)
class Stmt(Node):
    pass


@dataclass(eq=False)
class Declarator(Node):
    name: str
    name_span: Span
    array_size: int | None       # UNSIZED for ``a[]`` (the size comes from the initialiser)
    init: Expr | None

    def __post_init__(self) -> None:
        self.symbol = None


@dataclass(eq=False)
class VarDecl(Stmt):
    typespec: TypeSpec
    declarators: list[Declarator]


@dataclass(eq=False)
class Assign(Stmt):
    target: Expr     # Name or Index
    op: str          # = += -= *= /=
    value: Expr


@dataclass(eq=False)
class ExprStmt(Stmt):
    expr: Expr


@dataclass(eq=False)
class Block(Stmt):
    statements: list[Stmt]


@dataclass(eq=False)
class If(Stmt):
    condition: Expr
    then_branch: Stmt
    else_branch: Stmt | None

    def __post_init__(self) -> None:
        self.varying_control = None   # set by the checker


@dataclass(eq=False)
class While(Stmt):
    condition: Expr
    body: Stmt

    def __post_init__(self) -> None:
        self.varying_control = None


@dataclass(eq=False)
class For(Stmt):
    init: Stmt | None
    condition: Expr | None
    step: Stmt | None
    body: Stmt

    def __post_init__(self) -> None:
        self.varying_control = None


@dataclass(eq=False)
class Break(Stmt):
    levels: int = 1


@dataclass(eq=False)
class Continue(Stmt):
    levels: int = 1


@dataclass(eq=False)
class Return(Stmt):
    value: Expr | None


@dataclass(eq=False)
class Illuminance(Stmt):
    """illuminance([category,] position [, axis, angle]) body -- surfaces only."""
    category: Expr | None
    position: Expr
    axis: Expr | None
    angle: Expr | None
    body: Stmt


@dataclass(eq=False)
class Illuminate(Stmt):
    """illuminate(position [, axis, angle]) body -- lights only."""
    position: Expr
    axis: Expr | None
    angle: Expr | None
    body: Stmt


@dataclass(eq=False)
class Solar(Stmt):
    """solar([axis, angle]) body -- lights only."""
    axis: Expr | None
    angle: Expr | None
    body: Stmt


@dataclass(eq=False)
class Empty(Stmt):
    pass


@dataclass(eq=False)
class ExternVar(Stmt):
    """``extern point P;`` in a function body: the function uses the standard
    parameter (or the enclosing shader's variable) of that name."""
    typespec: TypeSpec
    names: list[str]
    name_spans: list[Span]


@dataclass(eq=False)
class Unavailable(Stmt):
    """A statement form that PixelFlow cannot run (``gather``), parsed so that
    the checker can refuse it with one clear error."""
    keyword: str
    body: Stmt | None = None
    else_branch: Stmt | None = None


# --------------------------------------------------------------------------
# Top level
@dataclass(eq=False)
class Param(Node):
    typespec: TypeSpec
    name: str
    name_span: Span
    array_size: int | None
    default: Expr | None

    def __post_init__(self) -> None:
        self.symbol = None


@dataclass(eq=False)
class ShaderDef(Node):
    kind: str            # surface, light, displacement, volume or imager
    name: str
    name_span: Span
    params: list[Param]
    body: Block

    def __post_init__(self) -> None:
        # name -> GlobalUse, filled by the checker (seed 3.2's static analysis).
        self.globals_used: dict[str, Any] = {}


@dataclass(eq=False)
class FunctionDef(Node):
    return_type: TypeSpec
    name: str
    name_span: Span
    params: list[Param]
    body: Block

    def __post_init__(self) -> None:
        self.globals_used: dict[str, Any] = {}
        self.signature = None


@dataclass(eq=False)
class ExternDecl(Node):
    return_type: TypeSpec
    name: str
    name_span: Span
    params: list[Param]

    def __post_init__(self) -> None:
        self.signature = None


@dataclass(eq=False)
class Program(Node):
    items: list[Node] = field(default_factory=list)

    @property
    def shaders(self) -> list[ShaderDef]:
        return [item for item in self.items if isinstance(item, ShaderDef)]

    @property
    def functions(self) -> list[FunctionDef]:
        return [item for item in self.items if isinstance(item, FunctionDef)]

    @property
    def externs(self) -> list[ExternDecl]:
        return [item for item in self.items if isinstance(item, ExternDecl)]

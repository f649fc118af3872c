"""Checker: resolves names and annotates the AST with types and uniformity.

Contract: `check_program(program, sink)` never raises for any input; it
reports problems to the sink and leaves on every expression node
`type` (pfman.types.Type; ERROR_T where checking failed), `uniform` (bool) and
`varying_origin` (notes explaining why a varying value is varying), on every
`Name`/`Declarator`/`Param` its `symbol`, on every `Call` its `callee`, on every
If/While/For `varying_control`, and on every shader `globals_used`
(name -> GlobalUse: the standard parameters the shader reads or writes,
directly, through builtins such as diffuse(), or through the functions it
calls -- the static analysis that seed section 3.2 wishes it had done).

Uniform/varying rule (RenderMan's defaults, plus inference for locals):
  * shader parameters: uniform unless declared `varying` -- except a parameter
    named like a standard parameter of that shader kind (pfman style, e.g.
    `float s`, `normal N`), which takes the standard parameter's variability;
  * function parameters: as declared; undeclared ones are treated as varying
    inside the body (any argument is accepted);  a call's result is uniform
    iff all its arguments are uniform and the function reads no varying
    standard parameter and does not declare a varying result;
  * locals: `uniform` / `varying` if declared so; otherwise the checker infers:
    a local is uniform iff every value assigned to it (initialiser included) is
    uniform and no assignment to it happens under varying control flow.  This
    is a fixpoint: the body is re-checked until no local changes to varying.
  * varying control flow: the branches of an if / loop whose condition is
    varying, the bodies of illuminance / illuminate / solar (each light's
    contribution is masked per pixel), a loop containing a break/continue
    under varying control, and everything after a return under varying control.
  * a varying value may not be stored in a uniform variable, and a uniform
    variable may not be assigned under varying control; both errors carry a
    `note:` at the place the varying value (or condition) comes from.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

from . import ast
from . import widths
from .builtins import BUILTINS, Builtin, Overload
from .diagnostics import DiagnosticSink, Note
from .source import Span
from .types import (BOOL_T, COLOR_T, FLOAT, FLOAT_T, NORMAL_T, POINT_T, RENDERMAN_TYPES,
                    STRING_T, VECTOR_T, VOID_T, FixedFormat, NamedScalar, Type, in_range, max_value,
                    min_value)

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


SURFACE_GLOBALS = _std(
    StandardParam("P", POINT_T), StandardParam("N", NORMAL_T, writable=True),
    StandardParam("Ng", NORMAL_T), StandardParam("I", VECTOR_T),
    StandardParam("E", POINT_T, uniform=True),
    StandardParam("s", FLOAT_T), StandardParam("t", FLOAT_T),
    StandardParam("u", FLOAT_T), StandardParam("v", FLOAT_T),
    StandardParam("du", FLOAT_T), StandardParam("dv", FLOAT_T),
    StandardParam("dPdu", VECTOR_T), StandardParam("dPdv", VECTOR_T),
    StandardParam("Cs", COLOR_T), StandardParam("Os", COLOR_T),
    StandardParam("Ci", COLOR_T, writable=True), StandardParam("Oi", COLOR_T, writable=True),
    StandardParam("L", VECTOR_T, only_inside="illuminance"),
    StandardParam("Cl", COLOR_T, only_inside="illuminance"),
    StandardParam("Ol", COLOR_T, only_inside="illuminance"),
)

LIGHT_GLOBALS = _std(
    StandardParam("Ps", POINT_T), StandardParam("E", POINT_T, uniform=True),
    StandardParam("L", VECTOR_T, only_inside="illuminate"),
    StandardParam("Cl", COLOR_T, writable=True), StandardParam("Ol", COLOR_T, writable=True),
)

# Functions may be called from either kind; they see both sets.
FUNCTION_GLOBALS = {**LIGHT_GLOBALS, **SURFACE_GLOBALS}

GLOBALS_BY_KIND = {"surface": SURFACE_GLOBALS, "light": LIGHT_GLOBALS, None: FUNCTION_GLOBALS}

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
    kind: str | None                      # "surface", "light" or None (function)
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


def _describe_varying_symbol(symbol: Symbol, span: Span) -> tuple:
    if symbol.kind == "global":
        return (Note(f"'{symbol.name}' is varying: a standard parameter that differs from pixel to pixel", span),)
    if symbol.detail == "varying":
        return (Note(f"'{symbol.name}' is declared varying", span),)
    if symbol.kind == "function_param":
        return (Note(f"'{symbol.name}' is a function parameter without 'uniform', so it is varying", span),)
    notes = [Note(f"'{symbol.name}' is varying", span)]
    notes.extend(symbol.varying_notes[:1])
    return tuple(notes)


class Checker:
    def __init__(self, program: ast.Program, sink: DiagnosticSink):
        self.program = program
        self.sink = sink
        self.functions: dict[str, FunctionSignature] = {}

    # ------------------------------------------------------------------
    def run(self) -> None:
        self.collect_signatures()
        for item in self.program.items:
            if isinstance(item, ast.FunctionDef):
                self.check_body(item, None)
            elif isinstance(item, ast.ShaderDef):
                self.check_body(item, item.kind)
        self.check_call_graph()

    # ------------------------------------------------------------------
    def resolve_typespec(self, spec: ast.TypeSpec, array_size: int | None = None,
                         allow_void: bool = False) -> Type:
        if spec.base == "fixed":
            base = FixedFormat(spec.fixed_size, spec.fixed_exp, spec.signed)
            t = Type(base)
        elif spec.base in RENDERMAN_TYPES:
            t = RENDERMAN_TYPES[spec.base]
        elif spec.base == "float":
            t = FLOAT_T
        elif spec.base == "string":
            t = STRING_T
        elif spec.base == "void":
            if not allow_void:
                self.sink.error("'void' is only allowed as a function result type", spec.span)
                return ERROR_T
            t = VOID_T
        else:
            return ERROR_T
        transform = [a for a in spec.attributes if a != "unit"]
        if len(set(transform)) > 1:
            self.sink.error(f"conflicting transformation attributes: {', '.join(transform)}", spec.span)
        attribute = transform[0] if transform else t.attribute
        if transform and spec.base in RENDERMAN_TYPES and t.attribute and t.attribute != transform[0]:
            self.sink.error(f"'{spec.base}' already means {t.attribute}; it cannot also be {transform[0]}",
                            spec.span)
        unit = "unit" in spec.attributes
        if (transform or unit) and spec.base in ("string", "void"):
            self.sink.error(f"transformation attributes do not apply to '{spec.base}'", spec.span)
            return ERROR_T
        shape = t.shape
        if array_size is not None:
            if spec.base == "void":
                self.sink.error("'void' cannot be an array", spec.span)
                return ERROR_T
            shape = (array_size,) + shape
        if (transform or unit) and not shape:
            self.sink.error(f"transformation attribute '{(transform or ['unit'])[0]}' needs an array "
                            f"type such as 'float v[3]'", spec.span)
            return ERROR_T
        return Type(t.base, shape, attribute, unit, spelled=t.spelled if shape == t.shape else None)

    def collect_signatures(self) -> None:
        for item in self.program.items:
            if not isinstance(item, (ast.FunctionDef, ast.ExternDecl)):
                continue
            if item.name in BUILTINS:
                self.sink.error(f"'{item.name}' is a built-in function and cannot be redefined", item.name_span)
                continue
            if item.name in self.functions:
                previous = self.functions[item.name].node
                self.sink.error(f"function '{item.name}' is already defined", item.name_span,
                                [Note("previous definition is here", previous.name_span)])
                continue
            return_type = self.resolve_typespec(item.return_type, allow_void=True)
            params = []
            for param in item.params:
                ptype = self.resolve_typespec(param.typespec, param.array_size)
                if ptype.is_void:
                    ptype = ERROR_T
                params.append((param.name, ptype, param.typespec.detail, param.typespec.output))
                if param.default is not None:
                    self.sink.error("function parameters cannot have default values", param.default.span)
            signature = FunctionSignature(item.name, "extern" if isinstance(item, ast.ExternDecl) else "function",
                                          return_type, item.return_type.detail == "varying", params, item)
            item.signature = signature
            self.functions[item.name] = signature

    # ------------------------------------------------------------------
    def check_body(self, owner, kind: str | None) -> None:
        inferred: dict = {}
        varying_loops: set = set()
        for _iteration in range(64):
            trial = DiagnosticSink(max_errors=10 ** 6)
            ctx = BodyContext(owner, kind, inferred, varying_loops)
            saved, self.sink = self.sink, trial
            try:
                self._check_owner(owner, ctx)
            finally:
                self.sink = saved
            if not ctx.new_varying and not ctx.new_varying_loops:
                break
            inferred.update(ctx.new_varying)
            varying_loops |= ctx.new_varying_loops
        for diagnostic in trial.diagnostics:
            if diagnostic.severity == "error":
                self.sink.error(diagnostic.message, diagnostic.span, diagnostic.notes)
            else:
                self.sink.warning(diagnostic.message, diagnostic.span, diagnostic.notes)
        owner.globals_used = ctx.globals_used
        if isinstance(owner, ast.FunctionDef) and owner.signature is not None:
            owner.signature.globals_used = ctx.globals_used
            owner.signature.uses_illuminance = ctx.uses_illuminance
            owner.signature.calls = ctx.calls
        owner.calls = ctx.calls

    def _check_owner(self, owner, ctx: BodyContext) -> None:
        ctx.scopes.append({})
        standard = GLOBALS_BY_KIND[ctx.kind]
        if isinstance(owner, ast.ShaderDef):
            for param in owner.params:
                self.declare_shader_param(param, ctx, standard)
            ctx.return_type = VOID_T
        else:
            signature = owner.signature
            if signature is None:   # duplicate or invalid; still check the body for errors
                ctx.return_type = ERROR_T
                params = [(p.name, self.resolve_typespec(p.typespec, p.array_size), p.typespec.detail,
                           p.typespec.output) for p in owner.params]
            else:
                ctx.return_type = signature.return_type
                params = signature.params
            owner.return_value_type = ctx.return_type
            for param, (name, ptype, detail, output) in zip(owner.params, params):
                symbol = Symbol(name, "function_param", ptype, detail == "uniform", param.name_span,
                                detail or "varying", writable=output, output=output)
                symbol.reads = 1   # unused function parameters are not reported
                param.symbol = symbol
                self.declare(symbol, ctx, param.name_span)
        ctx.scopes.append({})
        for statement in owner.body.statements:
            self.check_statement(statement, ctx)
        ctx.scopes.pop()
        if isinstance(owner, ast.FunctionDef) and not is_error(ctx.return_type) \
                and not ctx.return_type.is_void and not ctx.saw_return_value:
            self.sink.error(f"function '{owner.name}' must return a {ctx.return_type.friendly()} value",
                            owner.name_span)
        for symbol in ctx.all_locals:
            if symbol.reads == 0 and not is_error(symbol.type):
                if symbol.writes > 0:
                    self.sink.warning(f"variable '{symbol.name}' is set but never used", symbol.decl_span)
                else:
                    self.sink.warning(f"unused variable '{symbol.name}'", symbol.decl_span)

    def declare_shader_param(self, param: ast.Param, ctx: BodyContext, standard: dict) -> None:
        ptype = self.resolve_typespec(param.typespec, param.array_size)
        if not is_error(ptype) and ptype.is_void:
            ptype = ERROR_T
        detail = param.typespec.detail
        std = standard.get(param.name) if ctx.kind else None
        if std is not None:
            if not is_error(ptype) and (ptype.shape != std.type.shape or
                                        (ptype.is_string != std.type.is_string)):
                self.sink.error(f"standard parameter '{param.name}' must be a {std.type.friendly()} "
                                f"({std.type}), not {ptype.friendly()}", param.span)
            if detail == "uniform" and not std.uniform:
                self.sink.error(f"standard parameter '{param.name}' varies from pixel to pixel; "
                                f"it cannot be declared uniform", param.typespec.span)
            uniform = std.uniform if detail is None else detail == "uniform"
            ctx.globals_used[param.name] = GlobalUse(param.name, ptype, uniform, explicit=True,
                                                     first_use=param.name_span)
        else:
            uniform = detail != "varying"
        if param.default is not None:
            self.check_expr(param.default, ctx, ptype)
            self.check_assignable(param.default, ptype, param.default.span, f"parameter '{param.name}'")
            if uniform and param.default.uniform is False:
                self.sink.error(f"the default value of uniform parameter '{param.name}' is varying",
                                param.default.span, list(param.default.varying_origin or ()))
        symbol = Symbol(param.name, "shader_param", ptype, uniform, param.name_span,
                        detail or ("standard" if std else "uniform"), writable=True,
                        output=param.typespec.output, standard=std)
        symbol.reads = 1
        param.symbol = symbol
        self.declare(symbol, ctx, param.name_span)

    def declare(self, symbol: Symbol, ctx: BodyContext, span: Span) -> None:
        scope = ctx.scopes[-1]
        if symbol.name in scope:
            self.sink.error(f"'{symbol.name}' is already declared in this scope", span,
                            [Note("previous declaration is here", scope[symbol.name].decl_span)])
        scope[symbol.name] = symbol

    def lookup(self, name: str, ctx: BodyContext) -> Symbol | None:
        for scope in reversed(ctx.scopes):
            if name in scope:
                return scope[name]
        return None

    # ------------------------------------------------------------------
    # statements
    def under_varying_control(self, ctx: BodyContext) -> tuple | None:
        if ctx.control:
            return ctx.control[-1]
        return ctx.returned_under_varying

    def check_statement(self, stmt: ast.Stmt, ctx: BodyContext) -> None:
        method = getattr(self, "stmt_" + type(stmt).__name__, None)
        if method is not None:
            method(stmt, ctx)

    def stmt_Block(self, stmt: ast.Block, ctx: BodyContext) -> None:
        ctx.scopes.append({})
        for inner in stmt.statements:
            self.check_statement(inner, ctx)
        ctx.scopes.pop()

    def stmt_Empty(self, stmt, ctx) -> None:
        pass

    def stmt_VarDecl(self, stmt: ast.VarDecl, ctx: BodyContext) -> None:
        spec = stmt.typespec
        if spec.output:
            self.sink.error("'output' applies to parameters, not local variables", spec.span)
        for declarator in stmt.declarators:
            dtype = self.resolve_typespec(spec, declarator.array_size)
            if not is_error(dtype) and dtype.is_void:
                dtype = ERROR_T
            key = id(declarator)
            if spec.detail is not None:
                uniform = spec.detail == "uniform"
                detail = spec.detail
            else:
                uniform = key not in ctx.inferred_varying
                detail = "inferred"
            symbol = Symbol(declarator.name, "local", dtype, uniform, declarator.name_span, detail,
                            decl_key=key)
            if not uniform and detail == "inferred":
                symbol.varying_notes = ctx.inferred_varying[key]
            if declarator.init is not None:
                self.check_expr(declarator.init, ctx, dtype)
                self.check_assignable(declarator.init, dtype, declarator.init.span, f"'{declarator.name}'")
            declarator.symbol = symbol
            if declarator.init is not None:
                self.check_store_uniformity(symbol, declarator.init, declarator.name_span, ctx)
            self.declare(symbol, ctx, declarator.name_span)
            ctx.all_locals.append(symbol)

    def check_store_uniformity(self, symbol: Symbol, value: ast.Expr | None, span: Span,
                               ctx: BodyContext, value_uniform: bool | None = None,
                               value_notes: tuple = ()) -> None:
        """A store of `value` into `symbol`: enforce (or infer) uniformity."""
        if value is not None:
            value_uniform = value.uniform
            value_notes = value.varying_origin or ()
        control = self.under_varying_control(ctx)
        if not symbol.uniform or value_uniform is None:
            return
        if symbol.detail == "inferred":
            if value_uniform is False:
                ctx.new_varying.setdefault(symbol.decl_key, (Note(f"'{symbol.name}' becomes varying here: "
                                                                  f"it is assigned a varying value", span),))
            elif control is not None:
                ctx.new_varying.setdefault(symbol.decl_key, (Note(f"'{symbol.name}' becomes varying here: "
                                                                  f"it is assigned under varying control", span),))
            return
        what = f"uniform {'parameter' if 'param' in symbol.kind else 'variable'} '{symbol.name}'"
        if value_uniform is False:
            self.sink.error(f"cannot assign a varying value to {what}", span,
                            list(value_notes) + [Note(f"'{symbol.name}' is declared here", symbol.decl_span)])
        elif control is not None:
            self.sink.error(f"cannot assign to {what} under varying control flow", span, list(control))

    def stmt_Assign(self, stmt: ast.Assign, ctx: BodyContext) -> None:
        target_type = self.check_expr(stmt.target, ctx, None, as_target=True)
        symbol = self.target_symbol(stmt.target)
        if stmt.op == "=":
            self.check_expr(stmt.value, ctx, target_type)
            self.check_assignable(stmt.value, target_type, stmt.value.span, "the assignment target")
            value_uniform = stmt.value.uniform
            notes = stmt.value.varying_origin or ()
        else:
            self.check_expr(stmt.value, ctx, None)
            operator = stmt.op[0]
            result = self.arithmetic_type(operator, stmt.target, stmt.value, stmt.span, None)
            if not is_error(result) and not is_error(target_type):
                if result.shape != target_type.shape and result.shape:
                    self.sink.error(f"'{stmt.op}' would change the shape of {target_type.friendly()}",
                                    stmt.span)
            value_uniform = stmt.target.uniform and stmt.value.uniform
            notes = stmt.target.varying_origin or stmt.value.varying_origin or ()
        if symbol is not None:
            symbol.writes += 1
            if stmt.op != "=":
                symbol.reads += 1
            self.check_store_uniformity(symbol, None, stmt.target.span, ctx, value_uniform, notes)

    def target_symbol(self, target: ast.Expr) -> Symbol | None:
        while isinstance(target, ast.Index):
            target = target.base
        if isinstance(target, ast.Name):
            return target.symbol
        return None

    def stmt_ExprStmt(self, stmt: ast.ExprStmt, ctx: BodyContext) -> None:
        self.check_expr(stmt.expr, ctx, None)
        if not isinstance(stmt.expr, ast.Call):
            self.sink.warning("this expression has no effect", stmt.expr.span)

    def check_condition(self, condition: ast.Expr, ctx: BodyContext, what: str) -> tuple | None:
        t = self.check_expr(condition, ctx, None)
        if not is_error(t) and not (t.is_bool or (t.is_numeric and not t.shape)):
            self.sink.error(f"{what} condition must be a comparison or a number, not {t.friendly()}",
                            condition.span)
        if condition.uniform is False:
            origin = list(condition.varying_origin or ())
            return tuple([Note(f"this {what} condition is varying", condition.span)] + origin[:2])
        return None

    def stmt_If(self, stmt: ast.If, ctx: BodyContext) -> None:
        notes = self.check_condition(stmt.condition, ctx, "'if'")
        stmt.varying_control = notes is not None
        if notes is not None:
            ctx.control.append(notes)
        self.check_scoped(stmt.then_branch, ctx)
        if stmt.else_branch is not None:
            self.check_scoped(stmt.else_branch, ctx)
        if notes is not None:
            ctx.control.pop()

    def check_scoped(self, stmt: ast.Stmt, ctx: BodyContext) -> None:
        ctx.scopes.append({})
        self.check_statement(stmt, ctx)
        ctx.scopes.pop()

    def loop_control(self, loop, notes, ctx) -> tuple | None:
        if notes is None and id(loop) in ctx.varying_loops:
            notes = (Note("this loop is varying: it has a 'break' or 'continue' under varying control",
                          loop.span),)
        return notes

    def stmt_While(self, stmt: ast.While, ctx: BodyContext) -> None:
        notes = self.loop_control(stmt, self.check_condition(stmt.condition, ctx, "'while'"), ctx)
        stmt.varying_control = notes is not None
        self.check_loop_body(stmt, stmt.body, notes, ctx)

    def check_loop_body(self, loop, body, notes, ctx) -> None:
        if notes is not None:
            ctx.control.append(notes)
        ctx.loops.append(loop)
        self.check_scoped(body, ctx)
        ctx.loops.pop()
        if notes is not None:
            ctx.control.pop()

    def stmt_For(self, stmt: ast.For, ctx: BodyContext) -> None:
        ctx.scopes.append({})
        if stmt.init is not None:
            self.check_statement(stmt.init, ctx)
        notes = None
        if stmt.condition is not None:
            notes = self.check_condition(stmt.condition, ctx, "'for'")
        notes = self.loop_control(stmt, notes, ctx)
        stmt.varying_control = notes is not None
        if notes is not None:
            ctx.control.append(notes)
        ctx.loops.append(stmt)
        self.check_scoped(stmt.body, ctx)
        if stmt.step is not None:
            self.check_statement(stmt.step, ctx)
        ctx.loops.pop()
        if notes is not None:
            ctx.control.pop()
        ctx.scopes.pop()

    def stmt_Break(self, stmt, ctx: BodyContext) -> None:
        self.check_loop_exit(stmt, "break", ctx)

    def stmt_Continue(self, stmt, ctx: BodyContext) -> None:
        self.check_loop_exit(stmt, "continue", ctx)

    def check_loop_exit(self, stmt, word: str, ctx: BodyContext) -> None:
        if not ctx.loops:
            self.sink.error(f"'{word}' outside a loop", stmt.span)
            return
        if stmt.levels > len(ctx.loops):
            self.sink.error(f"'{word} {stmt.levels}' but only {len(ctx.loops)} enclosing loop(s)", stmt.span)
            return
        if self.under_varying_control(ctx) is not None:
            for loop in ctx.loops[-stmt.levels:]:
                if id(loop) not in ctx.varying_loops:
                    ctx.new_varying_loops.add(id(loop))

    def stmt_Return(self, stmt: ast.Return, ctx: BodyContext) -> None:
        rtype = ctx.return_type
        ctx.saw_return_value = True   # a bare return in a non-void function is reported below
        if stmt.value is not None:
            self.check_expr(stmt.value, ctx, rtype)
            if isinstance(ctx.owner, ast.ShaderDef):
                self.sink.error("a shader cannot return a value", stmt.value.span)
            elif rtype is not None and not is_error(rtype) and rtype.is_void:
                self.sink.error("a void function cannot return a value", stmt.value.span)
            elif rtype is not None:
                self.check_assignable(stmt.value, rtype, stmt.value.span, "the function result")
                signature = getattr(ctx.owner, "signature", None)
                if signature is not None and ctx.owner.return_type.detail == "uniform" \
                        and stmt.value.uniform is False:
                    self.sink.error("this function is declared to return a uniform value, but this value "
                                    "is varying", stmt.value.span, list(stmt.value.varying_origin or ()))
        elif rtype is not None and not is_error(rtype) and not rtype.is_void \
                and not isinstance(ctx.owner, ast.ShaderDef):
            self.sink.error(f"this function must return a {rtype.friendly()} value", stmt.span)
        control = self.under_varying_control(ctx)
        if control is not None and ctx.returned_under_varying is None:
            ctx.returned_under_varying = (Note("code after this return runs under varying control",
                                               stmt.span),) + tuple(control)

    def check_light_geometry(self, stmt, ctx: BodyContext, position, axis, angle) -> None:
        if position is not None:
            t = self.check_expr(position, ctx, POINT_T)
            if not is_error(t) and not t.is_triple:
                self.sink.error(f"the position must be a point, not {t.friendly()}", position.span)
        if axis is not None:
            t = self.check_expr(axis, ctx, VECTOR_T)
            if not is_error(t) and not t.is_triple:
                self.sink.error(f"the axis must be a vector, not {t.friendly()}", axis.span)
        if angle is not None:
            t = self.check_expr(angle, ctx, FLOAT_T)
            if not is_error(t) and not (t.is_numeric and not t.shape):
                self.sink.error(f"the angle must be a float, not {t.friendly()}", angle.span)

    def stmt_Illuminance(self, stmt: ast.Illuminance, ctx: BodyContext) -> None:
        if ctx.kind == "light":
            self.sink.error("'illuminance' is only allowed in surface shaders (lights use "
                            "'illuminate' or 'solar')", stmt.span)
        if "illuminance" in ctx.inside:
            self.sink.error("'illuminance' statements cannot be nested", stmt.span)
        ctx.uses_illuminance = True
        if stmt.category is not None:
            self.check_expr(stmt.category, ctx, STRING_T)
        self.check_light_geometry(stmt, ctx, stmt.position, stmt.axis, stmt.angle)
        self.check_light_body(stmt, "illuminance", ctx)

    def check_light_body(self, stmt, word: str, ctx: BodyContext, inside: str | None = None) -> None:
        notes = (Note(f"the body of '{word}' runs once per light, masked per pixel", stmt.span),)
        ctx.control.append(notes)
        ctx.inside.append(inside or word)
        saved_loops, ctx.loops = ctx.loops, []
        self.check_scoped(stmt.body, ctx)
        ctx.loops = saved_loops
        ctx.inside.pop()
        ctx.control.pop()

    def check_light_statement(self, stmt, word: str, ctx: BodyContext) -> None:
        if ctx.kind == "surface":
            self.sink.error(f"'{word}' is only allowed in light shaders (surfaces use 'illuminance')",
                            stmt.span)
        elif ctx.kind is None:
            self.sink.error(f"'{word}' is only allowed in light shaders, not in functions", stmt.span)
        if "illuminate" in ctx.inside:
            self.sink.error("'illuminate' and 'solar' statements cannot be nested", stmt.span)

    def stmt_Illuminate(self, stmt: ast.Illuminate, ctx: BodyContext) -> None:
        self.check_light_statement(stmt, "illuminate", ctx)
        self.check_light_geometry(stmt, ctx, stmt.position, stmt.axis, stmt.angle)
        self.check_light_body(stmt, "illuminate", ctx)

    def stmt_Solar(self, stmt: ast.Solar, ctx: BodyContext) -> None:
        self.check_light_statement(stmt, "solar", ctx)
        self.check_light_geometry(stmt, ctx, None, stmt.axis, stmt.angle)
        # solar bodies see L exactly like illuminate bodies
        self.check_light_body(stmt, "solar", ctx, inside="illuminate")

    # ------------------------------------------------------------------
    # assignability
    def check_assignable(self, value: ast.Expr, target: Type, span: Span, what: str) -> bool:
        source = value.type
        if is_error(source) or is_error(target):
            return True
        if target.is_string or source.is_string:
            if target.is_string and source.is_string:
                return True
            self.sink.error(f"cannot use {source.friendly()} as {what}, which is {target.friendly()}", span)
            return False
        if source.is_bool:
            self.sink.error("a comparison result cannot be stored or passed; write (condition) ? 1 : 0",
                            span)
            return False
        if source.is_void:
            self.sink.error("this call returns no value (void)", span)
            return False
        if not source.is_numeric or not target.is_numeric:
            self.sink.error(f"cannot use {source.friendly()} as {what}, which is {target.friendly()}", span)
            return False
        if source.shape and source.shape != target.shape:
            self.sink.error(f"cannot use {source.friendly()} as {what}, which is {target.friendly()}: "
                            f"the array shapes differ", span)
            return False
        if source.attribute and target.attribute and source.attribute != target.attribute \
                and {source.attribute, target.attribute} != {"transform_as_vector", "transform_as_normal"}:
            # vector <-> normal is allowed silently, as in RenderMan; points and
            # texture coordinates mixed with directions deserve a warning.
            self.sink.warning(f"a {source.attribute} value is used as {what}, which is {target.attribute}; "
                              f"it will be transformed as {target.attribute.replace('transform_as_', 'a ')}",
                              span)
        if target.is_fixed:
            self.check_fixed_constants(value, target.base)
        return True

    def check_fixed_constants(self, value: ast.Expr, fmt: FixedFormat) -> None:
        constant = literal_value(value)
        if constant is not None:
            if not in_range(fmt, constant):
                self.sink.error(f"constant {format_number(constant)} does not fit {fmt} "
                                f"(range {format_number(min_value(fmt))} to "
                                f"{format_number(max_value(fmt))})",
                                value.span)
            return
        if isinstance(value, ast.ArrayLit):
            for element in value.elements:
                self.check_fixed_constants(element, fmt)
        elif isinstance(value, ast.Constructor):
            for element in value.args:
                self.check_fixed_constants(element, fmt)

    # ------------------------------------------------------------------
    # expressions
    def check_expr(self, expr: ast.Expr, ctx: BodyContext, expected: Type | None,
                   as_target: bool = False) -> Type:
        method = getattr(self, "expr_" + type(expr).__name__)
        # Bodies are re-checked until uniformity inference settles: start fresh.
        expr.uniform = None
        expr.varying_origin = None
        expr.value_range = None
        expr.fixed_bottom_up = None
        if isinstance(expr, (ast.Name, ast.Index)):
            t = method(expr, ctx, expected, as_target)
        else:
            t = method(expr, ctx, expected)
        expr.type = t
        if expr.uniform is None:
            expr.uniform = True
        if t is not None and t.is_fixed and expr.fixed_bottom_up is None:
            self.set_width(expr, widths.info_for_format(t.base))
        return t

    def set_uniformity(self, expr: ast.Expr, parts: list[ast.Expr], extra_varying: tuple | None = None) -> None:
        for part in parts:
            if part is not None and part.uniform is False:
                expr.uniform = False
                expr.varying_origin = part.varying_origin
                return
        if extra_varying is not None:
            expr.uniform = False
            expr.varying_origin = extra_varying
            return
        expr.uniform = True

    def expr_ErrorExpr(self, expr, ctx, expected) -> Type:
        return ERROR_T

    def expr_NumberLit(self, expr: ast.NumberLit, ctx, expected) -> Type:
        return FLOAT_T

    def expr_StringLit(self, expr, ctx, expected) -> Type:
        return STRING_T

    def expr_Name(self, expr: ast.Name, ctx: BodyContext, expected, as_target: bool) -> Type:
        symbol = self.lookup(expr.name, ctx)
        if symbol is None:
            symbol = self.standard_symbol(expr, ctx, as_target)
            if symbol is None:
                return ERROR_T
        expr.symbol = symbol
        if as_target:
            if not symbol.writable:
                if symbol.kind == "global":
                    self.sink.error(f"cannot assign to '{symbol.name}': it is a read-only standard parameter",
                                    expr.span)
                elif symbol.kind == "constant":
                    self.sink.error(f"cannot assign to the constant '{symbol.name}'", expr.span)
                else:
                    self.sink.error(f"cannot assign to parameter '{symbol.name}'; declare it 'output' "
                                    f"to return a value through it", expr.span)
        else:
            symbol.reads += 1
        if symbol.kind == "global":
            use = ctx.globals_used.get(symbol.name)
            if use is None:
                use = ctx.globals_used[symbol.name] = GlobalUse(symbol.name, symbol.type, symbol.uniform,
                                                                first_use=expr.span)
            if as_target:
                use.written = True
            else:
                use.read = True
        elif symbol.kind == "shader_param" and symbol.name in ctx.globals_used:
            use = ctx.globals_used[symbol.name]
            if as_target:
                use.written = True
            else:
                use.read = True
        if symbol.uniform:
            expr.uniform = True
        else:
            expr.uniform = False
            expr.varying_origin = _describe_varying_symbol(symbol, expr.span)
        return symbol.type

    def standard_symbol(self, expr: ast.Name, ctx: BodyContext, as_target: bool) -> Symbol | None:
        name = expr.name
        if name in CONSTANTS:
            return Symbol(name, "constant", FLOAT_T, True, None, "uniform", writable=False,
                          constant=CONSTANTS[name])
        table = GLOBALS_BY_KIND[ctx.kind]
        std = table.get(name)
        if std is None:
            other = SURFACE_GLOBALS.get(name) or LIGHT_GLOBALS.get(name)
            if other is not None:
                self.sink.error(f"'{name}' is not available in {ctx.kind} shaders", expr.span)
            elif name in self.functions or name in BUILTINS:
                self.sink.error(f"'{name}' is a function; call it as {name}(...)", expr.span)
            else:
                self.sink.error(f"undefined name '{name}'", expr.span)
            return None
        if std.only_inside and ctx.kind is not None and std.only_inside not in ctx.inside \
                and not (std.only_inside == "illuminance" and ctx.kind is None):
            where = "an illuminance statement" if std.only_inside == "illuminance" else \
                "an illuminate or solar statement"
            self.sink.error(f"'{name}' is only defined inside {where}", expr.span)
            return None
        writable = std.writable
        if ctx.kind is None and name in ("Cl", "Ol"):
            writable = True
        symbol = Symbol(name, "global", std.type, std.uniform, None, "standard", writable=writable,
                        standard=std)
        # Standard parameters are shared: cache in the outermost scope.
        ctx.scopes[0][name] = symbol
        return symbol

    def expr_Unary(self, expr: ast.Unary, ctx: BodyContext, expected) -> Type:
        t = self.check_expr(expr.operand, ctx, expected if expr.op != "!" else None)
        self.set_uniformity(expr, [expr.operand])
        if is_error(t):
            return ERROR_T
        if expr.op == "!":
            if not (t.is_bool or (t.is_numeric and not t.shape)):
                self.sink.error(f"'!' needs a comparison or a number, not {t.friendly()}", expr.span)
                return ERROR_T
            return BOOL_T
        if not t.is_numeric:
            self.sink.error(f"'{expr.op}' needs a number, not {t.friendly()}", expr.span)
            return ERROR_T
        if t.is_fixed:
            operand_info = fixed_info(expr.operand)
            info = widths.neg_info(operand_info) if expr.op == "-" else operand_info
            self.set_width(expr, info)
            return Type(info.format, t.shape, t.attribute)
        return Type(t.base, t.shape, t.attribute)

    def expr_Binary(self, expr: ast.Binary, ctx: BodyContext, expected) -> Type:
        op = expr.op
        numeric_expected = expected if op in "+-*/%" and expected is not None else None
        left = self.check_expr(expr.left, ctx, numeric_expected)
        right = self.check_expr(expr.right, ctx, numeric_expected)
        self.set_uniformity(expr, [expr.left, expr.right])
        if is_error(left) or is_error(right):
            return ERROR_T
        if op in ("&&", "||"):
            for side, t in ((expr.left, left), (expr.right, right)):
                if not (t.is_bool or (t.is_numeric and not t.shape)):
                    self.sink.error(f"'{op}' needs comparisons or numbers, not {t.friendly()}", side.span)
                    return ERROR_T
            return BOOL_T
        if op in ("<", ">", "<=", ">="):
            for side, t in ((expr.left, left), (expr.right, right)):
                if not (t.is_numeric and not t.shape):
                    self.sink.error(f"'{op}' compares numbers, not {t.friendly()}", side.span)
                    return ERROR_T
            self.retype_literals(expr.left, expr.right)
            return BOOL_T
        if op in ("==", "!="):
            if left.is_string and right.is_string:
                return BOOL_T
            if left.is_numeric and right.is_numeric and (left.shape == right.shape or not right.shape
                                                         or not left.shape):
                self.retype_literals(expr.left, expr.right)
                return BOOL_T
            self.sink.error(f"cannot compare {left.friendly()} with {right.friendly()}", expr.span)
            return ERROR_T
        if op in (".", "^"):
            for side, t in ((expr.left, left), (expr.right, right)):
                if not t.is_triple:
                    name = "dot product" if op == "." else "cross product"
                    self.sink.error(f"the {name} '{op}' needs two 3-element vectors, not {t.friendly()}",
                                    side.span)
                    return ERROR_T
            if op == ".":
                return FLOAT_T
            return VECTOR_T
        return self.arithmetic_type(op, expr.left, expr.right, expr.span, expr)

    def retype_literals(self, left: ast.Expr, right: ast.Expr) -> None:
        """A literal meeting a fixed operand becomes a fixed constant of its own smallest format."""
        for lit, other in ((left, right), (right, left)):
            if other.type is not None and other.type.is_fixed and not lit.type.is_fixed \
                    and literal_value(lit) is not None:
                self.make_fixed_literal(lit)

    def make_fixed_literal(self, lit: ast.Expr) -> None:
        value = literal_value(lit)
        info = widths.info_for_literal(value)
        if info is None:
            info = widths.rounded_literal_info(value)
            self.sink.warning(f"constant {lit.span.text} has no exact fixed-point form; it is rounded "
                              f"to {format_number(info.lo)} ({info.name})", lit.span)
        self.set_fixed(lit, info, ())
        if isinstance(lit, ast.Unary):   # -literal: annotate the inner literal too
            inner_info = widths.info_for_literal(literal_value(lit.operand)) or \
                widths.rounded_literal_info(literal_value(lit.operand))
            self.set_fixed(lit.operand, inner_info, ())

    def set_fixed(self, expr: ast.Expr, info, shape) -> None:
        expr.type = Type(info.format, tuple(shape))
        self.set_width(expr, info)

    @staticmethod
    def set_width(expr: ast.Expr, info: widths.FixedInfo) -> None:
        """Record a fixed-point expression's bottom-up width (and its range)."""
        expr.fixed_bottom_up = info
        expr.value_range = (info.lo, info.hi)

    def arithmetic_type(self, op: str, left_expr: ast.Expr, right_expr: ast.Expr, span: Span,
                        expr: ast.Expr | None) -> Type:
        left, right = left_expr.type, right_expr.type
        if is_error(left) or is_error(right):
            return ERROR_T
        for side, t in ((left_expr, left), (right_expr, right)):
            if not t.is_numeric:
                self.sink.error(f"'{op}' needs numbers, not {t.friendly()}", side.span)
                return ERROR_T
        if left.shape and right.shape and left.shape != right.shape:
            self.sink.error(f"'{op}' on arrays of different shapes: {left.friendly()} and {right.friendly()}",
                            span)
            return ERROR_T
        shape = left.shape or right.shape
        attribute = combine_attributes(op, left, right)
        if expr is not None:
            self.retype_literals(left_expr, right_expr)
            left, right = left_expr.type, right_expr.type
        if left.is_fixed and right.is_fixed:
            info = widths.binary_info(op, fixed_info(left_expr), fixed_info(right_expr))
            if expr is not None:
                self.set_width(expr, info)
            return Type(info.format, shape, attribute)
        return Type(FLOAT, shape, attribute)

    def expr_Conditional(self, expr: ast.Conditional, ctx: BodyContext, expected) -> Type:
        self.check_condition(expr.condition, ctx, "'?:'")
        a = self.check_expr(expr.if_true, ctx, expected)
        b = self.check_expr(expr.if_false, ctx, expected)
        self.set_uniformity(expr, [expr.condition, expr.if_true, expr.if_false])
        if is_error(a) or is_error(b):
            return ERROR_T
        if a.is_string and b.is_string:
            return STRING_T
        if not (a.is_numeric and b.is_numeric) or (a.shape and b.shape and a.shape != b.shape):
            self.sink.error(f"the branches of '?:' have incompatible types {a.friendly()} and "
                            f"{b.friendly()}", expr.span)
            return ERROR_T
        self.retype_literals(expr.if_true, expr.if_false)
        a, b = expr.if_true.type, expr.if_false.type
        shape = a.shape or b.shape
        attribute = a.attribute if a.attribute == b.attribute else (a.attribute or b.attribute
                                                                    if not (a.attribute and b.attribute) else None)
        if a.is_fixed and b.is_fixed:
            info = widths.union_info(fixed_info(expr.if_true), fixed_info(expr.if_false))
            self.set_width(expr, info)
            return Type(info.format, shape, attribute)
        return Type(FLOAT, shape, attribute)

    def expr_Index(self, expr: ast.Index, ctx: BodyContext, expected, as_target: bool) -> Type:
        base = self.check_expr(expr.base, ctx, None, as_target=as_target)
        index = self.check_expr(expr.index, ctx, None)
        self.set_uniformity(expr, [expr.base, expr.index])
        if is_error(base) or is_error(index):
            return ERROR_T
        if not base.shape:
            self.sink.error(f"cannot index {base.friendly()}: it is not an array", expr.base.span)
            return ERROR_T
        if not (index.is_numeric and not index.shape):
            self.sink.error(f"an array index must be a number, not {index.friendly()}", expr.index.span)
            return ERROR_T
        constant = literal_value(expr.index)
        if constant is not None:
            if constant.denominator != 1 or not 0 <= constant < base.shape[0]:
                self.sink.error(f"index {format_number(constant)} is out of range for {base.friendly()} "
                                f"(0 to {base.shape[0] - 1})", expr.index.span)
        return base.element()

    def expr_ArrayLit(self, expr: ast.ArrayLit, ctx: BodyContext, expected) -> Type:
        element_expected = expected.element() if expected is not None and expected.shape else None
        types = [self.check_expr(e, ctx, element_expected) for e in expr.elements]
        self.set_uniformity(expr, expr.elements)
        if any(is_error(t) for t in types):
            return ERROR_T
        if not types:
            self.sink.error("an array literal needs at least one element", expr.span)
            return ERROR_T
        first = types[0]
        for element, t in zip(expr.elements, types):
            if t.is_string or t.is_bool or t.is_void:
                self.sink.error(f"array elements must be numbers, not {t.friendly()}", element.span)
                return ERROR_T
            if t.shape != first.shape:
                self.sink.error("array literal elements must all have the same shape", element.span)
                return ERROR_T
        attribute = expected.attribute if expected is not None and expected.shape and \
            expected.shape == (len(types),) + first.shape else None
        return Type(FLOAT, (len(types),) + first.shape, attribute)

    def resolve_constructor_type(self, spec: ast.TypeSpec) -> Type:
        if spec.base in ("string", "void"):
            self.sink.error(f"'{spec.base}' cannot be used as a constructor or cast", spec.span)
            return ERROR_T
        return self.resolve_typespec(spec) if spec.attributes == () or spec.base in RENDERMAN_TYPES \
            else self.resolve_typespec(spec, 3 if spec.base in ("float", "fixed") else None)

    def expr_Constructor(self, expr: ast.Constructor, ctx: BodyContext, expected) -> Type:
        target = self.resolve_constructor_type(expr.typespec)
        element = target.scalar() if not is_error(target) else None
        types = [self.check_expr(a, ctx, element) for a in expr.args]
        self.set_uniformity(expr, expr.args)
        if is_error(target) or any(is_error(t) for t in types):
            return ERROR_T
        self.check_space(expr, target)
        if len(types) == 1:
            self.check_assignable(expr.args[0], target, expr.args[0].span, f"a {target.friendly()}")
            return target
        if target.shape and len(types) == target.shape[0] and len(target.shape) == 1:
            for arg, t in zip(expr.args, types):
                if not (t.is_numeric and not t.shape):
                    self.sink.error(f"each component of {target.friendly()}(...) must be a number, "
                                    f"not {t.friendly()}", arg.span)
                    return ERROR_T
                if target.is_fixed:
                    self.check_fixed_constants(arg, target.base)
            return target
        expected_count = f"1 or {target.shape[0]}" if target.shape else "1"
        self.sink.error(f"{target.friendly()}(...) takes {expected_count} value(s), not {len(types)}", expr.span)
        return ERROR_T

    def check_space(self, expr, target: Type) -> None:
        if expr.space is not None and not target.shape:
            self.sink.error(f"a coordinate space name only applies to color, point, vector and normal",
                            expr.span)

    def expr_Cast(self, expr: ast.Cast, ctx: BodyContext, expected) -> Type:
        target = self.resolve_constructor_type(expr.typespec)
        t = self.check_expr(expr.operand, ctx, None if is_error(target) else target)
        self.set_uniformity(expr, [expr.operand])
        if is_error(target) or is_error(t):
            return ERROR_T
        self.check_space(expr, target)
        self.check_assignable(expr.operand, target, expr.operand.span, f"a {target.friendly()}")
        return target

    # ------------------------------------------------------------------
    # calls
    def expr_Call(self, expr: ast.Call, ctx: BodyContext, expected) -> Type:
        signature = self.functions.get(expr.name)
        if signature is not None:
            return self.check_user_call(expr, signature, ctx)
        builtin = BUILTINS.get(expr.name)
        if builtin is None:
            for arg in expr.args:
                self.check_expr(arg, ctx, None)
            self.set_uniformity(expr, expr.args)
            if self.lookup(expr.name, ctx) is not None:
                self.sink.error(f"'{expr.name}' is a variable, not a function", expr.name_span)
            else:
                self.sink.error(f"undefined function '{expr.name}'; declare external functions with "
                                f"'extern'", expr.name_span)
            return ERROR_T
        return self.check_builtin_call(expr, builtin, ctx, expected)

    def check_user_call(self, expr: ast.Call, signature: FunctionSignature, ctx: BodyContext) -> Type:
        expr.callee = signature
        params = signature.params
        arg_types = []
        for i, arg in enumerate(expr.args):
            param_type = params[i][1] if i < len(params) else None
            output = params[i][3] if i < len(params) else False
            arg_types.append(self.check_expr(arg, ctx, param_type, as_target=False))
            if output and isinstance(arg, (ast.Name, ast.Index)):
                target_symbol = self.target_symbol(arg)
                if target_symbol is not None:
                    target_symbol.writes += 1
        expr.param_types = [p[1] for p in params]
        ctx.calls.append((signature.name, expr.name_span))
        if len(expr.args) != len(params):
            self.sink.error(f"'{signature.name}' expects {len(params)} argument(s), got {len(expr.args)}",
                            expr.span, [Note(f"'{signature.name}' is declared here", signature.node.name_span)])
            self.set_uniformity(expr, expr.args)
            return signature.return_type
        for arg, (pname, ptype, detail, output) in zip(expr.args, params):
            self.check_assignable(arg, ptype, arg.span, f"argument '{pname}' of '{signature.name}'")
            if detail == "uniform" and arg.uniform is False:
                self.sink.error(f"argument '{pname}' of '{signature.name}' must be uniform, but this value "
                                f"is varying", arg.span, list(arg.varying_origin or ()))
            if output:
                if not isinstance(arg, (ast.Name, ast.Index)):
                    self.sink.error(f"argument '{pname}' of '{signature.name}' is an output; pass a variable",
                                    arg.span)
                else:
                    symbol = self.target_symbol(arg)
                    if symbol is not None and not symbol.writable:
                        self.sink.error(f"cannot pass read-only '{symbol.name}' as output argument '{pname}'",
                                        arg.span)
        extra = None
        varying_globals = [use for use in signature.globals_used.values() if not use.uniform]
        if signature.return_varying:
            extra = (Note(f"'{signature.name}' is declared to return a varying value",
                          signature.node.name_span),)
        elif varying_globals:
            extra = (Note(f"'{signature.name}' reads the varying standard parameter "
                          f"'{varying_globals[0].name}'", expr.name_span),)
        self.set_uniformity(expr, expr.args, extra)
        for arg, (pname, ptype, detail, output) in zip(expr.args, params):
            if output and isinstance(arg, (ast.Name, ast.Index)):
                symbol = self.target_symbol(arg)
                if symbol is not None:
                    self.check_store_uniformity(symbol, None, arg.span, ctx, expr.uniform,
                                                expr.varying_origin or ())
        if signature.uses_illuminance and ctx.kind == "light":
            self.sink.error(f"'{signature.name}' contains an illuminance statement and cannot be "
                            f"called from a light shader", expr.name_span)
        else:
            for name, use in signature.globals_used.items():
                self.record_implicit_global(ctx, name, expr.name_span, via=signature.name, template=use)
        if signature.uses_illuminance:
            ctx.uses_illuminance = True
        rt = signature.return_type
        if rt.is_fixed and not is_error(rt):
            self.set_width(expr, widths.info_for_format(rt.base))
        return rt

    def record_implicit_global(self, ctx: BodyContext, name: str, span: Span, via: str,
                               template: GlobalUse | None = None) -> None:
        table = GLOBALS_BY_KIND[ctx.kind]
        std = table.get(name) or FUNCTION_GLOBALS.get(name)
        if std is None:
            return
        if ctx.kind is not None and name not in table:
            self.sink.error(f"'{via}' uses the standard parameter '{name}', which {ctx.kind} shaders "
                            f"do not have", span)
            return
        use = ctx.globals_used.get(name)
        if use is None:
            use = ctx.globals_used[name] = GlobalUse(name, std.type, std.uniform, first_use=span, via=via)
        use.read = use.read or template is None or template.read
        if template is not None and template.written:
            use.written = True

    def check_builtin_call(self, expr: ast.Call, builtin: Builtin, ctx: BodyContext, expected) -> Type:
        expr.callee = builtin
        types = [self.check_expr(arg, ctx, None) for arg in expr.args]
        extra = None
        if builtin.always_varying:
            extra = (Note(f"'{builtin.name}()' is varying: its result differs from pixel to pixel", expr.span),)
        self.set_uniformity(expr, expr.args, extra)
        implicit = builtin.implicit_globals
        if builtin.surface_only:
            if ctx.kind == "light":
                self.sink.error(f"'{builtin.name}' sums over the lights and is only available in surface "
                                f"shaders", expr.name_span)
                implicit = ()
            ctx.uses_illuminance = True
        if builtin.name == "texture" and len(expr.args) != 1:
            implicit = ()
        for name in implicit:
            self.record_implicit_global(ctx, name, expr.name_span, via=builtin.name)
        if any(is_error(t) for t in types):
            return ERROR_T
        for overload in builtin.overloads:
            result = self.match_overload(expr, builtin, overload, types, expected)
            if result is not None:
                return result
        shown = ", ".join(t.friendly() for t in types)
        self.sink.error(f"no version of '{builtin.name}' takes ({shown}); it takes "
                        f"{builtin.describe_overloads()}", expr.span)
        return ERROR_T

    def match_overload(self, expr: ast.Call, builtin: Builtin, overload: Overload, types: list[Type],
                       expected: Type | None) -> Type | None:
        kinds = list(overload.params)
        if overload.variadic and len(types) > len(kinds):
            kinds += [kinds[-1]] * (len(types) - len(kinds))
        if len(kinds) != len(types):
            return None
        generic: list[int] = []
        for i, (kind, t) in enumerate(zip(kinds, types)):
            if kind == "float":
                if not (t.is_numeric and not t.shape):
                    return None
            elif kind == "num":
                if not t.is_numeric:
                    return None
                generic.append(i)
            elif kind == "triple":
                if not t.is_triple:
                    return None
            elif kind == "string":
                if not t.is_string:
                    return None
        shape = ()
        for i in generic:
            if types[i].shape:
                if shape and types[i].shape != shape:
                    return None
                shape = types[i].shape
        result = overload.result
        if result == "float":
            return FLOAT_T
        if result in RENDERMAN_TYPES:
            return RENDERMAN_TYPES[result]
        if result == "arg0":
            return Type(FLOAT, types[0].shape, types[0].attribute)
        if result == "unit_arg0":
            return Type(FLOAT, types[0].shape, types[0].attribute, True)
        if result == "context":
            if expected is not None and not is_error(expected) and expected.is_triple:
                return Type(FLOAT, (3,), expected.attribute)
            return FLOAT_T
        attribute = next((types[i].attribute for i in generic if types[i].attribute), None)
        if result == "same" and builtin.keeps_fixed and generic and all(types[i].is_fixed or
                                                                        literal_value(expr.args[i]) is not None
                                                                        for i in generic) \
                and any(types[i].is_fixed for i in generic):
            for i in generic:
                if not types[i].is_fixed:
                    self.make_fixed_literal(expr.args[i])
            info = widths.builtin_info(builtin.name, [fixed_info(expr.args[i]) for i in generic])
            self.set_width(expr, info)
            return Type(info.format, shape, attribute)
        return Type(FLOAT, shape, attribute)

    # ------------------------------------------------------------------
    def check_call_graph(self) -> None:
        """Reject recursion (pixel memory is allocated statically) and close globals_used over calls."""
        graph = {name: [callee for callee, _ in getattr(sig.node, "calls", [])]
                 for name, sig in self.functions.items() if sig.kind == "function"}
        state: dict[str, int] = {}
        reported = False

        def visit(name: str) -> None:
            nonlocal reported
            stack = [(name, iter(graph.get(name, [])))]
            state[name] = 1
            while stack:
                current, children = stack[-1]
                child = next(children, None)
                if child is None:
                    state[current] = 2
                    stack.pop()
                    continue
                if child not in graph:
                    continue
                if state.get(child) == 1 and not reported:
                    reported = True
                    node = self.functions[child].node
                    self.sink.error(f"function '{child}' is recursive; pfman allocates pixel memory "
                                    f"statically and does not allow recursion", node.name_span)
                elif state.get(child) is None:
                    state[child] = 1
                    stack.append((child, iter(graph.get(child, []))))

        for name in graph:
            if name not in state:
                visit(name)
        # Transitive closure of globals through calls (a function may call one defined later).
        for item in self.program.items:
            if not isinstance(item, (ast.ShaderDef, ast.FunctionDef)):
                continue
            seen = set()
            pending = [callee for callee, _ in getattr(item, "calls", [])]
            while pending:
                callee = pending.pop()
                if callee in seen or callee not in self.functions:
                    continue
                seen.add(callee)
                signature = self.functions[callee]
                for gname, use in signature.globals_used.items():
                    if gname not in item.globals_used:
                        item.globals_used[gname] = GlobalUse(gname, use.type, use.uniform, use.read,
                                                             use.written, False, use.first_use, callee)
                pending.extend(c for c, _ in getattr(signature.node, "calls", []))


# ---------------------------------------------------------------------------
def combine_attributes(op: str, left: Type, right: Type) -> str | None:
    """The transformation attribute of `left op right` (componentwise arithmetic).

    point - point -> vector; point +/- vector (or normal) -> point;
    equal attributes are kept; an attribute meets no attribute -> kept;
    otherwise (e.g. vector * normal) none.
    """
    a, b = left.attribute if left.shape else None, right.attribute if right.shape else None
    point = "transform_as_point"
    if op == "-" and a == point and b == point:
        return "transform_as_vector"
    if op in "+-" and (a == point) != (b == point) and (a == point or b == point):
        return point if (a or b) else None
    if a == b:
        return a
    if a is None or b is None:
        return a or b
    return None


def literal_value(expr: ast.Expr) -> Fraction | None:
    """The value of a numeric literal, a negated literal or PI; None otherwise."""
    if isinstance(expr, ast.NumberLit):
        return expr.value
    if isinstance(expr, ast.Unary) and expr.op in "-+":
        inner = literal_value(expr.operand)
        if inner is not None:
            return -inner if expr.op == "-" else inner
    return None


def fixed_info(expr: ast.Expr) -> widths.FixedInfo:
    """The bottom-up width of a checked fixed-point expression (see set_width)."""
    if expr.fixed_bottom_up is not None:
        return expr.fixed_bottom_up
    return widths.info_for_format(expr.type.base)


def format_number(value: Fraction) -> str:
    if value.denominator == 1:
        return str(value.numerator)
    as_float = float(value)
    text = repr(as_float)
    if Fraction(as_float) == value:
        return text
    return f"{value.numerator}/{value.denominator}"


def check_program(program: ast.Program, sink: DiagnosticSink) -> None:
    Checker(program, sink).run()

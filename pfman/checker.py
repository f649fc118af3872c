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

Two modules, one pass: this one checks declarations, scopes, statements and
the call graph; pfman.check_expressions (the ExpressionChecker mixin of
`Checker`) types expressions and calls; pfman.symbols holds the standard
parameters and the records both halves use.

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

from . import ast
from .builtins import BUILTINS, SHADOWABLE, unavailable_reason
from .prelude import PREFIX as PRELUDE_PREFIX
from .check_expressions import ExpressionChecker
from .diagnostics import DiagnosticSink, Note
from .source import Span
from .symbols import (ERROR_T, GLOBALS_BY_KIND, BodyContext, FunctionSignature, GlobalUse, Symbol,
                      is_error)
from .types import (FLOAT_T, POINT_T, RENDERMAN_TYPES, STRING_T, VECTOR_T, VOID_T, FixedFormat,
                    Type)


class Checker(ExpressionChecker):
    """Declarations, scopes and statements; expressions are ExpressionChecker's."""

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
        if array_size == ast.UNSIZED:
            array_size = None
            self.sink.error("an array parameter of a function needs a size: write float a[3] (pfman "
                            "inlines functions and sizes every array at compile time)", spec.span)
            return ERROR_T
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
            if isinstance(item, (ast.FunctionDef, ast.ExternDecl)):
                self.add_signature(item)

    def add_signature(self, item) -> None:
        """Record the signature of a function or extern declaration."""
        from_prelude = item.span.source.name.startswith("<pfman prelude")
        if item.name in SHADOWABLE:
            pass                      # the file's own definition replaces the built-in
        elif item.name in BUILTINS or (item.name.startswith(PRELUDE_PREFIX) and not from_prelude):
            self.sink.error(f"'{item.name}' is a built-in function and cannot be redefined", item.name_span)
            return
        if item.name in self.functions:
            previous = self.functions[item.name].node
            self.sink.error(f"function '{item.name}' is already defined", item.name_span,
                            [Note("previous definition is here", previous.name_span)])
            return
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
        sizes: dict = {}
        for _iteration in range(64):
            trial = DiagnosticSink(max_errors=10 ** 6)
            ctx = BodyContext(owner, kind, inferred, varying_loops, array_sizes=sizes)
            saved, self.sink = self.sink, trial
            try:
                self._check_owner(owner, ctx)
            finally:
                self.sink = saved
            if not ctx.new_varying and not ctx.new_varying_loops and not ctx.new_sizes:
                break
            inferred.update(ctx.new_varying)
            varying_loops |= ctx.new_varying_loops
            sizes.update(ctx.new_sizes)
        for diagnostic in self.refusals_first(trial.diagnostics):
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

    @staticmethod
    def refusals_first(diagnostics: list) -> list:
        """A body that uses a feature PixelFlow cannot run (``refusal`` set on
        the diagnostic: ray tracing, bake...) reports that, once per feature,
        and nothing else: its other problems do not matter on PixelFlow.  The
        standard parameters a shader kind lacks (``missing_global``) are one
        error at the first, the others named in notes."""
        refusals, seen = [], set()
        for d in diagnostics:
            feature = getattr(d, "refusal", None)
            if feature is not None and feature not in seen:
                seen.add(feature)
                refusals.append(d)
        if refusals:
            return refusals
        out, first, named = [], None, set()
        for d in diagnostics:
            name = getattr(d, "missing_global", None)
            if name is None:
                out.append(d)
            elif first is None:
                first = d
                named.add(name)
                out.append(d)
            elif name not in named:
                named.add(name)
                first.notes.append(Note(f"'{name}' is not available either", d.span))
        return out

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
            if symbol.resizable and symbol.max_count != ctx.array_sizes.get(symbol.decl_key):
                ctx.new_sizes[symbol.decl_key] = symbol.max_count
            if symbol.resizable and symbol.max_count == 0:
                self.sink.error(f"the size of '{symbol.name}[]' must come from an array literal "
                                f"initialiser or from push(): pfman sizes every array at compile time",
                                symbol.decl_span)
        for symbol in ctx.all_locals:
            if symbol.reads == 0 and not is_error(symbol.type):
                if symbol.writes > 0:
                    self.sink.warning(f"variable '{symbol.name}' is set but never used", symbol.decl_span)
                else:
                    self.sink.warning(f"unused variable '{symbol.name}'", symbol.decl_span)

    def declare_shader_param(self, param: ast.Param, ctx: BodyContext, standard: dict) -> None:
        size = self.unsized_length(param.array_size, param.default, param.name, param.name_span)
        ptype = self.resolve_typespec(param.typespec, size)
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
            ctx.uniform_target = uniform
            self.check_expr(param.default, ctx, ptype)
            ctx.uniform_target = False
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

    def unsized_length(self, size, init, name: str, span: Span):
        """The array size of a declaration; ``a[]`` takes its initialiser's
        (an array literal's number of elements), else an error."""
        if size != ast.UNSIZED:
            return size
        if isinstance(init, (ast.ArrayLit, ast.Tuple)) and init.elements:
            return len(init.elements)
        self.sink.error(f"the size of '{name}[]' must come from an array literal initialiser, such as "
                        f"{name}[] = {{1, 2, 3}}: pfman sizes every array at compile time", span)
        return 1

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
            key = id(declarator)
            init_length = None
            if declarator.array_size == ast.UNSIZED:        # RenderMan's resizable a[]
                init_length = len(declarator.init.elements) if isinstance(
                    declarator.init, (ast.ArrayLit, ast.Tuple)) else 0
                if declarator.init is not None and not init_length:
                    self.sink.error(f"the size of '{declarator.name}[]' must come from an array "
                                    f"literal initialiser, such as {declarator.name}[] = {{1, 2, 3}}, "
                                    f"or from push()", declarator.name_span)
                size = max(1, ctx.array_sizes.get(key, init_length))
            else:
                size = declarator.array_size
            dtype = self.resolve_typespec(spec, size)
            init_type = dtype
            if init_length and not is_error(dtype) and init_length != size:
                init_type = Type(dtype.base, (init_length,) + dtype.shape[1:], dtype.attribute)
            if not is_error(dtype) and dtype.is_void:
                dtype = ERROR_T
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
            if init_length is not None:
                symbol.resizable = True
                symbol.count = symbol.max_count = init_length
                declarator.resizable_length = init_length
            if declarator.init is not None:
                ctx.uniform_target = spec.detail == "uniform"
                self.check_expr(declarator.init, ctx, init_type)
                ctx.uniform_target = False
                self.check_assignable(declarator.init, init_type, declarator.init.span,
                                      f"'{declarator.name}'")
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
            ctx.uniform_target = symbol is not None and symbol.detail == "uniform"
            self.check_expr(stmt.value, ctx, target_type)
            ctx.uniform_target = False
            what = f"'{symbol.name}'" if symbol is not None else "the assignment target"
            self.check_assignable(stmt.value, target_type, stmt.value.span, what)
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
            names = sorted({n.name for n in _names_in(stmt.expr)})
            what = f" (it reads {', '.join(repr(n) for n in names)} and stores nothing)" if names else ""
            self.sink.warning(f"this expression has no effect{what}", stmt.expr.span)

    def stmt_ExternVar(self, stmt: ast.ExternVar, ctx: BodyContext) -> None:
        """``extern type name;``: a use of the standard parameter ``name``."""
        declared = self.resolve_typespec(stmt.typespec)
        table = GLOBALS_BY_KIND[ctx.kind]
        for name, span in zip(stmt.names, stmt.name_spans):
            std = table.get(name)
            if std is None:
                self.sink.error(f"extern variable '{name}' is not a standard parameter"
                                f"{' of ' + ctx.kind + ' shaders' if ctx.kind else ''}: pfman "
                                f"functions see the standard parameters (P, N, s, Ci...), not their "
                                f"callers' variables; pass '{name}' as a parameter", span)
            elif not is_error(declared) and (declared.shape != std.type.shape
                                             or declared.attribute != std.type.attribute
                                             or declared.is_string != std.type.is_string):
                self.sink.error(f"extern variable '{name}' is declared {declared.friendly()}, but the "
                                f"standard parameter '{name}' is a {std.type.friendly()}", span)

    def stmt_Unavailable(self, stmt: ast.Unavailable, ctx: BodyContext) -> None:
        self.sink.error(unavailable_reason(stmt.keyword), stmt.span).refusal = stmt.keyword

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
        ctx.branches += 1
        self.check_scoped(stmt.then_branch, ctx)
        if stmt.else_branch is not None:
            self.check_scoped(stmt.else_branch, ctx)
        ctx.branches -= 1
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
        elif ctx.kind not in ("surface", None):
            self.sink.error(f"'illuminance' is only allowed in surface shaders: pfman runs the lights "
                            f"for the surfaces of a region, not for {ctx.kind} shaders", stmt.span)
            return                                  # its body would only add follow-on errors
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
        elif ctx.kind != "light":
            self.sink.error(f"'{word}' is only allowed in light shaders, not in {ctx.kind} shaders",
                            stmt.span)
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


def _names_in(expr) -> list:
    """The variables an expression reads (for messages)."""
    out, stack = [], [expr]
    while stack:
        node = stack.pop()
        if isinstance(node, ast.Name):
            out.append(node)
        elif isinstance(node, ast.Expr):
            for value in vars(node).values():
                if isinstance(value, ast.Expr):
                    stack.append(value)
                elif isinstance(value, list):
                    stack.extend(v for v in value if isinstance(v, ast.Expr))
    return out


def check_program(program: ast.Program, sink: DiagnosticSink) -> None:
    Checker(program, sink).run()

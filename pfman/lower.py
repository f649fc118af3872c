"""Lowering: checked AST (pfman.ast, after pfman.check_source) -> IR (pfman.ir).

Contract: `lower_program(result) -> list[IRShader]` for a CheckResult with no
errors.  The IR is *not* yet SSA: a source variable is one `Value` (kind
"var") that several ops may write.  Rules (see pfman.ir for the op set):

* An expression's IR type is its checked type, with the width pass's
  ``fixed_final`` format for fixed-point expressions.
* Literals (and -literal, PI) become `Const` operands.
* A varying op never reads a uniform operand directly: a ``broadcast`` op
  copies it into a varying temporary first.
* Assigning converts to the variable's type (``convert``, or ``broadcast``
  for a uniform value into a varying variable).  When the value is the fresh
  temporary of the op just emitted, that op writes the variable directly
  instead of adding a ``copy``.
* Shader parameters and standard globals (s, N, Ci, L, Cl...) are fixed
  storage (host memory when uniform, the fixed pixel-memory area when varying):
  reads use their Value; writes are ``output`` ops.  They are never renamed.
* A local declared without initialiser gets a ``declare`` op (no result; SSA
  treats it as "undefined here").
* Shading models (ambient, diffuse, specular, phong) become an accumulator
  set to 0 plus an `Illuminance` region (``implicit``) whose body adds one
  light's contribution (``call`` with callee_kind "light").  `fuse_light_loops`
  (pfman.fuse_lights) then merges top-level light loops into the first one when their inputs are
  already computed there, so a shader has one illum stream where possible.
* Calls of user functions are inlined (`_Lowerer.inline`): parameters and
  locals become fresh variables ``function.name``; output parameters are
  copied back to the arguments; the final ``return`` gives the value.
* A uniform call (all arguments uniform, no varying globals read) of a user
  function is inlined with every value uniform (host code), although the
  checker typed the function body for any argument (its parameters varying).
* Early exits -- ``break [n]``, ``continue [n]``, and a ``return`` that is not
  a function's (or the shader's) last statement -- become *exit flags*, plain
  BOOL variables of the IR (see pfman.ir, "Early exits"): a loop that a
  break/return leaves gets ``<loop>.running`` (true before the loop, ANDed into
  its condition, false once a PE has left), a loop with a ``continue`` gets
  ``<loop>.go`` (true at the start of each iteration), an inlined function
  (or the shader) gets ``<f>.go``; an exit clears the flags of every context
  it leaves, and the statements after a statement that may exit run inside
  ``if (flag)``.  A varying flag makes this an enable-mask update (a PE that
  breaks stays disabled until the loop ends; a varying loop runs until no PE
  is enabled); a uniform flag is host control flow.  The flags are ordinary
  values: SSA, liveness and allocation handle them like any variable.
* Not supported (a CompileError naming the source line): recursion; a
  uniform loop left by a return under varying control; a return inside an
  illuminance/illuminate body.
"""
from __future__ import annotations

from fractions import Fraction

from . import ast, host
from .diagnostics import Diagnostic
from .exits import (CompilerSymbol, ExitContext, early_return, escaping_exits, loop_exits,
                    returns_varying, span_of)
from .fuse_lights import fuse_light_loops
from .lower_builtins import LOWERED, BuiltinLowering, ir_type
from .ir import Block, Const, If, Illuminance, Illuminate, IRParam, IRShader, Loop, Op, Value
from .symbols import CONSTANTS, GLOBALS_BY_KIND, SURFACE_GLOBALS, literal_value
from .types import BOOL_T, COLOR_T, FLOAT, FLOAT_T, STRING_T, FixedFormat, Type

#: Builtins evaluated by mathlib on the array (seed 6.1.4); their scratch
#: memory comes from pfman.scratch.call_scratch_bytes.
MATHLIB_FUNCTIONS = frozenset({"sin", "cos", "tan", "asin", "acos", "atan", "atan2", "exp", "exp2",
                               "log", "log2", "pow", "sqrt", "noise", "cellnoise"})
SHADING_MODELS = frozenset({"ambient", "diffuse", "specular", "phong"})

_BINARY = {"+": "add", "-": "sub", "*": "mul", "/": "div", "%": "mod", ".": "dot", "^": "cross",
           "<": "lt", "<=": "le", ">": "gt", ">=": "ge", "==": "eq", "!=": "ne",
           "&&": "and", "||": "or"}
_COMPOUND = {"+=": "+", "-=": "-", "*=": "*", "/=": "/"}


#: A varying array index on the array: a 16-bit signed integer (see varying_index).
INDEX_T = Type(FixedFormat(16, 0, True))


class CompileError(Exception):
    """A back-end error with a rendered `Diagnostic` (file:line:col, line, caret)."""

    def __init__(self, message: str, span=None, notes=None):
        self.diagnostic = Diagnostic("error", message, span, list(notes or []))
        super().__init__(self.diagnostic.render())


def same_type(a: Type, b: Type) -> bool:
    return a.base == b.base and a.shape == b.shape


class _Lowerer(BuiltinLowering):
    def __init__(self, shader: ast.ShaderDef):
        self.shader = shader
        self.values: dict = {}          # symbol key -> Value
        self.globals: dict = {}
        self.block = Block()
        self.model_calls: dict = {}     # shading model -> calls so far (accumulator names)
        self.frames: list = []          # inlined calls: (function, name prefix, value keys)
        self.inline_counts: dict = {}
        self.shader_locals: set = set()  # id(symbol) of the shader's own locals
        self.exits: list = []           # ExitContext stack (loops, inlined functions, the shader)
        self.force_uniform = 0          # > 0 while inlining a uniform call: every value uniform
        self.flag_names: set = set()    # loop names given to exit flags so far

    # ---------------------------------------------------------------- values
    def emit(self, opcode, type_, uniform, args, span, result=None, **attrs) -> Value | None:
        uniform = uniform or self.force_uniform > 0
        if result is None and type_ is not None:
            result = Value(type_, uniform, span=span)
        op = Op(opcode, result, list(args), attrs, span)
        if result is None:
            op.attrs.setdefault("uniform", uniform)
        self.block.append(op)
        return result

    def on_array(self, operand, span):
        """`operand` ready for a varying op: uniform values are broadcast first."""
        if self.force_uniform:
            return operand
        if isinstance(operand, Const) or operand.uniform:
            return self.emit("broadcast", operand.type, False, [operand], span)
        return operand

    def convert(self, operand, target: Type, uniform: bool, span):
        """`operand` as a `target` value (uniform or varying)."""
        uniform = uniform or self.force_uniform > 0
        src_uniform = isinstance(operand, Const) or operand.uniform
        if target.is_string:
            return operand
        if target.is_matrix and not operand.type.shape:     # matrix m = x: x times the identity
            return self.scalar_matrix(operand, uniform, span)
        if src_uniform and not uniform:
            return self.emit("broadcast", target, False, [operand], span)
        if same_type(operand.type, target):
            return operand
        if isinstance(operand, Const) and uniform and not target.is_bool:
            return Const(operand.value, target)
        return self.emit("convert", target, uniform, [operand], span)

    def to_float(self, operand, uniform, span):
        t = operand.type
        if t.is_float or t.is_string:
            return operand
        return self.convert(operand, Type(FLOAT, t.shape, t.attribute), uniform, span)

    def to_bool(self, operand, uniform, span):
        if operand.type.is_bool:
            return operand
        zero = Const(Fraction(0), operand.type.scalar())
        a = operand if uniform else self.on_array(operand, span)
        b = zero if uniform else self.on_array(zero, span)
        return self.emit("ne", BOOL_T, uniform, [a, b], span)

    def symbol_value(self, symbol, span) -> Value:
        if symbol.kind == "global" or (symbol.kind == "shader_param" and symbol.standard is not None):
            key = ("global", symbol.name)
            kind = "global"
        elif symbol.kind == "shader_param":
            key = ("param", symbol.name)
            kind = "param"
        elif symbol.kind in ("local", "function_param"):
            key = id(symbol)
            kind = "var"
        else:
            raise CompileError(f"'{symbol.name}' ({symbol.kind}) is not supported by the back end yet", span)
        value = self.values.get(key)
        if value is None:
            name = symbol.name
            if kind == "var" and self.frames and (symbol.kind == "function_param" or
                                                  id(symbol) not in self.shader_locals):
                name = f"{self.frames[-1][1]}.{symbol.name}"
                self.frames[-1][2].append(key)
            uniform = symbol.uniform or (kind == "var" and self.force_uniform > 0)
            value = Value(symbol.type, uniform, kind, name, symbol, span)
            self.values[key] = value
            if kind == "global":
                self.globals[symbol.name] = value
        return value

    def fold_default(self, expr: ast.Expr) -> Const | None:
        """A parameter default as a `Const`: lowered into a block of its own and
        evaluated there by the host library (pfman.host.form: what generated code
        would compute; mathlib calls with the exact variant, as the default is
        fixed at compile time).  None if it is not constant (it reads another
        parameter, or needs an op the host cannot compute); the ops never reach
        the body."""
        outer, self.block = self.block, Block()
        try:
            result = self.expr(expr)
            ops = self.block.items
        finally:
            self.block = outer
        if isinstance(result, Const):
            return result
        computed = {}
        for op in ops:
            if not isinstance(op, Op) or op.result is None:
                return None
            args = []
            for a in op.args:
                if isinstance(a, Const):
                    args.append(host.value(a.value, a.type))
                elif id(a) in computed:
                    args.append(computed[id(a)])
                else:
                    return None
            try:
                computed[id(op.result)] = host.evaluate(*host.form(op.opcode, op.attrs,
                                                                   op.result.type, args))
            except NotImplementedError:
                return None
        if id(result) not in computed:
            return None
        return Const(host.constant(computed[id(result)]), result.type)

    # ----------------------------------------------------------- expressions
    def expr(self, e: ast.Expr):
        constant = literal_value(e)
        if constant is not None:
            return Const(constant, ir_type(e))
        method = getattr(self, "expr_" + type(e).__name__, None)
        if method is None:
            raise CompileError(f"{type(e).__name__} expressions are not supported by the back end yet", e.span)
        return method(e)

    def operands(self, exprs, uniform, span):
        values = [self.expr(x) for x in exprs]
        return values if uniform else [self.on_array(v, span) for v in values]

    def expr_StringLit(self, e):
        return Const(e.value, STRING_T)

    def expr_Name(self, e):
        if e.symbol.kind == "constant":
            return Const(CONSTANTS.get(e.name, e.symbol.constant), FLOAT_T)
        return self.symbol_value(e.symbol, e.span)

    def expr_Unary(self, e):
        a = self.expr(e.operand)
        if e.op == "+":
            return a
        if e.op == "!":
            a = self.to_bool(a, e.uniform, e.span)
            return self.emit("not", BOOL_T, e.uniform, [a if e.uniform else self.on_array(a, e.span)], e.span)
        return self.emit("neg", ir_type(e), e.uniform, [a if e.uniform else self.on_array(a, e.span)], e.span)

    def expr_Binary(self, e):
        if getattr(e, "matrix_op", None):            # a matrix product or inverse (host)
            args = [self.to_float(self.expr(x), True, e.span) for x in (e.left, e.right)]
            return self.emit("call", ir_type(e), True, args, e.span, callee=e.matrix_op,
                             callee_kind="builtin")
        return self.binary(e.op, self.expr(e.left), self.expr(e.right), ir_type(e), e.uniform, e.span)

    def binary(self, op, a, b, result_type, uniform, span):
        opcode = _BINARY[op]
        if opcode in ("and", "or"):
            a, b = self.to_bool(a, uniform, span), self.to_bool(b, uniform, span)
        elif a.type.is_fixed != b.type.is_fixed and not (a.type.is_string or b.type.is_string):
            a, b = self.to_float(a, uniform, span), self.to_float(b, uniform, span)
        elif result_type.is_float:
            a, b = self.to_float(a, uniform, span), self.to_float(b, uniform, span)
        if not uniform:
            a, b = self.on_array(a, span), self.on_array(b, span)
        return self.emit(opcode, result_type, uniform, [a, b], span)

    def expr_Conditional(self, e):
        c = self.to_bool(self.expr(e.condition), e.condition.uniform, e.span)
        t = ir_type(e)
        a = self.convert(self.expr(e.if_true), t, e.uniform, e.span)
        b = self.convert(self.expr(e.if_false), t, e.uniform, e.span)
        if not e.uniform:
            c = self.on_array(c, e.span)
        return self.emit("select", t, e.uniform, [c, a, b], e.span)

    def varying_index(self, index, span):
        """A varying array index as an integer: ``fixed<16,0>`` (a float is
        converted by the store rule: floor, wrapped to 16 bits), so the array
        can compare it with each element number (sim.isa.IndexedLoad)."""
        if isinstance(index, Const) or index.uniform:
            return index
        t = index.type
        if isinstance(t.base, FixedFormat) and t.base.exp == 0:
            return index
        return self.convert(index, INDEX_T, False, span)

    def expr_Index(self, e):
        return self.index_value(self.expr(e.base), self.expr(e.index), ir_type(e), e.uniform, e.span)

    def index_value(self, base, index, t, uniform, span):
        """``base[index]`` of type ``t``: a varying read of a uniform array with a
        varying index keeps the array on the host (codegen: TableLookup)."""
        if not uniform:
            if not (isinstance(base, Const) or base.uniform) or (isinstance(index, Const)
                                                               or index.uniform):
                base = self.on_array(base, span)
            index = self.varying_index(index, span)
        return self.emit("index", t, uniform, [base, index], span)

    def expr_ArrayLit(self, e):
        t = ir_type(e)
        parts = [self.expr(x) for x in e.elements]
        if all(isinstance(p, Const) for p in parts):     # one flat tuple of every number
            row = count_of(t.element())
            flat = []
            for p in parts:
                v = p.value
                flat.extend(_flatten(v) if isinstance(v, tuple) else [v] * row)
            return Const(tuple(flat), t)
        return self.build(parts, t, e.uniform, e.span)

    def build(self, parts, t, uniform, span):
        """An array value from element operands (successive inserts into 0)."""
        zero = Const(tuple(Fraction(0) for _ in range(count_of(t))), t)
        current = zero if uniform else self.on_array(zero, span)
        element = t.element()
        for i, part in enumerate(parts):
            part = self.convert(part, element, uniform, span)
            current = self.emit("insert", t, uniform, [current, Const(Fraction(i), FLOAT_T), part], span)
        return current

    def expr_Tuple(self, e):
        """``(a, b, c)``: built like ``type(a, b, c)`` of the type the checker gave it."""
        t = ir_type(e)
        parts = [self.expr(x) for x in e.elements]
        if all(isinstance(p, Const) for p in parts):
            return Const(tuple(Const(p.value, t.element()).value for p in parts), t)
        return self.build(parts, t, e.uniform, e.span)

    def expr_Constructor(self, e):
        if getattr(e, "space_call", None) is not None:      # a colour in another space
            return self.expr(e.space_call)
        t = ir_type(e)
        parts = [self.expr(x) for x in e.args]
        if e.space:
            parts_value = parts[0] if len(parts) == 1 else self.build(parts, t, e.uniform, e.span)
            return self.spaced(e, parts_value, t)
        if len(parts) == 1:
            return self.convert(parts[0], t, e.uniform, e.span)
        if all(isinstance(p, Const) for p in parts):
            return Const(tuple(p.value for p in parts), t)
        return self.build(parts, t, e.uniform, e.span)

    def expr_Cast(self, e):
        if getattr(e, "space_call", None) is not None:      # a colour in another space
            return self.expr(e.space_call)
        value = self.convert(self.expr(e.operand), ir_type(e), e.uniform, e.span)
        if e.space:
            return self.spaced(e, value, ir_type(e))
        return value

    def expr_Call(self, e):
        callee = e.callee
        if callee is None or not hasattr(callee, "overloads"):
            kind = getattr(callee, "kind", None)
            if kind == "extern":
                args = []
                for arg, param in zip(e.args, callee.params):
                    value = self.expr(arg)
                    args.append(self.convert(value, param[1], e.uniform, arg.span))
                return self.emit("call", ir_type(e) if not e.type.is_void else None, e.uniform, args,
                                 e.span, callee=e.name, callee_kind="extern")
            if kind == "function":
                return self.inline(e)
            raise CompileError(f"calls to '{e.name}' are not supported by the back end yet", e.name_span)
        if e.name in SHADING_MODELS:
            return self.shading_model(e)
        if e.name in LOWERED:
            return self.lower_builtin(e)
        args = [self.expr(a) for a in e.args]
        if e.name in ("noise", "cellnoise") and e.type.is_triple:
            return self.triple_noise(e, [self.to_float(a, e.uniform, e.span) for a in args])
        if e.name == "texture" and len(args) == 1:
            # texture(name) reads the standard s and t (builtins: implicit_globals):
            # pass them explicitly so the globals are listed and live at the lookup
            args += [self.global_value(g, e.span) for g in ("s", "t")]
        if e.name == "texture":          # coordinates are binary32 on the array
            args = args[:1] + [self.to_float(a, e.uniform, e.span) for a in args[1:]]
        elif not e.type.is_void and ir_type(e).is_float:
            # a float result (mix, smoothstep, step, the vector builtins, min
            # of mixed operands...): fixed-point arguments are converted to
            # float first (builtins: a "float" parameter converts; "same_float")
            args = [a if a.type.is_string else self.to_float(a, e.uniform, e.span) for a in args]
        kind = "mathlib" if e.name in MATHLIB_FUNCTIONS else "builtin"
        if kind == "mathlib":
            args = [a if a.type.is_string else self.to_float(a, e.uniform, e.span) for a in args]
        if not e.uniform:
            args = [a if a.type.is_string else self.on_array(a, e.span) for a in args]
        result_type = None if e.type.is_void else ir_type(e)
        return self.emit("call", result_type, e.uniform, args, e.span, callee=e.name, callee_kind=kind)

    def shading_model(self, e):
        """`diffuse(N)` etc.: acc = 0; illuminance(P, N, PI/2) { acc += light contribution }."""
        args = [self.on_array(self.to_float(self.expr(a), False, e.span), e.span) for a in e.args]
        acc = self.emit("broadcast", COLOR_T, False, [Const((Fraction(0),) * 3, COLOR_T)], e.span)
        self.model_calls[e.name] = self.model_calls.get(e.name, 0) + 1
        suffix = "" if self.model_calls[e.name] == 1 else str(self.model_calls[e.name])
        acc.kind, acc.var = "var", f"{e.name}{suffix}_sum"
        acc.name = acc.var
        init = self.block.items[-1]
        region_args = []     # all lights: the light call applies its model's own cone test
        outer = self.block
        body = Block()
        self.block = body
        light = [self.global_value("L", e.span), self.global_value("Cl", e.span)]
        contribution = self.emit("call", COLOR_T, False, args + light, e.span, callee=e.name,
                                 callee_kind="light", model=e.name)
        self.emit("add", COLOR_T, False, [acc, contribution], e.span, result=acc)
        self.block = outer
        region = Illuminance(region_args, body, implicit=(e.name,), span=e.span)
        region.init = init
        outer.append(region)
        return acc

    def global_value(self, name, span) -> Value:
        value = self.values.get(("global", name))
        if value is None:
            std = GLOBALS_BY_KIND[self.shader.kind].get(name) or SURFACE_GLOBALS[name]
            value = Value(std.type, std.uniform, "global", name, None, span)
            self.values[("global", name)] = value
            self.globals[name] = value
        return value

    # ------------------------------------------------------------ statements
    def stmt(self, s: ast.Stmt) -> None:
        method = getattr(self, "stmt_" + type(s).__name__, None)
        if method is None:
            raise CompileError(f"'{type(s).__name__.lower()}' statements are not supported by the back end yet",
                               s.span)
        method(s)

    def stmt_Empty(self, s):
        pass

    def stmt_Block(self, s):
        self.statements(list(s.statements))

    def statements(self, stmts) -> None:
        """Lower a statement list.  After a statement that may leave the
        innermost exit context (a break/continue/return inside it escapes it),
        the rest of the list runs under ``if (guard)`` -- the context's flag,
        false in every PE (or on the host) that has left.  After an
        unconditional exit the rest is dead and not lowered."""
        for k, inner in enumerate(stmts):
            self.stmt(inner)
            if isinstance(inner, (ast.Break, ast.Continue, ast.Return)):
                return
            rest = stmts[k + 1:]
            if rest and self.exits and escaping_exits(inner):
                guard = self.exits[-1].guard
                then = Block()
                outer, self.block = self.block, then
                self.statements(rest)
                self.block = outer
                self.block.append(If(guard, then, Block(), not guard.uniform, span=span_of(rest)))
                return

    def stmt_ExprStmt(self, s):
        self.expr(s.expr)

    def stmt_ExternVar(self, s):
        pass                    # a declaration only: the uses resolve to the standard parameter

    def stmt_VarDecl(self, s):
        for d in s.declarators:
            if not self.frames:
                self.shader_locals.add(id(d.symbol))
            var = self.symbol_value(d.symbol, d.name_span)
            if d.init is None:
                self.emit("declare", None, var.uniform, [var], d.name_span)
            elif getattr(d, "resizable_length", None) and d.resizable_length != var.type.shape[0]:
                # a resizable a[] = {...} holds more than its initialiser: the rest is 0
                parts = [self.expr(x) for x in d.init.elements]
                self.assign(var, self.build(parts, var.type, var.uniform, d.span), d.span)
            else:
                self.assign(var, self.expr(d.init), d.span)

    def assign(self, var: Value, operand, span) -> None:
        value = self.convert(operand, var.type, var.uniform, span)
        if var.kind in ("param", "global"):
            self.emit("output", None, var.uniform, [value], span, name=var.var, result=None)
            self.block.items[-1].result = var
            return
        last = self.block.items[-1] if self.block.items else None
        if isinstance(value, Value) and value.kind == "temp" and isinstance(last, Op) \
                and last.result is value and same_type(value.type, var.type):
            last.result = var
            return
        self.emit("copy", var.type, var.uniform, [value], span, result=var)

    def stmt_Assign(self, s):
        target = s.target
        if getattr(target, "no_effect", False):      # a light's L outside illuminate (checker)
            return
        value = None
        if isinstance(target, ast.Index):
            value = self.expr(s.value)
            if s.op != "=":
                current = self.expr(target)
                value = self.binary(_COMPOUND[s.op], current, value, self._compound_type(current.type, value),
                                    target.uniform and _uniform(value), s.span)
            self.store(target, value, s.span)
            return
        var = self.expr(target)
        value = self.expr(s.value)
        if s.op != "=":
            value = self.binary(_COMPOUND[s.op], var, value, self._compound_type(var.type, value),
                                var.uniform, s.span)
        self.assign(var, value, s.span)

    def store(self, target: ast.Expr, value, span) -> None:
        """`target = value` for a Name or an element target ``a[i]``, ``a[i][j]``...:
        an element store reads the container, ``insert``s the new element and
        stores the new container into the container's own target (so
        ``a[i][j] = v`` is ``a = insert(a, i, insert(a[i], j, v))``)."""
        if isinstance(target, ast.Name):
            self.assign(self.expr(target), value, span)
            return
        base_value = self.expr(target.base)
        index = self.expr(target.index)
        value = self.convert(value, ir_type(target), base_value.uniform, span)
        if not base_value.uniform:
            value = self.on_array(value, span)
            index = self.varying_index(index, span)
        new = self.emit("insert", base_value.type, base_value.uniform, [base_value, index, value], span)
        self.store(target.base, new, span)

    def inline(self, e: ast.Call):
        """A call of a user function, inlined: its parameters and locals become
        fresh variables named `function.name` (`function2.name` for the
        second inlined call...), output parameters are copied back into the
        argument variables after the body, and the value of the final
        `return` is the call's value.  A `return` anywhere else is an error."""
        node = e.callee.node
        if any(frame[0] == e.name for frame in self.frames):
            raise CompileError(f"'{e.name}' calls itself; recursion cannot be inlined", e.name_span)
        count = self.inline_counts[e.name] = self.inline_counts.get(e.name, 0) + 1
        prefix = e.name if count == 1 else f"{e.name}{count}"
        args = [self.expr(a) for a in e.args]
        forced = bool(e.uniform)
        self.frames.append((e.name, prefix, []))
        self.force_uniform += forced
        try:
            params = []
            for param, arg in zip(node.params, args):
                var = self.symbol_value(param.symbol, param.name_span)
                self.assign(var, arg, e.span)
                params.append((param, var))
            statements = list(node.body.statements)
            final = statements.pop() if statements and isinstance(statements[-1], ast.Return) else None
            result = None
            if not any(escaping_exits(st) for st in statements):
                for statement in statements:
                    self.stmt(statement)
                if final is not None and final.value is not None:
                    result = self.convert(self.expr(final.value), ir_type(e), e.uniform, final.span)
            else:
                result = self.inline_with_returns(e, node, prefix)
            self.force_uniform -= forced
            forced = False
            for (param, var), arg in zip(params, e.args):
                if param.symbol.output:
                    self.store(arg, var, arg.span)
        finally:
            self.force_uniform -= forced
            _, _, keys = self.frames.pop()
            for key in keys:
                self.values.pop(key, None)
        return result

    def inline_with_returns(self, e: ast.Call, node, prefix):
        """An inlined body with a return before its end: the result variable
        ``<f>.result`` and the flag ``<f>.go`` (see `statements`)."""
        result = None
        if not e.type.is_void:
            rtype = ir_type(e)
            result = Value(rtype, bool(e.uniform) or self.force_uniform > 0, "var",
                           f"{prefix}.result", CompilerSymbol(f"{prefix}.result"), e.span)
            self.emit("declare", None, result.uniform, [result], e.span)
        varying = returns_varying(node.body) and not self.force_uniform
        ctx = ExitContext("function", node, self.flag(f"{prefix}.go", varying, e.span), result=result,
                           light_depth=getattr(self, "light_depth", 0))
        self.exits.append(ctx)
        try:
            self.stmt_Block(node.body)
        finally:
            self.exits.pop()
        return result

    def flag(self, name, varying, span, initial=True) -> Value:
        """A fresh exit flag (a BOOL variable), set to `initial` here."""
        var = Value(BOOL_T, not varying, "var", name, CompilerSymbol(name), span)
        self.assign(var, Const(Fraction(int(initial)), BOOL_T), span)
        return var

    def clear(self, ctx, span, go_only=False) -> None:
        """An exit leaves (or, go_only, continues) `ctx`: its flags become false."""
        false = Const(Fraction(0), BOOL_T)
        if ctx.go is not None:
            self.assign(ctx.go, false, span)
        if not go_only and ctx.running is not None:
            self.assign(ctx.running, false, span)

    def stmt_Break(self, s):
        loops = self._loop_contexts(s, "break")
        for ctx in loops:
            self.clear(ctx, s.span)

    def stmt_Continue(self, s):
        loops = self._loop_contexts(s, "continue")
        for ctx in loops[1:]:
            self.clear(ctx, s.span)
        self.clear(loops[0], s.span, go_only=True)

    def _loop_contexts(self, s, word) -> list:
        """The loop contexts `s` (break/continue n) leaves, outermost (the target) first."""
        loops = []
        for ctx in reversed(self.exits):
            if ctx.kind != "loop":
                break
            loops.append(ctx)
            if len(loops) == s.levels:
                return loops[::-1]
        raise CompileError(f"'{word} {s.levels}' has no enclosing loop to leave here", s.span)

    def stmt_Return(self, s):
        """An early return: set the result, clear the flags of every loop it
        leaves and of its function (or the shader)."""
        crossed = []
        for ctx in reversed(self.exits):
            crossed.append(ctx)
            if ctx.kind == "function":
                break
        else:
            if not self.frames:       # a shader's own last statement: nothing follows
                return
            raise AssertionError("a return inside an inlined function without its exit context")
        function = crossed[-1]
        if getattr(self, "light_depth", 0) > function.light_depth:
            raise CompileError("a return inside an illuminance/illuminate body is not supported "
                               "by the back end", s.span)
        for ctx in crossed[:-1]:
            if ctx.running is not None and ctx.running.uniform and not function.go.uniform:
                raise CompileError("a return under varying control that leaves a uniform loop is not "
                                   "supported by the back end", s.span)
        if s.value is not None and function.result is not None:
            self.assign(function.result, self.convert(self.expr(s.value), function.result.type,
                                                      function.result.uniform, s.span), s.span)
        for ctx in crossed:
            self.clear(ctx, s.span)

    @staticmethod
    def _compound_type(target: Type, value) -> Type:
        """`x op= v`: fixed target and fixed value compute straight into x's format; else float."""
        if target.is_fixed and value.type.is_fixed:
            return target
        return Type(FLOAT, target.shape or value.type.shape, target.attribute)

    def sub_block(self, stmt) -> Block:
        outer, self.block = self.block, Block()
        if stmt is not None:
            self.stmt(stmt)
        inner, self.block = self.block, outer
        return inner

    def stmt_If(self, s):
        cond = self.to_bool(self.expr(s.condition), s.condition.uniform, s.span)
        varying = bool(s.varying_control)
        if varying:
            cond = self.on_array(cond, s.span)
        then = self.sub_block(s.then_branch)
        else_ = self.sub_block(s.else_branch)
        self.block.append(If(cond, then, else_, varying, span=s.span))

    def loop(self, s, condition, body_stmt, step_stmt):
        """A while/for loop.  With early exits (see `statements`): ``running``
        (a break, a continue n > 1 or a return leaves it) is set before the
        loop, ANDed into the condition and guards the step; ``go`` (a continue
        targets it) is set at the start of the body."""
        varying = bool(s.varying_control) and not self.force_uniform
        leaves, continues = loop_exits(body_stmt)
        name = f"loop@{s.span.line}" if s.span is not None else "loop"
        if self.frames:
            name = f"{self.frames[-1][1]}.{name}"
        if name in self.flag_names and s.span is not None:     # two loops on one line
            name = f"{name}:{s.span.col}"
        self.flag_names.add(name)
        ctx = ExitContext("loop", s)
        if leaves:
            ctx.running = self.flag(f"{name}.running", varying, s.span)
        outer, self.block = self.block, Block()
        cond = None
        if condition is not None:
            cond = self.to_bool(self.expr(condition), condition.uniform, s.span)
            if varying:
                cond = self.on_array(cond, s.span)
        if ctx.running is not None:
            cond = ctx.running if cond is None else \
                self.emit("and", BOOL_T, not varying, [cond, ctx.running], s.span)
        cond_block, self.block = self.block, outer
        self.exits.append(ctx)
        try:
            outer, self.block = self.block, Block()
            if continues:
                ctx.go = self.flag(f"{name}.go", varying, s.span)
            if body_stmt is not None:
                self.stmt(body_stmt)
            body, self.block = self.block, outer
        finally:
            self.exits.pop()
        step = self.sub_block(step_stmt)
        if ctx.running is not None and step.items:
            step = Block([If(ctx.running, step, Block(), varying, span=step_stmt.span)])
        self.block.append(Loop(cond_block, cond, body, step, varying, span=s.span))

    def stmt_While(self, s):
        self.loop(s, s.condition, s.body, None)

    def stmt_For(self, s):
        if s.init is not None:
            self.stmt(s.init)
        self.loop(s, s.condition, s.body, s.step)

    def light_args(self, exprs, span):
        return [self.expr(x) for x in exprs if x is not None]

    def stmt_Illuminance(self, s):
        args = self.light_args([s.position, s.axis, s.angle], s.span)
        category = self.expr(s.category) if s.category is not None else None
        body = self.light_body(s.body)
        self.block.append(Illuminance(args, body, category=category, span=s.span))

    def stmt_Illuminate(self, s):
        args = self.light_args([s.position, s.axis, s.angle], s.span)
        self.block.append(Illuminate(args, self.light_body(s.body), span=s.span))

    def stmt_Solar(self, s):
        args = self.light_args([s.axis, s.angle], s.span)
        self.block.append(Illuminate(args, self.light_body(s.body), solar=True, span=s.span))

    def light_body(self, stmt) -> Block:
        self.light_depth = getattr(self, "light_depth", 0) + 1
        try:
            return self.sub_block(stmt)
        finally:
            self.light_depth -= 1


def _flatten(value) -> list:
    out = []
    for v in value:
        out.extend(_flatten(v) if isinstance(v, tuple) else [v])
    return out


def count_of(t: Type) -> int:
    n = 1
    for k in t.shape:
        n *= k
    return n


def _uniform(operand) -> bool:
    return isinstance(operand, Const) or operand.uniform


def lower_shader(shader: ast.ShaderDef, filename: str = "<input>", source=None) -> IRShader:
    lowerer = _Lowerer(shader)
    params = []
    for p in shader.params:
        value = lowerer.symbol_value(p.symbol, p.name_span)
        default, space = lowerer.fold_spaced_default(p.default) if p.default is not None else (None, None)
        params.append(IRParam(p.name, value, default, bool(p.symbol.output), space))
    if early_return(shader.body):
        go = lowerer.flag("shader.go", returns_varying(shader.body), shader.body.span)
        lowerer.exits.append(ExitContext("function", shader, go))
    lowerer.stmt_Block(shader.body)
    body = lowerer.block
    fuse_light_loops(body)
    return IRShader(shader.name, shader.kind, params, lowerer.globals, body, filename, source)


def lower_program(result) -> list:
    """All shaders of a checked program, lowered.  Raises CompileError."""
    if not result.ok:
        raise CompileError("the shader has errors; run `pfman check` first")
    name = result.source.name if result.source is not None else "<input>"
    return [lower_shader(s, name, result.source) for s in result.program.shaders]

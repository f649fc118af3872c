"""The checker's expressions: types, uniformity and fixed-point widths of every
expression, assignability, calls and overload resolution.

Contract: ``ExpressionChecker`` is the half of ``pfman.checker.Checker`` that
checks expressions (a mixin: it uses the statement half's scopes, ``lookup``
and ``check_store_uniformity`` through ``self``); the module docstring of
pfman.checker states the rules.  ``check_expr(expr, ctx, expected)`` sets on
``expr`` its ``type``, ``uniform``, ``varying_origin`` and, for fixed point,
``fixed_bottom_up`` (the width pass's bottom-up ``FixedInfo``, pfman.widths)
and ``value_range``.
"""
from __future__ import annotations

from . import ast
from . import widths
from .builtins import BUILTINS, RENDERMAN_BUILTINS, UNAVAILABLE, Builtin, Overload
from .check_builtins import MATRIX_FUNCTIONS, BuiltinRules
from .diagnostics import Note
from .source import Span
from .symbols import (CONSTANTS, ERROR_T, FUNCTION_GLOBALS, GLOBALS_BY_KIND, BodyContext,
                      FunctionSignature, GlobalUse, Symbol,
                      describe_varying_symbol, is_error, literal_value)
from .types import (BOOL_T, FLOAT, FLOAT_T, MATRIX_T, RENDERMAN_TYPES, STRING_T, VECTOR_T, VOID_T,
                    FixedFormat, Type, format_number, in_range, max_value, min_value)


class ExpressionChecker(BuiltinRules):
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
            self.sink.warning(f"a {source.friendly()} value is used as {what}, which is a "
                              f"{target.friendly()}; it will be transformed as a {target.friendly()}",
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
        if isinstance(value, (ast.ArrayLit, ast.Tuple)):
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
        if symbol.kind == "global" and not self.global_in_scope(symbol, expr, ctx, as_target):
            return ERROR_T
        if as_target and getattr(expr, "no_effect", False):
            pass
        elif as_target:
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
            expr.varying_origin = describe_varying_symbol(symbol, expr.span)
        return symbol.type

    def standard_symbol(self, expr: ast.Name, ctx: BodyContext, as_target: bool) -> Symbol | None:
        name = expr.name
        if name in CONSTANTS:
            return Symbol(name, "constant", FLOAT_T, True, None, "uniform", writable=False,
                          constant=CONSTANTS[name])
        table = GLOBALS_BY_KIND[ctx.kind]
        std = table.get(name)
        if std is None:
            other = FUNCTION_GLOBALS.get(name)
            if other is not None:
                have = [k for k, table in GLOBALS_BY_KIND.items() if k and name in table]
                self.sink.error(f"'{name}' is not available in {ctx.kind} shaders (it is a standard "
                                f"parameter of {', '.join(have)} shaders)", expr.span
                                ).missing_global = name
            elif name in self.functions or name in BUILTINS:
                self.sink.error(f"'{name}' is a function; call it as {name}(...)", expr.span)
            else:
                self.sink.error(f"undefined name '{name}'", expr.span)
            return None
        writable = std.writable
        if ctx.kind is None and name in ("Cl", "Ol"):
            writable = True
        symbol = Symbol(name, "global", std.type, std.uniform, None, "standard", writable=writable,
                        standard=std)
        # Standard parameters are shared: cache in the outermost scope.
        ctx.scopes[0][name] = symbol
        return symbol

    def global_in_scope(self, symbol: Symbol, expr: ast.Name, ctx: BodyContext, as_target: bool) -> bool:
        """L, Cl and Ol exist only inside illuminance (surfaces) or illuminate /
        solar (lights): False (reported) elsewhere.  A light may set L outside
        them; that has no effect (``expr.no_effect``, a warning)."""
        std = symbol.standard
        if not std.only_inside or ctx.kind is None or std.only_inside in ctx.inside:
            return True
        if as_target and ctx.kind == "light" and symbol.name == "L":
            self.sink.warning("'L' set outside illuminate or solar has no effect: a light without "
                              "them is an ambient light, whose L is not used", expr.span)
            expr.no_effect = True
            return True
        where = "an illuminance statement" if std.only_inside == "illuminance" else \
            "an illuminate or solar statement"
        self.sink.error(f"'{symbol.name}' is only defined inside {where}", expr.span)
        return False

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
        if left.is_matrix or right.is_matrix:
            return self.matrix_arithmetic(op, left_expr, right_expr, span, expr)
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

    def matrix_arithmetic(self, op: str, left_expr, right_expr, span, expr) -> Type:
        """Matrices: + and - componentwise, and with a scalar * and /
        componentwise; matrix * matrix is the product, m / n is m times the
        inverse of n, x / m is x times the inverse of m (``expr.matrix_op``,
        host operations: both operands uniform)."""
        left, right = left_expr.type, right_expr.type
        both = left.is_matrix and right.is_matrix
        scalar_side = (not left.shape) or (not right.shape)
        matrix_op = None
        if op in "+-" and both:
            pass
        elif op in "*/" and scalar_side and left.is_matrix:
            pass
        elif op == "*" and scalar_side and right.is_matrix:
            pass
        elif op == "*" and both:
            matrix_op = "matmul"
        elif op == "/" and both:
            matrix_op = "matdiv"
        elif op == "/" and not left.shape and right.is_matrix:
            matrix_op = "scalar_div_matrix"
        else:
            self.sink.error(f"'{op}' between {left.friendly()} and {right.friendly()}: a matrix "
                            f"takes + and - with a matrix, * and / with a matrix or a number (a "
                            f"point is moved by transform(m, p))", span)
            return ERROR_T
        if matrix_op is not None:
            if expr is None:
                self.sink.error(f"'{op}=' on matrices: write m = m {op} n", span)
                return ERROR_T
            for side in (left_expr, right_expr):
                if side.uniform is False:
                    self.sink.error(f"a matrix product or inverse runs on the host, which computes "
                                    f"uniform matrices only; this operand is varying", side.span,
                                    list(side.varying_origin or ()))
                    return ERROR_T
            expr.matrix_op = matrix_op
        return MATRIX_T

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

    def expr_Tuple(self, expr: ast.Tuple, ctx: BodyContext, expected) -> Type:
        """``(a, b, c)``: numbers that take the type the context expects (a
        color, point, vector, normal, float[3], a matrix for 16); without a
        context a triple is a plain float[3] (arithmetic gives it the other
        operand's type)."""
        n = len(expr.elements)
        fits = expected is not None and not is_error(expected) and expected.shape == (n,)
        element = expected.scalar() if fits else None
        types = [self.check_expr(e, ctx, element) for e in expr.elements]
        self.set_uniformity(expr, expr.elements)
        if any(is_error(t) for t in types):
            return ERROR_T
        for e, t in zip(expr.elements, types):
            if not (t.is_numeric and not t.shape):
                self.sink.error(f"each value of a parenthesised list must be a number, not "
                                f"{t.friendly()}", e.span)
                return ERROR_T
        if fits and expected.is_numeric:
            return Type(expected.base, (n,), expected.attribute, spelled=expected.spelled)
        if n == 3:
            return Type(FLOAT, (3,))
        if n == 16:
            return MATRIX_T
        self.sink.error(f"a parenthesised list of {n} values needs a type here: write color(...), "
                        f"point(...), vector(...) or an array literal {{...}}", expr.span)
        return ERROR_T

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
            return self.in_color_space(expr, target, ctx)
        if target.shape and len(types) == target.shape[0] and len(target.shape) == 1:
            for arg, t in zip(expr.args, types):
                if not (t.is_numeric and not t.shape):
                    self.sink.error(f"each component of {target.friendly()}(...) must be a number, "
                                    f"not {t.friendly()}", arg.span)
                    return ERROR_T
                if target.is_fixed:
                    self.check_fixed_constants(arg, target.base)
            return self.in_color_space(expr, target, ctx)
        expected_count = f"1 or {target.shape[0]}" if target.shape else "1"
        self.sink.error(f"{target.friendly()}(...) takes {expected_count} value(s), not {len(types)}", expr.span)
        return ERROR_T

    def check_space(self, expr, target: Type) -> None:
        if expr.space is not None and not target.shape:
            self.sink.error("a coordinate space name only applies to color, point, vector and normal",
                            expr.span)

    def expr_Cast(self, expr: ast.Cast, ctx: BodyContext, expected) -> Type:
        target = self.resolve_constructor_type(expr.typespec)
        t = self.check_expr(expr.operand, ctx, None if is_error(target) else target)
        self.set_uniformity(expr, [expr.operand])
        if is_error(target) or is_error(t):
            return ERROR_T
        self.check_space(expr, target)
        self.check_assignable(expr.operand, target, expr.operand.span, f"a {target.friendly()}")
        return self.in_color_space(expr, target, ctx)

    def in_color_space(self, expr, target: Type, ctx: BodyContext) -> Type:
        """A colour written in another space (``color "hsv" (h, s, v)``) is
        converted to rgb (check_builtins.color_space_call); others are as they are."""
        if expr.space is None or expr.space == "rgb" or target.friendly() != "color":
            return target
        if isinstance(expr, ast.Constructor):
            plain = ast.Constructor(expr.span, expr.typespec, None, expr.args)
        else:
            plain = ast.Cast(expr.span, expr.typespec, None, expr.operand)
        uniform, origin = expr.uniform, expr.varying_origin
        result = self.color_space_call(expr, expr.space, plain, ctx)
        expr.uniform, expr.varying_origin = uniform, origin
        return result

    # ------------------------------------------------------------------
    # calls
    def expr_Call(self, expr: ast.Call, ctx: BodyContext, expected) -> Type:
        signature = self.functions.get(expr.name)     # a user's function wins over a SHADOWABLE built-in
        if signature is not None:
            return self.check_user_call(expr, signature, ctx)
        builtin = BUILTINS.get(expr.name)
        if builtin is None:
            for arg in expr.args:
                self.check_expr(arg, ctx, None)
            self.set_uniformity(expr, expr.args)
            if expr.name in UNAVAILABLE:
                self.sink.error(UNAVAILABLE[expr.name], expr.name_span).refusal = expr.name
            elif self.lookup(expr.name, ctx) is not None:
                self.sink.error(f"'{expr.name}' is a variable, not a function", expr.name_span)
            elif expr.name in RENDERMAN_BUILTINS:
                self.sink.error(f"'{expr.name}' is a RenderMan built-in function that pfman does not "
                                f"provide", expr.name_span)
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
        if builtin.special or builtin.prelude:
            return self.special_call(expr, builtin, ctx, expected)
        expr.callee = builtin
        types = [self.check_expr(arg, ctx, None) for arg in expr.args]
        extra = None
        if builtin.always_varying:
            extra = (Note(f"'{builtin.name}()' is varying: its result differs from pixel to pixel", expr.span),)
        self.set_uniformity(expr, expr.args, extra)
        implicit = builtin.implicit_globals
        if builtin.surface_only:
            if ctx.kind not in ("surface", None):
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
                if builtin.name in MATRIX_FUNCTIONS and expr.uniform is False:
                    self.sink.error(f"'{builtin.name}' runs on the host, which computes uniform "
                                    f"matrices only; this argument is varying",
                                    next(a.span for a in expr.args if a.uniform is False),
                                    list(expr.varying_origin or ()))
                    return ERROR_T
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
            elif kind == "matrix":
                if not t.is_matrix:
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
                return Type(FLOAT, (3,), expected.attribute, spelled=expected.spelled)
            return FLOAT_T
        if result == "void":
            return VOID_T
        if result == "string":
            return STRING_T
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


def fixed_info(expr: ast.Expr) -> widths.FixedInfo:
    """The bottom-up width of a checked fixed-point expression (see set_width)."""
    if expr.fixed_bottom_up is not None:
        return expr.fixed_bottom_up
    return widths.info_for_format(expr.type.base)

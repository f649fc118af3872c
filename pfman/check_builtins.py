"""The checker's rules for built-ins that are more than a signature.

Contract: ``BuiltinRules`` is a mixin of ``pfman.checker.Checker`` (through
pfman.check_expressions): ``special_call(expr, builtin, ctx, expected)``
checks a call of a built-in with ``builtin.special`` or ``builtin.prelude``
(pfman.builtins) and returns its type, leaving on the ``Call`` what lowering
needs:

* prelude built-ins (pfman.prelude): the definition is parsed and checked
  once per compile as a function ``__pf_...``; ``expr.callee`` becomes its
  signature and ``expr.args`` the arguments it takes (a spline's knots
  packed into one array, filterstep's width option as an argument), so the
  call is an ordinary call of a user function from then on;
* ``setcomp``/``setxcomp``...: ``expr.target`` (the variable written);
* ``option``/``attribute``/``rendererinfo``/``textureinfo``: ``expr.target``;
* texture, environment, shadow: ``expr.lookup`` = ``TextureCall`` (map name,
  channel, coordinates, options);
* ``random``: varying unless its value is stored into a variable declared
  uniform (RenderMan: "random() returns a uniform value in a uniform
  context");
* ``Du``/``Dv``: uniform (0) for a uniform argument;
* the strings (concat, format, match, printf): every argument uniform: the
  host computes them;
* ``arraylength``: ``expr.constant`` = the array's size (a resizable array's
  length at that point);
* ``push``/``pop``/``resize``/``reserve`` of a resizable array (``float a[]``):
  ``expr.target`` and ``expr.element_index`` (the element written or read).
"""
from __future__ import annotations

from dataclasses import dataclass, field

from . import ast, prelude
from .builtins import Builtin
from .diagnostics import DiagnosticSink, Note
from .lexer import tokenize
from .parser import parse_tokens
from .source import SourceFile
from .symbols import ERROR_T, BodyContext, is_error, literal_value
from .types import (COLOR_T, FLOAT, FLOAT_T, MATRIX_T, STRING_T, VECTOR_T, VOID_T, Type,
                    format_number)

#: Texture options each lookup understands (RI 3.2 15.7) and what pfman does
#: with them: "blur" and "sblur"/"tblur" average taps spread over the blur;
#: "fill" is the value of a channel the map does not have; "samples" and
#: "bias" are the shadow tests; the filter width options and "filter" have
#: no effect on pfman's one-texel lookups (a warning says so).
TEXTURE_OPTIONS = {
    "texture": ("blur", "sblur", "tblur", "fill", "width", "swidth", "twidth", "filter", "lerp",
                "samples"),
    "environment": ("blur", "fill", "width", "swidth", "twidth", "filter", "lerp", "samples"),
    "shadow": ("blur", "samples", "bias", "width", "swidth", "twidth", "filter", "fill"),
}
NO_EFFECT_OPTIONS = ("width", "swidth", "twidth", "filter", "lerp")
STRING_OPTIONS = ("filter",)
#: How many coordinate arguments each lookup takes (before its options).
LOOKUP_COORDINATES = {"texture": (0, 2, 8), "environment": (1, 4), "shadow": (1, 4)}
MATRIX_FUNCTIONS = ("determinant", "translate", "rotate", "scale")


@dataclass
class TextureCall:
    """A checked texture / environment / shadow lookup."""
    function: str
    name: ast.Expr                       # the map name (a uniform string)
    channel: ast.Expr | None             # map[channel]: the first channel read
    coords: list                         # [s, t] / [R] / [P] (or the 4-corner forms)
    options: dict = field(default_factory=dict)      # option name -> expression


class BuiltinRules:
    # ------------------------------------------------------------------ entry
    def special_call(self, expr: ast.Call, builtin: Builtin, ctx: BodyContext, expected) -> Type:
        rule = builtin.special or "prelude"
        return getattr(self, "rule_" + rule)(expr, builtin, ctx, expected)

    # ------------------------------------------------------------------ prelude
    def prelude_function(self, name: str, variant: str = ""):
        """The signature of prelude built-in ``name`` for ``variant``, parsed
        and checked on first use (pfman.prelude)."""
        fname, text, deps = prelude.definition(name, variant)
        if fname in self.functions:
            return self.functions[fname]
        for dep in deps:
            self.prelude_function(*dep)
        source = SourceFile(f"<pfman prelude: {fname}>", text)
        sink = DiagnosticSink()
        program = parse_tokens(tokenize(source, sink), sink)
        if sink.has_errors or len(program.functions) != 1:
            raise AssertionError(f"pfman.prelude's {fname} does not parse:\n{sink.render()}")
        function = program.functions[0]
        self.add_signature(function)
        self.program.items.append(function)
        self.check_body(function, None)
        return function.signature

    def call_prelude(self, expr: ast.Call, name: str, variant: str, args: list, ctx) -> Type:
        signature = self.prelude_function(name, variant)
        expr.args = args
        return self.check_user_call(expr, signature, ctx)

    def rule_prelude(self, expr, builtin, ctx, expected) -> Type:
        if not hasattr(expr, "rsl_args"):
            expr.rsl_args = list(expr.args)          # as written (expr.args is rewritten)
        args = list(expr.rsl_args)
        types = [self.check_expr(a, ctx, None) for a in args]
        if any(is_error(t) for t in types):
            return ERROR_T
        if not any(self.match_kinds(o, types) for o in builtin.overloads):
            return self.no_version(expr, builtin, types)
        name, variant = builtin.name, ""
        if name == "Deriv":
            variant = "float" if not types[0].shape else "triple"
        elif name == "fresnel":
            variant = "2" if len(args) == 5 else "4"
        elif name == "ctransform":
            spaces = [self.space_name(a, "ctransform") for a in args[:-1]]
            if None in spaces:
                return ERROR_T
            source = "rgb" if len(spaces) == 1 else spaces[0]
            variant = f"{source}>{spaces[-1]}"
            args = args[-1:]
        return self.call_prelude(expr, name, variant, args, ctx)

    def space_name(self, arg: ast.Expr, what: str) -> str | None:
        if not isinstance(arg, ast.StringLit):
            self.sink.error(f"{what} needs the colour space name as a string constant "
                            f"(one of {', '.join(prelude.COLOR_SPACES)})", arg.span)
            return None
        if arg.value not in prelude.COLOR_SPACES:
            self.sink.error(f"unknown colour space '{arg.value}'; pfman knows "
                            f"{', '.join(prelude.COLOR_SPACES)}", arg.span)
            return None
        return arg.value

    def color_space_call(self, expr: ast.Expr, space: str, value: ast.Expr, ctx) -> Type:
        """``color "hsv" (h, s, v)``: the colour ``value`` given in ``space``,
        converted to rgb (``expr.space_call``, a call of the prelude's
        conversion, is what lowering computes)."""
        if space not in prelude.COLOR_SPACES:
            self.sink.error(f"unknown colour space '{space}'; pfman knows "
                            f"{', '.join(prelude.COLOR_SPACES)}", expr.span)
            return ERROR_T
        call = getattr(expr, "space_call", None)
        if call is None:
            call = expr.space_call = ast.Call(expr.span, "ctransform", expr.span, [value])
        call.type = self.call_prelude(call, "ctransform", f"{space}>rgb", [value], ctx)
        return call.type

    # ------------------------------------------------------------------ splines
    def rule_spline(self, expr, builtin, ctx, expected) -> Type:
        if not hasattr(expr, "rsl_args"):
            expr.rsl_args = list(expr.args)          # as written (expr.args is rewritten)
        args = list(expr.rsl_args)
        basis = "catmull-rom"
        if args and isinstance(args[0], ast.StringLit):
            named = args.pop(0)
            basis = named.value
            if basis not in prelude.SPLINE_BASES:
                self.sink.error(f"unknown spline basis '{basis}'; pfman knows "
                                f"{', '.join(sorted(prelude.SPLINE_BASES))}", named.span)
                return ERROR_T
        elif args and self.check_expr(args[0], ctx, None).is_string:
            self.sink.error("spline needs its basis as a string constant such as \"bspline\"",
                            args[0].span)
            return ERROR_T
        if len(args) < 2:
            self.sink.error("spline takes a position and its knots: spline([basis,] x, k0, k1, ...)",
                            expr.span)
            return ERROR_T
        x, knots = args[0], args[1:]
        types = [self.check_expr(a, ctx, expected if i else FLOAT_T) for i, a in enumerate(args)]
        if any(is_error(t) for t in types):
            return ERROR_T
        if not (types[0].is_numeric and not types[0].shape):
            self.sink.error(f"the spline position must be a float, not {types[0].friendly()}", x.span)
            return ERROR_T
        if len(knots) == 1 and types[1].is_array and types[1].shape[:1] and types[1].is_numeric:
            count, element = types[1].shape[0], Type(FLOAT, types[1].shape[1:], types[1].attribute
                                                     if len(types[1].shape) > 1 else None)
            packed = knots[0]
        else:
            element = types[1]
            for k, t in zip(knots, types[1:]):
                if not t.is_numeric or t.shape not in ((), (3,)) or t.shape != element.shape:
                    self.sink.error(f"spline knots must all be floats or all be triples (color, "
                                    f"point...); this one is {t.friendly()}", k.span)
                    return ERROR_T
            count = len(knots)
            packed = getattr(expr, "packed_knots", None)
            if packed is None:
                packed = expr.packed_knots = ast.ArrayLit(knots[0].span.to(knots[-1].span), knots)
        if not (element.shape == () or element.shape == (3,)):
            self.sink.error(f"spline knots must be floats or triples, not {element.friendly()}",
                            knots[0].span)
            return ERROR_T
        if prelude.spline_segments(basis, count) is None:
            _, step = prelude.SPLINE_BASES[basis]
            self.sink.error(f"a {basis} spline needs 4 + {step}k knots (4, {4 + step}, "
                            f"{4 + 2 * step}...), not {count}", expr.span)
            return ERROR_T
        kind = "float" if not element.shape else (element.friendly()
                                                  if element.friendly() in ("point", "vector",
                                                                            "normal") else "color")
        if packed is not knots[0]:
            self.check_expr(packed, ctx, None)
        detail = "uniform" if packed.uniform else "varying"
        return self.call_prelude(expr, "spline", f"{basis}:{count}:{kind}:{detail}", [x, packed], ctx)

    def rule_filterstep(self, expr, builtin, ctx, expected) -> Type:
        if not hasattr(expr, "rsl_args"):
            expr.rsl_args = list(expr.args)          # as written (expr.args is rewritten)
        args = list(expr.rsl_args)
        positional, options = self.split_options(args, ("width", "filter"), "filterstep", ctx)
        if positional is None:
            return ERROR_T
        types = [self.check_expr(a, ctx, FLOAT_T) for a in positional]
        if any(is_error(t) for t in types):
            return ERROR_T
        if len(positional) not in (2, 3) or any(not (t.is_numeric and not t.shape) for t in types):
            return self.no_version(expr, builtin, types)
        width = options.get("width")
        if width is None:
            width = getattr(expr, "default_width", None)
            if width is None:
                width = expr.default_width = ast.NumberLit(expr.span, "1", 1)
        variant = "1" if len(positional) == 2 else "2"
        return self.call_prelude(expr, "filterstep", variant, positional + [width], ctx)

    # ------------------------------------------------------------------ options
    def split_options(self, args: list, known: tuple, what: str, ctx) -> tuple:
        """(positional arguments, {option: value}) of a call that ends with
        ("name", value) pairs; (None, {}) after an error (reported)."""
        first = next((i for i, a in enumerate(args) if isinstance(a, ast.StringLit)
                      and i > 0), None)
        if first is None:
            return args, {}
        positional, rest = args[:first], args[first:]
        options = {}
        for k in range(0, len(rest), 2):
            name = rest[k]
            if not isinstance(name, ast.StringLit):
                self.sink.error(f"{what}: expected an option name (a string constant) here", name.span)
                return None, {}
            if k + 1 >= len(rest):
                self.sink.error(f"{what}: option '{name.value}' has no value", name.span)
                return None, {}
            value = rest[k + 1]
            t = self.check_expr(value, ctx, None)
            if is_error(t):
                return None, {}
            if name.value not in known:
                self.sink.warning(f"{what}: unknown option '{name.value}' is ignored (pfman knows "
                                  f"{', '.join(known)})", name.span)
                continue
            if name.value in STRING_OPTIONS:
                if not t.is_string:
                    self.sink.error(f"{what}: option '{name.value}' takes a string, not "
                                    f"{t.friendly()}", value.span)
                    return None, {}
            elif not (t.is_numeric and (not t.shape or name.value == "fill")):
                self.sink.error(f"{what}: option '{name.value}' takes a number, not {t.friendly()}",
                                value.span)
                return None, {}
            if value.uniform is False and name.value not in ("blur", "sblur", "tblur", "bias"):
                self.sink.error(f"{what}: option '{name.value}' must be uniform (the host sets up "
                                f"the lookup), but this value is varying", value.span,
                                list(value.varying_origin or ()))
                return None, {}
            options[name.value] = value
        return positional, options

    # ------------------------------------------------------------------ texture maps
    def rule_texture(self, expr, builtin, ctx, expected) -> Type:
        name = builtin.name
        if not expr.args:
            self.sink.error(f"{name} needs a map name", expr.span)
            return ERROR_T
        map_arg, channel = expr.args[0], None
        if isinstance(map_arg, ast.Index):               # map[channel]
            map_arg, channel = map_arg.base, map_arg.index
        mt = self.check_expr(map_arg, ctx, STRING_T)
        if is_error(mt):
            return ERROR_T
        if not mt.is_string:
            self.sink.error(f"the first argument of {name} is the map's name, a string, not "
                            f"{mt.friendly()}", map_arg.span)
            return ERROR_T
        if channel is not None:
            ct = self.check_expr(channel, ctx, FLOAT_T)
            if is_error(ct):
                return ERROR_T
            if not (ct.is_numeric and not ct.shape) or channel.uniform is False:
                self.sink.error("a map's channel [n] must be a uniform number", channel.span)
                return ERROR_T
        coords, options = self.split_options(expr.args[1:], TEXTURE_OPTIONS[name], name, ctx)
        if coords is None:
            return ERROR_T
        types = [self.check_expr(c, ctx, None) for c in coords]
        if any(is_error(t) for t in types):
            return ERROR_T
        counts = LOOKUP_COORDINATES[name]
        want_triples = name != "texture"
        if len(coords) not in counts or any(
                (not t.is_triple) if want_triples else not (t.is_numeric and not t.shape)
                for t in types):
            shown = ", ".join(["string"] + [t.friendly() for t in types])
            forms = {"texture": "texture(name[, s, t][, s2, t2, s3, t3, s4, t4])",
                     "environment": "environment(name, direction[, three more directions])",
                     "shadow": "shadow(name, point[, three more points])"}[name]
            self.sink.error(f"no version of '{name}' takes ({shown}); it takes {forms}, then "
                            f"optional (\"option\", value) pairs", expr.span)
            return ERROR_T
        for option in options:
            if option in NO_EFFECT_OPTIONS:
                self.sink.warning(f"{name}: option '{option}' has no effect: pfman's lookups read "
                                  f"one texel per tap (no filter width)", expr.span)
        expr.callee = builtin
        expr.lookup = TextureCall(name, map_arg, channel, coords, options)
        if name == "texture" and not coords:
            for g in ("s", "t"):
                self.record_implicit_global(ctx, g, expr.name_span, via=name)
        self.set_uniformity(expr, [map_arg] + coords + list(options.values()),
                            (Note(f"'{name}()' is varying: its result differs from pixel to pixel",
                                  expr.span),))
        if expected is not None and not is_error(expected) and expected.is_triple:
            return Type(FLOAT, (3,), expected.attribute, spelled=expected.spelled)
        return FLOAT_T

    # ------------------------------------------------------------------ output arguments
    def written_argument(self, arg: ast.Expr, what: str, ctx) -> Type:
        """Check ``arg`` as a variable the call writes (and reads)."""
        if not isinstance(arg, (ast.Name, ast.Index)):
            self.sink.error(f"{what} writes its argument: pass a variable", arg.span)
            return ERROR_T
        t = self.check_expr(arg, ctx, None, as_target=True)
        symbol = self.target_symbol(arg)
        if symbol is not None:
            symbol.writes += 1
            symbol.reads += 1
        return t

    def rule_setcomp(self, expr, builtin, ctx, expected) -> Type:
        name = builtin.name
        n = len(expr.args)
        wanted = {"setcomp": (3, 4)}.get(name, (2,))
        if n not in wanted:
            self.sink.error(f"'{name}' takes {' or '.join(map(str, wanted))} arguments, got {n}",
                            expr.span)
            return ERROR_T
        target = self.written_argument(expr.args[0], name, ctx)
        rest = [self.check_expr(a, ctx, FLOAT_T) for a in expr.args[1:]]
        if is_error(target) or any(is_error(t) for t in rest):
            return ERROR_T
        matrix = n == 4
        if (matrix and not target.is_matrix) or (not matrix and not target.is_triple):
            need = "a matrix (with a row and a column)" if matrix else "a color, point, vector or normal"
            self.sink.error(f"'{name}' sets a component of {need}, not of {target.friendly()}",
                            expr.args[0].span)
            return ERROR_T
        for a, t in zip(expr.args[1:], rest):
            if not (t.is_numeric and not t.shape):
                self.sink.error(f"'{name}' takes numbers after the variable, not {t.friendly()}", a.span)
                return ERROR_T
        for a in expr.args[1:-1]:
            k = literal_value(a)
            if k is not None and (k.denominator != 1 or not 0 <= k < (4 if matrix else 3)):
                self.sink.error(f"component {format_number(k)} is out of range (0 to "
                                f"{3 if matrix else 2})", a.span)
                return ERROR_T
        expr.callee = builtin
        expr.target = expr.args[0]
        value_uniform = all(a.uniform for a in expr.args)
        symbol = self.target_symbol(expr.args[0])
        if symbol is not None:
            notes = next((a.varying_origin for a in expr.args if a.uniform is False), ()) or ()
            self.check_store_uniformity(symbol, None, expr.args[0].span, ctx, value_uniform, notes)
        expr.uniform = True
        return VOID_T

    def rule_query(self, expr, builtin, ctx, expected) -> Type:
        name = builtin.name
        n = 3 if name == "textureinfo" else 2
        if len(expr.args) != n:
            self.sink.error(f"'{name}' takes {n} arguments, got {len(expr.args)}", expr.span)
            return ERROR_T
        keys = [self.check_expr(a, ctx, STRING_T) for a in expr.args[:-1]]
        target = self.written_argument(expr.args[-1], name, ctx)
        if any(is_error(t) for t in keys) or is_error(target):
            return ERROR_T
        for a, t in zip(expr.args[:-1], keys):
            if not t.is_string:
                self.sink.error(f"'{name}' takes the name as a string, not {t.friendly()}", a.span)
                return ERROR_T
        if not (target.is_numeric or target.is_string):
            self.sink.error(f"'{name}' stores a number, an array or a string, not {target.friendly()}",
                            expr.args[-1].span)
            return ERROR_T
        symbol = self.target_symbol(expr.args[-1])
        if symbol is not None:
            self.check_store_uniformity(symbol, None, expr.args[-1].span, ctx, True, ())
        expr.callee = builtin
        expr.target = expr.args[-1]
        self.set_uniformity(expr, expr.args[:-1])
        return FLOAT_T

    # ------------------------------------------------------------------ host-only
    def rule_strings(self, expr, builtin, ctx, expected) -> Type:
        types = [self.check_expr(a, ctx, None) for a in expr.args]
        if any(is_error(t) for t in types):
            return ERROR_T
        for a in expr.args:
            if a.uniform is False:
                self.sink.error(f"'{builtin.name}' runs on the host, which computes only uniform "
                                f"values: this argument is varying (pfman cannot print or format a "
                                f"value per pixel)", a.span, list(a.varying_origin or ()))
                return ERROR_T
        for overload in builtin.overloads:
            if self.match_kinds(overload, types):
                expr.callee = builtin
                self.set_uniformity(expr, expr.args)
                return {"string": STRING_T, "float": FLOAT_T, "void": VOID_T}[overload.result]
        return self.no_version(expr, builtin, types)

    def rule_arraylength(self, expr, builtin, ctx, expected) -> Type:
        types = [self.check_expr(a, ctx, None) for a in expr.args]
        if any(is_error(t) for t in types):
            return ERROR_T
        if len(types) != 1 or not types[0].shape or types[0].is_matrix:
            self.sink.error("arraylength takes one array", expr.span)
            return ERROR_T
        expr.callee = builtin
        symbol = self.target_symbol(expr.args[0]) if isinstance(expr.args[0], ast.Name) else None
        expr.constant = symbol.count if symbol is not None and symbol.resizable else types[0].shape[0]
        expr.uniform = True
        return FLOAT_T

    def rule_resizable(self, expr, builtin, ctx, expected) -> Type:
        """push, pop, resize, reserve on an array declared ``a[]``: the length
        at each point must be known at compile time, so they may not run in a
        loop, a conditional or a light loop; the array's size is the most it
        holds (pfman.checker sizes it on a second pass)."""
        name = builtin.name
        wanted = 1 if name == "pop" else 2
        if len(expr.args) != wanted:
            self.sink.error(f"'{name}' takes {wanted} argument(s), got {len(expr.args)}", expr.span)
            return ERROR_T
        arg = expr.args[0]
        symbol = self.lookup(arg.name, ctx) if isinstance(arg, ast.Name) else None
        if symbol is None or not symbol.resizable:
            self.check_expr(arg, ctx, None)
            self.sink.error(f"'{name}' needs an array declared resizable, as float a[] = ... or "
                            f"float a[]", arg.span)
            return ERROR_T
        target = self.written_argument(arg, name, ctx)
        if is_error(target):
            return ERROR_T
        if ctx.loops or ctx.branches or ctx.control or ctx.inside:
            self.sink.error(f"'{name}' inside a loop or a conditional: the length of '{symbol.name}' "
                            f"would not be known at compile time (pfman sizes every array "
                            f"statically)", expr.span)
            return ERROR_T
        expr.callee = builtin
        expr.target = arg
        element = target.element()
        if name == "pop":
            if symbol.count == 0:
                self.sink.error(f"pop() of '{symbol.name}', which is empty here", expr.span)
                symbol.max_count = max(symbol.max_count, 1)      # (no follow-on size error)
                return ERROR_T
            symbol.count -= 1
            expr.element_index = symbol.count
            self.set_uniformity(expr, [arg])
            return element
        value = expr.args[1]
        t = self.check_expr(value, ctx, element if name == "push" else FLOAT_T)
        if is_error(t):
            return ERROR_T
        if name == "push":
            self.check_assignable(value, element, value.span, f"an element of '{symbol.name}'")
            expr.element_index = symbol.count
            symbol.count += 1
            self.check_store_uniformity(symbol, value, arg.span, ctx)
        else:
            n = literal_value(value)
            if n is None or n.denominator != 1 or n < 0:
                self.sink.error(f"'{name}' needs a constant length (pfman sizes every array "
                                f"statically)", value.span)
                return ERROR_T
            if name == "resize":
                symbol.count = int(n)
        symbol.max_count = max(symbol.max_count, symbol.count)
        expr.uniform = True
        return VOID_T

    def rule_random(self, expr, builtin, ctx, expected) -> Type:
        if expr.args:
            self.sink.error(f"random takes no arguments, got {len(expr.args)}", expr.span)
            return ERROR_T
        expr.callee = builtin
        if ctx.uniform_target:
            expr.uniform = True
        else:
            self.set_uniformity(expr, [], (Note("'random()' is varying: a different number at "
                                                "every pixel (it is uniform only where it is "
                                                "stored into a uniform variable)", expr.span),))
        if expected is not None and not is_error(expected) and expected.is_triple:
            return Type(FLOAT, (3,), expected.attribute, spelled=expected.spelled)
        return FLOAT_T

    def rule_derivative(self, expr, builtin, ctx, expected) -> Type:
        types = [self.check_expr(a, ctx, None) for a in expr.args]
        if any(is_error(t) for t in types):
            return ERROR_T
        if len(types) != 1 or not types[0].is_numeric or types[0].shape not in ((), (3,)):
            return self.no_version(expr, builtin, types)
        expr.callee = builtin
        self.set_uniformity(expr, expr.args)
        if expr.uniform is False:
            self.record_implicit_global(ctx, "du" if builtin.name == "Du" else "dv",
                                        expr.name_span, via=builtin.name)
        t = types[0]
        if not t.shape:
            return FLOAT_T
        if t.attribute == "transform_as_point":
            return VECTOR_T
        return Type(FLOAT, (3,), t.attribute, spelled=t.spelled)

    # ------------------------------------------------------------------ helpers
    def match_kinds(self, overload, types) -> bool:
        kinds = list(overload.params)
        if overload.variadic and len(types) > len(kinds):
            kinds += [kinds[-1]] * (len(types) - len(kinds))
        if len(kinds) != len(types):
            return False
        for kind, t in zip(kinds, types):
            ok = {"float": t.is_numeric and not t.shape, "num": t.is_numeric,
                  "triple": t.is_triple, "string": t.is_string, "matrix": t.is_matrix,
                  "any": not t.is_void and not t.is_bool, "var": True}[kind]
            if not ok:
                return False
        return True

    def no_version(self, expr, builtin, types) -> Type:
        shown = ", ".join(t.friendly() for t in types)
        self.sink.error(f"no version of '{builtin.name}' takes ({shown}); it takes "
                        f"{builtin.describe_overloads()}", expr.span)
        return ERROR_T


__all__ = ["BuiltinRules", "TextureCall", "MATRIX_FUNCTIONS", "COLOR_T", "MATRIX_T"]

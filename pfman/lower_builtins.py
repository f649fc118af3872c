"""Lowering of the built-ins that are more than one ``call`` op (a mixin of
pfman.lower's ``_Lowerer``).

Contract: ``lower_builtin(e)`` lowers a checked call of one of ``LOWERED``
(pfman.check_builtins left what it needs on the node) to IR ops:

* ``setcomp(c, i, v)``, ``setxcomp(c, v)``...: an ``insert`` into the variable
  (a matrix's (row, column) is element 4 * row + column);
* ``option(name, v)`` and the other queries: host ops (callee_kind "host",
  pfman.host.query) -- ``found = query_found(...)``; ``if (found) v =
  query_value(...)``; the call's value is ``found`` (RenderMan leaves ``v``
  alone when the answer is unknown);
* ``concat``, ``format``, ``match``, ``printf``: host ops (uniform only);
* ``random()``: a host op when uniform, else a varying ``call random``
  (sim ``PixelRandom``);
* ``Du(x)``, ``Dv(x)``: 0 for a uniform x, else ``call Du (x, du)``
  (pfman.neighbours: a neighbour difference divided by du);
* ``noise``/``cellnoise`` with a triple result: three scalar calls at the
  argument shifted by ``NOISE_OFFSETS`` (one per component), built into the
  triple;
* texture, environment, shadow: one ``call`` with args (map name, the
  coordinates, the channel if given, the option values) and
  ``attrs["lookup"]`` saying which is which (pfman.codegen_maps emits the
  lookups);
* transform, vtransform, ntransform: ``call transform`` with args (from
  space, to space or matrix, value) and ``attrs["how"]`` point / vector /
  normal; a point/vector/normal constructor with a space is a transform
  from that space to "current" (``spaced``), and a parameter default
  written in a space folds to its value there, the generated code taking it
  to current space with the frame (``fold_spaced_default``); ``matrix m =
  x`` is x times the identity (``scalar_matrix``);
* ``arraylength``: a constant;
* ``push(a, v)``: an insert at the element the checker counted, ``pop(a)`` a
  read of it (resize and reserve only change the checker's count).
"""
from __future__ import annotations

from fractions import Fraction

from . import ast
from .ir import Block, Const, If
from .types import BOOL_T, FLOAT, FLOAT_T, MATRIX_T, STRING_T, Type

#: Component k of a triple-valued noise or cellnoise is the scalar function
#: at the argument shifted by NOISE_OFFSETS[k] (each coordinate; our choice:
#: far apart in the 256-cell lattice, so the components are unrelated).
NOISE_OFFSETS = (Fraction(0), Fraction(7751, 100), Fraction(15313, 100))

HOST_QUERIES = ("option", "attribute", "rendererinfo", "textureinfo")
HOST_STRINGS = ("concat", "format", "match", "printf")
LOWERED = frozenset(("comp", "xcomp", "ycomp", "zcomp", "push", "pop", "resize", "reserve",
                     "setcomp", "setxcomp", "setycomp", "setzcomp", "random", "Du", "Dv",
                     "texture", "environment", "shadow", "transform", "vtransform", "ntransform",
                     "arraylength") + HOST_QUERIES + HOST_STRINGS)
TRANSFORM_KIND = {"transform": "point", "vtransform": "vector", "ntransform": "normal"}


def ir_type(expr) -> Type:
    """An expression's IR type: its checked type, with the width pass's stored
    format (``fixed_final``) for fixed point."""
    t = expr.type
    if t is not None and t.is_fixed and expr.fixed_final is not None:
        return Type(expr.fixed_final, t.shape, t.attribute, t.unit)
    return t


def transform_how(t) -> str:
    """How a value of type ``t`` moves between spaces: point, vector, normal, matrix."""
    if t.is_matrix:
        return "matrix"
    return {"transform_as_vector": "vector", "transform_as_normal": "normal"}.get(t.attribute, "point")


class BuiltinLowering:
    def lower_builtin(self, e):
        name = e.name
        if name in ("comp", "xcomp", "ycomp", "zcomp"):
            return self.lower_comp(e)
        if name.startswith("set"):
            return self.lower_setcomp(e)
        if name in HOST_QUERIES:
            return self.lower_query(e)
        if name in HOST_STRINGS:
            args = [self.expr(a) for a in e.args]
            t = FLOAT_T if name in ("match", "printf") else STRING_T
            return self.emit("call", t, True, args, e.span, callee=name, callee_kind="host")
        if name == "arraylength":
            return Const(Fraction(e.constant), FLOAT_T)
        if name in ("push", "pop", "resize", "reserve"):
            return self.lower_resizable(e)
        if name == "random":
            t = self.ir_type(e)
            if e.uniform:
                return self.emit("call", t, True, [], e.span, callee="random", callee_kind="host")
            return self.emit("call", t, False, [], e.span, callee="random", callee_kind="builtin")
        if name in ("Du", "Dv"):
            return self.lower_derivative(e)
        if name in ("texture", "environment", "shadow"):
            return self.lower_lookup(e)
        if name in TRANSFORM_KIND:
            args = [self.expr(a) for a in e.args]
            if len(args) == 2:
                args = [Const("current", STRING_T)] + args
            return self.transform_op(args, TRANSFORM_KIND[name], e)
        raise AssertionError(f"lower_builtin: {name}")

    def ir_type(self, e):
        return ir_type(e)

    # ------------------------------------------------------------------ transforms
    def transform_op(self, args, how: str, e, result_type=None):
        """``call transform (from, to, value)`` (``to`` a space name or a matrix)."""
        t = result_type or self.ir_type(e)
        *spaces, value = args
        value = self.to_float(value, e.uniform, e.span)
        if not e.uniform:
            value = self.on_array(value, e.span)
        return self.emit("call", t, e.uniform, spaces + [value], e.span, callee="transform",
                         callee_kind="builtin", how=how)

    # ------------------------------------------------------------------ spaces and matrices
    def spaced(self, e, value, t):
        """``point "shader" (...)``: the value, given in that space, in current space."""
        if t.shape != (3,) and not t.is_matrix:
            return value
        value = self.convert(value, t, e.uniform, e.span)
        return self.transform_op([Const(e.space, STRING_T), Const("current", STRING_T), value],
                                 transform_how(t), e, t)

    def scalar_matrix(self, operand, uniform, span):
        if isinstance(operand, Const):
            zero = Fraction(0)
            return self.convert(Const(tuple(operand.value if k % 5 == 0 else zero for k in range(16)),
                                      MATRIX_T), MATRIX_T, uniform, span)
        operand = self.to_float(operand, uniform, span)
        if operand.uniform:
            value = self.emit("call", MATRIX_T, True, [operand], span, callee="scalar_matrix",
                              callee_kind="builtin")
            return self.convert(value, MATRIX_T, uniform, span)
        zero = Const(Fraction(0), FLOAT_T)
        return self.build([operand if k % 5 == 0 else zero for k in range(16)], MATRIX_T, False, span)

    def fold_spaced_default(self, expr) -> tuple:
        """(Const or None, space): a default written in a named space, such as
        ``point "shader" (0, 0, 0)``, folds to its value in that space, and
        ``space`` = (space name, how) tells the generated code to take it to
        current space with the frame's matrix (pfman.codegen); other defaults
        fold as ``fold_default`` does, with space None."""
        space = getattr(expr, "space", None)
        if isinstance(expr, (ast.Constructor, ast.Cast)) and space and space != "rgb" \
                and getattr(expr, "space_call", None) is None:
            t = ir_type(expr)
            how = transform_how(t)
            expr.space = None
            try:
                value = self.fold_default(expr)
            finally:
                expr.space = space
            if value is not None and (t.is_matrix or t.shape == (3,)):
                return value, (space, how)
        return self.fold_default(expr), None

    # ------------------------------------------------------------------ components
    def component_index(self, e, values):
        """The element number of xcomp/ycomp/zcomp, comp(c, i) or comp(m, row, column)."""
        if e.name not in ("comp", "setcomp"):            # xcomp, setycomp...
            letter = e.name[3] if e.name.startswith("set") else e.name[0]
            return Const(Fraction("xyz".index(letter)), FLOAT_T)
        if len(values) >= 2 and (e.name == "comp" and len(values) == 2 or
                                 e.name == "setcomp" and len(values) == 3):
            row, column = values[0], values[1]
            if isinstance(row, Const) and isinstance(column, Const):
                return Const(row.value * 4 + column.value, FLOAT_T)
            uniform = (isinstance(row, Const) or row.uniform) and \
                (isinstance(column, Const) or column.uniform)
            four = self.binary("*", row, Const(Fraction(4), FLOAT_T), FLOAT_T, uniform, e.span)
            return self.binary("+", four, column, FLOAT_T, uniform, e.span)
        return values[0]

    def lower_comp(self, e):
        base = self.expr(e.args[0])
        index = self.component_index(e, [self.expr(a) for a in e.args[1:]])
        return self.index_value(base, index, self.ir_type(e), e.uniform, e.span)

    # ------------------------------------------------------------------ setcomp
    def lower_setcomp(self, e):
        values = [self.expr(a) for a in e.args[1:]]
        base = self.expr(e.target)
        index = self.component_index(e, values)
        element = base.type.element()
        value = self.convert(values[-1], element, base.uniform, e.span)
        if not base.uniform:
            value = self.on_array(value, e.span)
            index = self.varying_index(index, e.span)
        new = self.emit("insert", base.type, base.uniform, [base, index, value], e.span)
        self.store(e.target, new, e.span)
        return None

    # ------------------------------------------------------------------ resizable arrays
    def lower_resizable(self, e):
        """push: an insert at the element the checker counted; pop: a read of
        it; resize and reserve change only the checker's count."""
        if e.name in ("resize", "reserve"):
            return None
        base = self.expr(e.target)
        index = Const(Fraction(e.element_index), FLOAT_T)
        if e.name == "pop":
            return self.index_value(base, index, self.ir_type(e), base.uniform, e.span)
        value = self.convert(self.expr(e.args[1]), base.type.element(), base.uniform, e.span)
        if not base.uniform:
            value = self.on_array(value, e.span)
        new = self.emit("insert", base.type, base.uniform, [base, index, value], e.span)
        self.store(e.target, new, e.span)
        return None

    # ------------------------------------------------------------------ queries
    def lower_query(self, e):
        keys = [self.expr(a) for a in e.args[:-1]]
        name = Const(e.name, STRING_T)
        found = self.emit("call", FLOAT_T, True, [name] + keys, e.span, callee="query_found",
                          callee_kind="host")
        cond = self.emit("ne", BOOL_T, True, [found, Const(Fraction(0), FLOAT_T)], e.span)
        target_type = self.ir_type(e.target)
        outer, self.block = self.block, Block()
        value = self.emit("call", Type(target_type.base, target_type.shape, target_type.attribute),
                          True, [name] + keys, e.span, callee="query_value", callee_kind="host")
        self.store(e.target, value, e.span)
        then, self.block = self.block, outer
        self.block.append(If(cond, then, Block(), False, span=e.span))
        return found

    # ------------------------------------------------------------------ derivatives
    def lower_derivative(self, e):
        t = self.ir_type(e)
        if e.uniform:
            zero = Fraction(0)
            return Const(tuple(zero for _ in range(t.shape[0])) if t.shape else zero, t)
        x = self.on_array(self.to_float(self.expr(e.args[0]), False, e.span), e.span)
        spacing = self.on_array(self.global_value("du" if e.name == "Du" else "dv", e.span), e.span)
        return self.emit("call", t, False, [x, spacing], e.span, callee=e.name, callee_kind="builtin")

    # ------------------------------------------------------------------ noise
    def triple_noise(self, e, args):
        """noise/cellnoise with a triple result: one scalar call per component."""
        t = self.ir_type(e)
        scalar = FLOAT_T
        parts = []
        for k, offset in enumerate(NOISE_OFFSETS):
            shifted = []
            for a in args:
                shifted.append(a if offset == 0 else self.binary(
                    "+", a, Const(offset, FLOAT_T) if not a.type.shape else
                    Const((offset,) * a.type.shape[0], a.type), a.type, e.uniform, e.span))
            if not e.uniform:
                shifted = [self.on_array(a, e.span) for a in shifted]
            parts.append(self.emit("call", scalar, e.uniform, shifted, e.span, callee=e.name,
                                   callee_kind="mathlib"))
        return self.build(parts, t, e.uniform, e.span)

    # ------------------------------------------------------------------ texture maps
    def lower_lookup(self, e):
        lookup = e.lookup
        name = self.expr(lookup.name)
        coords = [self.expr(c) for c in lookup.coords]
        if lookup.function == "texture" and not coords:
            coords = [self.global_value(g, e.span) for g in ("s", "t")]
        coords = [self.on_array(self.to_float(c, False, e.span), e.span) for c in coords]
        args = [name] + coords
        if lookup.channel is not None:
            args.append(self.to_float(self.expr(lookup.channel), True, e.span))
        for option, value_expr in lookup.options.items():
            value = self.expr(value_expr)
            if not value.type.is_string:
                value = self.to_float(value, value_expr.uniform, e.span)
                if not (isinstance(value, Const) or value.uniform):
                    value = self.on_array(value, e.span)
            args.append(value)
        # every operand is in args (SSA renames args only); attrs say which is which
        layout = {"coords": len(coords), "channel": lookup.channel is not None,
                  "options": tuple(lookup.options)}
        extra = {}
        if lookup.function == "texture" and "blur" in lookup.options:
            extra["scratch_as"] = "texture_blur"           # the taps' working bytes
        return self.emit("call", self.ir_type(e), False, args, e.span, callee=lookup.function,
                         callee_kind="builtin", lookup=layout, **extra)


__all__ = ["BuiltinLowering", "LOWERED", "NOISE_OFFSETS", "FLOAT"]

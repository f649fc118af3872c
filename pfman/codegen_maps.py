"""Code generation of the RenderMan built-ins that pfman.codegen's core does
not emit (a mixin of its ``_Gen``): derivatives, varying random numbers,
varying lookups in uniform tables, texture / environment / shadow maps,
coordinate-system transforms and componentwise math on triples.

Contract: ``special_call(op) -> bool`` emits a varying ``call`` op it knows
(True) or leaves it to the core (False); ``table_index(op)`` emits a varying
index into a uniform array.  The instructions (sim.isa) and their costs:

* ``Du(x)`` / ``Dv(x)``: per component ``NeighbourDifference(x, "x" / "y")``
  into the result, then ``FloatBinary div`` by du / dv (sim.neighbours);
* varying ``random()``: ``PixelRandom`` per component, each with the next
  seed of the generation (pfman.host_frame.random_seed);
* ``a[i]`` with a uniform array ``a`` and a varying ``i``: ``TableLookup``
  (the host sends the entries: nothing of the array in pixel memory);
* texture / environment / shadow: pfman.host_frame's ``emit_texture`` and
  ``emit_map`` at generation time (they depend on what texture memory holds
  and on the option values);
* transform: pfman.host_frame.emit_transform at generation time (the matrix
  of the frame's coordinate systems; identity: a copy);
* a mathlib function with a triple result (``pow(color, float)``): one
  ``MathCall`` per component, scalars repeated.
"""
from __future__ import annotations

from sim import isa as _isa

from .host import count
from .ir import Const

F32 = _isa.FLOAT32


class MapsCodegen:
    def scratch_address(self, op):
        """The address of ``op``'s call scratch (pfman.scratch), or None."""
        lt = self.alloc.lifetimes
        point = lt.op_point.get(id(op))
        slot = self.alloc.scratch.get(point)
        return None if slot is None else slot[0] + self.base

    def option_source(self, op, names, name, default) -> str:
        """Python source of a lookup option's (uniform) value."""
        layout = op.attrs["lookup"]
        start = 1 + layout["coords"] + (1 if layout["channel"] else 0)
        if name not in layout["options"]:
            return repr(default)
        value = op.args[start + layout["options"].index(name)]
        if not (isinstance(value, Const) or value.uniform):
            self.fail(f"a varying '{name}' option is not supported: give a uniform value", op.span)
        return f"float(h.broadcast_value({self.host(value)}, 0))"

    def special_call(self, op) -> bool:
        name = op.attrs.get("callee")
        r = op.result
        if name in ("Du", "Dv"):
            x, spacing = op.args
            axis = "x" if name == "Du" else "y"
            for i in range(count(r.type)):
                self.e(_isa.NeighbourDifference(self.elem(r, i), self.elem(x, i), axis, F32))
                self.e(_isa.FloatBinary("div", self.elem(r, i), self.elem(r, i),
                                        self.addr(spacing), F32))
            return True
        if name == "random" and op.attrs.get("callee_kind") == "builtin":
            for i in range(count(r.type)):
                self.w(f"E(PixelRandom({self.elem(r, i)}, h.random_seed(CTX)))")
            return True
        if name in ("texture", "environment", "shadow") and "lookup" in op.attrs:
            self.map_lookup(op)
            return True
        if name == "transform":
            source, target, value = op.args
            how = op.attrs["how"]
            dst = tuple(self.elem(r, i) for i in range(count(r.type)))
            src = tuple(self.elem(value, i) for i in range(count(value.type)))
            self.w(f"h.emit_transform(E, CTX, {how!r}, {self.host(source)}, {self.host(target)}, "
                   f"{src!r}, {dst!r}, {self.scratch_address(op)!r})")
            return True
        if op.attrs.get("callee_kind") == "mathlib" and count(r.type) > 1:
            for i in range(count(r.type)):
                comps = tuple(self.elem(a, i) for a in op.args)
                self.e(_isa.MathCall(name, self.elem(r, i), comps, variant=self.variant))
            return True
        return False

    def map_lookup(self, op) -> None:
        name = op.attrs["callee"]
        layout = op.attrs["lookup"]
        r = op.result
        tex = self.host(op.args[0])
        coords = op.args[1:1 + layout["coords"]]
        channel = "0"
        if layout["channel"]:
            channel = f"int(h.broadcast_value({self.host(op.args[1 + layout['coords']])}, 0))"
        dst = tuple(self.elem(r, i) for i in range(count(r.type)))
        fill = self.option_source(op, layout, "fill", 0.0)
        if name == "texture":
            if len(coords) != 2:
                self.fail("texture() with four coordinate pairs (filtered lookup) is not "
                          "supported yet", op.span)
            s, t = (self.comps(c)[0] for c in coords)
            blur = self.option_source(op, layout, "blur", 0.0)
            self.w(f"h.emit_texture(E, CTX, {tex}, {dst!r}, {s}, {t}, {channel}, {fill}, {blur}, "
                   f"{self.scratch_address(op)!r})")
            return
        if len(coords) != 1:
            self.fail(f"{name}() with four directions (filtered lookup) is not supported yet",
                      op.span)
        point = self.comps(coords[0])
        samples = self.option_source(op, layout, "samples", 1)
        blur = self.option_source(op, layout, "blur", 0.0)
        bias = self.option_source(op, layout, "bias", 0.0)
        self.w(f"h.emit_map(E, CTX, {name!r}, {tex}, {dst!r}, {point!r}, {channel}, {fill}, "
               f"{samples}, {blur}, {bias})")

    def table_index(self, op) -> None:
        """``a[i]``: a uniform array ``a``, a varying integer index ``i``."""
        a, i = op.args
        entries = a.type.shape[0]
        components = count(a.type) // entries
        fmt = self.elem_format(op.result.type)
        self.w(f"E(TableLookup({self.addr(op.result)}, {self.addr(i)}, "
               f"{self.index_fmt(i, op)!r}, h.table({self.host(a)}, {entries}, {components}), "
               f"{fmt!r}, {components}))")

"""SSA construction for the structured pfman IR (seed 6.3.3, Figure 10).

Contract: `to_ssa(shader)` rewrites an `IRShader` from pfman.lower in place
and returns it.  Afterwards

* every local-variable Value (kind "var") is the result of exactly one op;
  the new Values are named ``<variable>.<n>`` and keep ``var``/``symbol``,
  and ``origin`` points at the pre-SSA variable Value;
* where control flow joins, a ``phi`` op chooses the reaching definition:
  after an `If` (``If.phis``: args [from then, from else]) and at the header
  of a `Loop` / `Illuminance` / `Illuminate` (``phis``: args [from before the
  region, from the end of the body/step]) -- only for variables visible
  before the region whose definitions differ along the paths (a variable
  declared inside an arm or a loop body gets none);
* ``declare`` ops are dropped; a use that no definition reaches reads `UNDEF`,
  except the array operand of an ``insert`` (an element store into a declared,
  never assigned array), which reads a zero `Const` ``(0,)`` (every element 0;
  codegen broadcasts it);
* parameters, standard globals and temporaries are untouched (they are
  assigned once already, or are fixed storage written by ``output`` ops).

Method: renaming along the structured control flow, the special case of
Braun et al., "Simple and Efficient Construction of Static Single Assignment
Form" (CC 2013) for programs without goto: the current definition of each
variable is tracked while walking the code in order; at an if-join the
definitions from the two arms are compared; at a loop header a phi is placed
for each variable assigned anywhere in the loop (Cytron et al.'s iterated
dominance frontier of a structured loop is its header) and its back-edge
operand is filled in after the body is renamed.  No copies are propagated,
so the SSA is "conventional": the Values of one phi web never interfere and
can share one location -- the merge of Figure 10c (pfman.allocate does it).
"""
from __future__ import annotations

from fractions import Fraction

from .ir import UNDEF, Block, Const, If, IRShader, Loop, Op, Value, sub_blocks, walk_ops


class _Renamer:
    def __init__(self):
        self.versions: dict = {}

    def new_version(self, var: Value, span) -> Value:
        n = self.versions.get(id(var), 0) + 1
        self.versions[id(var)] = n
        value = Value(var.type, var.uniform, "var", var.var, var.symbol, span or var.span,
                      name=f"{var.var}.{n}")
        value.origin = var
        return value

    def use(self, arg, cur):
        if isinstance(arg, Value) and arg.kind == "var" and not hasattr(arg, "origin"):
            return cur.get(id(arg), UNDEF)
        return arg

    def block(self, block: Block, cur: dict) -> None:
        items = []
        for item in block.items:
            if isinstance(item, Op):
                if item.opcode == "declare":
                    cur[id(item.args[0])] = UNDEF
                    continue
                item.args = [self.use(a, cur) for a in item.args]
                if item.opcode == "insert" and item.args[0] is UNDEF:
                    # the first element store into a declared, unassigned array:
                    # the other elements are undefined; they start as 0
                    item.args[0] = Const((Fraction(0),), item.result.type)
                result = item.result
                if result is not None and result.kind == "var" and not hasattr(result, "origin"):
                    item.result = self.new_version(result, item.span)
                    cur[id(result)] = item.result
                items.append(item)
            elif isinstance(item, If):
                self.if_(item, cur)
                items.append(item)
            else:
                self.loop(item, cur)
                items.append(item)
        block.items = items

    def if_(self, region: If, cur: dict) -> None:
        region.cond = self.use(region.cond, cur)
        then_cur, else_cur = dict(cur), dict(cur)
        self.block(region.then, then_cur)
        self.block(region.else_, else_cur)
        region.phis = []
        for key, before in list(cur.items()):
            a, b = then_cur[key], else_cur[key]
            if a is b:
                cur[key] = a
                continue
            var = _variable(before, a, b)
            phi = Op("phi", self.new_version(var, region.span), [a, b], {}, region.span)
            region.phis.append(phi)
            cur[key] = phi.result

    def loop(self, region, cur: dict) -> None:
        if not isinstance(region, Loop):
            region.args = [self.use(a, cur) for a in region.args]
            if getattr(region, "category", None) is not None:
                region.category = self.use(region.category, cur)
        assigned = _assigned(region)
        region.phis = []
        for key in [k for k in cur if k in assigned]:
            var = assigned[key]
            phi = Op("phi", self.new_version(var, region.span), [cur[key], None], {}, region.span)
            region.phis.append(phi)
            cur[key] = phi.result
        if isinstance(region, Loop):
            self.block(region.cond_block, cur)
            region.cond = self.use(region.cond, cur)
            exit_cur = dict(cur)
            self.block(region.body, cur)
            self.block(region.step, cur)
        else:
            self.block(region.body, cur)
            exit_cur = None
        for phi in region.phis:
            phi.args[1] = cur[id(phi.result.origin)]
        if exit_cur is None:
            exit_cur = {k: v for k, v in cur.items()}
            for phi in region.phis:
                exit_cur[id(phi.result.origin)] = phi.result
        cur.clear()
        cur.update(exit_cur)


def _variable(*candidates) -> Value:
    for c in candidates:
        if isinstance(c, Value):
            return c.origin
    raise AssertionError("a phi needs at least one defined operand")


def _assigned(region) -> dict:
    """id(pre-SSA variable) -> variable, for every variable an op in `region` writes."""
    out = {}
    for sub in sub_blocks(region):
        for op in walk_ops(sub):
            if op.result is not None and op.result.kind == "var" and not hasattr(op.result, "origin"):
                out[id(op.result)] = op.result
    return out


def to_ssa(shader: IRShader) -> IRShader:
    """Rename `shader` into SSA form in place (see the module docstring)."""
    _Renamer().block(shader.body, {})
    return shader


def check_ssa(shader: IRShader) -> list:
    """Problems with the SSA invariants (empty when it is well formed): every
    Value assigned at most once, every op's operands defined earlier in program
    order (loop-header phis may read their back-edge value later), phis only in
    region join/header lists."""
    problems = []
    defined: set = set()
    for v in list(shader.globals.values()) + [p.value for p in shader.params]:
        defined.add(id(v))
    back_edges = []

    def visit(block: Block, phi_ok=False):
        for item in block.items:
            if isinstance(item, Op):
                check(item, False)
                continue
            if not isinstance(item, If):
                for a in getattr(item, "args", []):
                    use(a, item)
                for phi in item.phis:
                    use(phi.args[0], phi)
                    back_edges.append(phi)
                    define(phi)
            else:
                use(item.cond, item)
            for sub in sub_blocks(item):
                visit(sub)
            if isinstance(item, Loop):
                use(item.cond, item) if item.cond is not None else None
            if isinstance(item, If):
                for phi in item.phis:
                    check(phi, True)

    def use(arg, where):
        if isinstance(arg, Value) and arg.kind in ("var", "temp") and id(arg) not in defined:
            problems.append(f"{arg.name} is used before it is defined (in {_describe(where)})")

    def define(op):
        if id(op.result) in defined:
            problems.append(f"{op.result.name} is assigned more than once")
        defined.add(id(op.result))

    def check(op, phi_ok):
        if op.opcode == "phi" and not phi_ok:
            problems.append(f"phi {op.result.name} outside a join")
        for a in op.args:
            use(a, op)
        if op.result is not None and op.result.kind in ("var", "temp"):
            define(op)

    visit(shader.body)
    for phi in back_edges:
        use(phi.args[1], phi)
    return problems


def _describe(where) -> str:
    if isinstance(where, Op):
        return f"{where.opcode} -> {where.result.name if where.result else '-'}"
    return type(where).__name__

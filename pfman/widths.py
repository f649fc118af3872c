"""Fixed-point width inference (seed section 6.3.2).

Contract: all rules for the sizes of fixed-point intermediate results live here.

A `FixedInfo` is a width fixed<size,exp> plus the exact value range [lo, hi]
(Fractions) that the expression can take.  Ranges, not just formats, are
propagated, so (a+b)+c with 14-bit a, b, c needs 16 bits, not 17.  The checker
leaves it on each fixed-point expression as ``fixed_bottom_up``; a bottom-up
width may exceed 64 bits (keeping all precision), a stored ``fixed_final``
format may not (an error names the expression).

BOTTOM-UP pass (run by the checker while it types each expression; keeps all
available precision):
  variable / parameter   its declared format; range = the full format range
  literal                smallest format that holds it exactly, exp >= 0
                         (integers get exp 0; 0.75 -> unsigned fixed<2,2>);
                         lo = hi = the value.  A literal only becomes fixed when
                         it meets a fixed operand; alone it is a float constant.
  a + b, a - b           exp = max(exp_a, exp_b); range from interval arithmetic;
                         size = smallest that holds the range at that exp
                         (fixed<14,0> + fixed<14,0> -> fixed<15,0>)
  a * b                  exp = exp_a + exp_b; range = interval product; for
                         full-range operands the size is size_a + size_b
  -a                     range [-hi, -lo]: a signed n-bit value grows to n+1 bits
  a / b                  (our rule; the paper gives none) exp = exp_a - exp_b + size_b,
                         size = size_a + size_b (+1 if only b is signed): the
                         quotient keeps size_b more fractional bits than a/b's
                         natural exponent; range bounded by max|a| / min|b|
  a % b, mod(a, b)       floored modulo (result has b's sign): exp = max, range
                         [0, max b) for positive b, symmetric otherwise
  c ? a : b              exp = max, range = union
  abs, sign, floor, ceil, min, max, clamp   exact ranges (see builtin_info)
  float with fixed       float (no fixed-point result)
  every other builtin    float (fixed arguments are converted)

TOP-DOWN pass (`trim_program`, after checking): each fixed-point expression
gets `fixed_final`, which may have fewer HIGH bits than its bottom-up format.
The semantics of storing into a fixed<S,E> destination is wrap-around (two's
complement, modulo 2**(S-E) in real units) after truncating bits below 2**-E.
Define for each expression a limit H (a power of two in real units; None =
unlimited): only bits of weight < 2**H can influence what the consumer keeps.
  * store into fixed<S,E> (assignment, initialiser, `+=`/`-=` operand, return,
    argument to a fixed parameter): H = S - E
  * `*=` operand with destination exp E_d: H = (S - E) + E_d
  * a + b, a - b, -a, +a, c ? a : b (branches): children get the same H
  * a * b: a gets H + exp_b, b gets H + exp_a (bits of a with weight >= 2**(H+exp_b)
    only produce product bits of weight >= 2**H)
  * anything else (/, %, comparisons, conditions, indices, calls other than
    the store cases, conversions to float, builtins): children unlimited
  A node with exp e and limit H is trimmed to size min(bottom_up_size, max(1, H + e)).
  This never changes the stored value: + - * on two's-complement integers
  commute with reduction modulo 2**k, and the store reduces modulo 2**H anyway.
  LOW (fraction) bits are never trimmed from an intermediate: a carry out of
  discarded low bits can change kept bits, so only the final conversion at the
  consumer (which truncates them anyway) drops them.
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from . import ast
from .types import FixedFormat, format_number, max_value, min_value

#: The most bits a fixed-point value may have where it is stored (fixedfloat's
#: FixedFormat: the PE's words); bottom-up widths may exceed it.
MAX_STORED_BITS = 64
#: Literals are searched for an exact binary form up to this many fractional bits.
MAX_LITERAL_EXP = 64


@dataclass(frozen=True)
class FixedInfo:
    """The bottom-up width of a fixed-point expression: ``size`` bits (signed or
    not) at exponent ``exp``, and the exact range [lo, hi] its value can take.
    Not a storage format: ``size`` may exceed 64 (an intermediate result that
    keeps all available precision); ``format`` is the FixedFormat of a width
    that fits, and the top-down pass (``trim_program``) gives every expression
    a stored ``fixed_final`` of at most 64 bits."""

    size: int
    exp: int
    signed: bool
    lo: Fraction
    hi: Fraction

    @property
    def name(self) -> str:
        """``fixed<size,exp>`` as the language spells it (any size)."""
        return f"{'' if self.signed else 'unsigned '}fixed<{self.size},{self.exp}>"

    @property
    def format(self) -> FixedFormat:
        """The FixedFormat of this width; beyond 64 bits, its 64 most significant
        (the exponent lowered by the excess: fixedfloat's 64-bit cap) -- what an
        expression's `type` shows for such an intermediate; the top-down pass
        works from the exact width."""
        excess = max(0, self.size - MAX_STORED_BITS)
        return FixedFormat(self.size - excess, self.exp - excess, self.signed)

    def __str__(self) -> str:
        return f"{self.name} [{format_number(self.lo)}, {format_number(self.hi)}]"


def _floor(x: Fraction) -> Fraction:
    return Fraction(x.numerator // x.denominator)


def _make(lo: Fraction, hi: Fraction, exp: int) -> FixedInfo:
    """The smallest width at ``exp`` holding every multiple of 2**-exp in [lo, hi]
    (rounded outward to the grid); unsigned when lo >= 0."""
    scale = Fraction(2) ** exp
    lo_int, hi_int = int(_floor(lo * scale)), -int(_floor(-hi * scale))
    if lo_int >= 0:
        return FixedInfo(max(1, hi_int.bit_length()), exp, False, lo, hi)
    size = 1
    while -(1 << (size - 1)) > lo_int or (1 << (size - 1)) - 1 < hi_int:
        size += 1
    return FixedInfo(size, exp, True, lo, hi)


def info_for_format(fmt: FixedFormat) -> FixedInfo:
    """A declared format's width: its full range."""
    return FixedInfo(fmt.size, fmt.exp, fmt.signed, min_value(fmt), max_value(fmt))


def info_for_literal(value: Fraction) -> FixedInfo | None:
    """Smallest exact width for a literal, exp >= 0 (integers get exp 0); None if
    it has no exact binary form within MAX_LITERAL_EXP fractional bits (0.1)."""
    exp = 0
    while (value * Fraction(2) ** exp).denominator != 1:
        exp += 1
        if exp > MAX_LITERAL_EXP:
            return None
    return _make(value, value, exp)


def rounded_literal_info(value: Fraction, significant_bits: int = 32) -> FixedInfo:
    """For literals such as 0.1 with no exact binary form: round to 32 significant bits."""
    magnitude = abs(value)
    exp = significant_bits - 1
    # choose exp so that |value| * 2**exp lies in [2**(bits-2), 2**(bits-1))
    while magnitude * Fraction(2) ** exp >= 2 ** (significant_bits - 1) and exp > -1024:
        exp -= 1
    while magnitude * Fraction(2) ** exp < 2 ** (significant_bits - 2) and exp < 1024:
        exp += 1
    scaled = round(value * Fraction(2) ** exp)
    rounded = Fraction(scaled) / Fraction(2) ** exp
    return _make(rounded, rounded, exp)


def add_info(a: FixedInfo, b: FixedInfo) -> FixedInfo:
    return _make(a.lo + b.lo, a.hi + b.hi, max(a.exp, b.exp))


def sub_info(a: FixedInfo, b: FixedInfo) -> FixedInfo:
    return _make(a.lo - b.hi, a.hi - b.lo, max(a.exp, b.exp))


def mul_info(a: FixedInfo, b: FixedInfo) -> FixedInfo:
    corners = [a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi]
    return _make(min(corners), max(corners), a.exp + b.exp)


def neg_info(a: FixedInfo) -> FixedInfo:
    return _make(-a.hi, -a.lo, a.exp)


def div_info(a: FixedInfo, b: FixedInfo) -> FixedInfo:
    exp = a.exp - b.exp + b.size
    size = a.size + b.size + (1 if b.signed and not a.signed else 0)
    max_a = max(abs(a.lo), abs(a.hi))
    if b.lo > 0 or b.hi < 0:
        min_b = min(abs(b.lo), abs(b.hi))
    else:
        min_b = Fraction(1) / Fraction(2) ** b.exp
    bound = max_a / min_b if min_b else max_a
    if a.lo >= 0 and b.lo >= 0:
        lo, hi = Fraction(0), bound
    else:
        lo, hi = -bound, bound
    info = _make(lo, hi, exp)
    if info.size > size:   # never bigger than the stated rule
        info = FixedInfo(size, exp, info.signed, lo, hi)
    return info


def mod_info(a: FixedInfo, b: FixedInfo) -> FixedInfo:
    exp = max(a.exp, b.exp)
    step = Fraction(1) / Fraction(2) ** exp
    if b.lo >= 0:   # (a zero divisor is undefined; only positive ones matter)
        return _make(Fraction(0), max(Fraction(0), b.hi - step), exp)
    if b.hi < 0:
        return _make(b.lo + step, Fraction(0), exp)
    bound = max(abs(b.lo), abs(b.hi))
    return _make(-bound, bound, exp)


def union_info(a: FixedInfo, b: FixedInfo) -> FixedInfo:
    return _make(min(a.lo, b.lo), max(a.hi, b.hi), max(a.exp, b.exp))


def binary_info(op: str, a: FixedInfo, b: FixedInfo) -> FixedInfo:
    return {"+": add_info, "-": sub_info, "*": mul_info, "/": div_info, "%": mod_info}[op](a, b)


def builtin_info(name: str, args: list[FixedInfo]) -> FixedInfo:
    """Bottom-up format of a fixed-preserving builtin (BUILTINS[...].keeps_fixed)."""
    a = args[0]
    if name == "abs":
        if a.lo >= 0:
            return a
        return _make(Fraction(0) if a.hi >= 0 else -a.hi, max(-a.lo, a.hi), a.exp)
    if name == "sign":
        return _make(Fraction(-1) if a.lo < 0 else Fraction(0), Fraction(1) if a.hi > 0 else Fraction(0), 0)
    if name in ("floor", "ceil"):
        lo, hi = (_floor(a.lo), _floor(a.hi)) if name == "floor" else (-_floor(-a.lo), -_floor(-a.hi))
        return _make(lo, hi, min(a.exp, 0) if a.exp < 0 else 0)
    if name == "mod":
        return mod_info(a, args[1])
    exp = max(x.exp for x in args)
    if name == "min":
        return _make(min(x.lo for x in args), min(x.hi for x in args), exp)
    if name == "max":
        return _make(max(x.lo for x in args), max(x.hi for x in args), exp)
    if name == "clamp":
        x, low, high = args
        lo = min(max(x.lo, low.lo), high.lo)
        hi = max(min(x.hi, high.hi), low.hi)
        return _make(min(lo, hi), max(lo, hi), exp)
    raise KeyError(name)


# ----------------------------------------------------------------------------
# top-down pass
def trimmed_width(info: FixedInfo, limit: int | None) -> FixedInfo:
    """``info`` with its high bits trimmed to the limit H (see module doc)."""
    if limit is None:
        return info
    size = min(info.size, max(1, limit + info.exp))
    return FixedInfo(size, info.exp, info.signed, info.lo, info.hi)


def store_limit(target_type) -> int | None:
    """H for a store into `target_type` (None unless it is fixed-point)."""
    if target_type is not None and target_type.is_fixed:
        return target_type.base.size - target_type.base.exp
    return None


def trim_program(program: ast.Program, sink) -> None:
    """Set `fixed_final` on every fixed-point expression (see module docstring);
    an expression whose trimmed width still needs more than 64 bits is an
    error on ``sink`` (one per expression tree, at its outermost such node)."""
    for item in program.items:
        for expr, limit in _statement_roots(item):
            _trim(expr, limit, sink)


def _statement_roots(node):
    """Yield (root expression, limit) for every expression tree under `node`."""
    if isinstance(node, (ast.ShaderDef, ast.FunctionDef, ast.ExternDecl)):
        for param in node.params:
            if param.default is not None:
                yield param.default, store_limit(param.symbol.type if param.symbol else None)
        if not isinstance(node, ast.ExternDecl):
            function_type = getattr(node, "return_value_type", None)
            yield from _statement_roots_in(node.body, function_type)
        return


def _statement_roots_in(stmt, return_type):
    if stmt is None:
        return
    if isinstance(stmt, ast.Block):
        for inner in stmt.statements:
            yield from _statement_roots_in(inner, return_type)
    elif isinstance(stmt, ast.VarDecl):
        for declarator in stmt.declarators:
            if declarator.init is not None:
                target = declarator.symbol.type if declarator.symbol else None
                yield declarator.init, store_limit(target)
    elif isinstance(stmt, ast.Assign):
        yield stmt.target, None
        target_type = stmt.target.type
        limit = store_limit(target_type)
        if stmt.op == "/=":
            limit = None
        elif stmt.op == "*=" and limit is not None:
            limit = limit + target_type.base.exp
        yield stmt.value, limit
    elif isinstance(stmt, ast.ExprStmt):
        yield stmt.expr, None
    elif isinstance(stmt, ast.If):
        yield stmt.condition, None
        yield from _statement_roots_in(stmt.then_branch, return_type)
        yield from _statement_roots_in(stmt.else_branch, return_type)
    elif isinstance(stmt, ast.While):
        yield stmt.condition, None
        yield from _statement_roots_in(stmt.body, return_type)
    elif isinstance(stmt, ast.For):
        yield from _statement_roots_in(stmt.init, return_type)
        if stmt.condition is not None:
            yield stmt.condition, None
        yield from _statement_roots_in(stmt.step, return_type)
        yield from _statement_roots_in(stmt.body, return_type)
    elif isinstance(stmt, ast.Return):
        if stmt.value is not None:
            yield stmt.value, store_limit(return_type)
    elif isinstance(stmt, ast.Illuminance):
        for expr in (stmt.category, stmt.position, stmt.axis, stmt.angle):
            if expr is not None:
                yield expr, None
        yield from _statement_roots_in(stmt.body, return_type)
    elif isinstance(stmt, (ast.Illuminate, ast.Solar)):
        for expr in (getattr(stmt, "position", None), stmt.axis, stmt.angle):
            if expr is not None:
                yield expr, None
        yield from _statement_roots_in(stmt.body, return_type)


def _trim(expr: ast.Expr, limit: int | None, sink) -> None:
    """Iterative walk (expression trees can be a few hundred levels deep)."""
    stack = [(expr, limit, False)]
    while stack:
        node, limit, reported = stack.pop()
        if node is None:
            continue
        node_type = node.type
        is_fixed = node_type is not None and node_type.is_fixed
        if is_fixed:
            if node.fixed_bottom_up is None:
                node.fixed_bottom_up = info_for_format(node_type.base)
            final = trimmed_width(node.fixed_bottom_up, limit)
            if final.size > MAX_STORED_BITS and not reported:
                sink.error(f"this fixed-point value needs {final.name} ({final.size} bits); "
                           f"fixed point holds at most {MAX_STORED_BITS} bits: store it in a "
                           f"narrower fixed variable or convert an operand to float", node.span)
                reported = True
            node.fixed_final = final.format
        else:
            limit = None
        child_limits: list[tuple[ast.Expr, int | None]] = []
        if isinstance(node, ast.Binary):
            if is_fixed and node.op in ("+", "-"):
                child_limits = [(node.left, limit), (node.right, limit)]
            elif is_fixed and node.op == "*" and limit is not None:
                left_exp = _exp_of(node.left)
                right_exp = _exp_of(node.right)
                child_limits = [(node.left, None if right_exp is None else limit + right_exp),
                                (node.right, None if left_exp is None else limit + left_exp)]
            else:
                child_limits = [(node.left, None), (node.right, None)]
        elif isinstance(node, ast.Unary):
            child_limits = [(node.operand, limit if node.op in ("-", "+") else None)]
        elif isinstance(node, ast.Conditional):
            child_limits = [(node.condition, None), (node.if_true, limit), (node.if_false, limit)]
        elif isinstance(node, ast.Index):
            child_limits = [(node.base, None), (node.index, None)]
        elif isinstance(node, ast.Call):
            params = getattr(node, "param_types", None) or []
            for i, arg in enumerate(node.args):
                param_type = params[i] if i < len(params) else None
                child_limits.append((arg, store_limit(param_type)))
        elif isinstance(node, ast.Constructor):
            child_limits = [(arg, None) for arg in node.args]
        elif isinstance(node, ast.Cast):
            child_limits = [(node.operand, None)]
        elif isinstance(node, ast.ArrayLit):
            child_limits = [(element, limit if is_fixed else None) for element in node.elements]
        stack.extend((child, child_limit, reported) for child, child_limit in reversed(child_limits))


def _exp_of(expr: ast.Expr) -> int | None:
    if expr.type is not None and expr.type.is_fixed:
        return (expr.fixed_bottom_up or info_for_format(expr.type.base)).exp
    return None


# ----------------------------------------------------------------------------
# dump
def dump_widths(program: ast.Program) -> str:
    """One line per fixed-point expression, in source order:
    `line:col-line:col  <source text>  bottom-up <format> [lo, hi]  final <format>`."""
    rows = []
    for item in program.items:
        for root, _limit in _statement_roots(item):
            stack = [root]
            while stack:
                node = stack.pop()
                if node is None:
                    continue
                if node.fixed_final is not None:
                    lo, hi = node.value_range if node.value_range else (None, None)
                    range_text = f" [{format_number(lo)}, {format_number(hi)}]" if lo is not None else ""
                    text = " ".join(node.span.text.split())
                    if len(text) > 60:
                        text = text[:57] + "..."
                    rows.append((node.span.start, -node.span.end,
                                 f"{node.span.describe()}  {text}  bottom-up "
                                 f"{node.fixed_bottom_up.name}{range_text}  final {node.fixed_final}"))
                stack.extend(_children(node))
    rows.sort(key=lambda row: (row[0], row[1]))
    return "\n".join(row[2] for row in rows)


def _children(node: ast.Expr) -> list[ast.Expr]:
    if isinstance(node, ast.Binary):
        return [node.left, node.right]
    if isinstance(node, (ast.Unary,)):
        return [node.operand]
    if isinstance(node, ast.Cast):
        return [node.operand]
    if isinstance(node, ast.Conditional):
        return [node.condition, node.if_true, node.if_false]
    if isinstance(node, ast.Index):
        return [node.base, node.index]
    if isinstance(node, (ast.Call, ast.Constructor)):
        return list(node.args)
    if isinstance(node, ast.ArrayLit):
        return list(node.elements)
    return []

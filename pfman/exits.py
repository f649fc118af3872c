"""Early exits in the AST: which ``break``, ``continue`` and ``return`` statements
leave which loops and functions (for pfman.lower's exit flags).

Contract: pure functions of checked statements (pfman.ast), plus the two small
records the lowering keeps for each exit context:

* ``escaping_exits(stmt)``: every break/continue that leaves ``stmt`` (with the
  number of loop levels it leaves beyond it) and every return;
* ``loop_exits(body)``: (some exit leaves the loop, some continue targets it);
* ``returns_varying(stmt)``: a return inside ``stmt`` runs under varying control;
* ``early_return(body)``: the body returns anywhere but as its last statement;
* ``span_of(stmts)``: the source span from the first to the last statement;
* ``CompilerSymbol``: the identity of a compiler-made variable (an exit flag, a
  function result); ``ExitContext``: a loop, an inlined function or the shader,
  seen from its exits (see pfman.lower's module doc, "Early exits").
"""
from __future__ import annotations

from . import ast
from .ir import Value


class CompilerSymbol:
    """The identity of a compiler-made variable (an exit flag, a function result)."""

    kind = "local"

    def __init__(self, name: str):
        self.name = name

    def __repr__(self) -> str:
        return f"<compiler variable {self.name}>"


class ExitContext:
    """A loop, an inlined function or the shader, seen from its exits.
    ``running``: false once a PE has left the loop (loops only); ``go``: false
    once a PE has left the current iteration (loop) or returned (function);
    ``guard``: the flag that the statements after a possible exit test."""

    def __init__(self, kind, node, go=None, running=None, result=None, light_depth=0):
        self.kind, self.node = kind, node
        self.go, self.running, self.result = go, running, result
        self.light_depth = light_depth

    @property
    def guard(self) -> Value:
        return self.go if self.go is not None else self.running


def _child_statements(stmt) -> list:
    """(child statement, loops entered) for the statements directly inside `stmt`."""
    if isinstance(stmt, ast.Block):
        return [(x, 0) for x in stmt.statements]
    if isinstance(stmt, ast.If):
        return [(x, 0) for x in (stmt.then_branch, stmt.else_branch) if x is not None]
    if isinstance(stmt, (ast.While, ast.For)):
        return [(stmt.body, 1)] if stmt.body is not None else []
    body = getattr(stmt, "body", None)
    return [(body, 0)] if isinstance(body, ast.Stmt) else []


def escaping_exits(stmt, depth: int = 0) -> list:
    """[(exit statement, levels left beyond `stmt`)] for every break/continue
    inside `stmt` that leaves it (levels > the loops entered inside `stmt`), and
    every return (levels None: it leaves up to its function)."""
    if isinstance(stmt, ast.Return):
        return [(stmt, None)]
    if isinstance(stmt, (ast.Break, ast.Continue)):
        return [(stmt, stmt.levels - depth)] if stmt.levels > depth else []
    out = []
    for child, loops in _child_statements(stmt):
        out += escaping_exits(child, depth + loops)
    return out


def loop_exits(body) -> tuple:
    """(leaves, continues) for a loop body: does some exit leave the loop
    (break, continue n > 1, return), does some continue target it."""
    leaves = continues = False
    for node, levels in (escaping_exits(body) if body is not None else []):
        if isinstance(node, ast.Continue) and levels == 1:
            continues = True
        else:
            leaves = True
    return leaves, continues


def returns_varying(stmt, under: bool = False) -> bool:
    """True if a return inside `stmt` runs under varying control (inside a
    varying if or loop, or after an earlier such return)."""
    if isinstance(stmt, ast.Return):
        return under
    if isinstance(stmt, ast.Block):
        for inner in stmt.statements:
            if returns_varying(inner, under):
                return True
        return False
    inner_under = under or bool(getattr(stmt, "varying_control", False)) \
        or isinstance(stmt, (ast.Illuminance, ast.Illuminate, ast.Solar))
    return any(returns_varying(child, inner_under) for child, _ in _child_statements(stmt))


def early_return(body: ast.Block) -> bool:
    """Does the shader body return anywhere but as its last statement?"""
    statements = list(body.statements)
    if statements and isinstance(statements[-1], ast.Return):
        statements.pop()
    return any(isinstance(node, ast.Return) for st in statements for node, _ in escaping_exits(st))


def span_of(stmts):
    """The source span from the first to the last of `stmts`."""
    first, last = stmts[0].span, stmts[-1].span
    if first is None or last is None:
        return first or last
    return first.to(last)

"""AST dump: a stable, readable, indented text form of a (checked) AST.

Contract: `dump_ast(program, annotations=False)` returns text with one node
per line, children indented by two spaces, each line `NodeKind field=value
... @line:col-line:col`.  Output depends only on the AST (no ids, no
addresses), so it is used for golden files.  With `annotations=True` every
expression line also shows `: <type> uniform|varying` from the checker.
"""
from __future__ import annotations

import dataclasses
from fractions import Fraction

from . import ast

_SKIP_FIELDS = {"span", "name_span"}


def _scalar_text(value) -> str:
    if isinstance(value, Fraction):
        return str(value.numerator) if value.denominator == 1 else f"{value.numerator}/{value.denominator}"
    if isinstance(value, str):
        return repr(value)
    if isinstance(value, tuple):
        return "(" + ", ".join(_scalar_text(v) for v in value) + ")"
    return str(value)


def _typespec_text(spec: ast.TypeSpec) -> str:
    words = []
    if spec.output:
        words.append("output")
    if spec.detail:
        words.append(spec.detail)
    words.extend(spec.attributes)
    if spec.base == "fixed":
        words.append(("" if spec.signed else "unsigned ") + f"fixed<{spec.fixed_size},{spec.fixed_exp}>")
    else:
        words.append(spec.base)
    return " ".join(words)


def dump_ast(program: ast.Program, annotations: bool = False) -> str:
    lines: list[str] = []
    # Explicit stack: trees may be a few hundred levels deep.
    stack: list[tuple[str, int, object]] = [("", 0, program)]
    while stack:
        label, depth, node = stack.pop()
        indent = "  " * depth
        prefix = f"{label}: " if label else ""
        if node is None:
            lines.append(f"{indent}{prefix}None")
            continue
        if isinstance(node, ast.TypeSpec):
            lines.append(f"{indent}{prefix}Type {_typespec_text(node)} @{node.span.describe()}")
            continue
        simple: list[str] = []
        children: list[tuple[str, object]] = []
        for f in dataclasses.fields(node):
            if f.name in _SKIP_FIELDS:
                continue
            value = getattr(node, f.name)
            if isinstance(value, ast.Node):
                children.append((f.name, value))
            elif isinstance(value, list):
                for i, item in enumerate(value):
                    children.append((f"{f.name}[{i}]", item))
                if not value:
                    simple.append(f"{f.name}=[]")
            else:
                if value is None:
                    continue
                simple.append(f"{f.name}={_scalar_text(value)}")
        text = f"{indent}{prefix}{type(node).__name__}"
        if simple:
            text += " " + " ".join(simple)
        text += f" @{node.span.describe()}"
        if annotations and isinstance(node, ast.Expr) and node.type is not None:
            text += f" : {node.type} {'uniform' if node.uniform else 'varying'}"
        if annotations and isinstance(node, ast.ShaderDef):
            text += " globals=" + ",".join(sorted(node.globals_used))
        lines.append(text)
        for child_label, child in reversed(children):
            stack.append((child_label, depth + 1, child))
    return "\n".join(lines) + "\n"

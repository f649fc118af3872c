"""The compiler pipeline: source text -> checked AST -> allocated SSA IR.

Contract
--------
``parse_source(text, filename="<input>", include_paths=(), defines=None) -> ParseResult``
    lex, preprocess (pfman.preprocess: ``#include`` searches the folder of
    ``filename`` then ``include_paths``; ``defines`` maps macro names to their
    bodies, like ``-D``) and parse only.
``check_source(text, filename="<input>", include_paths=(), defines=None) -> CheckResult``
``check_file(path, include_paths=(), defines=None)``
    lex, preprocess, parse, check (pfman.checker) and infer fixed-point widths
    (pfman.widths).  When the parser reports syntax errors the checker is
    not run (its findings would mostly be follow-on noise), so ``.program``
    is then an unchecked (partial) AST.  These never raise for bad shader
    source: everything becomes a diagnostic.
``compile_source(text, filename="<input>", memory_bytes=256, shader=None, include_paths=(), defines=None) -> CompiledShader``
``compile_file(path, memory_bytes=256, shader=None, include_paths=(), defines=None) -> CompiledShader``
    check -> lower (pfman.lower) -> SSA (pfman.ssa) -> lifetimes
    (pfman.liveness) -> pixel-memory allocation (pfman.allocate) for one
    shader: the only one in the file, or the one named ``shader``.  They
    raise `CompileError` (``.diagnostic`` renders file:line:col with the line
    and a caret; ``.diagnostics`` lists every checker error) for source
    errors, unsupported constructs and over-budget memory
    (`pfman.allocate.MemoryBudgetError`).

`CheckResult.program` is the checked AST (pfman.ast): every expression node
has ``.type`` (pfman.types.Type), ``.uniform`` (bool), ``.varying_origin`` and
``.span``; fixed-point expressions also have ``.fixed_bottom_up`` and
``.fixed_final`` (pfman.widths).  Each ``ShaderDef`` has ``.globals_used``
(name -> GlobalUse).  ``.diagnostics`` lists every error and warning in source
order; ``.ok`` is True when there are no errors.

`CompiledShader`: ``name``, ``kind``, ``filename``, ``check`` (the
CheckResult), ``ir_text`` (the IR before SSA), ``ssa`` (the SSA `IRShader`),
``lifetimes``, ``allocation``, ``seconds`` (compile time, a timing);
``ssa_text`` and ``memory_map`` print the last two.  What runs it:
``pfman.codegen`` (host Python that emits the SIMD streams) and
``pfman.runtime.Shader`` (runs them on a ``sim.Region``).
"""
from __future__ import annotations

import sys
import time
from dataclasses import dataclass

from . import ast
from .allocate import DEFAULT_PIXEL_MEMORY, Allocation, allocate, memory_map
from .checker import check_program
from .diagnostics import Diagnostic, DiagnosticSink, TooManyErrors
from .ir import IRShader, format_shader
from .lexer import tokenize
from .liveness import Lifetimes, analyze
from .lower import CompileError, lower_shader
from .parser import parse_tokens
from .preprocess import preprocess
from .source import SourceFile
from .ssa import to_ssa
from .widths import trim_program

# Expression trees may legitimately be MAX_NESTING (256) levels deep and each
# level costs a few Python frames in the checker; make sure that fits.
_RECURSION_LIMIT = 20000


@dataclass
class ParseResult:
    program: ast.Program | None
    diagnostics: list[Diagnostic]
    source: object

    @property
    def ok(self) -> bool:
        return not any(d.severity == "error" for d in self.diagnostics)

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity == "error"]

    @property
    def warnings(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity == "warning"]

    def render(self) -> str:
        return "\n".join(d.render() for d in self.diagnostics)


class CheckResult(ParseResult):
    pass


def _with_recursion_room(function):
    def wrapper(*args, **kwargs):
        old = sys.getrecursionlimit()
        if old < _RECURSION_LIMIT:
            sys.setrecursionlimit(_RECURSION_LIMIT)
        try:
            return function(*args, **kwargs)
        finally:
            if old < _RECURSION_LIMIT:
                sys.setrecursionlimit(old)
    wrapper.__doc__ = function.__doc__
    wrapper.__name__ = function.__name__
    return wrapper


def _parse(text: str, filename: str, sink: DiagnosticSink, include_paths=(), defines=None):
    source = SourceFile(filename, text)
    program = None
    try:
        tokens = preprocess(tokenize(source, sink), sink, include_paths, defines)
        lexical_errors = [d.span.order for d in sink.diagnostics
                          if d.span is not None and d.severity == "error"]
        program = parse_tokens(tokens, sink, lexical_errors)
    except TooManyErrors:
        pass
    return source, program


@_with_recursion_room
def parse_source(text: str, filename: str = "<input>", include_paths=(),
                 defines=None) -> ParseResult:
    """Lex, preprocess and parse only (no checking)."""
    sink = DiagnosticSink()
    source, program = _parse(text, filename, sink, include_paths, defines)
    return ParseResult(program, sink.sorted(), source)


@_with_recursion_room
def check_source(text: str, filename: str = "<input>", include_paths=(),
                 defines=None) -> CheckResult:
    """Lex, preprocess, parse, check and run fixed-point width inference."""
    sink = DiagnosticSink()
    source, program = _parse(text, filename, sink, include_paths, defines)
    if program is not None and not sink.has_errors:
        try:
            check_program(program, sink)
            trim_program(program, sink)
        except TooManyErrors:
            pass
    return CheckResult(program, sink.sorted(), source)


def _read(path: str) -> str:
    with open(path, encoding="utf-8", errors="replace") as handle:
        return handle.read()


def check_file(path: str, include_paths=(), defines=None) -> CheckResult:
    return check_source(_read(path), path, include_paths, defines)


@dataclass
class CompiledShader:
    name: str
    kind: str
    filename: str
    check: CheckResult
    ir_text: str
    ssa: IRShader
    lifetimes: Lifetimes
    allocation: Allocation
    seconds: float = 0.0

    @property
    def ssa_text(self) -> str:
        return format_shader(self.ssa)

    @property
    def memory_map(self) -> str:
        return memory_map(self.allocation)


def compile_source(text: str, filename: str = "<input>", memory_bytes: int = DEFAULT_PIXEL_MEMORY,
                   shader: str | None = None, include_paths=(), defines=None) -> CompiledShader:
    """Compile one shader of `text` through the whole back end (see module docstring)."""
    began = time.perf_counter()
    result = check_source(text, filename, include_paths, defines)
    if not result.ok:
        first = result.errors[0]
        error = CompileError(first.message, first.span, first.notes)
        error.diagnostics = result.errors
        raise error
    shaders = result.program.shaders
    if shader is not None:
        shaders = [s for s in shaders if s.name == shader]
        if not shaders:
            names = ", ".join(s.name for s in result.program.shaders) or "none"
            raise CompileError(f"no shader named '{shader}' in {filename} (it has: {names})")
    if len(shaders) != 1:
        names = ", ".join(s.name for s in shaders) or "none"
        raise CompileError(f"{filename} must contain exactly one shader to compile, found: {names}; "
                           f"name one with shader=")
    ir = lower_shader(shaders[0], filename, result.source)
    ir_text = format_shader(ir)
    ssa = to_ssa(ir)
    lifetimes = analyze(ssa)
    allocation = allocate(ssa, lifetimes, memory_bytes)
    compiled = CompiledShader(ssa.name, ssa.kind, filename, result, ir_text, ssa, lifetimes, allocation)
    compiled.seconds = time.perf_counter() - began
    return compiled


def compile_file(path: str, memory_bytes: int = DEFAULT_PIXEL_MEMORY,
                 shader: str | None = None, include_paths=(), defines=None) -> CompiledShader:
    return compile_source(_read(path), path, memory_bytes, shader, include_paths, defines)

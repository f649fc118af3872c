"""pfman: the PixelFlow shading-language compiler and the host side that runs it.

    result = pfman.check_source(text, "brick.pf")     # diagnostics, checked AST
    compiled = pfman.compile_file("brick.pf")         # allocated SSA IR
    shader = pfman.runtime.Shader(compiled)           # streams on a sim.Region

The pipeline (pfman.pipeline; one pass per module): ``lexer`` -> ``parser``
-> ``checker`` (types, uniform/varying) -> ``widths`` (fixed-point widths,
seed 6.3.2) -> ``lower`` (the IR of ``ir``) -> ``ssa`` -> ``liveness`` ->
``allocate`` (pixel memory, seed 6.3.3).  Then ``codegen`` writes the host
Python that computes the uniform values (with the library in ``host``) and
emits the SIMD instruction stream (``sim.isa``), and ``runtime`` runs it.
``cli`` is the ``pfman`` command, a layer over this library.

Public API (from pfman.pipeline): ``parse_source``, ``check_source``,
``check_file``, ``compile_source``, ``compile_file``, ``ParseResult``,
``CheckResult``, ``CompiledShader``, ``CompileError``, ``Diagnostic``.  The
checking functions never raise for bad shader source (everything becomes a
diagnostic); the compiling ones raise ``CompileError``.
"""
from __future__ import annotations

from .diagnostics import Diagnostic
from .lower import CompileError
from .pipeline import (CheckResult, CompiledShader, ParseResult, check_file, check_source,
                       compile_file, compile_source, parse_source)

__all__ = ["check_source", "parse_source", "check_file", "CheckResult", "ParseResult", "Diagnostic",
           "compile_source", "compile_file", "CompiledShader", "CompileError"]

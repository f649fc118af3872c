"""Command line: `pfman <subcommand> ...`.

Contract: `main(argv=None) -> int` never raises for bad shader input.
Exit codes: 0 = clean (warnings allowed), 1 = errors in the shader source,
2 = usage or I/O error.  Diagnostics go to stderr; dumps go to stdout.

Subcommands:
    pfman check FILE...               check shaders, print diagnostics
    pfman check --dump-widths FILE    also print fixed-point formats per expression
    pfman parse --dump-ast FILE       print the AST (the golden-file format)
    pfman compile FILE --emit {ir,ssa,python,stream,memory}
                                      the back end's stages (memory map by default)
    pfman info FILE [--set NAME=VALUE]... [--light FILE[:NAME=VALUE;...]]... [--fast] [--json]
                                      parameters, memory map, cost (pfman.info)
    pfman render SCENE.py -o OUT.png  render a sim.gl scene (pfman.render_cli)

check, parse, compile and info take the preprocessor's -I DIR (an #include
folder, searched after the file's own) and -D NAME[=VALUE] (a macro).

A thin layer over the library (pfman.pipeline, pfman.codegen, pfman.info):
nothing in pfman imports this module.  To add a subcommand: write
`add_<name>_command(subparsers)` that registers a parser with
`set_defaults(handler=...)`, and append it to SUBCOMMANDS.  A handler takes the
parsed args and returns an exit code.
"""
from __future__ import annotations

import argparse
import json
import sys

from . import codegen, info
from .allocate import DEFAULT_PIXEL_MEMORY
from .dump import dump_ast
from .lower import CompileError
from .pipeline import check_source, compile_source, parse_source
from .widths import dump_widths

from .exit_status import EXIT_ERRORS, EXIT_OK, EXIT_USAGE


def _read(path: str) -> str | None:
    try:
        with open(path, encoding="utf-8", errors="replace") as handle:
            return handle.read()
    except OSError as error:
        print(f"pfman: error: cannot read '{path}': {error.strerror or error}", file=sys.stderr)
        return None


def _print_diagnostics(result) -> None:
    for diagnostic in result.diagnostics:
        print(diagnostic.render(), file=sys.stderr)


def _print_compile_error(error: CompileError) -> None:
    for diagnostic in getattr(error, "diagnostics", [error.diagnostic]):
        print(diagnostic.render(), file=sys.stderr)


def add_preprocessor_options(parser) -> None:
    """-I DIR and -D NAME[=VALUE] (pfman.preprocess)."""
    parser.add_argument("-I", dest="include_paths", action="append", default=[], metavar="DIR",
                        help="search DIR for #include files (after the including file's folder)")
    parser.add_argument("-D", dest="defines", action="append", default=[], metavar="NAME[=VALUE]",
                        help="define a preprocessor macro (VALUE defaults to 1)")


def preprocessor_options(args) -> dict:
    """The include_paths= and defines= keywords of pfman.pipeline from -I and -D."""
    defines = {}
    for item in getattr(args, "defines", None) or []:
        name, _, value = item.partition("=")
        defines[name.strip()] = value if "=" in item else "1"
    return {"include_paths": list(getattr(args, "include_paths", None) or []), "defines": defines}


def run_check(args) -> int:
    status = EXIT_OK
    for path in args.files:
        text = _read(path)
        if text is None:
            return EXIT_USAGE
        result = check_source(text, path, **preprocessor_options(args))
        _print_diagnostics(result)
        if not result.ok:
            status = EXIT_ERRORS
        elif args.dump_widths:
            if len(args.files) > 1:
                print(f"== {path}")
            dumped = dump_widths(result.program)
            if dumped:
                print(dumped)
    return status


def run_parse(args) -> int:
    text = _read(args.file)
    if text is None:
        return EXIT_USAGE
    result = parse_source(text, args.file, **preprocessor_options(args))
    _print_diagnostics(result)
    if not result.ok:
        return EXIT_ERRORS
    if args.dump_ast:
        sys.stdout.write(dump_ast(result.program))
    return EXIT_OK


def add_check_command(subparsers) -> None:
    parser = subparsers.add_parser("check", help="check shader sources for errors")
    parser.add_argument("files", nargs="+", metavar="FILE", help="pfman source files")
    parser.add_argument("--dump-widths", action="store_true",
                        help="print the inferred fixed-point format of every fixed-point expression")
    add_preprocessor_options(parser)
    parser.set_defaults(handler=run_check)


def add_parse_command(subparsers) -> None:
    parser = subparsers.add_parser("parse", help="parse a shader source (syntax only)")
    parser.add_argument("file", metavar="FILE", help="a pfman source file")
    parser.add_argument("--dump-ast", action="store_true", help="print the AST")
    add_preprocessor_options(parser)
    parser.set_defaults(handler=run_parse)


EMITS = ("ir", "ssa", "python", "stream", "memory")


def run_compile(args) -> int:
    text = _read(args.file)
    if text is None:
        return EXIT_USAGE
    try:
        compiled = compile_source(text, args.file, args.memory, args.shader,
                                  **preprocessor_options(args))
    except CompileError as error:
        _print_compile_error(error)
        return EXIT_ERRORS
    for warning in compiled.check.warnings:
        print(warning.render(), file=sys.stderr)
    if args.emit == "ir":
        sys.stdout.write(compiled.ir_text)
    elif args.emit == "ssa":
        sys.stdout.write(compiled.ssa_text)
    elif args.emit == "memory":
        sys.stdout.write(compiled.memory_map)
    elif args.emit == "python":
        sys.stdout.write(codegen.emit_python(compiled))
    else:
        for instruction in codegen.stream(compiled):
            print(instruction)
    return EXIT_OK


def add_compile_command(subparsers) -> None:
    parser = subparsers.add_parser("compile", help="compile a shader through the back end")
    parser.add_argument("file", metavar="FILE", help="a pfman source file")
    parser.add_argument("--emit", choices=EMITS, default="memory",
                        help="what to print: the IR, the SSA form, the host Python, the SIMD "
                             "instruction stream, or the pixel-memory map (default)")
    parser.add_argument("--memory", type=int, default=DEFAULT_PIXEL_MEMORY, metavar="BYTES",
                        help=f"pixel memory per PE (default {DEFAULT_PIXEL_MEMORY})")
    parser.add_argument("--shader", default=None, help="the shader to compile when the file has several")
    add_preprocessor_options(parser)
    parser.set_defaults(handler=run_compile)


def parse_value(text: str):
    """``0.5`` -> float, ``1,2,3`` -> tuple of floats, anything else -> str."""
    parts = text.split(",")
    try:
        nums = tuple(float(p) for p in parts)
    except ValueError:
        return text
    return nums[0] if len(nums) == 1 else nums


def parse_sets(items) -> dict:
    """``["name=value", ...]`` (``--set``) -> {name: parse_value(value)}."""
    out = {}
    for item in items or []:
        if "=" not in item:
            raise ValueError(f"--set expects name=value, got {item!r}")
        name, value = item.split("=", 1)
        out[name.strip()] = parse_value(value.strip())
    return out


def run_info(args) -> int:
    try:
        uniforms = parse_sets(args.set)
    except ValueError as e:
        print(f"pfman: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    text = _read(args.file)
    if text is None:
        return EXIT_USAGE
    try:
        compiled = compile_source(text, args.file, shader=args.shader, **preprocessor_options(args))
        lights = []
        for spec in args.light or []:
            path, _, sets = spec.partition(":")
            ltext = _read(path)
            if ltext is None:
                return EXIT_USAGE
            lights.append((compile_source(ltext, path), parse_sets(sets.split(";") if sets else [])))
    except CompileError as error:
        _print_compile_error(error)
        return EXIT_ERRORS
    try:
        described = info.describe(compiled, uniforms, lights, "fast" if args.fast else "exact")
    except codegen.CodegenError as e:
        print(e.diagnostic.render() if e.span is not None else f"pfman: error: {e}", file=sys.stderr)
        return EXIT_ERRORS
    except (KeyError, ValueError, TypeError, MemoryError, NotImplementedError) as e:
        print(f"pfman: error: {e}", file=sys.stderr)
        return EXIT_ERRORS
    if args.json:
        print(json.dumps(described, indent=2))
    else:
        sys.stdout.write(info.render(described))
    return EXIT_OK


def add_info_command(subparsers) -> None:
    parser = subparsers.add_parser("info", help="parameters, memory map and cost of a shader")
    parser.add_argument("file", metavar="FILE", help="a pfman source file (one shader)")
    parser.add_argument("--set", action="append", metavar="NAME=VALUE",
                        help="a uniform parameter value (numbers: 0.5 or 1,2,3)")
    parser.add_argument("--light", action="append", metavar="FILE[:NAME=VALUE;...]",
                        help="run a surface with this light (repeatable)")
    parser.add_argument("--fast", action="store_true",
                        help="use mathlib's fast variants (seed 6.1.4) for the timing")
    parser.add_argument("--json", action="store_true", help="print JSON")
    parser.add_argument("--shader", default=None, help="the shader to describe when the file has several")
    add_preprocessor_options(parser)
    parser.set_defaults(handler=run_info)


def add_render_command(subparsers) -> None:
    """`pfman render` (pfman.render_cli, which loads the machine only when it runs)."""
    from .render_cli import add_render_command as add
    add(subparsers)


SUBCOMMANDS = [add_check_command, add_parse_command, add_compile_command, add_info_command,
               add_render_command]


class _ArgumentParser(argparse.ArgumentParser):
    """argparse that reports usage errors with exit code 2 via an exception, not sys.exit."""

    def error(self, message):
        self.print_usage(sys.stderr)
        print(f"pfman: error: {message}", file=sys.stderr)
        raise _UsageError()


class _UsageError(Exception):
    pass


def build_parser() -> argparse.ArgumentParser:
    parser = _ArgumentParser(prog="pfman", description="The pfman shading-language compiler")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_ArgumentParser)
    for add in SUBCOMMANDS:
        add(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except _UsageError:
        return EXIT_USAGE
    except SystemExit as exit_request:   # --help
        return EXIT_OK if not exit_request.code else EXIT_USAGE
    if getattr(args, "handler", None) is None:
        parser.print_help(sys.stderr)
        return EXIT_USAGE
    return args.handler(args)

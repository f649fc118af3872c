"""Command line: `pfman <subcommand> ...`.

Contract: `main(argv=None) -> int` never raises for bad shader input.
Exit codes: 0 = clean (warnings allowed), 1 = errors in the shader source,
2 = usage or I/O error.  Diagnostics go to stderr; dumps go to stdout.

Subcommands:
    pfman check FILE...               check shaders, print diagnostics
    pfman check --dump-widths FILE    also print fixed-point formats per expression
    pfman parse --dump-ast FILE       print the AST (the golden-file format)
    pfman compile FILE --emit {ir,ssa,python,stream,memory}   (pfman.compile_cli)
    pfman info FILE                   parameters, memory map, cost (pfman.info_cli)
    pfman render SCENE.py -o OUT.png  render a sim.gl scene (pfman.render_cli)

To add a subcommand (e.g. `compile`, `info`): write `add_<name>_command(subparsers)`
that registers a parser with `set_defaults(handler=...)`, and append it to
SUBCOMMANDS.  A handler takes the parsed args and returns an exit code.
"""
from __future__ import annotations

import argparse
import sys

EXIT_OK = 0
EXIT_ERRORS = 1
EXIT_USAGE = 2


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


def run_check(args) -> int:
    from . import check_source
    from .widths import dump_widths
    status = EXIT_OK
    for path in args.files:
        text = _read(path)
        if text is None:
            return EXIT_USAGE
        result = check_source(text, path)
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
    from . import parse_source
    from .dump import dump_ast
    text = _read(args.file)
    if text is None:
        return EXIT_USAGE
    result = parse_source(text, args.file)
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
    parser.set_defaults(handler=run_check)


def add_parse_command(subparsers) -> None:
    parser = subparsers.add_parser("parse", help="parse a shader source (syntax only)")
    parser.add_argument("file", metavar="FILE", help="a pfman source file")
    parser.add_argument("--dump-ast", action="store_true", help="print the AST")
    parser.set_defaults(handler=run_parse)


def add_compile_command(subparsers) -> None:
    """`pfman compile` (pfman.compile_cli; imported here, when the parser is
    built, because the back end imports this module's exit codes)."""
    from .compile_cli import add_compile_command as add
    add(subparsers)


def add_info_command(subparsers) -> None:
    """`pfman info` (pfman.info_cli; imported lazily like compile)."""
    from .info_cli import add_info_command as add
    add(subparsers)


def add_render_command(subparsers) -> None:
    """`pfman render` (pfman.render_cli; imported lazily like compile)."""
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

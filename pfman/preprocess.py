"""The C-style preprocessor in front of the parser (token level).

Contract: ``preprocess(tokens, sink, include_paths=(), defines=None) ->
tokens`` takes the lexer's tokens of one file (pfman.lexer: DIRECTIVE tokens
for the ``#`` lines) and returns the tokens the parser reads (no DIRECTIVE;
one EOF).  It never raises for bad input: every problem is one diagnostic.

Directives: ``#include "file"`` (searched in the including file's folder,
then the ``include_paths`` in order) and ``#include <file>`` (the include
paths only); ``#define NAME body``, ``#define NAME(a, b) body`` (the ``(``
right after the name), with ``#a`` (a string of the argument's text) and
``a ## b`` (one token pasted from two); ``#undef``; ``#if``, ``#ifdef``,
``#ifndef``, ``#elif``, ``#else``, ``#endif`` with ``defined NAME`` /
``defined(NAME)`` and C's integer operators (``! * / % + - < > <= >= == !=
&& || ?:``, an identifier that is not a macro counts 0); ``#error`` (an
error), ``#warning`` (a warning), ``#pragma`` and ``#line`` (ignored).
Line continuations (backslash-newline) are removed by the lexer.

Why our own and not a package: the tokens must keep their spans (each points
into the file it came from, so diagnostics name the right file and line) and
the pfman lexer must make them; the pure-Python C preprocessors (pcpp, ply's
cpp) work on text with their own C lexer, so their output would have to be
re-lexed and mapped back to the files, and they add a dependency.

Spans: a token keeps the span of the file and place it was written; a token
a macro produced gets the span of the macro's name where it was used (what
the user wrote), an argument's tokens keep their own.  An included file's
``SourceFile.included_from`` is the span of its ``#include``: diagnostics
list the include chain as notes (pfman.diagnostics).

Predefined: ``PFMAN`` (1), and the ``defines`` given (name -> body text).
Limits (so that hostile input stays fast): includes nest at most
``MAX_INCLUDE_DEPTH`` deep, and one file expands to at most
``MAX_OUTPUT_TOKENS`` tokens.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from fractions import Fraction

from .diagnostics import DiagnosticSink, Note, TooManyErrors
from .lexer import Token, _scan, tokenize
from .source import SourceFile, Span

MAX_INCLUDE_DEPTH = 64
MAX_OUTPUT_TOKENS = 1_000_000
PREDEFINED = {"PFMAN": "1"}


@dataclass
class Macro:
    name: str
    params: list | None          # None: object-like; else the parameter names
    body: list                   # tokens
    span: Span                   # the #define line
    variadic: bool = False


@dataclass
class _Conditional:
    span: Span                   # the #if / #ifdef / #ifndef
    active: bool                 # this branch is being kept
    taken: bool                  # some branch of the group was kept
    parent_active: bool
    saw_else: bool = False


@dataclass
class _Item:
    """A token on its way through expansion, with the macros it came from."""
    token: Token
    hide: frozenset = field(default_factory=frozenset)


class TooLarge(Exception):
    """The expansion passed MAX_OUTPUT_TOKENS (reported)."""


def _reader(path: str) -> str:
    with open(path, encoding="utf-8", errors="replace") as handle:
        return handle.read()


class Preprocessor:
    def __init__(self, sink: DiagnosticSink, include_paths=(), defines=None, reader=_reader):
        self.sink = sink
        self.include_paths = [str(p) for p in include_paths]
        self.reader = reader
        self.macros: dict = {}
        self.count = 0
        for name, body in {**PREDEFINED, **(defines or {})}.items():
            self._predefine(name, body)

    def _predefine(self, name: str, body) -> None:
        text = f"{name} {'' if body is None else body}"
        source = SourceFile(f"<command line: {name}>", text)
        tokens = _scan(source, 0, len(text), DiagnosticSink(), directives=False)
        if tokens and tokens[0].kind == "IDENT":
            self.macros[name] = Macro(name, None, tokens[1:], source.span(0, len(text)))

    # ------------------------------------------------------------ files
    def run(self, tokens: list, depth: int = 0) -> list:
        """The expanded tokens of one file (its EOF dropped)."""
        out: list = []
        stack: list = []
        pending: list = []           # ordinary tokens waiting to be expanded

        def flush():
            if pending:
                out.extend(self.expand([_Item(t) for t in pending]))
                pending.clear()

        for token in tokens:
            if token.kind == "EOF":
                break
            active = not stack or stack[-1].active
            if token.kind != "DIRECTIVE":
                if active:
                    pending.append(token)
                continue
            flush()
            self.directive(token, stack, active, out, depth)
        flush()
        for cond in stack:
            self.sink.error("this conditional has no matching '#endif'", cond.span)
        return out

    def directive(self, token: Token, stack: list, active: bool, out: list, depth: int) -> None:
        words = token.value
        if not words:
            return                                   # a lone '#': the null directive
        name = words[0].text
        rest = words[1:]
        if name in ("if", "ifdef", "ifndef"):
            if not active:
                stack.append(_Conditional(token.span, False, True, False))
                return
            if name == "if":
                keep = self.condition(rest, token)
            else:
                ident = self.one_name(rest, token, name)
                keep = (ident in self.macros) == (name == "ifdef") if ident is not None else False
            stack.append(_Conditional(token.span, keep, keep, True))
            return
        if name in ("elif", "else", "endif"):
            if not stack:
                self.sink.error(f"'#{name}' without a matching '#if'", token.span)
                return
            cond = stack[-1]
            if name == "endif":
                stack.pop()
                return
            if cond.saw_else:
                self.sink.error(f"'#{name}' after '#else'", token.span,
                                [Note("the '#if' is here", cond.span)])
                cond.active = False
                return
            if name == "else":
                cond.saw_else = True
                cond.active = cond.parent_active and not cond.taken
            else:
                cond.active = cond.parent_active and not cond.taken and self.condition(rest, token)
            cond.taken = cond.taken or cond.active
            return
        if not active:
            return
        if name == "define":
            self.define(rest, token)
        elif name == "undef":
            ident = self.one_name(rest, token, name)
            if ident is not None:
                self.macros.pop(ident, None)
        elif name == "include":
            out.extend(self.include(rest, token, depth))
        elif name == "error":
            self.sink.error(f"#error {self.text_of(rest)}".rstrip(), token.span)
        elif name == "warning":
            self.sink.warning(f"#warning {self.text_of(rest)}".rstrip(), token.span)
        elif name in ("pragma", "line", "ident"):
            pass
        else:
            self.sink.error(f"unknown preprocessor directive '#{name}'; pfman knows #include, "
                            f"#define, #undef, #if, #ifdef, #ifndef, #elif, #else, #endif, #error, "
                            f"#warning and #pragma", token.span)

    @staticmethod
    def text_of(tokens: list) -> str:
        """The source text from the first to the last of ``tokens`` (comments outside)."""
        if not tokens:
            return ""
        return tokens[0].span.source.text[tokens[0].span.start:tokens[-1].span.end]

    def one_name(self, rest: list, token: Token, what: str) -> str | None:
        if not rest or rest[0].kind not in ("IDENT", "KEYWORD"):
            self.sink.error(f"'#{what}' needs a macro name", token.span)
            return None
        if len(rest) > 1:
            self.sink.warning(f"extra tokens after the macro name in '#{what} {rest[0].text}' are "
                              f"ignored", rest[1].span)
        return rest[0].text

    # ------------------------------------------------------------ #define
    def define(self, rest: list, token: Token) -> None:
        if not rest or rest[0].kind not in ("IDENT", "KEYWORD"):
            self.sink.error("'#define' needs a macro name", token.span)
            return
        name_token = rest[0]
        body = rest[1:]
        params = None
        variadic = False
        if body and body[0].text == "(" and body[0].span.start == name_token.span.end:
            params = []
            k = 1
            while True:
                if k >= len(body):
                    self.sink.error(f"the parameter list of macro '{name_token.text}' has no ')'",
                                    token.span)
                    return
                item = body[k]
                if item.text == ")" and not params:
                    k += 1
                    break
                if item.text == "." and k + 2 < len(body) and body[k + 1].text == "." \
                        and body[k + 2].text == ".":
                    variadic = True
                    params.append("__VA_ARGS__")
                    k += 3
                elif item.kind in ("IDENT", "KEYWORD"):
                    params.append(item.text)
                    k += 1
                else:
                    self.sink.error(f"expected a parameter name in macro '{name_token.text}', "
                                    f"found '{item.text}'", item.span)
                    return
                if k < len(body) and body[k].text == ",":
                    k += 1
                    continue
                if k < len(body) and body[k].text == ")":
                    k += 1
                    break
                self.sink.error(f"expected ',' or ')' in the parameters of macro "
                                f"'{name_token.text}'", body[k].span if k < len(body) else token.span)
                return
            body = body[k:]
        self.macros[name_token.text] = Macro(name_token.text, params, body, token.span, variadic)

    # ------------------------------------------------------------ #include
    def include(self, rest: list, token: Token, depth: int) -> list:
        source = token.span.source
        if rest and rest[0].kind == "STRING":
            name, angled = rest[0].value, False
        elif rest and rest[0].text == "<":
            close = next((t for t in rest[1:] if t.text == ">"), None)
            if close is None:
                self.sink.error("'#include <' has no closing '>'", token.span)
                return []
            name, angled = source.text[rest[0].span.end:close.span.start].strip(), True
        else:
            self.sink.error('#include expects "file" or <file>', token.span)
            return []
        if depth >= MAX_INCLUDE_DEPTH:
            self.sink.error(f"#include nested more than {MAX_INCLUDE_DEPTH} deep (does '{name}' "
                            f"include itself?)", token.span)
            return []
        folders = ([] if angled else [_folder_of(source.name)]) + self.include_paths
        for folder in folders:
            path = os.path.join(folder, name)
            if os.path.isfile(path):
                break
        else:
            where = ", ".join(repr(f) for f in folders) or "no folders (give -I)"
            self.sink.error(f"cannot find include file '{name}'; searched {where}", token.span)
            return []
        try:
            text = self.reader(path)
        except OSError as error:
            self.sink.error(f"cannot read include file '{path}': {error.strerror or error}", token.span)
            return []
        included = SourceFile(path, text)
        included.included_from = token.span
        return self.run(tokenize(included, self.sink), depth + 1)

    # ------------------------------------------------------------ #if
    def condition(self, rest: list, token: Token) -> bool:
        items = []
        k = 0
        while k < len(rest):              # `defined` before expansion
            t = rest[k]
            if t.text == "defined":
                if k + 1 < len(rest) and rest[k + 1].text == "(":
                    inner = rest[k + 2] if k + 2 < len(rest) else None
                    ok = inner is not None and k + 3 < len(rest) and rest[k + 3].text == ")"
                    k += 4
                else:
                    inner = rest[k + 1] if k + 1 < len(rest) else None
                    ok = inner is not None
                    k += 2
                if not ok or inner.kind not in ("IDENT", "KEYWORD"):
                    self.sink.error("'defined' needs a macro name: defined NAME or defined(NAME)",
                                    token.span)
                    return False
                value = "1" if inner.text in self.macros else "0"
                items.append(_Item(Token("NUMBER", value, t.span, Fraction(int(value)))))
                continue
            items.append(_Item(t))
            k += 1
        expanded = self.expand(items)
        try:
            value, pos = _IfExpression(expanded).parse(0)
            if pos != len(expanded):
                raise _IfError(expanded[pos])
        except _IfError as error:
            where = error.token.span if error.token is not None else token.span
            found = f"'{error.token.text}'" if error.token is not None else "end of the line"
            self.sink.error(f"cannot evaluate this #if condition: unexpected {found}", where)
            return False
        return value != 0

    # ------------------------------------------------------------ expansion
    def expand(self, items: list, as_items: bool = False) -> list:
        """Macro-expand ``items`` (``_Item``s) to tokens (rescanning results);
        ``as_items``: as ``_Item``s, each with the macros it came from."""
        out: list = []
        work = list(reversed(items))          # a stack: the next item is work[-1]
        while work:
            item = work.pop()
            token = item.token
            macro = self.macros.get(token.text) if token.kind in ("IDENT", "KEYWORD") else None
            if macro is None or token.text in item.hide:
                out.append(item if as_items else token)
                self.count += 1
                if self.count > MAX_OUTPUT_TOKENS:
                    self.sink.error(f"macro expansion produces more than {MAX_OUTPUT_TOKENS} tokens",
                                    token.span)
                    raise TooLarge()
                continue
            hide = item.hide | {macro.name}
            if macro.params is None:
                body = [_Item(self.at(t, token), hide) for t in macro.body]
                work.extend(reversed(self.paste(body, token)))
                continue
            if not work or work[-1].token.text != "(":
                out.append(item if as_items else token)   # a function-like macro's name alone
                continue
            args, closed = self.collect_arguments(work, token)
            if not closed:
                continue
            if len(args) == 1 and not args[0] and not macro.params:
                args = []
            if macro.variadic and len(args) >= len(macro.params):
                head = args[:len(macro.params) - 1]
                tail = args[len(macro.params) - 1:]
                joined = []
                for k, arg in enumerate(tail):
                    if k:
                        joined.append(_Item(Token("OP", ",", token.span)))
                    joined.extend(arg)
                args = head + [joined]
            if len(args) != len(macro.params):
                self.sink.error(f"macro '{macro.name}' takes {len(macro.params)} argument(s), "
                                f"got {len(args)}", token.span,
                                [Note(f"'{macro.name}' is defined here", macro.span)])
                continue
            work.extend(reversed(self.substitute(macro, args, token, hide)))
        return out

    def collect_arguments(self, work: list, name: Token) -> tuple:
        """Pop ``( a, b, ... )`` from ``work``: (list of argument item lists, closed)."""
        work.pop()                              # the '('
        args, current, depth = [], [], 0
        while work:
            item = work.pop()
            text = item.token.text if item.token.kind == "OP" else None
            if text == "(":
                depth += 1
            elif text == ")":
                if depth == 0:
                    args.append(current)
                    return args, True
                depth -= 1
            elif text == "," and depth == 0:
                args.append(current)
                current = []
                continue
            current.append(item)
        self.sink.error(f"the arguments of macro '{name.text}' have no closing ')'", name.span)
        return args, False

    def substitute(self, macro: Macro, args: list, use: Token, hide: frozenset) -> list:
        index = {p: k for k, p in enumerate(macro.params)}
        body = macro.body
        out: list = []
        k = 0
        while k < len(body):
            t = body[k]
            if t.text == "#" and k + 1 < len(body) and body[k + 1].text in index:
                arg = args[index[body[k + 1].text]]
                text = " ".join(a.token.text for a in arg)
                value = text.replace("\\", "\\\\").replace('"', '\\"')
                out.append(_Item(Token("STRING", f'"{value}"', use.span, text), hide))
                k += 2
                continue
            if t.text in index and t.kind in ("IDENT", "KEYWORD"):
                arg = args[index[t.text]]
                pasted = (k + 1 < len(body) and body[k + 1].text == "##") or \
                    (k > 0 and body[k - 1].text == "##")
                tokens = list(arg) if pasted else self.expand(list(arg), as_items=True)
                out.extend(_Item(x.token, x.hide | hide) for x in tokens)
                if pasted and not tokens:
                    out.append(_Item(Token("PLACEMARKER", "", use.span), hide))
            else:
                out.append(_Item(self.at(t, use), hide))
            k += 1
        return self.paste(out, use)

    def paste(self, items: list, use: Token) -> list:
        """Apply ``##`` (and drop the empty placeholders it leaves)."""
        if not any(i.token.text == "##" for i in items):
            return [i for i in items if i.token.kind != "PLACEMARKER"]
        out: list = []
        k = 0
        while k < len(items):
            item = items[k]
            if item.token.text == "##" and out and k + 1 < len(items):
                left, right = out.pop(), items[k + 1]
                out.append(self.join(left, right, use))
                k += 2
                continue
            out.append(item)
            k += 1
        return [i for i in out if i.token.kind != "PLACEMARKER"]

    def join(self, left: _Item, right: _Item, use: Token) -> _Item:
        text = left.token.text + right.token.text
        source = SourceFile(f"<'##' in {use.text}>", text)
        scratch = DiagnosticSink()
        tokens = _scan(source, 0, len(text), scratch, directives=False)
        if len(tokens) != 1 or scratch.has_errors:
            self.sink.error(f"'##' makes '{text}', which is not one token", use.span)
            return left
        t = tokens[0]
        return _Item(Token(t.kind, t.text, use.span, t.value), left.hide | right.hide)

    @staticmethod
    def at(token: Token, use: Token) -> Token:
        """``token`` of a macro body as used at ``use`` (it takes the use's span)."""
        return Token(token.kind, token.text, use.span, token.value)


def _folder_of(name: str) -> str:
    folder = os.path.dirname(name)
    return folder if folder else "."


class _IfError(Exception):
    def __init__(self, token):
        self.token = token


_BINARY = {"||": 1, "&&": 2, "==": 3, "!=": 3, "<": 4, ">": 4, "<=": 4, ">=": 4,
           "+": 5, "-": 5, "*": 6, "/": 6, "%": 6}


class _IfExpression:
    """C's integer constant expressions over expanded tokens (identifiers count 0)."""

    def __init__(self, tokens: list):
        self.tokens = tokens

    def peek(self, pos):
        return self.tokens[pos] if pos < len(self.tokens) else None

    def parse(self, pos, min_precedence=1):
        left, pos = self.unary(pos)
        while True:
            t = self.peek(pos)
            if t is not None and t.text == "?" and min_precedence <= 1:
                yes, pos = self.parse(pos + 1)
                colon = self.peek(pos)
                if colon is None or colon.text != ":":
                    raise _IfError(colon)
                no, pos = self.parse(pos + 1)
                left = yes if left else no
                continue
            precedence = _BINARY.get(t.text) if t is not None and t.kind == "OP" else None
            if precedence is None or precedence < min_precedence:
                return left, pos
            right, pos = self.parse(pos + 1, precedence + 1)
            left = _apply(t, left, right)

    def unary(self, pos):
        t = self.peek(pos)
        if t is None:
            raise _IfError(None)
        if t.kind == "OP" and t.text in ("!", "-", "+"):
            value, pos = self.unary(pos + 1)
            return (int(not value) if t.text == "!" else -value if t.text == "-" else value), pos
        if t.kind == "OP" and t.text == "(":
            value, pos = self.parse(pos + 1)
            close = self.peek(pos)
            if close is None or close.text != ")":
                raise _IfError(close)
            return value, pos + 1
        if t.kind == "NUMBER":
            return int(t.value), pos + 1
        if t.kind in ("IDENT", "KEYWORD"):
            return 0, pos + 1
        raise _IfError(t)


def _apply(op: Token, a: int, b: int) -> int:
    text = op.text
    if text in ("/", "%") and b == 0:
        raise _IfError(op)
    return {"||": lambda: int(bool(a or b)), "&&": lambda: int(bool(a and b)),
            "==": lambda: int(a == b), "!=": lambda: int(a != b), "<": lambda: int(a < b),
            ">": lambda: int(a > b), "<=": lambda: int(a <= b), ">=": lambda: int(a >= b),
            "+": lambda: a + b, "-": lambda: a - b, "*": lambda: a * b,
            "/": lambda: int(a / b), "%": lambda: a - b * int(a / b)}[text]()


def preprocess(tokens: list, sink: DiagnosticSink, include_paths=(), defines=None,
               reader=_reader) -> list:
    """The parser's tokens for one file's lexer tokens (see the module doc)."""
    processor = Preprocessor(sink, include_paths, defines, reader)
    end = tokens[-1] if tokens and tokens[-1].kind == "EOF" else None
    try:
        out = processor.run(tokens)
    except TooLarge:
        out = []
    except TooManyErrors:
        raise
    if end is None:
        source = tokens[0].span.source if tokens else SourceFile("<input>", "")
        end = Token("EOF", "", source.span(len(source.text), len(source.text)))
    out.append(end)
    return out

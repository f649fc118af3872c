"""Lexer: source text -> list of tokens.

Contract: `tokenize(source, sink)` never raises for any input.  Characters it
cannot use are reported to the sink and skipped.  The token list always ends
with one EOF token.  Comments (`//...` and `/*...*/`), whitespace and
backslash-newline line continuations vanish.

Token kinds: IDENT, KEYWORD, NUMBER, STRING, OP (punctuation/operators), EOF,
and DIRECTIVE: a preprocessor line (a `#` that is the first token of its
line, up to the end of the line and its continuations); its ``value`` is the
list of the tokens after the `#` (no EOF), its span the whole line.
pfman.preprocess consumes the directives; the parser never sees one.
There are no shift operators, so `>>` is two `>` tokens (convenient for
`fixed<8,0>` in nested contexts).
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from .diagnostics import DiagnosticSink
from .source import SourceFile, Span

KEYWORDS = frozenset("""
surface light extern
float fixed unsigned string void color point vector normal matrix
uniform varying output
transform_as_point transform_as_vector transform_as_normal transform_as_texture unit
if else while for break continue return
illuminance illuminate solar
""".split())

# Longest first, so that '<=' wins over '<'.
OPERATORS = sorted("""
+= -= *= /= == != <= >= && || ##
+ - * / % < > = ! ? : ; , . ^ ( ) [ ] { } #
""".split(), key=len, reverse=True)


@dataclass(frozen=True)
class Token:
    kind: str
    text: str
    span: Span
    value: object = None  # Fraction for NUMBER, str for STRING

    def __repr__(self) -> str:
        return f"Token({self.kind}, {self.text!r})"


def parse_number(text: str) -> Fraction:
    """Exact value of a numeric literal such as `12`, `.5`, `1.5e-3`, `2f`."""
    body = text.rstrip("fF")
    mantissa, _, exponent = body.lower().partition("e")
    value = Fraction(mantissa)
    if exponent:
        value *= Fraction(10) ** int(exponent)
    return value


def tokenize(source: SourceFile, sink: DiagnosticSink) -> list[Token]:
    tokens = _scan(source, 0, len(source.text), sink, directives=True)
    tokens.append(Token("EOF", "", source.span(len(source.text), len(source.text))))
    return tokens


def _directive_end(text: str, pos: int, length: int) -> int:
    """Offset of the newline that ends the directive starting at ``pos`` (or
    ``length``): a backslash-newline continues it, and so does a block comment
    or a string literal that runs on."""
    while pos < length:
        char = text[pos]
        if char == "\n":
            return pos
        if char == "\\" and text.startswith("\n", pos + 1):
            pos += 2
        elif char == "\\" and text.startswith("\r\n", pos + 1):
            pos += 3
        elif text.startswith("/*", pos):
            end = text.find("*/", pos + 2)
            pos = length if end < 0 else end + 2
        elif text.startswith("//", pos):
            end = text.find("\n", pos)
            return length if end < 0 else end
        elif char == '"':
            pos += 1
            while pos < length and text[pos] not in '"\n':
                pos += 2 if text[pos] == "\\" else 1
            pos += 1
        else:
            pos += 1
    return length


def _scan(source: SourceFile, pos: int, length: int, sink: DiagnosticSink,
          directives: bool) -> list[Token]:
    """The tokens of ``source.text[pos:length]`` (no EOF).  With
    ``directives`` a ``#`` first on its line starts a DIRECTIVE token."""
    text = source.text
    tokens: list[Token] = []
    line_start = True            # no token yet on this line
    while pos < length:
        char = text[pos]
        if char in " \t\r\n\f\v":
            line_start = line_start or char == "\n"
            pos += 1
            continue
        if char == "\\" and (text.startswith("\n", pos + 1) or text.startswith("\r\n", pos + 1)):
            pos += 2 if text[pos + 1] == "\n" else 3          # a line continuation
            continue
        if text.startswith("//", pos):
            end = text.find("\n", pos)
            pos = length if end < 0 or end > length else end
            continue
        if text.startswith("/*", pos):
            end = text.find("*/", pos + 2)
            if end < 0 or end + 2 > length:
                sink.error("unterminated comment: '/*' has no matching '*/'", source.span(pos, pos + 2))
                pos = length
            else:
                line_start = line_start or "\n" in text[pos:end]
                pos = end + 2
            continue
        if char == "#" and directives and line_start:
            end = min(_directive_end(text, pos + 1, length), length)
            inner = _scan(source, pos + 1, end, sink, directives=False)
            tokens.append(Token("DIRECTIVE", text[pos:end].rstrip(), source.span(pos, end), inner))
            pos = end
            continue
        line_start = False
        if char.isalpha() or char == "_":
            end = pos + 1
            while end < length and (text[end].isalnum() or text[end] == "_"):
                end += 1
            word = text[pos:end]
            kind = "KEYWORD" if word in KEYWORDS else "IDENT"
            tokens.append(Token(kind, word, source.span(pos, end)))
            pos = end
            continue
        if char.isdigit() or (char == "." and pos + 1 < length and text[pos + 1].isdigit()):
            end = pos
            while end < length and text[end].isdigit():
                end += 1
            if end < length and text[end] == ".":
                end += 1
                while end < length and text[end].isdigit():
                    end += 1
            if end < length and text[end] in "eE":
                probe = end + 1
                if probe < length and text[probe] in "+-":
                    probe += 1
                if probe < length and text[probe].isdigit():
                    end = probe
                    while end < length and text[end].isdigit():
                        end += 1
            if end < length and text[end] in "fF":
                end += 1
            literal = text[pos:end]
            if end < length and (text[end].isalpha() or text[end] == "_"):
                bad_end = end
                while bad_end < length and (text[bad_end].isalnum() or text[bad_end] == "_"):
                    bad_end += 1
                sink.error(f"malformed number '{text[pos:bad_end]}'", source.span(pos, bad_end))
                end = bad_end
            try:
                value = parse_number(literal)
            except (ValueError, ZeroDivisionError, OverflowError):
                value = Fraction(0)
            if abs(value) > Fraction(10) ** 60:
                sink.error(f"number '{literal}' is too large", source.span(pos, end))
                value = Fraction(0)
            tokens.append(Token("NUMBER", literal, source.span(pos, end), value))
            pos = end
            continue
        if char == '"':
            end = pos + 1
            chars: list[str] = []
            closed = False
            while end < length:
                c = text[end]
                if c == "\\" and end + 1 < length:
                    nxt = text[end + 1]
                    chars.append({"n": "\n", "t": "\t"}.get(nxt, nxt))
                    end += 2
                    continue
                if c == '"':
                    closed = True
                    end += 1
                    break
                if c == "\n":
                    break
                chars.append(c)
                end += 1
            if not closed:
                sink.error("unterminated string literal", source.span(pos, end))
            tokens.append(Token("STRING", text[pos:end], source.span(pos, end), "".join(chars)))
            pos = end
            continue
        for op in OPERATORS:
            if text.startswith(op, pos):
                tokens.append(Token("OP", op, source.span(pos, pos + len(op))))
                pos += len(op)
                break
        else:
            shown = char if char.isprintable() else f"\\x{ord(char):02x}" if ord(char) < 256 else f"U+{ord(char):04X}"
            sink.error(f"unexpected character '{shown}'", source.span(pos, pos + 1))
            pos += 1
    return tokens

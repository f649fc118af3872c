"""Diagnostics: errors, warnings and notes with source locations.

Contract: every problem the compiler finds in a user's source becomes a
`Diagnostic` in a `DiagnosticSink`; nothing is raised at the user.  A rendered
diagnostic is

    file:line:col: error: message
    <the source line>
    <spaces>^

followed by its notes, each rendered the same way with `note:`.  A message in
a file read by ``#include`` (pfman.preprocess) is followed by one note per
level of the include chain, innermost first: "in the file included from here"
at each ``#include`` line.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from .source import Span

ERROR = "error"
WARNING = "warning"
NOTE = "note"


@dataclass
class Note:
    message: str
    span: Span | None


@dataclass
class Diagnostic:
    severity: str  # ERROR or WARNING
    message: str
    span: Span | None
    notes: list[Note] = field(default_factory=list)

    @property
    def line(self) -> int:
        return self.span.line if self.span else 0

    @property
    def col(self) -> int:
        return self.span.col if self.span else 0

    def render(self) -> str:
        parts = [_render_one(self.severity, self.message, self.span)]
        parts += [_render_one(NOTE, "in the file included from here", at)
                  for at in include_chain(self.span)]
        for note in self.notes:
            parts.append(_render_one(NOTE, note.message, note.span))
        return "\n".join(parts)

    def __str__(self) -> str:
        return self.render()


def include_chain(span: Span | None) -> list:
    """The spans of the #include lines through which ``span``'s file was read."""
    out = []
    source = span.source if span is not None else None
    while source is not None and source.included_from is not None:
        out.append(source.included_from)
        source = source.included_from.source
    return out


def _render_one(severity: str, message: str, span: Span | None) -> str:
    if span is None:
        return f"pfman: {severity}: {message}"
    line, col = span.source.line_col(span.start)
    header = f"{span.source.name}:{line}:{col}: {severity}: {message}"
    source_line = span.source.line_text(line)
    # Keep tabs in the padding so the caret lines up under tab-indented code.
    padding = "".join(ch if ch == "\t" else " " for ch in source_line[: col - 1])
    return f"{header}\n{source_line}\n{padding}^"


class TooManyErrors(Exception):
    """Raised inside a pass when the sink's error limit is reached; callers stop."""


class DiagnosticSink:
    """Collects diagnostics from every pass; bounded so hostile input stays fast."""

    def __init__(self, max_errors: int = 100):
        self.diagnostics: list[Diagnostic] = []
        self.max_errors = max_errors
        self.error_count = 0

    def error(self, message: str, span: Span | None, notes: list[Note] | None = None) -> Diagnostic:
        diagnostic = Diagnostic(ERROR, message, span, list(notes or []))
        self.diagnostics.append(diagnostic)
        self.error_count += 1
        if self.error_count >= self.max_errors:
            raise TooManyErrors()
        return diagnostic

    def warning(self, message: str, span: Span | None, notes: list[Note] | None = None) -> Diagnostic:
        diagnostic = Diagnostic(WARNING, message, span, list(notes or []))
        self.diagnostics.append(diagnostic)
        return diagnostic

    @property
    def has_errors(self) -> bool:
        return self.error_count > 0

    def sorted(self) -> list[Diagnostic]:
        """Diagnostics in source order (stable for equal positions)."""
        return sorted(self.diagnostics, key=lambda d: d.span.order if d.span else (-1,))

    def render(self) -> str:
        return "\n".join(d.render() for d in self.sorted())

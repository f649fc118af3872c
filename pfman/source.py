"""Source files and spans.

Contract: a `SourceFile` owns the text of one input and maps character offsets
to 1-based (line, column).  A `Span` is a half-open character range
[start, end) in one `SourceFile`; every token, AST node and diagnostic carries
one, so any later pass can point back at the user's source.
"""
from __future__ import annotations

import bisect
from dataclasses import dataclass, field


class SourceFile:
    """The text of one shader source and a line table over it."""

    def __init__(self, name: str, text: str):
        self.name = name
        self.text = text
        self.included_from: "Span | None" = None     # the #include that read this file
        self._line_starts = [0]
        for index, char in enumerate(text):
            if char == "\n":
                self._line_starts.append(index + 1)

    def line_col(self, offset: int) -> tuple[int, int]:
        """1-based line and column of a character offset (clamped to the text)."""
        offset = max(0, min(offset, len(self.text)))
        line_index = bisect.bisect_right(self._line_starts, offset) - 1
        return line_index + 1, offset - self._line_starts[line_index] + 1

    def line_text(self, line: int) -> str:
        """The text of a 1-based line, without its newline."""
        if line < 1 or line > len(self._line_starts):
            return ""
        start = self._line_starts[line - 1]
        end = self.text.find("\n", start)
        if end < 0:
            end = len(self.text)
        return self.text[start:end].rstrip("\r")

    def span(self, start: int, end: int) -> "Span":
        return Span(self, start, end)

    def __repr__(self) -> str:
        return f"SourceFile({self.name!r})"


@dataclass(frozen=True, eq=False)
class Span:
    """A half-open character range [start, end) of one source file."""

    source: SourceFile = field(repr=False)
    start: int
    end: int

    @property
    def line(self) -> int:
        return self.source.line_col(self.start)[0]

    @property
    def col(self) -> int:
        return self.source.line_col(self.start)[1]

    @property
    def end_line_col(self) -> tuple[int, int]:
        return self.source.line_col(max(self.start, self.end - 1) if self.end > self.start else self.start)

    @property
    def text(self) -> str:
        return self.source.text[self.start:self.end]

    def to(self, other: "Span") -> "Span":
        """The smallest span covering self and other (same file; from another
        file -- a construct that runs into an included file -- just self)."""
        if other.source is not self.source:
            return self
        return Span(self.source, min(self.start, other.start), max(self.end, other.end))

    @property
    def order(self) -> tuple:
        """A sort key in reading order across included files: the offsets of
        the #include lines that lead here, then this span's start."""
        key = [self.start]
        source = self.source
        while source.included_from is not None:
            key.append(source.included_from.start)
            source = source.included_from.source
        return tuple(reversed(key))

    def describe(self) -> str:
        """`line:col-line:col`, used by dumps."""
        line, col = self.source.line_col(self.start)
        end_line, end_col = self.end_line_col
        return f"{line}:{col}-{end_line}:{end_col}"

    def __eq__(self, other: object) -> bool:
        return (isinstance(other, Span) and other.source is self.source
                and other.start == self.start and other.end == self.end)

    def __hash__(self) -> int:
        return hash((id(self.source), self.start, self.end))

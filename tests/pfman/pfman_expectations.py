"""Reading the expectations written inside test .pf files.

A case file states what the compiler must report, Crafting-Interpreters style:

    float a = s;   // error: <substring of the message>
    float b;       // warning: <substring>
    x = 1;         // note: <substring>        (some diagnostic has a note here)
    ...            // error@+1: <substring>    (the diagnostic is one line below)
    // error@inc.h:7: <substring> (the diagnostic is at line 7 of the file inc.h,
                                  read by #include; the others must be in the case file)
    // expect-ok                               (at the top: nothing is reported)

Every error and warning the compiler reports must be expected (same line,
message contains the substring), and every expectation must be met.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

_WHERE = r"(?:@[+-]\d+|@[\w.-]+:\d+)"
_EXPECT = re.compile(r"//\s*(error|warning|note)(" + _WHERE + r")?:\s*(.*?)\s*(?=//\s*(?:error|warning|note)"
                     + _WHERE + r"?:|$)")


@dataclass
class Expectation:
    severity: str
    line: int
    text: str
    file: str | None = None      # basename of an included file; None: the case file


def read_expectations(text: str) -> tuple[list[Expectation], bool]:
    expectations = []
    expect_ok = False
    for number, line in enumerate(text.splitlines(), start=1):
        if line.strip() == "// expect-ok":
            expect_ok = True
        for severity, offset, message in _EXPECT.findall(line):
            if ":" in offset:
                name, _, at = offset[1:].rpartition(":")
                expectations.append(Expectation(severity, int(at), message, name))
                continue
            target = number + (int(offset[1:]) if offset else 0)
            expectations.append(Expectation(severity, target, message))
    return expectations, expect_ok


def _in_file(span, expectation) -> bool:
    if span is None:
        return expectation.file is None
    if expectation.file is None:
        return span.source.included_from is None
    return span.source.name.replace("\\", "/").rsplit("/", 1)[-1] == expectation.file


def compare(result, expectations: list[Expectation]) -> list[str]:
    """Problems (empty when the diagnostics match the expectations)."""
    problems = []
    reported = [d for d in result.diagnostics]
    matched = set()
    for expectation in expectations:
        if expectation.severity == "note":
            found = any(note.span is not None and note.span.line == expectation.line
                        and _in_file(note.span, expectation) and expectation.text in note.message
                        for d in reported for note in d.notes)
            if not found:
                problems.append(f"missing note at line {expectation.line}: {expectation.text!r}")
            continue
        for index, diagnostic in enumerate(reported):
            if index in matched:
                continue
            if diagnostic.severity == expectation.severity and diagnostic.line == expectation.line \
                    and _in_file(diagnostic.span, expectation) and expectation.text in diagnostic.message:
                matched.add(index)
                break
        else:
            problems.append(f"missing {expectation.severity} at line {expectation.line}: {expectation.text!r}")
    for index, diagnostic in enumerate(reported):
        if index not in matched:
            problems.append(f"unexpected {diagnostic.severity}: {diagnostic.render()}")
    return problems

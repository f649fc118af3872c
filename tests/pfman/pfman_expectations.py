"""Reading the expectations written inside test .pf files.

A case file states what the compiler must report, Crafting-Interpreters style:

    float a = s;   // error: <substring of the message>
    float b;       // warning: <substring>
    x = 1;         // note: <substring>        (some diagnostic has a note here)
    ...            // error@+1: <substring>    (the diagnostic is one line below)
    // expect-ok                               (at the top: nothing is reported)

Every error and warning the compiler reports must be expected (same line,
message contains the substring), and every expectation must be met.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

_EXPECT = re.compile(r"//\s*(error|warning|note)(@[+-]\d+)?:\s*(.*?)\s*(?=//\s*(?:error|warning|note)(?:@[+-]\d+)?:|$)")


@dataclass
class Expectation:
    severity: str
    line: int
    text: str


def read_expectations(text: str) -> tuple[list[Expectation], bool]:
    expectations = []
    expect_ok = False
    for number, line in enumerate(text.splitlines(), start=1):
        if line.strip() == "// expect-ok":
            expect_ok = True
        for severity, offset, message in _EXPECT.findall(line):
            target = number + (int(offset[1:]) if offset else 0)
            expectations.append(Expectation(severity, target, message))
    return expectations, expect_ok


def compare(result, expectations: list[Expectation]) -> list[str]:
    """Problems (empty when the diagnostics match the expectations)."""
    problems = []
    reported = [d for d in result.diagnostics]
    matched = set()
    for expectation in expectations:
        if expectation.severity == "note":
            found = any(note.span is not None and note.span.line == expectation.line
                        and expectation.text in note.message
                        for d in reported for note in d.notes)
            if not found:
                problems.append(f"missing note at line {expectation.line}: {expectation.text!r}")
            continue
        for index, diagnostic in enumerate(reported):
            if index in matched:
                continue
            if diagnostic.severity == expectation.severity and diagnostic.line == expectation.line \
                    and expectation.text in diagnostic.message:
                matched.add(index)
                break
        else:
            problems.append(f"missing {expectation.severity} at line {expectation.line}: {expectation.text!r}")
    for index, diagnostic in enumerate(reported):
        if index not in matched:
            problems.append(f"unexpected {diagnostic.severity}: {diagnostic.render()}")
    return problems

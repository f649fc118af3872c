"""Format names of the verification campaigns: parse and print.

Names: ``binary16``, ``bfloat16``, ``binary32``, ``binary64`` and ``float<E,M>`` (``E``
exponent bits, ``M`` stored fraction bits) for ``FloatFormat``; ``fixed<S,E>`` (signed) and
``ufixed<S,E>`` (unsigned) for ``FixedFormat`` (``S`` bits, ``E`` fractional bits, which may
be negative).  ``format_name`` gives the canonical name back (a named float format by its
name: ``float<5,10>`` prints as ``binary16``).
"""
from __future__ import annotations

import re

from ..fixed_format import FixedFormat
from ..float_format import BFLOAT16, FLOAT16, FLOAT32, FLOAT64, FloatFormat

NAMED = {"binary16": FLOAT16, "bfloat16": BFLOAT16, "binary32": FLOAT32, "binary64": FLOAT64}
_FORM = re.compile(r"^(float|fixed|ufixed)<\s*(-?\d+)\s*,\s*(-?\d+)\s*>$")
EXPECTED = "binary16, bfloat16, binary32, binary64, float<E,M>, fixed<S,E> or ufixed<S,E>"


def parse_format(name: str) -> FloatFormat | FixedFormat:
    """The format a campaign name denotes; ValueError naming the bad name otherwise."""
    if not isinstance(name, str):
        raise ValueError(f"format name must be a string, got {name!r}; expected {EXPECTED}")
    text = name.strip()
    if text in NAMED:
        return NAMED[text]
    m = _FORM.match(text)
    if not m:
        raise ValueError(f"unknown format name {name!r}; expected {EXPECTED}")
    kind, x, y = m.group(1), int(m.group(2)), int(m.group(3))
    try:
        if kind == "float":
            return FloatFormat(x, y)
        return FixedFormat(x, y, signed=(kind == "fixed"))
    except ValueError as e:
        raise ValueError(f"format {name!r}: {e}") from None


def format_name(fmt: FloatFormat | FixedFormat) -> str:
    """Canonical campaign name of ``fmt`` (inverse of ``parse_format``)."""
    if isinstance(fmt, FloatFormat):
        for n, f in NAMED.items():
            if f == fmt:
                return n
        return f"float<{fmt.exp_bits},{fmt.man_bits}>"
    if isinstance(fmt, FixedFormat):
        return f"{'fixed' if fmt.signed else 'ufixed'}<{fmt.size},{fmt.exp}>"
    raise TypeError(f"not a FloatFormat or FixedFormat: {fmt!r}")


def parse_formats(names) -> list:
    """A comma-separated string or a list of names -> formats (in the order given)."""
    if isinstance(names, str):
        names = _split_top_level(names)
    return [parse_format(n) for n in names]


def _split_top_level(text: str) -> list[str]:
    """Split at the commas outside <...>: "float<4,3>,binary16" -> two names."""
    out, depth, cur = [], 0, ""
    for ch in text:
        if ch == "<":
            depth += 1
        elif ch == ">":
            depth -= 1
        if ch == "," and depth == 0:
            out.append(cur)
            cur = ""
        else:
            cur += ch
    out.append(cur)
    return [s.strip() for s in out if s.strip()]

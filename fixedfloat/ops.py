"""One public name per operation: ``ff.sqrt(x)`` takes a ``Fixed`` and a ``Float``.

Each function runs its operands' operation: the first operand that is a
``Float`` or a ``Fixed`` decides, as the left operand of an operator does
(``ff.add(x, 2)`` is ``x + 2``, ``ff.add(2, x)`` is ``2 + x``); a Python or
numpy number follows that class's mixed-operand rule; with no Fixed or Float
operand the Fixed rule applies (``ff.add(3, 4)`` is a fixed-point add).  A
Fixed mixed with a Float raises TypeError, as the operators do.

Semantics, result formats, rounding and cycles are those of
``fixedfloat.fixed`` (Fixed) and ``fixedfloat.floating`` (Float; its
arithmetic is its operators); these functions only choose.  ``out=`` (a
``FixedFormat`` to wrap the result into) exists for Fixed operands only.

    ff.sqrt(x)            # fixed.sqrt or floating.sqrt by the class of x
    ff.minimum(x, 0.5)    # fixed: exact; float: IEEE minNum
"""

from __future__ import annotations

import operator

from . import fixed as _fx
from . import floating as _fl
from .fixed import Fixed
from .floating import Float

__all__ = ["add", "sub", "mul", "div", "mod", "neg", "absolute", "sqrt", "minimum", "maximum",
           "floor", "ceil", "trunc", "rint"]

#: operation name -> (Fixed implementation, Float implementation)
_IMPLEMENTATIONS = {
    "add": (_fx.add, operator.add),
    "sub": (_fx.sub, operator.sub),
    "mul": (_fx.mul, operator.mul),
    "div": (_fx.div, operator.truediv),
    "mod": (_fx.mod, _fl.mod),
    "neg": (_fx.neg, operator.neg),
    "absolute": (_fx.absolute, operator.abs),
    "sqrt": (_fx.sqrt, _fl.sqrt),
    "minimum": (_fx.minimum, _fl.minimum),
    "maximum": (_fx.maximum, _fl.maximum),
    "floor": (_fx.floor, _fl.floor),
    "ceil": (_fx.ceil, _fl.ceil),
    "trunc": (_fx.trunc, _fl.trunc),
    "rint": (_fx.rint, _fl.rint),
}


def _is_float(operands) -> bool:
    for x in operands:
        if isinstance(x, Float):
            return True
        if isinstance(x, Fixed):
            return False
    return False


def _run(name: str, operands: tuple, out=None):
    fixed_op, float_op = _IMPLEMENTATIONS[name]
    if not _is_float(operands):
        return fixed_op(*operands) if out is None else fixed_op(*operands, out=out)
    if out is not None:
        raise TypeError(f"{name}(..., out={out!r}): out= names the FixedFormat of a Fixed "
                        f"result; a Float result keeps its operands' format (convert it "
                        f"with .to_format(fmt))")
    return float_op(*operands)


def add(a, b, out=None):
    """``a + b`` (Fixed: exact or wrapped into ``out``; Float: rounded in the current mode)."""
    return _run("add", (a, b), out)


def sub(a, b, out=None):
    """``a - b`` (as ``add``)."""
    return _run("sub", (a, b), out)


def mul(a, b, out=None):
    """``a * b`` (Fixed: exact, sizes and exponents add, or wrapped into ``out``)."""
    return _run("mul", (a, b), out)


def div(a, b, out=None):
    """``a / b`` (Fixed: truncated toward zero in the dividend's format or ``out``)."""
    return _run("div", (a, b), out)


def mod(a, b, out=None):
    """RenderMan ``a - b*floor(a/b)`` (Fixed: exact; Float: each step rounded)."""
    return _run("mod", (a, b), out)


def neg(a, out=None):
    """``-a`` (Float: flips the sign bit only)."""
    return _run("neg", (a,), out)


def absolute(a, out=None):
    """``|a|`` (Fixed: an unsigned format for a signed operand; Float: clears the sign bit)."""
    return _run("absolute", (a,), out)


def sqrt(a):
    """Square root (Fixed: floor of the exact root; Float: correctly rounded)."""
    return _run("sqrt", (a,))


def minimum(a, b):
    """Smaller of ``a`` and ``b`` (Fixed: exact; Float: IEEE minNum, -0 < +0)."""
    return _run("minimum", (a, b))


def maximum(a, b):
    """Larger of ``a`` and ``b`` (Fixed: exact; Float: IEEE maxNum, +0 > -0)."""
    return _run("maximum", (a, b))


def floor(a):
    """Largest integer <= ``a`` (exact; Fixed: into an integer format)."""
    return _run("floor", (a,))


def ceil(a):
    """Smallest integer >= ``a`` (exact)."""
    return _run("ceil", (a,))


def trunc(a):
    """``a`` rounded toward zero (exact)."""
    return _run("trunc", (a,))


def rint(a):
    """``a`` rounded to an integer in the current rounding mode (exact)."""
    return _run("rint", (a,))

"""Per-lane boolean algebra on conditions, charged as PE flag operations.

A comparison of ``Fixed`` or ``Float`` arrays leaves one condition bit per lane
(a numpy bool array here; on the PE a flag, stored as a byte when kept).
Combining conditions is PE work, one ``flag`` micro-op per two-input operation
(``fixedfloat.costs``), so library code that combines conditions calls these
instead of numpy's ``&``, ``|``, ``^``, ``~``, which would be free host work.

    ok = ff.flag_and(x > 0.0, ff.flag_not(x == inf))      # 2 flag cycles

* Inputs: bool arrays (anything numpy turns into one; ints must be 0/1) or
  Python bools, broadcast as numpy does.  Output: a bool array.
* Cost: ``flag_not`` one ``flag``; ``flag_and``/``flag_or`` of n inputs n - 1
  ``flag``s; ``flag_xor`` one ``flag``.  Same bits and cycles on both engines
  (``engine.dispatch``; the microcode is ``alu.flag_*``).
"""

from __future__ import annotations

import numpy as np

from . import alu
from .engine import dispatch

__all__ = ["flag_not", "flag_and", "flag_or", "flag_xor"]

_U8 = np.uint8


def _cond(c, name: str) -> np.ndarray:
    a = np.asarray(c)
    if a.dtype == bool:
        return a
    if a.dtype.kind not in "biu" or ((a != 0) & (a != 1)).any():
        raise TypeError(f"{name}: conditions must be bool arrays (or 0/1 integers), "
                        f"got dtype {a.dtype}")
    return a != 0


_MICRO = {"and": alu.flag_and, "or": alu.flag_or, "xor": alu.flag_xor}
_FAST = {"and": np.logical_and, "or": np.logical_or, "xor": np.logical_xor}


def _binary(op: str, a, b) -> np.ndarray:
    def micro(x, y):
        x, y = np.broadcast_arrays(x.astype(_U8), y.astype(_U8))
        return _MICRO[op](x, y) != 0
    dummies = lambda: (np.zeros(1, bool), np.zeros(1, bool))
    return np.asarray(dispatch(f"flag.{op}", (), micro, _FAST[op], (a, b), dummies))


def flag_not(a) -> np.ndarray:
    """Per lane, not ``a`` (one flag op)."""
    a = _cond(a, "flag_not")
    dummies = lambda: (np.zeros(1, bool),)
    return np.asarray(dispatch("flag.not", (), lambda x: alu.flag_not(x.astype(_U8)) != 0,
                               np.logical_not, (a,), dummies))


def flag_and(a, b, *more) -> np.ndarray:
    """Per lane, all of the conditions (one flag op per input after the first)."""
    out = _binary("and", _cond(a, "flag_and"), _cond(b, "flag_and"))
    for c in more:
        out = _binary("and", out, _cond(c, "flag_and"))
    return out


def flag_or(a, b, *more) -> np.ndarray:
    """Per lane, any of the conditions (one flag op per input after the first)."""
    out = _binary("or", _cond(a, "flag_or"), _cond(b, "flag_or"))
    for c in more:
        out = _binary("or", out, _cond(c, "flag_or"))
    return out


def flag_xor(a, b) -> np.ndarray:
    """Per lane, exactly one of ``a``, ``b`` (one flag op)."""
    return _binary("xor", _cond(a, "flag_xor"), _cond(b, "flag_xor"))

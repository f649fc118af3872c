"""When mathlib may run a word-level twin instead of its PE operations.

mathlib's functions are programs of ``fixedfloat`` operations: those are what the cycle
counts come from and what the microcode engine runs byte by byte.  Where such a program's
Python-level cost dominates on the fast engine, a module may give a piece of it a
*word-level twin*: the same integer arithmetic written directly in numpy int64 (floors,
wraps and selects as the operations define them), returning the same bits.  A twin runs only
when ``word_level()`` is true -- the fast engine, no cycle counter or recording frame active
(a count must see the operations' charges) and no ``operations_only()`` block -- and each
twin's tests compare it with its operations on boundary and random inputs.
"""
from __future__ import annotations

from contextlib import contextmanager

from fixedfloat.cycles import counting
from fixedfloat.engine import current_engine

__all__ = ["word_level", "operations_only"]

_OPS_ONLY = [0]


def word_level() -> bool:
    """True where a word-level twin may replace PE operations (module docstring)."""
    return not _OPS_ONLY[0] and current_engine() == "fast" and not counting()


@contextmanager
def operations_only():
    """Inside the block mathlib runs its PE operations everywhere (no word-level twin): the
    reference the twins are tested against; the bits are the same either way."""
    _OPS_ONLY[0] += 1
    try:
        yield
    finally:
        _OPS_ONLY[0] -= 1

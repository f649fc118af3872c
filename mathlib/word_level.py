"""When mathlib may run a word-level twin instead of its PE operations.

mathlib's functions are programs of ``fixedfloat`` operations: those are what the cycle
counts come from and what the microcode engine runs byte by byte.  Where such a program's
Python-level cost dominates on the fast engine, a module may give a piece of it a
*word-level twin*: the same integer arithmetic written directly in numpy int64 (floors,
wraps and selects as the operations define them), returning the same bits.  A twin runs only
when ``word_level()`` is true -- the fast engine, no cycle counter or recording frame active
(a count must see the operations' charges) and no ``operations_only()`` block -- and each
twin's tests compare it with its operations on boundary and random inputs.

``Words`` and the functions after it are the Fixed operations a twin is written with, on int64
words whose exact range each step carries along (from the operands' formats or ranges, never
from the data): ``mul``, ``add``, ``sub``, ``cast`` and ``select`` compute what ``ff.mul``,
``ff.add``, ``ff.sub``, ``ff.cast`` (rounding "down") and ``ff.where`` define -- the exact
result, low bits truncated (floor) to the result format's exponent, wrapped into its size --
in one to three numpy passes.  The wrap is skipped where the carried range proves it changes
nothing; a step whose exact value might not fit int64 raises ``WordRangeError`` (a twin
must then keep the operation).  tests/mathlib/test_word_level.py checks each against its
operation.

A program written once against ``FIXED_OPS`` / ``WORD_OPS`` (two namespaces with the same
names: ``const``, ``mul``, ``add``, ``sub``, ``cast``, ``select``, ``reinterpret``) is its own twin: ``run``
evaluates it on words where ``word_level()`` allows it and on Fixed operations otherwise
(``mathlib.fixed_kernels`` is written this way).
"""
from __future__ import annotations

from contextlib import contextmanager
from typing import NamedTuple

import numpy as np

from fixedfloat import Fixed, FixedFormat
import fixedfloat as ff
from fixedfloat.where import where as ff_where
from fixedfloat.cycles import counting
from fixedfloat.engine import current_engine

__all__ = ["word_level", "operations_only", "Words", "WordRangeError", "words", "const", "mul",
           "add", "sub", "cast", "select", "reinterpret", "fixed", "wrap", "FIXED_OPS", "WORD_OPS", "run"]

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


_I64 = np.int64
_I64_LO, _I64_HI = -(1 << 63), (1 << 63) - 1


class Words(NamedTuple):
    """Fixed-point values as int64 words (an array, or a Python int for a constant) at
    exponent ``exp`` (value = raw 2^-exp), every raw within [lo, hi]."""
    raw: object
    exp: int
    lo: int
    hi: int


def words(x: Fixed) -> Words:
    """A Fixed's raws (int64; no copy) with its format's range."""
    f = x.fmt
    if f.size == 64 and not f.signed:
        raise WordRangeError(f"word-level twins hold int64 words; {f} needs uint64")
    return Words(x.raw, f.exp, f.min_raw, f.max_raw)


def const(x: Fixed) -> Words:
    """A scalar Fixed constant as a Python int with its exact value as the range."""
    v = int(np.asarray(x.raw).reshape(()))
    return Words(v, x.fmt.exp, v, v)


class WordRangeError(ValueError):
    """A word-level step whose exact range does not fit int64."""


def _fits(lo: int, hi: int, what: str) -> None:
    if not (_I64_LO <= lo and hi <= _I64_HI):
        raise WordRangeError(f"word-level {what}: range [{lo}, {hi}] does not fit int64")


def _own(r):
    """``r`` as an int64 array the caller may overwrite (scalars and views are copied)."""
    return np.array(r, dtype=_I64) if not isinstance(r, np.ndarray) or r.base is not None \
        or r.dtype != _I64 else r


def _into(r, e: int, lo: int, hi: int, out: FixedFormat) -> Words:
    """Exact words r (fresh, owned) at exponent e, range [lo, hi], stored in ``out``: floor to
    out.exp (or an exact left shift), then wrapped into out.size unless the range fits."""
    s = e - out.exp
    if s > 0:
        r >>= _I64(s) if s < 64 else _I64(63)
        lo, hi = lo >> s, hi >> s
    elif s < 0:                         # exact, or modulo 2^64 (then the wrap below: size <= 64)
        lo, hi = lo << -s, hi << -s
        if -s < 64:
            r.view(np.uint64).__ilshift__(np.uint64(-s))
        else:
            r[...] = 0
    if out.min_raw <= lo and hi <= out.max_raw:
        return Words(r, out.exp, lo, hi)
    return Words(wrap(r, out), out.exp, out.min_raw, out.max_raw)


def wrap(v: np.ndarray, fmt: FixedFormat) -> np.ndarray:
    """int64 words ``v`` reduced modulo 2^size into ``fmt``'s range *in place* (the Fixed
    operations' "high bits wrapped"); returns ``v``."""
    if fmt.signed:
        sh = _I64(64 - fmt.size)
        if sh:
            v <<= sh
            v >>= sh
    else:
        v &= _I64((1 << fmt.size) - 1)
    return v


def _shifted(a: Words, e: int):
    """a's raws at the finer exponent e >= a.exp (exact), with the range."""
    k = e - a.exp
    if not k:
        return a.raw, a.lo, a.hi
    lo, hi = a.lo << k, a.hi << k
    _fits(lo, hi, "alignment")
    return (a.raw << k if isinstance(a.raw, int) else np.left_shift(a.raw, _I64(k))), lo, hi


def mul(a: Words, b: Words, out: FixedFormat) -> Words:
    """``ff.mul(a, b, out=out)``: the exact product, floored to out.exp, wrapped."""
    c = (a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi)
    lo, hi = min(c), max(c)
    _fits(lo, hi, "product")
    r = np.multiply(a.raw, b.raw, dtype=_I64)
    return _into(_own(r), a.exp + b.exp, lo, hi, out)


def add(a: Words, b: Words, out: FixedFormat, sign: int = 1) -> Words:
    """``ff.add(a, b, out=out)`` (``sign=-1``: ``ff.sub``): the exact sum at the finer
    exponent, floored to out.exp, wrapped."""
    e = max(a.exp, b.exp)
    (x, xlo, xhi), (y, ylo, yhi) = _shifted(a, e), _shifted(b, e)
    lo, hi = (xlo + ylo, xhi + yhi) if sign > 0 else (xlo - yhi, xhi - ylo)
    _fits(lo, hi, "sum")
    r = np.add(x, y, dtype=_I64) if sign > 0 else np.subtract(x, y, dtype=_I64)
    return _into(_own(r), e, lo, hi, out)


def sub(a: Words, b: Words, out: FixedFormat) -> Words:
    """``ff.sub(a, b, out=out)``."""
    return add(a, b, out, sign=-1)


def cast(a: Words, out: FixedFormat) -> Words:
    """``ff.cast(a, out)`` with the default rounding "down" and overflow "wrap"."""
    return _into(np.array(a.raw, dtype=_I64), a.exp, a.lo, a.hi, out)


def select(cond, a: Words, b: Words) -> Words:
    """``ff.where(cond, a, b)`` for operands of one exponent."""
    if a.exp != b.exp:
        raise ValueError(f"word-level select: exponents differ ({a.exp} vs {b.exp})")
    if isinstance(a.raw, int) and isinstance(b.raw, int):     # b + c (a - b) modulo 2^64:
        d = (a.raw - b.raw + (1 << 63)) % (1 << 64) - (1 << 63)  # faster than np.where here
        r = np.multiply(cond, _I64(d), dtype=_I64)
        r += _I64(b.raw)
    else:
        r = np.where(cond, a.raw, b.raw)
    return Words(r, a.exp, min(a.lo, b.lo), max(a.hi, b.hi))


def reinterpret(a: Words, fmt: FixedFormat) -> Words:
    """The same raws read in ``fmt`` (no PE work: ``Fixed.from_raw(a.raw, fmt)``)."""
    if a.lo < fmt.min_raw or a.hi > fmt.max_raw:
        raise WordRangeError(f"word-level reinterpret: range [{a.lo}, {a.hi}] is not within {fmt}")
    return Words(a.raw, fmt.exp, a.lo, a.hi)


def fixed(w: Words, fmt: FixedFormat, shape) -> Fixed:
    """The words as a Fixed of ``fmt`` (its exponent, a range within it) and ``shape``."""
    if w.exp != fmt.exp or w.lo < fmt.min_raw or w.hi > fmt.max_raw:
        raise ValueError(f"word-level result (exp {w.exp}, range [{w.lo}, {w.hi}]) is not "
                         f"stored in {fmt}")
    r = np.broadcast_to(np.asarray(w.raw, dtype=_I64), shape)
    return Fixed(r if r.flags.writeable else np.array(r), fmt, _trusted=True)


class FIXED_OPS:
    """The program's operations as ``fixedfloat`` Fixed operations (they charge cycles)."""
    const = staticmethod(lambda x: x)
    mul = staticmethod(lambda a, b, out: ff.mul(a, b, out=out))
    add = staticmethod(lambda a, b, out: ff.add(a, b, out=out))
    sub = staticmethod(lambda a, b, out: ff.sub(a, b, out=out))
    cast = staticmethod(lambda a, out: ff.cast(a, out))
    select = staticmethod(lambda c, a, b: ff_where(c, a, b))
    reinterpret = staticmethod(lambda a, fmt: Fixed.from_raw(a.raw, fmt))


class WORD_OPS:
    """The same operations on ``Words`` (this module's functions)."""
    const = staticmethod(const)
    mul = staticmethod(mul)
    add = staticmethod(add)
    sub = staticmethod(sub)
    cast = staticmethod(cast)
    select = staticmethod(select)
    reinterpret = staticmethod(reinterpret)


def run(program, args: tuple, fmt: FixedFormat, *, consts: tuple = ()) -> Fixed:
    """``program(ops, *args, *consts)`` -> a value stored in ``fmt``: on ``WORD_OPS`` with
    ``args`` (Fixed arrays, broadcast together) as words where ``word_level()`` allows it and
    every step fits int64, else on ``FIXED_OPS``.  ``consts`` are passed through unchanged
    (scalar Fixed constants: the program lifts them with ``ops.const``)."""
    if word_level():
        try:
            shape = np.broadcast_shapes(*(a.shape for a in args))
            return fixed(program(WORD_OPS, *(words(a) for a in args), *consts), fmt, shape)
        except WordRangeError:
            pass
    return program(FIXED_OPS, *args, *consts)

"""Rounding and overflow modes, and the rounding rules, stated once.

Rounding modes (how a value between two representable neighbours is
resolved; "ties" = exactly half-way):

=============  ===========================================================
``"down"``     toward -inf.  For fixed point this is two's-complement
               truncation (drop the low bits) and it is the fixed default.
``"up"``       toward +inf.
``"zero"``     toward zero (truncate the magnitude).
``"half_up"``  to nearest, ties toward +inf.
``"half_even"`` to nearest, ties to the even neighbour (IEEE default; the
               float default).
``"half_away"`` to nearest, ties away from zero.
=============  ===========================================================

Overflow modes (fixed point): ``"wrap"`` (two's-complement wrap-around,
the default; what a PE does when it keeps only the low bytes) and
``"saturate"`` (clamp to the format's min/max).

Floating-point operators use the *current* rounding mode, set with
``with fixedfloat.rounding("zero"): ...``; conversions take ``rounding=``.

The rules
---------
Every rounding in the library -- a fixed-point cast, a float result packed
into its format, a conversion -- keeps an integer ``q`` (a two's-complement
value rounded toward -inf, "floor form"; or a magnitude rounded toward zero,
"magnitude form") and decides whether to add one unit in its last place from
the discarded part ``d`` (0 <= d < 1 unit), described by its *round bit*
(d >= 1/2) and *sticky* bit (anything below the round bit).  Each mode is one
row of ``_INCREMENT``: a test and a term,

* ``"inexact"``: increment when d > 0 and the term holds;
* ``"half"``: increment when d + term > 1/2 (term 0 or 1: round and (sticky
  or term));

with the terms ``toward_pos`` / ``toward_neg`` / ``away`` / ``toward_zero``
(the increment moves the value that way: in magnitude form it moves away
from zero, in floor form toward +inf) and ``odd`` (the lsb of q is 1).  A
float result that overflows becomes infinity or the largest finite number
(``_OVERFLOW_TO_INF``: by mode and sign, IEEE 754 7.4), and an exact zero sum
of two non-zero operands of opposite signs is -0 only in "down".

``increment`` / ``overflow_to_inf`` state the rules on numpy words (the fast
engines); ``micro_increment`` / ``micro_overflow_to_inf`` are their
micro-op twins (the microcode engines), which read the discarded part in the
form the program holds it: ``GuardByte`` (a guard byte with the sticky jammed
into its low bits, and maybe a separate sticky flag), ``GuardField`` (a guard
field under the significand, rounded by adding a constant) or ``RoundSticky``
(round and sticky flags).  tests/test_rounding_rules.py checks all of them
against one exhaustive truth table.
"""

from __future__ import annotations

from contextlib import contextmanager

import numpy as np

from . import alu, words

ROUNDING_MODES = ("down", "up", "zero", "half_up", "half_even", "half_away")
OVERFLOW_MODES = ("wrap", "saturate")

#: The float default.  (Fixed-point casts default to "down".)
FLOAT_DEFAULT_ROUNDING = "half_even"
FIXED_DEFAULT_ROUNDING = "down"

_current = [FLOAT_DEFAULT_ROUNDING]


def check_rounding(mode: str) -> str:
    """Return ``mode`` if it names a rounding mode, else raise ValueError."""
    if mode not in ROUNDING_MODES:
        raise ValueError(f"unknown rounding mode {mode!r}; expected one of {ROUNDING_MODES}")
    return mode


def check_overflow(mode: str) -> str:
    """Return ``mode`` if it names an overflow mode, else raise ValueError."""
    if mode not in OVERFLOW_MODES:
        raise ValueError(f"unknown overflow mode {mode!r}; expected one of {OVERFLOW_MODES}")
    return mode


def current_rounding() -> str:
    """The rounding mode floating-point operators use now."""
    return _current[-1]


@contextmanager
def rounding(mode: str):
    """Floating-point operators in the ``with`` block round with ``mode``."""
    _current.append(check_rounding(mode))
    try:
        yield mode
    finally:
        _current.pop()


# == the rules ===================================================================
#: mode -> (test, term): see the module docstring.
_INCREMENT = {
    "down": ("inexact", "toward_neg"),
    "up": ("inexact", "toward_pos"),
    "zero": ("inexact", "toward_zero"),
    "half_up": ("half", "toward_pos"),
    "half_away": ("half", "away"),
    "half_even": ("half", "odd"),
}

#: mode -> when an overflowing float result is infinity (else the largest finite).
_OVERFLOW_TO_INF = {
    "down": "negative", "up": "positive", "zero": "never",
    "half_up": "always", "half_away": "always", "half_even": "always",
}

#: term -> (magnitude form, floor form): True / False, or what it is read from
_TERMS = {
    "toward_pos": ("not negative", True),
    "toward_neg": ("negative", False),
    "away": (True, "not negative"),
    "toward_zero": (False, "negative"),
    "odd": ("lsb", "lsb"),
}


def _term_source(mode: str, floor: bool):
    return _TERMS[_INCREMENT[mode][1]][1 if floor else 0]


def may_increment(mode: str, floor: bool = False) -> bool:
    """False when ``mode`` never increments in this form ("down" in floor
    form, "zero" in magnitude form): rounding is then a plain truncation."""
    return not (_INCREMENT[mode][0] == "inexact" and _term_source(mode, floor) is False)


def directed(mode: str) -> bool:
    """True when the increment of ``mode`` depends on whether the result is
    exact (and on the sign or the lsb), never on the size of the discarded
    part: "down", "up", "zero"."""
    return _INCREMENT[mode][0] == "inexact"


def reads_sign(mode: str, floor: bool = False) -> bool:
    """True when the increment (or, in magnitude form, the overflow choice)
    of ``mode`` depends on the sign of the value."""
    src = _term_source(mode, floor)
    over = not floor and _OVERFLOW_TO_INF[mode] in ("negative", "positive")
    return over or (isinstance(src, str) and "negative" in src)


def reads_sticky(mode: str, floor: bool = False) -> bool:
    """True when the increment of ``mode`` looks below the round bit (every
    mode but the one that never increments and the one whose ties always
    increment: "half_away" in magnitude form, "half_up" in floor form)."""
    return may_increment(mode, floor) and not (
        _INCREMENT[mode][0] == "half" and _term_source(mode, floor) is True)


def zero_sum_negative(mode: str) -> bool:
    """The sign of an exact zero sum x + y of non-zero operands of opposite
    signs (IEEE 754 6.3): -0 in "down", +0 in every other mode."""
    return mode == "down"


# -- word level (numpy bool arrays or Python bools) ---------------------------------
def increment(mode: str, negative, lsb, round_bit, sticky, *, floor: bool = False):
    """Whether to add one unit to the kept integer ``q`` (the statement of the
    module docstring): ``negative`` the sign of the value, ``lsb`` the low bit
    of ``q``, ``round_bit`` / ``sticky`` the discarded part; ``floor``: q is
    the floor of a two's-complement value (else a truncated magnitude)."""
    test, term = _INCREMENT[mode]
    src = _TERMS[term][1 if floor else 0]
    if src is True or src is False:
        t = src
    elif src == "lsb":
        t = np.asarray(lsb, bool)
    elif src == "negative":
        t = np.asarray(negative, bool)
    else:
        t = ~np.asarray(negative, bool)
    r, s = np.asarray(round_bit, bool), np.asarray(sticky, bool)
    if test == "inexact":
        return (r | s) & t if t is not False else np.zeros(r.shape, bool)
    return r & (s | t) if t is not True else r


def overflow_to_inf(mode: str, negative) -> np.ndarray:
    """Per lane: an overflowing float result of sign ``negative`` is infinity
    (True) or the largest finite number (False)."""
    neg = np.asarray(negative, bool)
    rule = _OVERFLOW_TO_INF[mode]
    if rule == "negative":
        return neg
    if rule == "positive":
        return ~neg
    return np.full(neg.shape, rule == "always")


def round_shift_right(value, shift: int, mode: str):
    """``value / 2**shift`` rounded to an integer with ``mode``.

    ``value``: a Python int or a numpy integer / object array (floor form:
    ``increment``)."""
    check_rounding(mode)
    if shift <= 0:
        return value * (1 << -shift)
    v = value
    if isinstance(v, np.ndarray) and v.dtype != object and shift > 60:
        v = v.astype(object)
    q = v >> shift                          # floor
    if not may_increment(mode, floor=True):
        return q
    rem = v - q * (1 << shift)              # 0 <= rem < 2**shift
    half = 1 << (shift - 1)
    inc = increment(mode, v < 0, (q & 1) == 1, rem >= half, (rem & (half - 1)) != 0, floor=True)
    if not isinstance(q, np.ndarray):
        return q + int(inc)                 # a Python int stays a Python int
    return q + (inc.astype(object) if q.dtype == object else inc)


# -- micro-op twin (the microcode programs) ------------------------------------------
# ``negative`` and ``lsb`` are flags, or callables that load them (called only when the
# rule reads them: a program pays for the sign or the lsb only in modes that need it).
def _flag(x):
    return x() if callable(x) else x


def _micro_term(mode: str, negative, lsb, floor: bool):
    src = _term_source(mode, floor)
    if src is True or src is False:
        return src
    if src == "lsb":
        return _flag(lsb)
    if src == "negative":
        return _flag(negative)
    return alu.flag_not(_flag(negative))


def micro_increment(mode: str, discarded, negative, lsb, *, floor: bool = False):
    """The increment of ``increment`` on the PE.  ``discarded``: the discarded
    part as a ``GuardByte``, ``GuardField`` or ``RoundSticky``.  Returns False
    when the mode never increments here (no micro-op issued), else what the
    representation computes: the increment flag (``GuardByte``,
    ``RoundSticky``) or the word with the increment added (``GuardField``)."""
    test, _ = _INCREMENT[mode]
    if not may_increment(mode, floor):
        return False
    t = _micro_term(mode, negative, lsb, floor)
    if test == "inexact":
        return discarded.inexact_and(t)
    return discarded.half_plus(t)


def micro_overflow_to_inf(mode: str, negative, positive=None):
    """``overflow_to_inf`` on the PE: True (always infinity) or False (always
    the largest finite: no micro-op), or the flag (``negative`` a flag or a
    callable loading it; ``positive``: its complement, if the program already
    holds it)."""
    rule = _OVERFLOW_TO_INF[mode]
    if rule == "negative":
        return _flag(negative)
    if rule == "positive":
        return positive if positive is not None else alu.flag_not(_flag(negative))
    return rule == "always"


class GuardByte:
    """The discarded part as a guard byte ``g`` (round bit = bit 7, bits 0..6
    nonzero iff anything below the round bit is) and, optionally, a separate
    ``sticky`` flag for bits below ``g``.  Tests are single compares."""

    def __init__(self, g: np.ndarray, k: words.Consts, sticky: np.ndarray | None = None):
        self.g, self.k, self.sticky = g, k, sticky

    def inexact_and(self, t):
        k = self.k
        nz = alu.compare(k(0), self.g, self.sticky if self.sticky is not None else k.f0())
        return nz if t is True else alu.flag_and(nz, t)

    def half_plus(self, t):
        k = self.k
        if t is True:
            return alu.compare(k(0x7F), self.g, k.f0())            # g >= 1/2
        b = self.sticky if t is False else (
            t if self.sticky is None else alu.flag_or(t, self.sticky))
        return alu.compare(k(0x80), self.g, b if b is not None else k.f0())   # g + b > 1/2


class GuardField:
    """The discarded part as the low ``G`` bits of the word ``R`` (the sticky
    jammed into bit 0), rounded by one add chain of a constant (or a masked
    constant) with a carry-in: the increment carries into bit ``G``.  Returns
    (rounded word, carry out of it)."""

    def __init__(self, R: list, G: int, k: words.Consts):
        self.R, self.G, self.k = R, G, k

    def half_plus(self, t):
        k, W, half = self.k, len(self.R), 1 << (self.G - 1)
        zero = k.f0()              # the constant carry-in, loaded whatever t is (cycle counts)
        if t is True:
            return words.add_chain(self.R, k.word(half, W), zero)        # d >= 1/2
        C = k.word(half - 1, W)
        return words.add_chain(self.R, C, zero if t is False else t)      # d + t > 1/2

    def inexact_and(self, t):
        k = self.k
        ones = k.word((1 << self.G) - 1, len(self.R))
        C = ones if t is True else [alu.select(t, x, k(0)) if x is not k(0) else x for x in ones]
        return words.add_chain(self.R, C, k.f0())                      # d > 0 (and t)


class RoundSticky:
    """The discarded part as a round flag and a sticky flag (and, if the
    program has formed it, their OR ``inexact``)."""

    def __init__(self, round_bit: np.ndarray, sticky: np.ndarray, inexact: np.ndarray | None = None):
        self.round_bit, self.sticky, self.inexact = round_bit, sticky, inexact

    def inexact_and(self, t):
        nz = self.inexact if self.inexact is not None else alu.flag_or(self.round_bit, self.sticky)
        return nz if t is True else alu.flag_and(nz, t)

    def half_plus(self, t):
        if t is True:
            return self.round_bit
        b = self.sticky if t is False else alu.flag_or(self.sticky, t)
        return alu.flag_and(self.round_bit, b)

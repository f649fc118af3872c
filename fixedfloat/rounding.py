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
``"odd"``      round to odd: an inexact result gets the neighbour whose
               last bit is 1 (the truncation with its lsb set); overflow
               gives the largest finite number.  Rounding to odd at p + 2
               or more bits and then to p bits in any mode equals rounding
               once (Boldo & Melquiond 2008): it makes double rounding
               innocuous.
``"stochastic"`` rounds up (away from the truncation) with probability
               proportional to the distance: see "Stochastic rounding"
               below.  Needs a seed: ``with fixedfloat.rounding("stochastic",
               seed=7): ...`` or ``cast(..., rounding="stochastic", seed=7)``.
=============  ===========================================================

Overflow modes (fixed point): ``"wrap"`` (two's-complement wrap-around,
the default; what a PE does when it keeps only the low bytes) and
``"saturate"`` (clamp to the format's min/max).

Floating-point operators use the *current* rounding mode, set with
``with fixedfloat.rounding("zero"): ...``; conversions take ``rounding=``
(and ``seed=`` for "stochastic").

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
* ``"random"``: increment when the lane's random number is below the
  discarded part (stochastic rounding, below);

with the terms ``toward_pos`` / ``toward_neg`` / ``away`` / ``toward_zero``
(the increment moves the value that way: in magnitude form it moves away
from zero, in floor form toward +inf), ``lsb_set`` / ``lsb_clear`` (the
lsb of q is 1 / 0).  A float result that overflows becomes infinity or the largest finite
number (``_OVERFLOW_TO_INF``: by mode and sign, IEEE 754 7.4), and an exact
zero sum of two non-zero operands of opposite signs is -0 only in "down".

Stochastic rounding
-------------------
The discarded part d (0 <= d < 1 unit in the last kept place) is first
reduced to 7 bits by rounding it to odd: ``rho = RO7(d) = (2 floor(64 d) +
[64 d not an integer]) / 128`` -- its top six bits, and a seventh that is 1
iff anything below them is (``residual7``; a program keeps those six bits
exact and a sticky below).  With ``u`` the lane's random number, uniform on
{0, ..., 127}, the kept integer is incremented iff ``u < 128 rho``, so

    P(increment) = RO7(d),   |RO7(d) - d| < 1/128,   P = 0 iff d = 0,

and the expected result is ``q + RO7(d)`` units (an exact value stays exact;
the bias is under 1/128 unit).  Float results and float -> fixed conversions
round the magnitude (magnitude form: it moves away from zero with probability
RO7 of the magnitude's fraction); fixed-point casts round the two's-complement
value (floor form: it moves toward +inf with probability RO7 of the value's
fraction).  The two give the same distribution, not the same draws.  An
overflowing float result is infinity (the increment that overflows moved away
from zero).

The random numbers are a pure function of (seed, k, lane): k is the
operation's sequence number in its seeded block (``with rounding("stochastic",
seed=s)`` starts at 0 and each rounding operation in the block takes the next;
an explicit ``seed=`` is a block of one operation), ``lane`` the element's
index in the operation's flattened (broadcast) result.  ``random_bytes``
computes them (splitmix64: u = top 7 bits of mix(mix(mix(seed + g) ^ k) + g
(lane + 1)), g = 0x9E3779B97F4A7C15, all mod 2**64), and both engines read the
same numbers, so one seed gives the same bits on both.  On the PE the numbers
are a per-lane *random plane*: one byte per lane, written into pixel memory
by the host for each operation (the "random" micro-op: one write, one cycle,
by the cost rule; the program then reads it like any operand byte).

``increment`` / ``overflow_to_inf`` state the rules on numpy words (the fast
engines); ``micro_increment`` / ``micro_overflow_to_inf`` are their
micro-op twins (the microcode engines), which read the discarded part in the
form the program holds it: ``GuardByte`` (a guard byte with the sticky jammed
into its low bits, and maybe a separate sticky flag), ``GuardField`` (a guard
field under the significand, rounded by adding a constant) or ``RoundSticky``
(round and sticky flags).  tests/test_rounding_rules.py checks all of them
against one exhaustive truth table.  What a mode needs from a program beyond
the round bit is ``exact_bits(mode)`` (the bits of d kept exact: 6 for
"stochastic", whose programs keep more quotient / root / guard bits and so
cost more) and ``needs_random(mode)`` (the random plane).
"""

from __future__ import annotations

from contextlib import contextmanager

import numpy as np

from . import alu, words

ROUNDING_MODES = ("down", "up", "zero", "half_up", "half_even", "half_away", "odd", "stochastic")
#: modes whose results also depend on a caller-given seed (``op_rounding``)
SEEDED_MODES = ("stochastic",)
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
    """The name of the rounding mode floating-point operators use now."""
    top = _current[-1]
    return "stochastic" if isinstance(top, _Stream) else top


@contextmanager
def rounding(mode: str, seed: int | None = None):
    """Floating-point operators in the ``with`` block round with ``mode``; for
    "stochastic" ``seed`` is required and starts the block's random stream
    (its operations draw sequence numbers 0, 1, 2, ...)."""
    check_rounding(mode)
    if mode == "stochastic":
        if seed is None:
            raise ValueError('rounding("stochastic") needs a seed: '
                             'with fixedfloat.rounding("stochastic", seed=7): ...')
        _current.append(_Stream(_check_seed(seed)))
    else:
        if seed is not None:
            raise ValueError(f"seed={seed!r} applies only to rounding 'stochastic', not {mode!r}")
        _current.append(mode)
    try:
        yield mode
    finally:
        _current.pop()


def op_rounding(mode: str | None = None, seed: int | None = None) -> str:
    """The rounding of one operation: ``mode`` (default: the current mode),
    checked.  "stochastic" comes back bound to its random numbers
    (``Stochastic``): with ``seed``, sequence number 0 of that seed; else the
    next sequence number of the enclosing ``rounding("stochastic", seed=...)``
    block; with neither, ValueError."""
    if isinstance(mode, Stochastic):
        return mode
    top = _current[-1]
    if mode is None:
        if seed is not None:
            raise ValueError("seed= needs rounding='stochastic'")
        return top.next() if isinstance(top, _Stream) else top
    check_rounding(mode)
    if mode != "stochastic":
        if seed is not None:
            raise ValueError(f"seed={seed!r} applies only to rounding 'stochastic', not {mode!r}")
        return mode
    if seed is not None:
        return Stochastic(_check_seed(seed), 0)
    if isinstance(top, _Stream):
        return top.next()
    raise ValueError("rounding='stochastic' needs a seed: pass seed=... or run inside "
                     "`with fixedfloat.rounding('stochastic', seed=...)`")


def _check_seed(seed) -> int:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= seed < 1 << 64:
        raise ValueError(f"seed must be an integer in 0 .. 2**64 - 1, got {seed!r}")
    return int(seed)


class Stochastic(str):
    """The mode "stochastic" (it equals and hashes as that string) bound to
    the random numbers of one operation: ``seed`` and sequence number ``seq``."""

    def __new__(cls, seed: int, seq: int):
        self = super().__new__(cls, "stochastic")
        self.seed, self.seq = seed, seq
        return self

    def random(self, lanes: int) -> np.ndarray:
        """The operation's random numbers, one per lane (uint8, 0..127)."""
        return random_bytes(self.seed, self.seq, lanes)

    def __repr__(self) -> str:
        return f"Stochastic(seed={self.seed}, seq={self.seq})"


class _Stream:
    """A seeded stochastic block: hands out sequence numbers 0, 1, 2, ..."""

    def __init__(self, seed: int):
        self.seed, self.count = seed, 0

    def next(self) -> Stochastic:
        self.count += 1
        return Stochastic(self.seed, self.count - 1)


_GOLDEN = 0x9E3779B97F4A7C15
_M64 = (1 << 64) - 1


def _mix(z):
    """The splitmix64 finaliser (Python ints or uint64 arrays, mod 2**64)."""
    if isinstance(z, np.ndarray):
        z = z ^ (z >> np.uint64(30))
        z = z * np.uint64(0xBF58476D1CE4E5B9)
        z = z ^ (z >> np.uint64(27))
        z = z * np.uint64(0x94D049BB133111EB)
        return z ^ (z >> np.uint64(31))
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9 & _M64
    z = (z ^ (z >> 27)) * 0x94D049BB133111EB & _M64
    return z ^ (z >> 31)


def random_bytes(seed: int, seq: int, lanes: int) -> np.ndarray:
    """The random numbers of operation ``seq`` of the block seeded ``seed``:
    per lane, the top 7 bits of a splitmix64 hash of (seed, seq, lane) (module
    docstring), as uint8 0..127."""
    key = _mix(_mix((seed + _GOLDEN) & _M64) ^ (seq & _M64))
    lane = np.arange(1, lanes + 1, dtype=np.uint64)
    with np.errstate(over="ignore"):
        z = _mix(np.uint64(key) + lane * np.uint64(_GOLDEN))
    return (z >> np.uint64(57)).astype(np.uint8)


def random_for(mode: str, lanes: int) -> np.ndarray | None:
    """The random numbers of a bound "stochastic" ``mode`` (None for the other
    modes); ValueError for an unbound "stochastic"."""
    if not needs_random(mode):
        return None
    if not isinstance(mode, Stochastic):
        raise ValueError("rounding 'stochastic' is not bound to a seed here "
                         "(operations get it from op_rounding)")
    return mode.random(lanes)


# == the rules ===================================================================
#: mode -> (test, term): see the module docstring.
_INCREMENT = {
    "down": ("inexact", "toward_neg"),
    "up": ("inexact", "toward_pos"),
    "zero": ("inexact", "toward_zero"),
    "half_up": ("half", "toward_pos"),
    "half_away": ("half", "away"),
    "half_even": ("half", "lsb_set"),
    "odd": ("inexact", "lsb_clear"),
    "stochastic": ("random", None),
}

#: mode -> when an overflowing float result is infinity (else the largest finite).
_OVERFLOW_TO_INF = {
    "down": "negative", "up": "positive", "zero": "never",
    "half_up": "always", "half_away": "always", "half_even": "always",
    "odd": "never", "stochastic": "always",
}

#: term -> (magnitude form, floor form): True / False, or what it is read from
_TERMS = {
    "toward_pos": ("not negative", True),
    "toward_neg": ("negative", False),
    "away": (True, "not negative"),
    "toward_zero": (False, "negative"),
    "lsb_set": ("lsb", "lsb"),
    "lsb_clear": ("not lsb", "not lsb"),
    None: (None, None),              # "random": no term
}

#: Exact bits of the discarded part (below the last kept bit, above a sticky)
#: a program must keep for the rule: the round bit, or RO7's six.
RANDOM_EXACT_BITS = 6


def _term_source(mode: str, floor: bool):
    return _TERMS[_INCREMENT[mode][1]][1 if floor else 0]


def may_increment(mode: str, floor: bool = False) -> bool:
    """False when ``mode`` never increments in this form ("down" in floor
    form, "zero" in magnitude form): rounding is then a plain truncation."""
    return not (_INCREMENT[mode][0] == "inexact" and _term_source(mode, floor) is False)


def directed(mode: str) -> bool:
    """True when the increment of ``mode`` depends on whether the result is
    exact (and on the sign or the lsb), never on the size of the discarded
    part: "down", "up", "zero", "odd"."""
    return _INCREMENT[mode][0] == "inexact"


def needs_random(mode: str) -> bool:
    """True for the mode that draws per-lane random numbers ("stochastic")."""
    return _INCREMENT[mode][0] == "random"


def exact_bits(mode: str) -> int:
    """How many bits of the discarded part, from the top, a program must keep
    exact (with a sticky for the rest) for ``mode``: 1 (the round bit), or 6
    for "stochastic" (RO7's top six)."""
    return RANDOM_EXACT_BITS if needs_random(mode) else 1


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
def increment(mode: str, negative, lsb, round_bit, sticky, *, floor: bool = False,
              residual=None, random=None):
    """Whether to add one unit to the kept integer ``q`` (the statement of the
    module docstring): ``negative`` the sign of the value, ``lsb`` the low bit
    of ``q``, ``round_bit`` / ``sticky`` the discarded part; ``floor``: q is
    the floor of a two's-complement value (else a truncated magnitude).
    "stochastic" reads ``residual`` instead (RO7 of the discarded part,
    0..127, per lane: ``residual7``; or a callable returning it) against
    ``random`` (the lanes' numbers, 0..127; default the bound mode's)."""
    test, term = _INCREMENT[mode]
    if test == "random":
        if residual is None:
            raise ValueError("rounding 'stochastic' needs the residual (RO7 of the discarded part)")
        j = np.asarray(residual() if callable(residual) else residual).astype(np.int64)
        if random is None:
            random = random_for(mode, j.size).reshape(j.shape)
        return np.asarray(random).astype(np.int64) < j
    src = _TERMS[term][1 if floor else 0]
    if src is True or src is False:
        t = src
    elif src == "lsb":
        t = np.asarray(lsb, bool)
    elif src == "not lsb":
        t = ~np.asarray(lsb, bool)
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


def residual7(rem, shift, sticky=False):
    """RO7 of the discarded part ``(rem + s) / 2**shift`` (``rem`` the dropped
    bits, 0 <= rem < 2**shift; ``s`` in (0, 1) where ``sticky``, else 0) as an
    integer 0..127: its top six bits and a seventh set iff anything below them
    is.  Exact when ``shift >= 6`` wherever ``sticky`` is set (callers keep
    that many dropped bits).  Integer / object arrays, per-lane ``shift``."""
    rem = np.asarray(rem)
    sh = np.asarray(shift, dtype=np.int64) - 6
    if rem.dtype == object:
        rs = [(int(r), int(k)) for r, k in zip(rem.reshape(-1), np.broadcast_to(sh, rem.shape).reshape(-1))]
        top = np.array([r >> k if k >= 0 else r << -k for r, k in rs], dtype=np.int64)
        low = np.array([k > 0 and (r & ((1 << k) - 1)) != 0 for r, k in rs], dtype=bool)
        top, low = top.reshape(rem.shape), low.reshape(rem.shape)
    else:
        rem = rem.astype(np.int64)
        up = np.maximum(sh, 0)
        top = np.where(sh >= 0, rem >> up, rem << np.maximum(-sh, 0))
        low = (rem & ((np.int64(1) << up) - 1)) != 0
    return 2 * top + (low | np.asarray(sticky, bool))


def round_shift_right(value, shift: int, mode: str, random=None):
    """``value / 2**shift`` rounded to an integer with ``mode``.

    ``value``: a Python int or a numpy integer / object array (floor form:
    ``increment``).  "stochastic": ``random`` the lanes' numbers (default:
    the bound mode's, for ``value``'s lanes)."""
    check_rounding(mode)
    if shift <= 0:
        return value * (1 << -shift)
    v = value
    if isinstance(v, np.ndarray) and v.dtype in (np.int64, np.uint64) and shift <= 62 \
            and not needs_random(mode):
        return _shift_right_words(v, shift, mode)
    if isinstance(v, np.ndarray) and v.dtype != object and shift > 60:
        v = v.astype(object)
    q = v >> shift                          # floor
    if not may_increment(mode, floor=True):
        return q
    rem = v - q * (1 << shift)              # 0 <= rem < 2**shift
    half = 1 << (shift - 1)
    inc = increment(mode, v < 0, (q & 1) == 1, rem >= half, (rem & (half - 1)) != 0, floor=True,
                    residual=lambda: residual7(rem, shift),
                    random=None if random is None else np.reshape(random, np.shape(v)))
    if not isinstance(q, np.ndarray):
        return q + int(inc)                 # a Python int stays a Python int
    return q + (inc.astype(object) if q.dtype == object else inc)


def _shift_right_words(v: np.ndarray, shift: int, mode: str) -> np.ndarray:
    """``round_shift_right`` of int64 / uint64 words (shift <= 62, not "stochastic"): the
    rule of ``increment`` (floor form) read as an addend to the dropped bits ``rem`` -- the
    word-level form of ``GuardField``: the increment is the carry of ``rem + addend`` into
    bit ``shift``, with addend ``(2**shift - 1) * term`` for an "inexact" test (a carry iff
    rem > 0 and the term holds) and ``2**(shift-1) - 1 + term`` for a "half" test (a carry
    iff rem > half, or rem == half and the term holds).  No intermediate exceeds
    2**(shift+1)."""
    dt = v.dtype.type
    s = dt(shift)
    q = v >> s
    if not may_increment(mode, floor=True):
        return q
    test, term = _INCREMENT[mode]
    src = _TERMS[term][1]
    if src is True or src is False:
        t = int(src)
    elif src in ("lsb", "not lsb"):
        t = q & dt(1)
        if src == "not lsb":
            t ^= dt(1)
    else:                                   # the sign of the value (words of unsigned: +)
        t = (v < 0).astype(v.dtype) if v.dtype == np.int64 else 0
        if src == "not negative":
            t = 1 - t
    rem = v & dt((1 << shift) - 1)
    if test == "inexact":
        rem += dt((1 << shift) - 1) * t if not isinstance(t, int) else dt(((1 << shift) - 1) * t)
    else:
        rem += dt((1 << (shift - 1)) - 1)
        rem += t if not isinstance(t, int) else dt(t)
    rem >>= s
    q += rem
    return q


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
    if src == "not lsb":
        return alu.flag_not(_flag(lsb))
    if src == "negative":
        return _flag(negative)
    return alu.flag_not(_flag(negative))


def micro_increment(mode: str, discarded, negative, lsb, *, floor: bool = False):
    """The increment of ``increment`` on the PE.  ``discarded``: the discarded
    part as a ``GuardByte``, ``GuardField`` or ``RoundSticky``.  Returns False
    when the mode never increments here (no micro-op issued), else what the
    representation computes: the increment flag (``GuardByte``,
    ``RoundSticky``) or the word with the increment added (``GuardField``).
    "stochastic": the program's random plane (``alu.random``) against the
    representation's ``residual7`` byte, one compare."""
    test, _ = _INCREMENT[mode]
    if not may_increment(mode, floor):
        return False
    if test == "random":
        j = discarded.residual7()
        lanes = j.shape[0]
        u = alu.random(random_for(mode, lanes))
        inc = alu.compare(u, j, alu.flag_set(0, lanes))           # u < RO7(d)
        return discarded.inexact_and(inc) if isinstance(discarded, GuardField) else inc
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
    ``sticky`` flag for bits below ``g``.  Tests are single compares.  For
    "stochastic" bits 7..2 must be exact and bits 1..0 nonzero iff anything
    below bit 2 is (the jam may sit on bit 0 or, after a one-place left
    normalisation, on bit 1)."""

    def __init__(self, g: np.ndarray, k: words.Consts, sticky: np.ndarray | None = None):
        self.g, self.k, self.sticky = g, k, sticky

    def residual7(self):
        """RO7 as a byte: ``(g >> 1) | (g & 1)`` (| sticky)."""
        k = self.k
        j = alu.or_(alu.funnel(k(0), self.g, 1), alu.and_(self.g, k(1)))
        return j if self.sticky is None else alu.or_masked(self.sticky, j, k(1))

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

    def residual7(self):
        """RO7 as a byte (needs G >= 7 and the field's top six bits exact):
        bits G-6..G-1 on bits 1..6, bit 0 = any of bits 0..G-7."""
        k, G = self.k, self.G
        j = alu.and_(words.shr_bytes(self.R, G - 7, 1, k)[0], k(0x7E))
        return alu.or_masked(words.low_nonzero(words.Word(self.R, False), G - 6, k), j, k(1))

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
    program has formed it, their OR ``inexact``); for "stochastic" also
    ``residual``: its RO7 byte, or a callable that forms it."""

    def __init__(self, round_bit: np.ndarray, sticky: np.ndarray, inexact: np.ndarray | None = None,
                 residual=None):
        self.round_bit, self.sticky, self.inexact, self.residual = round_bit, sticky, inexact, residual

    def residual7(self):
        if self.residual is None:
            raise ValueError("rounding 'stochastic' needs the residual byte (RoundSticky(residual=...))")
        return _flag(self.residual)

    def inexact_and(self, t):
        nz = self.inexact if self.inexact is not None else alu.flag_or(self.round_bit, self.sticky)
        return nz if t is True else alu.flag_and(nz, t)

    def half_plus(self, t):
        if t is True:
            return self.round_bit
        b = self.sticky if t is False else alu.flag_or(self.sticky, t)
        return alu.flag_and(self.round_bit, b)

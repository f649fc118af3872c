"""The rounding rules, stated once (fixedfloat.rounding), against one exhaustive truth table.

The table is written here from the definitions of the modes on exact Fractions: a value
(-1)**s * (q + d) (magnitude form: q the truncated magnitude) or q + d (floor form: q the
floor), with q of either parity and the discarded part d in {0, 1/4, 1/2, 3/4} (round bit and
sticky bit: every combination), rounded to an integer by the mode's definition; the increment is
the rounded value's distance from q.  The word-level statement (``increment``,
``round_shift_right``) and its micro-op twin (``micro_increment`` on each representation of the
discarded part the programs use) must all reproduce it, and the overflow rule
(``overflow_to_inf`` and its twin) must match IEEE 754-2008 7.4.
"""
import importlib
import itertools
import math
from fractions import Fraction

import numpy as np
import pytest

from fixedfloat.cycles import count_cycles
from fixedfloat.words import Consts

R = importlib.import_module("fixedfloat.rounding")   # (fixedfloat.rounding is also the context manager)
HALF = Fraction(1, 2)


def _nearest(x, tie):
    fl = math.floor(x)
    r = x - fl
    if r != HALF:
        return fl + (r > HALF)
    return tie(fl)


#: each mode's definition: an exact rational -> the integer it rounds to
DEFINITIONS = {
    "down": math.floor,
    "up": math.ceil,
    "zero": lambda x: math.floor(x) if x >= 0 else math.ceil(x),
    "half_up": lambda x: _nearest(x, lambda fl: fl + 1),
    "half_even": lambda x: _nearest(x, lambda fl: fl + (fl & 1)),
    "half_away": lambda x: _nearest(x, lambda fl: fl + 1 if fl >= 0 else fl),
    "odd": lambda x: x if x == math.floor(x) else math.floor(x) | 1,    # the odd neighbour
}

#: IEEE 754-2008 7.4: roundTiesToEven / TiesToAway (and our half_up, also to nearest) carry
#: every overflow to infinity; roundTowardZero to the largest finite number;
#: roundTowardPositive: +inf for positive, -max for negative; roundTowardNegative the mirror.
#: (mode -> (to infinity when positive, to infinity when negative))
OVERFLOW = {
    "down": (False, True), "up": (True, False), "zero": (False, False),
    "half_up": (True, True), "half_even": (True, True), "half_away": (True, True),
    "odd": (False, False),          # round to odd: overflow to the largest finite (odd) number
    "stochastic": (True, True),     # the increment that overflows moved away from zero
}

#: IEEE 754-2008 6.3: an exact zero sum of operands of opposite signs is +0 in every mode
#: but roundTowardNegative, where it is -0.
ZERO_SUM_NEGATIVE = {"down": True}

DISCARDED = {(0, 0): Fraction(0), (0, 1): Fraction(1, 4), (1, 0): HALF, (1, 1): Fraction(3, 4)}


def truth_table(mode, floor):
    """Rows (negative, lsb, round_bit, sticky, increment)."""
    rows = []
    for q, (rnd, stk) in itertools.product((-3, -2, 2, 3) if floor else (2, 3), DISCARDED):
        d = DISCARDED[rnd, stk]
        for s in ((0,) if floor else (0, 1)):
            v = q + d if floor else (-1) ** s * (q + d)
            r = DEFINITIONS[mode](v)
            inc = r - q if floor else abs(r) - q
            assert inc in (0, 1)
            rows.append((int(v < 0), q & 1, rnd, stk, inc))
    return np.array(rows, dtype=np.uint8)


def test_every_mode_has_a_definition():
    assert set(R.ROUNDING_MODES) == set(DEFINITIONS) | {"stochastic"} == set(OVERFLOW)


@pytest.mark.parametrize("floor", [False, True], ids=["magnitude", "floor"])
@pytest.mark.parametrize("mode", sorted(DEFINITIONS))
def test_word_level_statement(mode, floor):
    t = truth_table(mode, floor).astype(bool)
    got = R.increment(mode, t[:, 0], t[:, 1], t[:, 2], t[:, 3], floor=floor)
    assert np.array_equal(np.broadcast_to(got, t[:, 4].shape), t[:, 4])
    assert R.may_increment(mode, floor) == bool(t[:, 4].any())


@pytest.mark.parametrize("mode", sorted(DEFINITIONS))
def test_round_shift_right(mode):
    for q in (-3, -2, 2, 3):
        for (rnd, stk), d in DISCARDED.items():
            want = DEFINITIONS[mode](q + d)
            value = q * 4 + int(d * 4)                 # (q + d) * 2**2: round bit 1, sticky bit 0
            assert R.round_shift_right(value, 2, mode) == want
            assert R.round_shift_right(np.array([value]), 2, mode)[0] == want
            big = (q << 70) + int(d * (1 << 70))       # object arrays, shift > 60
            assert R.round_shift_right(np.array([big], dtype=object), 70, mode)[0] == want


def _flags(col):
    return np.ascontiguousarray(col, dtype=np.uint8)


def _representations(t, k):
    """(name, discarded-part representation) of every kind the microcode programs use, all
    holding the rows' round and sticky bits."""
    rnd, stk = _flags(t[:, 2]), _flags(t[:, 3])
    jammed = (rnd << 7) | (stk * np.uint8(0x15))             # sticky bits anywhere in 0..6
    q = 2 + t[:, 1].astype(np.int64)                         # the kept integer (its lsb)
    G = 11                                                   # a 2-byte guard field
    R_ = (q << G) | (rnd.astype(np.int64) << (G - 1)) | (stk.astype(np.int64) << 3)
    field = [(R_ >> (8 * i) & 0xFF).astype(np.uint8) for i in range(3)]
    return [
        ("GuardByte", R.GuardByte(jammed, k), None),
        ("GuardByte+sticky", R.GuardByte(rnd << 7, k, sticky=stk), None),
        ("RoundSticky", R.RoundSticky(rnd, stk), None),
        ("RoundSticky+inexact", R.RoundSticky(rnd, stk, rnd | stk), None),
        ("GuardField", R.GuardField(field, G, k), (q, G)),
    ]


@pytest.mark.parametrize("floor", [False, True], ids=["magnitude", "floor"])
@pytest.mark.parametrize("mode", sorted(DEFINITIONS))
def test_micro_op_twin(mode, floor):
    t = truth_table(mode, floor)
    n = t.shape[0]
    k = Consts(n)
    neg, lsb, want = _flags(t[:, 0]), _flags(t[:, 1]), t[:, 4]
    for name, rep, field in _representations(t, k):
        for lazy in (False, True):
            args = (lambda: neg, lambda: lsb) if lazy else (neg, lsb)
            with count_cycles() as c:
                got = R.micro_increment(mode, rep, *args, floor=floor)
            if got is False:
                assert not want.any(), (name, "never increments but the table does")
                assert c.cycles == 0
                continue
            if field is not None:                            # the rounded word
                q, G = field
                word, _ = got
                value = sum(w.astype(np.int64) << (8 * i) for i, w in enumerate(word))
                got = (value >> G) - q
            assert np.array_equal(np.asarray(got, np.int64), want.astype(np.int64)), (name, lazy)


@pytest.mark.parametrize("mode", sorted(OVERFLOW))
def test_overflow_rule(mode):
    neg = np.array([0, 1], np.uint8)
    want = np.array(OVERFLOW[mode])
    assert np.array_equal(R.overflow_to_inf(mode, neg.astype(bool)), want)
    got = R.micro_overflow_to_inf(mode, neg)
    got = np.broadcast_to(np.asarray(got, bool), (2,))
    assert np.array_equal(got, want)
    assert R.micro_overflow_to_inf(mode, lambda: neg, positive=1 - neg) is not None


@pytest.mark.parametrize("mode", sorted(OVERFLOW))
def test_zero_sum_sign(mode):
    assert R.zero_sum_negative(mode) == ZERO_SUM_NEGATIVE.get(mode, False)


def test_predicates_follow_the_table():
    """reads_sign / reads_sticky / directed agree with the truth table: flipping the sign
    (or the sticky) of a row changes some increment exactly when the predicate says so."""
    for mode in DEFINITIONS:
        for floor in (False, True):
            t = truth_table(mode, floor)
            by_key = {tuple(r[:4]): r[4] for r in t}
            sign_matters = any(by_key.get((1 - a, b, c, d), e) != e for (a, b, c, d), e in by_key.items())
            over_sign = not floor and OVERFLOW[mode][0] != OVERFLOW[mode][1]
            assert R.reads_sign(mode, floor) == (sign_matters or over_sign), (mode, floor)
            sticky_matters = any(by_key[(a, b, c, 1 - d)] != e for (a, b, c, d), e in by_key.items())
            assert R.reads_sticky(mode, floor) == sticky_matters, (mode, floor)
            size_matters = any(by_key[(a, b, 1 - c, d)] != e for (a, b, c, d), e in by_key.items()
                               if (c, d) != (0, 0) and (1 - c, d) != (0, 0))
            assert R.directed(mode) == (not size_matters), (mode, floor)


# -- stochastic: increment iff the lane's random number u < RO7(d) ---------------------------
def ro7(d):
    """d (a Fraction in [0, 1)) rounded to odd at 7 bits, times 128."""
    top = math.floor(d * 64)
    return 2 * top + (d * 64 != top)


class FixedNumbers(R.Stochastic):
    """"stochastic" whose lane i reads the number i mod 128 (a test input)."""

    def random(self, lanes):
        return (np.arange(lanes) % 128).astype(np.uint8)


def test_stochastic_word_level_statement():
    j, u = np.meshgrid(np.arange(128), np.arange(128), indexing="ij")
    got = R.increment("stochastic", None, None, None, None, residual=j, random=u)
    assert np.array_equal(got, u < j)
    assert np.array_equal(R.increment("stochastic", None, None, None, None, residual=lambda: j,
                                      random=u), u < j)


def test_residual7_against_fractions():
    rng = np.random.default_rng(4)
    for shift in (1, 3, 6, 7, 9, 30, 61, 75):
        rem = [int(rng.integers(0, 1 << min(shift, 62))) << max(0, shift - 62) for _ in range(300)]
        rem[:3] = [0, (1 << shift) - 1, 1 << (shift - 1)]
        sticky = rng.integers(0, 2, len(rem)).astype(bool)
        if shift < 6:
            sticky[:] = False                      # the contract: six dropped bits above a sticky
        want = [ro7(Fraction(r, 1 << shift) + (Fraction(1, 1 << (shift + 3)) if st else 0))
                for r, st in zip(rem, sticky)]
        arr = np.array(rem, dtype=object if shift > 60 else np.int64)
        assert R.residual7(arr, shift, sticky).tolist() == want, shift
        per_lane = R.residual7(np.array(rem, dtype=object), np.full(len(rem), shift), sticky)
        assert per_lane.tolist() == want


def _stochastic_reps(values, k, lanes):
    """(name, representation, RO7 per lane) for guard bytes (jam on bit 0 or 1), a guard byte
    with a separate sticky, and a guard field, each over all 128 numbers."""
    g = np.repeat(np.array(values, np.uint8), 128)
    st = np.repeat(np.array([v & 1 for v in values], np.uint8), 128)
    field = np.repeat(np.array([(v * 37) & 0x7FF for v in values], np.int64), 128)
    Rw = [((field >> (8 * i)) & 0xFF).astype(np.uint8) for i in range(2)]
    eps = Fraction(1, 1 << 20)
    return [
        ("GuardByte", R.GuardByte(g, k), [ro7(Fraction(int(v), 256)) for v in g]),
        ("GuardByte+sticky", R.GuardByte(g, k, sticky=st),
         [ro7(Fraction(int(v), 256) + (eps if s else 0)) for v, s in zip(g, st)]),
        ("GuardField", R.GuardField(Rw, 11, k), [ro7(Fraction(int(v), 1 << 11)) for v in field]),
        ("RoundSticky", R.RoundSticky(None, None, residual=(g >> 1)), [int(v) >> 1 for v in g]),
    ]


def test_stochastic_micro_op_twin():
    values = list(range(256))
    lanes = 128 * len(values)
    k = Consts(lanes)
    u = np.arange(lanes) % 128
    mode = FixedNumbers(0, 0)
    for name, rep, j in _stochastic_reps(values, k, lanes):
        want = u < np.array(j)
        with count_cycles() as c:
            got = R.micro_increment(mode, rep, None, None)
        assert c.by_micro["random"] == 1 and c.by_micro["compare"] >= 2
        if isinstance(rep, R.GuardField):
            word, _ = got
            value = sum(w.astype(np.int64) << (8 * i) for i, w in enumerate(word))
            before = sum(w.astype(np.int64) << (8 * i) for i, w in enumerate(rep.R))
            got = (value >> 11) - (before >> 11)
        assert np.array_equal(np.asarray(got, bool), want), name


def test_stochastic_properties():
    m = "stochastic"
    assert R.may_increment(m) and R.may_increment(m, True) and R.reads_sticky(m)
    assert not R.reads_sign(m) and not R.directed(m) and R.needs_random(m)
    assert R.exact_bits(m) == 6 and all(R.exact_bits(x) == 1 for x in DEFINITIONS)
    with pytest.raises(ValueError, match="seed"):
        R.random_for("stochastic", 3)          # not bound to a seed

"""The word-level twins of mathlib.inverse_trig's exact asin / acos (``_asin_exact_words``,
``_acos_exact_words`` and their pieces) against the same functions' PE operations
(``mathlib.word_level.operations_only``): identical bits on every piece's boundaries, special
values, random bit patterns over all binary32 encodings and dense values over [-1, 1], in
every rounding mode and with flush-to-zero; and the operations (not the twins) under a cycle
count."""
import math

import numpy as np
import pytest

import fixedfloat as ff
import mathlib
from mathlib import inverse_trig as IT
from mathlib.word_level import operations_only

FUNCTIONS = ("asin", "acos")

SPECIALS = np.array([
    0x00000000, 0x80000000,                      # +-0
    0x00000001, 0x80000001, 0x007FFFFF, 0x807FFFFF,   # smallest / largest subnormal
    0x00800000, 0x80800000,                      # smallest normal
    0x7F800000, 0xFF800000,                      # +-inf
    0x7FC00000, 0xFFC00000, 0x7FC12345, 0xFFD54321,   # quiet NaNs, payloads
    0x7F800001, 0xFF800001, 0x7FA00000, 0x7FB00F0F, 0xFF9ABCDE,  # signalling NaNs
    0x7F7FFFFF, 0xFF7FFFFF,                      # largest finite
], dtype=np.uint32)


def _neighbours(bits, k=3):
    """Each encoding and its neighbours by up to k ulps, both signs."""
    b = np.asarray(bits, dtype=np.int64)
    around = (b[:, None] + np.arange(-k, k + 1)[None, :]).reshape(-1)
    around = around[(around >= 0) & (around <= 0x7FFFFFFF)]
    return np.concatenate([around, around | (1 << 31)]).astype(np.uint32)


def boundaries():
    """The pieces' split points and their neighbours: |x| = 1/2 (the big lanes), 1 (the
    domain), inf (NaNs beyond), 0, 2^-7 (where to_fixed(|x|) stops being exact), 2^-31 (where
    a becomes 0), and x = 1 - 2^-j (z = 2^-(j+1): the binades and parities of acos's
    relative radicand), with the subnormal / normal edges."""
    one = np.float32(1.0)
    near_one = [np.float32(one - np.float32(2.0 ** -j)).view(np.uint32) for j in range(1, 25)]
    return _neighbours([0x3F000000, 0x3F800000, 0x7F800000, 0x00000000, 0x3C000000,
                        0x30000000, 0x00800000, *near_one])


def dense(n):
    """n values uniform in [-1, 1], and the last 4096 encodings below 1 and around 1/2."""
    rng = np.random.default_rng(15)
    u = rng.uniform(-1.0, 1.0, n).astype(np.float32).view(np.uint32)
    top = np.arange(0x3F800000 - 4096, 0x3F800000, dtype=np.uint32)
    half = np.arange(0x3F000000 - 2048, 0x3F000000 + 2048, dtype=np.uint32)
    return np.concatenate([u, top, top | np.uint32(1 << 31), half, half | np.uint32(1 << 31)])


def random_bits(n, seed=2026):
    return np.random.default_rng(seed).integers(0, 1 << 32, n, dtype=np.uint64).astype(np.uint32)


def _compare(name, bits):
    x = ff.Float(np.asarray(bits, dtype=np.uint32), ff.FLOAT32)
    fn = getattr(IT, name)
    with ff.engine("fast"):
        got = fn(x).bits
        with operations_only():
            want = fn(x).bits
    bad = np.flatnonzero(got != want)
    assert bad.size == 0, (name, bad.size, [(hex(int(bits[i])), hex(int(got[i])),
                                             hex(int(want[i]))) for i in bad[:5]])


@pytest.mark.parametrize("name", FUNCTIONS)
def test_twin_bits_nearest_even(name):
    """(a)-(d) in the default mode: boundaries, specials, 200,000 random encodings, dense."""
    _compare(name, np.concatenate([boundaries(), SPECIALS, random_bits(200_000),
                                   dense(100_000)]))


@pytest.mark.parametrize("mode", ["zero", "up", "down", "half_up", "half_away", "odd"])
@pytest.mark.parametrize("name", FUNCTIONS)
def test_twin_bits_other_modes(name, mode):
    """The Float steps round in the current mode: the same bits in each."""
    with ff.rounding(mode):
        _compare(name, np.concatenate([boundaries(), SPECIALS, random_bits(20_000, 7),
                                       dense(20_000)]))


@pytest.mark.parametrize("mode", ["half_even", "zero"])
@pytest.mark.parametrize("name", FUNCTIONS)
def test_twin_bits_flush_to_zero(name, mode):
    with ff.flush_to_zero(), ff.rounding(mode):
        _compare(name, np.concatenate([boundaries(), SPECIALS, random_bits(20_000, 8),
                                       dense(20_000)]))


@pytest.mark.parametrize("name", FUNCTIONS)
def test_twin_stochastic_takes_the_same_random_numbers(name):
    """Stochastic rounding: the same bits, and the stream left at the same place (an
    operation after the call rounds the same way)."""
    x = ff.Float(np.concatenate([boundaries(), dense(5_000)]), ff.FLOAT32)
    fn = getattr(IT, name)
    third = ff.Float.from_float(np.full(x.shape, 1.0 / 3.0, np.float32))
    results = []
    with ff.engine("fast"):
        for ops_only in (False, True):
            with ff.rounding("stochastic", seed=11):
                if ops_only:
                    with operations_only():
                        y = fn(x)
                else:
                    y = fn(x)
                results.append((y.bits, (third * third).bits))
    assert np.array_equal(results[0][0], results[1][0])
    assert np.array_equal(results[0][1], results[1][1])


@pytest.mark.parametrize("name", FUNCTIONS)
def test_twin_shapes(name):
    """Scalars and 2-d arrays keep their shape (the twin works on flat words)."""
    fn = getattr(IT, name)
    for v in (np.float32(0.3), np.float32(-1.0),
              np.array([[0.25, -0.9], [2.0, np.nan]], np.float32)):
        x = ff.Float.from_float(v)
        with ff.engine("fast"):
            got = fn(x)
            with operations_only():
                want = fn(x)
        assert got.shape == want.shape == np.shape(v)
        assert np.array_equal(got.bits, want.bits)


def test_root_words_is_the_integer_square_root():
    """``_root_words`` against Python's math.isqrt around squares and over [0, 2^61)."""
    rng = np.random.default_rng(3)
    k = rng.integers(0, 1518500250, 20_000)               # up to floor(sqrt(2^61 - 1)) + 1
    n = np.concatenate([k * k - 1, k * k, k * k + 1, (k + 1) * (k + 1) - 1,
                        rng.integers(0, 1 << 61, 20_000),
                        np.array([0, 1, 2, 3, (1 << 61) - 1, 1518500249 ** 2])])
    n = n[(n >= 0) & (n < (1 << 61))]
    got = IT._root_words(n)
    want = np.array([math.isqrt(int(v)) for v in n])
    bad = np.flatnonzero(got != want)
    assert bad.size == 0, [(int(n[i]), int(got[i]), int(want[i])) for i in bad[:5]]


@pytest.mark.parametrize("name", FUNCTIONS)
def test_cycle_count_runs_the_operations(monkeypatch, name):
    """Under a cycle count the PE operations run (not the twin) and charge what they charged
    before; outside it the twin runs, with the same bits."""
    called = []
    twin_name = f"_{name}_exact_words"
    twin = getattr(IT, twin_name)
    monkeypatch.setattr(IT, twin_name, lambda x: called.append(1) or twin(x))
    x = ff.Float.from_float(np.array([0.25, -0.75, 0.999, 1.0, -3.0, np.nan], np.float32))
    fn = mathlib.FUNCTIONS[name]
    with ff.engine("fast"):
        with ff.count_cycles() as counted:
            y = fn(x)
        assert counted.cycles > 0 and not called
        with operations_only(), ff.count_cycles() as reference:
            y_ops = fn(x)
        assert reference.cycles == counted.cycles and not called
        assert np.array_equal(y.bits, y_ops.bits)
        assert np.array_equal(fn(x).bits, y.bits) and called

"""mathlib.word_level: its word-level Fixed operations give the bits of the fixedfloat
operations they stand for (which tests/fixed checks against Python integers), on formats
and ranges that need the wrap and ones that do not; programs run through ``run`` take the
words only where ``word_level()`` allows it."""
import numpy as np
import pytest

import fixedfloat as ff
from fixedfloat import Fixed, FixedFormat
from mathlib import fixed_kernels as FK
from mathlib import word_level as W

FORMATS = [FixedFormat(32, 31), FixedFormat(32, 32, False), FixedFormat(62, 60), FixedFormat(16, 3),
           FixedFormat(8, 0, False), FixedFormat(24, -2), FixedFormat(40, 61), FixedFormat(31, 31, False)]


def _raws(rng, f, n=2000):
    r = rng.integers(f.min_raw, f.max_raw, n, endpoint=True)
    r[:4] = [f.min_raw, f.max_raw, 0, min(1, f.max_raw)]
    return Fixed.from_raw(r, f)


def _pairs():
    for i, fa in enumerate(FORMATS):
        for j, fb in enumerate(FORMATS):
            yield fa, fb, FORMATS[(i * 3 + j) % len(FORMATS)]


@pytest.mark.parametrize("fa,fb,out", list(_pairs()), ids=str)
def test_operations_on_words_are_the_fixed_operations(fa, fb, out):
    rng = np.random.default_rng(fa.size * 131 + fb.exp * 7 + out.size)
    a, b = _raws(rng, fa), _raws(rng, fb)
    ran = 0
    for name, op, wop in (("mul", ff.mul, W.mul), ("add", ff.add, W.add), ("sub", ff.sub, W.sub)):
        try:
            w = W.fixed(wop(W.words(a), W.words(b), out), out, a.shape)
        except W.WordRangeError:
            continue                          # the exact value may not fit int64: no twin
        ran += 1
        assert np.array_equal(w.raw, op(a, b, out=out).raw), name
    w = W.fixed(W.cast(W.words(a), out), out, a.shape)
    assert np.array_equal(w.raw, ff.cast(a, out).raw)
    c = rng.random(a.shape) < 0.5
    if fa == fb:
        assert np.array_equal(W.fixed(W.select(c, W.words(a), W.words(b)), fa, a.shape).raw,
                              ff.where(c, a, b).raw)
    const = W.const(Fixed.from_raw(np.array(int(b.raw[7])), fb))
    try:
        got = W.fixed(W.mul(W.words(a), const, out), out, a.shape).raw
        assert np.array_equal(got, ff.mul(a, Fixed.from_raw(np.array(int(b.raw[7])), fb), out=out).raw)
    except W.WordRangeError:
        pass
    if fa.size + fb.size <= 62 and out.exp <= fa.exp + fb.exp:
        assert ran                            # the product at least had its twin


def test_the_wrap_is_kept_where_the_range_needs_it():
    """A product that leaves the result format's range wraps like ff.mul; one that cannot
    leave it carries its tighter range."""
    f = FixedFormat(16, 0)
    a = Fixed.from_raw(np.array([300, -300, 200]), f)
    w = W.mul(W.words(a), W.words(a), f)
    assert (w.lo, w.hi) == (f.min_raw, f.max_raw)
    assert W.fixed(w, f, a.shape).raw.tolist() == ff.mul(a, a, out=f).raw.tolist() == \
        [90000 - 65536, 90000 - 65536, 40000 - 65536]
    small = W.mul(W.const(Fixed.from_raw(np.array(3), FixedFormat(4, 0))),
                  W.words(Fixed.from_raw(np.array([5]), FixedFormat(4, 0))), f)
    assert (small.lo, small.hi) == (-24, 21)


def test_word_range_error_beyond_int64():
    f = FixedFormat(62, 0)
    with pytest.raises(W.WordRangeError, match="does not fit int64"):
        W.mul(W.words(Fixed.from_raw(np.array([1]), f)), W.words(Fixed.from_raw(np.array([1]), f)), f)


@pytest.mark.parametrize("kernel", ["odd_tan", "odd_asin", "ratio", "one_plus_ratio", "sin_or_cos",
                                    "horner_exp2", "odd_tail", "odd_ratio"])
def test_fixed_kernels_take_the_words_with_the_operations_bits(kernel, monkeypatch):
    """Each fixed_kernels function on words (the default on the fast engine) equals its run
    inside operations_only() (the Fixed operations) and under a cycle count, which charges
    the same cycles as operations_only() does."""
    rng = np.random.default_rng(len(kernel))
    n = 20000
    u = Fixed.from_raw(rng.integers(-(1 << 60), 1 << 60, n), FK.U_FMT)
    x2 = Fixed.from_raw(rng.integers(0, 1 << 32, n), FK.X2_FMT)
    want_sin = rng.random(n) < 0.5
    calls = {"odd_tan": lambda: FK.odd("tan", u), "odd_asin": lambda: FK.odd("asin", u),
             "ratio": lambda: FK.ratio("atan_r", x2),
             "one_plus_ratio": lambda: FK.one_plus_ratio("atan_r", x2),
             "sin_or_cos": lambda: FK.sin_or_cos(u, want_sin),
             "horner_exp2": lambda: FK.horner_fixed(
                 FK.fixed_coefficients("exp2", "exact", FixedFormat(32, 30)),
                 Fixed.from_raw(rng.integers(0, 1 << 31, n), FixedFormat(32, 31, False)),
                 FixedFormat(32, 30)),
             "odd_tail": lambda: FK.odd_tail("sin", u), "odd_ratio": lambda: FK.odd_ratio("tan", u)}
    took = []
    words_run = W.run
    monkeypatch.setattr(W, "run", lambda *a, **k: took.append(W.word_level()) or words_run(*a, **k))
    state = rng.bit_generator.state
    with ff.engine("fast"):
        fast = calls[kernel]()
        rng.bit_generator.state = state
        with W.operations_only():
            ops = calls[kernel]()
        rng.bit_generator.state = state
        with ff.count_cycles() as counted:
            in_count = calls[kernel]()
        rng.bit_generator.state = state
        with W.operations_only(), ff.count_cycles() as ops_counted:
            calls[kernel]()
    assert took == [True, False, False, False]
    assert fast.fmt == ops.fmt == in_count.fmt
    assert np.array_equal(fast.raw, ops.raw) and np.array_equal(fast.raw, in_count.raw)
    assert counted.cycles == ops_counted.cycles > 0


def test_select_of_two_constants_is_where():
    """Two constants are selected as b + c (a - b) modulo 2^64 (the extremes included)."""
    f = FixedFormat(64, 3)
    c = np.random.default_rng(3).random(500) < 0.5
    for a, b in ((f.max_raw, f.min_raw), (f.min_raw, f.max_raw), (5, -7), (0, 0)):
        ka, kb = (Fixed.from_raw(np.array(v), f) for v in (a, b))
        got = W.fixed(W.select(c, W.const(ka), W.const(kb)), f, c.shape)
        assert np.array_equal(got.raw, ff.where(c, ka, kb).raw)

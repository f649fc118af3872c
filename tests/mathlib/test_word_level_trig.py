"""mathlib.trig's word-level twins (issue 15) give the bits of the PE operations they replace.

Each twin is compared with the same call inside ``mathlib.word_level.operations_only()`` (the
PE operations, the reference: the twins share no code with them) on the boundaries of every
piece, special encodings, random bit patterns over all binary32 encodings and dense values,
in the rounding modes and with the flush-to-zero the functions do not pin.  Fixed seeds.
"""
import math

import numpy as np
import pytest

import fixedfloat as ff
from fixedfloat import Fixed
from mathlib import fixed_kernels as FK
from mathlib import trig
from mathlib.word_level import operations_only

F32 = ff.FLOAT32
FUNCS = {"sin": trig.sin, "cos": trig.cos, "tan": trig.tan}
#: the rounding modes a twin must follow (all but the default half_even and stochastic)
MODES = ("zero", "up", "down", "half_up", "half_away", "odd")


def _f32_bits(values) -> np.ndarray:
    return np.asarray(values, dtype=np.float32).view(np.uint32)


def _neighbours(bits, reach=2) -> np.ndarray:
    """Each encoding and its neighbours up to ``reach`` ulps (same sign), clipped to 32 bits."""
    b = np.asarray(bits, dtype=np.int64).reshape(-1, 1) + np.arange(-reach, reach + 1)
    return np.clip(b, 0, 0xFFFFFFFF).astype(np.uint32).reshape(-1)


def _specials() -> np.ndarray:
    pos = [0, 1, 0x007FFFFF, 0x00800000, 0x00800001, 0x7F7FFFFF, 0x7F800000,
           0x7F800001, 0x7FA00000, 0x7FBFFFFF, 0x7FC00000, 0x7FC00001, 0x7FD23456, 0x7FFFFFFF]
    pos = np.array(pos, dtype=np.uint32)
    return np.concatenate([pos, pos | np.uint32(1 << 31)])


def _boundaries() -> np.ndarray:
    """The split points of the pieces and their neighbours: |x| = RN32(pi/4) (small / wide),
    2^-30 (tiny), 2^-36 and 2^-60 (the small lanes' exact / truncated / zero conversion),
    the odd multiples of pi/4 where k changes (sampled up to 2^24), every biased exponent
    with both significand ends (the Payne-Hanek window's shift), the finite / inf / NaN
    edges, and Muller's hardest case for the reduction; both signs."""
    pts = [trig.PIO4_BITS, trig.TINY_BITS] + [int(_f32_bits(2.0 ** e)) for e in (-36, -60, -61)]
    j = np.unique(np.concatenate([np.arange(0, 4000),
                                  np.geomspace(4000, 1 << 24, 3000).astype(np.int64)]))
    k_edges = _f32_bits((2 * j + 1) * (math.pi / 4))          # test points, not a reference
    be = np.arange(256, dtype=np.uint32) << np.uint32(23)
    ends = np.concatenate([be, be | np.uint32(0x7FFFFF)])
    worst = _f32_bits(16367173 * 2.0 ** 72)
    pos = np.concatenate([_neighbours(pts, 3), _neighbours(k_edges, 2), _neighbours(ends, 1),
                          np.atleast_1d(worst)])
    return np.concatenate([pos, pos | np.uint32(1 << 31)])


def _inputs(n_random: int, seed: int) -> np.ndarray:
    """Boundaries, specials, ``n_random`` random encodings (all 2^32 equally likely) and
    dense values over the range the reports sweep (|x| <= 10, and |x| <= 1e6)."""
    rng = np.random.default_rng(seed)
    rand = rng.integers(0, 1 << 32, n_random, dtype=np.uint64).astype(np.uint32)
    dense = np.concatenate([_f32_bits(np.linspace(-10, 10, 40001)),
                            _f32_bits(rng.uniform(-1e6, 1e6, 20000))])
    return np.concatenate([_boundaries(), _specials(), rand, dense])


ALL = _inputs(220_000, 20261221)      # >= 200,000 random patterns
SOME = _inputs(30_000, 7)             # for the other modes


def _both(fn):
    """(words, operations): ``fn()`` on the fast engine with and without the twins."""
    with ff.engine("fast"):
        words = fn()
        with operations_only():
            ops = fn()
    return words, ops


def _assert_same(got, want, bits, what):
    got, want = np.asarray(got), np.asarray(want)
    assert got.dtype == want.dtype and got.shape == want.shape, what
    bad = np.flatnonzero(got.reshape(-1) != want.reshape(-1))
    assert bad.size == 0, (what, bad.size, [(hex(int(bits.reshape(-1)[i])),
                                             got.reshape(-1)[i], want.reshape(-1)[i])
                                            for i in bad[:5]])


@pytest.mark.parametrize("name", sorted(FUNCS))
def test_exact_functions_are_the_operations_bits(name):
    x = ff.Float(ALL, F32)
    words, ops = _both(lambda: FUNCS[name](x))
    _assert_same(words.bits, ops.bits, ALL, name)


@pytest.mark.parametrize("mode", MODES)
def test_exact_functions_in_every_rounding_mode(mode):
    x = ff.Float(SOME, F32)
    for name, fn in FUNCS.items():
        with ff.rounding(mode):
            words, ops = _both(lambda: fn(x))
        _assert_same(words.bits, ops.bits, SOME, (name, mode))


@pytest.mark.parametrize("mode", ("half_even", "zero", "up"))
def test_fast_reduction_is_the_operations_bits(mode):
    """``reduce_pio2`` (the fast variants'), whose u is rounded in the current mode."""
    x = ff.Float(ALL if mode == "half_even" else SOME, F32)
    with ff.rounding(mode):
        (kw, uw), (ko, uo) = _both(lambda: trig.reduce_pio2(x))
    _assert_same(kw, ko, x.bits, ("k", mode))
    _assert_same(uw.bits, uo.bits, x.bits, ("u", mode))


def test_exact_functions_with_flush_to_zero_and_stochastic_rounding():
    x = ff.Float(SOME, F32)
    for name, fn in FUNCS.items():
        with ff.flush_to_zero():
            words, ops = _both(lambda: fn(x))
        _assert_same(words.bits, ops.bits, SOME, (name, "ftz"))
    # stochastic: the same rounding operations in the same order draw the same numbers
    xs = ff.Float(SOME[::8], F32)
    for name, fn in FUNCS.items():
        with ff.engine("fast"):
            with ff.rounding("stochastic", seed=5):
                words = fn(xs)
            with ff.rounding("stochastic", seed=5), operations_only():
                ops = fn(xs)
        _assert_same(words.bits, ops.bits, SOME[::8], (name, "stochastic"))


@pytest.mark.parametrize("name", sorted(FUNCS))
def test_fast_variants_and_reduced_domain_are_the_operations_bits(name):
    """The fast variants use ``_k_of``'s twin; ``on_reduced_domain`` the exact finish."""
    x = ff.Float(SOME, F32)
    words, ops = _both(lambda: FUNCS[name](x, variant="fast"))
    _assert_same(words.bits, ops.bits, SOME, (name, "fast"))
    mag = SOME & np.uint32(0x7FFFFFFF)
    xr = ff.Float(SOME[mag <= trig.PIO4_BITS], F32)
    words, ops = _both(lambda: trig.on_reduced_domain(name, xr))
    _assert_same(words.bits, ops.bits, xr.bits, (name, "on_reduced_domain"))


@pytest.mark.parametrize("variant", ("exact", "fast"))
def test_scalars_and_shapes(variant):
    """0-d and 2-D arguments come back with their shape and the operations' bits."""
    args = (np.float32(3.5), np.array(-7.0, np.float32), np.float32(1e-3),
            np.array([[1.0, 100.0, -0.1], [np.inf, np.nan, 2.0 ** -40]], np.float32))
    for a in args:
        for name, fn in FUNCS.items():
            words, ops = _both(lambda: fn(a, variant=variant))
            assert words.shape == ops.shape == np.shape(a), (name, a)
            _assert_same(words.bits, ops.bits, np.asarray(a).view(np.uint32), (name, a))


def test_reduction_is_the_operations_bits():
    x = ff.Float(ALL[:ALL.size // 2 * 2].reshape(-1, 2), F32)   # a 2-D shape comes back
    (kw, uw), (ko, uo) = _both(lambda: trig.reduce_pio2_fixed(x))
    assert uw.fmt == uo.fmt == FK.U_FMT
    _assert_same(kw, ko, x.bits, "k")
    _assert_same(uw.raw, uo.raw, x.bits, "u")


def test_lanes_twin_is_the_operations_flags():
    x = ff.Float(ALL, F32)
    X, be, neg, small, finite, wide = trig._lanes(x)
    wX, wneg, wsmall, wwide = trig._lanes_words(ALL)
    assert wX.dtype == np.uint32
    for got, want, what in ((wX.astype(np.int64), X.raw, "X"), (wneg, neg, "neg"),
                            (wsmall, small, "small"),
                            (wwide, wide, "wide")):
        _assert_same(got, want, ALL, what)


def test_k_of_twin_is_the_operations_flags():
    flags = (np.arange(16)[:, None] >> np.arange(4)) & 1 == 1      # every combination
    q1, q2, neg, wide = (np.ascontiguousarray(flags[:, i]) for i in range(4))
    with ff.engine("fast"):
        ops = trig._k_of(q1, q2, neg, wide)
    _assert_same(trig._k_of_words(q1, q2, neg, wide), ops, np.arange(16), "k")


def test_specials_twin_is_the_operations_bits():
    rng = np.random.default_rng(11)
    xb = np.concatenate([_specials(), _neighbours([trig.TINY_BITS], 2), ALL[:50_000]])
    yb = rng.integers(0, 1 << 32, xb.size, dtype=np.uint64).astype(np.uint32)
    x, y = ff.Float(xb, F32), ff.Float(yb, F32)
    for tiny in (False, True):
        with ff.engine("fast"):
            ops = trig._specials(x, y, tiny)
        _assert_same(trig._specials_words(xb, yb.copy(), tiny), ops.bits, xb, ("specials", tiny))


def test_reciprocal_residuals_twin_over_the_whole_format():
    """``_residuals_words`` against ``_residuals_ops`` for t over all of fixed<62,60>
    (random raws of every magnitude, the format's ends, 0 and tiny values: th = 0, q = -inf,
    th = +-2), th = RN(t) and q = RN(-1/th) in several rounding modes."""
    rng = np.random.default_rng(12)
    lo, hi = FK.U_FMT.min_raw, FK.U_FMT.max_raw
    mags = rng.integers(0, 62, 60_000)
    t = rng.integers(0, 1 << 62, mags.size, dtype=np.uint64).astype(np.int64) >> (62 - mags)
    t = np.where(rng.integers(0, 2, t.size) == 1, -t, t)
    t = np.concatenate([t, [0, 1, -1, 2, lo, lo + 1, hi, hi - 1, hi - (1 << 36),
                            1 << 60, -(1 << 60), (1 << 60) - 1]]).astype(np.int64)
    T = Fixed.from_raw(t, FK.U_FMT)
    seen_hi = set()
    for mode in ("half_even", "zero", "up", "down"):
        with ff.engine("fast"), ff.rounding(mode):
            th = ff.from_fixed(T)
            q = trig._MINUS_ONE / th
            with operations_only():
                E, tl = trig._residuals_ops(T, th, q)
        wE, wtl = trig._residuals_words(t, th.bits, q.bits)
        _assert_same(wE, E, t, ("E", mode))
        _assert_same(wtl, tl, t, ("tl", mode))
        P = (((q.bits & 0x7FFFFF) | 0x800000).astype(np.int64)
             * ((th.bits & 0x7FFFFF) | 0x800000).astype(np.int64))
        seen_hi |= set((P >= 3 << 45).tolist())
    assert seen_hi == {False, True}        # both branches of E were taken
    # E from any pair of encodings (either branch, the 32-bit wraps)
    thb, qb = (rng.integers(0, 1 << 32, 100_000, dtype=np.uint64).astype(np.uint32)
               for _ in range(2))
    th, q = ff.Float(thb, F32), ff.Float(qb, F32)
    T = Fixed.from_raw(np.zeros(thb.size, np.int64), FK.U_FMT)
    with ff.engine("fast"), operations_only():
        E, _ = trig._residuals_ops(T, th, q)
    with np.errstate(all="ignore"):                   # (tl is meaningless here)
        wE = trig._residuals_words(T.raw, thb, qb)[0]
    _assert_same(wE, E, thb, "E, any encodings")


def test_operations_run_and_cycles_unchanged_when_cycles_are_counted(monkeypatch):
    """Under a cycle count no twin runs (the PE operations charge the cycles), the cycles
    are those of the operations-only program; without a count the twins do run."""
    called = []
    for name in ("_lanes_words", "_k_of_words", "_reduce_pio2_fixed_words", "_reduce_pio2_words",
                 "_specials_words", "_residuals_words", "_payne_hanek_words"):
        fn = getattr(trig, name)
        monkeypatch.setattr(trig, name,
                            lambda *a, _fn=fn, _n=name: called.append(_n) or _fn(*a))
    x = ff.Float(_f32_bits([100.0, -3.0, 0.5, 1e-3, 0.0]), F32)
    fast = {n + " fast": (lambda v, _f=f: _f(v, variant="fast")) for n, f in FUNCS.items()}
    for name, fn in {**FUNCS, **fast}.items():
        with ff.engine("fast"):
            with ff.count_cycles() as c:
                counted = fn(x)
            assert c.cycles > 0 and not called, (name, called)
            with operations_only(), ff.count_cycles() as c_ops:
                fn(x)
            assert c.cycles == c_ops.cycles, name
            assert fn(x).bits.tolist() == counted.bits.tolist() and called, name
        called.clear()

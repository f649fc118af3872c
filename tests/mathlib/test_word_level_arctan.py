"""mathlib.arctan's word-level twins (``_atan_exact_words``, ``_atan2_exact_words`` and
``shift_right_by``'s one-shift path) give the bits of the PE operations they replace: each
call is compared with the same call inside ``mathlib.word_level.operations_only()`` (the
operations, which the cycle counts and the microcode engine run) on the pieces' boundaries,
special values, random encodings and dense values, in every rounding mode the functions do
not pin and with flush-to-zero."""
import contextlib

import numpy as np
import pytest

import fixedfloat as ff
import mathlib
from fixedfloat import Fixed, FixedFormat
from mathlib import arctan
from mathlib.word_level import operations_only

# the contexts that change what the functions' binary32 operations (from_fixed, * +, frexp,
# ldexp) do: directed roundings and flush-to-zero; None = nearest-even, no flush
MODES = [None, "zero", "up", "down", "ftz"]

QNAN, SNAN = 0x7FC00000, 0x7F800001
SPECIALS = [0x00000000, 0x00000001, 0x007FFFFF, 0x00800000, 0x00800001, 0x3F800000,
            0x7F7FFFFF, 0x7F800000, QNAN, SNAN, 0x7FBFFFFF, 0x7FC12345, 0x7FFFFFFF,
            0x7FA00005]
SPECIALS = SPECIALS + [b | 0x80000000 for b in SPECIALS]


def _context(mode):
    if mode is None:
        return contextlib.nullcontext()
    if mode == "ftz":
        return ff.flush_to_zero()
    return ff.rounding(mode)


def _floats(bits) -> ff.Float:
    return ff.Float(np.asarray(bits, dtype=np.uint64).astype(np.uint32), ff.FLOAT32)


def _assert_twin(fn, *args, mode=None):
    """fn(*args) on the fast engine (the twin where word_level() holds) has the bits of the
    same call under operations_only(); at most five differing lanes are shown."""
    with ff.engine("fast"), _context(mode):
        got = fn(*args).bits
        with operations_only():
            want = fn(*args).bits
    assert got.shape == want.shape
    bad = np.flatnonzero(got.reshape(-1) != want.reshape(-1))
    flat = [np.broadcast_to(a.bits, got.shape).reshape(-1) for a in args]
    assert bad.size == 0, (mode, bad.size, [tuple(hex(int(a[i])) for a in flat)
                                           + (hex(int(got.reshape(-1)[i])),
                                              hex(int(want.reshape(-1)[i]))) for i in bad[:5]])


def _neighbours(bits) -> np.ndarray:
    """Each encoding and the ones 1 ulp either side (of the magnitude), both signs."""
    b = np.asarray(bits, dtype=np.int64)
    b = np.concatenate([b - 1, b, b + 1])
    b = b[(b >= 0) & (b <= 0x7FFFFFFF)]
    return np.concatenate([b, b | 0x80000000])


def _binade_ends() -> np.ndarray:
    """Both ends of every binade 0..255 (be << 23 and be << 23 | 0x7FFFFF)."""
    be = np.arange(256, dtype=np.int64) << 23
    return np.concatenate([be, be | 0x7FFFFF])


# -------------------------------------------------------------------------------- atan

def _atan_boundaries() -> np.ndarray:
    # the pieces' splits 1/2 and 2, 1, the far lanes (be - 127 >= 32: 2^32), the lanes
    # where a = |x| is exact in fixed<32,31> (2^-7) and where it truncates to 0 (2^-31),
    # every binade's ends
    splits = [0x3F000000, 0x40000000, 0x3F800000, 0x4F800000, 0x4F000000, 0x3C000000,
              0x30000000, 0x2F800000]
    return np.concatenate([_neighbours(splits), _neighbours(_binade_ends())])


def _atan_dense() -> np.ndarray:
    """Dense values over atan's stated domain (every binary32): each piece's interval
    finely, then log-uniform over the finite range."""
    pieces = [np.linspace(0, 0.5, 40001), np.linspace(0.5, 2, 40001),
              np.linspace(2, 2 ** 33, 40001)]
    logs = 2.0 ** np.linspace(-149, 128, 80001, endpoint=False)
    v = np.concatenate(pieces + [logs]).astype(np.float32)
    return np.concatenate([v, -v]).view(np.uint32)


@pytest.mark.parametrize("mode", MODES)
def test_atan_twin_boundaries_and_specials(mode):
    _assert_twin(mathlib.atan, _floats(np.concatenate([_atan_boundaries(), SPECIALS])),
                 mode=mode)


@pytest.mark.parametrize("mode", MODES)
def test_atan_twin_random_encodings(mode):
    rng = np.random.default_rng(151)
    _assert_twin(mathlib.atan, _floats(rng.integers(0, 1 << 32, 250_000)), mode=mode)


@pytest.mark.parametrize("mode", MODES)
def test_atan_twin_dense(mode):
    _assert_twin(mathlib.atan, _floats(_atan_dense()), mode=mode)


def test_atan_twin_keeps_shapes():
    x = _floats(np.array([[0x3F000000, 0x40000000, QNAN], [0, 0x80000001, 0xFF800000]]))
    _assert_twin(mathlib.atan, x)
    _assert_twin(mathlib.atan, _floats(np.array(0x3F400000)))


# -------------------------------------------------------------------------------- atan2

def _atan2_boundaries():
    """(y, x) pairs on atan2's boundaries: every exponent difference 0..-70 with equal and
    neighbouring significands (piece B is d = 0, or d = -1 with Mn >= Md: num/den = 1/2;
    the shift clamps at 40 and the log shifter's stages end at 63), |y| = |x| and 1 ulp off
    (the octant swap), subnormal against normal, in all four sign quadrants."""
    base = np.array([0x3F800000, 0x3FC00000, 0x3FFFFFFF, 0x00400000, 0x00000003, 0x7F7FFFFF,
                     0x00800000], np.int64)
    ys, xs = [], []
    for bx in base:
        for d in list(range(0, 71)) + [126, 149, 253]:
            for dm in (-1, 0, 1):
                by = (bx - (d << 23)) + dm
                if 0 <= by <= 0x7F7FFFFF:
                    ys += [by, bx]
                    xs += [bx, by]
    y, x = np.array(ys), np.array(xs)
    y = np.concatenate([y, y | 0x80000000, y, y | 0x80000000])
    x = np.concatenate([x, x, x | 0x80000000, x | 0x80000000])
    return y, x


def _pairs_of(values):
    v = np.asarray(values, dtype=np.int64)
    y, x = np.meshgrid(v, v)
    return y.reshape(-1), x.reshape(-1)


@pytest.mark.parametrize("mode", MODES)
def test_atan2_twin_boundaries_and_specials(mode):
    y, x = _atan2_boundaries()
    sy, sx = _pairs_of(SPECIALS + [0x40000000, 0x3F000000, 0x3F7FFFFF])
    _assert_twin(mathlib.atan2, _floats(np.concatenate([y, sy])),
                 _floats(np.concatenate([x, sx])), mode=mode)


@pytest.mark.parametrize("mode", MODES)
def test_atan2_twin_random_encodings(mode):
    rng = np.random.default_rng(152)
    n = 250_000
    _assert_twin(mathlib.atan2, _floats(rng.integers(0, 1 << 32, n)),
                 _floats(rng.integers(0, 1 << 32, n)), mode=mode)


@pytest.mark.parametrize("mode", MODES)
def test_atan2_twin_dense(mode):
    """Dense pairs: ratios num/den log-uniform over [2^-80, 1] at log-uniform magnitudes
    (every binade, subnormal quotients), and both coordinates uniform in [-3, 3]."""
    rng = np.random.default_rng(153)
    n = 150_000
    den = (2.0 ** rng.uniform(-140, 127, n) * rng.choice([-1, 1], n)).astype(np.float32)
    ratio = 2.0 ** rng.uniform(-80, 0, n)
    num = (den.astype(np.float64) * ratio * rng.choice([-1, 1], n)).astype(np.float32)
    flip = rng.integers(0, 2, n).astype(bool)
    y, x = np.where(flip, num, den), np.where(flip, den, num)
    u, w = (rng.uniform(-3, 3, n).astype(np.float32) for _ in range(2))
    y, x = np.concatenate([y, u]), np.concatenate([x, w])
    _assert_twin(mathlib.atan2, _floats(y.view(np.uint32)), _floats(x.view(np.uint32)),
                 mode=mode)


def test_atan2_twin_broadcasts():
    y = _floats(np.array([[0x3F800000, 0x80000000, 0x7F800000], [0x40000000, QNAN, 1]]))
    x = _floats(np.array([0xBF800000, 0x3F000000, 0xFF800000]))
    _assert_twin(mathlib.atan2, y, x)
    _assert_twin(mathlib.atan2, _floats(np.array(0x3F000000)), x)


# ------------------------------------------------------------------------ shift_right_by

@pytest.mark.parametrize("fmt,stages", [(FixedFormat(32, 31), (16, 8, 4, 2, 1)),
                                        (FixedFormat(32, 30), (32, 16, 8, 4, 2, 1)),
                                        (FixedFormat(40, 10, False), (16, 8, 4, 2, 1)),
                                        (FixedFormat(64, 0, False), (32, 16, 8, 4, 2, 1)),
                                        (FixedFormat(16, 0), (8, 2, 1))])
def test_shift_right_by_twin(fmt, stages):
    """Every 8-bit count 0..255 against the format's extreme and random values (the
    one-shift path for power-of-two stages; other stages run the operations anyway)."""
    rng = np.random.default_rng(154)
    n = np.repeat(np.arange(256), 8)
    v = rng.integers(0, 1 << 62, n.size, dtype=np.int64).astype(object)
    v = v % (fmt.max_raw - fmt.min_raw + 1) + fmt.min_raw
    v[0::8], v[1::8], v[2::8] = fmt.min_raw, fmt.max_raw, -1 if fmt.signed else 1
    V = Fixed.from_raw(np.array([int(a) for a in v], dtype=object), fmt)
    N = Fixed.from_raw(n, FixedFormat(8, 0, False))
    with ff.engine("fast"):
        got = arctan.shift_right_by(V, N, stages)
        with operations_only():
            want = arctan.shift_right_by(V, N, stages)
    assert got.fmt == want.fmt == fmt
    assert got.raw.dtype == want.raw.dtype
    bad = np.flatnonzero(got.raw != want.raw)
    assert bad.size == 0, [(int(V.raw[i]), int(n[i]), int(got.raw[i]), int(want.raw[i]))
                           for i in bad[:5]]


# ---------------------------------------------------------------------------- cycles

def test_cycle_counts_run_the_operations(monkeypatch):
    """Under a cycle count the twins are not called and the cycles are those of the
    operations: the same count as on the microcode engine (which has no twins); outside a
    count the fast engine takes the twins, with the same bits."""
    called = []
    for name in ("_atan_exact_words", "_atan2_exact_words"):
        twin = getattr(arctan, name)
        monkeypatch.setattr(arctan, name,
                            lambda *a, _t=twin, _n=name: called.append(_n) or _t(*a))
    y = _floats([0x3F800000, 0xC0400000, 0x00000001, 0x7F800000])
    x = _floats([0x40000000, 0x3E800000, 0x80000000, 0xFF800000])
    counts, bits = {}, {}
    for engine in ("fast", "microcode"):
        with ff.engine(engine):
            with ff.count_cycles() as c:
                bits[engine, "atan"] = arctan.atan(x).bits
            counts[engine, "atan"] = c.cycles
            with ff.count_cycles() as c:
                bits[engine, "atan2"] = arctan.atan2(y, x).bits
            counts[engine, "atan2"] = c.cycles
    assert not called
    for f in ("atan", "atan2"):
        assert counts["fast", f] == counts["microcode", f] > 0
        assert np.array_equal(bits["fast", f], bits["microcode", f])
    with ff.engine("fast"):
        assert np.array_equal(arctan.atan(x).bits, bits["fast", "atan"])
        assert np.array_equal(arctan.atan2(y, x).bits, bits["fast", "atan2"])
    assert called == ["_atan_exact_words", "_atan2_exact_words"]

"""The word-level twins of mathlib/exponential.py give the bits of its PE operations.

Each twin (``_log_exact_words``, ``_log_fast_words``, ``_log_specials_words``,
``_exp2_reduce_words``, ``_one_plus_words``, ``_times_log2e_words``, ``_halving_words``,
``_add_low_words``, pow's binary32 steps on numpy float32 ``_NativeArith``) runs only where
``word_level()`` allows (``_NativeArith`` also needs nearest-even without flush-to-zero);
the reference is the same public call inside ``operations_only()`` (the fixedfloat
operations, whose own bits are checked against independent references in
test_exponential.py).  Inputs: the boundaries of every piece with their 1-ulp neighbours,
special encodings, >= 200,000 random bit patterns over all binary32 encodings and dense values
over each stated domain, in the default mode, under rounding("zero") and under
flush_to_zero().  Fixed seeds."""
from contextlib import nullcontext

import numpy as np
import pytest

import fixedfloat as ff
from mathlib import exponential as E
from mathlib.word_level import operations_only

F32 = np.float32
SEED = 20261221
MODES = {"default": nullcontext, "toward_zero": lambda: ff.rounding("zero"),
         "flush_to_zero": ff.flush_to_zero}
UNARY = ("log", "log2", "exp2", "exp")


def _bits(values) -> np.ndarray:
    return np.asarray(values, dtype=F32).view(np.uint32)


def _around(values, ulps: int = 1) -> np.ndarray:
    """The encodings of the binary32 values and of their neighbours up to ``ulps`` encodings
    either side."""
    b = _bits(values).astype(np.int64)
    out = np.concatenate([b + d for d in range(-ulps, ulps + 1)])
    return out[(out >= 0) & (out < 1 << 32)].astype(np.uint32)


SPECIALS = np.array([0, 0x80000000, 1, 0x80000001, 0x007FFFFF, 0x807FFFFF, 0x00800000,
                     0x80800000, 0x7F7FFFFF, 0xFF7FFFFF, 0x7F800000, 0xFF800000,
                     0x7FC00000, 0xFFC00000, 0x7FC12345, 0xFFD00001,           # quiet NaNs
                     0x7F800001, 0x7FA00000, 0xFF812345, 0x7FBFFFFF,           # signalling
                     0x3F800000, 0xBF800000], dtype=np.uint32)


def _log_boundaries() -> np.ndarray:
    """The split m < RN32(sqrt 2)/2 (fraction bits 0x3504f3) in every binade, normal and
    subnormal (the subnormals whose normalised fraction lands on it), and 1 +- 1 ulp."""
    split = E._LOG_LO_BITS & 0x7FFFFF
    fracs = np.array([split - 1, split, split + 1, 0, 1, 0x7FFFFF], dtype=np.uint32)
    normal = (np.arange(1, 255, dtype=np.uint32)[:, None] << np.uint32(23)) | fracs
    sub = [((0x800000 | int(f)) >> j) + d
           for f in fracs[:3] for j in range(1, 24) for d in (-1, 0, 1)]
    sub = np.array([s for s in sub if 0 < s < 0x800000], dtype=np.uint32)
    pos = np.concatenate([normal.ravel(), sub, _around([1.0, 0.5, 2.0], 2)])
    return np.concatenate([pos, pos | np.uint32(0x80000000)])


def _exp2_boundaries() -> np.ndarray:
    """k's rounding ties (half-integers) and integers in and beyond the range, the fixed
    saturation at +-256, overflow / underflow edges, and arguments below t's 2^-39 step."""
    n = np.arange(-260, 260, dtype=np.float64)
    pts = np.concatenate([n, n + 0.5, [2.0 ** -39, 3 * 2.0 ** -40, 2.0 ** -40, 2.0 ** -41,
                                       -2.0 ** -39, -3 * 2.0 ** -40, 127.99999, -149.5]])
    return _around(pts, 2)


def _exp_boundaries() -> np.ndarray:
    """t = x log2(e) near half-integers (k's ties), x's saturation at +-128, the domain's
    ends and the overflow / underflow edges."""
    n = np.arange(-260, 260, dtype=np.float64)
    ln2 = float(E._LN2)
    pts = np.concatenate([(n + 0.5) * ln2, n * ln2, [128.0, -128.0, 88.72, 88.7228,
                                                     -103.97, -87.33, 2.0 ** -33, 2.0 ** -34]])
    return _around(pts, 3)


BOUNDARIES = {"log": _log_boundaries, "log2": _log_boundaries,
              "exp2": _exp2_boundaries, "exp": _exp_boundaries}


def _dense(name: str) -> np.ndarray:
    lo, hi = E.DOMAINS[name]
    if name in ("log", "log2"):                  # every binade equally: over the bit patterns
        return np.random.default_rng(SEED + 1).integers(
            int(_bits(lo)), int(_bits(hi)) + 1, 100_000).astype(np.uint32)
    return _bits(np.linspace(lo, hi, 100_000, dtype=np.float64).astype(F32))


def _inputs(name: str) -> np.ndarray:
    rnd = np.random.default_rng(SEED).integers(0, 1 << 32, 200_000, dtype=np.uint64)
    return np.concatenate([SPECIALS, BOUNDARIES[name](), rnd.astype(np.uint32), _dense(name)])


def _both(fn, *args):
    """(fast engine with its twins, the same call on its operations only), as encodings."""
    with ff.engine("fast"):
        twin = fn(*args).bits
        with operations_only():
            ops = fn(*args).bits
    return twin, ops


def _assert_same(b, twin, ops):
    bad = np.flatnonzero(twin != ops)
    assert bad.size == 0, (f"{bad.size} lanes differ, e.g. x = {b[bad[:4]]!r} "
                           f"twin {twin[bad[:4]]!r} ops {ops[bad[:4]]!r}")


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("name", UNARY)
def test_twins_give_the_operations_bits(name, mode):
    """All the inputs in one call, and the dense domain values alone (no special lane: the
    twins' shortcuts for blocks without NaN / special inputs)."""
    for b in (_inputs(name), _dense(name)):
        for variant in ("exact", "fast"):
            with MODES[mode]():
                twin, ops = _both(getattr(E, name), ff.Float(b, ff.FLOAT32), variant)
            _assert_same(b, twin, ops)


def _pow_pairs():
    """(x, y) encodings: every special against every special; x at +-1 and its neighbours,
    at the log split, 2, 1/2, tiny and huge, against y at the integers and half-integers of
    [-8, 8], y's clamp at +-2^33, the odd / even edge at 2^24, over/underflow edges
    (x = 2: y near 128, -149, -150), subnormal y, +-inf, NaN; 200,000 random pairs of
    encodings; dense x over (0, 4] and y over [-30, 30], and negative x with integer y."""
    rng = np.random.default_rng(SEED + 3)
    sx, sy = np.meshgrid(SPECIALS, SPECIALS)
    xs = np.concatenate([SPECIALS, _around([1.0, -1.0, 2.0, 0.5, -2.0, 3.0, 1e-30, 1e30], 2),
                         _log_boundaries()[::97]])
    n = np.arange(-16, 17) / 2.0
    ys = np.concatenate([SPECIALS, _around(n, 1),
                         _around([2.0 ** 33, -2.0 ** 33, 2.0 ** 24, -2.0 ** 24, 2.0 ** 23 + 1,
                                  128.0, -149.0, -150.0, 127.5, -149.5, 1e-45, 1e-40], 2)])
    gx, gy = np.meshgrid(xs, ys)
    rnd = rng.integers(0, 1 << 32, (2, 200_000), dtype=np.uint64).astype(np.uint32)
    dx = _bits(rng.uniform(0, 4, 50_000).astype(F32))
    dy = _bits(rng.uniform(-30, 30, 50_000).astype(F32))
    nx = _bits(-rng.uniform(0, 4, 20_000).astype(F32))
    ny = _bits(rng.integers(-40, 40, 20_000).astype(F32))
    x = np.concatenate([sx.ravel(), gx.ravel(), rnd[0], dx, nx])
    y = np.concatenate([sy.ravel(), gy.ravel(), rnd[1], dy, ny])
    return x, y


@pytest.mark.parametrize("mode", MODES)
def test_pow_twins_give_the_operations_bits(mode):
    x, y = _pow_pairs()
    for variant in ("exact", "fast"):
        with MODES[mode]():
            twin, ops = _both(E.pow, ff.Float(x, ff.FLOAT32), ff.Float(y, ff.FLOAT32), variant)
        _assert_same(np.stack([x, y], 1), twin, ops)


TWINS = {"log": ("_log_exact_words", "_log_fast_words", "_log_specials_words"),
         "log2": ("_log_exact_words", "_log_fast_words", "_log_specials_words"),
         "exp2": ("_exp2_reduce_words", "_one_plus_words"),
         "exp": ("_times_log2e_words", "_exp2_reduce_words", "_one_plus_words"),
         "pow": ("_halving_words", "_exp2_reduce_words", "_one_plus_words", "_add_low_words")}


def _call(name, x, variant="exact"):
    return getattr(E, name)(*((x, x) if name == "pow" else (x,)), variant)


@pytest.mark.parametrize("name", UNARY + ("pow",))
def test_the_twins_run_on_the_fast_engine(name, monkeypatch):
    """The comparisons above are not vacuous: each twin is called on the fast engine by one
    variant or the other (and pow's binary32 steps run on numpy arrays, ``_NativeArith``)."""
    calls = []
    for tw in TWINS[name]:
        real = getattr(E, tw)
        monkeypatch.setattr(E, tw, lambda *a, _r=real, _n=tw: calls.append(_n) or _r(*a))
    real_pow = E._pow
    monkeypatch.setattr(E, "_pow", lambda *a: calls.append(a[3].__name__) or real_pow(*a))
    with ff.engine("fast"):
        for variant in ("exact", "fast"):
            _call(name, ff.Float(SPECIALS, ff.FLOAT32), variant)
    expect = TWINS[name] + (("_NativeArith",) if name == "pow" else ())
    assert sorted(set(calls)) == sorted(expect)


@pytest.mark.parametrize("name", UNARY + ("pow",))
def test_counting_runs_the_operations(name, monkeypatch):
    """Under count_cycles() no twin runs and the cycles are the microcode engine's (which
    never runs a twin)."""
    def refuse(*a):
        raise AssertionError("a word-level twin ran while counting cycles")
    for tw in TWINS[name]:
        monkeypatch.setattr(E, tw, refuse)
    monkeypatch.setattr(E, "_NativeArith", None)     # any use of it fails
    x = ff.Float(SPECIALS[:8], ff.FLOAT32)
    cycles = {}
    for eng in ("fast", "microcode"):
        for variant in ("exact", "fast"):
            with ff.engine(eng), ff.count_cycles() as c:
                _call(name, x, variant)
            cycles[eng, variant] = c.cycles
    for variant in ("exact", "fast"):
        assert cycles["fast", variant] == cycles["microcode", variant] > 0


def test_exp2_fixed_twin_gives_k_and_the_kernel_bits():
    """``_exp2_fixed`` directly, on t over its whole format (fixed<48,39>): random raw words,
    every tie (t = n + 1/2, where k's half-even rounding decides) and its neighbours at
    +-2^-39; (2^u, k) from the twin equal the operations' (in both variants)."""
    fmt = E._T2_FMT
    rng = np.random.default_rng(SEED + 2)
    half = 1 << (fmt.exp - 1)
    ties = (np.arange(-256, 256, dtype=np.int64) << fmt.exp) + half
    raw = np.concatenate([rng.integers(fmt.min_raw, fmt.max_raw + 1, 200_000),
                          ties - 1, ties, ties + 1, [fmt.min_raw, fmt.max_raw, 0, -1, 1]])
    raw = raw[(raw >= fmt.min_raw) & (raw <= fmt.max_raw)]
    t = ff.Fixed.from_raw(raw, fmt)
    for variant in ("exact", "fast"):
        with ff.engine("fast"):
            y, k = E._exp2_fixed(t, variant)
            with operations_only():
                y_ops, k_ops = E._exp2_fixed(t, variant)
        assert np.array_equal(k.raw, k_ops.raw) and k.fmt == k_ops.fmt
        _assert_same(raw, y.bits, y_ops.bits)


@pytest.mark.parametrize("name", UNARY + ("pow",))
def test_twins_keep_shapes(name):
    """0-d, 2-d and (pow) broadcast arguments: the twins give the operations' shape and bits
    (numpy returns scalars from 0-d operations; the twins must not depend on arrays there)."""
    vals = [F32(2.0), F32(0.7), F32(-0.0), F32(np.nan), F32(1e-40),
            np.array([[3.0, 0.1], [1e30, -2.0]], F32)]
    pairs = [(v, F32(1.5)) for v in vals] + [
        (F32(-2.0), np.array([[3.0, -1.0], [0.5, 2.0]], F32)),
        (np.array([1.0, 2.0, -1.0], F32), np.array([[np.nan], [np.inf], [2.0]], F32))]
    args = pairs if name == "pow" else [(v,) for v in vals]
    for a in args:
        fa = [ff.Float.from_float(np.asarray(v, F32)) for v in a]
        for variant in ("exact", "fast"):
            with ff.engine("fast"):
                r = getattr(E, name)(*fa, variant)
                with operations_only():
                    q = getattr(E, name)(*fa, variant)
            assert r.shape == q.shape and np.array_equal(r.bits, q.bits), (a, variant)


def test_exp2_hilo_twin_gives_the_operations_bits():
    """``_exp2_hilo`` (pow's 2^(th + tl)) directly on th, tl over all encodings (random and
    special: tl's fixed conversion saturates; th is clamped first) and on pairs of pow's
    shape (|tl| <= ulp(th)), twin against operations."""
    rng = np.random.default_rng(SEED + 4)
    th = np.concatenate([rng.integers(0, 1 << 32, 100_000, dtype=np.uint64).astype(np.uint32),
                         SPECIALS, _bits(rng.uniform(-200, 200, 50_000).astype(F32))])
    tl = np.concatenate([rng.integers(0, 1 << 32, 100_000, dtype=np.uint64).astype(np.uint32),
                         SPECIALS[::-1],
                         _bits((th[-50_000:].view(F32) * F32(2.0 ** -25)).astype(F32))])
    a, b = ff.Float(th, ff.FLOAT32), ff.Float(tl, ff.FLOAT32)
    twin, ops = _both(E._exp2_hilo, a, b)
    _assert_same(np.stack([th, tl], 1), twin, ops)

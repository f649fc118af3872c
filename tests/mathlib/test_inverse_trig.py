"""mathlib.inverse_trig (asin, acos) and mathlib.arctan (atan, atan2) against the deterministic
float64 references (fixedfloat.reference.libm), special values per C99 Annex F, engines and
cycles."""
import numpy as np
import pytest

import fixedfloat as ff
import mathlib
from fixedfloat.reference import libm
from fixedfloat.verify.math_measure import errors
from mathlib import polynomial

INF, NAN = np.inf, np.nan
PI = np.pi
REF1 = {"asin": libm.asin, "acos": libm.acos, "atan": libm.atan}


def assert_faithful(y, f, bound=0.65):
    """Every result one of the two binary32 neighbours of the reference, and within ``bound``
    ulp of it (0.65: measured at most 0.63 for normal results; 0.8 for atan2, whose subnormal
    results are rounded twice)."""
    e = errors(y, f)
    bad = np.flatnonzero(~e["faithful"])
    assert bad.size == 0, (bad.size, y[bad[:5]], f[bad[:5]])
    assert e["ulp_f64"].max() < bound, e["ulp_f64"].max()


def _call(name, args, variant="exact"):
    return mathlib.FUNCTIONS[name](*args, variant)


# (function, arguments, exact value (a float64 expression), holds for the fast variant too)
SPECIALS = [
    ("asin", (0.0,), 0.0, True), ("asin", (-0.0,), -0.0, True),
    ("asin", (1.0,), PI / 2, True), ("asin", (-1.0,), -PI / 2, True),
    ("asin", (1.0000001,), NAN, True), ("asin", (-2.0,), NAN, True),
    ("asin", (INF,), NAN, True), ("asin", (-INF,), NAN, True),
    ("asin", (1e-40,), 1e-40, False), ("asin", (-1e-40,), -1e-40, False),
    ("acos", (1.0,), 0.0, True), ("acos", (-1.0,), PI, True), ("acos", (0.0,), PI / 2, True),
    ("acos", (-0.0,), PI / 2, True), ("acos", (1.5,), NAN, True), ("acos", (-INF,), NAN, True),
    ("atan", (0.0,), 0.0, True), ("atan", (-0.0,), -0.0, True),
    ("atan", (INF,), PI / 2, True), ("atan", (-INF,), -PI / 2, True),
    ("atan", (1.0,), PI / 4, False), ("atan", (-1.0,), -PI / 4, False),
    ("atan", (1e-40,), 1e-40, False), ("atan", (3e38,), PI / 2, True),
    # atan2(y, x), C99 F.9.1.4
    ("atan2", (0.0, -0.0), PI, True), ("atan2", (-0.0, -0.0), -PI, True),
    ("atan2", (0.0, 0.0), 0.0, True), ("atan2", (-0.0, 0.0), -0.0, True),
    ("atan2", (0.0, -3.0), PI, True), ("atan2", (-0.0, -3.0), -PI, True),
    ("atan2", (0.0, 3.0), 0.0, True), ("atan2", (-0.0, 3.0), -0.0, True),
    ("atan2", (-2.0, 0.0), -PI / 2, True), ("atan2", (-2.0, -0.0), -PI / 2, True),
    ("atan2", (2.0, 0.0), PI / 2, True), ("atan2", (2.0, -0.0), PI / 2, True),
    ("atan2", (5.0, -INF), PI, True), ("atan2", (-5.0, -INF), -PI, True),
    ("atan2", (5.0, INF), 0.0, True), ("atan2", (-5.0, INF), -0.0, True),
    ("atan2", (INF, 7.0), PI / 2, True), ("atan2", (-INF, -7.0), -PI / 2, True),
    ("atan2", (INF, -INF), 3 * PI / 4, False), ("atan2", (-INF, -INF), -3 * PI / 4, False),
    ("atan2", (INF, INF), PI / 4, False), ("atan2", (-INF, INF), -PI / 4, False),
    ("atan2", (NAN, 0.0), NAN, True), ("atan2", (0.0, NAN), NAN, True),
    ("atan2", (INF, NAN), NAN, True), ("atan2", (NAN, INF), NAN, True),
    ("atan2", (1.0, 1.0), PI / 4, False), ("atan2", (-1.0, -1.0), -3 * PI / 4, False),
    ("atan2", (1e-30, 1e30), 1e-60, True),              # underflows to +0
]


@pytest.mark.parametrize("variant,name,args,value",
                         [("exact", *r[:-1]) for r in SPECIALS]
                         + [("fast", *r[:-1]) for r in SPECIALS if r[-1]])
def test_special_values(name, args, value, variant):
    got = _call(name, [np.float32([a]) for a in args], variant).to_numpy()[0]
    want = np.float32(value)
    if np.isnan(want):
        assert np.isnan(got)
    else:
        assert got.view(np.uint32) == want.view(np.uint32), (got, want)


def test_domain_errors_give_the_default_nan():
    x = np.float32([1.5, -1.5, INF, -INF])
    for f in (mathlib.asin, mathlib.acos):
        assert np.array_equal(f(x).bits, np.full(4, 0xFFC00000, np.uint32))
    assert np.array_equal(mathlib.atan(np.uint32([0x7F800001]).view(np.float32)).bits,
                          [0x7FC00001])                           # NaN quieted, payload kept


def _unit_sample(rng, h, n=10000):
    s = rng.choice([-1.0, 1.0], n)
    return np.concatenate([rng.uniform(-1, 1, n), s * (1 - rng.uniform(0, 1, n) ** 4),
                           s * rng.uniform(0.45, 0.56, n),
                           h.random_finite(rng, n // 2, max_bits=0x3F800000)]).astype(np.float32)


def _wide_sample(rng, h, n=10000):
    return np.concatenate([h.random_finite(rng, n), rng.uniform(-4, 4, n).astype(np.float32)])


@pytest.mark.parametrize("name", ["asin", "acos", "atan"])
def test_exact_faithful(name, rng, h):
    x = _unit_sample(rng, h) if name != "atan" else _wide_sample(rng, h)
    assert_faithful(_call(name, [x]).to_numpy(), REF1[name](x.astype(np.float64)))


def _pairs(rng, h, n=8000):
    y = np.concatenate([h.random_finite(rng, n), rng.uniform(-3, 3, n).astype(np.float32)])
    x = np.concatenate([h.random_finite(rng, n), rng.uniform(-3, 3, n).astype(np.float32)])
    return y, x


def test_atan2_faithful(rng, h):
    y, x = _pairs(rng, h)
    assert_faithful(mathlib.atan2(y, x).to_numpy(),
                    libm.atan2(y.astype(np.float64), x.astype(np.float64)), 0.8)


@pytest.mark.parametrize("name", ["asin", "acos", "atan", "atan2"])
def test_fast_relative_error_is_the_kernels(name, rng, h):
    """pi/2 - 2k, pi - 2k etc. at most double the kernel's relative error (|2k| <= r)."""
    kern = "asin" if name in ("asin", "acos") else "atan"
    m = polynomial.kernel(kern, "fast")["error"]["max_rel"]
    if name == "atan2":
        y, x = _pairs(rng, h, 3000)
        got = mathlib.atan2(y, x, "fast").to_numpy()
        ref = libm.atan2(y.astype(np.float64), x.astype(np.float64))
    else:
        x = _unit_sample(rng, h, 3000) if kern == "asin" else _wide_sample(rng, h, 3000)
        got = _call(name, [x], "fast").to_numpy()
        ref = REF1[name](x.astype(np.float64))
    nz = np.abs(ref) >= 2.0 ** -126     # relative error of subnormal results is unbounded
    rel = np.abs(got[nz] - ref[nz]) / np.abs(ref[nz])
    assert rel.max() <= 2 * m + 2e-6, (rel.max(), m)
    assert rel.max() > m / 4           # really the fast kernel


CASES = [("asin", 1), ("acos", 1), ("atan", 1), ("atan2", 2)]


@pytest.mark.parametrize("name,nargs", CASES)
@pytest.mark.parametrize("variant", ["exact", "fast"])
def test_microcode_engine_gives_the_same_bits(name, nargs, variant, rng, h):
    specials = np.float32([0.0, -0.0, 1.0, -1.0, 0.5, INF, -INF, NAN, 2.0])
    args = [np.concatenate([rng.uniform(-1.2, 1.2, 150).astype(np.float32),
                            h.random_finite(rng, 100), specials]) for _ in range(nargs)]
    with ff.engine("microcode"), ff.count_cycles() as mc:
        a = _call(name, args, variant)
    with ff.count_cycles() as fast:
        b = _call(name, args, variant)
    assert h.same_bits(a.bits, b.bits)
    assert mc.cycles == fast.cycles


@pytest.mark.parametrize("name,nargs", CASES)
@pytest.mark.parametrize("variant", ["exact", "fast"])
def test_cycles_do_not_depend_on_data(name, nargs, variant, rng, h):
    counts = set()
    for fill in (lambda: np.zeros(16, np.float32), lambda: h.random_finite(rng, 16),
                 lambda: rng.uniform(-1, 1, 16).astype(np.float32),
                 lambda: np.full(16, NAN, np.float32)):
        with ff.count_cycles() as c:
            _call(name, [fill() for _ in range(nargs)], variant)
        counts.add(c.cycles)
    assert len(counts) == 1 and counts.pop() > 0


@pytest.mark.parametrize("name,nargs", CASES)
def test_fast_is_cheaper_and_variant_checked(name, nargs):
    cyc = {}
    for v in ("exact", "fast"):
        with ff.count_cycles() as c:
            _call(name, [[0.25]] * nargs, v)
        cyc[v] = c.cycles
    assert cyc["fast"] < cyc["exact"]
    with pytest.raises(ValueError, match="variant"):
        _call(name, [[0.25]] * nargs, "EXACT")


@pytest.mark.parametrize("name,kern,top", [("asin", "asin", 0.5), ("atan", "atan", 1.0)])
def test_fast_on_the_kernel_domain_is_the_kernel(name, kern, top, rng, h):
    """fast, |x| <= 1/2 (asin), |x| < 1 (atan): the same bits as fitting.kernels.evaluate.
    (exact: the kernels in fixed point, tests/mathlib/test_fixed_kernels.py.)"""
    from fitting import kernels
    x = np.concatenate([rng.uniform(-top, top, 3000), h.random_finite(rng, 1000, 0x3EDFFFFF)])
    x = x.astype(np.float32)
    x = x[(x != 0) & (np.abs(x) != top)]
    want = kernels.evaluate(polynomial.kernel(kern, "fast"), x)
    assert h.same_bits(_call(name, [x], "fast").to_numpy(), want)


def _around(values, n=40):
    """Each value and its n binary32 neighbours on each side, both signs."""
    b = np.float32(values).view(np.uint32).astype(np.int64)
    near = (b[:, None] + np.arange(-n, n + 1)[None, :]).ravel().astype(np.uint32)
    x = near.view(np.float32)
    return np.concatenate([x, -x])


def test_atan_across_its_piece_splits(h):
    """Both sides of the splits of the exact reduction, 1/2 and 2 (a wrong piece constant or a
    lost Sterbenz subtraction shows as a large error there), and around 1 (t = 0)."""
    x = _around([0.5, 1.0, 2.0])
    assert_faithful(mathlib.atan(x).to_numpy(), libm.atan(x.astype(np.float64)))


@pytest.mark.parametrize("scale", [1.0, 2.0 ** 126, 2.0 ** -140])   # mid, huge, subnormal
def test_atan2_across_its_piece_splits(scale, rng, h):
    """atan2(y, x) with |y/x| on both sides of 1/2 (the piece split) and near 1, in every
    octant; huge magnitudes (num + den would overflow unscaled) and subnormal ones."""
    xs = (rng.uniform(0.5, 1.99, 64) * scale).astype(np.float32)
    ratio = _around([0.5, 1.0], 8)
    ratio = ratio[ratio > 0]
    x = np.repeat(xs, ratio.size)
    y = (x * np.tile(ratio, xs.size)).astype(np.float32)
    for sy, sx in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
        for a, b in ((y, x), (x, y)):                       # |y| < |x| and |y| > |x|
            a, b = np.float32(sy) * a, np.float32(sx) * b
            assert_faithful(mathlib.atan2(a, b).to_numpy(),
                            libm.atan2(a.astype(np.float64), b.astype(np.float64)), 0.8)

"""exp, exp2, log, log2, pow, sqrt: bits vs their documented fixed-point programs in Python
integers (exact variants, logs) and fitting's reference evaluator (fast variants), accuracy vs
the deterministic float64 references (fixedfloat.reference.libm), C99 special values,
engines, data-independent cycles."""
import numpy as np
import pytest

import fixedfloat as ff
from fitting import kernels as K
from fixedfloat.reference import libm
from fixedfloat.verify.math_measure import errors
from mathlib import exponential as E
from mathlib.polynomial import kernel

F32 = np.float32
RNG_SEED = 20240613


def fl(v):
    return ff.Float.from_float(np.asarray(v, dtype=F32))


def bits(a):
    return np.asarray(a, dtype=F32).view(np.uint32)


def ordinal(a):
    """Signed position of each float32 in the ordered sequence of floats (-0 == +0)."""
    b = np.asarray(a, dtype=F32).view(np.int32).astype(np.int64)
    return np.where(b < 0, -(b & 0x7FFFFFFF), b)


def ulp_dist(y, ref64):
    """ulps between y and the float64 reference rounded to binary32 (NaN == NaN)."""
    with np.errstate(over="ignore", invalid="ignore"):
        r = np.asarray(ref64, dtype=np.float64).astype(F32)
    y = np.asarray(y, dtype=F32)
    d = np.abs(ordinal(y) - ordinal(r)).astype(np.float64)
    d[np.isnan(y) & np.isnan(r)] = 0
    d[np.isnan(y) ^ np.isnan(r)] = np.inf
    return d


def bits_range(lo, hi):
    """Every binary32 in [lo, hi] for 0 < lo <= hi."""
    return np.arange(int(bits(lo)), int(bits(hi)) + 1, dtype=np.uint32).view(F32)


def sample(lo, hi, n, seed):
    rng = np.random.default_rng(seed)
    return rng.uniform(lo, hi, n).astype(F32)


def bits_sample(lo, hi, n, seed):
    """Uniform over the bit patterns of [lo, hi] (0 < lo < hi): every binade equally."""
    rng = np.random.default_rng(seed)
    return rng.integers(int(bits(lo)), int(bits(hi)) + 1, n).astype(np.uint32).view(F32)


LOG_LO, LOG_HI = np.uint32(0x3F3504F3).view(F32), np.uint32(0x3FB504F2).view(F32)


# -- the kernel path reproduces fitting.kernels.evaluate bit for bit -----------------------
def _reduced_exp2():
    x = np.concatenate([sample(-0.5, 0.5, 200_000, 1), [-0.5, 0.5, 0.0, -0.0, 1e-30, -1e-30,
                                                         2.0 ** -24, -2.0 ** -25]])
    return x.astype(F32)


def _reduced_log():
    x = np.concatenate([sample(float(LOG_LO), float(LOG_HI), 200_000, 2),
                        [LOG_LO, LOG_HI, 1.0, np.nextafter(F32(1), F32(0)),
                         np.nextafter(F32(1), F32(2))]])
    return x.astype(F32)


def _exp2_fixed_reference(T, variant):
    """exp2's documented fixed-point program in Python integers, from t = T 2^-39:
    k = round-half-even(t), u = t - k, u31 = floor(u 2^31), Horner with the kernel's
    coefficients rounded half-even to 2^-30 (products floored), then exact: y = 2^30 +
    floor(u31 p 2^-31), fast: y = p; (k, RN32(y 2^-30))."""
    from fractions import Fraction
    coef = [round(Fraction(float(np.uint32(int(c["bits"], 16)).view(F32))) * 2 ** 30)
            for c in kernel("exp2", variant)["coefficients"]]
    ks, ys = [], []
    for t in T:
        k = round(Fraction(t, 2 ** 39))                      # half-even
        u31 = (t - k * 2 ** 39) >> 8
        p = coef[-1]
        for c in coef[-2::-1]:
            p = ((p * u31) >> 31) + c
        y = 2 ** 30 + ((u31 * p) >> 31) if variant == "exact" else p
        ks.append(k)
        ys.append(_rn32_fraction(Fraction(y, 2 ** 30)))
    return np.array(ks), np.array(ys, dtype=F32)


@pytest.mark.parametrize("variant", ["exact", "fast"])
def test_exp2_follows_its_fixed_point_program(variant):
    x = np.concatenate([_reduced_exp2()[:20_000], sample(-150, 128, 20_000, 22),
                        [127.99, -126.5, -149.7, 2.0 ** -40, -300.0, 300.0]]).astype(F32)
    from fractions import Fraction
    T = [min(max(round(Fraction(float(v)) * 2 ** 39), -2 ** 47), 2 ** 47 - 1) for v in x]
    k, y = _exp2_fixed_reference(T, variant)
    with np.errstate(over="ignore", under="ignore"):
        want = np.ldexp(y, k.astype(np.int32))
    assert np.array_equal(bits(E.exp2(x, variant).to_numpy()), bits(want))


def _rn32_fraction(q):
    """The binary32 nearest to the rational q (ties to even; |q| in the normal range or 0)."""
    from fractions import Fraction
    if q == 0:
        return F32(0.0)
    a = abs(q)
    e = a.numerator.bit_length() - a.denominator.bit_length()
    while a >= Fraction(2) ** (e + 1):
        e += 1
    while a < Fraction(2) ** e:
        e -= 1
    sig = round(a / Fraction(2) ** (e - 23))                  # 24 bits, half-even
    v = F32(float(Fraction(sig) * Fraction(2) ** (e - 23)))
    return -v if q < 0 else v


def _log_fixed_reference(x, kname, variant):
    """The logs' documented fixed-point evaluation in Python integers: x = m 2^e (numpy
    frexp), u = 2m, e - 1 where bits(m) < 0x3f3504f3, X = (u - 1) 2^24; Horner with the
    kernel's coefficients rounded to 2^-F (F = 21 fast, 30 exact; products floored), then
    fast:  floor(X P 2^-6) (2^-39 units) + e round(ln2 2^24) 2^15 (ln) or e 2^39 (log2);
    exact ln:   X 2^31 + floor(floor(X^2 P 2^-16) 2^-7) + floor(e round(ln2 2^64) 2^-9),
    exact log2: 3 X 2^30 + 2 X P + e 2^55 (2^-55 units); rounded once to binary32."""
    from decimal import Decimal, getcontext
    from fractions import Fraction
    getcontext().prec = 60
    F = 21 if variant == "fast" else 30
    coef = [round(Fraction(float(np.uint32(int(c["bits"], 16)).view(F32))) * 2 ** F)
            for c in kernel(kname, variant)["coefficients"]]
    ln2 = Fraction(Decimal(2).ln())
    out = []
    for v in x.astype(np.float64):
        m, e = np.frexp(v)
        e = int(e)
        big = int(round(m * 2 ** 24))
        if np.float32(m).view(np.uint32) < 0x3F3504F3:
            big, e = 2 * big, e - 1
        X = big - 2 ** 24
        p = coef[-1]
        for c in coef[-2::-1]:
            p = ((p * X) >> 24) + c
        if variant == "fast":
            y = (X * p) >> 6
            y += e * round(ln2 * 2 ** 24) * 2 ** 15 if kname == "ln" else e * 2 ** 39
            scale = 39
        elif kname == "ln":
            y = X * 2 ** 31 + (((X * X * p) >> 16) >> 7) + ((e * round(ln2 * 2 ** 64)) >> 9)
            scale = 55
        else:
            y = 3 * X * 2 ** 30 + 2 * X * p + e * 2 ** 55
            scale = 55
        out.append(_rn32_fraction(Fraction(y, 2 ** scale)))
    return np.array(out, dtype=F32)


@pytest.mark.parametrize("variant", ["exact", "fast"])
@pytest.mark.parametrize("name,kname", [("log2", "log2"), ("log", "ln")])
def test_log_follows_its_fixed_point_evaluation(name, kname, variant):
    x = np.concatenate([_reduced_log()[:10_000], bits_sample(1e-45, 3e38, 10_000, 21),
                        [1e-45, 2.0 ** -126, 3.4e38, 0.5, 2.0, 1e-3]]).astype(F32)
    got = E.FUNCTIONS[name](x, variant).to_numpy()
    assert np.array_equal(bits(got), bits(_log_fixed_reference(x, kname, variant)))


@pytest.mark.parametrize("kname", ["ln", "log2"])
def test_log_kernels_flush_to_zero_exactly(kname):
    """The log kernels' multiplies flushed to zero keep every bit (a sample here; all 2^23
    reduced arguments in test_log_kernels_flush_to_zero_exhaustive)."""
    from mathlib import polynomial as P
    u = _reduced_log()
    for variant in ("exact", "fast"):
        a = P.evaluate(kname, variant, u, ftz="all").to_numpy()
        assert np.array_equal(bits(a), bits(K.evaluate(kernel(kname, variant), u)))


def _exp_reference_fixed(x):
    """exp's documented fixed-point reduction, in Python integers: (T, k, u) with
    t = T 2^-39.  x -> fixed<40,32> (half-even, saturated), log2(e) -> unsigned fixed<40,39>
    (half-even), the product truncated to 2^-39, k its nearest-even integer, u = t - k."""
    from decimal import Decimal, getcontext
    from fractions import Fraction
    getcontext().prec = 60
    log2e = round(Fraction(2 ** 39) / Fraction(Decimal(2).ln()))   # log2(e) in fixed<40,39>
    Ts, ks, us = [], [], []
    for v in x.astype(np.float64):
        X = min(max(round(Fraction(v) * 2 ** 32), -2 ** 39), 2 ** 39 - 1)
        T = (X * log2e) >> 32                           # 2^-71 -> 2^-39, truncated (floor)
        k = round(Fraction(T, 2 ** 39))                 # half-even
        Ts.append(T)
        ks.append(k)
        us.append(float(Fraction(T - k * 2 ** 39, 2 ** 39)))
    return Ts, np.array(ks), np.array(us).astype(F32)  # float64 exact (<= 41 bits) -> RN32


@pytest.mark.parametrize("variant", ["exact", "fast"])
def test_exp_follows_its_fixed_point_program(variant):
    x = np.concatenate([sample(-0.35, 0.35, 3000, 3), sample(-104, 89, 3000, 4),
                        [0.0, 88.72, -103.9, 1e-20, -1e-9, 127.9, -128.5, 3e38, -3e38]]).astype(F32)
    T, k, u = _exp_reference_fixed(x)
    y = _exp2_fixed_reference(T, variant)[1]
    with np.errstate(over="ignore", under="ignore"):
        want = np.ldexp(y, k.astype(np.int32))
    assert np.array_equal(bits(E.exp(x, variant).to_numpy()), bits(want))


# -- accuracy against the deterministic float64 references ----------------------------------
def _ref(name, x):
    return libm.REFERENCES[name](x.astype(np.float64))


REDUCED = {"exp2": (-0.5, 0.5), "exp": (-0.34657, 0.34657),
           "log": (float(LOG_LO), float(LOG_HI)), "log2": (float(LOG_LO), float(LOG_HI))}


def assert_faithful(y, f):
    """Every result one of the two binary32 neighbours of the reference (NaN for NaN), and
    within 0.8 ulp of it (the exact variants' documented bounds: 0.56 ulp for normal results,
    0.76 where a subnormal result is rounded a second time)."""
    e = errors(y, f)
    bad = np.flatnonzero(~e["faithful"])
    assert bad.size == 0, (bad.size, y[bad[:5]], f[bad[:5]])
    assert e["ulp_f64"].max() < 0.8, e["ulp_f64"].max()


@pytest.mark.parametrize("name", ["exp2", "exp", "log", "log2"])
def test_exact_faithful_on_reduced_domain(name):
    x = sample(*REDUCED[name], 300_000, 5)
    assert_faithful(E.FUNCTIONS[name](x).to_numpy(), _ref(name, x))


@pytest.mark.parametrize("name", ["exp2", "exp", "log", "log2", "sqrt"])
def test_exact_faithful_on_stated_domain(name):
    lo, hi = E.DOMAINS[name]
    if lo > 0:
        x = np.concatenate([bits_sample(lo, hi, 200_000, 6), sample(0, 100, 100_000, 7)])
    else:
        x = np.concatenate([sample(lo, hi, 200_000, 8), sample(-1, 1, 50_000, 9)])
    x = x.astype(F32)
    assert_faithful(E.FUNCTIONS[name](x).to_numpy(), _ref(name, x))


def test_pow_faithful():
    x = np.concatenate([bits_sample(1e-30, 1e30, 100_000, 10), sample(0.5, 2.0, 100_000, 11)])
    t = np.random.default_rng(12).uniform(-149, 127, x.size)
    y = (t / libm.log2(x.astype(np.float64))).astype(F32)
    assert_faithful(E.pow(x, y).to_numpy(), libm.pow(x.astype(np.float64), y.astype(np.float64)))
    # negative x with integer y, small integer powers
    xi = -sample(0.25, 4.0, 20_000, 13)
    yi = np.random.default_rng(14).integers(-40, 41, xi.size).astype(F32)
    assert_faithful(E.pow(xi, yi).to_numpy(), libm.pow(xi.astype(np.float64), yi.astype(np.float64)))


@pytest.mark.parametrize("name", ["exp2", "exp", "log", "log2"])
def test_fast_variant_error_is_the_fast_kernels(name):
    """The fast variants keep the fast kernel's relative error (the json's claim) and no
    more: at most 2^-8 relative on the stated domain's normal results."""
    lo, hi = REDUCED[name]
    x = sample(lo, hi, 100_000, 15)
    y = E.FUNCTIONS[name](x, "fast").to_numpy().astype(np.float64)
    f = _ref(name, x)
    kname = {"log": "ln", "exp": "exp2"}.get(name, name)
    claim = kernel(kname, "fast")["error"]["max_rel"]
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.where(f == 0, np.abs(y), np.abs(y - f) / np.abs(f))
    assert claim / 4 < rel.max() <= claim * 1.5


def test_sqrt_is_the_float_sqrt_in_both_variants():
    x = np.concatenate([bits_sample(1e-45, 3e38, 50_000, 16), [0.0, -0.0, -1.0, np.inf]])
    with np.errstate(invalid="ignore"):
        want = np.sqrt(x.astype(F32))
    for v in ("exact", "fast"):
        got = E.sqrt(x, v).to_numpy()
        assert np.array_equal(np.isnan(got), np.isnan(want))
        ok = ~np.isnan(want)
        assert np.array_equal(bits(got)[ok], bits(want)[ok])


# -- special values (C99 Annex F, written out by hand) -----------------------------------
INF, NAN = np.inf, np.nan
TINY = float(np.float32(1.4e-45))
SPECIAL_1 = [
    ("exp", 0.0, 1.0), ("exp", -0.0, 1.0), ("exp", INF, INF), ("exp", -INF, 0.0),
    ("exp", NAN, NAN), ("exp", 89.0, INF), ("exp", 1000.0, INF), ("exp", -104.0, 0.0),
    ("exp", -1000.0, 0.0),
    ("exp2", 0.0, 1.0), ("exp2", -0.0, 1.0), ("exp2", INF, INF), ("exp2", -INF, 0.0),
    ("exp2", NAN, NAN), ("exp2", 128.0, INF), ("exp2", 127.0, 2.0 ** 127),
    ("exp2", -149.0, TINY), ("exp2", -126.0, 2.0 ** -126), ("exp2", -140.0, 2.0 ** -140),
    ("exp2", -151.0, 0.0), ("exp2", 1e30, INF), ("exp2", -1e30, 0.0), ("exp2", 10.0, 1024.0),
    ("log", 1.0, 0.0), ("log", 0.0, -INF), ("log", -0.0, -INF), ("log", -1.0, NAN),
    ("log", -INF, NAN), ("log", INF, INF), ("log", NAN, NAN),
    ("log2", 1.0, 0.0), ("log2", 0.0, -INF), ("log2", -0.0, -INF), ("log2", -1.0, NAN),
    ("log2", INF, INF), ("log2", NAN, NAN), ("log2", TINY, -149.0), ("log2", 2.0 ** -130, -130.0),
    ("log2", 2.0 ** 127, 127.0), ("log2", 8.0, 3.0),
    ("sqrt", -0.0, -0.0), ("sqrt", INF, INF), ("sqrt", -1.0, NAN), ("sqrt", 4.0, 2.0),
]


def _same_value(got, want):
    got = np.float32(got)
    if np.isnan(want):
        return bool(np.isnan(got))
    return bits(got) == bits(np.float32(want))


@pytest.mark.parametrize("variant", ["exact", "fast"])
def test_special_values_one_argument(variant):
    names = sorted({n for n, _, _ in SPECIAL_1})
    for name in names:
        rows = [(x, w) for n, x, w in SPECIAL_1 if n == name]
        if variant == "fast":
            # the fast kernels are not exact at the exact points, and fast exp2(128) =
            # 0.9994 * 2^128 is still finite: keep the rows special values decide
            rows = [(x, w) for x, w in rows if (not np.isfinite(w) or w == 0 or name == "sqrt"
                                                or (name.startswith("log") and x == 1.0))
                    and not (name == "exp2" and x == 128.0)]
        got = E.FUNCTIONS[name](np.array([x for x, _ in rows]), variant).to_numpy()
        bad = [(x, g, w) for (x, w), g in zip(rows, got) if not _same_value(g, w)]
        assert not bad, f"{name} {variant}: (x, got, want) {bad}"


def test_nan_results_are_quiet_and_log_of_negative_is_the_default_nan():
    snan = np.uint32(0x7FA00000).view(F32)
    for name in ("exp", "exp2", "log", "log2"):
        got = bits(E.FUNCTIONS[name](np.array([snan])).to_numpy())[0]
        assert got & 0x00400000 and (got & 0x7F800000) == 0x7F800000
    assert bits(E.log(np.array([-2.0])).to_numpy())[0] == 0xFFC00000


SPECIAL_POW = [
    # (x, y, want) -- C99 F.9.4.4
    (NAN, 0.0, 1.0), (NAN, -0.0, 1.0), (5.0, 0.0, 1.0), (INF, 0.0, 1.0),
    (1.0, NAN, 1.0), (1.0, INF, 1.0), (1.0, -7.5, 1.0),
    (NAN, 2.0, NAN), (2.0, NAN, NAN), (-1.0, NAN, NAN),
    (0.0, -3.0, INF), (-0.0, -3.0, -INF), (0.0, -2.0, INF), (-0.0, -2.0, INF),
    (-0.0, -0.5, INF), (0.0, -INF, INF), (-0.0, -INF, INF),
    (0.0, 3.0, 0.0), (-0.0, 3.0, -0.0), (-0.0, 2.0, 0.0), (-0.0, 0.5, 0.0), (0.0, INF, 0.0),
    (-1.0, INF, 1.0), (-1.0, -INF, 1.0),
    (0.5, -INF, INF), (-0.5, -INF, INF), (2.0, -INF, 0.0), (-2.0, -INF, 0.0),
    (0.5, INF, 0.0), (-0.5, INF, 0.0), (2.0, INF, INF), (-2.0, INF, INF),
    (-INF, -3.0, -0.0), (-INF, -2.0, 0.0), (-INF, -0.5, 0.0), (-INF, 3.0, -INF),
    (-INF, 2.0, INF), (-INF, 0.5, INF), (INF, -1.0, 0.0), (INF, 0.5, INF),
    (-2.0, 0.5, NAN), (-2.0, -1.5, NAN),
    (-2.0, 3.0, -8.0), (-2.0, 2.0, 4.0), (-2.0, -1.0, -0.5), (2.0, 10.0, 1024.0),
    (4.0, 0.5, 2.0), (2.0, 128.0, INF), (2.0, -149.0, TINY), (2.0, -151.0, 0.0),
    (-2.0, 127.0, -(2.0 ** 127)), (-2.0, 129.0, -INF), (1.0000001, 2.0 ** 40, INF),
    (0.99999994, 2.0 ** 40, 0.0), (-0.99999994, 2.0 ** 40, 0.0), (3.0, 1e38, INF),
]


@pytest.mark.parametrize("variant", ["exact", "fast"])
def test_pow_special_values(variant):
    rows = SPECIAL_POW
    if variant == "fast":        # keep the rows the special-value rules decide
        rows = [r for r in rows if not (np.isfinite(r[0]) and np.isfinite(r[1]))
                or r[0] in (0.0, 1.0, -1.0) or r[1] == 0.0 or np.isnan(r[2]) or abs(r[1]) > 2 ** 30]
    x = np.array([r[0] for r in rows], dtype=F32)
    y = np.array([r[1] for r in rows], dtype=F32)
    got = E.pow(x, y, variant).to_numpy()
    bad = [(a, b, g, w) for (a, b, w), g in zip(rows, got) if not _same_value(g, w)]
    assert not bad, f"pow {variant}: (x, y, got, want) {bad}"


def test_pow_broadcasts_scalar_exponent():
    got = E.pow(np.array([1.0, 2.0, 3.0]), 2.0).to_numpy()
    assert list(got) == [1.0, 4.0, 9.0]


# -- API, engines, cycles ------------------------------------------------------------------
def test_unknown_variant_and_wrong_format():
    for fn in (E.exp, E.exp2, E.log, E.log2, E.sqrt):
        with pytest.raises(ValueError, match="variant"):
            fn(1.0, "approx")
    with pytest.raises(ValueError, match="variant"):
        E.pow(1.0, 2.0, "quick")
    with pytest.raises(TypeError, match="binary32"):
        E.exp(ff.Float.from_float(np.ones(2), ff.FLOAT16))


def test_rounding_mode_of_caller_does_not_matter():
    x = sample(-20, 20, 500, 17)
    base = {n: E.FUNCTIONS[n](np.abs(x) if n.startswith("log") else x).bits for n in
            ("exp", "exp2", "log", "log2")}
    with ff.rounding("up"):
        for n, b in base.items():
            assert np.array_equal(E.FUNCTIONS[n](np.abs(x) if n.startswith("log") else x).bits, b)


def _call(name, args, variant):
    return E.FUNCTIONS[name](*args, variant=variant)


CASES = {
    "exp": ([1.0, -87.0, 0.1, np.nan, np.inf, 88.9],),
    "exp2": ([0.3, -140.5, 127.5, np.nan, -np.inf, 3.0],),
    "log": ([0.5, 1e-40, 3e38, 0.0, -1.0, np.inf],),
    "log2": ([1.4, 7.0, 1e-45, np.nan, -0.0, 2.0],),
    "pow": ([2.0, -2.0, 0.0, 1.5, np.inf, 0.7], [0.5, 3.0, -1.0, 40.0, -2.0, np.nan]),
    "sqrt": ([2.0, 0.0, -1.0, 1e-40, 3e38, 9.0],),
}


@pytest.mark.parametrize("variant", ["exact", "fast"])
@pytest.mark.parametrize("name", sorted(CASES))
def test_engines_agree_and_cycles_data_independent(name, variant):
    rng = np.random.default_rng(18)
    extra = {"exp": [rng.uniform(-104, 89, 40)], "exp2": [rng.uniform(-150, 128, 40)],
             "log": [bits_sample(1e-45, 3e38, 40, 19)], "log2": [bits_sample(1e-45, 3e38, 40, 20)],
             "pow": [rng.uniform(-3, 3, 40), rng.integers(-30, 30, 40) / 2.0],
             "sqrt": [bits_sample(1e-45, 3e38, 40, 21)]}[name]
    args = [fl(np.concatenate([a, b])) for a, b in zip(CASES[name], extra)]
    plain = [fl(np.ones(46)) for _ in CASES[name]]
    results, cycles = [], []
    for eng in ("microcode", "fast"):
        for a in (args, plain):
            with ff.engine(eng), ff.count_cycles() as c:
                results.append(_call(name, a, variant))
            cycles.append(c.cycles)
    assert len(set(cycles)) == 1 and cycles[0] > 0
    assert np.array_equal(results[0].bits, results[2].bits)
    assert np.array_equal(results[1].bits, results[3].bits)


def test_fast_variants_are_cheaper():
    x = fl(np.full((4,), 0.75))
    for name in ("exp", "exp2", "log", "log2", "pow"):
        args = (x, x) if name == "pow" else (x,)
        cyc = {}
        for v in ("exact", "fast"):
            with ff.count_cycles() as c:
                _call(name, args, v)
            cyc[v] = c.cycles
        assert cyc["fast"] < 0.8 * cyc["exact"], (name, cyc)


# -- exhaustive sweeps (make exhaustive) -----------------------------------------------------
# Every input of the reduced domains of log, log2 ([0x3f3504f3, 0x3fb504f2]) and exp
# (|x| <= ln2/2) within 1 ulp: campaigns of `make exhaustive` (python -m fixedfloat.verify math
# --functions exp,log,log2 --variants exact --max-ulp 1).  The kernel identity below stays here.
@pytest.mark.exhaustive
@pytest.mark.parametrize("kname", ["ln", "log2"])
def test_log_kernels_flush_to_zero_exhaustive(kname):
    """Every reduced argument u in [0x3f3504f3, 0x3fb504f2] (2^23): ftz="all" gives the bits
    of IEEE multiplies -- the proof that log/log2 (and pow's fast log2) may flush."""
    from mathlib import polynomial as P
    u = bits_range(LOG_LO, LOG_HI)
    for variant in ("exact", "fast"):
        a = P.evaluate(kname, variant, u, ftz="all").bits
        assert np.array_equal(a, P.evaluate(kname, variant, u).bits)

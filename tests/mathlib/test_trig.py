"""mathlib.trig: sin, cos, tan against exact rationals (the reductions) and the deterministic
float64 references (fixedfloat.reference.libm: the values), special values as C's libm,
engines and cycles."""
from fractions import Fraction

import numpy as np
import pytest

import fixedfloat as ff
import mathlib
from fixedfloat.reference import libm
from fixedfloat.verify.math_measure import errors
from mathlib import polynomial, trig

REF = {"sin": libm.sin, "cos": libm.cos, "tan": libm.tan}
FUNCS = sorted(REF)
PIO4 = np.uint32(0x3F490FDB).view(np.float32)          # RN32(pi/4), the kernels' bound


def test_two_over_pi_bits_match_an_independent_pi(h):
    assert trig.two_over_pi_bits(230) == (Fraction(2) / h.PI * 2 ** 230).__floor__()
    assert trig.two_over_pi_bits(64) == 0xA2F9836E4E441529     # published leading hex digits


def _reduction_sample(rng):
    xs = []
    for be in range(126, 255):                               # every binade the wide path sees
        sig = rng.integers(0, 1 << 23, 4)
        xs += [((be << 23) | int(s)) for s in sig]
    xs += [0x3F490FDC, 0x3F800000, 0x7F7FFFFF]              # just past pi/4, 1, FLT_MAX
    b = np.array(xs, np.uint32)
    x = b.view(np.float32)
    worst = np.float32(16367173 * 2.0 ** 72)                 # Muller's hardest binary32 case
    return np.concatenate([x, -x, [worst, -worst]]).astype(np.float32)


def test_reductions_in_every_binade(rng, h):
    """k exact; the fixed u (exact variants) within 2^-59 + 2^-39 |r| of the exact reduced
    argument r; the binary32 u (fast variants) its rounding, within half an ulp (+1/64)."""
    x = _reduction_sample(rng)
    k, u = trig.reduce_pio2(x)
    kf, uf = trig.reduce_pio2_fixed(x)
    assert np.array_equal(k, kf)
    pio2 = h.PI / 2
    for xi, ki, ui, fi in zip(x, k, u.to_numpy(), uf.raw):
        X = Fraction(float(xi))
        n = round(X / pio2)
        r = X - n * pio2                                    # exact reduced argument
        assert ki == n % 4, (xi, ki, n)
        e = Fraction(2) ** (int(np.frexp(float(r))[1]) - 1 - 23)   # ulp of r's binade
        assert abs(Fraction(float(ui)) - r) <= e / 2 * (1 + Fraction(1, 64)), (xi, ui, float(r))
        assert abs(Fraction(int(fi), 2 ** 60) - r) <= Fraction(2) ** -59 + abs(r) * 2 ** -39


def test_reduction_leaves_the_kernel_domain_alone(rng, h):
    x = rng.uniform(-float(PIO4), float(PIO4), 500).astype(np.float32)
    x = np.concatenate([x, [PIO4, -PIO4, 0.0, -0.0, 1e-45, 2.0 ** -36]]).astype(np.float32)
    k, u = trig.reduce_pio2(x)
    assert not k.any() and h.same_bits(u.to_numpy(), x)
    k, u = trig.reduce_pio2_fixed(x)
    exact = np.abs(x) >= 2.0 ** -36                          # fixed<62,60> holds these exactly
    assert not k.any() and np.array_equal(u.to_float()[exact], x[exact].astype(np.float64))


# (function, input bits, expected output bits, holds for the fast variant too)
# -- C99 F.9.1; NaN for sin/cos/tan(+-inf) is x86's default NaN 0xffc00000 (numpy's too)
SPECIALS = [
    ("sin", 0x00000000, 0x00000000, True), ("sin", 0x80000000, 0x80000000, True),
    ("sin", 0x7F800000, 0xFFC00000, True), ("sin", 0xFF800000, 0xFFC00000, True),
    ("cos", 0x00000000, 0x3F800000, False), ("cos", 0x80000000, 0x3F800000, False),
    ("cos", 0x7F800000, 0xFFC00000, True), ("cos", 0xFF800000, 0xFFC00000, True),
    ("tan", 0x00000000, 0x00000000, True), ("tan", 0x80000000, 0x80000000, True),
    ("tan", 0x7F800000, 0xFFC00000, True), ("tan", 0xFF800000, 0xFFC00000, True),
    ("sin", 0x00000001, 0x00000001, False), ("sin", 0x80000001, 0x80000001, False),  # tiny x
    ("tan", 0x00000001, 0x00000001, False), ("cos", 0x00000001, 0x3F800000, False),
]


@pytest.mark.parametrize("variant,name,xb,yb",
                         [("exact", *r[:-1]) for r in SPECIALS]
                         + [("fast", *r[:-1]) for r in SPECIALS if r[-1]])
def test_special_values(name, xb, yb, variant, h):
    y = mathlib.FUNCTIONS[name](h.from_bits([xb]), variant)
    assert int(y.bits[0]) == yb, hex(int(y.bits[0]))


@pytest.mark.parametrize("name", FUNCS)
@pytest.mark.parametrize("variant", ["exact", "fast"])
def test_nan_in_nan_out(name, variant, h):
    x = h.from_bits([0x7FC00001, 0xFFC12345, 0x7F800001])   # quiet, negative, signalling
    out = mathlib.FUNCTIONS[name](x, variant).bits
    want = np.array([0x7FC00001, 0xFFC12345, 0x7FC00001], np.uint32)   # quieted payloads
    assert np.array_equal(out, want), [hex(b) for b in out]


def _full_domain(rng, h, n=12000):
    return np.concatenate([h.random_finite(rng, n),
                           rng.uniform(-100, 100, n).astype(np.float32),
                           rng.uniform(-1e6, 1e6, n // 4).astype(np.float32)])


def assert_faithful(y, f):
    """Every result one of the two binary32 neighbours of the reference, and within 0.53 ulp
    of it (the fixed-point kernels' approximation and evaluation errors are < 0.03 ulp)."""
    e = errors(y, f)
    bad = np.flatnonzero(~e["faithful"])
    assert bad.size == 0, (bad.size, y[bad[:5]], f[bad[:5]])
    assert e["ulp_f64"].max() < 0.53, e["ulp_f64"].max()


@pytest.mark.parametrize("name", FUNCS)
def test_exact_faithful_on_the_reduced_domain(name, rng, h):
    x = np.concatenate([rng.uniform(-float(PIO4), float(PIO4), 20000),
                        h.random_finite(rng, 5000, max_bits=0x3F490FDB)]).astype(np.float32)
    assert_faithful(mathlib.FUNCTIONS[name](x).to_numpy(), REF[name](x.astype(np.float64)))


@pytest.mark.parametrize("name", FUNCS)
def test_exact_faithful_everywhere(name, rng, h):
    x = _full_domain(rng, h)
    x = np.concatenate([x, [np.float32(16367173 * 2.0 ** 72)]]).astype(np.float32)
    assert_faithful(mathlib.FUNCTIONS[name](x).to_numpy(), REF[name](x.astype(np.float64)))


@pytest.mark.parametrize("name", FUNCS)
def test_fast_relative_error_is_the_kernels(name, rng, h):
    """fast: sin/cos kernels' (or tan's, and 1/tan's) measured max relative error, plus the
    reduction's ~2^-24."""
    x = _full_domain(rng, h, 4000)
    y = mathlib.FUNCTIONS[name](x, "fast").to_numpy().astype(np.float64)
    ref = REF[name](x.astype(np.float64))
    rel = np.abs(y - ref) / np.abs(ref)
    kernels = ["tan"] if name == "tan" else ["sin", "cos"]
    m = max(polynomial.kernel(k, "fast")["error"]["max_rel"] for k in kernels)
    bound = m / (1 - m) + 2e-6
    assert rel.max() <= bound, (rel.max(), bound, x[rel.argmax()])
    assert rel.max() > m / 4          # really the fast kernel, not the exact one


@pytest.mark.parametrize("name", FUNCS)
@pytest.mark.parametrize("variant", ["exact", "fast"])
def test_microcode_engine_gives_the_same_bits(name, variant, rng, h):
    x = np.concatenate([h.random_finite(rng, 250), rng.uniform(-4, 4, 50).astype(np.float32),
                        h.from_bits([0, 0x80000000, 0x7F800000, 0x7FC00000])])
    with ff.engine("microcode"), ff.count_cycles() as mc:
        a = mathlib.FUNCTIONS[name](x, variant)
    with ff.count_cycles() as fast:
        b = mathlib.FUNCTIONS[name](x, variant)
    assert h.same_bits(a.bits, b.bits)
    assert mc.cycles == fast.cycles


@pytest.mark.parametrize("name", FUNCS)
@pytest.mark.parametrize("variant", ["exact", "fast"])
def test_cycles_do_not_depend_on_data(name, variant, rng, h):
    counts = set()
    for x in (np.zeros(32, np.float32), h.random_finite(rng, 32),
              np.full(32, np.inf, np.float32), rng.uniform(-1, 1, 32).astype(np.float32)):
        with ff.count_cycles() as c:
            mathlib.FUNCTIONS[name](x, variant)
        counts.add(c.cycles)
    assert len(counts) == 1 and counts.pop() > 0


@pytest.mark.parametrize("name", FUNCS)
def test_fast_is_cheaper_than_exact(name):
    cyc = {}
    for v in ("exact", "fast"):
        with ff.count_cycles() as c:
            mathlib.FUNCTIONS[name]([0.5], v)
        cyc[v] = c.cycles
    assert cyc["fast"] < cyc["exact"]


def test_bad_variant_and_input_types():
    with pytest.raises(ValueError, match="variant"):
        mathlib.sin([1.0], "approx")
    y = mathlib.cos(ff.Float.from_float([0.0]))
    assert y.fmt == ff.FLOAT32 and y.to_numpy()[0] == 1.0
    assert mathlib.sin(np.float32(0.5)).shape == ()


# Every binary32 of the reduced domain [-RN32(pi/4), RN32(pi/4)] (2.1e9 inputs, through
# trig.on_reduced_domain) within 1 ulp: a campaign of `make exhaustive` (python -m
# fixedfloat.verify math --functions sin,cos --variants exact --max-ulp 1).


@pytest.mark.parametrize("name", FUNCS)
def test_fast_on_the_kernel_domain_is_the_kernel(name, rng, h):
    """fast, |x| <= RN32(pi/4): the same bits as fitting.kernels.evaluate (zeros aside).
    (exact: the kernel in fixed point, tests/mathlib/test_fixed_kernels.py.)"""
    from fitting import kernels
    x = np.concatenate([rng.uniform(-float(PIO4), float(PIO4), 3000),
                        h.random_finite(rng, 1000, max_bits=0x3F490FDB)]).astype(np.float32)
    x = x[x != 0]
    want = kernels.evaluate(polynomial.kernel(name, "fast"), x)
    assert h.same_bits(mathlib.FUNCTIONS[name](x, "fast").to_numpy(), want)


@pytest.mark.parametrize("name", FUNCS)
@pytest.mark.parametrize("variant", ["exact", "fast"])
def test_on_reduced_domain_gives_the_functions_bits(name, variant, rng, h):
    """trig.on_reduced_domain (what the exhaustive precision sweep runs) == the function itself
    on |x| <= RN32(pi/4), zeros, subnormals and the bound included; outside it raises."""
    x = np.concatenate([rng.uniform(-float(PIO4), float(PIO4), 3000),
                        h.random_finite(rng, 1000, max_bits=0x3F490FDB),
                        [PIO4, -PIO4, 0.0, -0.0, 1e-45, -1e-45]]).astype(np.float32)
    x = np.concatenate([x, -x])
    got = trig.on_reduced_domain(name, x, variant).to_numpy()
    assert h.same_bits(got, mathlib.FUNCTIONS[name](x, variant).to_numpy())
    past = np.uint32(0x3F490FDC).view(np.float32)
    with pytest.raises(ValueError, match="RN32"):
        trig.on_reduced_domain(name, np.array([0.5, -past], np.float32), variant)
    with pytest.raises(ValueError, match="one of"):
        trig.on_reduced_domain("asin", x, variant)


def test_window_is_the_exact_bits_of_2_over_pi(h):
    """_window(be) = floor(2^(be-56) * 2/pi) mod 2^96 for every biased exponent the wide path
    uses (126..254), and the clamped value (that of 126) below; reference: an independent pi."""
    from fixedfloat import Fixed, FixedFormat
    be = np.arange(0, 256)
    words = trig._window(Fixed.from_raw(be.astype(np.int64), FixedFormat(8, 0, False)))
    got = [sum(int(w.raw[i]) << (32 * j) for j, w in enumerate(words)) for i in range(be.size)]
    for b in range(0, 255):
        e = max(b, 126) - 56
        want = (Fraction(2) / h.PI * Fraction(2) ** e).__floor__() % (1 << 96)
        assert got[b] == want, b


def test_word_level_reduction_is_the_operations_bits(rng):
    """The fast engine's word-level Payne-Hanek (trig._payne_hanek_words, taken when nothing
    counts cycles) gives the bits of the PE operations (trig._payne_hanek_ops) for every
    biased exponent 0..255 (both significand ends and random ones) and random encodings."""
    from fixedfloat import Fixed, FixedFormat
    be = np.repeat(np.arange(256, dtype=np.uint64), 64)
    sig = rng.integers(0, 1 << 23, be.size).astype(np.uint64)
    sig[::64], sig[1::64] = 0, (1 << 23) - 1
    worst = int(np.float32(16367173 * 2.0 ** 72).view(np.uint32))      # Muller's hardest case
    bits = np.concatenate([(be << np.uint64(23)) | sig,
                           rng.integers(0, 1 << 31, 20000).astype(np.uint64),
                           np.array([worst], np.uint64)])
    X = Fixed.from_raw(bits.astype(np.int64), FixedFormat(32, 0, False))
    q1, q2, u = trig._payne_hanek_ops(X, ff.cast(ff.shift(X, 23, left=False), trig.U8))
    w1, w2, wu = trig._payne_hanek_words(X.raw)
    assert u.fmt == trig.U61
    assert (q1 == w1).all() and (q2 == w2).all()
    bad = np.flatnonzero(u.raw != wu)
    assert bad.size == 0, [(hex(int(bits[i])), int(u.raw[i]), int(wu[i])) for i in bad[:5]]


def test_reduction_takes_the_operations_when_cycles_are_counted(monkeypatch):
    """Under a cycle count the PE operations run (they charge the cycles); else the words."""
    called = []
    words = trig._payne_hanek_words
    monkeypatch.setattr(trig, "_payne_hanek_words", lambda X: called.append(1) or words(X))
    x = ff.Float.from_float(np.array([100.0, -3.0], np.float32))
    with ff.engine("fast"):
        with ff.count_cycles() as c:
            counted = trig.sin(x)
        assert c.cycles > 0 and not called
        from mathlib.word_level import operations_only
        with operations_only():
            assert trig.sin(x).bits.tolist() == counted.bits.tolist() and not called
        assert trig.sin(x).bits.tolist() == counted.bits.tolist() and called

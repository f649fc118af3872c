"""The fast engine's carrier paths (fixedfloat/float_carrier.py: an operation in numpy
float32 / float64, then one rounding, with an exact residual where one is needed) against
the exact references of fixedfloat/reference (Python integers and Fractions, independent of
the engines): every plan ("f32", "f32/ro", "f32/adjust", "f32/hw", "f64", "f64/ro",
"f64/adjust", "f64/hw"; the directed modes also with the FPU's rounding turned off), all eight
rounding modes, with and without flush-to-zero, on TestFloat-style boundary pairs
(fixedfloat.verify.cases) and seeded random operands -- the boundary patterns are where the
lanes the carrier hands back to the integer path (infinities, NaNs, zeros, subnormals,
overflow) come from, and ``test_boundary_cases_exercise_the_handed_back_lanes`` checks that
they do.  Comparisons and conversions (between formats, to and from Fixed) likewise.
"""
from fractions import Fraction

import numpy as np
import pytest

from fixedfloat import FixedFormat, Fixed, Float, float_carrier as C, float_fast as F
from fixedfloat import fpu_rounding
from fixedfloat.float_format import BFLOAT16, FLOAT16, FLOAT32, FLOAT64, FloatFormat
from fixedfloat.floating import flush_to_zero
from fixedfloat.reference import float_ftz as Z
from fixedfloat.reference import float_int as I
from fixedfloat.reference import float_rational as Q
from fixedfloat.rounding import ROUNDING_MODES, Stochastic, rounding
from fixedfloat.verify.cases import boundary, random_bits

from .test_convert import ref_to_fixed
from .test_odd_stochastic import numbers

U64 = np.uint64
OPS = ["add", "sub", "mul", "div", "sqrt"]
INT_MODES = ["down", "up", "zero", "half_up", "half_even", "half_away"]
# every plan: f32 (binary16, bfloat16, tiny formats), f32/ro (TwoSum in float32), f32/adjust
# (binary32), f64 and f64/ro (binary32 "stochastic", p <= 26), f64/ro with Dekker products
# (p > 26), f64/adjust (binary64 and float<10,52>); formats with the carrier's exponent range
# (bfloat16, binary32, float<11,10>)
FORMATS = [FLOAT16, BFLOAT16, FLOAT32, FLOAT64, FloatFormat(4, 3), FloatFormat(5, 2),
           FloatFormat(3, 4), FloatFormat(2, 3), FloatFormat(6, 17), FloatFormat(9, 24),
           FloatFormat(11, 10), FloatFormat(11, 30), FloatFormat(8, 30), FloatFormat(10, 52)]
SEED, SEQ = 11, 4


def _bound(mode):
    return Stochastic(SEED, SEQ) if mode == "stochastic" else mode


def _randoms(mode, n):
    return numbers(SEED, SEQ, n) if mode == "stochastic" else [None] * n


def operands(fmt, n, seed):
    """Boundary pairs (a sample of all pairs) and seeded random operands."""
    rng = np.random.default_rng(seed)
    c = boundary(fmt)
    pick = rng.integers(0, len(c), (2, n))
    a = np.concatenate([c[pick[0]], random_bits(rng, fmt, n)])
    b = np.concatenate([c[pick[1]], random_bits(rng, fmt, n)])
    return a.astype(fmt.bits_dtype), b.astype(fmt.bits_dtype)


def reference(op, a, b, fmt, mode, ftz):
    """Reference results (ints or "nan"): float_int for its six modes, Fractions for "odd"
    and "stochastic" (with the lanes' documented random numbers); float_ftz under ftz."""
    ref = I if mode in INT_MODES else Q
    f = ref.Fmt(fmt.exp_bits, fmt.man_bits)
    out = []
    for x, y, u in zip(a.tolist(), [None] * len(a) if b is None else b.tolist(),
                       _randoms(mode, len(a))):
        if ftz:
            if u is None:
                out.append(Z.op(ref, op, x, y, fmt.exp_bits, fmt.man_bits, mode))
            else:
                out.append(Z.op(_Seeded(u), op, x, y, fmt.exp_bits, fmt.man_bits, mode))
        else:
            out.append(ref.op(op, x, y, f, mode) if u is None else ref.op(op, x, y, f, mode, u))
    return out


class _Seeded:
    """float_rational with one lane's random number bound (for float_ftz)."""

    def __init__(self, u):
        self.u, self.Fmt = u, Q.Fmt

    def op(self, name, a, b, f, mode):
        return Q.op(name, a, b, f, mode, self.u)


def _agree(got, refs, fmt, what):
    got = np.asarray(got).astype(U64)
    isnan = np.array([r == "nan" for r in refs])
    want = np.array([0 if r == "nan" else r for r in refs], dtype=U64)
    got_nan = (got & U64(fmt.sign_bit - 1)) > U64(fmt.inf_bits)
    bad = np.flatnonzero(np.where(isnan, ~got_nan, got != want))
    assert bad.size == 0, (what, [(int(i), hex(int(got[i])), refs[i]) for i in bad[:5]])


def _run(op, a, b, fmt, mode, ftz):
    m = _bound(mode)
    if op == "sqrt":
        return F.sqrt(a, fmt, m, ftz)
    return F._binary(op, a, b, fmt, m, ftz, None)


# the directed modes twice: rounded by the FPU (plan "hw") and, as where it cannot, by the
# exact residuals
MODE_RUNS = [(m, True) for m in ROUNDING_MODES] + [(m, False) for m in fpu_rounding.MODES]


@pytest.mark.parametrize("ftz", [False, True], ids=["ieee", "ftz"])
@pytest.mark.parametrize("mode,fpu", MODE_RUNS, ids=lambda v: v if isinstance(v, str) else
                         ("" if v else "no-fpu"))
@pytest.mark.parametrize("fmt", FORMATS, ids=lambda f: f.name)
def test_carrier_paths_vs_references(fmt, mode, fpu, ftz, monkeypatch):
    if not fpu:
        monkeypatch.setenv("FIXEDFLOAT_NO_FPU_ROUNDING", "1")
    n = 200 if mode in INT_MODES else 50
    a, b = operands(fmt, n, fmt.width * 100 + fmt.exp_bits * 10 + ROUNDING_MODES.index(mode))
    for op in OPS:
        y = None if op == "sqrt" else b
        got = _run(op, a, y, fmt, mode, ftz)
        _agree(got, reference(op, a, y, fmt, mode, ftz), fmt,
               (op, mode, ftz, F.path_for(op, fmt, mode, ftz)))


def test_every_plan_is_tested(monkeypatch):
    def seen():
        return {F.path_for(op, fmt, mode) for fmt in FORMATS for op in OPS for mode in ROUNDING_MODES}
    if fpu_rounding.available():
        assert {"f32", "f32/ro", "f32/adjust", "f32/hw", "f64", "f64/ro", "f64/adjust",
                "f64/hw"} <= seen()
    monkeypatch.setenv("FIXEDFLOAT_NO_FPU_ROUNDING", "1")
    assert {"f32", "f32/ro", "f32/adjust", "f64", "f64/ro", "f64/adjust"} <= seen()


@pytest.mark.parametrize("fmt", [FloatFormat(2, 3), FloatFormat(3, 2)], ids=lambda f: f.name)
def test_all_pairs_of_six_bit_formats(fmt):
    """Every operand pair, every mode (odd / stochastic on every third pair), both ftz."""
    enc = np.arange(1 << fmt.width, dtype=np.uint32)
    a, b = np.repeat(enc, len(enc)), np.tile(enc, len(enc))
    for mode in ROUNDING_MODES:
        sl = slice(None) if mode in INT_MODES else slice(None, None, 3)
        for ftz in (False, True):
            for op in OPS:
                x, y = a[sl], None if op == "sqrt" else b[sl]
                if op == "sqrt":
                    x = enc
                _agree(_run(op, x, y, fmt, mode, ftz), reference(op, x, y, fmt, mode, ftz), fmt,
                       (op, mode, ftz))


@pytest.mark.parametrize("fmt", [FLOAT16, BFLOAT16, FloatFormat(11, 10)], ids=lambda f: f.name)
@pytest.mark.parametrize("op", ["add", "mul", "div", "sqrt"])
def test_boundary_cases_exercise_the_handed_back_lanes(fmt, op):
    """The boundary patterns make the carrier hand lanes back (so the tests above check the
    integer path's part of the result too), and random normal operands mostly do not."""
    c = boundary(fmt).astype(fmt.bits_dtype)
    a, b = np.repeat(c, len(c)), np.tile(c, len(c))
    for mode in ("half_even", "zero"):
        P = C.plan(op, fmt, mode)
        _, idx = C.sqrt(a, fmt, mode, False, P) if op == "sqrt" else \
            C.binary(op, a, b, fmt, mode, False, P)
        assert 0 < idx.size < len(a)
    x = Float.from_float(np.random.default_rng(1).random(5000) + 0.5, fmt).bits
    P = C.plan(op, fmt, "zero")
    _, idx = C.sqrt(x, fmt, "zero", False, P) if op == "sqrt" else \
        C.binary(op, x, x[::-1].copy(), fmt, "zero", False, P)
    assert idx.size == 0


# -- comparisons -----------------------------------------------------------------------------
def _ref_cmp(x, y, fmt, op, ftz):
    f = Q.Fmt(fmt.exp_bits, fmt.man_bits)

    def val(bits):
        v, s = Q.value(bits, f)
        if ftz and not isinstance(v, str) and v != 0 and abs(v) < Fraction(2) ** fmt.emin:
            v = Fraction(0)
        return {"inf": Fraction(2) ** 5000, "-inf": -Fraction(2) ** 5000}.get(v, v) \
            if isinstance(v, str) else v

    u, w = val(x), val(y)
    if u == "nan" or w == "nan":
        return op == "ne"
    return {"lt": u < w, "le": u <= w, "gt": u > w, "ge": u >= w, "eq": u == w, "ne": u != w}[op]


@pytest.mark.parametrize("fmt", [FLOAT16, BFLOAT16, FloatFormat(4, 3), FloatFormat(11, 30),
                                 FloatFormat(9, 24)], ids=lambda f: f.name)
def test_compare_vs_fraction(fmt):
    a, b = operands(fmt, 600, 3 + fmt.width)
    m, sign, inf = fmt.man_bits, fmt.sign_bit, fmt.inf_bits
    special = np.array([0, 1, 2, (1 << m) - 1, 1 << m, (1 << m) + 1, inf, inf | 1,
                        inf | fmt.quiet_bit, fmt.max_bits], fmt.bits_dtype)
    special = np.concatenate([special, special | fmt.bits_dtype(sign)])
    sa, sb = (v.ravel() for v in np.meshgrid(special, special))           # every pair of them
    a, b = np.concatenate([a, a[:200], sa]), np.concatenate([b, a[:200], sb])   # equal pairs too
    for ftz in (False, True):
        fa, fb = Float.from_bits(a, fmt), Float.from_bits(b, fmt)
        for op, fn in (("lt", fa.__lt__), ("le", fa.__le__), ("gt", fa.__gt__),
                       ("ge", fa.__ge__), ("eq", fa.__eq__), ("ne", fa.__ne__)):
            with flush_to_zero(ftz):
                got = fn(fb)
            want = [_ref_cmp(x, y, fmt, op, ftz) for x, y in zip(a.tolist(), b.tolist())]
            assert got.tolist() == want, (op, ftz)


# -- conversions between formats -------------------------------------------------------------
CONVERT = [FLOAT16, BFLOAT16, FLOAT32, FLOAT64, FloatFormat(4, 3), FloatFormat(11, 30)]


def _ref_convert(bits, src, dst, mode, ftz, u):
    """Fractions: the exact value (subnormals flushed under ftz) rounded once; under ftz in a
    format with two more exponent bits, then narrowed (``float_ftz``'s rule)."""
    v, s = Q.value(bits, Q.Fmt(src.exp_bits, src.man_bits))
    if v == "nan":
        return "nan"
    if isinstance(v, str):
        return (s << (dst.width - 1)) | dst.inf_bits
    if ftz and v != 0 and abs(v) < Fraction(2) ** src.emin:
        v = Fraction(0)
    if v == 0:
        return s << (dst.width - 1)
    if not ftz:
        return Q.encode(v, Q.Fmt(dst.exp_bits, dst.man_bits), mode, s, u)
    wide = Q.encode(v, Q.Fmt(dst.exp_bits + 2, dst.man_bits), mode, s, u)
    return Z._narrow(wide, dst.exp_bits, dst.man_bits, mode)


@pytest.mark.parametrize("mode", ROUNDING_MODES)
@pytest.mark.parametrize("src", CONVERT, ids=lambda f: f.name)
def test_convert_vs_fraction(src, mode):
    a, _ = operands(src, 60, 40 + src.width)
    u = _randoms(mode, len(a))
    for dst in CONVERT:
        for ftz in (False, True):
            got = F.convert(a, src, dst, _bound(mode), ftz)
            _agree(got, [_ref_convert(x, src, dst, mode, ftz, r) for x, r in zip(a.tolist(), u)],
                   dst, (src.name, dst.name, mode, ftz))


# -- Fixed <-> Float -------------------------------------------------------------------------
FIXED = [FixedFormat(16, 8), FixedFormat(64, 32), FixedFormat(12, -3, False), FixedFormat(40, 60)]
NARROW = [BFLOAT16, FloatFormat(4, 3), FloatFormat(5, 2), FloatFormat(11, 30), FloatFormat(9, 24)]


@pytest.mark.parametrize("fx", FIXED, ids=str)
@pytest.mark.parametrize("fmt", NARROW, ids=lambda f: f.name)
def test_to_fixed_vs_fraction(fmt, fx):
    a, _ = operands(fmt, 80, 7 + fmt.width + fx.size)
    x = Float.from_bits(a, fmt)
    for mode in INT_MODES + ["odd"]:
        for ov in ("wrap", "saturate"):
            got = x.to_fixed(fx, rounding=mode, overflow=ov).raw
            want = [ref_to_fixed(v, fmt, fx, mode, ov) for v in a.tolist()]
            assert [int(g) for g in got] == want, (mode, ov)


@pytest.mark.parametrize("fx", FIXED, ids=str)
@pytest.mark.parametrize("fmt", NARROW + [FLOAT16, FLOAT32], ids=lambda f: f.name)
def test_from_fixed_vs_fraction(fmt, fx):
    rng = np.random.default_rng(fx.size + 31 * fmt.width)
    raw = rng.integers(0, 1 << min(fx.size, 62), 150).astype(np.int64)
    if fx.signed:
        raw -= np.int64(1 << (min(fx.size, 62) - 1))
    raw[:4] = [fx.min_raw, fx.max_raw, 0, 1]
    if fx.size > 53:                            # values the float64 carrier cannot hold
        raw[4:8] = [fx.max_raw - 1, fx.min_raw + 3, (1 << 60) + 1, -(1 << 61) - 5]
    x = Fixed.from_raw(raw, fx)
    vals = x.to_fractions()
    for mode in ROUNDING_MODES:
        u = _randoms(mode, len(raw))
        for ftz in (False, True):
            with flush_to_zero(ftz):
                got = Float.from_fixed(x, fmt, rounding=mode, seed=SEED if mode == "stochastic"
                                       else None).bits
            want = []
            for v, r in zip(vals, numbers(SEED, 0, len(raw)) if mode == "stochastic" else u):
                if v == 0:
                    want.append(0)
                elif not ftz:
                    want.append(Q.encode(v, Q.Fmt(fmt.exp_bits, fmt.man_bits), mode, random=r))
                else:
                    w = Q.encode(v, Q.Fmt(fmt.exp_bits + 2, fmt.man_bits), mode, random=r)
                    want.append(Z._narrow(w, fmt.exp_bits, fmt.man_bits, mode))
            assert [int(g) for g in got] == want, (mode, ftz)


def test_from_float_every_mode_vs_fraction():
    """Float.from_float (float64 values, exact) in every format and mode."""
    v = np.concatenate([np.random.default_rng(2).standard_normal(300) * 10.0 ** np.arange(-10, 20, 0.1),
                        [0.0, -0.0, 1e-300, -1e300, 65504.0, 65520.0, 2.0 ** -24, 3 * 2.0 ** -26]])
    for fmt in [FLOAT16, BFLOAT16, FloatFormat(4, 3), FloatFormat(11, 30)]:
        for mode in ROUNDING_MODES:
            got = Float.from_float(v, fmt, rounding=mode,
                                   seed=SEED if mode == "stochastic" else None).bits
            u = numbers(SEED, 0, len(v)) if mode == "stochastic" else [None] * len(v)
            want = [Q.encode(Fraction(x), Q.Fmt(fmt.exp_bits, fmt.man_bits), mode,
                             1 if np.signbit(x) else 0, r) for x, r in zip(v.tolist(), u)]
            assert [int(g) for g in got] == want, (fmt.name, mode)


def test_seeded_block_gives_the_carrier_the_lanes_numbers():
    """A "stochastic" op on 3 * CHUNK + 5 lanes (several chunks, lanes handed back in each)
    equals the integer path lane for lane."""
    n = 3 * C.CHUNK["f32"] + 5
    rng = np.random.default_rng(9)
    a, b = random_bits(rng, FLOAT16, n).astype(np.uint32), random_bits(rng, FLOAT16, n).astype(np.uint32)
    for op in ("add", "mul", "div"):
        m = Stochastic(3, 1)
        got = F._binary(op, a, b, FLOAT16, m, False, None)
        want = F._binary(op, a, b, FLOAT16, m, False, "int")
        assert np.array_equal(got.astype(U64), want), op
    with rounding("stochastic", seed=3):
        fa, fb = Float.from_bits(a, FLOAT16), Float.from_bits(b, FLOAT16)
        s = fa + fb
    assert np.array_equal(s.bits.astype(U64), F._binary("add", a, b, FLOAT16, Stochastic(3, 0),
                                                        False, "int"))


@pytest.mark.parametrize("fmt", [FLOAT32, BFLOAT16], ids=lambda f: f.name)
@pytest.mark.parametrize("mode", ["down", "up", "zero"])
def test_directed_results_just_below_2_emin_are_flushed(fmt, mode):
    """0.25 * (2 - 2^-m) 2^(emin+1) = 2^emin - 2^(emin-m-1): below 2^emin with an unbounded
    exponent (flushed), but the carrier's own subnormal rounding away from zero gives 2^emin
    itself (the FPU-rounded plan must hand it back)."""
    quarter = int(np.array(0.25, np.float32).view(np.uint32)) >> (32 - fmt.width)
    just = (fmt.emin + 1 + fmt.bias) << fmt.man_bits | ((1 << fmt.man_bits) - 1)
    a = np.array([quarter, quarter | fmt.sign_bit, quarter, quarter | fmt.sign_bit], fmt.bits_dtype)
    b = np.array([just, just, just | fmt.sign_bit, just | fmt.sign_bit], fmt.bits_dtype)
    got = _run("mul", a, b, fmt, mode, True)
    _agree(got, reference("mul", a, b, fmt, mode, True), fmt, ("mul", mode, "ftz"))
    assert all(int(g) & (fmt.sign_bit - 1) == 0 for g in got)          # all flushed


@pytest.mark.parametrize("mode", ["half_up", "half_away"])
def test_ties_next_to_a_power_of_two_and_exact_products_at_the_floor(mode):
    """binary64 on its own carrier ("f64/adjust"): a tie just inside a power of two is a
    quarter of its ulp from it (-1 + 2^-54 lies half-way to 1 - 2^-53), and an exact
    product at the half-ulp floor (2^-1022 * -2^53) has no tie at all.  Found by
    ``python -m fixedfloat.verify ops --format binary64 --modes half_up --against int``."""
    pairs = [(0x3C90000000000000, 0xBFF0000000000000), (0x3FE0000000000000, 0xC340000000000000),
             (0xBC98000000000000, 0xBFDFFFFFFFFFFFFE), (0xBFDFFFFFFFFFFFFF, 0xBFE0000000000000),
             (0xBC90000000000000, 0x3FF0000000000000), (0x3C98000000000000, 0x3FDFFFFFFFFFFFFE)]
    a = np.array([p[0] for p in pairs], np.uint64)
    b = np.array([p[1] for p in pairs], np.uint64)
    for op in ("add", "sub"):
        _agree(_run(op, a, b, FLOAT64, mode, False), reference(op, a, b, FLOAT64, mode, False),
               FLOAT64, (op, mode))
    a = np.array([0x0010000000000000, 0x0008000000000000, 0x4340000000000000], np.uint64)
    b = np.array([0xC340000000000000, 0xC350000000000000, 0x8010000000000000], np.uint64)
    for ftz in (False, True):
        _agree(_run("mul", a, b, FLOAT64, mode, ftz), reference("mul", a, b, FLOAT64, mode, ftz),
               FLOAT64, ("mul", mode, ftz))

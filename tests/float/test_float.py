"""Float tests: binary32 vs numpy, microcode vs fast, other modes/formats vs
the rational reference, cycles, bad input."""
import numpy as np
import pytest

from fixedfloat import cycles
from fixedfloat.engine import engine as _engine
from fixedfloat import float_fast as F, float_microcode as M
from fixedfloat.float_format import FloatFormat, FLOAT16, BFLOAT16, FLOAT32, FLOAT64
from fixedfloat.floating import Float, sqrt, minimum, maximum, floor, ceil, trunc, rint
from fixedfloat.rounding import rounding

from fixedfloat.reference import float_int as I
from fixedfloat.reference import float_rational as R

U64 = np.uint64
OPS = ["add", "sub", "mul", "div"]
MODES = ["half_even", "down", "up", "zero", "half_away", "half_up"]


def boundary32():
    exps = [0, 1, 2, 103, 125, 126, 127, 128, 129, 150, 151, 253, 254, 255]
    sigs = {0, 1, 2, (1 << 23) - 1, (1 << 23) - 2, 1 << 22}
    sigs |= {1 << k for k in range(0, 23, 3)}
    sigs |= {((1 << 23) - 1) ^ ((1 << k) - 1) for k in range(1, 23, 4)}
    sigs |= {(1 << k) - 1 for k in range(1, 23, 4)}
    out = [(s << 31) | (e << 23) | g for s in (0, 1) for e in exps for g in sigs]
    return np.array(sorted(set(out)), dtype=U64)


def rand32(rng, n):
    b = rng.integers(0, 2 ** 32, n, dtype=np.uint64)
    close = (b & U64(0x807FFFFF)) | (rng.integers(110, 140, n).astype(U64) << U64(23))
    tiny = (b & U64(0x807FFFFF)) | (rng.integers(0, 30, n).astype(U64) << U64(23))
    huge = (b & U64(0x807FFFFF)) | (rng.integers(225, 256, n).astype(U64) << U64(23))
    k = rng.integers(0, 4, n)
    return np.choose(k, [b, close, tiny, huge]).astype(U64)


def np32(op, a, b):
    x = a.astype(np.uint32).view(np.float32)
    with np.errstate(all="ignore"):
        if op == "sqrt":
            r = np.sqrt(x)
        else:
            r = {"add": np.add, "sub": np.subtract, "mul": np.multiply, "div": np.divide}[op](
                x, b.astype(np.uint32).view(np.float32))
    return r.view(np.uint32).astype(U64)


@pytest.mark.parametrize("op", OPS)
def test_binary32_boundary_pairs_int_path_vs_numpy(op):
    c = boundary32()
    a, b = np.repeat(c, len(c)), np.tile(c, len(c))
    assert np.array_equal(F._binary(op, a, b, FLOAT32, "half_even", False, "int"), np32(op, a, b))
    fa, fb = Float.from_bits(a, FLOAT32), Float.from_bits(b, FLOAT32)
    got = {"add": fa + fb, "sub": fa - fb, "mul": fa * fb, "div": fa / fb}[op]
    assert np.array_equal(got.bits.astype(U64), np32(op, a, b))


@pytest.mark.parametrize("op", OPS)
def test_binary32_random_1e6(op):
    rng = np.random.default_rng(7)
    a, b = rand32(rng, 10 ** 6), rand32(rng, 10 ** 6)
    fa, fb = Float.from_bits(a, FLOAT32), Float.from_bits(b, FLOAT32)
    r = {"add": fa + fb, "sub": fa - fb, "mul": fa * fb, "div": fa / fb}[op]
    assert np.array_equal(r.bits.astype(U64), np32(op, a, b))
    # the exact integer path (the library's own arithmetic, which the public
    # operators replace by the CPU's) agrees with the hardware on all 1e6
    want = np32(op, a, b)
    for i in range(0, len(a), 1 << 17):
        sl = slice(i, i + (1 << 17))
        assert np.array_equal(F._binary(op, a[sl], b[sl], FLOAT32, "half_even", False, "int"), want[sl])


def test_sqrt_two_binades_and_subnormals_int_path():
    sig = np.arange(1 << 23, dtype=U64)
    a = np.concatenate([(U64(127) << U64(23)) | sig, (U64(128) << U64(23)) | sig, sig])
    for i in range(0, len(a), 1 << 20):      # chunks: cache-sized temporaries
        c = a[i:i + (1 << 20)]
        assert np.array_equal(F.sqrt(c, FLOAT32, "half_even", path="int"), np32("sqrt", c, None))


@pytest.mark.parametrize("op", OPS + ["sqrt"])
def test_microcode_matches_fast_1e5(op):
    rng = np.random.default_rng(11)
    n = 100000
    a, b = rand32(rng, n), rand32(rng, n)
    c = boundary32()
    a[:len(c) ** 2 // 50], b[:len(c) ** 2 // 50] = np.repeat(c, len(c))[::50][:len(c) ** 2 // 50], \
        np.tile(c, len(c))[::50][:len(c) ** 2 // 50]
    if op == "sqrt":
        assert np.array_equal(M.sqrt(a, FLOAT32, "half_even"), F.sqrt(a, FLOAT32, "half_even"))
    else:
        assert np.array_equal(getattr(M, op)(a, b, FLOAT32, "half_even"),
                              getattr(F, op)(a, b, FLOAT32, "half_even"))


FORMATS = [FLOAT16, BFLOAT16, FloatFormat(4, 3), FLOAT64]


def _rand_fmt(rng, fmt, n):
    w = fmt.width
    hi = min(w, 62)
    b = rng.integers(0, 1 << hi, n, dtype=np.uint64)
    if w > 62:
        b = b | (rng.integers(0, 4, n, dtype=np.uint64) << U64(62))
    e = rng.integers(max(fmt.bias - 6, 0), min(fmt.bias + 6, fmt.exp_mask) + 1, n).astype(U64)
    close = (b & U64(fmt.sign_bit | ((1 << fmt.man_bits) - 1))) | (e << U64(fmt.man_bits))
    return np.where(rng.random(n) < 0.5, b, close).astype(U64)


def _check_vs_reference(fmt, mode, n, ref, seed_extra=0):
    """The fast engine against an independent reference on ``n`` random
    operand pairs per op (half uniform bits, half exponents near 1)."""
    rng = np.random.default_rng((fmt.exp_bits * 1000 + fmt.man_bits * 10 + MODES.index(mode)
                                 + seed_extra) % 2 ** 32)
    f = ref.Fmt(fmt.exp_bits, fmt.man_bits)
    a, b = _rand_fmt(rng, fmt, n), _rand_fmt(rng, fmt, n)
    al, bl = a.tolist(), b.tolist()
    for op in OPS + ["sqrt"]:
        got = F.sqrt(a, fmt, mode) if op == "sqrt" else getattr(F, op)(a, b, fmt, mode)
        refs = [ref.op(op, x, None if op == "sqrt" else y, f, mode) for x, y in zip(al, bl)]
        isnan = np.array([r == "nan" for r in refs])
        want = np.array([0 if r == "nan" else r for r in refs], dtype=np.uint64)
        got_nan = (got & U64(fmt.sign_bit - 1)) > U64(fmt.inf_bits)
        bad = np.flatnonzero(np.where(isnan, ~got_nan, got != want))
        assert bad.size == 0, [(op, mode, hex(a[i]), hex(b[i]), hex(got[i]), refs[i]) for i in bad[:5]]


@pytest.mark.parametrize("fmt", FORMATS, ids=lambda f: f.name)
@pytest.mark.parametrize("mode", MODES)
def test_fast_vs_int_reference_1e4(fmt, mode):
    """>= 1e4 cases per op, mode and format against fixedfloat/reference/float_int.py."""
    _check_vs_reference(fmt, mode, 10000, I)


@pytest.mark.parametrize("fmt", FORMATS, ids=lambda f: f.name)
@pytest.mark.parametrize("mode", MODES)
def test_fast_vs_fraction_reference(fmt, mode):
    """A subset against the Fraction reference itself (the one that states the
    IEEE rules most plainly)."""
    _check_vs_reference(fmt, mode, 400, R, seed_extra=1)


# The long version (2e5 cases per format, op and mode against the integer reference, 2e4
# against the Fraction one) is a campaign of `make exhaustive` (python -m fixedfloat.verify ops
# --format "binary16,bfloat16,float<4,3>,binary64" --modes all --cases 200000 --against int).


@pytest.mark.parametrize("fmt", FORMATS + [FLOAT32], ids=lambda f: f.name)
def test_int_reference_matches_fraction_reference(fmt):
    rng = np.random.default_rng(21 + fmt.width)
    fi, fr = I.Fmt(fmt.exp_bits, fmt.man_bits), R.Fmt(fmt.exp_bits, fmt.man_bits)
    a, b = _rand_fmt(rng, fmt, 300).tolist(), _rand_fmt(rng, fmt, 300).tolist()
    for mode in MODES:
        for op in OPS + ["sqrt"]:
            for x, y in zip(a, b):
                y = None if op == "sqrt" else y
                assert I.op(op, x, y, fi, mode) == R.op(op, x, y, fr, mode), (op, mode, hex(x), y)


@pytest.mark.parametrize("fmt", FORMATS, ids=lambda f: f.name)
@pytest.mark.parametrize("mode", ["half_even", "down", "up", "zero", "half_away"])
def test_microcode_vs_fast_other_formats(fmt, mode):
    rng = np.random.default_rng(5)
    n = 4000
    a, b = _rand_fmt(rng, fmt, n), _rand_fmt(rng, fmt, n)
    for ftz in (False, True):
        for op in OPS:
            assert np.array_equal(getattr(M, op)(a, b, fmt, mode, ftz), getattr(F, op)(a, b, fmt, mode, ftz)), (op, ftz)
        assert np.array_equal(M.sqrt(a, fmt, mode, ftz), F.sqrt(a, fmt, mode, ftz))


def test_cycles_identical_engines_and_data():
    rng = np.random.default_rng(3)
    a = Float.from_bits(rand32(rng, 512), FLOAT32)
    b = Float.from_bits(rand32(rng, 512), FLOAT32)
    u = Float.from_float(np.ones(512), FLOAT32)
    for fn in (lambda x, y: x + y, lambda x, y: x * y, lambda x, y: x / y, lambda x, y: sqrt(x),
               lambda x, y: x < y, lambda x, y: floor(x), lambda x, y: minimum(x, y)):
        counts = []
        for e in ("fast", "microcode"):
            for (x, y) in ((a, b), (u, u)):
                with _engine(e), cycles.count_cycles() as c:
                    r = fn(x, y)
                counts.append(c.cycles)
        assert len(set(counts)) == 1, counts


def test_engines_same_bits_misc():
    rng = np.random.default_rng(9)
    a = Float.from_bits(rand32(rng, 3000), FLOAT32)
    b = Float.from_bits(rand32(rng, 3000), FLOAT32)
    for fn in (lambda: floor(a), lambda: ceil(a), lambda: trunc(a), lambda: rint(a),
               lambda: minimum(a, b), lambda: maximum(a, b), lambda: -a, lambda: abs(a),
               lambda: a.to_format(FLOAT16), lambda: a.to_format(FLOAT64), lambda: a % b):
        with _engine("fast"):
            x = fn()
        with _engine("microcode"):
            y = fn()
        assert np.array_equal(x.bits, y.bits)
    for op in ("lt", "le", "gt", "ge", "eq", "ne"):
        with _engine("microcode"):
            y = a._cmp(b, op)
        x = a._cmp(b, op)
        assert np.array_equal(x, y)


def test_numpy_semantics_misc():
    x = np.array([-2.5, -1.5, -0.5, 0.5, 1.5, 2.7, -0.0, 1e30, np.inf], np.float32)
    f = Float.from_float(x)
    assert np.array_equal(floor(f).to_numpy(), np.floor(x))
    assert np.array_equal(ceil(f).bits, np.ceil(x).view(np.uint32))
    assert np.array_equal(rint(f).bits, np.rint(x).view(np.uint32))
    assert np.array_equal(trunc(f).bits, np.trunc(x).view(np.uint32))
    y = np.array([1, np.nan, -0.0, 3, np.nan, 0.0, 5, 6, 7], np.float32)
    g = Float.from_float(y)
    assert np.array_equal(minimum(f, g).to_numpy(), np.fmin(x, y), equal_nan=True)
    assert np.array_equal((f < g), x < y)
    assert np.array_equal((f != g), x != y)
    assert (f + 1.0).fmt == FLOAT32


def test_bad_input():
    with pytest.raises(ValueError, match="exp_bits"):
        FloatFormat(12, 3)
    with pytest.raises(ValueError, match="man_bits"):
        FloatFormat(8, 0)
    with pytest.raises(ValueError, match="out of range"):
        Float.from_bits(np.array([1 << 16]), FLOAT16)
    with pytest.raises(TypeError, match="to_format"):
        Float.from_float([1.0], FLOAT32) + Float.from_float([1.0], FLOAT16)


def test_from_float_binary32_hardware_path_matches_int_path():
    rng = np.random.default_rng(31)
    b = rng.integers(0, 2 ** 64, 300000, dtype=np.uint64)
    e = rng.integers(1023 - 160, 1023 + 140, 300000).astype(U64)
    b = np.where(rng.random(300000) < 0.7, (b & U64(0x800FFFFFFFFFFFFF)) | (e << U64(52)), b)
    x = b.view(np.float64)
    got = Float.from_float(x, FLOAT32).bits
    assert got.dtype == np.uint32
    assert np.array_equal(got.astype(U64), F.from_float64(x, FLOAT32, "half_even"))


@pytest.mark.parametrize("fmt", [FLOAT32, FLOAT64, FLOAT16], ids=lambda f: f.name)
def test_broadcasting_and_shapes_both_engines(fmt):
    rng = np.random.default_rng(4)
    a = Float.from_float(rng.normal(size=(3, 1)), fmt)
    b = Float.from_float(rng.normal(size=(4,)), fmt)
    s = Float.from_float(np.float64(0.375), fmt)
    outs = []
    for e in ("fast", "microcode"):
        with _engine(e):
            outs.append([a + b, b * a, a / s, s - b, sqrt(abs(a)), -b, a + 2.0])
    for x, y in zip(*outs):
        assert x.shape == y.shape and x.bits.dtype == fmt.bits_dtype == y.bits.dtype
        assert np.array_equal(x.bits, y.bits)
    assert outs[0][0].shape == (3, 4) and outs[0][2].shape == (3, 1)
    want = a.to_numpy().astype(np.float64) + b.to_numpy()
    if fmt == FLOAT64:
        assert np.array_equal(outs[0][0].to_numpy(), want)


@pytest.mark.parametrize("fmt", [FLOAT32, FLOAT64], ids=lambda f: f.name)
def test_native_compare_and_rint_match_integer_paths(fmt):
    """The fast engine's CPU shortcuts for comparisons and floor/ceil/trunc/rint
    against the integer implementations (boundary values and random bits)."""
    from fixedfloat import floating as FL
    rng = np.random.default_rng(8)
    if fmt == FLOAT32:
        c = boundary32()
        a = np.concatenate([np.repeat(c, len(c)), rand32(rng, 200000)])
        b = np.concatenate([np.tile(c, len(c)), rand32(rng, 200000)])
    else:
        a, b = _rand_fmt(rng, fmt, 200000), _rand_fmt(rng, fmt, 200000)
        a[:6] = [0, fmt.sign_bit, fmt.inf_bits, fmt.inf_bits + 1, fmt.default_nan, 1]
        b[:6] = [fmt.sign_bit, 0, fmt.inf_bits, 5, 7, fmt.inf_bits]
    fa, fb = Float.from_bits(a, fmt), Float.from_bits(b, fmt)
    for op in ("lt", "le", "gt", "ge", "eq", "ne"):
        assert np.array_equal(fa._cmp(fb, op), FL._fast_compare(a, b, fmt, op, False)), op
    for fn, mode in ((floor, "down"), (ceil, "up"), (trunc, "zero"), (rint, "half_even")):
        assert np.array_equal(fn(fa).bits.astype(U64), FL._fast_rint(a, fmt, mode, False)), mode


@pytest.mark.parametrize("fmt", [FLOAT32, FLOAT64], ids=lambda f: f.name)
def test_native_minmax_matches_integer_path(fmt):
    from fixedfloat import floating as FL
    rng = np.random.default_rng(12)
    specials = np.array([0, fmt.sign_bit, fmt.inf_bits, fmt.sign_bit | fmt.inf_bits, fmt.inf_bits + 1,
                         fmt.default_nan, fmt.inf_bits | fmt.quiet_bit | 3, 1, fmt.sign_bit | 1], U64)
    a = np.concatenate([np.repeat(specials, len(specials)), _rand_fmt(rng, fmt, 100000)])
    b = np.concatenate([np.tile(specials, len(specials)), _rand_fmt(rng, fmt, 100000)])
    b[-50000:] = np.where(rng.random(50000) < 0.5, a[-50000:] ^ U64(fmt.sign_bit), b[-50000:])
    fa, fb = Float.from_bits(a, fmt), Float.from_bits(b, fmt)
    for fn, op in ((minimum, "min"), (maximum, "max")):
        assert np.array_equal(fn(fa, fb).bits.astype(U64), FL._fast_minmax(a, b, fmt, op, False)), op
        with _engine("microcode"):
            mc = fn(fa[:3000], fb[:3000]).bits
        assert np.array_equal(mc, fn(fa[:3000], fb[:3000]).bits), op


def test_native_binary32_binary64_conversions_match_integer_path():
    rng = np.random.default_rng(13)
    a32 = np.concatenate([boundary32(), rand32(rng, 100000)])
    a64 = _rand_fmt(rng, FLOAT64, 100000)
    a64[:4] = [FLOAT64.inf_bits + 1, FLOAT64.default_nan, 1, FLOAT64.sign_bit | 1]
    for bits, src, dst in ((a32, FLOAT32, FLOAT64), (a64, FLOAT64, FLOAT32), (a32, FLOAT32, FLOAT32)):
        for mode in ("half_even", "zero"):
            got = Float.from_bits(bits, src).to_format(dst, rounding=mode).bits.astype(U64)
            assert np.array_equal(got, F.convert(bits, src, dst, mode)), (src, dst, mode)


@pytest.mark.parametrize("fmt", [FLOAT32, FLOAT64], ids=lambda f: f.name)
def test_cpu_nan_rule_that_native_paths_rely_on(fmt):
    """x86 SSE: the first NaN operand, quieted; invalid -> sign|inf|quiet bit."""
    snan_a = fmt.inf_bits | 5                              # signalling, payload 5
    qnan_b = fmt.sign_bit | fmt.inf_bits | fmt.quiet_bit | 9
    one = FLOAT64.bias << FLOAT64.man_bits if fmt == FLOAT64 else 127 << 23
    a = Float.from_bits(np.array([snan_a, one, qnan_b, fmt.inf_bits, 0], U64), fmt)
    b = Float.from_bits(np.array([qnan_b, snan_a, snan_a, fmt.sign_bit | fmt.inf_bits, 0], U64), fmt)
    q = fmt.quiet_bit
    want_add = [snan_a | q, snan_a | q, qnan_b, fmt.default_nan, 0]
    assert [int(v) for v in (a + b).bits] == want_add
    assert fmt.default_nan == fmt.sign_bit | fmt.inf_bits | q
    assert int((b[4:] / a[4:]).bits[0]) == fmt.default_nan          # 0/0
    assert int(sqrt(Float.from_float(np.array([-1.0]), fmt)).bits[0]) == fmt.default_nan


def test_bitlen_exact_at_float64_rounding_edges():
    rng = np.random.default_rng(0)
    k = np.arange(63)
    x = np.concatenate([rng.integers(0, 2 ** 62, 10000), 1 << k, (1 << k) - 1,
                        (1 << k[1:]) + 1, [0, 2 ** 63 - 1]]).astype(np.int64)
    assert F._bitlen(x).tolist() == [int(v).bit_length() for v in x]


@pytest.mark.parametrize("e,m", [(2, 1), (2, 3), (3, 4), (3, 2), (4, 3), (5, 2)])
@pytest.mark.parametrize("ftz", [False, True], ids=["ieee", "ftz"])
def test_rint_every_encoding_of_small_formats(e, m, ftz):
    """rint in every mode, both engines, every encoding, against the Fraction reference:
    round the exact value to an integer, encode it in the mode (an integer above the largest
    finite number -- float<2,3>'s is 3.75 -- overflows to inf).  Includes the formats too
    narrow to hold 2**(p-1), which the microcode rounds in a wider format."""
    from fixedfloat.floating import flush_to_zero
    fmt, rf = FloatFormat(e, m), R.Fmt(e, m)
    bits = np.arange(1 << fmt.width, dtype=U64)
    for mode in MODES:
        want = []
        for b in bits.tolist():
            v, s = R.value(b, rf)
            if v == "nan":
                want.append(b | fmt.quiet_bit)
            elif isinstance(v, str):
                want.append(b)
            else:
                if ftz and (b >> m) & fmt.exp_mask == 0:
                    v = 0
                want.append(R.encode(R.Fraction(R._rnd_int(v, mode)), rf, mode, s))
        for eng in ("fast", "microcode"):
            with _engine(eng), rounding(mode), flush_to_zero(ftz):
                got = rint(Float.from_bits(bits, fmt)).bits.tolist()
            bad = [(hex(b), hex(g), hex(w)) for b, g, w in zip(bits.tolist(), got, want) if g != w]
            assert not bad, (eng, mode, bad[:5])

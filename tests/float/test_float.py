"""Float tests: binary32 vs numpy, microcode vs fast, other modes/formats vs
the rational reference, cycles, bad input."""
import numpy as np
import pytest

from fixedfloat import cycles
from fixedfloat.engine import engine as _engine
from fixedfloat import float_fast as F, float_microcode as M
from fixedfloat.float_format import FloatFormat, FLOAT16, BFLOAT16, FLOAT32, FLOAT64
from fixedfloat.floating import Float, flush_to_zero, fsqrt, minimum, maximum, floor, ceil, trunc, rint
from fixedfloat.rounding import rounding

from . import rational_ref as R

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
    assert np.array_equal(getattr(Float.from_bits(a, FLOAT32) .__class__, "__add__") is not None, True)


@pytest.mark.parametrize("op", OPS)
def test_binary32_random_1e6(op):
    rng = np.random.default_rng(7)
    a, b = rand32(rng, 10 ** 6), rand32(rng, 10 ** 6)
    fa, fb = Float.from_bits(a, FLOAT32), Float.from_bits(b, FLOAT32)
    r = {"add": fa + fb, "sub": fa - fb, "mul": fa * fb, "div": fa / fb}[op]
    assert np.array_equal(r.bits.astype(U64), np32(op, a, b))
    # the exact integer path agrees with the hardware too (2e5 of them)
    assert np.array_equal(F._binary(op, a[:200000], b[:200000], FLOAT32, "half_even", False, "int"),
                          np32(op, a[:200000], b[:200000]))


def test_sqrt_two_binades_and_subnormals_int_path():
    sig = np.arange(1 << 23, dtype=U64)
    a = np.concatenate([(U64(127) << U64(23)) | sig, (U64(128) << U64(23)) | sig, sig])
    assert np.array_equal(F.sqrt(a, FLOAT32, "half_even", path="int"), np32("sqrt", a, None))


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


@pytest.mark.parametrize("fmt", FORMATS, ids=lambda f: f.name)
@pytest.mark.parametrize("mode", MODES)
def test_fast_vs_rational(fmt, mode):
    rng = np.random.default_rng(hash((fmt.exp_bits, fmt.man_bits, mode)) % 2 ** 32)
    n = 2500 if fmt != FLOAT64 else 600
    f = R.Fmt(fmt.exp_bits, fmt.man_bits)
    a, b = _rand_fmt(rng, fmt, n), _rand_fmt(rng, fmt, n)
    for op in OPS + ["sqrt"]:
        got = F.sqrt(a, fmt, mode) if op == "sqrt" else getattr(F, op)(a, b, fmt, mode)
        for i in range(n):
            ref = R.op(op, int(a[i]), None if op == "sqrt" else int(b[i]), f, mode)
            g = int(got[i])
            if ref == "nan":
                assert (g & (fmt.sign_bit - 1)) > fmt.inf_bits, (op, hex(a[i]), hex(b[i]))
            else:
                assert g == ref, (op, mode, hex(a[i]), hex(b[i]), hex(g), hex(ref))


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
    for fn in (lambda x, y: x + y, lambda x, y: x * y, lambda x, y: x / y, lambda x, y: fsqrt(x),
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

"""numpy interoperability of Float: np.asarray, ufuncs routed to the emulated ops
(binary32 values against numpy float32, nearest-even, x86 NaN rule; cycles equal to
the operator's on both engines), the TypeErrors for everything else, and the
one-name-per-operation ff functions on Float."""

import operator

import numpy as np
import pytest

import fixedfloat as ff
from fixedfloat import BFLOAT16, FLOAT16, FLOAT32, FLOAT64, Float

U32 = np.uint32
SPECIALS = [0x00000000, 0x80000000, 0x7F800000, 0xFF800000, 0x7FC00000, 0xFFC01234,
            0x7F800001, 0x00000001, 0x807FFFFF, 0x7F7FFFFF, 0x3F800000, 0xBF000000,
            0x3FC00000, 0xC0200000, 0x4B000001, 0xCAFFFFFF]


def sample32(n, seed):
    """n binary32 encodings: uniform over the bit patterns, then the specials."""
    rng = np.random.default_rng(seed)
    return np.concatenate([rng.integers(0, 2 ** 32, n, dtype=np.uint64).astype(U32),
                           np.array(SPECIALS, U32)])


def pair(n, seed):
    a, b = sample32(n, seed), sample32(n, seed + 1)
    k = len(SPECIALS)             # every special against every special too
    a = np.concatenate([a, np.repeat(np.array(SPECIALS, U32), k)])
    b = np.concatenate([b, np.tile(np.array(SPECIALS, U32), k)])
    return a, b


def f32(bits):
    return bits.view(np.float32)


def bits_of(x):
    """Encodings of a Float or of a numpy float32 array."""
    return x.bits.astype(U32) if isinstance(x, Float) else np.asarray(x, np.float32).view(U32)


def counted(fn):
    with ff.count_cycles() as c:
        out = fn()
    return out, c.cycles, dict(c.by_op)


ENGINES = [("fast", 2000), ("microcode", 150)]


def np_mod(a, b):
    """RenderMan mod in numpy float32, one rounding per step: a - b*floor(a/b)."""
    return a - b * np.floor(a / b)


BINARY = [(np.add, operator.add, np.add), (np.subtract, operator.sub, np.subtract),
          (np.multiply, operator.mul, np.multiply), (np.divide, operator.truediv, np.divide),
          (np.remainder, operator.mod, np_mod),
          (np.less, operator.lt, np.less), (np.less_equal, operator.le, np.less_equal),
          (np.greater, operator.gt, np.greater),
          (np.greater_equal, operator.ge, np.greater_equal),
          (np.equal, operator.eq, np.equal), (np.not_equal, operator.ne, np.not_equal)]


@pytest.mark.parametrize("engine,n", ENGINES)
@pytest.mark.parametrize("ufunc,op,ref", BINARY, ids=lambda v: getattr(v, "__name__", ""))
def test_binary_ufuncs_match_numpy_float32_and_charge_as_the_operator(engine, n, ufunc, op, ref):
    a, b = pair(n, 31)
    x, y = Float.from_bits(a, FLOAT32), Float.from_bits(b, FLOAT32)
    with ff.engine(engine):
        got, cycles, by_op = counted(lambda: ufunc(x, y))
        want, cycles_op, by_op_op = counted(lambda: op(x, y))
    assert cycles == cycles_op > 0 and by_op == by_op_op
    with np.errstate(all="ignore"):
        expect = ref(f32(a), f32(b))
    if expect.dtype == bool:
        assert np.array_equal(got, expect) and np.array_equal(want, expect)
    else:
        assert np.array_equal(bits_of(got), bits_of(expect))
        assert np.array_equal(bits_of(want), bits_of(expect))


UNARY = [(np.negative, operator.neg, np.negative), (np.absolute, abs, np.absolute),
         (np.fabs, abs, np.fabs), (np.sqrt, ff.sqrt, np.sqrt), (np.square, lambda v: v * v, np.square),
         (np.floor, ff.floor, np.floor), (np.ceil, ff.ceil, np.ceil),
         (np.trunc, ff.trunc, np.trunc), (np.rint, ff.rint, np.rint)]


@pytest.mark.parametrize("engine,n", ENGINES)
@pytest.mark.parametrize("ufunc,op,ref", UNARY, ids=lambda v: getattr(v, "__name__", ""))
def test_unary_ufuncs_match_numpy_float32_and_charge_as_the_function(engine, n, ufunc, op, ref):
    a = sample32(n, 7)
    x = Float.from_bits(a, FLOAT32)
    with ff.engine(engine):
        got, cycles, by_op = counted(lambda: ufunc(x))
        want, cycles_op, by_op_op = counted(lambda: op(x))
    assert cycles == cycles_op > 0 and by_op == by_op_op
    with np.errstate(all="ignore"):
        expect = ref(f32(a))
    assert np.array_equal(bits_of(got), bits_of(expect))
    assert np.array_equal(bits_of(want), bits_of(expect))


@pytest.mark.parametrize("ufunc,fn,ref", [(np.fmin, ff.minimum, np.fmin),
                                          (np.fmax, ff.maximum, np.fmax)],
                         ids=["fmin", "fmax"])
def test_fmin_fmax_are_the_emulated_min_max(ufunc, fn, ref):
    a, b = pair(2000, 41)
    x, y = Float.from_bits(a, FLOAT32), Float.from_bits(b, FLOAT32)
    got, cycles, by_op = counted(lambda: ufunc(x, y))
    want, cycles_fn, by_op_fn = counted(lambda: fn(x, y))
    assert cycles == cycles_fn > 0 and by_op == by_op_fn
    assert np.array_equal(got.bits, want.bits)
    nan_a, nan_b = np.isnan(f32(a)), np.isnan(f32(b))
    zeros = (f32(a) == 0) & (f32(b) == 0)
    numbers = ~(nan_a & nan_b) & ~zeros       # lanes where numpy's rule is the IEEE one
    assert np.array_equal(bits_of(got)[numbers], bits_of(ref(f32(a), f32(b)))[numbers])
    # the documented rules numpy leaves open: -0 < +0; two NaNs give the first, quieted
    take_neg = (ufunc is np.fmin)
    sa, sb = a[zeros] >> 31, b[zeros] >> 31
    assert np.array_equal(bits_of(got)[zeros] >> 31, (sa | sb) if take_neg else (sa & sb))
    both = nan_a & nan_b
    assert np.array_equal(bits_of(got)[both], a[both] | U32(0x00400000))


def test_ldexp_and_frexp_match_numpy():
    a = sample32(3000, 3)
    n = np.random.default_rng(4).integers(-300, 300, len(a)).astype(np.int32)
    x = Float.from_bits(a, FLOAT32)
    got, cycles, _ = counted(lambda: np.ldexp(x, n))
    want, cycles_fn, _ = counted(lambda: ff.ldexp(x, n))
    assert cycles == cycles_fn > 0 and np.array_equal(got.bits, want.bits)
    with np.errstate(all="ignore"):
        expect = np.ldexp(f32(a), n)
    nan = np.isnan(expect)
    assert np.array_equal(np.isnan(got.to_numpy()), nan)
    assert np.array_equal(bits_of(got)[~nan], bits_of(expect)[~nan])
    (m, e), cycles, _ = counted(lambda: np.frexp(x))
    (m2, e2), cycles_fn, _ = counted(lambda: ff.frexp(x))
    assert cycles == cycles_fn > 0 and np.array_equal(m.bits, m2.bits)
    assert np.array_equal(e.raw, e2.raw)
    finite = np.isfinite(f32(a))
    em, ee = np.frexp(f32(a))
    assert np.array_equal(bits_of(m)[finite], bits_of(em)[finite])
    assert np.array_equal(e.raw[finite], ee[finite])


def test_ufuncs_follow_the_current_rounding_mode():
    a, b = pair(500, 9)
    x, y = Float.from_bits(a, FLOAT32), Float.from_bits(b, FLOAT32)
    for mode in ("zero", "up"):
        with ff.rounding(mode):
            got, cycles, _ = counted(lambda: (np.add(x, y), np.sqrt(x), np.rint(x)))
            want, cycles_op, _ = counted(lambda: (x + y, ff.sqrt(x), ff.rint(x)))
        assert cycles == cycles_op
        for g, w in zip(got, want):
            assert np.array_equal(g.bits, w.bits)


# -- mixed operands, np.asarray ----------------------------------------------------------
def test_mixed_operands_follow_the_operators():
    a = sample32(300, 11)
    x = Float.from_bits(a, FLOAT32)
    arr = np.linspace(-3, 3, len(a)).astype(np.float32)
    with np.errstate(all="ignore"):
        for call, via_operator, expect in [
                (lambda: np.add(x, 1.5), lambda: x + 1.5, f32(a) + np.float32(1.5)),
                (lambda: np.subtract(1.5, x), lambda: 1.5 - x, np.float32(1.5) - f32(a)),
                (lambda: np.multiply(arr, x), lambda: x.__rmul__(arr), arr * f32(a)),
                (lambda: arr / x, lambda: x.__rtruediv__(arr), arr / f32(a))]:
            got, cycles, _ = counted(call)
            want, cycles_op, _ = counted(via_operator)
            assert cycles == cycles_op > 0
            assert np.array_equal(bits_of(got), bits_of(expect))
            assert np.array_equal(bits_of(want), bits_of(expect))
    assert np.array_equal(np.less(arr, x), arr < f32(a))
    fx = ff.Fixed.from_float(np.ones(len(a)), ff.FixedFormat(8, 4))
    for call in (lambda: np.add(x, fx), lambda: x + fx):
        with pytest.raises(TypeError, match="Float op Fixed"):
            call()
    with pytest.raises(TypeError, match=r"to_format\(fmt\)"):
        Float.from_float(x, FLOAT16)


def test_asarray_decodes():
    a = sample32(100, 5)
    x = Float.from_bits(a, FLOAT32)
    v = np.asarray(x)
    assert v.dtype == np.float32 and np.array_equal(v.view(U32), a)
    with np.errstate(invalid="ignore"):          # signalling NaNs, as numpy's own astype
        wide, want = np.asarray(x, dtype=np.float64), f32(a).astype(np.float64)
    assert wide.dtype == np.float64 and np.array_equal(wide, want, equal_nan=True)
    view = np.asarray(x, copy=False)               # binary32: a float view of the bits
    assert np.shares_memory(view, x.bits) and np.array_equal(view.view(U32), a)
    assert not np.shares_memory(np.asarray(x), x.bits)
    h = np.random.default_rng(6).integers(0, 1 << 16, 500).astype(np.uint16)
    for fmt, decode in ((FLOAT16, lambda b: b.view(np.float16)),
                        (BFLOAT16, lambda b: (b.astype(U32) << 16).view(np.float32))):
        got = np.asarray(Float.from_bits(h, fmt))
        with np.errstate(invalid="ignore"):
            want = decode(h).astype(np.float64)
        assert got.dtype == np.float64
        assert np.array_equal(np.isnan(got), np.isnan(want))
        ok = ~np.isnan(want)
        assert np.array_equal(got[ok], want[ok])
        with pytest.raises(ValueError, match="copy=False"):
            np.asarray(Float.from_bits(h, fmt), copy=False)
    d = np.random.default_rng(8).integers(0, 2 ** 63, 50, dtype=np.uint64)
    assert np.array_equal(np.asarray(Float.from_bits(d, FLOAT64)).view(np.uint64), d)


# -- errors -----------------------------------------------------------------------------------
@pytest.mark.parametrize("call,message", [
    (lambda x: np.sin(x), "^np.sin has no emulated PixelFlow operation on Float; use mathlib.sin$"),
    (lambda x: np.exp(x), "np.exp .*use mathlib.exp$"),
    (lambda x: np.arcsin(x), "use mathlib.asin$"),
    (lambda x: np.power(x, x), "use mathlib.pow$"),
    (lambda x: np.minimum(x, x), "np.minimum .*propagates NaNs.*np.fmin or ff.minimum"),
    (lambda x: np.maximum(x, x), "np.maximum .*np.fmax or ff.maximum"),
    (lambda x: np.fmod(x, x), "np.fmod .*ff.mod"),
    (lambda x: np.isnan(x), "np.isnan .*x != x"),
    (lambda x: np.left_shift(x, 1), "np.left_shift .*Fixed operations"),
    (lambda x: np.add(x, x, out=np.empty(3, np.float32)), r"np.add\(\.\.\., out=\) on Float"),
    (lambda x: np.sqrt(x, where=np.ones(3, bool)), r"np.sqrt\(\.\.\., where=\)"),
    (lambda x: np.add(x, x, dtype=np.float64), r"dtype="),
    (lambda x: np.add.reduce(x), "np.add.reduce on Float"),
    (lambda x: np.maximum.accumulate(x), "np.maximum.accumulate on Float"),
    (lambda x: np.sum(x), "np.sum has no emulated PixelFlow operation on Float"),
    (lambda x: np.dot(x, x), "np.dot has no emulated PixelFlow operation on Float"),
    (lambda x: np.where(x), r"np.where\(cond, a, b\)"),
])
def test_unsupported_calls_raise_a_clear_type_error(call, message):
    x = Float.from_float([1.0, 2.0, 3.0])
    with pytest.raises(TypeError, match=message):
        call(x)


# -- one public name per operation ---------------------------------------------------------
def test_ff_names_serve_float():
    a, b = pair(400, 13)
    x, y = Float.from_bits(a, FLOAT32), Float.from_bits(b, FLOAT32)
    with np.errstate(all="ignore"):
        for got, expect in [(ff.sqrt(x), np.sqrt(f32(a))), (ff.add(x, y), f32(a) + f32(b)),
                            (ff.sub(x, 2.0), f32(a) - np.float32(2)),
                            (ff.mul(x, y), f32(a) * f32(b)), (ff.div(x, y), f32(a) / f32(b)),
                            (ff.mod(x, y), np_mod(f32(a), f32(b))),
                            (ff.neg(x), -f32(a)), (ff.absolute(x), np.abs(f32(a))),
                            (ff.floor(x), np.floor(f32(a))), (ff.ceil(x), np.ceil(f32(a))),
                            (ff.trunc(x), np.trunc(f32(a))), (ff.rint(x), np.rint(f32(a)))]:
            assert got.fmt == FLOAT32 and np.array_equal(bits_of(got), bits_of(expect))
    assert np.array_equal(ff.minimum(x, y).bits, np.fmin(x, y).bits)
    assert np.array_equal(ff.maximum(2.0, y).bits, np.fmax(Float.from_float(2.0), y).bits)
    with pytest.raises(TypeError, match="out= names the FixedFormat"):
        ff.add(x, y, out=ff.FixedFormat(16, 8))
    assert not hasattr(ff, "fsqrt")

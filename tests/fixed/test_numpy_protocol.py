"""numpy interoperability of Fixed: np.asarray, ufuncs routed to the emulated ops
(values against the exact reference model, cycles equal to the operator's), the
TypeErrors for everything else, and the one-name-per-operation ff functions."""

from __future__ import annotations

import operator
from fractions import Fraction

import numpy as np
import pytest

import fixedfloat as ff
from fixedfloat import Fixed, FixedFormat

from fixedfloat.reference import fixed_rational as R
from fxhelp import F, T, check, check_bool, fx

FA = (16, 8, True)
FB = (12, 4, False)
N = 96


def _raws(t, rng, n=N):
    return [int(v) for v in rng.integers(R.lo_of(t), R.hi_of(t) + 1, n)]


@pytest.fixture
def operands():
    rng = np.random.default_rng(1212)
    xs, ys = _raws(FA, rng), _raws(FB, rng)
    return xs, ys, fx(xs, FA), fx(ys, FB)


def _counted(fn):
    with ff.count_cycles() as c:
        out = fn()
    return out, c.cycles, dict(c.by_op)


def assert_same_charge(ufunc_call, operator_call):
    """Both run through dispatch: same result bits, format, cycles and charged ops."""
    got, cyc, by_op = _counted(ufunc_call)
    want, cyc_w, by_op_w = _counted(operator_call)
    assert by_op and by_op == by_op_w and cyc == cyc_w
    if isinstance(want, Fixed):
        assert got.fmt == want.fmt and np.array_equal(got.raw, want.raw)
    else:
        assert np.array_equal(got, want)
    return got


# -- np.asarray -------------------------------------------------------------------------
def test_asarray_gives_the_exact_float64_values(operands):
    xs, _, x, _ = operands
    a = np.asarray(x)
    assert a.dtype == np.float64 and a.shape == (N,)
    assert [Fraction(v) for v in a.tolist()] == [R.value(r, FA) for r in xs]
    assert np.array(x).dtype == np.float64            # not an object array of 0-d Fixed


def test_asarray_of_wide_raws_rounds_to_nearest():
    f = (64, 3, True)
    raws = [(1 << 62) + 1, -(1 << 60) - 3, (1 << 53) + 1, 12345]
    got = np.asarray(fx(raws, f)).tolist()
    assert got == [float(R.value(r, f)) for r in raws]    # Python's correctly rounded float


def test_asarray_dtype_and_copy(operands):
    xs, _, x, _ = operands
    a32 = np.asarray(x, dtype=np.float32)
    assert a32.dtype == np.float32
    assert a32.tolist() == [float(np.float32(float(R.value(r, FA)))) for r in xs]
    assert np.asarray(x, copy=True).dtype == np.float64
    with pytest.raises(ValueError, match="copy=False"):
        np.asarray(x, copy=False)


# -- ufuncs: values against the reference, cycles against the operator -------------------
BINARY = [
    (np.add, R.op_add, operator.add),
    (np.subtract, R.op_sub, operator.sub),
    (np.multiply, R.op_mul, operator.mul),
    (np.divide, R.op_div, operator.truediv),
    (np.true_divide, R.op_div, operator.truediv),
    (np.remainder, R.op_mod, operator.mod),
    (np.fmin, R.op_min, ff.minimum),
    (np.fmax, R.op_max, ff.maximum),
    (np.minimum, R.op_min, ff.minimum),
    (np.maximum, R.op_max, ff.maximum),
]


@pytest.mark.parametrize("ufunc,ref,op", BINARY, ids=lambda v: getattr(v, "__name__", ""))
def test_binary_ufuncs(operands, ufunc, ref, op):
    xs, ys, x, y = operands
    got = assert_same_charge(lambda: ufunc(x, y), lambda: op(x, y))
    o, want = R.binary(ref, xs, FA, ys, FB)
    check(got, o, want, ufunc.__name__, xs, ys)


COMPARE = [(np.less, operator.lt), (np.less_equal, operator.le), (np.greater, operator.gt),
           (np.greater_equal, operator.ge), (np.equal, operator.eq),
           (np.not_equal, operator.ne)]


@pytest.mark.parametrize("ufunc,op", COMPARE, ids=lambda v: getattr(v, "__name__", ""))
def test_comparison_ufuncs(operands, ufunc, op):
    xs, ys, x, y = operands
    got = assert_same_charge(lambda: ufunc(x, y), lambda: op(x, y))
    want = [op(R.op_cmp(a, FA, b, FB), 0) for a, b in zip(xs, ys)]
    check_bool(got, want, ufunc.__name__, xs, ys)


UNARY = [(np.negative, R.op_neg, operator.neg), (np.absolute, R.op_abs, abs),
         (np.sqrt, R.op_sqrt, ff.sqrt)]


@pytest.mark.parametrize("ufunc,ref,op", UNARY, ids=lambda v: getattr(v, "__name__", ""))
def test_unary_ufuncs(operands, ufunc, ref, op):
    xs, _, x, _ = operands
    got = assert_same_charge(lambda: ufunc(x), lambda: op(x))
    o, want = R.unary(ref, xs, FA)
    check(got, o, want, ufunc.__name__, xs)


def test_square_is_the_product(operands):
    xs, _, x, _ = operands
    got = assert_same_charge(lambda: np.square(x), lambda: x * x)
    o, want = R.binary(R.op_mul, xs, FA, xs, FA)
    check(got, o, want, "square", xs)


def test_shift_ufuncs(operands):
    xs, _, x, _ = operands
    check(assert_same_charge(lambda: np.left_shift(x, 3), lambda: x << 3),
          *R.unary(R.op_shl, xs, FA, 3), "left_shift", xs)
    check(assert_same_charge(lambda: np.right_shift(x, 2), lambda: x >> 2),
          *R.unary(R.op_shr, xs, FA, 2), "right_shift", xs)


def _int_fmt(t, carry):
    """The documented integer formats: fixed<size - exp, 0>, one more bit for ceil/rint."""
    return (max(t[0] - max(t[1], 0), 1) + carry, 0, t[2])


INTEGRAL = [(np.floor, ff.floor, R.floor_, 0), (np.ceil, ff.ceil, R.ceil_, 1),
            (np.trunc, ff.trunc, lambda q: int(q), 0),
            (np.rint, ff.rint, lambda q: R.round_frac(q, "half_even"), 1)]


@pytest.mark.parametrize("ufunc,fn,ref,carry", INTEGRAL, ids=lambda v: getattr(v, "__name__", ""))
@pytest.mark.parametrize("t", [FA, FB, (8, 10, True), (7, 3, False)], ids=str)
def test_round_to_integer_ufuncs(ufunc, fn, ref, carry, t):
    xs = R.lo_of(t), R.hi_of(t), *_raws(t, np.random.default_rng(5), 64)
    x = fx(xs, t)
    got = assert_same_charge(lambda: ufunc(x), lambda: fn(x))
    o = _int_fmt(t, carry)
    check(got, o, [ref(R.value(r, t)) for r in xs], ufunc.__name__, xs)


def test_rint_follows_the_current_rounding_mode():
    xs = [-40, -24, -8, 8, 24, 40, 7, -7]          # fixed<8,4>: -2.5 -1.5 -0.5 0.5 1.5 2.5 ...
    x = fx(xs, (8, 4, True))
    for mode in ("half_even", "half_away", "up", "zero"):
        with ff.rounding(mode):
            got = np.rint(x)
        check(got, (5, 0, True), [R.round_frac(Fraction(r, 16), mode) for r in xs], mode, xs)


def test_rounding_an_integer_format_is_a_free_copy():
    x = fx([-3, 5], (8, 0, True))
    y, cycles, _ = _counted(lambda: np.floor(x))
    assert cycles == 0 and y.fmt == x.fmt and y.raw.tolist() == [-3, 5]
    assert not np.shares_memory(y.raw, x.raw)


def test_positive_is_a_free_copy(operands):
    xs, _, x, _ = operands
    y, cycles, _ = _counted(lambda: np.positive(x))
    assert cycles == 0 and y.fmt == x.fmt and y.raw.tolist() == xs
    assert not np.shares_memory(y.raw, x.raw)


@pytest.mark.parametrize("engine", ["fast", "microcode"])
@pytest.mark.parametrize("ufunc,op", [(np.add, operator.add), (np.sqrt, lambda a, b: ff.sqrt(a)),
                                      (np.floor, lambda a, b: ff.floor(a)),
                                      (np.fmax, ff.maximum), (np.less, operator.lt)],
                         ids=lambda v: getattr(v, "__name__", ""))
def test_ufuncs_on_both_engines(operands, engine, ufunc, op):
    _, _, x, y = operands
    args = (x,) if ufunc.nin == 1 else (x, y)
    with ff.engine(engine):
        got, cycles, _ = _counted(lambda: ufunc(*args))
        want, cycles_op, _ = _counted(lambda: op(x, y))
    with ff.engine("fast" if engine == "microcode" else "microcode"):
        other, cycles_other, _ = _counted(lambda: ufunc(*args))
    assert cycles == cycles_op == cycles_other
    for r in (want, other):
        assert np.array_equal(np.asarray(getattr(got, "raw", got)), np.asarray(getattr(r, "raw", r)))


# -- mixed operands behave as the operators -----------------------------------------------
def test_mixed_operands_follow_the_operators(operands):
    xs, _, x, _ = operands
    got = assert_same_charge(lambda: np.multiply(x, 3), lambda: x * 3)
    check(got, *R.binary(R.op_mul, xs, FA, [3] * N, (2, 0, False)), "x*3", xs)
    got = assert_same_charge(lambda: np.add(2.5, x), lambda: 2.5 + x)
    check(got, *R.binary(R.op_add, [5] * N, (3, 1, False), xs, FA), "2.5+x", xs)
    ints = np.arange(N, dtype=np.int16)
    got = assert_same_charge(lambda: np.subtract(ints, x), lambda: ff.sub(ints, x))
    check(got, *R.binary(R.op_sub, ints.tolist(), (16, 0, True), xs, FA), "ints-x", xs)
    assert_same_charge(lambda: np.less(3, x), lambda: x > 3)


def test_fixed_with_float_raises_as_the_operator_does(operands):
    _, _, x, _ = operands
    y = ff.Float.from_float(np.ones(N))
    for call in (lambda: np.add(x, y), lambda: x + y):
        with pytest.raises(TypeError, match="cannot mix Fixed with Float"):
            call()
    with pytest.raises(TypeError, match="numpy array of float64"):
        np.add(x, np.ones(N))
    with pytest.raises(TypeError, match="Float.from_fixed"):
        ff.Float.from_float(x)
    with pytest.raises(TypeError, match=r"\.cast\(fmt\)"):
        Fixed.from_float(x, F(FA))


# -- the rest raises a TypeError that says what to use ------------------------------------
@pytest.mark.parametrize("call,message", [
    (lambda x: np.sin(x), "np.sin has no emulated PixelFlow operation on Fixed; use mathlib.sin"),
    (lambda x: np.exp(x), "np.exp has no emulated PixelFlow operation on Fixed; use mathlib.exp"),
    (lambda x: np.arctan2(x, x), "use mathlib.atan2"),
    (lambda x: np.fmod(x, x), "np.fmod .*ff.mod"),
    (lambda x: np.floor_divide(x, x), "np.floor_divide .*ff.floor"),
    (lambda x: np.ldexp(x, 2), "np.ldexp .*Float operation.*x << n"),
    (lambda x: np.fabs(x), "np.fabs .*np.absolute"),
    (lambda x: np.isnan(x), r"np.isnan .*np.asarray\(x\)"),
    (lambda x: np.sign(x), "np.sign .*mathlib.shading.sign"),
    (lambda x: np.clip(x, 0, 1), "np.clip .*mathlib.shading.clamp"),
    (lambda x: np.add(x, x, out=np.empty(N)), r"np.add\(\.\.\., out=\)"),
    (lambda x: np.add(x, x, where=np.ones(N, bool)), "where=.*ff.where"),
    (lambda x: np.add.reduce(x), "np.add.reduce on Fixed"),
    (lambda x: np.add.accumulate(x), "np.add.accumulate on Fixed"),
    (lambda x: np.multiply.outer(x, x), "np.multiply.outer on Fixed"),
    (lambda x: np.sum(x), "np.sum has no emulated PixelFlow operation on Fixed"),
    (lambda x: np.mean(x), "np.mean has no emulated PixelFlow operation on Fixed"),
])
def test_unsupported_calls_raise_a_clear_type_error(operands, call, message):
    with pytest.raises(TypeError, match=message):
        call(operands[2])


# -- one public name per operation ----------------------------------------------------------
def test_ff_names_serve_fixed(operands):
    xs, ys, x, y = operands
    check(ff.sqrt(x), *R.unary(R.op_sqrt, xs, FA), "ff.sqrt", xs)
    check(ff.absolute(x), *R.unary(R.op_abs, xs, FA), "ff.absolute", xs)
    check(ff.neg(x, out=F(FA)), *R.unary(R.op_neg, xs, FA, FA), "ff.neg out", xs)
    check(ff.minimum(x, y), *R.binary(R.op_min, xs, FA, ys, FB), "ff.minimum", xs, ys)
    check(ff.add(x, y, out=F(FA)), *R.binary(R.op_add, xs, FA, ys, FB, FA), "ff.add out", xs, ys)
    check(ff.mod(x, y), *R.binary(R.op_mod, xs, FA, ys, FB), "ff.mod", xs, ys)
    r = ff.add(3, 4)                                     # no Fixed or Float: the Fixed rule
    assert (T(r.fmt), int(r.raw)) == R.op_add(3, (2, 0, False), 4, (3, 0, False))
    assert not hasattr(ff, "fsqrt")

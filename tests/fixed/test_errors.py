"""5. Bad input raises the documented errors; the documented x/0 result."""

from __future__ import annotations

import numpy as np
import pytest

import fixedfloat as ff
from fixedfloat import Fixed, FixedFormat

from fixedfloat.reference import fixed_rational as R
from fxhelp import fx


@pytest.mark.parametrize("size,exp,text", [(0, 0, "0"), (65, 0, "65"), (16, 1.5, "1.5"),
                                           (-3, 0, "-3"), (8.0, 0, "8.0"), (True, 0, "True")])
def test_bad_format(size, exp, text):
    with pytest.raises(ValueError, match=text.replace(".", r"\.")):
        FixedFormat(size, exp)


def test_format_bounds_ok():
    assert FixedFormat(1, 0).size == 1
    assert FixedFormat(64, -100, False).exp == -100


@pytest.mark.parametrize("mode", ["bogus", "nearest", "HALF_EVEN"])
def test_unknown_rounding(mode):
    x = fx([1, 2], (8, 4, True))
    with pytest.raises(ValueError, match=mode):
        x.cast(FixedFormat(8, 0), rounding=mode)
    with pytest.raises(ValueError, match=mode):
        ff.cast(x, FixedFormat(8, 0), rounding=mode)
    with pytest.raises(ValueError, match=mode):
        Fixed.from_float([1.0], FixedFormat(8, 0), rounding=mode)


@pytest.mark.parametrize("mode", ["clip", "clamp", "Wrap"])
def test_unknown_overflow(mode):
    x = fx([1, 2], (8, 4, True))
    with pytest.raises(ValueError, match=mode):
        x.cast(FixedFormat(8, 0), overflow=mode)
    with pytest.raises(ValueError, match=mode):
        Fixed.from_float([1.0], FixedFormat(8, 0), overflow=mode)


@pytest.mark.parametrize("raw,t", [(128, (8, 0, True)), (-129, (8, 0, True)), (-1, (8, 0, False)),
                                   (256, (8, 0, False)), (2 ** 64, (64, 0, False)),
                                   (-(2 ** 63) - 1, (64, 5, True)), (2, (1, 0, False))])
def test_from_raw_out_of_range(raw, t):
    with pytest.raises(ValueError, match=str(raw)):
        Fixed.from_raw(np.array([0, raw], dtype=object), FixedFormat(*t))


def test_from_raw_extremes_ok():
    for t in [(64, 0, False), (64, 3, True), (1, 0, True), (1, 0, False)]:
        x = fx([R.lo_of(t), R.hi_of(t)], t)
        assert [int(v) for v in x.raw.tolist()] == [R.lo_of(t), R.hi_of(t)]


@pytest.mark.parametrize("op", ["add", "radd", "mul", "rmul", "sub", "div", "lt", "eq"])
def test_numpy_float_array_rejected(op):
    x = fx([1, 2], (8, 4, True))
    arr = np.array([1.0, 2.0])
    fn = {"add": lambda: x + arr, "radd": lambda: arr + x, "mul": lambda: x * arr,
          "rmul": lambda: arr * x, "sub": lambda: x - arr, "div": lambda: x / arr,
          "lt": lambda: x < arr, "eq": lambda: x == arr}[op]
    with pytest.raises(TypeError, match="from_float"):
        fn()


def test_bad_engine():
    with pytest.raises(ValueError, match="bogus"):
        with ff.engine("bogus"):
            pass
    with pytest.raises(ValueError, match="bogus"):
        ff.set_engine("bogus")
    assert ff.current_engine() == "fast"


def test_nan_and_infinity():
    f = FixedFormat(8, 2)
    with pytest.raises(ValueError):
        Fixed.from_float([1.0, np.nan], f)
    with pytest.raises(ValueError):
        Fixed.from_float([np.inf], f, overflow="wrap")


@pytest.mark.parametrize("n", [-1, 1.5, True])
def test_bad_shift(n):
    x = fx([1], (8, 0, True))
    with pytest.raises(ValueError):
        x << n


@pytest.mark.parametrize("engine", ["fast", "microcode"])
@pytest.mark.parametrize("fa,fb", [((8, 0, True), (8, 0, True)), ((8, 0, False), (8, 0, False)),
                                   ((8, 0, False), (6, 2, True)), ((16, 4, True), (8, -1, False)),
                                   ((32, 16, True), (32, 16, True)), ((64, 0, False), (64, 0, False)),
                                   ((64, 10, True), (8, 0, True))])
def test_divide_by_zero(fa, fb, engine):
    """x / 0 is the result format's max for x >= 0 and its min for x < 0."""
    xs = sorted({0, 1, R.hi_of(fa), R.lo_of(fa), R.lo_of(fa) + 1, -1 if fa[2] else 2})
    a, z = fx(xs, fa), fx([0] * len(xs), fb)
    with ff.engine(engine):
        q = a / z
    f = (q.fmt.size, q.fmt.exp, q.fmt.signed)
    want = [R.hi_of(f) if x >= 0 else R.lo_of(f) for x in xs]
    assert [int(v) for v in q.raw.tolist()] == want


@pytest.mark.parametrize("engine", ["fast", "microcode"])
def test_divide_by_zero_out_format(engine):
    """Same rule when the quotient goes into an explicit out format."""
    a, z = fx([-3, -1, 0, 2], (3, 1, True)), fx([0] * 4, (3, 1, True))
    for out in [(8, 0, True), (8, 0, False), (4, 2, False)]:
        with ff.engine(engine):
            q = ff.div(a, z, out=FixedFormat(*out))
        want = [R.lo_of(out), R.lo_of(out), R.hi_of(out), R.hi_of(out)]
        assert [int(v) for v in q.raw.tolist()] == want, out


def test_mod_by_zero_is_zero():
    a, z = fx([-5, 0, 7], (8, 1, True)), fx([0, 0, 0], (6, 2, True))
    for engine in ("fast", "microcode"):
        with ff.engine(engine):
            assert [int(v) for v in (a % z).raw.tolist()] == [0, 0, 0]

"""fixedfloat.reference.libm: the whole-domain float64 references, against exact evaluation.

Exact values: ``exact_eval.Fixed(400)`` (Python integers, 400 fraction bits: far below a
float64 ulp of every result a binary32 argument can give, 2^-150 and up).  Arguments are
binary32 values: random over the bit patterns and over the values, the domains' ends,
the binary32 numbers nearest to multiples of pi/2 (the hard cases of the reduction, Muller's
worst one included), zeros and subnormals.  The contract: within 4 float64 ulps (measured:
sin 1.7, cos 1.6, tan 2.9, asin 1.2, acos 0.9, atan 1.3, atan2 1.5, exp 1.0, exp2 0.9,
log 1.3, log2 1.5, pow 0.9)."""
from fractions import Fraction

import numpy as np
import pytest

from exact_eval import Fixed, pi_fraction
from fixedfloat.reference import libm as L

F32 = np.float32
E = Fixed(400)
PI = pi_fraction(200)
#: Muller, "Elementary Functions", ch. 11: the binary32 closest to a multiple of pi/2
MULLER = float(16367173 * 2.0 ** 72)


def ulps64(got: float, want: Fraction) -> float:
    """|got - want| in float64 ulps of want (ulp of want's binade; 0 against 0)."""
    d = abs(Fraction(got) - want)
    if want == 0:
        return 0.0 if d == 0 else float("inf")
    a = abs(want)
    e = a.numerator.bit_length() - a.denominator.bit_length()
    if Fraction(2) ** e > a:
        e -= 1
    return float(d / Fraction(2) ** (max(e, -1022) - 52))


def f32(values) -> np.ndarray:
    return np.asarray(values, dtype=F32)


def bits_sample(rng, n, lo_bits=0, hi_bits=0x7F7FFFFF, signed=True):
    b = rng.integers(lo_bits, hi_bits + 1, n, dtype=np.int64).astype(np.uint32)
    if signed:
        b |= rng.integers(0, 2, n).astype(np.uint32) << 31
    return b.view(F32)


def near_multiples_of_pio2(ks):
    """The binary32 values on both sides of k pi/2."""
    out = []
    for k in ks:
        v = F32(float(k * PI / 2))
        out += [v, np.nextafter(v, F32(np.inf)), np.nextafter(v, F32(0))]
    return f32(out)


def _rng(name):
    return np.random.default_rng([7, sum(map(ord, name))])


def trig_inputs(name):
    rng = _rng(name)
    return np.concatenate([
        bits_sample(rng, 150), f32(rng.uniform(-10, 10, 80)), f32(rng.uniform(-1e6, 1e6, 40)),
        near_multiples_of_pio2([1, 2, 3, 4, 5, 100, 355, 1000, 51095, 2 ** 20 + 1]),
        f32([MULLER, -MULLER, 0.78, np.nextafter(F32(0.78), F32(0)), 0.5, 1e-30, 1e-45, 0.0,
             -0.0, 3.4e38, -1.7e38, 2.0 ** 127, 2.0 ** 24])])


def inputs(name):
    rng = _rng(name)
    if name in ("sin", "cos", "tan"):
        return (trig_inputs(name),)
    if name in ("asin", "acos"):
        x = np.concatenate([f32(rng.uniform(-1, 1, 150)), bits_sample(rng, 100, 0, 0x3F800000),
                            f32([1, -1, 0.5, -0.5, np.nextafter(F32(0.5), F32(1)),
                                 np.nextafter(F32(1), F32(0)), -np.nextafter(F32(1), F32(0)),
                                 0.0, -0.0, 1e-45])])
        return (x,)
    if name == "atan":
        return (np.concatenate([bits_sample(rng, 150), f32(rng.uniform(-4, 4, 100)),
                                f32([1, -1, np.nextafter(F32(1), F32(2)), 3.4e38, 1e-45, 0.0])]),)
    if name == "atan2":
        y = np.concatenate([bits_sample(rng, 120), f32(rng.uniform(-3, 3, 80))])
        x = np.concatenate([bits_sample(rng, 120), f32(rng.uniform(-3, 3, 80))])
        y[:10] = x[:10] * F32(1.0000001)             # ratios near 1
        return y, x
    if name == "exp":
        return (np.concatenate([f32(rng.uniform(-104, 89, 200)), bits_sample(rng, 60, 0, 0x42B00000),
                                f32([88.72, -103.9, 0.0, -0.0, 1e-45, 0.34657359])]),)
    if name == "exp2":
        return (np.concatenate([f32(rng.uniform(-150, 128, 200)), bits_sample(rng, 60, 0, 0x43000000),
                                f32([127.99, -149.5, 0.5, -0.5, 0.0, 1e-45])]),)
    if name in ("log", "log2"):
        return (np.concatenate([bits_sample(rng, 200, 1, 0x7F7FFFFF, signed=False),
                                f32(rng.uniform(0.5, 2, 60)),
                                f32([1.0, np.nextafter(F32(1), F32(2)), np.nextafter(F32(1), F32(0)),
                                     1e-45, 3.4e38, 0.70710677, 1.4142135])]),)
    if name == "pow":
        x = np.concatenate([bits_sample(rng, 150, 1, 0x7F7FFFFF, signed=False),
                            f32(rng.uniform(0.5, 2, 60))])
        t = rng.uniform(-149, 127, x.size)
        lg = np.array([float(E.log2_q(Fraction(float(v)))) for v in x])
        ok = lg != 0
        y = f32(t[ok] / lg[ok])
        xn = -f32(rng.uniform(0.25, 4, 40))
        yn = f32(rng.integers(-60, 61, 40))
        return np.concatenate([x[ok], xn]), np.concatenate([y, yn])
    raise KeyError(name)


def exact(name, args):
    q = [Fraction(float(a)) for a in args]
    if name == "pow":
        x, y = q
        v = E.pow_q(x, y)
        neg_odd = x < 0 and y.denominator == 1 and y.numerator % 2 == 1
        return -v if neg_odd else v
    fn = getattr(E, f"{name}_q")
    return fn(*q)


NAMES = ["sin", "cos", "tan", "asin", "acos", "atan", "atan2", "exp", "exp2", "log", "log2",
         "pow"]


@pytest.mark.parametrize("name", NAMES)
def test_within_a_few_ulps_of_exact(name):
    args = inputs(name)
    got = L.REFERENCES[name](*(a.astype(np.float64) for a in args))
    worst = 0.0
    for i in range(got.size):
        a = [float(v[i]) for v in args]
        if name == "atan2" and a[0] == 0 and a[1] == 0:
            continue
        err = ulps64(float(got[i]), exact(name, a))
        assert err <= 4.0, (name, a, float(got[i]), err)
        worst = max(worst, err)
    assert worst > 0 or name in ("exp2",)          # the sample is not trivially exact


@pytest.mark.parametrize("name", ["sin", "cos", "tan", "asin", "atan", "exp", "log", "pow"])
def test_each_lane_independent_of_the_others(name):
    args = tuple(a.astype(np.float64) for a in inputs(name))
    whole = L.REFERENCES[name](*args)
    alone = np.array([L.REFERENCES[name](*(a[i:i + 1] for a in args))[0] for i in range(whole.size)])
    assert np.array_equal(whole.view(np.uint64), alone.view(np.uint64))


def test_reduction_keeps_the_worst_case():
    """x = 16367173 2^72 lies 1.6e-9 from an odd multiple of pi/2: cos x ~ 1.6e-9, to 4 ulps
    (and sin x, tan x too)."""
    x = Fraction(MULLER)
    want = E.cos_q(x)
    assert 1e-9 < abs(float(want)) < 2e-9
    for name in ("sin", "cos", "tan"):
        y = L.REFERENCES[name](np.array([MULLER]))[0]
        assert ulps64(float(y), getattr(E, f"{name}_q")(x)) <= 4, name


def test_pi_constant():
    assert float(L.PI) == 3.141592653589793
    assert abs(L.PI - PI) < Fraction(1, 2 ** 590)


INF, NAN = float("inf"), float("nan")
PIO2, PIO4 = float(PI / 2), float(PI / 4)


@pytest.mark.parametrize("name,args,want", [
    ("sin", (INF,), NAN), ("sin", (-0.0,), -0.0), ("cos", (-INF,), NAN), ("cos", (-0.0,), 1.0),
    ("tan", (-0.0,), -0.0), ("tan", (NAN,), NAN),
    ("asin", (1.5,), NAN), ("asin", (-0.0,), -0.0), ("asin", (1.0,), PIO2),
    ("acos", (1.0,), 0.0), ("acos", (-1.0,), float(PI)), ("acos", (-1.5,), NAN),
    ("atan", (INF,), PIO2), ("atan", (-INF,), -PIO2), ("atan", (-0.0,), -0.0),
    ("atan2", (0.0, 0.0), 0.0), ("atan2", (-0.0, 0.0), -0.0), ("atan2", (0.0, -0.0), float(PI)),
    ("atan2", (-0.0, -0.0), -float(PI)), ("atan2", (-0.0, -2.0), -float(PI)),
    ("atan2", (2.0, 0.0), PIO2), ("atan2", (-2.0, -0.0), -PIO2),
    ("atan2", (INF, INF), PIO4), ("atan2", (INF, -INF), float(3 * PI / 4)),
    ("atan2", (-INF, -INF), -float(3 * PI / 4)), ("atan2", (1.0, INF), 0.0),
    ("atan2", (1.0, -INF), float(PI)), ("atan2", (-1.0, -INF), -float(PI)),
    ("atan2", (INF, 3.0), PIO2), ("atan2", (NAN, 1.0), NAN), ("atan2", (1.0, NAN), NAN),
    ("exp", (INF,), INF), ("exp", (-INF,), 0.0), ("exp", (1000.0,), INF), ("exp", (NAN,), NAN),
    ("exp2", (-INF,), 0.0), ("exp2", (2000.0,), INF), ("exp2", (-2000.0,), 0.0),
    ("log", (0.0,), -INF), ("log", (-0.0,), -INF), ("log", (-1.0,), NAN), ("log", (INF,), INF),
    ("log2", (-INF,), NAN), ("log2", (1.0,), 0.0), ("log2", (NAN,), NAN),
    ("pow", (NAN, 0.0), 1.0), ("pow", (1.0, NAN), 1.0), ("pow", (NAN, 1.0), NAN),
    ("pow", (0.0, -3.0), INF), ("pow", (-0.0, -3.0), -INF), ("pow", (-0.0, -2.0), INF),
    ("pow", (-0.0, 3.0), -0.0), ("pow", (-0.0, 2.5), 0.0), ("pow", (-1.0, INF), 1.0),
    ("pow", (0.5, -INF), INF), ("pow", (2.0, -INF), 0.0), ("pow", (0.5, INF), 0.0),
    ("pow", (2.0, INF), INF), ("pow", (-INF, -3.0), -0.0), ("pow", (-INF, -2.0), 0.0),
    ("pow", (-INF, 3.0), -INF), ("pow", (-INF, 2.0), INF), ("pow", (INF, -1.0), 0.0),
    ("pow", (INF, 0.5), INF), ("pow", (-2.0, 0.5), NAN), ("pow", (-2.0, 3.0), -8.0),
    ("pow", (-2.0, -2.0), 0.25), ("pow", (2.0, 10.0), 1024.0), ("pow", (2.0, 200.0), 2.0 ** 200),
    ("sqrt", (-1.0,), NAN), ("sqrt", (-0.0,), -0.0), ("sqrt", (4.0,), 2.0),
])
def test_special_values(name, args, want):
    got = float(L.REFERENCES[name](*(np.array([a]) for a in args))[0])
    if want != want:
        assert got != got
    else:
        assert got == want and np.signbit(got) == np.signbit(want), got

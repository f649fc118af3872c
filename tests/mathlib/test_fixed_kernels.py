"""mathlib.fixed_kernels: the fixed-point kernel evaluation, bit for bit against its documented
program written again in Python integers, and its accuracy against the deterministic
float64 references (fixedfloat.reference.series: no code shared with mathlib)."""
from fractions import Fraction

import numpy as np
import pytest

import fixedfloat as ff
from fixedfloat.reference import series
from mathlib import fixed_kernels as FK
from mathlib.polynomial import kernel

U_EXP, P_EXP, X2_EXP, Q_EXP = 60, 30, 32, 31


def coef_raws(name):
    """The json's binary32 coefficients rounded half-even to 2^-30 (Python's round)."""
    return [round(Fraction(float(np.uint32(int(c["bits"], 16)).view(np.float32))) * 2 ** P_EXP)
            for c in kernel(name, "exact")["coefficients"]]


def horner_int(coef, t, t_exp):
    p = coef[-1]
    for c in coef[-2::-1]:
        p = ((p * t) >> t_exp) + c                 # product floored to 2^-30, exact sum
    return p


def odd_ratio_int(name, u):
    """(u31, x2, Q) of the documented program: u (2^-60) -> u31 (2^-31, floor), x2 = u31^2
    floored to 2^-32, P(x2) by Horner at 2^-30, Q = x2 P floored to 2^-31."""
    u31 = u >> (U_EXP - 31)
    x2 = (u31 * u31) >> (62 - X2_EXP)
    p = horner_int(coef_raws(name), x2, X2_EXP)
    return u31, x2, (x2 * p) >> (X2_EXP + P_EXP - Q_EXP)


def odd_int(name, u):
    u31, _, q = odd_ratio_int(name, u)
    return u + ((u31 * q) >> (31 + Q_EXP - U_EXP))


def cos_int(u):
    u31 = u >> (U_EXP - 31)
    x2 = (u31 * u31) >> (62 - X2_EXP)
    sin_c, cos_c = coef_raws("sin"), coef_raws("cos")
    cos_c = cos_c + [0] * (len(sin_c) - len(cos_c))
    q = (x2 * horner_int(cos_c, x2, X2_EXP)) >> (X2_EXP + P_EXP - Q_EXP)
    m = x2 >> 1                                     # x2 as fixed<32,31>
    head = (1 << U_EXP) - (x2 << (U_EXP - X2_EXP - 1))
    return head + ((m * q) >> (31 + Q_EXP - U_EXP))


def u_sample(rng, hi=0.7854, n=400):
    u = np.concatenate([rng.uniform(-hi, hi, n), [0.0, hi, -hi, 2.0 ** -29, -2.0 ** -29, 1e-5]])
    return [int(v) for v in np.floor(u * 2.0 ** U_EXP)]


def fixed_u(raws):
    return ff.Fixed.from_raw(np.array(raws, dtype=np.int64), FK.U_FMT)


@pytest.mark.parametrize("name", ["sin", "tan"])
def test_odd_kernel_bits_follow_the_documented_program(name, rng):
    raws = u_sample(rng)
    got = FK.odd(name, fixed_u(raws)).raw
    assert [int(v) for v in got] == [odd_int(name, u) for u in raws]


@pytest.mark.parametrize("name,hi", [("asin", 0.5), ("atan_r", 0.5)])
def test_ratio_bits_follow_the_documented_program(name, hi, rng):
    raws = u_sample(rng, hi)
    got = FK.odd_ratio(name, fixed_u(raws)).raw
    assert [int(v) for v in got] == [odd_ratio_int(name, u)[2] for u in raws]


def test_merged_sin_or_cos_is_each_kernel(rng):
    raws = u_sample(rng)
    want_sin = rng.integers(0, 2, len(raws)).astype(bool)
    got = FK.sin_or_cos(fixed_u(raws), want_sin).raw
    want = [odd_int("sin", u) if s else cos_int(u) for u, s in zip(raws, want_sin)]
    assert [int(v) for v in got] == want


@pytest.mark.parametrize("name,ref,hi", [("sin", series.sin, 0.7854), ("tan", series.tan, 0.7854),
                                         ("asin", series.arcsin, 0.5), ("atan_r", series.arctan, 0.5)])
def test_odd_kernels_relative_error(name, ref, hi, rng):
    """The fixed kernels' relative error stays below 2^-28 (approximation <= 2^-31.7 for these
    json kernels, evaluation < 2^-29.2 relative to u) down to |u| = 2^-29."""
    u = np.concatenate([rng.uniform(-hi, hi, 3000), 2.0 ** -rng.uniform(1, 29, 500)])
    raws = [int(v) for v in np.floor(u * 2.0 ** U_EXP)]
    y = FK.odd(name, fixed_u(raws)).to_float()
    uq = np.array(raws, dtype=np.float64) * 2.0 ** -U_EXP      # the argument as converted
    f = ref(uq)
    assert np.max(np.abs(y - f) / np.abs(f)) < 2.0 ** -28


def test_cos_kernel_absolute_error(rng):
    u = rng.uniform(-0.7854, 0.7854, 3000)
    raws = [int(v) for v in np.floor(u * 2.0 ** U_EXP)]
    y = FK.sin_or_cos(fixed_u(raws), np.zeros(len(raws), bool)).to_float()
    f = series.cos(np.array(raws, dtype=np.float64) * 2.0 ** -U_EXP)
    assert np.max(np.abs(y - f)) < 2.0 ** -29


def test_kernels_have_the_forms_the_evaluation_implements():
    for name in ("sin", "tan", "asin", "atan_r"):
        assert kernel(name, "exact")["form"] == "odd"
    assert kernel("cos", "exact")["form"] == "cosw"
    with pytest.raises(ValueError, match="form"):
        FK.odd("cos", fixed_u([0]))
    with pytest.raises(ValueError, match="does not fit"):
        FK.fixed_coefficients("sin", "exact", ff.FixedFormat(8, 40))

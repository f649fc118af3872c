"""mathlib.polynomial: the json kernels evaluated with emulated binary32 ops must give the
bits of fitting.kernels.evaluate (numpy float32, the op-order definition)."""
import numpy as np
import pytest

import fixedfloat as ff
import mathlib
from fitting import kernels as reference
from mathlib import polynomial


KERNELS = [(n, v) for n in polynomial.names() for v in ("exact", "fast")]


def _sample(name, variant, rng, n=1500):
    lo, hi = polynomial.domain(name, variant)
    u = rng.uniform(lo, hi, n).astype(np.float32)
    ends = np.array([lo, hi, np.nextafter(np.float32(hi), np.float32(0)), 0.0], np.float32)
    return np.concatenate([u, ends[(ends >= lo) & (ends <= hi)]])


@pytest.mark.parametrize("name,variant", KERNELS)
def test_bits_equal_reference_evaluator(name, variant, rng, h):
    u = _sample(name, variant, rng)
    got = polynomial.evaluate(name, variant, u).to_numpy()
    want = reference.evaluate(polynomial.kernel(name, variant), u)
    assert h.same_bits(got, want)


def test_microcode_engine_gives_the_same_bits(rng, h):
    u = _sample("cos", "exact", rng, 200)
    with ff.engine("microcode"):
        mc = polynomial.evaluate("cos", "exact", u)
    assert h.same_bits(mc.to_numpy(), polynomial.evaluate("cos", "exact", u).to_numpy())


def test_cycles_do_not_depend_on_data(rng):
    counts = []
    for u in (np.zeros(64, np.float32), _sample("sin", "exact", rng, 63),
              np.full(64, np.nan, np.float32)):
        with ff.count_cycles() as c:
            polynomial.evaluate("sin", "exact", u)
        counts.append(c.cycles)
    assert counts[0] == counts[1] == counts[2] > 0


def test_bad_variant_and_name():
    with pytest.raises(ValueError, match="variant"):
        polynomial.kernel("sin", "exactish")
    with pytest.raises(KeyError, match="nosuch"):
        polynomial.kernel("nosuch", "exact")
    with pytest.raises(TypeError, match="binary32"):
        polynomial.evaluate("sin", "exact", ff.Float.from_float([1.0], ff.FLOAT16))


def test_registry_covers_the_functions_with_domains():
    for name in ("sin", "cos", "tan", "asin", "acos", "atan", "atan2"):
        assert name in mathlib.FUNCTIONS and name in mathlib.DOMAINS
        lo, hi = mathlib.DOMAINS[name]
        assert lo < hi
    assert mathlib.sin is mathlib.FUNCTIONS["sin"]


@pytest.mark.parametrize("variant", ["fast"])
def test_merged_sin_cos_pass_is_each_kernel_per_lane(variant, rng, h):
    """One Horner pass with per-lane coefficients gives, lane by lane, the bits of the sin
    kernel or of the cos kernel (fitting's reference evaluator), zeros included."""
    u = np.concatenate([_sample("sin", variant, rng, 2000), [0.0, -0.0, 1e-45, -1e-45]])
    u = u.astype(np.float32)
    want_sin = rng.integers(0, 2, u.size).astype(bool)
    got = polynomial.evaluate_sin_or_cos(variant, u, want_sin).to_numpy()
    want = np.where(want_sin, reference.evaluate(polynomial.kernel("sin", variant), u),
                    reference.evaluate(polynomial.kernel("cos", variant), u))
    assert h.same_bits(got, want)
    for pick in (np.ones(u.size, bool), np.zeros(u.size, bool)):      # uniform lanes too
        assert h.same_bits(polynomial.evaluate_sin_or_cos(variant, u, pick).to_numpy(),
                           reference.evaluate(polynomial.kernel("sin" if pick[0] else "cos",
                                                                variant), u))


@pytest.mark.parametrize("variant", ["fast"])
def test_merged_pass_is_cheaper_than_both_kernels(variant):
    with pytest.raises(ValueError, match="fixed point"):
        polynomial.evaluate_sin_or_cos("exact", np.float32([0.5]), np.array([True]))
    u, pick = np.float32([0.25, 0.5]), np.array([True, False])
    with ff.count_cycles() as merged:
        polynomial.evaluate_sin_or_cos(variant, u, pick)
    with ff.count_cycles() as both:
        polynomial.evaluate("sin", variant, u)
        polynomial.evaluate("cos", variant, u)
    assert merged.cycles < both.cycles


# -- flush-to-zero multiplies (Table 3's cheaper routine; the bits must not change) ---------
def _with_tiny(u, lo, hi):
    """u plus tiny and subnormal values of both signs that lie in [lo, hi]."""
    tiny = np.array([1e-45, 1e-40, 2.0 ** -126, 1e-30, 2.0 ** -63, 2.0 ** -64, 1e-19,
                     2.0 ** -42, 1e-12, 2.0 ** -24], np.float32)
    t = np.concatenate([tiny, -tiny])
    return np.concatenate([u, t[(t >= lo) & (t <= hi)]]).astype(np.float32)


@pytest.mark.parametrize("name,variant", KERNELS)
def test_ftz_horner_gives_the_same_bits(name, variant, rng, h):
    """The Horner lemma (polynomial.check_ftz_horner): x*x and the Horner multiplies flushed
    to zero change no result bit, tiny and subnormal arguments included."""
    lo, hi = polynomial.domain(name, variant)
    u = _with_tiny(_sample(name, variant, rng, 20_000), lo, hi)
    got = polynomial.evaluate(name, variant, u, ftz="horner").to_numpy()
    assert h.same_bits(got, polynomial.evaluate(name, variant, u).to_numpy())


@pytest.mark.parametrize("variant", ["fast"])
def test_ftz_horner_merged_sin_cos_gives_the_same_bits(variant, rng, h):
    """The merged sin/cos pass with ftz="horner" (what mathlib.sin/cos run) == the IEEE pass
    == fitting's reference evaluator, lane by lane, tiny and subnormal arguments included."""
    lo, hi = polynomial.domain("sin", variant)
    u = _with_tiny(_sample("sin", variant, rng, 20_000), lo, hi)
    u = np.concatenate([u, [0.0, -0.0]]).astype(np.float32)
    want_sin = rng.integers(0, 2, u.size).astype(bool)
    got = polynomial.evaluate_sin_or_cos(variant, u, want_sin, ftz="horner").to_numpy()
    assert h.same_bits(got, polynomial.evaluate_sin_or_cos(variant, u, want_sin).to_numpy())
    ref = np.where(want_sin, reference.evaluate(polynomial.kernel("sin", variant), u),
                   reference.evaluate(polynomial.kernel("cos", variant), u))
    assert h.same_bits(got, ref)
    with pytest.raises(ValueError, match="ftz"):
        polynomial.evaluate_sin_or_cos(variant, u, want_sin, ftz="all")


def test_ftz_all_exp2_kernels_give_the_same_bits(rng, h):
    """1 + u*P(u): the flushed product is absorbed by 1 (subnormal u included)."""
    for variant in ("exact", "fast"):
        u = _with_tiny(rng.uniform(-0.5, 0.5, 50_000).astype(np.float32), -0.5, 0.5)
        got = polynomial.evaluate("exp2", variant, u, ftz="all").to_numpy()
        assert h.same_bits(got, reference.evaluate(polynomial.kernel("exp2", variant), u))


def test_ftz_levels_are_checked():
    u = np.float32([0.25])
    with pytest.raises(ValueError, match="ftz must be one of"):
        polynomial.evaluate("sin", "exact", u, ftz=True)
    with pytest.raises(ValueError, match="ftz='all' is defined"):
        polynomial.evaluate("sin", "exact", u, ftz="all")
    with pytest.raises(ValueError, match="ftz False or 'horner'"):
        polynomial.evaluate_sin_or_cos("fast", u, np.array([True]), ftz="all")


def test_ftz_multiplies_are_cheaper():
    u = ff.Float.from_float(np.float32([0.25]))
    cyc = {}
    for level in (False, "horner"):
        with ff.count_cycles() as c:
            polynomial.evaluate("tan", "exact", u, ftz=level)
        cyc[level] = c.cycles
    assert cyc["horner"] < cyc[False]

"""mathlib.blocks: the blocked evaluation of the math functions gives the bits of one call
(every function, both variants, arrays that are not a multiple of the block, 2-D shapes,
broadcast arguments) and charges the cycles of one call when cycles are counted."""
from __future__ import annotations

import zlib

import numpy as np
import pytest

import fixedfloat as ff
import mathlib
from mathlib.blocks import BLOCK

N = 2 * BLOCK + 123                 # three blocks, the last one short


def _arg(name, rng, shape):
    lo, hi = mathlib.DOMAINS[name]
    lo, hi = max(lo, -1e4), min(hi, 1e4)
    return rng.uniform(lo, hi, shape).astype(np.float32)


def _args(name, rng):
    if name == "atan2":                                   # broadcast: (2, N) with (N,)
        return (rng.uniform(-10, 10, (2, N)).astype(np.float32),
                rng.uniform(-10, 10, N).astype(np.float32))
    if name == "pow":
        return (rng.uniform(0.0, 10, (N, 1)).astype(np.float32).repeat(2, 1),
                rng.uniform(-8, 8, (N, 2)).astype(np.float32))
    return (_arg(name, rng, (N // 3, 3)),)


@pytest.mark.parametrize("variant", ["exact", "fast"])
@pytest.mark.parametrize("name", sorted(mathlib.FUNCTIONS))
def test_blocked_bits_equal_one_call(name, variant):
    rng = np.random.default_rng(zlib.crc32(f"{name} {variant}".encode()))
    args = [ff.Float.from_float(a) for a in _args(name, rng)]
    fn = mathlib.FUNCTIONS[name]
    one = getattr(fn, "__wrapped__", fn)
    with ff.engine("fast"):
        got = fn(*args, variant=variant)
        want = one(*args, variant=variant)
    assert got.bits.shape == want.bits.shape
    bad = np.flatnonzero(got.bits.reshape(-1) != want.bits.reshape(-1))
    assert bad.size == 0, f"{name} {variant}: {bad.size} lanes differ, first at {bad[:5]}"


def test_counted_calls_are_not_blocked():
    x = ff.Float.from_float(np.linspace(-3, 3, BLOCK + 5, dtype=np.float32))
    one = mathlib.FUNCTIONS["sin"].__wrapped__
    with ff.engine("fast"):
        with ff.count_cycles() as blocked_count:
            mathlib.sin(x)
        with ff.count_cycles() as one_count:
            one(x)
    assert blocked_count.cycles == one_count.cycles > 0


def test_variant_by_position_and_checked():
    x = ff.Float.from_float(np.linspace(0.1, 3, BLOCK + 5, dtype=np.float32))
    y = ff.Float.from_float(np.linspace(-2, 2, BLOCK + 5, dtype=np.float32))
    with ff.engine("fast"):
        assert np.array_equal(mathlib.pow(x, y, "fast").bits, mathlib.pow(x, y, variant="fast").bits)
        assert np.array_equal(mathlib.log(x, "fast").bits,
                              mathlib.FUNCTIONS["log"].__wrapped__(x, variant="fast").bits)
        with pytest.raises(ValueError):
            mathlib.log(x, "precise")
        with pytest.raises(TypeError):
            mathlib.log(x, "fast", "exact")

"""6. Table 2 fixed-point cycle counts, derived from fixedfloat.costs.MICRO_OP_CYCLES
and the algorithms documented there (never from running the code)."""

from __future__ import annotations

import numpy as np
import pytest

import fixedfloat as ff
from fixedfloat.costs import CLOCK_HZ, MICRO_OP_CYCLES as C, cycles_to_us


def cycles_of(fn, engine):
    with ff.engine(engine), ff.count_cycles() as c:
        fn()
    return c.cycles, dict(c.by_micro)


def u(size, n=4):
    f = ff.FixedFormat(size, 0, False)
    return ff.Fixed.from_raw(np.arange(n) + 1, f), f


@pytest.mark.parametrize("engine", ["fast", "microcode"])
@pytest.mark.parametrize("size", [16, 32])
def test_add_cost(size, engine):
    """n-byte add: one add (2 reads + 1 write) per byte plus one carry clear."""
    x, f = u(size)
    nbytes = size // 8
    want = nbytes * C["add"] + C["flag"]
    assert want == {16: 7, 32: 13}[size]            # Table 2: 0.07 us, 0.13 us
    got, micro = cycles_of(lambda: ff.add(x, x, out=f), engine)
    assert got == want
    assert micro == {"add": nbytes * C["add"], "flag": C["flag"]}
    assert cycles_to_us(got, CLOCK_HZ) == pytest.approx({16: 0.07, 32: 0.13}[size])


@pytest.mark.parametrize("engine", ["fast", "microcode"])
def test_sub_cost_16(engine):
    x, f = u(16)
    got, _ = cycles_of(lambda: ff.sub(x, x, out=f), engine)
    assert got == 2 * C["sub"] + C["flag"]


@pytest.mark.xfail(strict=True, reason="documented 50 = 4 mac + 2 store; library charges an "
                   "extra const (51) -- lead to decide")
@pytest.mark.parametrize("engine", ["fast", "microcode"])
def test_mul_cost_16(engine):
    """Calibration row: 16x16 multiply = 4 partial products x mac + 2 row-carry stores = 50."""
    x, _ = u(16)
    want = 4 * C["mac"] + 2 * C["store"]
    assert want == 50
    got, _ = cycles_of(lambda: x * x, engine)
    assert got == want


@pytest.mark.xfail(strict=True, reason="documented 16 * (2 divstep + 2 shift1) = 160; library "
                   "charges 167 (final quotient shift, flags, const) -- lead to decide")
@pytest.mark.parametrize("engine", ["fast", "microcode"])
def test_div_cost_16(engine):
    """Unsigned 16-bit divide: per quotient bit, one divstep per remainder byte and one
    shift1 per dividend byte: 16 * (2*3 + 2*2) = 160 (Table 2's 1.60 us)."""
    x, _ = u(16)
    want = 16 * (2 * C["divstep"] + 2 * C["shift1"])
    assert want == 160
    got, _ = cycles_of(lambda: x / x, engine)
    assert got == want


def test_cost_table_rule():
    """The entries the memory-access rule fixes (one cycle per byte read/written)."""
    assert (C["add"], C["sub"], C["flag"], C["divstep"], C["shift1"], C["store"]) == (3, 3, 1, 3, 2, 1)
    assert C["mac"] == 12

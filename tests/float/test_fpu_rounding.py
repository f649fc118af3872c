"""fixedfloat/fpu_rounding.py: the FPU's directed rounding around one numpy call (the bits of
the carrier plan that uses it are checked against the exact references in test_carrier.py)."""
import numpy as np
import pytest

from fixedfloat import fpu_rounding

needs_fpu = pytest.mark.skipif(not fpu_rounding.available(),
                               reason="no fesetround for this CPU's directions here")


@needs_fpu
def test_nearest_even_is_back_after_a_call_that_raises():
    def boom(x):
        np.add(x, x)
        raise RuntimeError("inside")
    with pytest.raises(RuntimeError):
        fpu_rounding.rounded("up", boom, np.ones(4, np.float32))
    one, tiny = np.float32(1.0), np.float32(2.0 ** -24)
    assert one + tiny == one and (one + np.float32(2.0 ** -23)) != one   # nearest-even again


@needs_fpu
@pytest.mark.parametrize("mode,want", [("zero", 0x3F7FFFFF), ("down", 0x3F7FFFFF), ("up", 0x3F800000)])
def test_directions_on_a_long_array(mode, want):
    # 1 - 2^-30 lies strictly between 1 - 2^-24 and 1 (the vector loop, not only the scalar one)
    x, y = np.ones(4099, np.float32), np.full(4099, 2.0 ** -30, np.float32)
    r = fpu_rounding.rounded(mode, np.subtract, x, y).view(np.uint32)
    assert (r == want).all()


def test_the_environment_turns_it_off(monkeypatch):
    monkeypatch.setenv("FIXEDFLOAT_NO_FPU_ROUNDING", "1")
    assert not fpu_rounding.available()

"""pfman.host arithmetic: binary32 for float, exact floor+wrap for fixed."""

from fractions import Fraction

import numpy as np

from pfman import host as h
from pfman.types import FLOAT, FixedFormat, Type

F = Type(FLOAT)
F3 = Type(FLOAT, (3,))
Q = Type(FixedFormat(8, 4))          # fixed<8,4>: [-8, 8) in steps of 1/16


def test_float_ops_round_to_binary32():
    a, b = h.value(0.1, F), h.value(0.2, F)
    assert isinstance(a, np.float32)
    assert h.arith("add", F, a, b) == np.float32(0.1) + np.float32(0.2)
    assert h.arith("div", F, h.value(1, F), h.value(3, F)) == np.float32(1) / np.float32(3)
    v = h.arith("mul", F3, h.value((1, 2, 3), F3), h.value(0.5, F))   # scalar broadcast
    assert v.tolist() == [0.5, 1.0, 1.5]
    m = h.arith("mod", F, h.value(-1.25, F), h.value(1, F))
    assert m == np.float32(0.75)                                         # a - b*floor(a/b)


def test_fixed_ops_floor_and_wrap():
    x = h.value(Fraction(3, 32), Q)                 # 3/32 floors to 1/16
    assert x == Fraction(1, 16)
    assert h.value(-0.03, Q) == Fraction(-1, 16)    # floor, not toward zero
    big = h.arith("mul", Q, h.value(4, Q), h.value(2.5, Q))   # 10 wraps to 10 - 16 = -6
    assert big == -6
    assert h.arith("div", Q, h.value(1, Q), h.value(0, Q)) == 0


def test_compare_logic_and_calls():
    assert h.compare("lt", h.value(1, F), h.value(2, F)) is True
    assert h.compare("ne", "abc", "") is True and h.compare("eq", "", "") is True
    assert h.logic("and", True, False) is False and h.logic("not", False) is True
    assert h.call("cos", F, h.value(0, F)) == np.float32(1)
    n = h.call("normalize", F3, h.value((3, 0, 4), F3))
    assert np.allclose(n, [0.6, 0, 0.8]) and n.dtype == np.float32
    assert h.broadcast_value(h.value((1, 2, 3), F3), 2) == 3.0
    assert h.broadcast_value(h.value(0.5, F), 1) == 0.5              # a scalar repeats


def test_fixed_helpers_are_exact_then_floored_and_wrapped():
    Q3 = Type(FixedFormat(8, 4), (3,))
    assert h.call("min", Q, Fraction(1, 2), Fraction(-3, 4)) == Fraction(-3, 4)
    assert h.call("floor", Q, Fraction(-5, 4)) == -2
    assert h.call("mod", Q, Fraction(-5, 4), Fraction(1)) == Fraction(3, 4)    # the sign of b
    assert h.call("sign", Q, Fraction(-1, 16)) == -1
    assert h.call("clamp", Q3, (Fraction(1), Fraction(3), Fraction(-9)), Fraction(0),
                  Fraction(2)) == (1, 2, 0)
    assert h.call("max", Q, Fraction(7), Fraction(9)) == 9 - 16      # 9 wraps in fixed<8,4>

"""fixedfloat.flags: per-lane boolean algebra on conditions, charged as PE flag ops."""
import itertools

import numpy as np
import pytest

import fixedfloat as ff

FLAG = ff.MICRO_OP_CYCLES["flag"]
A = np.array([0, 0, 1, 1], bool)
B = np.array([0, 1, 0, 1], bool)
C = np.array([1, 0, 1, 0], bool)


@pytest.mark.parametrize("engine", ff.ENGINES)
def test_truth_tables_and_cycles(engine):
    cases = [  # (call, expected lanes from Python's own and/or/xor/not, flag ops)
        (lambda: ff.flag_not(A), [not a for a in A], 1),
        (lambda: ff.flag_and(A, B), [a and b for a, b in zip(A, B)], 1),
        (lambda: ff.flag_or(A, B), [a or b for a, b in zip(A, B)], 1),
        (lambda: ff.flag_xor(A, B), [a != b for a, b in zip(A, B)], 1),
        (lambda: ff.flag_and(A, B, C), [a and b and c for a, b, c in zip(A, B, C)], 2),
        (lambda: ff.flag_or(A, B, C), [a or b or c for a, b, c in zip(A, B, C)], 2),
    ]
    with ff.engine(engine):
        for call, want, ops in cases:
            with ff.count_cycles() as c:
                got = call()
            assert got.dtype == bool and got.tolist() == want
            assert c.cycles == ops * FLAG and c.by_micro == {"flag": ops * FLAG}


def test_broadcasting_python_bools_and_01_integers():
    m = np.array([[True], [False]])
    assert ff.flag_and(m, np.array([True, False, True])).shape == (2, 3)
    assert ff.flag_or(False, np.array([0, 1], np.uint8)).tolist() == [False, True]
    for a, b in itertools.product([False, True], repeat=2):
        assert bool(ff.flag_xor(a, b)) == (a != b)


def test_bad_conditions_raise():
    with pytest.raises(TypeError, match="dtype float64"):
        ff.flag_and(np.array([0.5]), A[:1])
    with pytest.raises(TypeError, match="0/1"):
        ff.flag_not(np.array([2]))

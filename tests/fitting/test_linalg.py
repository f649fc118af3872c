"""fitting.linalg against exact rational arithmetic and numpy's own routines."""
from fractions import Fraction

import numpy as np
import pytest

from fitting import linalg
from fitting.pcg64 import PCG64Stream


def test_qr_reconstructs_and_is_orthonormal():
    rng = np.random.default_rng(3)
    A = rng.standard_normal((300, 7))
    Q, R = linalg.qr(A)
    assert np.all(np.diag(R) > 0) and np.allclose(np.tril(R, -1), 0)
    np.testing.assert_allclose(Q @ R, A, atol=1e-13)
    np.testing.assert_allclose(Q.T @ Q, np.eye(7), atol=1e-14)
    with pytest.raises(np.linalg.LinAlgError, match="column 2"):
        linalg.qr(np.stack([A[:, 0], A[:, 1], A[:, 0] + A[:, 1]], axis=1))


def test_dot_matvec_and_solve_exactly_rounded():
    rng = np.random.default_rng(4)
    a, b = rng.standard_normal(1000), rng.standard_normal(1000)
    exact = sum(Fraction(float(x * y)) for x, y in zip(a, b))   # products as rounded, summed exactly
    assert linalg.dot(a, b) == float(exact)
    A = rng.standard_normal((50, 4))
    x = rng.standard_normal(4)
    want = A[:, 0] * x[0] + A[:, 1] * x[1] + A[:, 2] * x[2] + A[:, 3] * x[3]
    assert np.array_equal(linalg.matvec(A, x), want)
    R = np.triu(rng.standard_normal((5, 5))) + 5 * np.eye(5)
    y = rng.standard_normal(5)
    np.testing.assert_allclose(R @ linalg.solve_upper(R, y), y, atol=1e-14)


def test_linspace_is_numpys_formula():
    for a, b, n in [(0.0, 1.0, 11), (-0.7, 0.3, 60001), (5.0, 1061752795.0, 524288)]:
        assert np.array_equal(linalg.linspace(a, b, n), np.linspace(a, b, n))


@pytest.mark.parametrize("seed", [0, 1998, 2 ** 40 + 3])
def test_pcg64_stream_is_numpys(seed):
    # fitting.measure.sample draws from this fixed copy of numpy's stream
    rng, ours = np.random.default_rng(seed), PCG64Stream(seed)
    for a, b, n in [(0, 0x3F490FDC, 777), (0x80000000, 0xBF000001, 300), (7, 8, 3), (0, 3, 500)]:
        assert np.array_equal(ours.integers(a, b, n), rng.integers(a, b, n, dtype=np.uint64))

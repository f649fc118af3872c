import numpy as np

from fitting.ulp import inv_ulp32, ulp32, ulp_error


def test_ulp_of_binade_of_exact_value():
    assert ulp32(np.array([1.0]))[0] == 2.0 ** -23
    # just below 1: binade [1/2, 1) even though it rounds to 1.0f
    assert ulp32(np.array([1.0 - 2.0 ** -30]))[0] == 2.0 ** -24
    assert ulp32(np.array([-3.0]))[0] == 2.0 ** -22
    assert ulp32(np.array([0.0]))[0] == 2.0 ** -149
    assert ulp32(np.array([2.0 ** -130]))[0] == 2.0 ** -149


def test_matches_np_spacing_away_from_powers_of_two():
    rng = np.random.default_rng(0)
    v = rng.uniform(-10, 10, 10000).astype(np.float32)
    v = v[np.abs(v) > 1e-30]
    assert np.array_equal(ulp32(v.astype(np.float64)), np.abs(np.spacing(v)).astype(np.float64))
    assert np.array_equal(inv_ulp32(v.astype(np.float64)), 1.0 / ulp32(v.astype(np.float64)))


def test_ulp_error():
    f = np.array([1.0 + 2.0 ** -25])
    assert ulp_error(np.array([1.0], dtype=np.float32), f)[0] == 0.25

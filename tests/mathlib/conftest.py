"""Shared helpers of the mathlib tests: references that share no code with mathlib."""
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from fitting.ulp import ulp_error  # measurement only, not the code under test

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "reference"))
from exact_eval import pi_fraction  # noqa: E402  (the exact references of tests/reference)


PI = pi_fraction(120)   # Gauss-Legendre in decimal, independent of mathlib's constant


def f32(values) -> np.ndarray:
    return np.asarray(values, dtype=np.float32)


def from_bits(bits) -> np.ndarray:
    return np.asarray(bits, dtype=np.uint32).view(np.float32)


def random_finite(rng, n: int, max_bits: int = 0x7F7FFFFF, signed: bool = True) -> np.ndarray:
    """n binary32 values uniform over the bit patterns 0..max_bits (all binades equally)."""
    b = rng.integers(0, max_bits + 1, n, dtype=np.int64).astype(np.uint32)
    if signed:
        b |= (rng.integers(0, 2, n).astype(np.uint32) << 31)
    return b.view(np.float32)


def same_bits(a, b) -> bool:
    return np.array_equal(np.asarray(a).view(np.uint32), np.asarray(b).view(np.uint32))


@pytest.fixture
def rng():
    return np.random.default_rng(20260)


@pytest.fixture
def h():
    """The helpers above, for the test modules (test files do not import conftest)."""
    return SimpleNamespace(PI=PI, f32=f32, from_bits=from_bits, random_finite=random_finite,
                           same_bits=same_bits, ulp_error=ulp_error)

"""Exact constants of the math library, computed in Python integers (no floating point).

``pi_scaled(bits)`` = floor(pi 2^bits) (Machin's formula); ``fixed_pi(n, d, fmt)`` the
fixed-point constant floor(n/d pi 2^exp) in ``fmt`` (an angle the results are built on).
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from fixedfloat import Fixed, FixedFormat

__all__ = ["pi_scaled", "fixed_pi"]


def _arctan_inv(n: int, scale: int) -> int:
    """floor-ish(arctan(1/n) * 2^scale) by the Taylor series in integers (error < terms)."""
    total, term, k, sign = 0, (1 << scale) // n, 1, 1
    n2 = n * n
    while term:
        total += sign * (term // k)
        term //= n2
        k += 2
        sign = -sign
    return total


@lru_cache(maxsize=None)
def pi_scaled(bits: int) -> int:
    """floor(pi * 2^bits), from Machin's formula pi = 16 atan(1/5) - 4 atan(1/239) computed
    with 32 guard bits (the truncation error of the series is far below 2^-32)."""
    g = bits + 32
    pi_g = 16 * _arctan_inv(5, g) - 4 * _arctan_inv(239, g)
    return pi_g >> 32


def fixed_pi(num: int, den: int, fmt: FixedFormat) -> Fixed:
    """floor(num/den * pi * 2^fmt.exp) as a scalar ``Fixed`` of ``fmt`` (den a power of two;
    the floor of the exact value: pi's own truncation sits 32 bits further down)."""
    shift = den.bit_length() - 1
    if den != 1 << shift:
        raise ValueError(f"fixed_pi: den must be a power of two, got {den}")
    return Fixed.from_raw(np.array(num * pi_scaled(fmt.exp + 32) >> (32 + shift)), fmt)

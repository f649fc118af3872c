"""numpy's IEEE hardware types as references for round-to-nearest-even without flush-to-zero:
binary16 (numpy float16: each op in float32 and rounded once to float16, exact because
float32 has 24 >= 2*11 + 2 bits, the condition for innocuous double rounding of + - * / sqrt),
binary32 (float32) and binary64 (float64), NaNs by the CPU's rule (x86: the first NaN operand
quieted, the default NaN for an invalid operation).  Shares no code with fixedfloat.

One exception, found by the verification runner: numpy's float16 loops compute in C on
float32 values, and the compiler may swap the operands of a commutative + or *, so when both
operands of a binary16 add or mul are NaNs the payload numpy keeps is the second's.  ``op``
marks those cases (``loose``): any NaN is accepted there.
"""
from __future__ import annotations

import numpy as np

TYPES = {16: (np.float16, np.uint16), 32: (np.float32, np.uint32), 64: (np.float64, np.uint64)}
UFUNCS = {"add": np.add, "sub": np.subtract, "mul": np.multiply, "div": np.divide}


def has(exp_bits: int, man_bits: int) -> bool:
    """Whether numpy has this format as a hardware type."""
    return (exp_bits, man_bits) in ((5, 10), (8, 23), (11, 52))


def _isnan(bits, exp_bits, man_bits):
    mag = np.asarray(bits).astype(np.uint64) & np.uint64((1 << (exp_bits + man_bits)) - 1)
    return mag > np.uint64(((1 << exp_bits) - 1) << man_bits)


def op(name: str, a: np.ndarray, b, exp_bits: int, man_bits: int):
    """(result encodings as uint64, ``loose`` mask) of ``name`` on the encodings ``a`` (and
    ``b``), nearest-even; ``loose`` marks where only "some NaN" is the reference."""
    width = 1 + exp_bits + man_bits
    ft, ut = TYPES[width]
    x = np.asarray(a).astype(ut).view(ft)
    with np.errstate(all="ignore"):
        if name == "sqrt":
            r = np.sqrt(x)
        else:
            r = UFUNCS[name](x, np.asarray(b).astype(ut).view(ft))
    loose = np.zeros(r.shape, bool)
    if width == 16 and name in ("add", "mul"):
        loose = _isnan(a, exp_bits, man_bits) & _isnan(b, exp_bits, man_bits)
    return r.view(ut).astype(np.uint64), loose

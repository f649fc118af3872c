"""The CPU's own directed rounding: numpy float32 / float64 + - * / sqrt rounded toward zero,
-inf or +inf by the floating-point unit, for the fast engine's carrier paths.

IEEE 754 defines the result of + - * / and sqrt in each of its rounding directions exactly,
so every conforming CPU gives the same bits; numpy's ufunc loops for these are single
hardware instructions, which round in the direction the thread's floating-point control
register (x86 MXCSR, Arm FPCR) selects; so do its float64 -> float32 casts.  ``rounded(mode, fn, *args)`` sets it with C99's
``fesetround`` (through ctypes), calls ``fn`` and restores the previous direction, in the
calling thread only (the register is per thread), even if ``fn`` raises.

``available()`` says whether this works here: libm must export ``fesetround`` for this
machine's direction constants, and a self-check must pass -- one case per op, dtype and
direction whose rounded bits are known exactly (``_CHECKS``), on short and long arrays (the
scalar and the vector loops).  Where it fails, the carrier uses its exact residuals instead
(``float_carrier.plan``): the bits are the same, only slower.  ``FIXEDFLOAT_NO_FPU_ROUNDING=1``
in the environment turns it off (tests run both ways).
"""
from __future__ import annotations

import ctypes
import ctypes.util
import os
import platform
from functools import lru_cache

import numpy as np

__all__ = ["MODES", "available", "rounded"]

#: the rounding modes the FPU has besides nearest-even
MODES = ("zero", "down", "up")

# fenv.h's direction constants per architecture
_FE = {
    "x86": {"nearest": 0x000, "down": 0x400, "up": 0x800, "zero": 0xC00},
    "arm64": {"nearest": 0x000000, "up": 0x400000, "down": 0x800000, "zero": 0xC00000},
}
_ARCH = {"x86_64": "x86", "amd64": "x86", "i386": "x86", "i686": "x86",
         "aarch64": "arm64", "arm64": "arm64"}


def _libm():
    name = ctypes.util.find_library("m")
    if name is None:
        return None
    try:
        lib = ctypes.CDLL(name)
        get, set_ = lib.fegetround, lib.fesetround
    except (OSError, AttributeError):
        return None
    get.restype, get.argtypes = ctypes.c_int, []
    set_.restype, set_.argtypes = ctypes.c_int, [ctypes.c_int]
    return get, set_


_LIB = _libm()
_CONST = _FE.get(_ARCH.get(platform.machine().lower(), ""))


def _call(mode: str, fn, args):
    get, set_ = _LIB
    old = get()
    if set_(_CONST[mode]) != 0:
        raise OSError(f"fesetround refused the {mode!r} direction")
    try:
        return fn(*args)
    finally:
        set_(old)


def rounded(mode: str, fn, *args):
    """``fn(*args)`` with the CPU rounding toward ``mode`` ("zero", "down", "up"); only
    meaningful where ``available()``."""
    return _call(mode, fn, args)


# (op, dtype, x, y, {mode: expected bits}): exact by hand.  1 + 2^-30 etc. lie strictly
# between two neighbours; (1 + u)^2 = 1 + 2u + u^2; 1/3 and sqrt(2) are irrational or
# inexact with known truncations.
_U32 = 2.0 ** -23
_CHECKS = [
    ("add", np.float32, 1.0, 2.0 ** -30, {"zero": 0x3F800000, "down": 0x3F800000, "up": 0x3F800001}),
    ("sub", np.float32, 1.0, 2.0 ** -30, {"zero": 0x3F7FFFFF, "down": 0x3F7FFFFF, "up": 0x3F800000}),
    ("sub", np.float32, -1.0, 2.0 ** -30, {"zero": 0xBF800000, "down": 0xBF800001, "up": 0xBF800000}),
    ("mul", np.float32, 1.0 + _U32, 1.0 + _U32, {"zero": 0x3F800002, "down": 0x3F800002, "up": 0x3F800003}),
    ("mul", np.float32, -(1.0 + _U32), 1.0 + _U32, {"zero": 0xBF800002, "down": 0xBF800003, "up": 0xBF800002}),
    ("div", np.float32, 1.0, 3.0, {"zero": 0x3EAAAAAA, "down": 0x3EAAAAAA, "up": 0x3EAAAAAB}),
    ("sqrt", np.float32, 2.0, None, {"zero": 0x3FB504F3, "down": 0x3FB504F3, "up": 0x3FB504F4}),
    ("add", np.float64, 1.0, 2.0 ** -60, {"zero": 0x3FF0000000000000, "down": 0x3FF0000000000000,
                                          "up": 0x3FF0000000000001}),
    ("sub", np.float64, -1.0, 2.0 ** -60, {"zero": 0xBFF0000000000000, "down": 0xBFF0000000000001,
                                           "up": 0xBFF0000000000000}),
    ("div", np.float64, 1.0, 3.0, {"zero": 0x3FD5555555555555, "down": 0x3FD5555555555555,
                                   "up": 0x3FD5555555555556}),
    ("sqrt", np.float64, 2.0, None, {"zero": 0x3FF6A09E667F3BCC, "down": 0x3FF6A09E667F3BCC,
                                     "up": 0x3FF6A09E667F3BCD}),
]
_UFUNCS = {"add": np.add, "sub": np.subtract, "mul": np.multiply, "div": np.divide,
           "sqrt": np.sqrt}


# float64 -> float32 casts (``float_convert`` rounds exact float64 values to binary32 so):
# +-(1 + 2^-30) lies strictly between two binary32 neighbours
_CAST_CHECKS = [(1.0 + 2.0 ** -30, {"zero": 0x3F800000, "down": 0x3F800000, "up": 0x3F800001}),
                (-1.0 - 2.0 ** -30, {"zero": 0xBF800000, "down": 0xBF800001, "up": 0xBF800000})]


def _self_check() -> bool:
    for x, want in _CAST_CHECKS:
        for n in (1, 1000):
            for mode, bits in want.items():
                r = rounded(mode, np.ndarray.astype, np.full(n, x), np.float32)
                if not (r.view(np.uint32) == bits).all():
                    return False
    for op, dt, x, y, want in _CHECKS:
        for n in (1, 1000):
            args = [np.full(n, x, dt)] + ([] if y is None else [np.full(n, y, dt)])
            for mode, bits in want.items():
                with np.errstate(all="ignore"):
                    r = rounded(mode, _UFUNCS[op], *args)
                if not (r.view(np.uint32 if dt is np.float32 else np.uint64) == bits).all():
                    return False
    # and nearest-even is back
    return bool(np.float32(1.0) + np.float32(2.0 ** -24) == np.float32(1.0)) and \
        _LIB[0]() == _CONST["nearest"]


@lru_cache(maxsize=None)
def _works() -> bool:
    if _LIB is None or _CONST is None or _LIB[0]() != _CONST["nearest"]:
        return False
    try:
        return _self_check()
    except OSError:
        return False


def available() -> bool:
    """Whether ``rounded`` gives the CPU's directed rounding here (module docstring)."""
    return os.environ.get("FIXEDFLOAT_NO_FPU_ROUNDING", "") in ("", "0") and _works()

"""mathlib: binary32 math functions built from fixedfloat ops (seed 6.1.4, Table 3).

Every function takes a binary32 ``Float`` (or anything numpy converts to float32), returns a
binary32 ``Float``, and has an ``variant="exact"`` (within float precision) and a
``variant="fast"`` (value and first derivative matched at the ends of the reduced range)
form; any other variant raises ValueError.  Cycles come from the fixedfloat cost table and do
not depend on the data (every path is computed and selected per lane).

Registry for the reports:
    FUNCTIONS  name -> callable(x, variant="exact")  (atan2 takes (y, x), pow takes (x, y))
    DOMAINS    name -> (lo, hi), the stated valid domain of each function (floats)
"""
from __future__ import annotations

import importlib

from .polynomial import VARIANTS, check_variant, evaluate, kernel

FUNCTIONS: dict = {}
DOMAINS: dict = {}
__all__ = ["FUNCTIONS", "DOMAINS", "VARIANTS", "check_variant", "evaluate", "kernel"]

for _m in (importlib.import_module(f".{_name}", __name__)
           for _name in ("trig", "inverse_trig", "exponential", "shading", "cellnoise")):
    FUNCTIONS.update(_m.FUNCTIONS)
    DOMAINS.update(_m.DOMAINS)
    for _name in _m.__all__:
        globals()[_name] = getattr(_m, _name)
        __all__.append(_name)
del _m, _name


def __getattr__(name):
    """``mathlib.noise`` is imported lazily (it is large and the reports may not need it)."""
    if name == "noise":
        return importlib.import_module(".noise", __name__)
    raise AttributeError(f"module 'mathlib' has no attribute {name!r}")

"""Spec fields the campaign kinds share: name lists, rounding modes, engine and reference."""
from __future__ import annotations

import importlib

from ..engine import ENGINES

_rounding = importlib.import_module("fixedfloat.rounding")   # the module, not the context manager
#: modes whose result depends on more than the mode's name (a caller-given seed)
SEEDED_MODES = _rounding.SEEDED_MODES


def names(values, allowed, what) -> list:
    """A comma-separated string or a list, each in ``allowed`` (ValueError naming the first
    that is not); "all" (alone) means every allowed name."""
    if isinstance(values, str):
        values = [v.strip() for v in values.split(",") if v.strip()]
    if list(values) == ["all"]:
        return list(allowed)
    bad = [v for v in values if v not in allowed]
    if bad:
        raise ValueError(f"unknown {what} {bad[0]!r}; expected one of {', '.join(allowed)}")
    return list(values)


def rounding_modes() -> tuple:
    """``fixedfloat.ROUNDING_MODES`` as it is now (other branches add modes)."""
    return tuple(importlib.import_module("fixedfloat").ROUNDING_MODES)


def common(out: dict, ops, against, default_against: str, default_cases: int) -> dict:
    """Fill ``ops``, ``modes``, ``against``, ``engine``, ``exhaustive``, ``cases`` of ``out``.
    Against the other engine the engine under test is the fast one."""
    out["ops"] = names(out.get("ops", list(ops)), ops, "op")
    out["modes"] = names(out.get("modes", "all"), rounding_modes(), "rounding mode")
    out["against"] = names([out.get("against", default_against)], against, "against")[0]
    out["engine"] = names([out.get("engine", "fast")], ENGINES, "engine")[0]
    if out["against"] == "microcode" and out["engine"] == "microcode":
        out["engine"] = "fast"
    out["exhaustive"] = bool(out.get("exhaustive", False))
    out["cases"] = int(out.get("cases", default_cases))
    return out

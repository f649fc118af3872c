"""A campaign: a JSON-able spec, its kind, its fingerprint.

A spec is a plain dict: ``{"kind": "ops" | "fixed" | "math", ...}`` plus the kind's own
fields (``ops.normalize``, ``fixed_ops.normalize``, ``math_sweep.normalize``) and the common
ones below.  ``normalize`` fills the defaults in and resolves "all" (the rounding modes of
``fixedfloat.ROUNDING_MODES`` at run time), so the normalized spec says exactly what runs;
its ``fingerprint`` ties a checkpoint to it.

Common fields: ``chunk_size`` (cases per chunk; default per kind), ``seed`` (random cases),
``max_failures`` (failing cases kept per task), ``under_test`` (``hooks``).
"""
from __future__ import annotations

import hashlib
import json

from . import fixed_ops, math_sweep, ops

KINDS = {"ops": ops, "fixed": fixed_ops, "math": math_sweep}
DEFAULT_CHUNK = {"ops": 1 << 20, "fixed": 1 << 16, "math": 1 << 22}
DEFAULT_SEED = 19980719
COMMON = {"seed": DEFAULT_SEED, "max_failures": 10, "under_test": None}


def kind_module(spec: dict):
    kind = spec.get("kind")
    if kind not in KINDS:
        raise ValueError(f"unknown campaign kind {kind!r}; expected one of {', '.join(KINDS)}")
    return KINDS[kind]


def normalize(spec: dict) -> dict:
    """The spec with every default filled in (ValueError naming a bad field)."""
    mod = kind_module(spec)
    out = {**COMMON, "chunk_size": DEFAULT_CHUNK[spec["kind"]], **spec}
    out["chunk_size"] = int(out["chunk_size"])
    if out["chunk_size"] < 1:
        raise ValueError(f"chunk_size must be at least 1, got {out['chunk_size']}")
    out["seed"], out["max_failures"] = int(out["seed"]), int(out["max_failures"])
    return mod.normalize(out)


def canonical(spec: dict) -> str:
    return json.dumps(spec, sort_keys=True, separators=(",", ":"))


def fingerprint(spec: dict) -> str:
    """sha256 of the normalized spec's canonical JSON."""
    return hashlib.sha256(canonical(spec).encode()).hexdigest()

"""The ``under_test`` hook: verify another implementation than fixedfloat's engines.

A campaign's ``under_test`` names a callable as ``"package.module:attribute"``, imported in
every worker (so the module must be importable there).  For ``ops`` campaigns it is called
as ``fn(op, a, b, fmt, mode, ftz)`` with uint64 encoding arrays (``b`` None for sqrt) and
returns the result encodings; for ``fixed`` campaigns as ``fn(op, xs, fa, ys, fb, extra)``
returning ``(result_format, raws)``.  Tests use it to inject a deliberately broken
operation (and a worker that dies) and check that the runner catches and reports it.
"""
from __future__ import annotations

import importlib
from functools import lru_cache


@lru_cache(maxsize=None)
def load(target: str):
    """The callable ``"module:attribute"`` names; ValueError saying what is wrong."""
    mod, sep, attr = target.partition(":")
    if not sep or not mod or not attr:
        raise ValueError(f"under_test {target!r}: expected 'package.module:attribute'")
    try:
        fn = getattr(importlib.import_module(mod), attr)
    except (ImportError, AttributeError) as e:
        raise ValueError(f"under_test {target!r} cannot be loaded: {e}") from None
    if not callable(fn):
        raise ValueError(f"under_test {target!r} is not callable")
    return fn

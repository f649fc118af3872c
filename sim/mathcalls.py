"""The mathlib functions that ``MathCall`` and ``FixedMathCall`` instructions name.

``math_function(name)`` is ``mathlib.<name>`` (for a submodule, its function of
the same name: ``mathlib.noise.noise``), or ``MathFunctionError`` naming what
mathlib provides.  ``call_math(name, *args, variant="exact")`` runs it,
passing ``variant`` to the functions that have an exact and a fast form
(``mathlib.FUNCTIONS``) and not to the others (the shading helpers, noise).
This is the one statement of how the array calls mathlib; the host side of
pfman (``pfman.host``) calls it too, so a uniform call computes what the same
call computed varying does.  mathlib is imported on first use: importing sim
loads no mathlib.
"""
from __future__ import annotations


class MathFunctionError(LookupError):
    """A ``MathCall`` names a function mathlib does not (yet) provide."""


def math_function(name: str):
    """``mathlib.<name>``, or ``MathFunctionError`` naming what exists."""
    import mathlib
    try:
        fn = getattr(mathlib, name, None)
    except ImportError:
        fn = None
    if fn is not None and not callable(fn):       # a submodule (mathlib.noise.noise)
        fn = getattr(fn, name, None)
    if fn is None or not callable(fn):
        have = sorted(n for n in dir(mathlib) if not n.startswith("_")
                      and callable(getattr(mathlib, n)))
        raise MathFunctionError(f"mathlib has no function {name!r} (yet); it provides: "
                                f"{', '.join(have) or 'nothing'}")
    return fn


def has_variants(name: str) -> bool:
    """Does ``mathlib.<name>`` take ``variant=`` ("exact" or "fast")?"""
    import mathlib
    return name in getattr(mathlib, "FUNCTIONS", {})


def call_math(name: str, *args, variant: str = "exact"):
    """``mathlib.<name>(*args)``, with ``variant`` where the function has variants."""
    fn = math_function(name)
    return fn(*args, variant=variant) if has_variants(name) else fn(*args)

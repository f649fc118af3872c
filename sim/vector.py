"""Vector builtins and light models as compositions of binary32 ``Float`` ops.

Each function takes and returns lists of per-lane ``Float`` components (a
triple is ``[x, y, z]``, a scalar ``[v]``) and is a fixed sequence of
``fixedfloat`` ops, rounded to nearest even in the order written here, so
its cycles come from the cost table and do not depend on the data.  The
``VectorCall`` and ``LightModel`` instructions (``sim.isa``) run them; the
temporaries live in the scratch bytes the compiler reserves for calls
(``pfman.scratch.call_scratch_bytes``).

=================  ==========================================================
``dot(a, b)``      ``(a0*b0 + a1*b1) + a2*b2``
``cross(a, b)``    ``(a1*b2 - a2*b1, a2*b0 - a0*b2, a0*b1 - a1*b0)``
``length(a)``      ``sqrt(dot(a, a))``
``distance(a,b)``  ``length(a - b)``
``normalize(a)``   ``a / length(a)`` per component
``faceforward``    ``(n, i)``: ``n`` where ``dot(i, n) < 0`` else ``-n``
                   (Nref = n for the two-argument form)
``reflect(i, n)``  ``i - (2*dot(i, n))*n``
=================  ==========================================================

Light models (seed 6.1.5.1: one light's contribution inside the illum
stream; ``L`` points from the surface to the light, ``Cl`` its colour):

* ``ambient()``: ``Cl`` for an ambient light, else 0.
* ``diffuse(N)``: 0 for an ambient light, else ``Cl * max(0, normalize(L).N)``.
* ``specular(N, V, roughness)``: 0 for an ambient light, else
  ``Cl * pow(max(0, N.H), 1/roughness)`` with ``H = normalize(normalize(L) + V)``
  where ``normalize(L).N > 0`` and 0 elsewhere (RenderMan's cone of PI/2).
* ``phong(N, V, size)``: ``Cl * pow(max(0, R.normalize(L)), size)``,
  ``R = reflect(-normalize(V), N)``, same cone.
"""

from __future__ import annotations

import fixedfloat as ff
from fixedfloat import Float
from fixedfloat.where import where

from .mathcalls import call_math

VEC = list  # list[Float]


def _c(x: float, like: Float) -> Float:
    return Float.from_float(x, like.fmt)


def dot(a: VEC, b: VEC) -> VEC:
    return [(a[0] * b[0] + a[1] * b[1]) + a[2] * b[2]]


def cross(a: VEC, b: VEC) -> VEC:
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def length(a: VEC) -> VEC:
    return [ff.sqrt(dot(a, a)[0])]


def distance(a: VEC, b: VEC) -> VEC:
    return length([x - y for x, y in zip(a, b)])


def normalize(a: VEC) -> VEC:
    n = length(a)[0]
    return [x / n for x in a]


def faceforward(n: VEC, i: VEC, nref: VEC | None = None) -> VEC:
    d = dot(i, n if nref is None else nref)[0]
    front = d < _c(0.0, d)
    return [where(front, x, -x) for x in n]


def reflect(i: VEC, n: VEC) -> VEC:
    t = _c(2.0, i[0]) * dot(i, n)[0]
    return [x - t * y for x, y in zip(i, n)]


#: name -> function; the arities (triple arguments, result components) are
#: the instruction set's (``sim.isa.VECTOR_FUNCTIONS``).
FUNCTIONS = {"dot": dot, "cross": cross, "length": length, "distance": distance,
             "normalize": normalize, "faceforward": faceforward, "reflect": reflect}


def _pow(x: Float, y: Float, variant: str) -> Float:
    return call_math("pow", x, y, variant=variant)


def _zero3(like: Float) -> VEC:
    z = Float.from_float(0.0, like.fmt)
    return [Float(z.bits.repeat(like.bits.size).reshape(like.shape), like.fmt) for _ in range(3)]


def light_model(model: str, args: VEC, L: VEC, Cl: VEC, ambient_light: bool,
                variant: str = "exact") -> VEC:
    """One light's contribution to ``model`` (see module doc).  ``args`` are
    the model's arguments flattened (N as 3 components, V as 3, roughness 1);
    ``variant`` selects mathlib's exact or fast ``pow``."""
    if model == "ambient":
        return list(Cl) if ambient_light else _zero3(Cl[0])
    if ambient_light:
        return _zero3(Cl[0])
    N = args[0:3]
    Ln = normalize(L)
    d = dot(Ln, N)[0]
    zero = _c(0.0, d)
    if model == "diffuse":
        k = ff.maximum(d, zero)
    elif model == "specular":
        H = normalize([a + b for a, b in zip(Ln, args[3:6])])
        e = _c(1.0, d) / args[6]
        k = where(d > zero, _pow(ff.maximum(dot(N, H)[0], zero), e, variant), zero)
    elif model == "phong":
        R = reflect([-x for x in normalize(args[3:6])], N)
        k = where(d > zero, _pow(ff.maximum(dot(R, Ln)[0], zero), args[6], variant), zero)
    else:
        raise ValueError(f"unknown light model {model!r}; expected ambient, diffuse, specular "
                         f"or phong")
    return [c * k for c in Cl]


def cone(L: VEC, axis: VEC, cos_angle: Float):
    """Lanes whose ``L`` is within the cone: ``normalize(L).normalize(axis) > cos_angle``."""
    return dot(normalize(L), normalize(axis))[0] > cos_angle


__all__ = ["FUNCTIONS", "cone", "cross", "distance", "dot", "faceforward", "length",
           "light_model", "normalize", "reflect"]

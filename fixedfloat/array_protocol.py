"""numpy's ufuncs and array functions on ``Fixed`` and ``Float``.

``np.<ufunc>(...)`` with a Fixed or Float operand runs the emulated operation
below, through the same ``engine.dispatch`` as the operators, so it charges
the same PE cycles as the operator or ``ff`` function it names (``np.add(x, y)``
is ``x + y``; ``np.sqrt(x)`` is ``ff.sqrt(x)``).  Mixed operands follow the
operators' rules (``np.multiply(x, 3)`` is ``x * 3``, ``np.add(2.0, y)`` is
``2.0 + y``; Fixed with Float raises TypeError).

Routed ufuncs (``UFUNCS``):

* add, subtract, multiply, divide (= true_divide): ``+ - * /``
* remainder (= mod): ``%``, RenderMan's ``a - b*floor(a/b)`` (Float: each step
  rounded, not numpy's exact remainder)
* less, less_equal, greater, greater_equal, equal, not_equal: ``< <= > >= == !=``
  (numpy bool arrays)
* negative, positive, absolute, square: ``-x``, ``+x`` (a copy, no cycles),
  ``abs(x)``, ``x * x``
* sqrt, floor, ceil, trunc, rint: ``ff.sqrt`` ... ``ff.rint``
* fmin, fmax: ``ff.minimum``, ``ff.maximum``
* minimum, maximum: Fixed only (no NaNs there; on Float numpy's NaN rule differs
  from the PE's IEEE minNum/maxNum: use fmin/fmax)
* fabs: Float only (``abs(x)``); left_shift, right_shift: Fixed only
  (``x << n``, ``x >> n``); ldexp, frexp: Float only (``ff.ldexp``, ``ff.frexp``)

Every other ufunc, any keyword (``out=``, ``where=``, ``dtype=``, ...) and every
ufunc method other than a call (``np.add.reduce``, ``.accumulate``, ``.outer``,
``.at``) raises TypeError naming the ufunc and what to use instead (``np.sin``:
``mathlib.sin``).  Reductions are not emulated.

Array functions: ``np.reshape``, ``np.transpose``, ``np.ravel``, ``np.squeeze``,
``np.broadcast_to``, ``np.concatenate``, ``np.stack``, ``np.copy``, ``np.shape``,
``np.ndim``, ``np.size`` are the host-side ``HostArray`` operations (no cycles);
``np.where(c, a, b)`` is ``ff.where`` (charged).  Any other numpy function raises
TypeError (decode with ``np.asarray(x)`` first if a host-side computation is meant).
"""

from __future__ import annotations

import inspect
import operator

import numpy as np

from . import hostarray as _ha
from . import ops
from .fixed import Fixed
from .float_convert import frexp, ldexp
from .floating import Float
from .where import where

__all__ = ["array_ufunc", "array_function", "UFUNCS"]

_BOTH = (Fixed, Float)


def _operator(method: str, reflected: str | None):
    """Call the owner's operator method; ``reflected`` when the owner is the right operand."""
    def call(owner, inputs):
        a, b = inputs
        if a is owner:
            return getattr(owner, method)(b)
        if reflected is None:
            raise TypeError(f"{type(owner).__name__} must be the left operand here")
        return getattr(owner, reflected)(a)
    return call


def _function(fn):
    return lambda owner, inputs: fn(*inputs)


#: ufunc -> (call(owner, inputs), the classes it is emulated for)
UFUNCS = {
    np.add: (_operator("__add__", "__radd__"), _BOTH),
    np.subtract: (_operator("__sub__", "__rsub__"), _BOTH),
    np.multiply: (_operator("__mul__", "__rmul__"), _BOTH),
    np.divide: (_operator("__truediv__", "__rtruediv__"), _BOTH),
    np.remainder: (_operator("__mod__", "__rmod__"), _BOTH),
    np.less: (_operator("__lt__", "__gt__"), _BOTH),
    np.less_equal: (_operator("__le__", "__ge__"), _BOTH),
    np.greater: (_operator("__gt__", "__lt__"), _BOTH),
    np.greater_equal: (_operator("__ge__", "__le__"), _BOTH),
    np.equal: (_operator("__eq__", "__eq__"), _BOTH),
    np.not_equal: (_operator("__ne__", "__ne__"), _BOTH),
    np.left_shift: (_operator("__lshift__", None), (Fixed,)),
    np.right_shift: (_operator("__rshift__", None), (Fixed,)),
    np.negative: (_function(ops.neg), _BOTH),
    np.positive: (_function(operator.pos), _BOTH),
    np.absolute: (_function(ops.absolute), _BOTH),
    np.fabs: (_function(ops.absolute), (Float,)),
    np.square: (_function(lambda x: x * x), _BOTH),
    np.sqrt: (_function(ops.sqrt), _BOTH),
    np.floor: (_function(ops.floor), _BOTH),
    np.ceil: (_function(ops.ceil), _BOTH),
    np.trunc: (_function(ops.trunc), _BOTH),
    np.rint: (_function(ops.rint), _BOTH),
    np.fmin: (_function(ops.minimum), _BOTH),
    np.fmax: (_function(ops.maximum), _BOTH),
    np.minimum: (_function(ops.minimum), (Fixed,)),
    np.maximum: (_function(ops.maximum), (Fixed,)),
    np.ldexp: (_function(ldexp), (Float,)),
    np.frexp: (_function(frexp), (Float,)),
}

#: numpy's transcendental ufuncs -> the mathlib function of the paper's math library
_MATHLIB = {np.sin: "sin", np.cos: "cos", np.tan: "tan", np.arcsin: "asin", np.arccos: "acos",
            np.arctan: "atan", np.arctan2: "atan2", np.exp: "exp", np.exp2: "exp2",
            np.log: "log", np.log2: "log2", np.power: "pow", np.float_power: "pow"}

_NAN_RULE = ("numpy's {0} propagates NaNs; the emulated {0} is IEEE {1}, which ignores a NaN "
             "operand: use np.{2} or ff.{0}")

#: ufunc -> {class: what to use instead}
_HINTS = {
    np.minimum: {Float: _NAN_RULE.format("minimum", "minNum", "fmin")},
    np.maximum: {Float: _NAN_RULE.format("maximum", "maxNum", "fmax")},
    np.fabs: {Fixed: "use np.absolute or abs(x)"},
    np.fmod: {Fixed: "C's fmod takes the dividend's sign; ff.mod (the % operator) is RenderMan's "
                     "mod, the divisor's sign", Float: "C's fmod is the exact remainder with the "
                     "dividend's sign; ff.mod (the % operator) is RenderMan's a - b*floor(a/b)"},
    np.floor_divide: {Fixed: "compose it from emulated operations (ff.floor, /, -)",
                      Float: "write ff.floor(a / b)"},
    np.reciprocal: {Fixed: "write 1 / x", Float: "write 1 / x"},
    np.isnan: {Float: "x != x is the emulated test"},
    np.sign: {Fixed: "use mathlib.shading.sign", Float: "use mathlib.shading.sign"},
    np.ldexp: {Fixed: "ldexp is a Float operation; for Fixed use x << n or x >> n (shifts "
                      "within the format) or a cast"},
    np.frexp: {Fixed: "frexp is a Float operation"},
    np.left_shift: {Float: "shifts are Fixed operations"},
    np.right_shift: {Float: "shifts are Fixed operations"},
}

_DECODE = ("decode it with np.asarray(x) first if a host-side (uncharged) computation "
           "is meant")


def _hint(ufunc, cls) -> str:
    if ufunc in _MATHLIB:
        use = f"use mathlib.{_MATHLIB[ufunc]}"
        return use if cls is Float else use + " on a binary32 Float (Float.from_fixed(x))"
    return _HINTS.get(ufunc, {}).get(cls, _DECODE)


def array_ufunc(owner, ufunc, method: str, inputs: tuple, kwargs: dict):
    """``owner.__array_ufunc__``: run the emulated operation of ``ufunc`` or raise
    TypeError (module docstring)."""
    cls = type(owner)
    name = f"np.{ufunc.__name__}"
    if method != "__call__":
        raise TypeError(f"{name}.{method} on {cls.__name__}: reductions, accumulations and "
                        f"outer products have no emulated PixelFlow operation; combine "
                        f"elements with the operators (x[0] + x[1], ...) or {_DECODE}")
    if kwargs:
        keys = ", ".join(f"{k}=" for k in kwargs)
        raise TypeError(f"{name}(..., {keys}) on {cls.__name__}: ufunc keywords are not "
                        f"supported (results are new arrays in the operands' format); "
                        f"assign with x[...] = {name}(...) and select with ff.where")
    route = UFUNCS.get(ufunc)
    if route is None or cls not in route[1]:
        raise TypeError(f"{name} has no emulated PixelFlow operation on {cls.__name__}; "
                        f"{_hint(ufunc, cls)}")
    return route[0](owner, inputs)


# -- array functions ------------------------------------------------------------------
def _reshape(a, shape=None, order="C"):
    return a.reshape(shape, order=order)


def _transpose(a, axes=None):
    return a.transpose(axes)


def _ravel(a, order="C"):
    return a.ravel(order)


def _squeeze(a, axis=None):
    return a.squeeze(axis)


def _broadcast_to(array, shape):
    return _ha.broadcast_to(array, shape)


def _concatenate(arrays, axis=0):
    return _ha.concatenate(arrays, axis)


def _stack(arrays, axis=0):
    return _ha.stack(arrays, axis)


def _copy(a):
    return a.copy()


def _size(a, axis=None):
    return a.size if axis is None else a.shape[axis]


def _where(condition, *xy):
    if len(xy) != 2:
        raise TypeError("np.where(cond) on a Fixed or Float: give np.where(cond, a, b) "
                        "(ff.where), with cond a bool array (a comparison gives one)")
    return where(condition, *xy)


_FUNCTIONS = {np.reshape: _reshape, np.transpose: _transpose, np.ravel: _ravel,
              np.squeeze: _squeeze, np.broadcast_to: _broadcast_to,
              np.concatenate: _concatenate, np.stack: _stack, np.copy: _copy,
              np.shape: lambda a: a.shape, np.ndim: lambda a: a.ndim, np.size: _size,
              np.where: _where}


def array_function(owner, func, args: tuple, kwargs: dict):
    """``owner.__array_function__``: the host-side shape functions, ``np.where``, or
    TypeError (module docstring)."""
    impl = _FUNCTIONS.get(func)
    name = f"np.{func.__name__}"
    if impl is None:
        hint = "use mathlib.shading.clamp" if func is np.clip else _DECODE
        raise TypeError(f"{name} has no emulated PixelFlow operation on "
                        f"{type(owner).__name__}; {hint}")
    try:
        inspect.signature(impl).bind(*args, **kwargs)
    except TypeError as e:
        params = ", ".join(inspect.signature(impl).parameters)
        raise TypeError(f"{name} on {type(owner).__name__} takes only ({params}): {e}") from None
    return impl(*args, **kwargs)


_ha.install_protocol(array_ufunc, array_function)

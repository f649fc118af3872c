"""The host library: uniform values and the operations on them.

The Python that pfman.codegen generates runs on the host (the seed's
microprocessor, 6.1.2, 6.1.6): it computes every uniform value and emits the
SIMD stream.  It sees this module as ``h`` (codegen hands ``exec`` an explicit
namespace), and ``form(op, ...)`` here names the function that computes a
uniform IR op -- for the generator and for folding parameter defaults at
compile time (pfman.lower) alike, so there is one host evaluator.

Host values: float -> ``np.float32`` (arrays: a float32 ndarray of the
elements), fixed -> ``Fraction`` (arrays: a tuple), bool, str.

* float ``+ - * /``, negation, ``%`` (``a - b*floor(a/b)``, each step rounded)
  and conversions: numpy float32, i.e. IEEE binary32 with one nearest-even
  rounding per op -- the bits the PE's Float ops give.
* fixed: exact Fractions, floored to the result format's grid and wrapped to
  its range after every op (the width pass's store rule).
* functions of floats -- mathlib's (sin ... sqrt, pow, noise), the shading
  helpers (min, max, clamp, mix, step, smoothstep, abs, sign, floor, ceil,
  mod), the vector builtins and dot / cross -- run the PE's own definitions
  (``sim.mathcalls.call_math``, ``sim.vector``) on binary32 Floats, one lane per
  element, inside ``fixedfloat.cycles.muted()``: the host is not the SIMD
  array, so no PE cycles are charged to any counter, and a uniform call gives
  the bits the same call computed varying gives.  ``variant`` is the shader's
  mathlib variant ("exact" or "fast", seed 6.1.4), the one the array uses for
  the same call.  (numpy's float transcendentals are not used: their last bits
  differ between CPUs.)  The same functions of fixed values are exact.
* the cone of an ``illuminate`` / ``illuminance`` is tested against
  ``cone_cosine(angle, variant)``: mathlib's cos of the binary32 angle.
"""
from __future__ import annotations

import math
import operator
import sys
from fractions import Fraction

import numpy as np

from fixedfloat import FLOAT32, FixedFormat as _FixedFormat, Float, FloatFormat
from fixedfloat.cycles import muted
from fixedfloat.rounding import rounding
from sim import isa, vector
from sim.mathcalls import call_math

from .host_frame import (Context, determinant, emit_map, emit_texture, emit_transform,  # noqa: F401
                         host_answer, inverse, matmul, random_seed, rotate_matrix,
                         scalar_matrix, scale_matrix, space_matrix, table, transform_program,
                         transform_value, translate_matrix)
from .types import BOOL, FLOAT, STRING, FixedFormat

BINARY = ("add", "sub", "mul", "div", "mod")
#: Values of the uniform standard parameters a shader's uniforms do not give
#: (pfman.symbols): colours have 3 components; an area light's sample point
#: faces +z; E, time, dtime and the rest are 0.
UNIFORM_GLOBAL_DEFAULTS = {"ncomps": 3, "N": (0, 0, 1), "Ng": (0, 0, 1)}
COMPARE = ("lt", "le", "gt", "ge", "eq", "ne")
#: Functions of floats the array evaluates with mathlib (MathCall); the host too.
MATHLIB_CALLS = frozenset({"sin", "cos", "tan", "asin", "acos", "atan", "atan2", "exp", "exp2",
                           "log", "log2", "pow", "sqrt", "noise", "cellnoise", "min", "max",
                           "clamp", "mix", "step", "smoothstep", "abs", "sign", "floor", "ceil",
                           "mod"})


def count(t) -> int:
    """Elements of IR type ``t`` (1 for a scalar)."""
    n = 1
    for k in t.shape:
        n *= k
    return n


# ============================================================== values

def _grid(x: Fraction, fmt: FixedFormat) -> Fraction:
    scaled = x * Fraction(2) ** fmt.exp
    n = scaled.numerator // scaled.denominator
    span = 1 << fmt.size
    n = (n - fmt.min_raw) % span + fmt.min_raw
    return Fraction(n) / Fraction(2) ** fmt.exp


def _scalar(x, t):
    if t.base == FLOAT:
        return np.float32(float(x))
    if isinstance(t.base, FixedFormat):
        return _grid(Fraction(x) if not isinstance(x, (np.floating, float)) else
                     Fraction(float(x)), t.base)
    if t.base == BOOL:
        return bool(x)
    if t.base == STRING:
        return str(x)
    raise TypeError(f"no host representation for {t}")


def value(x, t):
    """A Python/numpy value (or a Const's value) in the host form of IR type ``t``."""
    n = count(t)
    if t.shape:
        if isinstance(x, (str, bytes)):
            raise TypeError(f"a string cannot be a {t}")
        flat = np.asarray(x, dtype=object).reshape(-1) if np.ndim(x) else [x] * n
        if len(flat) == 1 and n > 1:
            flat = list(flat) * n
        if len(flat) != n:
            raise ValueError(f"expected {n} values for {t}, got {len(flat)}")
        items = [_scalar(v, t) for v in flat]
        return np.array(items, dtype=np.float32) if t.base == FLOAT else tuple(items)
    if np.ndim(x) and np.size(x) == 1:
        x = np.asarray(x, dtype=object).reshape(-1)[0]
    return _scalar(x, t)


def constant(v):
    """A host value as a Const value (pfman.ir): floats as Python floats (exact
    for binary32), arrays as tuples, fixed Fractions and bools as they are."""
    if isinstance(v, (np.ndarray, tuple, list)):
        return tuple(constant(x) for x in v)
    if isinstance(v, np.floating):
        return float(v)
    return v


def _elems(x, n):
    if isinstance(x, (np.ndarray, tuple, list)):
        if len(x) == n:
            return list(x)
        if len(x) == 1:
            return list(x) * n
        raise ValueError(f"shape mismatch: {len(x)} elements for {n}")
    return [x] * n


def _pack(items, t):
    if not t.shape:
        return items[0]
    return np.array(items, dtype=np.float32) if t.base == FLOAT else tuple(items)


def _num(x, t):
    """A host element as float32 or Fraction for the op's type."""
    if t.base == FLOAT:
        return np.float32(float(x))
    return Fraction(x) if not isinstance(x, (float, np.floating)) else Fraction(float(x))


# ============================================================== operators

_PY = {"add": operator.add, "sub": operator.sub, "mul": operator.mul, "div": operator.truediv}


def arith(op, t, a, b=None):
    """Host ``a op b`` (or ``-a``), componentwise, in the result type ``t``."""
    n = count(t)
    out = []
    for x, y in zip(_elems(a, n), _elems(b, n) if b is not None else [None] * n):
        x = _num(x, t)
        y = _num(y, t) if y is not None else None
        if op == "neg":
            r = -x
        elif op == "mod":
            if t.base == FLOAT:
                with np.errstate(all="ignore"):
                    r = np.float32(x - np.float32(y * np.floor(np.float32(x / y))))
            else:
                r = x - y * math.floor(x / y) if y != 0 else Fraction(0)
        elif t.base != FLOAT and op == "div" and y == 0:
            r = Fraction(0)
        else:
            with np.errstate(all="ignore"):
                r = _PY[op](x, y)
        out.append(_scalar(r, t))
    return _pack(out, t)


def convert(x, t):
    """Host conversion to type ``t`` (a number to bool: nonzero)."""
    if t.base == BOOL:
        return x if isinstance(x, bool) else bool(np.any(np.asarray(x, dtype=float) != 0))
    return value(list(x) if isinstance(x, np.ndarray) else x, t)


_COMPARE = {"lt": operator.lt, "le": operator.le, "gt": operator.gt, "ge": operator.ge,
            "eq": operator.eq, "ne": operator.ne}


def compare(op, a, b):
    fn = _COMPARE[op]
    if isinstance(a, str) or isinstance(b, str):
        return fn(str(a), str(b))
    if isinstance(a, (np.ndarray, tuple)) or isinstance(b, (np.ndarray, tuple)):
        av, bv = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        return bool(np.all(av == bv)) if op == "eq" else bool(np.any(av != bv)) if op == "ne" \
            else bool(np.all(fn(av, bv)))
    return bool(fn(float(a) if isinstance(a, np.floating) else a,
                   float(b) if isinstance(b, np.floating) else b))


def logic(op, a, b=None):
    if op == "not":
        return not a
    return (a and b) if op == "and" else (a or b)


def index(a, i, t=None):
    """Element ``i`` of host array ``a`` (a row of ``count(t)`` numbers when
    the element type ``t`` is itself an array: host arrays are flat)."""
    if t is None or not t.shape:
        return a[int(i)]
    n = count(t)
    return value(list(_elems(a, len(a)))[int(i) * n:(int(i) + 1) * n], t)


def insert(a, i, x, t):
    """Host array ``a`` of type ``t`` with element ``i`` (a row, for an array
    of arrays) replaced by ``x``."""
    items = list(_elems(a, count(t)))
    row = count(t) // t.shape[0] if t.shape else 1
    items[int(i) * row:(int(i) + 1) * row] = _elems(x, row)
    return value(items, t)


def select(c, a, b):
    return a if c else b


def truth(c) -> bool:
    return bool(c)


# ============================================================== functions, on the PE's definitions

def _lanes(x, n: int) -> Float:
    """A host float value as an ``n``-lane binary32 Float (a scalar repeats); exact."""
    f32 = np.array([np.float32(float(v)) for v in _elems(x, n)], dtype=np.float32)
    return Float.from_bits(f32.view(np.uint32), FLOAT32)


def _host(f: Float):
    """A binary32 Float as a host float value (one lane: a float32 scalar)."""
    v = f.to_numpy().reshape(-1)
    return v[0] if v.size == 1 else v.copy()


def _components(x) -> list:
    """A host triple as three one-lane Floats (``sim.vector``'s argument form)."""
    return [_lanes(v, 1) for v in _elems(x, 3)]


def _vector(name: str, *triples):
    with muted(), rounding("half_even"):
        out = vector.FUNCTIONS[name](*[_components(a) for a in triples])
    values = [_host(c) for c in out]
    return values[0] if len(values) == 1 else np.array(values, dtype=np.float32)


def _math(name: str, n: int, args, variant: str):
    """``call_math(name)`` on ``n``-lane binary32 Floats of the host values ``args``."""
    with muted(), rounding("half_even"):
        if name in ("min", "max") and len(args) > 2:      # min(a, b, c...) pairwise
            out = _lanes(args[0], n)
            for x in args[1:]:
                out = call_math(name, out, _lanes(x, n))
        elif name == "log" and len(args) == 2:            # log(x, base)
            x, base = (_lanes(a, n) for a in args)
            out = call_math("log", x, variant=variant) / call_math("log", base, variant=variant)
        else:
            if name == "atan" and len(args) == 2:
                name = "atan2"
            if name in ("noise", "cellnoise") and len(args) == 1 and isinstance(args[0], np.ndarray):
                args = list(args[0])                      # noise(point): three coordinates
            out = call_math(name, *[_lanes(a, n) for a in args], variant=variant)
    return _host(out)


def _sign(x):
    return (x > 0) - (x < 0)


#: The shading helpers on fixed-point values: exact (as mathlib's on Fixed),
#: then floored and wrapped to the result format by ``value``.
_EXACT = {"min": min, "max": max, "clamp": lambda x, lo, hi: min(max(x, lo), hi), "abs": abs,
          "sign": _sign, "floor": math.floor, "ceil": math.ceil,
          "step": lambda edge, x: 0 if x < edge else 1,
          "mod": lambda a, b: a - b * math.floor(a / b) if b != 0 else Fraction(0)}


#: Matrix functions on the host (pfman.host_frame): name -> function of the host values.
_MATRIX = {
    "matmul": lambda a, b: matmul(a, b),
    "matdiv": lambda a, b: matmul(a, inverse(b)),
    "scalar_div_matrix": lambda x, m: matmul(scalar_matrix(x), inverse(m)),
    "scalar_matrix": scalar_matrix,
    "determinant": determinant,
    "translate": lambda m, v: matmul(translate_matrix(v), m),
    "scale": lambda m, v: matmul(scale_matrix(v), m),
    "rotate": lambda m, angle, axis: matmul(rotate_matrix(angle, axis), m),
}


def call(name, t, *args, variant: str = "exact"):
    """A uniform builtin or mathlib call on the host, result in type ``t`` (see
    module doc); ``variant`` is mathlib's ("exact" or "fast")."""
    if name in ("xcomp", "ycomp", "zcomp", "comp"):
        k = {"xcomp": 0, "ycomp": 1, "zcomp": 2}.get(name)
        if k is None:
            k = int(args[1]) if len(args) == 2 else 4 * int(args[1]) + int(args[2])
        return value(args[0][k], t)
    if name in _MATRIX:
        return value(_MATRIX[name](*args), t)
    n = count(t)
    if t.base != FLOAT:
        if name not in _EXACT:
            raise NotImplementedError(f"the host cannot evaluate uniform {name}() with a {t} "
                                      f"result")
        items = [_elems(a, n) for a in args]
        return value([_EXACT[name](*(_num(x[i], t) for x in items)) for i in range(n)], t)
    if name in MATHLIB_CALLS:
        return value(_math(name, n, args, variant), t)
    if name in isa.VECTOR_FUNCTIONS:          # dot and cross too: the IR ops of '.' and '^'
        return value(_vector(name, *args), t)
    if name in ("radians", "degrees"):
        scale = np.float32(math.pi / 180 if name == "radians" else 180 / math.pi)
        return value(np.asarray(args[0], dtype=np.float32) * scale, t)
    raise NotImplementedError(f"the host cannot evaluate uniform {name}() yet")


def host_call(name, ctx, t, *args):
    """A uniform op of callee_kind "host" in type ``t`` (pfman.host_frame)."""
    return value(host_answer(name, ctx, count(t), t.base == STRING, *args), t)


def transform(ctx, how, t, source, target, p):
    """A uniform transform of ``p`` from ``source`` to ``target`` (pfman.host_frame)."""
    return value(transform_value(ctx, how, source, target, p), t)


def cone_cosine(angle, variant: str = "exact") -> float:
    """cos of a cone's (binary32) angle, for ``ConeTest`` (mathlib's cos; see module doc)."""
    return float(_math("cos", 1, [angle], variant))


# ============================================================== broadcasts and the emitter

def broadcast_value(x, i):
    """Element ``i`` of a host value (or a Const's value) for a Broadcast (a
    scalar repeats), as a Python number: exact for float32 values and for fixed
    values on a dyadic grid of at most 53 significant bits (the Broadcast
    rounds it to its format)."""
    if isinstance(x, (np.ndarray, tuple, list)):
        x = x[i] if len(x) > 1 else x[0]
    if isinstance(x, (bool, np.bool_)):
        return int(x)
    return float(x)


class Emitter:
    """Collects the instructions of each stream (``E`` in generated code)."""

    def __init__(self):
        self.streams: list = []
        self._stack: list = []

    def begin(self, name: str) -> None:
        self.streams.append((name, []))

    def __call__(self, ins) -> None:
        (self._stack[-1] if self._stack else self.streams[-1][1]).append(ins)

    def open(self) -> None:
        self._stack.append([])

    def close(self) -> tuple:
        return tuple(self._stack.pop())


# ============================================================== which function computes an op

class Source(str):
    """Python source standing for a value in generated code (not a constant)."""


def form(opcode: str, attrs: dict, t, operands: list, variant: str = "exact"):
    """The host function computing uniform IR op ``opcode`` (``attrs`` its
    attributes) with result type ``t`` on ``operands``: ``(name, args,
    kwargs)``, ``name`` a function of this module or None when the result is
    ``operands[0]`` itself (copy, output).  ``t`` and ``operands`` are passed
    through in place: host values to evaluate now (pfman.lower folds defaults
    this way), ``Source`` strings to render as code (pfman.codegen).
    NotImplementedError for an op the host cannot compute."""
    if opcode in ("copy", "output"):
        return None, [operands[0]], {}
    if opcode == "convert":
        return "convert", [operands[0], t], {}
    if opcode in BINARY or opcode == "neg":
        return "arith", [opcode, t, *operands], {}
    if opcode in COMPARE:
        return "compare", [opcode, *operands], {}
    if opcode in ("and", "or", "not"):
        return "logic", [opcode, *operands], {}
    if opcode in ("dot", "cross"):
        return "call", [opcode, t, *operands], {}
    if opcode == "select":
        return "select", list(operands), {}
    if opcode == "index":
        return "index", [*operands, t], {}
    if opcode == "insert":
        return "insert", [*operands, t], {}
    if opcode == "call":
        if attrs.get("callee_kind") == "extern":
            raise NotImplementedError("uniform calls of external functions are not supported yet")
        callee = attrs["callee"]
        if attrs.get("callee_kind") == "host":          # needs the frame: pfman.host_frame
            return "host_call", [callee, Source("CTX"), t, *operands], {}
        if callee == "transform":
            return "transform", [Source("CTX"), attrs["how"], t, *operands], {}
        kwargs = {"variant": variant} if callee in MATHLIB_CALLS else {}
        return "call", [callee, t, *operands], kwargs
    raise NotImplementedError(f"uniform op {opcode!r} is not supported yet")


def render(name, args, kwargs) -> str:
    """``form``'s result as Python source (``Source`` arguments as written)."""
    parts = [a if isinstance(a, Source) else repr(a) for a in args]
    parts += [f"{k}={v!r}" for k, v in kwargs.items()]
    return args[0] if name is None else f"h.{name}({', '.join(parts)})"


def evaluate(name, args, kwargs):
    """``form``'s result computed now."""
    return args[0] if name is None else globals()[name](*args, **kwargs)


def namespace(types: list) -> dict:
    """The names generated code sees, and nothing else: this module as ``h``,
    the IR types ``T``, the Emitter, sim.isa's instruction classes and the
    names their reprs use."""
    names = {"h": sys.modules[__name__], "T": types, "Emitter": Emitter, "F32": FLOAT32,
             "Fraction": Fraction, "FixedFormat": _FixedFormat, "FloatFormat": FloatFormat}
    names.update({k: v for k, v in vars(isa).items()
                  if isinstance(v, type) and issubclass(v, isa.Instruction)})
    return names

"""``Float``: arrays of IEEE-754 binary floating-point numbers on the PE array.

A ``Float`` holds encodings (``.bits``, uint32 for formats of at most 32
bits, else uint64) of one ``FloatFormat`` in any numpy shape.  Every
operation runs through ``fixedfloat.engine.dispatch``: the microcode engine
runs ``float_microcode`` (8-bit ALU programs), the fast engine runs
``float_fast`` (word-level numpy); both give the same bits and charge the
same, data-independent cycles.

Semantics (IEEE 754-2008, binary formats):

* ``+ - * /``, ``sqrt``: correctly rounded in the current rounding mode
  (``fixedfloat.rounding``; default "half_even"; every mode works, "odd" and
  seeded "stochastic" included).
* NaN results (x86 SSE rule): the first NaN operand with its quiet bit set;
  an invalid operation (inf-inf, 0*inf, 0/0, inf/inf, sqrt(<0)) returns the
  default NaN (sign set, quiet bit set, payload 0: 0xFFC00000 for binary32).
* ``-x`` and ``abs(x)`` touch only the sign bit (NaNs stay as they are).
* Comparisons return numpy bool arrays; NaN is unordered (only ``!=`` is
  True); -0 == +0.
* ``minimum``/``maximum``: like ``numpy.fmin``/``fmax`` (IEEE minNum/maxNum):
  a NaN operand is ignored if the other is a number; two NaNs give the first,
  quieted; -0 counts as smaller than +0.
* ``floor``, ``ceil``, ``trunc``, ``rint`` (current mode): exact; the result
  keeps the operand's sign (``ceil(-0.5) == -0``); NaNs are quieted.  In formats
  whose largest finite number is not an integer (float<2,3>: 3.75) an integral
  value beyond it overflows to +-inf.
* ``mod(a, b) = a - b*floor(a/b)`` (RenderMan ``mod``), each of the three
  operations rounded in the current mode -- *not* the exact remainder.
* ``flush_to_zero()``: inside the block, subnormal operands read as signed
  zeros and subnormal results (after rounding) become signed zeros.

Array behaviour (shape, indexing, item assignment, ``np.asarray``; host-side,
no cycles): ``fixedfloat.hostarray``; numpy ufuncs: ``fixedfloat.array_protocol``.

Conversions: ``Float.from_float`` / ``.to_numpy`` (numbers), ``.to_format``
(other float formats), ``Float.from_fixed`` / ``.to_fixed`` (fixed point,
``fixedfloat.float_convert``, which also has ``ldexp`` and ``frexp``);
per-lane select: ``fixedfloat.where``.

Promotion: a Python/numpy number or array operand is converted to the other
operand's format (rounded in the current mode, through float64).  Two Floats
of different formats raise TypeError: convert one with ``.to_format(fmt)``.
Shapes broadcast as in numpy.
"""

from __future__ import annotations

from contextlib import contextmanager

import numpy as np

from . import float_carrier as _carrier
from . import float_fast as _fast
from . import float_native as _native
from . import float_microcode as _mc
from .engine import dispatch
from .float_format import BFLOAT16, FLOAT16, FLOAT32, FLOAT64, FloatFormat
from .hostarray import HostArray
from .rounding import increment, op_rounding, residual7

__all__ = ["Float", "FloatFormat", "FLOAT16", "BFLOAT16", "FLOAT32", "FLOAT64",
           "flush_to_zero", "ftz_enabled", "sqrt", "minimum", "maximum", "floor", "ceil",
           "trunc", "rint", "mod", "table2_float_rows"]

U64 = np.uint64
_ftz = [False]


@contextmanager
def flush_to_zero(enabled: bool = True):
    """Float operations in the block flush subnormal operands and results to zero."""
    _ftz.append(bool(enabled))
    try:
        yield
    finally:
        _ftz.pop()


def ftz_enabled() -> bool:
    return _ftz[-1]


class Float(HostArray):
    """An array of floating-point numbers of format ``fmt`` (see module doc; numpy-like
    shape, indexing and conversion from ``HostArray``, host-side and free of cycles)."""

    __array_priority__ = 1000

    def __init__(self, bits: np.ndarray, fmt: FloatFormat):
        self._bits = np.asarray(bits).astype(fmt.bits_dtype, copy=False)
        self.fmt = fmt

    # -- construction / access ------------------------------------------------
    @classmethod
    def from_bits(cls, bits, fmt: FloatFormat) -> "Float":
        """Wrap encodings; ValueError if any is not in ``0 .. 2**width - 1``."""
        arr = np.asarray(bits)
        if arr.dtype.kind not in "iu" and not (arr.dtype == object or arr.size == 0):
            raise ValueError(f"Float.from_bits needs integers, got dtype {arr.dtype}")
        if arr.size:
            lo, hi = int(arr.min()), int(arr.max())
            if lo < 0 or hi >= (1 << fmt.width):
                bad = lo if lo < 0 else hi
                raise ValueError(f"bit pattern {bad:#x} out of range for {fmt.name} "
                                 f"(0 .. {(1 << fmt.width) - 1:#x})")
        return cls(np.array(arr, dtype=U64 if arr.dtype == object else fmt.bits_dtype), fmt)

    @classmethod
    def from_float(cls, x, fmt: FloatFormat = FLOAT32, rounding: str | None = None,
                   seed: int | None = None) -> "Float":
        """Round numbers (Python, numpy; via float64, exactly for float32/64
        inputs) to ``fmt`` with ``rounding`` (default: the current mode;
        ``seed``: for "stochastic", ``fixedfloat.rounding.op_rounding``)."""
        mode = op_rounding(rounding, seed)
        if isinstance(x, HostArray):
            hint = ".to_format(fmt)" if isinstance(x, Float) else "Float.from_fixed(x, fmt)"
            raise TypeError(f"Float.from_float takes numbers, got a {type(x).__name__}; "
                            f"convert it with {hint} (an emulated, charged operation)")
        x = np.asarray(x, dtype=np.float64)
        if fmt == FLOAT32 and mode == "half_even":     # the CPU's conversion (cvtsd2ss)
            with np.errstate(all="ignore"):
                return cls(x.astype(np.float32).view(np.uint32), fmt)
        out = _fast.from_float64(x.reshape(-1), fmt, mode).reshape(x.shape)
        return cls(out, fmt)

    @property
    def bits(self) -> np.ndarray:
        return self._bits

    # HostArray hooks (shape, indexing, numpy conversion)
    @property
    def _store(self) -> np.ndarray:
        return self._bits

    def _like(self, bits: np.ndarray) -> "Float":
        return _wrap(bits, bits.shape, self.fmt, bits.dtype)

    def _decoded(self) -> np.ndarray:
        return self.to_numpy()

    def _native_view(self):
        ft = _NATIVE.get(self.fmt)
        return None if ft is None else self._bits.view(ft)

    def _encode(self, values) -> np.ndarray:
        return Float.from_float(values, self.fmt).bits

    @staticmethod
    def _convert_hint(fmt) -> str:
        return f".to_format({fmt!r})"

    def to_numpy(self) -> np.ndarray:
        """float32 values for binary32, float64 (exact) otherwise."""
        if self.fmt == FLOAT32:
            return self._bits.astype(np.uint32).view(np.float32)
        flat = _fast.to_float64(self._bits.reshape(-1).astype(U64), self.fmt)
        return flat.reshape(self.shape)

    def to_format(self, fmt: FloatFormat, rounding: str | None = None,
                  seed: int | None = None) -> "Float":
        """Convert to another float format, rounded with ``rounding`` (default:
        the current mode; ``seed``: for "stochastic")."""
        mode = op_rounding(rounding, seed)
        src, ftz = self.fmt, ftz_enabled()
        flat = lambda x: x.reshape(-1).astype(U64)
        if not ftz and src != fmt and src in _NATIVE and fmt in _NATIVE and \
                (mode == "half_even" or src == FLOAT32):
            # the CPU's cvtss2sd (exact) / cvtsd2ss (nearest-even); NaNs quieted
            fast = lambda x: x.view(_NATIVE[src]).astype(_NATIVE[fmt]).view(fmt.bits_dtype)
        elif src == FLOAT64 and fmt == FLOAT32 and (mode == "half_even" or
                                                    _native.handles(FLOAT64, mode, ftz)):
            fast = lambda x: _native.narrow(x, mode, ftz)           # the CPU's cast, any mode
        else:
            fast = lambda x: _fast.convert(x.reshape(-1), src, fmt, mode, ftz)
        with np.errstate(all="ignore"):
            out = dispatch("float.convert", (src, fmt, mode, ftz),
                           lambda x: _mc.convert(flat(x), src, fmt, mode, ftz), fast,
                           (self.bits,), lambda: (np.zeros(1, U64),))
        return Float(np.asarray(out).reshape(self.shape), fmt)

    def to_fixed(self, fmt, rounding: str = "zero", overflow: str = "wrap", seed: int | None = None):
        """``self * 2**fmt.exp`` rounded to an integer with ``rounding``, wrapped
        or saturated to ``fmt`` (NaN -> 0, +-inf -> max/min): see
        ``fixedfloat.float_convert``."""
        from .float_convert import to_fixed      # here: float_convert is built on this module
        return to_fixed(self, fmt, rounding, overflow, seed)

    @classmethod
    def from_fixed(cls, x, fmt: FloatFormat = FLOAT32, rounding: str | None = None,
                   seed: int | None = None) -> "Float":
        """The exact value of the ``Fixed`` ``x`` rounded once to ``fmt`` with
        ``rounding`` (default: the current mode): see ``fixedfloat.float_convert``."""
        from .float_convert import from_fixed    # here: float_convert is built on this module
        return from_fixed(x, fmt, rounding, seed)

    def __repr__(self) -> str:
        return f"Float({self.to_numpy()!r}, fmt={self.fmt.name})"

    # -- arithmetic -------------------------------------------------------------
    def _bin(self, other, op, reflected=False):
        if type(other) is Float and other.fmt is self.fmt and not reflected:
            return _binary(op, self, other)
        a, b = _coerce(self, other)
        if reflected:
            a, b = b, a
        return _binary(op, a, b)

    def __add__(self, o): return self._bin(o, "add")
    def __radd__(self, o): return self._bin(o, "add", True)
    def __sub__(self, o): return self._bin(o, "sub")
    def __rsub__(self, o): return self._bin(o, "sub", True)
    def __mul__(self, o): return self._bin(o, "mul")
    def __rmul__(self, o): return self._bin(o, "mul", True)
    def __truediv__(self, o): return self._bin(o, "div")
    def __rtruediv__(self, o): return self._bin(o, "div", True)
    def __mod__(self, o): return mod(*_coerce(self, o))
    def __rmod__(self, o):
        a, b = _coerce(self, o)
        return mod(b, a)

    def __pos__(self): return self.copy()    # host-side copy, no cycles (numpy's +x)
    def __neg__(self): return _unary("neg", self)
    def __abs__(self): return _unary("abs", self)

    def sqrt(self): return _unary("sqrt", self)

    # -- comparisons -------------------------------------------------------------
    def _cmp(self, o, op):
        a, b = _coerce(self, o)
        fmt, ftz = a.fmt, _ftz[-1]
        shape = _bshape(a, b)
        ft = None if ftz else _NATIVE.get(fmt)
        if ft is not None:       # IEEE comparisons of the CPU (NaN unordered, -0 == +0)
            fa = lambda p, q: _NP_CMP[op](p.view(ft), q.view(ft))
        elif fmt in _native.FORMATS and a.bits.dtype == b.bits.dtype:   # and with ftz
            fa = lambda p, q: _native.compare(p, q, fmt, op)
        else:                    # the same, exactly, on carrier values (float_carrier)
            fa = lambda p, q: _carrier.compare(*_flat(p, q), fmt, op, ftz)
        out = dispatch("float.cmp", (fmt, op, ftz),
                       lambda p, q: _mc.compare(*_flat_bits(p, q), fmt, op, ftz),
                       fa, (a.bits, b.bits), _DUMMY2)
        return np.asarray(out).reshape(shape)

    def __lt__(self, o): return self._cmp(o, "lt")
    def __le__(self, o): return self._cmp(o, "le")
    def __gt__(self, o): return self._cmp(o, "gt")
    def __ge__(self, o): return self._cmp(o, "ge")
    def __eq__(self, o): return self._cmp(o, "eq")
    def __ne__(self, o): return self._cmp(o, "ne")
    __hash__ = None


# -- helpers ------------------------------------------------------------------
def _coerce(a, b):
    if isinstance(a, Float) and isinstance(b, Float):
        if a.fmt != b.fmt:
            raise TypeError(f"Float formats differ ({a.fmt.name} vs {b.fmt.name}); "
                            f"convert one with .to_format(...)")
        return a, b
    if isinstance(a, Float):
        if hasattr(b, "raw") and hasattr(b, "fmt"):
            raise TypeError("Float op Fixed: convert with Float.from_fixed(...) or .to_fixed(...)")
        return a, Float.from_float(b, a.fmt)
    return Float.from_float(a, b.fmt), b


def _bshape(*xs):
    return np.broadcast_shapes(*(x.shape for x in xs))


def _dummy(n):
    return lambda: tuple(np.zeros(1, U64) for _ in range(n))


_MC_BIN = {"add": _mc.add, "sub": _mc.sub, "mul": _mc.mul, "div": _mc.div}
_FAST_BIN = {"add": _fast.add, "sub": _fast.sub, "mul": _fast.mul, "div": _fast.div}


def _native_type(fmt: FloatFormat, mode: str, ftz: bool, op: str = "add"):
    """numpy float type whose hardware ops are this format's ops in this mode, when
    ``float_fast.path_for`` (the one fast-path choice) picks a native path, else None."""
    return _NATIVE_PATHS.get(_fast.path_for(op, fmt, mode, ftz))


_NATIVE_PATHS = {"native32": np.float32, "native64": np.float64}


_NATIVE = {FLOAT32: np.float32, FLOAT64: np.float64}


_NP_BIN = {"add": np.add, "sub": np.subtract, "mul": np.multiply, "div": np.divide}
_NP_CMP = {"lt": np.less, "le": np.less_equal, "gt": np.greater, "ge": np.greater_equal,
           "eq": np.equal, "ne": np.not_equal}
#: exact round-to-integral of the CPU per mode (NaNs quieted, sign kept)
_NP_RINT = {"down": np.floor, "up": np.ceil, "zero": np.trunc, "half_even": np.rint}


def _binary(op, a: Float, b: Float) -> Float:
    """One arithmetic op.  The fast engine's binary32/binary64 nearest-even
    path (``float_fast.path_for`` "native32"/"native64") runs the numpy ufunc
    directly on views of the stored encodings: no flattening, no copies."""
    fmt, mode, ftz = a.fmt, op_rounding(), _ftz[-1]
    pa, pb = a._bits, b._bits
    shape = pa.shape if pa.shape == pb.shape else np.broadcast_shapes(pa.shape, pb.shape)
    ft = _native_type(fmt, mode, ftz, op)

    def mc(p, q):
        x, y = _flat_bits(p, q)
        return _MC_BIN[op](x, y, fmt, mode, ftz)

    if ft is not None:
        def fa(p, q):
            with np.errstate(all="ignore"):
                return _NP_BIN[op](p.view(ft), q.view(ft)).view(p.dtype)
    elif pa.dtype == pb.dtype and _native.handles(fmt, mode, ftz):
        def fa(p, q):
            return _native.binary(op, p, q, fmt, mode, ftz)
    else:
        def fa(p, q):
            x, y = _flat(p, q)
            return _FAST_BIN[op](x, y, fmt, mode, ftz)

    out = dispatch(_LABEL[op], (fmt, mode, ftz), mc, fa, (pa, pb), _DUMMY2)
    return _wrap(out, shape, fmt, pa.dtype)


_LABEL = {op: "float." + op for op in ("add", "sub", "mul", "div")}
_DUMMY2 = lambda: (np.zeros(1, U64), np.zeros(1, U64))


def _wrap(out, shape, fmt, dtype) -> Float:
    """A Float around a result array (no copy when it already has the shape
    and the storage dtype ``dtype``)."""
    if type(out) is np.ndarray and out.shape == shape and out.dtype == dtype:
        f = Float.__new__(Float)
        f._bits, f.fmt = out, fmt
        return f
    return Float(np.asarray(out).reshape(shape), fmt)


def _flat_bits(*arrays):
    """The operands broadcast together and flattened to uint64 lanes (by their
    own shapes: single-lane dummies stay single-lane)."""
    return tuple(x.reshape(-1).astype(U64) for x in np.broadcast_arrays(*arrays))


def _flat(*arrays):
    """``_flat_bits`` keeping the storage dtype (the fast engine takes any unsigned
    encodings; no uint64 copies)."""
    if len(arrays) == 2 and arrays[0].shape == arrays[1].shape:
        return arrays[0].reshape(-1), arrays[1].reshape(-1)
    return tuple(x.reshape(-1) for x in np.broadcast_arrays(*arrays))


def _unary(op, a: Float, mode=None) -> Float:
    fmt, ftz = a.fmt, ftz_enabled()
    mode = op_rounding(mode) if op in ("sqrt", "rint") else None
    shape = a.shape
    mc = {"sqrt": lambda p: _mc.sqrt(p, fmt, mode, ftz),
          "neg": lambda p: _mc.neg(p, fmt), "abs": lambda p: _mc.abs_(p, fmt),
          "rint": lambda p: _mc.rint(p, fmt, mode, ftz)}[op]
    ft = _native_type(fmt, mode, ftz, op)
    dt = fmt.bits_dtype
    if op == "sqrt" and ft is not None:
        def fa(p):
            with np.errstate(all="ignore"):
                return np.sqrt(p.view(ft)).view(dt)
    elif op == "sqrt" and _native.handles(fmt, mode, ftz):
        fa = lambda p: _native.sqrt(p, fmt, mode, ftz)
    elif op == "rint" and not ftz and fmt in _NATIVE and mode in _NP_RINT:
        def fa(p):
            with np.errstate(all="ignore"):
                return _NP_RINT[mode](p.view(_NATIVE[fmt])).view(dt)
    elif op == "neg":
        fa = lambda p: p ^ dt(fmt.sign_bit)
    elif op == "abs":
        fa = lambda p: p & dt(fmt.sign_bit - 1)
    else:
        fl = {"sqrt": lambda p: _fast.sqrt(p, fmt, mode, ftz),
              "rint": lambda p: _fast_rint(p, fmt, mode, ftz)}[op]
        fa = lambda p: fl(p.reshape(-1))
    key = (fmt, mode, ftz) if op in ("sqrt", "rint") else (fmt,)
    out = dispatch("float." + op, key, lambda p: mc(p.reshape(-1).astype(U64)), fa,
                   (a.bits,), _dummy(1))
    return _wrap(out, shape, fmt, dt)


def _order_key(bits, fmt):
    """Signed integer key with the IEEE order of non-NaN encodings (-0 == +0)."""
    mag = (bits & U64(fmt.sign_bit - 1)).astype(np.int64)
    return np.where((bits >> U64(fmt.width - 1)) == 1, -mag, mag)


def _fast_compare(a, b, fmt, op, ftz):
    if ftz:
        a, b = _fast.flush(a, fmt), _fast.flush(b, fmt)
    nan = _isnan(a, fmt) | _isnan(b, fmt)
    ka, kb = _order_key(a, fmt), _order_key(b, fmt)
    r = {"lt": ka < kb, "le": ka <= kb, "gt": ka > kb, "ge": ka >= kb,
         "eq": ka == kb, "ne": ka != kb}[op]
    return (r | nan) if op == "ne" else (r & ~nan)


def _isnan(bits, fmt):
    return (bits & U64(fmt.sign_bit - 1)) > U64(fmt.inf_bits)


def _fast_rint(a, fmt, mode, ftz):
    if ftz:
        a = _fast.flush(a, fmt)
    sign, sig, E, nan, inf = _fast.decode(a, fmt)
    frac_bits = np.maximum(-E, 0)
    big = E >= 0
    r = _rint_int(sign, sig, frac_bits, mode, fmt)
    out = np.where(big | inf, a, r)
    return np.where(nan, a | U64(fmt.quiet_bit), out)


def _rint_int(sign, sig, s, mode, fmt):
    sig = sig.astype(object) if sig.dtype == object else sig
    s = np.minimum(s, fmt.precision + 7)      # all bits dropped: the residual to 7 bits stays put
    q = _fast._shr(sig, s)
    rem = sig - _fast._shl(q, s)
    half = np.where(s > 0, _fast._one_shl(np.maximum(s - 1, 0), np.int64 if sig.dtype != object else object), 0)
    rnd = (s > 0) & (rem >= half)
    inc = increment(mode, sign == 1, (q & 1) == 1, rnd, (rem - np.where(rnd, half, 0)) != 0,
                    residual=lambda: residual7(rem, s))
    n = q + inc.astype(np.int64)
    # n is exact (at most p bits); packing it in ``mode`` matters only where it exceeds the
    # largest finite number (formats whose exponent range ends below 2**(p-1)): overflow,
    # which every mode sends to +-inf here (the rounding that got there went away from 0)
    return _fast.round_pack(sign, _fast._asdt(n, sig.dtype if sig.dtype == object else np.int64),
                            np.zeros(len(sign), np.int64), np.zeros(len(sign), bool), fmt, mode)


# -- public functions -----------------------------------------------------------
def sqrt(x: Float) -> Float:
    """Correctly rounded square root in the current mode."""
    return _unary("sqrt", x)


def rint(x: Float) -> Float:
    """Round to an integral value in the current rounding mode (exact)."""
    return _unary("rint", x)


def floor(x: Float) -> Float:
    return _unary("rint", x, "down")


def ceil(x: Float) -> Float:
    return _unary("rint", x, "up")


def trunc(x: Float) -> Float:
    return _unary("rint", x, "zero")


def _minmax(a, b, op):
    a, b = _coerce(a, b)
    fmt, ftz = a.fmt, ftz_enabled()
    shape = _bshape(a, b)
    ft = None if ftz else _NATIVE.get(fmt)
    if ft is not None:
        fa = lambda p, q: _native_minmax(p, q, ft, fmt, op)
    else:
        fa = lambda p, q: _fast_minmax(*_flat_bits(p, q), fmt, op, ftz)
    out = dispatch("float." + op, (fmt, ftz),
                   lambda p, q: _mc.minmax(*_flat_bits(p, q), fmt, op, ftz),
                   fa, (a.bits, b.bits), _dummy(2))
    return _wrap(out, shape, fmt, a.bits.dtype)


def _native_minmax(p, q, ft, fmt, op):
    """numpy fmin/fmax on float views, then our two rules numpy leaves open:
    -0 < +0 (two zeros: OR / AND of the encodings), two NaNs -> the first quieted."""
    dt = p.dtype
    with np.errstate(all="ignore"):
        out = (np.fmin if op == "min" else np.fmax)(p.view(ft), q.view(ft)).view(dt)
    mag = dt.type(fmt.sign_bit - 1)
    inf = dt.type(fmt.inf_bits)
    both_zero = ((p | q) & mag) == 0
    out = np.where(both_zero, (p | q) if op == "min" else (p & q), out)
    both_nan = ((p & mag) > inf) & ((q & mag) > inf)
    return np.where(both_nan, p | dt.type(fmt.quiet_bit), out)


def _fast_minmax(a, b, fmt, op, ftz):
    if ftz:
        a, b = _fast.flush(a, fmt), _fast.flush(b, fmt)
    na, nb = _isnan(a, fmt), _isnan(b, fmt)
    ka, kb = _order_key(a, fmt), _order_key(b, fmt)
    sa, sb = (a >> U64(fmt.width - 1)) == 1, (b >> U64(fmt.width - 1)) == 1
    if op == "min":      # -0 < +0 breaks the tie of equal keys
        pick_b = (kb < ka) | ((kb == ka) & sb & ~sa)
    else:
        pick_b = (kb > ka) | ((kb == ka) & sa & ~sb)
    out = np.where(pick_b, b, a)
    out = np.where(na & ~nb, b, np.where(nb & ~na, a, out))
    return np.where(na & nb, a | U64(fmt.quiet_bit), out)


def minimum(a, b) -> Float:
    """IEEE minNum (numpy.fmin): NaN ignored unless both are NaN; -0 < +0."""
    return _minmax(a, b, "min")


def maximum(a, b) -> Float:
    """IEEE maxNum (numpy.fmax): NaN ignored unless both are NaN; +0 > -0."""
    return _minmax(a, b, "max")


def mod(a, b) -> Float:
    """RenderMan mod: ``a - b*floor(a/b)``, each step rounded in the current mode."""
    a, b = _coerce(a, b)
    return a - b * floor(a / b)


def table2_float_rows(fmt: FloatFormat = FLOAT32) -> dict:
    """Cycles of one + - * / sqrt in ``fmt`` (nearest-even), derived from the
    microcode, with and without flush-to-zero: ``{op: {"ieee": n, "ftz": n}}``.
    (The paper's values are in ``reports.paper``.)"""
    from .cycles import count_cycles
    one = Float.from_float(np.ones(1), fmt)
    rows = {}
    for ftz in (False, True):
        for name, fn in (("+", lambda x: x + x), ("-", lambda x: x - x), ("*", lambda x: x * x),
                         ("/", lambda x: x / x), ("sqrt", sqrt)):
            from .rounding import rounding
            with rounding("half_even"), flush_to_zero(ftz), count_cycles() as c:
                fn(one)
            rows.setdefault(name, {})["ftz" if ftz else "ieee"] = c.cycles
    return rows

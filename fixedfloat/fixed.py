"""``Fixed``: numpy-backed arrays of ``fixed<size,exponent>`` numbers.

    >>> f = FixedFormat(16, 8)
    >>> x = Fixed.from_float([1.5, -2.25], f)
    >>> (x * x).fmt                      # the product keeps every bit
    FixedFormat(32, 16)
    >>> (x * x).cast(f, rounding="half_even").to_float()

Values are exact: ``x.raw`` holds the stored two's-complement integers and the
value is ``raw * 2**-exp``.  Every operation has one result format given by
``fixed_format`` (the seed's bottom-up rule; narrowing only by ``cast`` or an
explicit ``out=`` format on the ring operations, which wraps like a PE that
keeps the low bytes).  Operations run on the current engine
(``fixedfloat.engine``) and charge PE cycles (``fixedfloat.count_cycles``).

Mixed operands: a Python ``int`` becomes the smallest integer format holding
it; a Python ``float`` becomes its own exact binary value (the smallest
fixed format holding it); a numpy integer array becomes ``fixed<bits,0>`` of
its dtype.  numpy float arrays and ``Float`` values raise ``TypeError``:
convert them explicitly with ``Fixed.from_float(x, fmt)``.

``floor``, ``ceil``, ``trunc``, ``rint``: exact, into an integer format (one
``cast``; see their docstrings).  Array behaviour (shape, indexing, item
assignment, ``np.asarray``; host-side, no cycles): ``fixedfloat.hostarray``;
numpy ufuncs: ``fixedfloat.array_protocol``.
"""

from __future__ import annotations

from functools import lru_cache

from fractions import Fraction

import numpy as np

from . import fixed_fast as fast
from . import fixed_microcode as micro
from .engine import dispatch
from .fixed_format import (FixedFormat, abs_format, add_format, bits_for, div_format,
                           minmax_format, mod_format, mul_format, neg_format, sqrt_format,
                           sub_format)
from .hostarray import HostArray
from .rounding import (FIXED_DEFAULT_ROUNDING, check_overflow, current_rounding,
                       op_rounding, random_for)


def _raw_dtype(fmt: FixedFormat):
    return np.uint64 if (fmt.size == 64 and not fmt.signed) else np.int64


class Fixed(HostArray):
    """An array of ``fixed<size,exp>`` values (any shape; numpy-like shape, indexing and
    conversion from ``HostArray``, host-side and free of cycles)."""

    __slots__ = ("_raw", "_fmt")
    __array_priority__ = 1000     # numpy defers mixed operators to us
    __hash__ = None

    def __init__(self, raw: np.ndarray, fmt: FixedFormat, _trusted: bool = False):
        if not _trusted:
            raise TypeError("construct Fixed values with Fixed.from_raw or Fixed.from_float")
        self._raw = raw
        self._fmt = fmt

    # ------------------------------------------------------------ construction
    @classmethod
    def from_raw(cls, ints, fmt: FixedFormat) -> "Fixed":
        """Wrap stored integers ``ints`` (each in ``[fmt.min_raw, fmt.max_raw]``)."""
        if not isinstance(fmt, FixedFormat):
            raise TypeError(f"fmt must be a FixedFormat, got {type(fmt).__name__}")
        arr = ints if isinstance(ints, np.ndarray) else np.asarray(ints)
        if arr.dtype.kind == "f" and not isinstance(ints, np.ndarray):
            # numpy turns a list mixing ints >= 2**63 with others into float64, which
            # rounds them: keep the Python ints exact instead
            obj = np.array(ints, dtype=object)
            if all(isinstance(v, (int, np.integer)) for v in obj.reshape(-1)):
                arr = obj
        if arr.dtype.kind not in "iub" and arr.dtype != object:
            if arr.dtype.kind == "f" and np.all(np.mod(arr, 1) == 0):
                arr = arr.astype(object)
            else:
                raise ValueError(f"raw values must be integers, got dtype {arr.dtype}")
        flat = arr.reshape(-1)
        if flat.size:
            lo, hi = int(flat.min()), int(flat.max())
            if lo < fmt.min_raw or hi > fmt.max_raw:
                bad = lo if lo < fmt.min_raw else hi
                raise ValueError(f"raw value {bad} does not fit {fmt} "
                                 f"(expected {fmt.min_raw}..{fmt.max_raw})")
        raw = arr.astype(object).astype(_raw_dtype(fmt)) if arr.dtype == object else arr.astype(_raw_dtype(fmt))
        return cls(raw, fmt, _trusted=True)

    @classmethod
    def from_float(cls, x, fmt: FixedFormat, rounding: str = FIXED_DEFAULT_ROUNDING,
                   overflow: str = "wrap", seed: int | None = None) -> "Fixed":
        """The values ``x`` (anything numpy makes float64) rounded to ``fmt``.

        Exact: ``x * 2**exp`` is formed exactly and rounded once with
        ``rounding``; out-of-range values wrap or saturate.  NaN raises
        ValueError; +-inf saturates (and raises ValueError with "wrap")."""
        rounding = op_rounding(rounding, seed)
        check_overflow(overflow)
        if isinstance(x, HostArray):
            hint = ".cast(fmt)" if isinstance(x, Fixed) else ".to_fixed(fmt)"
            raise TypeError(f"Fixed.from_float takes numbers, got a {type(x).__name__}; "
                            f"convert it with {hint} (an emulated, charged operation)")
        v = np.asarray(x, dtype=np.float64)
        if np.isnan(v).any():
            raise ValueError(f"cannot convert NaN to {fmt}")
        inf = np.isinf(v)
        if inf.any() and overflow == "wrap":
            raise ValueError(f"cannot convert infinity to {fmt} with overflow='wrap'; use 'saturate'")
        flat = np.where(inf, 0.0, v).reshape(-1)
        ints = _round_scaled(flat, fmt.exp, rounding)
        ints = fast.wrap(ints, fmt) if overflow == "wrap" else fast.saturate(ints, fmt)
        raw = fast.to_raw(ints, fmt).reshape(v.shape)
        if inf.any():
            raw = np.where(inf, np.where(v > 0, fmt.max_raw, fmt.min_raw), raw).astype(raw.dtype)
        return cls(raw, fmt, _trusted=True)

    @classmethod
    def zeros(cls, shape, fmt: FixedFormat) -> "Fixed":
        return cls(np.zeros(shape, dtype=_raw_dtype(fmt)), fmt, _trusted=True)

    # ------------------------------------------------------------- inspection
    @property
    def raw(self) -> np.ndarray:
        """The stored integers (int64; uint64 for unsigned 64-bit formats)."""
        return self._raw

    @property
    def fmt(self) -> FixedFormat:
        return self._fmt

    # HostArray hooks (shape, indexing, numpy conversion)
    @property
    def _store(self) -> np.ndarray:
        return self._raw

    def _like(self, raw: np.ndarray) -> "Fixed":
        return Fixed(raw, self._fmt, _trusted=True)

    def _decoded(self) -> np.ndarray:
        return self.to_float()

    def _native_view(self):
        return None

    def _encode(self, values) -> np.ndarray:
        return Fixed.from_float(values, self._fmt).raw

    @staticmethod
    def _convert_hint(fmt) -> str:
        return f".cast({fmt!r})"

    def to_float(self) -> np.ndarray:
        """float64 values (exact when ``|raw| < 2**53``, else rounded to nearest)."""
        return np.ldexp(self._raw.astype(np.float64), -self._fmt.exp)

    def to_fractions(self) -> list:
        """Exact values as ``fractions.Fraction`` (flattened)."""
        return [Fraction(int(r), 1 << self._fmt.exp) if self._fmt.exp >= 0
                else Fraction(int(r) << -self._fmt.exp) for r in self._raw.reshape(-1)]

    def __repr__(self) -> str:
        return f"Fixed({np.array2string(self.to_float(), threshold=8)}, {self._fmt})"

    def __bool__(self):
        raise TypeError("the truth value of a Fixed array is ambiguous; compare explicitly")

    # ------------------------------------------------------------- arithmetic
    def __add__(self, other):
        return add(self, other)

    def __radd__(self, other):
        return add(other, self)

    def __sub__(self, other):
        return sub(self, other)

    def __rsub__(self, other):
        return sub(other, self)

    def __mul__(self, other):
        return mul(self, other)

    def __rmul__(self, other):
        return mul(other, self)

    def __truediv__(self, other):
        return div(self, other)

    def __rtruediv__(self, other):
        return div(other, self)

    def __mod__(self, other):
        return mod(self, other)

    def __rmod__(self, other):
        return mod(other, self)

    def __neg__(self):
        return neg(self)

    def __pos__(self):
        return self.copy()       # host-side copy, no cycles (numpy's +x is a new array)

    def __abs__(self):
        return absolute(self)

    def __lshift__(self, n):
        return shift(self, n, left=True)

    def __rshift__(self, n):
        return shift(self, n, left=False)

    def __lt__(self, other):
        return _cmp(self, other, "lt")

    def __le__(self, other):
        return _cmp(self, other, "le")

    def __gt__(self, other):
        return _cmp(self, other, "gt")

    def __ge__(self, other):
        return _cmp(self, other, "ge")

    def __eq__(self, other):
        return _cmp(self, other, "eq")

    def __ne__(self, other):
        return _cmp(self, other, "ne")

    def cast(self, fmt: FixedFormat, rounding: str = FIXED_DEFAULT_ROUNDING,
             overflow: str = "wrap", seed: int | None = None) -> "Fixed":
        return cast(self, fmt, rounding=rounding, overflow=overflow, seed=seed)

    def sqrt(self) -> "Fixed":
        return sqrt(self)


# ------------------------------------------------------------------ helpers

def _round_scaled(v: np.ndarray, exp: int, rounding: str) -> np.ndarray:
    """Integers ``round(v * 2**exp)`` (float64 ``v``, exact), object dtype."""
    m, e = np.frexp(v)                        # v = m * 2**e, 0.5 <= |m| < 1
    mant = np.ldexp(m, 53).astype(np.int64)   # exact 53-bit integer
    shift = (e - 53 + exp).astype(np.int64)   # v * 2**exp = mant * 2**shift
    from .rounding import round_shift_right
    out = np.empty(v.shape, dtype=object)
    noise = random_for(rounding, v.size)                 # "stochastic": each lane's number
    for s in np.unique(shift):
        sel = shift == s
        mm = mant[sel].astype(object)
        out[sel] = (round_shift_right(mm, int(-s), rounding, None if noise is None else noise[sel])
                    if s < 0 else mm * (1 << int(s)))
    return out


def _dtype_format(dt: np.dtype) -> FixedFormat:
    return FixedFormat(8 * dt.itemsize, 0, dt.kind == "i")


@lru_cache(maxsize=4096)
def _int_constant(n: int) -> Fixed:
    """An integer operand as the narrowest exact fixed<size,0> (cached: operations never
    write to their operands)."""
    if n.bit_length() > 63:
        raise ValueError(f"integer {n} does not fit a 64-bit fixed format")
    c = Fixed.from_raw(np.array(n), FixedFormat(bits_for(n, n, n < 0), 0, n < 0))
    c.raw.flags.writeable = False                  # shared: a write would be a bug, loudly
    return c


def as_fixed(x, like: "Fixed | None" = None) -> Fixed:
    """Convert an operand by the mixed-operand rule (module docstring)."""
    if isinstance(x, Fixed):
        return x
    if isinstance(x, (bool, np.bool_)):
        x = int(x)
    if isinstance(x, (int, np.integer)):
        return _int_constant(int(x))
    if isinstance(x, (float, np.floating)) and not isinstance(x, np.ndarray):
        fx = float(x)
        if not np.isfinite(fx):
            raise ValueError(f"cannot use {fx} as a fixed-point operand")
        fr = Fraction(fx)
        num, exp = fr.numerator, fr.denominator.bit_length() - 1
        if fr.denominator == 1 and num:
            tz = (num & -num).bit_length() - 1        # trailing zeros -> negative exponent
            num, exp = num >> tz, -tz
        size = bits_for(num, num, num < 0)
        if size > 64:
            raise ValueError(f"float {fx} needs {size} bits as a fixed-point value")
        return Fixed.from_raw(np.array(num), FixedFormat(size, exp, num < 0))
    if isinstance(x, np.ndarray) and x.dtype.kind in "iu":
        return Fixed.from_raw(x, _dtype_format(x.dtype))
    what = type(x).__name__
    if isinstance(x, np.ndarray):
        what = f"numpy array of {x.dtype}"
    raise TypeError(f"cannot mix Fixed with {what}; convert it first with "
                    f"Fixed.from_float(x, fmt) (or Float.to_fixed for floating point)")


def _pair(a, b):
    if type(a) is not Fixed:
        a = as_fixed(a)
    if type(b) is not Fixed:
        b = as_fixed(b)
    ra, rb = a._raw, b._raw
    if ra.shape != rb.shape:
        shape = np.broadcast_shapes(ra.shape, rb.shape)   # read-only views, as broadcast_arrays
        ra = ra if ra.shape == shape else np.broadcast_to(ra, shape)
        rb = rb if rb.shape == shape else np.broadcast_to(rb, shape)
    return a, b, ra, rb


def _run(label, key, micro_fn, fast_fn, raws, fmts, out_fmt, shape):
    flats = [r.reshape(-1) for r in raws]
    dummies = lambda: [np.zeros(1, dtype=_raw_dtype(f)) for f in fmts]
    res = dispatch(label, key, micro_fn, fast_fn, flats, dummies)
    if type(res) is not np.ndarray:
        res = np.asarray(res)
    if out_fmt is None:
        return res.reshape(shape)
    dt = _raw_dtype(out_fmt)
    if res.dtype != dt:
        res = res.astype(dt)
    if res.shape != shape:
        res = res.reshape(shape)
    return Fixed(res, out_fmt, _trusted=True)


def _out(out, default: FixedFormat) -> FixedFormat:
    if out is None:
        return default
    if not isinstance(out, FixedFormat):
        raise TypeError(f"out must be a FixedFormat, got {type(out).__name__}")
    return out


# ------------------------------------------------------------ public operations

def add(a, b, out: FixedFormat | None = None) -> Fixed:
    """``a + b`` exactly (``add_format``), or wrapped into ``out`` (low bits
    truncated, high bits wrapped: only the kept bytes are computed)."""
    a, b, ra, rb = _pair(a, b)
    o = _out(out, add_format(a.fmt, b.fmt))
    fa, fb = a.fmt, b.fmt
    return _run("fixed.add", (fa, fb, o),
                lambda x, y: micro.add(x, fa, y, fb, o), lambda x, y: fast.add(x, fa, y, fb, o),
                (ra, rb), (fa, fb), o, ra.shape)


def sub(a, b, out: FixedFormat | None = None) -> Fixed:
    """``a - b`` exactly (``sub_format``), or wrapped into ``out``."""
    a, b, ra, rb = _pair(a, b)
    o = _out(out, sub_format(a.fmt, b.fmt))
    fa, fb = a.fmt, b.fmt
    return _run("fixed.sub", (fa, fb, o),
                lambda x, y: micro.add(x, fa, y, fb, o, sign=-1),
                lambda x, y: fast.add(x, fa, y, fb, o, sign=-1),
                (ra, rb), (fa, fb), o, ra.shape)


def mul(a, b, out: FixedFormat | None = None) -> Fixed:
    """``a * b`` exactly (``mul_format``: sizes and exponents add), or wrapped
    into ``out``."""
    a, b, ra, rb = _pair(a, b)
    o = _out(out, mul_format(a.fmt, b.fmt))
    fa, fb = a.fmt, b.fmt
    return _run("fixed.mul", (fa, fb, o),
                lambda x, y: micro.mul(x, fa, y, fb, o), lambda x, y: fast.mul(x, fa, y, fb, o),
                (ra, rb), (fa, fb), o, ra.shape)


def div(a, b, out: FixedFormat | None = None) -> Fixed:
    """``a / b`` truncated toward zero at ``out.exp`` (default ``div_format``:
    the dividend's format), wrapping; ``x / 0`` saturates by the sign of x."""
    a, b, ra, rb = _pair(a, b)
    o = _out(out, div_format(a.fmt, b.fmt))
    fa, fb = a.fmt, b.fmt
    return _run("fixed.div", (fa, fb, o),
                lambda x, y: micro.div(x, fa, y, fb, o), lambda x, y: fast.div(x, fa, y, fb, o),
                (ra, rb), (fa, fb), o, ra.shape)


def mod(a, b, out: FixedFormat | None = None) -> Fixed:
    """RenderMan ``mod(a, b) = a - b*floor(a/b)`` (exact; sign of ``b``;
    ``mod(a, 0) = 0``)."""
    a, b, ra, rb = _pair(a, b)
    o = _out(out, mod_format(a.fmt, b.fmt))
    fa, fb = a.fmt, b.fmt
    return _run("fixed.mod", (fa, fb, o),
                lambda x, y: micro.mod(x, fa, y, fb, o), lambda x, y: fast.mod(x, fa, y, fb, o),
                (ra, rb), (fa, fb), o, ra.shape)


def neg(a, out: FixedFormat | None = None) -> Fixed:
    a = as_fixed(a)
    o = _out(out, neg_format(a.fmt))
    fa = a.fmt
    return _run("fixed.neg", (fa, o), lambda x: micro.neg(x, fa, o), lambda x: fast.neg(x, fa, o),
                (a.raw,), (fa,), o, a.shape)


def absolute(a, out: FixedFormat | None = None) -> Fixed:
    a = as_fixed(a)
    o = _out(out, abs_format(a.fmt))
    fa = a.fmt
    return _run("fixed.abs", (fa, o), lambda x: micro.absolute(x, fa, o),
                lambda x: fast.absolute(x, fa, o), (a.raw,), (fa,), o, a.shape)


def sqrt(a) -> Fixed:
    """``floor(sqrt(a))`` in ``sqrt_format(a.fmt)``; negative values give 0."""
    a = as_fixed(a)
    o = sqrt_format(a.fmt)
    fa = a.fmt
    return _run("fixed.sqrt", (fa,), lambda x: micro.sqrt(x, fa, o), lambda x: fast.sqrt(x, fa, o),
                (a.raw,), (fa,), o, a.shape)


_SIGN_TEST = {"lt": np.less, "le": np.less_equal, "gt": np.greater,
              "ge": np.greater_equal, "eq": np.equal, "ne": np.not_equal}


def _cmp(a, b, op: str) -> np.ndarray:
    """``a op b`` as a bool array: one compare (its cost is that of the sign of a - b, the
    same for all six tests); the fast engine tests the values directly."""
    a, b, ra, rb = _pair(a, b)
    fa, fb = a.fmt, b.fmt
    test = _SIGN_TEST[op]
    return _run("fixed.compare", (fa, fb), lambda x, y: test(micro.compare(x, fa, y, fb), 0),
                lambda x, y: fast.compare(x, fa, y, fb, op), (ra, rb), (fa, fb), None, ra.shape)


def minimum(a, b) -> Fixed:
    """Elementwise minimum in ``minmax_format`` (exact)."""
    return _minmax(a, b, False)


def maximum(a, b) -> Fixed:
    """Elementwise maximum in ``minmax_format`` (exact)."""
    return _minmax(a, b, True)


def _minmax(a, b, take_max):
    a, b, ra, rb = _pair(a, b)
    fa, fb = a.fmt, b.fmt
    o = minmax_format(fa, fb)
    return _run("fixed.max" if take_max else "fixed.min", (fa, fb),
                lambda x, y: micro.minmax(x, fa, y, fb, o, take_max),
                lambda x, y: fast.minmax(x, fa, y, fb, o, take_max),
                (ra, rb), (fa, fb), o, ra.shape)


def shift(a, n: int, left: bool) -> Fixed:
    """Raw shift within ``a``'s format: ``a << n`` wraps, ``a >> n`` floors."""
    a = as_fixed(a)
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
        raise ValueError(f"shift amount must be a non-negative integer, got {n!r}")
    n = int(n)
    fa = a.fmt
    return _run("fixed.shl" if left else "fixed.shr", (fa, n),
                lambda x: micro.shift(x, fa, n, left), lambda x: fast.shift(x, fa, n, left),
                (a.raw,), (fa,), fa, a.shape)


def cast(a, fmt: FixedFormat, rounding: str = FIXED_DEFAULT_ROUNDING,
         overflow: str = "wrap", seed: int | None = None) -> Fixed:
    """``a`` in format ``fmt``: rounded with ``rounding``, out-of-range values
    wrapped or saturated with ``overflow``.  ``seed``: for "stochastic" (else
    the enclosing ``fixedfloat.rounding("stochastic", seed=...)`` block's
    stream: ``fixedfloat.rounding.op_rounding``)."""
    a = as_fixed(a)
    if not isinstance(fmt, FixedFormat):
        raise TypeError(f"fmt must be a FixedFormat, got {type(fmt).__name__}")
    rounding = op_rounding(rounding, seed)
    check_overflow(overflow)
    fa = a.fmt
    return _run("fixed.cast", (fa, fmt, rounding, overflow),
                lambda x: micro.cast(x, fa, fmt, rounding, overflow),
                lambda x: fast.cast(x, fa, fmt, rounding, overflow),
                (a.raw,), (fa,), fmt, a.shape)


# ------------------------------------------------------- rounding to an integer

def _integer_format(fmt: FixedFormat, carry: bool) -> FixedFormat:
    """The integer format ``fixed<size - exp (+1 with carry), 0>`` (at least one bit) that
    holds floor / trunc (``carry=False``) or ceil / rint (``carry=True``: rounding up may
    carry into one more bit) of every ``fmt`` value."""
    return FixedFormat(max(fmt.size - max(fmt.exp, 0), 1) + int(carry), 0, fmt.signed)


def _to_integer(a, carry: bool, rounding: str) -> Fixed:
    a = as_fixed(a)
    if a.fmt.exp <= 0:
        return a.copy()          # already an integer: a host-side copy, no cycles
    return cast(a, _integer_format(a.fmt, carry), rounding=rounding)


def floor(a) -> Fixed:
    """Largest integer <= ``a``, exact, in ``fixed<size - exp, 0>`` (one ``cast``; an
    integer format is returned unchanged, as a copy)."""
    return _to_integer(a, False, "down")


def ceil(a) -> Fixed:
    """Smallest integer >= ``a``, exact, in ``fixed<size - exp + 1, 0>`` (the carry)."""
    return _to_integer(a, True, "up")


def trunc(a) -> Fixed:
    """``a`` rounded toward zero, exact, in floor's format (``|trunc(a)| <= |a|``)."""
    return _to_integer(a, False, "zero")


def rint(a) -> Fixed:
    """``a`` rounded to an integer in the current rounding mode (``fixedfloat.rounding``,
    as for Float), in ceil's format."""
    return _to_integer(a, True, current_rounding())

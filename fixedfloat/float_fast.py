"""The fast floating-point engine: word-level numpy on encodings.

Every function takes 1-D unsigned integer arrays of encodings of one ``FloatFormat``,
returns encodings (``fmt.bits_dtype`` on the carrier paths, else uint64) and computes the correctly rounded IEEE-754 result in the
given rounding mode (``rounding.ROUNDING_MODES``), with the NaN rule of x86
SSE: a NaN result is the first NaN operand with its quiet bit set; an
invalid operation returns ``fmt.default_nan``.  ``ftz=True`` reads subnormal
operands as signed zeros and replaces subnormal results by signed zeros.

Which path computes what (``path_for``):

* ``"native32"`` -- binary32, ``half_even``: numpy float32 itself (the CPU's
  IEEE hardware; its NaN behaviour is the rule above: tests check the exact
  ``"int"`` path against numpy bit for bit, NaNs included).
* ``"native64"`` -- binary64, ``half_even``: numpy float64 itself.
  (``Float`` operators take these two paths without calling this module:
  ``floating`` applies the ufunc to float views of the stored encodings, with
  numpy broadcasting and no copies -- that is what keeps the fast engine
  within a few percent of numpy at 1e6 lanes.  It does the same for
  comparisons, floor/ceil/trunc/rint, min/max (fmin/fmax plus the -0 < +0 and
  two-NaN rules) and binary32 <-> binary64 conversion, and with flush-to-zero
  or in the directed modes for + - * / sqrt and comparisons (``float_native``);
  tests check each shortcut against the integer code here.)
* a *carrier* plan (``float_carrier.plan``: ``"f32"``, ``"f32/ro"``,
  ``"f32/adjust"``, ``"f32/hw"``, ``"f64"``, ``"f64/ro"``, ``"f64/adjust"``, ``"f64/hw"``) --
  the operation in numpy float32 or float64, then one correct rounding to the format, exact
  by the conditions ``float_carrier`` states (innocuous double rounding, exact products and
  sums, round-to-odd or the neighbour chosen from an exact residual, or the FPU rounding in
  the mode's own direction, ``fpu_rounding``); the lanes it hands back
  (special operands, results that are not normal numbers of the format) are recomputed by
  the integer path below.
* ``"int"`` -- everything else: exact integer arithmetic on
  (sign, integer significand, exponent) with a sticky bit, rounded once by
  ``round_pack``.  int64 lanes when ``p <= 26`` (all intermediates < 2**58),
  Python-int object lanes otherwise.
"""

from __future__ import annotations

import numpy as np

from . import float_carrier as C
from . import rounding as R
from .float_format import FLOAT32, FLOAT64, FloatFormat

U64 = np.uint64
I64 = np.int64


# -- integer helpers that work on int64 and on object (Python int) arrays ---
def _int_dtype(fmt: FloatFormat):
    return I64 if fmt.precision <= 26 else object


def _asdt(x, dt):
    if dt is object:
        return np.array([int(v) for v in np.asarray(x).reshape(-1)], dtype=object)
    return np.asarray(x).astype(dt)


def _bitlen(x: np.ndarray) -> np.ndarray:
    """Bit length of each non-negative element, as int64."""
    if x.dtype == object:
        return np.array([int(v).bit_length() for v in x], dtype=I64)
    # frexp's exponent is the bit length, exact below 2**53; above, rounding to
    # float64 can carry into the next power of two: step back where it did
    e = np.frexp(x.astype(np.float64))[1].astype(I64)
    return e - ((e > 0) & ((x >> np.maximum(e - 1, 0).astype(x.dtype)) == 0))


def _shl(x, s):
    if x.dtype == object:
        return np.array([int(a) << int(b) for a, b in zip(x, s)], dtype=object)
    return x << s


def _shr(x, s):
    if x.dtype == object:
        return np.array([int(a) >> int(b) for a, b in zip(x, s)], dtype=object)
    return x >> s


def _one_shl(s, dt):
    if dt is object:
        return np.array([1 << int(b) for b in s], dtype=object)
    return np.left_shift(np.ones(s.shape, I64), s)


# -- decode / encode ----------------------------------------------------------
def decode(bits: np.ndarray, fmt: FloatFormat, dt=None):
    """(sign 0/1 int64, sig integer (dtype dt), E int64, nan, inf) with value
    ``(-1)**sign * sig * 2**E`` for finite encodings (zeros: sig 0)."""
    dt = dt or _int_dtype(fmt)
    m = fmt.man_bits
    bits = bits.astype(U64)
    sign = (bits >> U64(fmt.width - 1)).astype(I64)
    ef = ((bits >> U64(m)) & U64(fmt.exp_mask)).astype(I64)
    frac = (bits & U64((1 << m) - 1)).astype(I64)
    sig = np.where(ef > 0, frac | (1 << m), frac)
    E = np.maximum(ef, 1) - fmt.bias - m
    nan = (ef == fmt.exp_mask) & (frac != 0)
    inf = (ef == fmt.exp_mask) & (frac == 0)
    return sign, _asdt(sig, dt), E.astype(I64), nan, inf


def round_pack(sign, sig, E, sticky, fmt: FloatFormat, mode: str, ftz: bool = False,
               random=None) -> np.ndarray:
    """Encode ``(-1)**sign * (sig + s) * 2**E`` rounded in ``mode``, where
    ``sig >= 0`` is an integer and ``s`` is 0 if not ``sticky`` else some
    value in (0, 1).  Handles subnormals, overflow (inf or the largest
    finite, by mode) and exact zeros (signed ``sign``).  The increment and the
    overflow choice are ``rounding.increment`` / ``overflow_to_inf`` (magnitude
    form).  For "stochastic" the caller keeps at least six dropped bits above
    a sticky (``rounding.residual7``); ``random``: the lanes' numbers (default: the
    bound mode's, for lanes 0, 1, ...)."""
    dt = object if sig.dtype == object else I64
    m, p = fmt.man_bits, fmt.precision
    sign = np.asarray(sign, I64)
    E = np.asarray(E, I64)
    sticky = np.asarray(sticky, bool)
    L = _bitlen(sig)
    qmin = fmt.emin - m
    q = E + L - 1 - m if ftz else np.maximum(E + L - 1 - m, qmin)
    shift = q - E
    s = np.clip(shift, 0, L + 2)
    left = np.maximum(-shift, 0)
    sig = _shl(sig, left)
    qv = _shr(sig, s)
    rem = sig - _shl(qv, s)
    half = np.where(s > 0, _one_shl(np.maximum(s - 1, 0), dt), 0)
    if dt is object:
        half = half.astype(object)
    rnd = (s > 0) & (rem >= half)                  # the round bit (none when nothing is dropped)
    below = (rem - np.where(rnd, half, 0)) != 0    # dropped bits under it
    neg = sign == 1
    # (stochastic: where all of sig is dropped, the residual at its true place, to 7 bits)
    inc = R.increment(mode, neg, (qv & 1) == 1, rnd, below | sticky,
                      residual=lambda: R.residual7(rem, np.clip(shift, 0, L + 7), sticky),
                      random=random)
    qv = qv + inc.astype(I64)
    carry = qv >= (1 << p)
    qv = np.where(carry, qv >> 1, qv)
    q = q + carry
    qv = qv.astype(I64)
    ef = np.where(qv >= (1 << m), q - qmin + 1, 0)
    frac = qv & ((1 << m) - 1)
    over = ef >= fmt.exp_mask
    to_inf = R.overflow_to_inf(mode, neg)
    out = (ef.astype(U64) << U64(m)) | frac.astype(U64)
    out = np.where(over, np.where(to_inf, U64(fmt.inf_bits), U64(fmt.max_bits)), out)
    if ftz:
        out = np.where((q < qmin) | (qv == 0), U64(0), out)
    return out | (sign.astype(U64) << U64(fmt.width - 1))


def _quiet(bits, fmt):
    return bits | U64(fmt.quiet_bit)


def _nan_rule(a, b, nan_a, nan_b, invalid, result, fmt):
    """First NaN operand quieted; else default NaN where invalid; else result."""
    out = np.where(invalid, U64(fmt.default_nan), result)
    if b is not None:
        out = np.where(nan_b, _quiet(b, fmt), out)
    return np.where(nan_a, _quiet(a, fmt), out)


def flush(bits: np.ndarray, fmt: FloatFormat) -> np.ndarray:
    """Subnormal encodings -> signed zero (flush-to-zero / denormals-are-zero)."""
    sub = ((bits >> U64(fmt.man_bits)) & U64(fmt.exp_mask)) == 0
    return np.where(sub, bits & U64(fmt.sign_bit), bits)


# -- paths --------------------------------------------------------------------
def path_for(op: str, fmt: FloatFormat, mode: str, ftz: bool = False) -> str:
    """Which computation path the fast engine takes (module docstring);
    flush-to-zero never uses the native paths (their underflow differs)."""
    if mode == "half_even" and fmt == FLOAT32 and not ftz:
        return "native32"
    if mode == "half_even" and fmt == FLOAT64 and not ftz:
        return "native64"
    plan = C.plan(op, fmt, mode)
    return "int" if plan is None else plan.name


def _carrier_plan(path: str, op: str, fmt: FloatFormat, mode: str):
    """The carrier plan named ``path`` (ValueError if it is not the plan of op/fmt/mode)."""
    plan = C.plan(op, fmt, mode)
    if plan is None or plan.name != path:
        raise ValueError(f"path {path!r} is not the carrier plan of {op} on {fmt.name} in "
                         f"{mode} ({'int' if plan is None else plan.name!r})")
    return plan


def _random_of(mode, n: int):
    """The "stochastic" lanes' numbers (None for the other modes)."""
    return R.random_for(mode, n) if R.needs_random(mode) else None


def _redo(out, idx, exact, *arrays, random=None):
    """``out`` with lanes ``idx`` recomputed by ``exact(*arrays_at_idx, random=...)``."""
    if idx.size:
        r = exact(*(x[idx] for x in arrays), random=None if random is None else random[idx])
        out[idx] = r.astype(out.dtype, copy=False)
    return out


def to_float64(bits: np.ndarray, fmt: FloatFormat) -> np.ndarray:
    """Exact float64 value of each encoding (NaNs: some float64 NaN)."""
    if fmt == FLOAT64:
        return bits.astype(U64).view(np.float64)
    sign, sig, E, nan, inf = decode(bits, fmt, I64)
    v = np.ldexp(sig.astype(np.float64), E.astype(np.int32))
    v = np.where(inf, np.inf, v)
    v = np.where(nan, np.nan, v)
    return np.where(sign == 1, -v, v)


def from_float64(x: np.ndarray, fmt: FloatFormat, mode: str, ftz: bool = False) -> np.ndarray:
    """Round float64 values to ``fmt`` in ``mode``.  NaNs keep their sign and
    top payload bits and are quieted (as x86 conversions do)."""
    x = np.asarray(x, np.float64).reshape(-1)
    bits = x.view(U64)
    if fmt == FLOAT64 and not ftz:
        return _quiet_if_nan(bits.copy(), FLOAT64)
    rnd = _random_of(mode, len(x))
    out, idx = C.from_values(x, fmt, mode, ftz, rnd)
    return _redo(out, idx, lambda b, random: _exact_from_float64(b, fmt, mode, ftz, random),
                 bits, random=rnd)


def _exact_from_float64(bits, fmt, mode, ftz, random=None):
    sign, sig, E, nan, inf = decode(bits, FLOAT64, I64)
    out = round_pack(sign, sig, E, np.zeros(len(bits), bool), fmt, mode, ftz, random)
    return _special_convert(out, bits, FLOAT64, fmt, sign, nan, inf)


def _quiet_if_nan(bits, fmt):
    ef = (bits >> U64(fmt.man_bits)) & U64(fmt.exp_mask)
    frac = bits & U64((1 << fmt.man_bits) - 1)
    return np.where((ef == fmt.exp_mask) & (frac != 0), _quiet(bits, fmt), bits)


def _special_convert(out, bits, src: FloatFormat, dst: FloatFormat, sign, nan, inf):
    frac = bits & U64((1 << src.man_bits) - 1)
    d = dst.man_bits - src.man_bits
    payload = frac << U64(d) if d >= 0 else frac >> U64(-d)
    nanbits = (sign.astype(U64) << U64(dst.width - 1)) | U64(dst.inf_bits | dst.quiet_bit) | payload
    infbits = (sign.astype(U64) << U64(dst.width - 1)) | U64(dst.inf_bits)
    return np.where(nan, nanbits, np.where(inf, infbits, out))


def convert(bits: np.ndarray, src: FloatFormat, dst: FloatFormat, mode: str,
            ftz: bool = False) -> np.ndarray:
    """Round encodings of ``src`` to ``dst`` in ``mode`` (NaN: sign and top
    payload bits kept, quieted)."""
    rnd = _random_of(mode, len(bits))
    out, idx = C.convert(bits, src, dst, mode, ftz, rnd)
    return _redo(out, idx, lambda b, random: _exact_convert(b, src, dst, mode, ftz, random),
                 bits, random=rnd)


def _exact_convert(bits, src, dst, mode, ftz=False, random=None):
    bits = bits.astype(U64)
    if ftz:
        bits = flush(bits, src)
    dt = object if max(src.precision, dst.precision) > 26 else I64
    sign, sig, E, nan, inf = decode(bits, src, dt)
    out = round_pack(sign, sig, E, np.zeros(len(bits), bool), dst, mode, ftz, random)
    out = _special_convert(out, bits, src, dst, sign, nan, inf)
    return flush(out, dst) if ftz else out


# -- arithmetic ----------------------------------------------------------------
def add(a, b, fmt, mode, ftz=False, path=None):
    return _binary("add", a, b, fmt, mode, ftz, path)


def sub(a, b, fmt, mode, ftz=False, path=None):
    return _binary("sub", a, b, fmt, mode, ftz, path)


def mul(a, b, fmt, mode, ftz=False, path=None):
    return _binary("mul", a, b, fmt, mode, ftz, path)


def div(a, b, fmt, mode, ftz=False, path=None):
    return _binary("div", a, b, fmt, mode, ftz, path)


def sqrt(a, fmt, mode, ftz=False, path=None):
    path = path or path_for("sqrt", fmt, mode, ftz)
    if path in ("native32", "native64"):
        a = a.astype(U64)
        if ftz:
            a = flush(a, fmt)
        ft = np.float32 if path == "native32" else np.float64
        src = a.astype(np.uint32).view(ft) if ft is np.float32 else a.view(ft)
        with np.errstate(all="ignore"):
            out = np.sqrt(src).view(np.uint32 if ft is np.float32 else U64).astype(U64)
        return flush(out, fmt) if ftz else out
    if path == "int":
        return _exact_sqrt(a, fmt, mode, ftz)
    plan = _carrier_plan(path, "sqrt", fmt, mode)
    rnd = _random_of(mode, len(a))
    out, idx = C.sqrt(a, fmt, mode, ftz, plan, rnd)
    return _redo(out, idx, lambda x, random: _exact_sqrt(x, fmt, mode, ftz, random), a,
                 random=rnd)


def _exact_sqrt(a, fmt, mode, ftz=False, random=None):
    a = a.astype(U64)
    if ftz:
        a = flush(a, fmt)
    sign, sig, E, nan, inf = decode(a, fmt)
    zero = sig == 0
    invalid = (sign == 1) & ~zero & ~nan
    res = _int_sqrt(sig, E, fmt, mode, ftz, random)
    res = np.where(zero | inf, a, res)
    out = _nan_rule(a, None, nan, None, invalid, res, fmt)
    return flush(out, fmt) if ftz else out


_NP_OPS = {"add": np.add, "sub": np.subtract, "mul": np.multiply, "div": np.divide}


def _binary(op, a, b, fmt, mode, ftz, path):
    path = path or path_for(op, fmt, mode, ftz)
    if path not in ("native32", "native64", "int"):
        plan = _carrier_plan(path, op, fmt, mode)
        rnd = _random_of(mode, len(a))
        out, idx = C.binary(op, a, b, fmt, mode, ftz, plan, rnd)
        return _redo(out, idx, lambda x, y, random: _binary_int(op, x, y, fmt, mode, ftz, "int", random),
                     a, b, random=rnd)
    return _binary_int(op, a, b, fmt, mode, ftz, path)


def _binary_int(op, a, b, fmt, mode, ftz, path, random=None):
    a = a.astype(U64)
    b = b.astype(U64)
    if ftz:
        a, b = flush(a, fmt), flush(b, fmt)
    if path in ("native32", "native64"):
        if path == "native32":
            x, y, back = a.astype(np.uint32).view(np.float32), b.astype(np.uint32).view(np.float32), np.uint32
        else:
            x, y, back = a.view(np.float64), b.view(np.float64), U64
        with np.errstate(all="ignore"):
            out = _NP_OPS[op](x, y).view(back).astype(U64)
        return flush(out, fmt) if ftz else out
    sa, ma, Ea, nan_a, inf_a = decode(a, fmt)
    sb, mb, Eb, nan_b, inf_b = decode(b, fmt)
    if op == "sub":
        sb = 1 - sb
    za, zb = ma == 0, mb == 0
    res = {"add": _int_add, "sub": _int_add, "mul": _int_mul, "div": _int_div}[op](
        sa, ma, Ea, sb, mb, Eb, fmt, mode, ftz, random)
    sx = (sa ^ sb).astype(U64) << U64(fmt.width - 1)
    if op in ("add", "sub"):
        invalid = inf_a & inf_b & (sa != sb)
        res = np.where(inf_a, a, np.where(inf_b, (b & U64(fmt.inf_bits)) | (sb.astype(U64) << U64(fmt.width - 1)), res))
    elif op == "mul":
        invalid = (inf_a & zb) | (inf_b & za)
        res = np.where(inf_a | inf_b, sx | U64(fmt.inf_bits), res)
    else:
        invalid = (inf_a & inf_b) | (za & zb)
        res = np.where(inf_a | (zb & ~za), sx | U64(fmt.inf_bits), res)
        res = np.where(inf_b & ~inf_a, sx, res)
    out = _nan_rule(a, b, nan_a, nan_b, invalid & ~nan_a & ~nan_b, res, fmt)
    return flush(out, fmt) if ftz else out


def _int_add(sa, ma, Ea, sb, mb, Eb, fmt, mode, ftz=False, random=None):
    p = fmt.precision
    swap = Eb > Ea
    sA, mA, EA = np.where(swap, sb, sa), np.where(swap, mb, ma), np.where(swap, Eb, Ea)
    sB, mB, EB = np.where(swap, sa, sb), np.where(swap, ma, mb), np.where(swap, Ea, Eb)
    D = EA - EB
    Dc = np.minimum(D, p + 4)
    t = np.minimum(D - Dc, p + 1)
    bq = _shr(mB, t)
    sticky = (mB - _shl(bq, t)) != 0
    A = _shl(mA, Dc)
    same = sA == sB
    mag_same = A + bq
    diff = A - bq - sticky.astype(I64)
    S = np.where(same, mag_same, diff)
    neg = S < 0
    S = np.where(neg, -S, S)
    sign = np.where(same, sA, np.where(neg, 1 - sA, sA))
    exact_zero = (S == 0) & ~sticky
    sign = np.where(exact_zero, np.where(same, sA, 1 if R.zero_sum_negative(mode) else 0), sign)
    return round_pack(sign, S, EA - Dc, sticky, fmt, mode, ftz, random)


def _int_mul(sa, ma, Ea, sb, mb, Eb, fmt, mode, ftz=False, random=None):
    return round_pack(sa ^ sb, ma * mb, Ea + Eb, np.zeros(len(sa), bool), fmt, mode, ftz, random)


def _normalise(m, E, p):
    """Shift nonzero significands left to exactly p bits."""
    k = np.where(m != 0, p - _bitlen(m), 0)
    return _shl(m, k), E - k


def _int_div(sa, ma, Ea, sb, mb, Eb, fmt, mode, ftz=False, random=None):
    p = fmt.precision
    g = 1 + R.exact_bits(mode)          # quotient bits kept below p (p + g or p + g + 1 in all)
    ma, Ea = _normalise(ma, Ea, p)
    mb, Eb = _normalise(mb, Eb, p)
    mbs = np.where(mb == 0, 1, mb)
    if ma.dtype == object:
        mbs = mbs.astype(object)
    num = _shl(ma, np.full(len(ma), p + g, I64))
    q = num // mbs
    r = num - q * mbs
    return round_pack(sa ^ sb, q, Ea - Eb - (p + g), r != 0, fmt, mode, ftz, random)


def _isqrt(n):
    if n.dtype == object:
        import math
        return np.array([math.isqrt(int(v)) for v in n], dtype=object)
    r = np.floor(np.sqrt(n.astype(np.float64))).astype(I64)
    for _ in range(2):
        r = np.where(r * r > n, r - 1, r)
        r = np.where((r + 1) * (r + 1) <= n, r + 1, r)
    return r


def _int_sqrt(m, E, fmt, mode, ftz=False, random=None):
    p = fmt.precision
    m, E = _normalise(m, E, p)
    odd = (E & 1) == 1
    m = _shl(m, odd.astype(I64))
    E = E - odd
    k = (p + 4) // 2 + R.exact_bits(mode) - 1       # root bits kept below p: k - p/2 or so
    if m.dtype != object and p + 1 + 2 * k > 62:
        m = m.astype(object)
    n = _shl(m, np.full(len(m), 2 * k, I64))
    r = _isqrt(n)
    return round_pack(np.zeros(len(m), I64), r, (E - 2 * k) // 2, (r * r) != n, fmt, mode, ftz,
                      random)

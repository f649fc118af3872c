"""Float <-> Fixed conversions and exponent manipulation (ldexp, frexp).

API
---
``to_fixed(x: Float, fmt: FixedFormat, rounding="zero", overflow="wrap") -> Fixed``
    (also ``Float.to_fixed``).  ``x * 2**fmt.exp`` rounded once to an integer
    with ``rounding`` (any of ``rounding.ROUNDING_MODES``), then wrapped modulo
    ``2**fmt.size`` or saturated to the format's range (``overflow``).  Exact:
    every bit of ``x`` that fits the format is kept (binary32 -> fixed<64,32>
    keeps all of them for |x| < 2**31).  NaN -> 0.  +-inf -> the format's
    max / min in *both* overflow modes (an infinity has no low bits to wrap).
    ``-0`` -> 0.

``from_fixed(x: Fixed, fmt: FloatFormat = FLOAT32, rounding=None) -> Float``
    (also ``Float.from_fixed``).  The exact value of ``x`` (any FixedFormat up
    to 64 bits, signed or not, any exponent) rounded once to ``fmt`` with
    ``rounding`` (default: the current mode): overflow -> inf or the largest
    finite number by mode, tiny values -> subnormals; 0 -> +0.

``ldexp(x: Float, n) -> Float``
    ``x * 2**n`` rounded once in the current mode (overflow -> inf / largest
    finite by mode, underflow -> correctly rounded subnormal or zero).  ``n``:
    a ``Fixed`` integer format (``exp == 0``) or an int / int array; it
    broadcasts against ``x``.  ``n`` beyond +-16383 acts as +-16383 (every
    finite result already saturates there); a ``Fixed`` ``n`` wider than 15
    bits is first narrowed by a saturating ``fixed.cast`` (charged as such).
    Zeros, infinities keep their value; NaNs are quieted.

``frexp(x: Float) -> (m: Float, e: Fixed)``
    For finite nonzero ``x`` (subnormals included): ``m`` in [0.5, 1) with the
    sign of ``x`` and ``x == m * 2**e`` exactly; ``e`` in ``FixedFormat(16, 0)``.
    Zeros, infinities: ``m = x``, ``e = 0``; NaN: ``m`` = x quieted, ``e = 0``
    (C's frexp).  (Only in formats with 2 exponent bits is 0.5 subnormal; there
    ``m`` is rounded in the current mode.)

Flush-to-zero (``floating.flush_to_zero``) applies: subnormal Float operands
read as signed zeros; subnormal Float results become signed zeros.

Engines: every op goes through ``engine.dispatch``.  The microcode programs
below use ``fixedfloat.words`` / ``fixedfloat.alu`` micro-ops only, with no
data-dependent Python control flow: variable shifts are masked power-of-two
steps, leading-zero normalisation is masked steps, rounding adds a
mode-dependent increment computed from the lsb, round and sticky bits.  The
fast engine computes the same bits with numpy: for binary32 / binary64 (and
fixed exponents within +-900) on numpy's IEEE floats -- exact power-of-two
scaling, floor/ceil/trunc/rint, one correctly rounded float64 -> float32
step moved to its neighbour for the other modes -- with the rare lanes that
arithmetic cannot do exactly (NaN, inf, wrapping beyond int64, fixed values
over 53 bits) recomputed by the exact int64 path, which also serves every
other format.
"""

from __future__ import annotations

import numpy as np

from . import alu
from . import float_fast as _ff
from . import words as W
from .engine import dispatch
from .fixed import Fixed, cast as _fixed_cast
from .fixed_format import FixedFormat
from .float_format import FLOAT32, FLOAT64, FloatFormat
from .floating import Float, ftz_enabled
from .rounding import check_overflow, check_rounding, current_rounding

__all__ = ["to_fixed", "from_fixed", "ldexp", "frexp", "FREXP_EXP_FORMAT", "N_LIMIT"]

U64 = np.uint64
I64 = np.int64
NEAREST = ("half_even", "half_away", "half_up")

#: Format of frexp's exponent.
FREXP_EXP_FORMAT = FixedFormat(16, 0)
#: |n| of ldexp is clamped to this (every finite result already saturates).
N_LIMIT = (1 << 14) - 1
_N_FMT = FixedFormat(15, 0)


def _fixed_raw_dtype(fmt: FixedFormat):
    return U64 if (fmt.size == 64 and not fmt.signed) else I64


# =============================================================================
# fast engine, exact int64 path (any format; also the fallback for the lanes
# the native path below leaves out)
# =============================================================================
def _bitlen_u64(x: np.ndarray) -> np.ndarray:
    n = np.zeros(x.shape, I64)
    v = x.astype(U64)
    for s in (32, 16, 8, 4, 2, 1):
        big = (v >> U64(s)) > 0
        n += np.where(big, s, 0)
        v = np.where(big, v >> U64(s), v)
    return n + (v > 0)


def _round_inc(q, rem, half, s, neg, mode):
    """Rounding increment (bool) of ``q`` = floor(mag / 2**s), ``rem`` the
    dropped bits, ``half`` = 2**(s-1) (for s > 0), magnitude of a value with
    sign ``neg``."""
    inexact = rem != 0
    pos = s > 0
    above = pos & (rem > half)
    tie = pos & (rem == half) & inexact
    if mode == "zero":
        return np.zeros(q.shape, bool)
    if mode == "down":
        return inexact & neg
    if mode == "up":
        return inexact & ~neg
    if mode == "half_even":
        return above | (tie & ((q & 1) == 1))
    if mode == "half_away":
        return above | tie
    return above | (tie & ~neg)          # half_up


def _int_to_fixed(bits, src: FloatFormat, out: FixedFormat, mode, overflow, ftz):
    bits = bits.astype(U64)
    if ftz:
        bits = _ff.flush(bits, src)
    sign, sig, E, nan, inf = _ff.decode(bits, src, I64)
    neg = sign == 1
    t = E + out.exp                                  # value * 2**exp = sig * 2**t
    L = _bitlen_u64(sig.astype(U64))
    usig = sig.astype(U64)
    tl = np.clip(t, 0, 63).astype(U64)
    left = np.where(t >= 64, U64(0), usig << tl)     # modulo 2**64
    huge = (sig != 0) & (L + t > 64)                 # magnitude >= 2**64
    s = np.clip(-t, 0, 60)
    q = sig >> s
    rem = sig - (q << s)
    half = np.where(s > 0, np.left_shift(np.ones_like(s), np.maximum(s - 1, 0)), 0)
    right = (q + _round_inc(q, rem, half, s, neg, mode)).astype(U64)
    mag = np.where(t >= 0, left, right)
    raw_u = np.where(neg, (~mag) + U64(1), mag)      # two's complement modulo 2**64
    size = out.size
    if out.signed:
        sh = 64 - size
        raw = (raw_u << U64(sh)).view(I64) >> I64(sh) if sh else raw_u.view(I64)
    else:
        raw = raw_u & U64((1 << size) - 1) if size < 64 else raw_u
    dt = _fixed_raw_dtype(out)
    raw = raw.astype(dt)
    sat_hi = np.array(out.max_raw).astype(dt)
    sat_lo = np.array(out.min_raw).astype(dt)
    if overflow == "saturate":
        lim_pos, lim_neg = U64(out.max_raw), U64(-out.min_raw)
        over = huge | np.where(neg, mag > lim_neg, mag > lim_pos)
        raw = np.where(over, np.where(neg, sat_lo, sat_hi), raw)
    raw = np.where(inf, np.where(neg, sat_lo, sat_hi), raw)
    return np.where(nan, np.zeros((), dt), raw).astype(dt)


def _int_from_fixed(raw, src: FixedFormat, dst: FloatFormat, mode, ftz):
    if src.signed:
        r = raw.astype(I64)
        neg = r < 0
        mag = np.where(neg, (~r.view(U64)) + U64(1), r.view(U64))
    else:
        neg = np.zeros(raw.shape, bool)
        mag = raw.astype(U64)
    L = _bitlen_u64(mag)
    sh = np.maximum(L - 60, 0).astype(U64)
    sticky = (mag & ((U64(1) << sh) - U64(1))) != 0
    sig = (mag >> sh).astype(I64)
    E = sh.astype(I64) - src.exp
    return _ff.round_pack(neg.astype(I64), sig, E, sticky, dst, mode, ftz)


def _int_ldexp(bits, n, fmt: FloatFormat, mode, ftz):
    bits = bits.astype(U64)
    if ftz:
        bits = _ff.flush(bits, fmt)
    sign, sig, E, nan, inf = _ff.decode(bits, fmt, I64)
    res = _ff.round_pack(sign, sig, E + n.astype(I64), np.zeros(len(bits), bool), fmt, mode, ftz)
    keep = inf | (sig == 0)
    res = np.where(keep, bits, res)
    return np.where(nan, bits | U64(fmt.quiet_bit), res)


def _int_frexp(bits, fmt: FloatFormat, mode, ftz):
    bits = bits.astype(U64)
    if ftz:
        bits = _ff.flush(bits, fmt)
    sign, sig, E, nan, inf = _ff.decode(bits, fmt, I64)
    L = _bitlen_u64(sig.astype(U64))
    m = _ff.round_pack(sign, sig, -L, np.zeros(len(bits), bool), fmt, mode, ftz)
    special = inf | nan | (sig == 0)
    m = np.where(special, np.where(nan, bits | U64(fmt.quiet_bit), bits), m)
    e = np.where(special, 0, E + L).astype(I64)
    return m, e


# =============================================================================
# fast engine, native path: binary32 / binary64 through numpy's IEEE floats
# =============================================================================
# Every step below is exact except the one rounding named, so each result is
# the same bits as the int64 path (tests compare both engines and exact
# Fraction references):
#
# * scaling by a power of two is exact unless it overflows or underflows:
#   |exp| <= _EXP_LIMIT keeps every nonzero fixed<=64 value inside float64's
#   normal range and every scaled binary32 value above 2**-1074 (binary32 with
#   0 <= exp <= 127 is scaled in float32).  An overflow gives inf, which the
#   saturation clamps correctly (the true value is beyond every fixed range)
#   and the wrap hands to the integer path; a binary64 value scaled down may
#   underflow, which only matters where floor / ceil would see a zero
#   (handled where it is done);
# * floor / ceil / trunc / rint of a float are exact, and so is a - floor(a)
#   for a >= 0 (Sterbenz), which the half_away / half_up rules compare with 1/2;
# * float64 -> float32 (cvtsd2ss) is one correctly rounded (nearest-even)
#   step; the directed and half_away / half_up modes then move to the
#   neighbour (np.nextafter) decided by exact float64 comparisons.
#
# Lanes the native arithmetic cannot do exactly (NaN, inf, out-of-range
# to_fixed results, fixed values of more than 53 bits) are recomputed by the
# int64 path on just those lanes.
_NATIVE = {FLOAT32: np.float32, FLOAT64: np.float64}
_EXP_LIMIT = 900
_F32_MIN_NORMAL = 2.0 ** -126
_F32_OVER_TIE = 2.0 ** 128 - 2.0 ** 103      # midway between max binary32 and 2**128


def _native_view(bits, fmt: FloatFormat):
    """The encodings as numpy floats (no copy when ``bits`` has the format's dtype)."""
    return np.asarray(bits).astype(fmt.bits_dtype, copy=False).view(_NATIVE[fmt])


def _flush_native(x, fmt: FloatFormat):
    """Subnormals -> signed zeros (numpy floats of ``fmt``)."""
    tiny = x.dtype.type(2.0 ** (fmt.emin))
    return np.where(np.abs(x) < tiny, np.copysign(x.dtype.type(0), x), x)


_NATIVE_ROUND = {"zero": np.trunc, "down": np.floor, "up": np.ceil, "half_even": np.rint}


def _round_native(v, mode, in_place=False):
    """``v`` (float array) rounded to integers in ``mode``; exact (inf, NaN
    kept).  ``in_place``: ``v`` may be overwritten."""
    if mode in _NATIVE_ROUND:
        return _NATIVE_ROUND[mode](v, out=v if in_place else None)
    a = np.abs(v)
    f = np.floor(a)
    d = a - f                                   # exact: the fraction of |v|
    if mode == "half_away":
        inc = d >= 0.5
    else:                                       # half_up: ties toward +inf
        inc = np.where(v < 0, d > 0.5, d >= 0.5)
    return np.copysign(f + inc, v)


def _fix_lanes(out, bad, compute):
    """``out`` with the lanes where ``bad`` replaced by ``compute(indices)``."""
    idx = np.flatnonzero(bad)
    if idx.size:
        out = np.array(out, copy=True) if not out.flags.writeable else out
        out[idx] = compute(idx)
    return out


def _native_to_fixed(bits, src: FloatFormat, out: FixedFormat, mode, overflow, ftz):
    x = _native_view(bits, src)
    if ftz:
        x = _flush_native(x, src)
    if src == FLOAT32 and 0 <= out.exp <= 127:  # 2**exp a float32: the product exact or inf
        v = x * np.float32(2.0 ** out.exp) if out.exp else x
    else:
        v = x.astype(np.float64, copy=False)
        if out.exp:
            v = v * (2.0 ** out.exp)
        if src == FLOAT64 and out.exp < 0 and mode in ("up", "down"):
            # an underflow to zero would lose the sign of the rounding; 0 and
            # +-1 are then the only results: use the unscaled value (|x| < 1)
            v = np.where(v == 0, x, v)
    r = _round_native(v, mode, in_place=v is not x)
    s, signed = out.size, out.signed
    top = s - 1 if signed else s                # |raw| < 2**top fits the format
    if overflow == "saturate" and top <= 62:
        lo = float(out.min_raw)                 # 0 or -2**top: exact
        exact_hi = int(r.dtype.type(out.max_raw)) == out.max_raw
        cap = float(out.max_raw) if exact_hi else 2.0 ** top    # a power of two: exact
        r = np.clip(r, r.dtype.type(lo), r.dtype.type(cap), out=r if r is not x else None)  # NaN stays
        nan = np.isnan(r)
        has_nan = bool(nan.any())
        if has_nan:
            r = np.where(nan, r.dtype.type(0), r)               # NaN -> 0
        raw = r.astype(I64)
        if not exact_hi:
            raw = np.minimum(raw, I64(out.max_raw))
        return raw
    # wrap (or saturate of a 63/64-bit format): lanes inside the format need
    # no work; lanes inside int64 wrap by shifts; the rest take the int path
    lim = 2.0 ** min(top, 63)
    ok = (np.abs(r) < lim) if signed else ((r >= 0) & (r < lim))
    if bool(ok.all()):
        raw = r.astype(I64)
    else:
        ok = np.abs(r) < 2.0 ** 63
        if overflow == "saturate":              # 64-bit formats: no wrapping lanes
            ok &= (np.abs(r) < lim) if signed else ((r >= 0) & (r < lim))
        raw = np.where(ok, r, r.dtype.type(0)).astype(I64)
        if s < 64:
            if signed:
                raw = (raw << I64(64 - s)) >> I64(64 - s)
            else:
                raw = raw & I64((1 << s) - 1)
        flat = np.asarray(bits).reshape(-1)
        raw = _fix_lanes(raw, ~ok, lambda i: _int_to_fixed(flat[i], src, out, mode, overflow, ftz)
                         .astype(U64).view(I64))
    return raw.view(U64) if _fixed_raw_dtype(out) is U64 else raw


def _f64_to_f32(v, mode, ftz):
    """float64 values (exact; +-inf allowed, no NaN) rounded once to binary32 in
    ``mode`` (``ftz``: results below 2**-126 after rounding with an unbounded
    exponent become signed zeros), as float32."""
    y = v.astype(np.float32)                                  # nearest-even
    if mode != "half_even":
        yd = y.astype(np.float64)
        if mode == "down":
            y = np.where(yd > v, np.nextafter(y, np.float32(-np.inf)), y)
        elif mode == "up":
            y = np.where(yd < v, np.nextafter(y, np.float32(np.inf)), y)
        elif mode == "zero":
            y = np.where(np.abs(yd) > np.abs(v), np.nextafter(y, np.float32(0)), y)
        else:
            d = v - yd                                        # exact (Sterbenz)
            n = np.nextafter(y, np.where(d > 0, np.float32(np.inf), np.float32(-np.inf)))
            tie = (d != 0) & (n.astype(np.float64) - v == d)  # v midway between y and n
            pick = tie & ((np.abs(n) > np.abs(y)) if mode == "half_away" else (n > y))
            y = np.where(pick, n, y)
            if mode == "half_up":   # the tie between -max and -2**128 goes to -max
                y = np.where(v == -_F32_OVER_TIE, np.float32(-np.finfo(np.float32).max), y)
    if ftz:
        tiny = np.flatnonzero(np.abs(v) < _F32_MIN_NORMAL)
        if tiny.size:
            vt = v[tiny]
            yt = _f64_to_f32(vt * 2.0 ** 64, mode, False)     # exponent unbounded
            keep = np.abs(yt) >= np.float32(_F32_MIN_NORMAL * 2.0 ** 64)
            y = np.array(y, copy=True)
            y[tiny] = np.where(keep, np.copysign(np.float32(_F32_MIN_NORMAL), vt),
                               np.copysign(np.float32(0), vt))
    return y


def _round_to_odd53(raw) -> np.ndarray:
    """|raw| (int64 or uint64) rounded to 53 significant bits *to odd* (truncated, the last
    kept bit ORed with "any dropped bit was 1"), signed, as exact float64 values.  Rounding
    that once more to binary32 (24 bits, or fewer when subnormal: 53 >= 24 + 2) in any mode
    gives the correct rounding of raw itself (Boldo & Melquiond, "Emulation of FMA and
    correctly rounded sums: proved algorithms using rounding to odd", 2008)."""
    if raw.dtype == U64:
        m, neg = raw, None
    else:
        r = raw.astype(I64, copy=False)
        m, neg = np.abs(r).view(U64), r < 0            # |-2^63| = 2^63 is right in uint64
    e = (m.astype(np.float64).view(U64) >> U64(52)).astype(I64) - 1023   # ~bit length - 1
    sh = np.maximum(e - 52, 0).astype(U64)
    t = m >> sh
    t |= ((t << sh) != m).astype(U64)                  # the sticky bit
    v = np.ldexp(t.astype(np.float64), sh.astype(np.int32))             # exact
    return v if neg is None else np.where(neg, -v, v)


def _native_from_fixed(raw, src: FixedFormat, dst: FloatFormat, mode, ftz):
    wide = src.size > 53 and dst != FLOAT64
    # exact for |raw| < 2**53; wider binary32-bound values rounded to odd (exact after)
    v = _round_to_odd53(raw) if wide else raw.astype(np.float64)
    if src.exp:
        v *= 2.0 ** -src.exp                    # exact: stays in the normal range
    bad = None
    if src.size > 53 and not wide:
        bad = ~(np.abs(v) < 2.0 ** (53 - src.exp))
        if not bad.any():
            bad = None
        else:
            v = np.where(bad, 0.0, v)
    if dst == FLOAT64:
        out = v.view(U64)                       # exact: no rounding
    else:
        out = _f64_to_f32(v, mode, ftz).view(np.uint32)
    if bad is not None:
        out = _fix_lanes(out, bad, lambda i: _int_from_fixed(raw[i], src, dst, mode, ftz))
    return out


def _native_ldexp(bits, n, fmt: FloatFormat, mode, ftz):
    x = _native_view(bits, fmt)
    if ftz:
        x = _flush_native(x, fmt)
    if mode == "half_even" and not ftz:
        y = np.ldexp(x, n.astype(np.int32))     # C ldexp: correctly rounded
    else:                                       # binary32 only
        k = np.clip(n.astype(np.int32), -400, 400)     # beyond, every result saturates
        y = _f64_to_f32(np.ldexp(x.astype(np.float64), k), mode, ftz)
    y = y.view(fmt.bits_dtype)
    nan = np.isnan(x)
    if nan.any():
        y = np.where(nan, np.asarray(bits).astype(fmt.bits_dtype) | fmt.bits_dtype(fmt.quiet_bit), y)
    return y


def _native_frexp(bits, fmt: FloatFormat):
    x = _native_view(bits, fmt)
    m, e = np.frexp(x)                         # exact; 0, inf, NaN: e = 0
    m = m.view(fmt.bits_dtype)
    nan = np.isnan(x)
    if nan.any():
        m = np.where(nan, np.asarray(bits).astype(fmt.bits_dtype) | fmt.bits_dtype(fmt.quiet_bit), m)
    return m, e.astype(I64)


def _fast_to_fixed(bits, src: FloatFormat, out: FixedFormat, mode, overflow, ftz):
    if src in _NATIVE and abs(out.exp) <= _EXP_LIMIT:
        with np.errstate(all="ignore"):
            return _native_to_fixed(bits, src, out, mode, overflow, ftz)
    return _int_to_fixed(bits, src, out, mode, overflow, ftz)


def _fast_from_fixed(raw, src: FixedFormat, dst: FloatFormat, mode, ftz):
    if dst in _NATIVE and abs(src.exp) <= _EXP_LIMIT:
        with np.errstate(all="ignore"):
            return _native_from_fixed(raw, src, dst, mode, ftz)
    return _int_from_fixed(raw, src, dst, mode, ftz)


def _fast_ldexp(bits, n, fmt: FloatFormat, mode, ftz):
    if fmt == FLOAT32 or (fmt == FLOAT64 and mode == "half_even" and not ftz):
        with np.errstate(all="ignore"):
            return _native_ldexp(bits, n, fmt, mode, ftz)
    return _int_ldexp(bits, n, fmt, mode, ftz)


def _fast_frexp(bits, fmt: FloatFormat, mode, ftz):
    if fmt in _NATIVE:
        if ftz:
            bits = _flush_native(_native_view(bits, fmt), fmt).view(fmt.bits_dtype)
        return _native_frexp(bits, fmt)
    return _int_frexp(bits, fmt, mode, ftz)


# =============================================================================
# microcode engine (byte programs)
# =============================================================================
def _and_const(w: W.Word, mask: int, k: W.Consts) -> W.Word:
    out = []
    for i, x in enumerate(w.b):
        mb = (mask >> (8 * i)) & 0xFF
        out.append(x if mb == 0xFF else (k(0) if mb == 0 else alu.and_(x, k(mb))))
    return W.Word(out, False)


def _bit(byte: np.ndarray, j: int, k: W.Consts) -> np.ndarray:
    """Flag = bit j (0..7) of a byte."""
    return alu.flag_from(byte if j == 0 else alu.funnel(k(0), byte, j))


def _word_bit(w: W.Word, j: int, k: W.Consts) -> np.ndarray:
    return _bit(w.b[j // 8], j % 8, k)


def _ult(a: W.Word, b: W.Word, k: W.Consts) -> np.ndarray:
    """Flag: unsigned ``a < b`` (a compare chain, low byte first)."""
    n = max(a.nbytes, b.nbytes)
    a, b = W.extend(W.Word(a.b, False), n, k), W.extend(W.Word(b.b, False), n, k)
    c = alu.flag_const(0, a.lanes)
    for x, y in zip(a.b, b.b):
        c = alu.compare(x, y, c)
    return c


def _slt(a: W.Word, value: int, k: W.Consts) -> np.ndarray:
    """Flag: signed word ``a < value`` (constant): compare with the sign bits
    flipped (offset binary turns the signed order into the unsigned one)."""
    n = a.nbytes
    top = 1 << (8 * n - 1)
    flip = W.Word(a.b[:-1] + [alu.xor(a.b[-1], k(0x80))], False)
    v = (value + top) & ((1 << (8 * n)) - 1)
    return _ult(flip, W.const_word(v, n, k, False), k)


def _is_zero(w: W.Word, k: W.Consts) -> np.ndarray:
    return alu.flag_not(W.nonzero(w, k))


def _add_flag(w: W.Word, flag: np.ndarray, k: W.Consts) -> W.Word:
    """``w + flag`` (carry-in), modulo the word."""
    c = flag
    out = []
    for x in w.b:
        s, c = alu.add(x, k(0), c)
        out.append(s)
    return W.Word(out, w.signed)


def _or_flag_bit(w: W.Word, flag: np.ndarray, j: int, k: W.Consts) -> W.Word:
    """Set bit j of ``w`` where ``flag``."""
    b = list(w.b)
    b[j // 8] = alu.or_(b[j // 8], alu.select(flag, k(1 << (j % 8)), k(0)))
    return W.Word(b, w.signed)


def _low_nonzero(w: W.Word, nbits: int, k: W.Consts) -> np.ndarray:
    """Flag: the low ``nbits`` bits of ``w`` are not all zero."""
    q, r = divmod(nbits, 8)
    parts = list(w.b[:q])
    if r:
        parts.append(alu.and_(w.b[q], k((1 << r) - 1)))
    return W.nonzero(W.Word(parts, False), k)


def _shr_sticky(w: W.Word, amt: np.ndarray, max_amt: int, k: W.Consts):
    """Logical ``w >> amt`` for a per-lane byte ``0 <= amt <= max_amt``, by
    masked power-of-two steps; returns (word, sticky flag of the bits lost)."""
    n = w.nbytes
    sticky = alu.flag_const(0, w.lanes)
    j = 0
    while (1 << j) <= max_amt:
        s = 1 << j
        f = _bit(amt, j, k)
        lost = _low_nonzero(w, min(s, 8 * n), k)
        sticky = alu.flag_or(sticky, alu.flag_and(f, lost))
        w = W.select(f, W.shr(W.Word(w.b, False), s, n, k), w, n, k)
        j += 1
    return W.Word(w.b, False), sticky


def _normalise(w: W.Word, e: W.Word, k: W.Consts, max_lz: int):
    """Shift ``w`` left until its top bit is set (at most ``max_lz`` places,
    masked steps) and subtract the shift from the signed word ``e``."""
    n = w.nbytes
    steps = []
    s = 1
    while s <= max_lz:
        steps.append(s)
        s <<= 1
    for s in reversed(steps):
        q, r = divmod(s, 8)
        top = list(w.b[n - q:]) if q else []
        if r:
            top.append(alu.and_(w.b[n - 1 - q], k((0xFF << (8 - r)) & 0xFF)))
        f = _is_zero(W.Word(top, False), k)
        w = W.select(f, W.shl(w, s, n, k), w, n, k)
        e = W.select(f, W.sub(e, W.const_word(s, e.nbytes, k), e.nbytes, k), e, e.nbytes, k)
    return W.Word(w.b, False), e


def _increment_flag(lsb, rnd, stk, sf, mode, lanes):
    if mode == "zero":
        return alu.flag_const(0, lanes)
    if mode == "half_away":
        return rnd
    inexact = alu.flag_or(rnd, stk)
    if mode == "down":
        return alu.flag_and(inexact, sf)
    if mode == "up":
        return alu.flag_and(inexact, alu.flag_not(sf))
    if mode == "half_even":
        return alu.flag_and(rnd, alu.flag_or(stk, lsb))
    return alu.flag_and(rnd, alu.flag_or(stk, alu.flag_not(sf)))       # half_up


def _round_word(T: W.Word, extra_sticky, sf, mode, nbytes, k):
    """``T`` holds the magnitude times 4 (bit 1: round bit, bit 0: sticky);
    return it rounded to an integer in ``mode`` (``sf``: the value's sign) as
    ``nbytes`` bytes."""
    lsb = _word_bit(T, 2, k)
    rnd = _word_bit(T, 1, k)
    stk = _word_bit(T, 0, k)
    if extra_sticky is not None:
        stk = alu.flag_or(stk, extra_sticky)
    inc = _increment_flag(lsb, rnd, stk, sf, mode, T.lanes)
    return _add_flag(W.shr(W.Word(T.b, False), 2, nbytes, k), inc, k)


def _to_inf_flag(sf, mode, lanes):
    if mode in NEAREST:
        return alu.flag_const(1, lanes)
    if mode == "up":
        return alu.flag_not(sf)
    if mode == "down":
        return sf
    return alu.flag_const(0, lanes)


def _pack(sf, eb: W.Word, Mn: W.Word, fmt: FloatFormat, mode: str, ftz: bool, k: W.Consts):
    """Encoding of ``(-1)**sf * 0.Mn * 2**(eb - bias + 1)`` rounded in ``mode``:
    ``Mn`` an unsigned word with its top bit set (nonzero values), ``eb`` a
    2-byte signed biased exponent of that top bit (any value).  Subnormal
    results are denormalised with a sticky shift (``ftz``: flushed instead);
    overflow gives inf or the largest finite number by mode."""
    p, m, nf = fmt.precision, fmt.man_bits, fmt.nbytes
    pad = max(0, (p + 2 - 8 * Mn.nbytes + 7) // 8)
    Mn = W.Word([k(0)] * pad + list(Mn.b), False)
    B = Mn.nbytes
    lanes = Mn.lanes
    lt1 = _slt(eb, 1, k)
    extra = None
    if not ftz:
        # d = clamp(1 - eb, 0, p + 2): the denormalising shift
        d = W.sub(W.const_word(1, 2, k), eb, 2, k)
        big = alu.flag_not(_slt(d, p + 3, k))
        amt = alu.select(big, k(p + 2), d.b[0])
        amt = alu.select(lt1, amt, k(0))
        Mn, extra = _shr_sticky(Mn, amt, p + 2, k)
    # constant shift to p significand bits + round + sticky bits
    c = 8 * B - p - 2
    lost = _low_nonzero(Mn, c, k) if c > 0 else None
    if lost is not None:
        extra = lost if extra is None else alu.flag_or(extra, lost)
    T = W.shr(Mn, c, (p + 2 + 7) // 8 + 1, k) if c > 0 else Mn
    rounded = _round_word(T, extra, sf, mode, nf, k)                    # <= 2**p
    # biased exponent field base: clamp(eb, 1, exp_mask) (ftz: no lower clamp)
    e = eb
    if not ftz:
        e = W.select(lt1, W.const_word(1, 2, k), e, 2, k)
    e_over = alu.flag_not(_slt(e, fmt.exp_mask, k))
    e = W.select(e_over, W.const_word(fmt.exp_mask, 2, k), e, 2, k)
    base = W.shl(W.sub(e, W.const_word(1, 2, k), 2, k), m, nf, k)
    enc = W.add(base, rounded, nf, k, signed=False)
    over = alu.flag_not(_ult(enc, W.const_word(fmt.inf_bits, nf, k), k))
    lim = W.select(_to_inf_flag(sf, mode, lanes), W.const_word(fmt.inf_bits, nf, k),
                   W.const_word(fmt.max_bits, nf, k), nf, k)
    enc = W.select(over, lim, enc, nf, k)
    if ftz:
        carry = _word_bit(rounded, p, k)
        eq0 = _is_zero(eb, k)
        tiny = alu.flag_and(lt1, alu.flag_not(alu.flag_and(eq0, carry)))
        enc = W.select(tiny, W.const_word(0, nf, k), enc, nf, k)
    return _or_flag_bit(W.Word(enc.b, False), sf, fmt.width - 1, k)


def _unpack(bits: np.ndarray, fmt: FloatFormat, ftz: bool, k: W.Consts):
    """(sign flag, ef word (2 bytes, unsigned), significand word with the hidden
    bit, zero flag, inf flag, nan flag) of encodings in pixel memory."""
    m, nf = fmt.man_bits, fmt.nbytes
    X = W.load(bits.astype(U64), nf, False)
    sf = _word_bit(X, fmt.width - 1, k)
    ef = _and_const(W.shr(X, m, 2, k), fmt.exp_mask, k)
    frac = _and_const(X, (1 << m) - 1, k)
    ef0 = _is_zero(ef, k)
    if ftz:
        frac = W.select(ef0, W.const_word(0, nf, k), frac, nf, k)
    fz = _is_zero(frac, k)
    allones = alu.flag_not(_ult(ef, W.const_word(fmt.exp_mask, 2, k), k))
    nan = alu.flag_and(allones, alu.flag_not(fz))
    inf = alu.flag_and(allones, fz)
    zero = alu.flag_and(ef0, fz)
    sig = _or_flag_bit(frac, alu.flag_not(ef0), m, k)
    return X, sf, ef, ef0, sig, zero, inf, nan


def _normalised(fmt, ef, ef0, sig, ftz, k):
    """(Mn, eb): the significand at the top of ``ceil(p/8)`` bytes and the
    biased exponent of its top bit (below 1 for subnormals)."""
    p = fmt.precision
    B = (p + 7) // 8
    Mn = W.shl(W.Word(sig.b, False), 8 * B - p, B, k)
    eb = W.select(ef0, W.const_word(1, 2, k), W.Word(ef.b, True), 2, k)
    if not ftz:
        Mn, eb = _normalise(Mn, eb, k, p - 1)
    return Mn, eb


def _mc_to_fixed(bits, src: FloatFormat, out: FixedFormat, mode, overflow, ftz):
    k = W.Consts(len(bits))
    p, size = src.precision, out.size
    X, sf, ef, ef0, sig, zero, inf, nan = _unpack(bits, src, ftz, k)
    ef1 = W.select(ef0, W.const_word(1, 2, k), W.Word(ef.b, True), 2, k)
    # value*4 = sig * 2**(t+2), t = ef1 - bias - m + exp; X0 = sig << (size+2),
    # so shift X0 right by r = size - t, clamped to [0, size + p + 2]
    Lsh = size + 2
    C = size - (out.exp - src.bias - src.man_bits)
    C = max(min(C, 1 << 14), -(1 << 14))
    r = W.sub(W.const_word(C, 2, k), ef1, 2, k)
    rmax = size + p + 2
    rneg = _slt(r, 0, k)
    rbig = alu.flag_not(_slt(r, rmax + 1, k))
    amt = alu.select(rbig, k(rmax), r.b[0])
    amt = alu.select(rneg, k(0), amt)
    NB = (Lsh + p + 7) // 8
    X0 = W.shl(W.Word(sig.b, False), Lsh, NB, k)
    T, sticky = _shr_sticky(X0, amt, rmax, k)
    NQ = (p + size + 1 + 7) // 8
    mag = _round_word(T, sticky, sf, mode, NQ, k)
    no = out.nbytes
    raw = W.cond_neg(mag, sf, max(no, 1), k)
    rb = list(raw.b[:no])
    rr = size % 8
    if rr:
        top = rb[-1]
        if out.signed:
            x = alu.funnel(top, k(0), rr)
            rb[-1] = alu.funnel(alu.sign(x), x, 8 - rr)
        else:
            rb[-1] = alu.and_(top, k((1 << rr) - 1))
    raw = W.Word(rb, out.signed)
    sat = W.select(sf, W.const_word(out.min_raw, no, k), W.const_word(out.max_raw, no, k), no, k)
    if overflow == "saturate":
        lim = W.select(sf, W.const_word(-out.min_raw, NQ, k, False),
                       W.const_word(out.max_raw, NQ, k, False), NQ, k)
        raw = W.select(_ult(lim, mag, k), sat, raw, no, k)
    raw = W.select(inf, sat, raw, no, k)
    raw = W.select(nan, W.const_word(0, no, k), raw, no, k)
    return W.value(W.Word(raw.b, out.signed)).astype(_fixed_raw_dtype(out))


def _mc_from_fixed(raw, src: FixedFormat, dst: FloatFormat, mode, ftz):
    k = W.Consts(len(raw))
    n = src.nbytes
    w = W.load(raw, n, src.signed)
    if src.signed:
        sf = W.negative(w)
        mag = W.cond_neg(w, sf, n, k)
    else:
        sf = alu.flag_const(0, len(raw))
        mag = w
    mag = W.Word(mag.b, False)
    zero = _is_zero(mag, k)
    C = 8 * n - 1 - src.exp + dst.bias
    C = max(min(C, 1 << 14), -(1 << 14))
    Mn, eb = _normalise(mag, W.const_word(C, 2, k), k, 8 * n - 1)
    enc = _pack(sf, eb, Mn, dst, mode, ftz, k)
    enc = W.select(zero, W.const_word(0, dst.nbytes, k), enc, dst.nbytes, k)
    return W.value(W.Word(enc.b, False)).astype(U64)


def _special_result(X, enc, zero, inf, nan, sf, fmt, ftz, k):
    nf = fmt.nbytes
    keep = X
    if ftz:      # a flushed subnormal reads as a signed zero
        keep = W.select(zero, _or_flag_bit(W.const_word(0, nf, k), sf, fmt.width - 1, k), X, nf, k)
    enc = W.select(alu.flag_or(zero, inf), keep, enc, nf, k)
    qn = _or_flag_bit(X, alu.flag_const(1, X.lanes), fmt.man_bits - 1, k)
    return W.select(nan, qn, enc, nf, k)


def _mc_ldexp(bits, n, nfmt: FixedFormat, fmt: FloatFormat, mode, ftz):
    k = W.Consts(len(bits))
    X, sf, ef, ef0, sig, zero, inf, nan = _unpack(bits, fmt, ftz, k)
    Mn, eb = _normalised(fmt, ef, ef0, sig, ftz, k)
    nw = W.extend(W.load(n, nfmt.nbytes, nfmt.signed), 2, k)
    eb = W.add(eb, nw, 2, k)
    enc = _pack(sf, eb, Mn, fmt, mode, ftz, k)
    enc = _special_result(X, enc, zero, inf, nan, sf, fmt, ftz, k)
    return W.value(W.Word(enc.b, False)).astype(U64)


def _mc_frexp(bits, fmt: FloatFormat, mode, ftz):
    k = W.Consts(len(bits))
    nf, p, m = fmt.nbytes, fmt.precision, fmt.man_bits
    X, sf, ef, ef0, sig, zero, inf, nan = _unpack(bits, fmt, ftz, k)
    Mn, eb = _normalised(fmt, ef, ef0, sig, ftz, k)
    if fmt.bias >= 2:        # 0.5 is normal: exponent field bias - 1, no rounding
        s = W.shr(Mn, 8 * Mn.nbytes - p, nf, k)                # p bits, hidden bit set
        enc = W.add(s, W.const_word((fmt.bias - 2) << m, nf, k), nf, k, signed=False)
        enc = _or_flag_bit(W.Word(enc.b, False), sf, fmt.width - 1, k)
    else:
        enc = _pack(sf, W.const_word(fmt.bias - 1, 2, k), Mn, fmt, mode, ftz, k)
    enc = _special_result(X, enc, zero, inf, nan, sf, fmt, ftz, k)
    e = W.sub(eb, W.const_word(fmt.bias - 1, 2, k), 2, k)
    special = alu.flag_or(alu.flag_or(zero, inf), nan)
    e = W.select(special, W.const_word(0, 2, k), e, 2, k)
    return (W.value(W.Word(enc.b, False)).astype(U64),
            W.value(W.Word(e.b, True)).astype(I64))


# =============================================================================
# public operations
# =============================================================================
def to_fixed(x: Float, fmt: FixedFormat, rounding: str = "zero",
             overflow: str = "wrap") -> Fixed:
    """``x`` as ``fmt`` (see the module docstring)."""
    if not isinstance(x, Float):
        raise TypeError(f"to_fixed needs a Float, got {type(x).__name__}")
    if not isinstance(fmt, FixedFormat):
        raise TypeError(f"to_fixed: fmt must be a FixedFormat, got {type(fmt).__name__}")
    mode, ov = check_rounding(rounding), check_overflow(overflow)
    src, ftz = x.fmt, ftz_enabled()
    flat = x.bits.reshape(-1)
    out = dispatch("float.to_fixed", (src, fmt, mode, ov, ftz),
                   lambda a: _mc_to_fixed(a, src, fmt, mode, ov, ftz),
                   lambda a: _fast_to_fixed(a, src, fmt, mode, ov, ftz),
                   (flat,), lambda: (np.zeros(1, U64),))
    return Fixed(np.asarray(out).astype(_fixed_raw_dtype(fmt), copy=False).reshape(x.shape), fmt,
                 _trusted=True)


def from_fixed(x: Fixed, fmt: FloatFormat = FLOAT32, rounding: str | None = None) -> Float:
    """The value of ``x`` rounded to ``fmt`` (see the module docstring)."""
    if not isinstance(x, Fixed):
        raise TypeError(f"from_fixed needs a Fixed, got {type(x).__name__}")
    if not isinstance(fmt, FloatFormat):
        raise TypeError(f"from_fixed: fmt must be a FloatFormat, got {type(fmt).__name__}")
    mode = check_rounding(rounding or current_rounding())
    src, ftz = x.fmt, ftz_enabled()
    flat = x.raw.reshape(-1)
    dt = flat.dtype
    out = dispatch("float.from_fixed", (src, fmt, mode, ftz),
                   lambda a: _mc_from_fixed(a, src, fmt, mode, ftz),
                   lambda a: _fast_from_fixed(a, src, fmt, mode, ftz),
                   (flat,), lambda: (np.zeros(1, dt),))
    return Float(np.asarray(out).reshape(x.shape), fmt)


def _exponent_operand(n) -> Fixed:
    if isinstance(n, Fixed):
        if n.fmt.exp != 0:
            raise ValueError(f"ldexp: n must be an integer Fixed format (exp 0), got {n.fmt}")
        fits = (n.fmt.signed and n.fmt.size <= 15) or (not n.fmt.signed and n.fmt.size <= 14)
        return n if fits else _fixed_cast(n, _N_FMT, rounding="down", overflow="saturate")
    if isinstance(n, (int, np.integer)) and not isinstance(n, bool):
        n = max(-N_LIMIT, min(N_LIMIT, int(n)))
    arr = np.asarray(n)
    if arr.dtype.kind not in "iub":
        raise TypeError(f"ldexp: n must be an integer Fixed or an int array, got dtype {arr.dtype}")
    if arr.dtype.kind == "u":
        arr = np.minimum(arr, N_LIMIT)
    raw = np.clip(arr.astype(I64), -N_LIMIT, N_LIMIT)
    return Fixed(raw, _N_FMT, _trusted=True)


def ldexp(x: Float, n) -> Float:
    """``x * 2**n`` rounded once in the current mode (module docstring)."""
    if not isinstance(x, Float):
        raise TypeError(f"ldexp needs a Float, got {type(x).__name__}")
    nfx = _exponent_operand(n)
    fmt, mode, ftz, nf = x.fmt, current_rounding(), ftz_enabled(), nfx.fmt
    shape = np.broadcast_shapes(x.shape, nfx.shape)
    a = np.broadcast_to(x.bits, shape).reshape(-1)
    b = np.broadcast_to(nfx.raw, shape).reshape(-1)
    dt = b.dtype
    out = dispatch("float.ldexp", (fmt, nf, mode, ftz),
                   lambda p, q: _mc_ldexp(p, q, nf, fmt, mode, ftz),
                   lambda p, q: _fast_ldexp(p, q, fmt, mode, ftz),
                   (a, b), lambda: (np.zeros(1, U64), np.zeros(1, dt)))
    return Float(np.asarray(out).reshape(shape), fmt)


def frexp(x: Float):
    """``(m, e)`` with ``x == m * 2**e``, ``0.5 <= |m| < 1`` (module docstring)."""
    if not isinstance(x, Float):
        raise TypeError(f"frexp needs a Float, got {type(x).__name__}")
    fmt, mode, ftz = x.fmt, current_rounding(), ftz_enabled()
    flat = x.bits.reshape(-1)
    m, e = dispatch("float.frexp", (fmt, mode, ftz),
                    lambda a: _mc_frexp(a, fmt, mode, ftz),
                    lambda a: _fast_frexp(a, fmt, mode, ftz),
                    (flat,), lambda: (np.zeros(1, U64),))
    return (Float(np.asarray(m).reshape(x.shape), fmt),
            Fixed(np.asarray(e).astype(I64, copy=False).reshape(x.shape), FREXP_EXP_FORMAT,
                  _trusted=True))

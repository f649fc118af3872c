"""Float <-> Fixed conversions and exponent manipulation (ldexp, frexp).

API
---
``to_fixed(x: Float, fmt: FixedFormat, rounding="zero", overflow="wrap", seed=None) -> Fixed``
    (also ``Float.to_fixed``).  ``x * 2**fmt.exp`` rounded once to an integer
    with ``rounding`` (any of ``rounding.ROUNDING_MODES``; the magnitude is
    rounded; ``seed`` for "stochastic"), then wrapped modulo
    ``2**fmt.size`` or saturated to the format's range (``overflow``).  Exact:
    every bit of ``x`` that fits the format is kept (binary32 -> fixed<64,32>
    keeps all of them for |x| < 2**31).  NaN -> 0.  +-inf -> the format's
    max / min in *both* overflow modes (an infinity has no low bits to wrap).
    ``-0`` -> 0.

``from_fixed(x: Fixed, fmt: FloatFormat = FLOAT32, rounding=None, seed=None) -> Float``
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
(``float_microcode.fixed_convert``) use ``fixedfloat.words`` / ``fixedfloat.alu`` micro-ops only, with no
data-dependent Python control flow: variable shifts are masked power-of-two
steps, leading-zero normalisation is masked steps, rounding adds the
increment of ``rounding.micro_increment`` (from the lsb, round and sticky
bits; "stochastic": from the RO7 byte of the ``_guard(mode)`` = 7 bits kept
below the integer).  The fast engine computes the same bits with numpy: for
binary32 / binary64 (and fixed exponents within +-900) on numpy's IEEE floats
-- exact power-of-two scaling, floor/ceil/trunc/rint, one correctly rounded
(nearest-even) float64 -> float32 step -- with the rare lanes that arithmetic
cannot do exactly (NaN, inf, wrapping beyond int64, fixed values over 53
bits) recomputed by the exact int64 path, which also serves every other
format, binary32 results in the other modes and every "stochastic"
conversion (its per-lane random numbers forbid redoing lanes apart).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from . import rounding as R
from . import float_carrier as _fc
from . import fpu_rounding
from . import float_fast as _ff
from .float_microcode import fixed_convert as _mc
from .engine import dispatch
from .fixed import Fixed, cast as _fixed_cast
from .fixed_format import FixedFormat
from .float_format import FLOAT32, FLOAT64, FloatFormat
from .floating import Float, ftz_enabled
from .rounding import check_overflow, op_rounding

__all__ = ["to_fixed", "from_fixed", "ldexp", "frexp", "FREXP_EXP_FORMAT", "N_LIMIT"]

U64 = np.uint64
I64 = np.int64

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
    sign ``neg`` (``rounding.increment``, magnitude form)."""
    rnd = (s > 0) & (rem >= half)
    return R.increment(mode, neg, (q & 1) == 1, rnd, (rem - np.where(rnd, half, 0)) != 0,
                       residual=lambda: R.residual7(rem, s))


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


def _int_from_fixed(raw, src: FixedFormat, dst: FloatFormat, mode, ftz, random=None):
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
    return _ff.round_pack(neg.astype(I64), sig, E, sticky, dst, mode, ftz, random)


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
#   for a >= 0 (Sterbenz), which the other modes' rule (``rounding.increment``)
#   reads the round and sticky bits from;
# * float64 -> float32 (cvtsd2ss) is one correctly rounded (nearest-even)
#   step, so binary32 results in the other modes take the int64 path.
#
# Lanes the native arithmetic cannot do exactly (NaN, inf, out-of-range
# to_fixed results, fixed values of more than 53 bits) are recomputed by the
# int64 path on just those lanes.
_NATIVE = {FLOAT32: np.float32, FLOAT64: np.float64}
_EXP_LIMIT = 900
_F32_MIN_NORMAL = 2.0 ** -126


def _native_view(bits, fmt: FloatFormat):
    """The encodings as numpy floats (no copy when ``bits`` has the format's dtype)."""
    return np.asarray(bits).astype(fmt.bits_dtype, copy=False).view(_NATIVE[fmt])


def _carrier_values(bits, fmt: FloatFormat):
    """The exact values of encodings of any format as numpy floats: float32 for formats
    inside binary32, else float64 (``float_carrier.decode``; binary32 and binary64 are
    views).  Infinities and NaNs of formats with fewer exponent bits than their carrier
    come out as finite numbers: ``_carrier_specials`` flags them."""
    if fmt in _NATIVE:
        return _native_view(bits, fmt)
    C = _fc.compare_carrier(fmt)
    return _fc.decode(np.asarray(bits), fmt, C)


def _carrier_specials(bits, fmt: FloatFormat):
    """Lanes that ``_carrier_values`` did not decode to infinities or NaNs but should have
    (None when there are none)."""
    if fmt.exp_bits == _fc.compare_carrier(fmt).fmt.exp_bits:
        return None
    sp = _fc.special_inputs(np.asarray(bits), fmt)
    return sp if sp.any() else None


def _flush_native(x, fmt: FloatFormat):
    """Subnormals -> signed zeros (numpy floats of ``fmt``)."""
    with np.errstate(invalid="ignore"):                        # (signaling NaNs)
        return x * (np.abs(x) >= x.dtype.type(2.0 ** fmt.emin))   # x * 0 keeps x's sign


_NATIVE_ROUND = {"zero": np.trunc, "down": np.floor, "up": np.ceil, "half_even": np.rint}


def _round_native(v, mode, in_place=False):
    """``v`` (float array) rounded to integers in ``mode``; exact (inf, NaN
    kept).  ``in_place``: ``v`` may be overwritten.  The CPU rounds in the
    modes it has (``_NATIVE_ROUND``); the others apply ``rounding.increment``
    to the truncated magnitude."""
    if mode in _NATIVE_ROUND:
        return _NATIVE_ROUND[mode](v, out=v if in_place else None)
    a = np.abs(v)
    f = np.floor(a)
    d = a - f                                   # exact: the fraction of |v|
    inc = R.increment(mode, v < 0, np.fmod(f, 2) == 1, d >= 0.5, (d != 0) & (d != 0.5))
    return np.copysign(f + inc, v)


def _fix_lanes(out, bad, compute):
    """``out`` with the lanes where ``bad`` replaced by ``compute(indices)``."""
    idx = np.flatnonzero(bad)
    if idx.size:
        out = np.array(out, copy=True) if not out.flags.writeable else out
        out[idx] = compute(idx)
    return out


def _native_to_fixed(bits, src: FloatFormat, out: FixedFormat, mode, overflow, ftz):
    """``_int_to_fixed`` on numpy floats (comment above); any format: its carrier values
    (``_carrier_values``), the infinities and NaNs of narrow formats by the int path."""
    raw = _float_to_fixed(bits, src, out, mode, overflow, ftz)
    sp = _carrier_specials(bits, src)
    if sp is not None:
        flat = np.asarray(bits).reshape(-1)
        raw = _fix_lanes(raw, sp, lambda i: _int_to_fixed(flat[i], src, out, mode, overflow, ftz)
                         .astype(raw.dtype))
    return raw


def _float_to_fixed(bits, src: FloatFormat, out: FixedFormat, mode, overflow, ftz):
    x = _carrier_values(bits, src)
    if ftz and _fc.any_magnitude_in(np.asarray(bits), src, (1 << src.man_bits) - 1):
        x = _flush_native(x, src)
    if x.dtype == np.float32 and 0 <= out.exp <= 127:  # 2**exp a float32: exact or inf
        v = x * np.float32(2.0 ** out.exp) if out.exp else x
    else:
        v = x.astype(np.float64, copy=False)
        if out.exp:
            v = v * (2.0 ** out.exp)
        if src.emin - src.man_bits + out.exp < -1074 and R.directed(mode):
            # an underflow to zero would lose the sign of the rounding; 0 and
            # +-1 are then the only results, and a directed mode picks one by
            # sign and exactness alone: use the unscaled value (|x| < 1)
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


def _f64_to_f32(v, ftz):
    """float64 values (exact; +-inf allowed, no NaN) rounded once to binary32,
    nearest-even (``ftz``: results below 2**-126 after rounding with an
    unbounded exponent become signed zeros), as float32."""
    y = v.astype(np.float32)                                  # nearest-even
    if ftz:
        tiny = np.flatnonzero(np.abs(v) < _F32_MIN_NORMAL)
        if tiny.size:
            vt = v[tiny]
            yt = _f64_to_f32(vt * 2.0 ** 64, False)           # exponent unbounded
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
    correctly rounded sums: proved algorithms using rounding to odd", 2008).

    From the nearest float64 v of |raw| (the CPU's conversion; |raw| <= 2^63 here, so v and
    its integer value fit uint64): where v != |raw|, the truncation is v itself or, where v
    rounded up, the float64 below it (its encoding minus one, across a binade too), and
    round-to-odd sets the last significand bit of the truncation (encoding | 1)."""
    if raw.dtype == U64:
        return _round_to_odd53_u64(raw)
    r = raw.astype(I64, copy=False)
    m = np.abs(r).view(U64)                            # |-2^63| = 2^63 is right in uint64
    v = m.astype(np.float64)
    back = v.astype(U64)
    enc = v.view(U64)
    enc -= back > m                                    # rounded up: the float64 below
    enc |= back != m                                   # inexact: the sticky (odd) bit
    enc |= (r < 0).view(np.uint8).astype(U64) << U64(63)
    return v


def _round_to_odd53_u64(m) -> np.ndarray:
    """``_round_to_odd53`` for uint64 raws (up to 2^64 - 1, whose nearest float64 may be
    2^64): the shift-and-sticky form."""
    e = (m.astype(np.float64).view(U64) >> U64(52)).astype(I64) - 1023   # ~bit length - 1
    sh = np.maximum(e - 52, 0).astype(U64)
    t = m >> sh
    t |= ((t << sh) != m).astype(U64)                  # the sticky bit
    return np.ldexp(t.astype(np.float64), sh.astype(np.int32))           # exact


def _rn24(n: int) -> int:
    """The integer n rounded to 24 significant bits, nearest-even (Python ints: exact)."""
    a, neg = abs(n), n < 0
    sh = max(a.bit_length() - 24, 0)
    q, rem = a >> sh, a & ((1 << sh) - 1)
    half = 1 << sh >> 1
    q += rem > half or (rem == half and sh > 0 and q & 1)
    return -(q << sh) if neg else q << sh


@lru_cache(maxsize=1)
def int64_to_float32_rounds_once() -> bool:
    """Whether numpy's int64 -> float32 cast rounds once, nearest-even (x86's cvtsi2ss and
    vcvtqq2ps, arm64's scvtf do), rather than through float64 (a double rounding): checked
    at first use, in numpy's short and long loops, on the values where the two differ
    (2^k + 2^(k-24) + 1: just above a binary32 tie, which float64 rounds onto the tie) and on
    exact ties, both signs, every k from 53 to 62, plus the int64 ends."""
    vals = [-(1 << 63), (1 << 63) - 1, 0, 1, -1, (1 << 24) + 1]
    for k in range(53, 63):
        for v in ((1 << k) + (1 << (k - 24)) + 1, (1 << k) + (1 << (k - 24)),
                  (1 << k) + 3 * (1 << (k - 24)), (1 << k) - 1):
            vals += [v, -v]
    want = np.array([float(_rn24(v)) for v in vals], np.float32).view(np.uint32)
    x = np.array(vals, np.int64)
    for n in (1, 3, 1000):
        idx = np.arange(n * len(vals)) % len(vals)
        for lo in range(0, len(idx), n):
            got = x[idx[lo:lo + n]].astype(np.float32).view(np.uint32)
            if not np.array_equal(got, want[idx[lo:lo + n]]):
                return False
    return True


def _direct_f32(src: FixedFormat, dst: FloatFormat, mode) -> bool:
    """``_native_from_fixed`` may take the CPU's int64 -> float32 cast: binary32 nearest-even,
    int64 raws, and 2^-exp a normal binary32 that keeps every nonzero result normal and
    finite (1 <= |raw| <= 2^63: exp <= 126 and exp >= -64), so the scaling is exact and
    flush-to-zero has nothing to flush."""
    return (dst == FLOAT32 and mode == "half_even" and -64 <= src.exp <= 126
            and not (src.size == 64 and not src.signed) and int64_to_float32_rounds_once())


def _native_from_fixed(raw, src: FixedFormat, dst: FloatFormat, mode, ftz):
    if _direct_f32(src, dst, mode):                 # one rounding, then an exact scaling
        out = raw.astype(np.float32)
        if src.exp:
            out *= np.float32(2.0 ** -src.exp)
        return out.view(np.uint32)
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
    elif mode != "half_even":                   # the FPU's direction (_fast_from_fixed)
        out = fpu_rounding.rounded(mode, np.ndarray.astype, v, np.float32).view(np.uint32)
    else:
        out = _f64_to_f32(v, ftz).view(np.uint32)
    if bad is not None:
        out = _fix_lanes(out, bad, lambda i: _int_from_fixed(raw[i], src, dst, mode, ftz))
    return out


def _native_ldexp(bits, n, fmt: FloatFormat, mode, ftz):
    x = _native_view(bits, fmt)
    if ftz:
        x = _flush_native(x, fmt)
    if not ftz:
        y = np.ldexp(x, n.astype(np.int32))     # C ldexp: correctly rounded (nearest-even)
    else:                                       # binary32 only
        k = np.clip(n.astype(np.int32), -400, 400)     # beyond, every result saturates
        y = _f64_to_f32(np.ldexp(x.astype(np.float64), k), ftz)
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


#: modes that round every |v| < 1/2 to 0 (the nearest modes, and toward zero)
_TINY_TO_ZERO = ("half_even", "half_up", "half_away", "zero")


def _ftz_matters_to_fixed(src: FloatFormat, out: FixedFormat, mode: str) -> bool:
    """Whether flushing subnormal inputs can change a conversion to ``out``: not where
    |subnormal * 2**out.exp| < 2**(emin + exp) <= 1/2 rounds to 0 anyway (raws have no -0)."""
    return not (mode in _TINY_TO_ZERO and src.emin + out.exp <= -1)


def _ftz_matters_from_fixed(src: FixedFormat, dst: FloatFormat) -> bool:
    """Whether flush-to-zero can change a conversion from ``src``: not where every nonzero
    value, at least 2**-src.exp, is a normal number of ``dst`` (rounding cannot go below the
    normal 2**emin from above it)."""
    return src.exp > -dst.emin


def _fast_to_fixed(bits, src: FloatFormat, out: FixedFormat, mode, overflow, ftz):
    ftz = ftz and _ftz_matters_to_fixed(src, out, mode)
    # (the native paths redo some lanes on their own: not with per-lane random numbers)
    if abs(out.exp) <= _EXP_LIMIT and not R.needs_random(mode):
        with np.errstate(all="ignore"):
            return _native_to_fixed(bits, src, out, mode, overflow, ftz)
    return _int_to_fixed(bits, src, out, mode, overflow, ftz)


def _fast_from_fixed(raw, src: FixedFormat, dst: FloatFormat, mode, ftz):
    ftz = ftz and _ftz_matters_from_fixed(src, dst)
    if abs(src.exp) > _EXP_LIMIT:
        return _int_from_fixed(raw, src, dst, mode, ftz)
    fpu = mode in fpu_rounding.MODES and not ftz and fpu_rounding.available()
    if dst in _NATIVE and not R.needs_random(mode) and (dst == FLOAT64 or mode == "half_even"
                                                        or fpu):
        with np.errstate(all="ignore"):
            return _native_from_fixed(raw, src, dst, mode, ftz)
    return _carrier_from_fixed(raw, src, dst, mode, ftz)


def _carrier_from_fixed(raw, src: FixedFormat, dst: FloatFormat, mode, ftz):
    """The exact float64 value of each raw (|raw| < 2**53; scaled by 2**-exp, exact in
    float64's normal range), rounded once to ``dst`` by ``float_carrier``; the lanes it
    hands back and the wider raws by the int path (with their own random numbers)."""
    with np.errstate(all="ignore"):
        v = raw.astype(np.float64)
        if src.exp:
            v *= 2.0 ** -src.exp
    big = None
    if src.size > 53:
        big = ~(np.abs(v) < 2.0 ** (53 - src.exp))
        v = np.where(big, 0.0, v) if big.any() else v
    rnd = R.random_for(mode, len(raw)) if R.needs_random(mode) else None
    out, idx = _fc.from_values(v, dst, mode, ftz, rnd)
    if big is not None and big.any():
        idx = np.union1d(idx, np.flatnonzero(big))
    if idx.size:
        out[idx] = _int_from_fixed(raw[idx], src, dst, mode, ftz,
                                   None if rnd is None else rnd[idx]).astype(out.dtype)
    return out


def _fast_ldexp(bits, n, fmt: FloatFormat, mode, ftz):
    if mode == "half_even" and (fmt == FLOAT32 or (fmt == FLOAT64 and not ftz)):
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
# public operations
# =============================================================================
def to_fixed(x: Float, fmt: FixedFormat, rounding: str = "zero",
             overflow: str = "wrap", seed: int | None = None) -> Fixed:
    """``x`` as ``fmt`` (see the module docstring)."""
    if not isinstance(x, Float):
        raise TypeError(f"to_fixed needs a Float, got {type(x).__name__}")
    if not isinstance(fmt, FixedFormat):
        raise TypeError(f"to_fixed: fmt must be a FixedFormat, got {type(fmt).__name__}")
    mode, ov = op_rounding(rounding, seed), check_overflow(overflow)
    src, ftz = x.fmt, ftz_enabled()
    flat = x.bits.reshape(-1)
    out = dispatch("float.to_fixed", (src, fmt, mode, ov, ftz),
                   lambda a: _mc.to_fixed(a, src, fmt, mode, ov, ftz),
                   lambda a: _fast_to_fixed(a, src, fmt, mode, ov, ftz),
                   (flat,), lambda: (np.zeros(1, U64),))
    return Fixed(np.asarray(out).astype(_fixed_raw_dtype(fmt), copy=False).reshape(x.shape), fmt,
                 _trusted=True)


def from_fixed(x: Fixed, fmt: FloatFormat = FLOAT32, rounding: str | None = None,
               seed: int | None = None) -> Float:
    """The value of ``x`` rounded to ``fmt`` (see the module docstring)."""
    if not isinstance(x, Fixed):
        raise TypeError(f"from_fixed needs a Fixed, got {type(x).__name__}")
    if not isinstance(fmt, FloatFormat):
        raise TypeError(f"from_fixed: fmt must be a FloatFormat, got {type(fmt).__name__}")
    mode = op_rounding(rounding, seed)
    src, ftz = x.fmt, ftz_enabled()
    flat = x.raw.reshape(-1)
    dt = flat.dtype
    out = dispatch("float.from_fixed", (src, fmt, mode, ftz),
                   lambda a: _mc.from_fixed(a, src, fmt, mode, ftz),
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
    fmt, mode, ftz, nf = x.fmt, op_rounding(), ftz_enabled(), nfx.fmt
    shape = np.broadcast_shapes(x.shape, nfx.shape)
    a = np.broadcast_to(x.bits, shape).reshape(-1)
    b = np.broadcast_to(nfx.raw, shape).reshape(-1)
    dt = b.dtype
    out = dispatch("float.ldexp", (fmt, nf, mode, ftz),
                   lambda p, q: _mc.ldexp(p, q, nf, fmt, mode, ftz),
                   lambda p, q: _fast_ldexp(p, q, fmt, mode, ftz),
                   (a, b), lambda: (np.zeros(1, U64), np.zeros(1, dt)))
    return Float(np.asarray(out).reshape(shape), fmt)


def frexp(x: Float):
    """``(m, e)`` with ``x == m * 2**e``, ``0.5 <= |m| < 1`` (module docstring)."""
    if not isinstance(x, Float):
        raise TypeError(f"frexp needs a Float, got {type(x).__name__}")
    fmt, mode, ftz = x.fmt, op_rounding(), ftz_enabled()
    flat = x.bits.reshape(-1)
    m, e = dispatch("float.frexp", (fmt, mode, ftz),
                    lambda a: _mc.frexp(a, fmt, mode, ftz),
                    lambda a: _fast_frexp(a, fmt, mode, ftz),
                    (flat,), lambda: (np.zeros(1, U64),))
    return (Float(np.asarray(m).reshape(x.shape), fmt),
            Fixed(np.asarray(e).astype(I64, copy=False).reshape(x.shape), FREXP_EXP_FORMAT,
                  _trusted=True))

"""The fast engine for fixed point: word-level numpy on the raw integers.

Each function takes raw integer arrays (already broadcast to one shape) and formats, and
returns the raw result in the result format the caller chose (``fixed_format``).  Each
intermediate is held in the narrowest exact representation its range (known from the
formats) allows: int64 (or uint64, for unsigned 64-bit raws); two uint64 limbs
(``int128``) up to 128 bits -- sums of aligned 64-bit values, 64 x 64-bit products,
128 / 64-bit quotients; Python-int object arrays only beyond (alignments of formats whose
exponents are far apart).  The microcode engine (``fixed_microcode``) computes the same bits
from bytes.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from . import int128 as W
from .fixed_format import FixedFormat
from .rounding import may_increment, needs_random as R_needs_random, round_shift_right

I64, U64 = np.int64, np.uint64
_I64_LO, _I64_HI = -(1 << 63), (1 << 63) - 1
_W_LO, _W_HI = -(1 << 127), (1 << 127) - 1
#: Lanes per pass of the multi-step kernels (their temporaries stay in the CPU's cache).
CHUNK = 1 << 15


def chunked(fn, *arrays):
    """``fn(*arrays)`` (1-D raws in, one raw array out) evaluated CHUNK lanes at a time."""
    n = len(arrays[0])
    if n <= CHUNK:
        return fn(*arrays)
    parts = [fn(*(a[lo:lo + CHUNK] for a in arrays)) for lo in range(0, n, CHUNK)]
    return np.concatenate(parts)


def _objects(x):
    """Python-int object arrays: the representation beyond 128 bits, and of object inputs
    (every conversion to it goes through here; tests check 64-bit formats never do)."""
    if isinstance(x, W.W):
        return W.to_object(x)
    return x.astype(object)


def _kind(lo: int, hi: int) -> str:
    """"i64", "w" (two limbs) or "obj": the representation exact for ``[lo, hi]``."""
    if _I64_LO <= lo and hi <= _I64_HI:
        return "i64"
    return "w" if (_W_LO <= lo and hi <= _W_HI) or (0 <= lo and hi < 1 << 128) else "obj"


def to_raw(v: np.ndarray, fmt: FixedFormat) -> np.ndarray:
    """Store exact in-range integers as the format's raw dtype."""
    v = np.asarray(v)
    if fmt.size == 64 and not fmt.signed:
        if v.dtype == U64:
            return v
        if v.dtype == I64:
            return v.view(U64)
        return np.asarray(v, dtype=object).astype(U64)
    return np.asarray(v).astype(I64, copy=False)


def _wrap_u64(u: np.ndarray, fmt: FixedFormat) -> np.ndarray:
    """Words taken modulo 2**64 (uint64 or int64) reduced modulo 2**size into the format."""
    u = u.view(U64) if u.dtype == I64 else u
    if fmt.size == 64:
        return u.view(I64) if fmt.signed else u
    if fmt.signed:
        sh = 64 - fmt.size
        return (u << U64(sh)).view(I64) >> I64(sh)
    return (u & U64((1 << fmt.size) - 1)).view(I64)


def wrap(v: np.ndarray, fmt: FixedFormat, inplace: bool = False) -> np.ndarray:
    """``v`` reduced modulo ``2**size`` into the format's range.

    ``inplace=True`` (for a fresh int64 array the caller owns) reuses ``v``'s
    memory: a million-lane result then costs two in-place passes instead of
    two freshly allocated (page-faulting) arrays."""
    m = 1 << fmt.size
    if inplace and v.dtype == I64 and fmt.size < 64:
        if fmt.signed:
            sh = I64(64 - fmt.size)
            v <<= sh                                 # keep the low `size` bits at the top,
            v >>= sh                                 # then sign-extend them back down
        else:
            v &= I64(m - 1)
        return v
    if v.dtype != object and fmt.size in (8, 16, 32):
        native = np.dtype(f"{'i' if fmt.signed else 'u'}{fmt.size // 8}")
        return v.astype(native).astype(I64)          # C casts truncate: a wrap
    if v.dtype in (I64, U64):
        return _wrap_u64(v, fmt)
    v = _objects(v)
    r = v % m
    if fmt.signed:
        r = np.where(r > fmt.max_raw, r - m, r)
    return r


def saturate(v: np.ndarray, fmt: FixedFormat) -> np.ndarray:
    """``v`` clamped to the format's range."""
    if v.dtype == object:
        return np.array([min(max(int(x), fmt.min_raw), fmt.max_raw) for x in v.reshape(-1)],
                        dtype=object).reshape(v.shape)
    if v.dtype == U64:
        return np.minimum(v, U64(fmt.max_raw)) if fmt.max_raw < (1 << 64) - 1 else v
    return np.clip(v, max(fmt.min_raw, _I64_LO), min(fmt.max_raw, _I64_HI))


def _scale_up(v: np.ndarray, t: int, lo: int, hi: int, out: FixedFormat, overflow: str):
    """``v * 2**t`` (t > 0) stored in ``out`` from an int64 / uint64 ``v``: modulo 2**64 for a
    wrap (only the low bits stay), clamped before the shift for a saturation."""
    if overflow == "wrap":
        u = v.view(U64) if v.dtype == I64 else v
        return _wrap_u64(u << U64(t) if t < 64 else np.zeros_like(u), out)
    top = out.max_raw >> t                           # v > top: v * 2**t > max
    bot = -((-out.min_raw) >> t)                      # v < bot: v * 2**t < min
    if v.dtype == U64:
        small = np.minimum(v, U64(top))
        return to_raw(np.where(v > U64(top), U64(out.max_raw), small << U64(t)), out)
    small = np.clip(v, bot, top)
    res = small << I64(t)
    res = np.where(v > top, out.max_raw if out.max_raw <= _I64_HI else 0, res)
    if out.max_raw > _I64_HI:                         # unsigned 64-bit target
        res = np.where(v > top, U64(out.max_raw), res.view(U64))
        return np.where(v < bot, U64(0), res)
    return np.where(v < bot, out.min_raw, res)


def finish(v, lo: int, hi: int, e: int, out: FixedFormat,
           rounding: str = "down", overflow: str = "wrap", fresh: bool = False) -> np.ndarray:
    """Exact integers ``v`` at exponent ``e`` (known range ``[lo, hi]``; an int64 / uint64
    array, a ``int128.W`` or an object array) stored in format ``out``: rescaled with
    ``rounding``, then wrapped or saturated (skipped when the range already fits).
    ``fresh=True``: ``v`` is a temporary the caller owns and may be overwritten."""
    if isinstance(v, W.W):
        return _finish_w(v, lo, hi, e, out, rounding, overflow)
    s = e - out.exp
    if s > 0:
        v = round_shift_right(v, s, rounding)
        lo, hi = lo >> s, (hi >> s) + may_increment(rounding, floor=True)
    elif s < 0:
        if v.dtype in (I64, U64):
            if not (out.min_raw <= lo << -s and hi << -s <= out.max_raw):
                return _scale_up(v, -s, lo, hi, out, overflow)
            return to_raw(v << v.dtype.type(-s), out)       # fits the format (<= 64 bits)
        lo, hi = lo << -s, hi << -s
        v = v * (1 << -s)
    if not (out.min_raw <= lo and hi <= out.max_raw):
        v = wrap(v, out, inplace=fresh and s == 0) if overflow == "wrap" else saturate(v, out)
    return to_raw(v, out)


def _finish_w(v: W.W, lo: int, hi: int, e: int, out: FixedFormat, rounding: str,
              overflow: str) -> np.ndarray:
    """``finish`` of a two-limb value (rounding "down": the cap's truncation and the ring
    ops' dropped low bits; other modes round int64 words only).  A non-negative range is
    read unsigned (it may reach 2**128 - 1)."""
    unsigned = lo >= 0
    s = e - out.exp
    if s > 0:
        if rounding != "down":
            raise ValueError(f"two-limb values round down only, not {rounding!r}")
        if unsigned and s >= 128:                 # an unsigned reading is below 2**128
            v = W.W(np.zeros_like(v.hi), np.zeros_like(v.lo))
        else:                                     # a signed one in [-2**127, 2**127)
            v = W.shr(v, s) if unsigned else W.sar(v, min(s, 127))
        lo, hi = lo >> s, hi >> s
    elif s < 0:
        lo, hi = lo << -s, hi << -s
        if _kind(lo, hi) == "obj":
            return finish(_objects(v) * (1 << -s), lo, hi, out.exp, out, rounding, overflow)
        v = W.shl(v, -s)
    if out.min_raw <= lo and hi <= out.max_raw or overflow == "wrap":
        return to_raw(_wrap_u64(v.lo, out), out)
    res = _wrap_u64(v.lo, out)
    big = W.greater_const(v, out.max_raw, unsigned)
    small = np.zeros(res.shape, bool) if unsigned else W.less_const(v, out.min_raw)
    if out.max_raw > _I64_HI:
        res = np.where(big, U64(out.max_raw), res)
        return np.where(small, U64(0), res)
    res = np.where(big, I64(out.max_raw), res)
    return np.where(small, I64(out.min_raw), res)


def ints(raw: np.ndarray, lo: int, hi: int) -> np.ndarray:
    """``raw`` as int64 if every value in ``[lo, hi]`` fits int64, else Python ints."""
    if _I64_LO <= lo and hi <= _I64_HI and raw.dtype != object:
        return raw.astype(I64, copy=False)
    return _objects(raw)


def _aligned(raw: np.ndarray, f: FixedFormat, shift: int, kind: str):
    """The exact integers of ``raw`` times ``2**shift`` in representation ``kind``."""
    if kind == "i64":
        x = raw.astype(I64, copy=False)
        return x << I64(shift) if shift else x
    if kind == "w":
        return W.shl(W.from_raw(raw), shift)
    x = _objects(raw)
    return x * (1 << shift) if shift else x


def _range(f: FixedFormat, shift: int = 0) -> tuple[int, int]:
    return f.min_raw << shift, f.max_raw << shift


def cast(a, fa: FixedFormat, out: FixedFormat, rounding: str, overflow: str) -> np.ndarray:
    """Raw ``a`` of format ``fa`` in format ``out``."""
    if a.dtype == object:
        return finish(a, fa.min_raw, fa.max_raw, fa.exp, out, rounding, overflow)
    fn = lambda x: finish(x if x.dtype == U64 else x.astype(I64, copy=False), fa.min_raw,
                          fa.max_raw, fa.exp, out, rounding, overflow)
    return fn(a) if R_needs_random(rounding) else chunked(fn, a)   # (random: whole lanes)


@lru_cache(maxsize=4096)
def _add_ranges(fa: FixedFormat, fb: FixedFormat, sign: int):
    """Format-only part of ``add``: (exponent, operand shifts, result range,
    range every intermediate lies in)."""
    e = max(fa.exp, fb.exp)
    sa, sb = e - fa.exp, e - fb.exp
    if sign > 0:
        lo, hi = (fa.min_raw << sa) + (fb.min_raw << sb), (fa.max_raw << sa) + (fb.max_raw << sb)
    else:
        lo, hi = (fa.min_raw << sa) - (fb.max_raw << sb), (fa.max_raw << sa) - (fb.min_raw << sb)
    wlo = min(lo, fa.min_raw << sa, fb.min_raw << sb, -(fb.max_raw << sb))
    whi = max(hi, fa.max_raw << sa, fb.max_raw << sb, -(fb.min_raw << sb))
    return e, sa, sb, lo, hi, wlo, whi


def _add_split(x, y, sign, s):
    """floor((x +- y) / 2**s) of int64 words whose sum may not fit int64 (s >= 1): the
    high parts and the carry of the low parts, no intermediate beyond int64.  Shifts
    beyond 62 go in two steps (floor(floor(v / 2**62) / 2**(s - 62)) = floor(v / 2**s)):
    the low parts' sum must stay below 2**63."""
    s1 = min(s, 62)
    m, t = I64((1 << s1) - 1), I64(s1)
    lo_sum = (x & m) + (y & m) if sign > 0 else (x & m) - (y & m)
    q = (x >> t) + (y >> t) if sign > 0 else (x >> t) - (y >> t)
    lo_sum >>= t
    q += lo_sum
    if s > s1:
        q >>= I64(min(s - s1, 63))          # |q| <= 4: 63 places give its sign
    return q


def add(a, fa, b, fb, out, sign=1):
    e, sa, sb, lo, hi, wlo, whi = _add_ranges(fa, fb, sign)
    if e == out.exp and _kind(wlo, whi) == "i64" and (out.min_raw <= lo and hi <= out.max_raw
                                                      or out.size < 64):
        return _add(a, fa, b, fb, out, sign)            # one or two passes: no chunks
    if e == out.exp and _kind(*_range(fa, sa)) == "i64" and _kind(*_range(fb, sb)) == "i64" \
            and a.dtype != U64 and b.dtype != U64:
        return _add(a, fa, b, fb, out, sign)            # a sum modulo 2**64, then the wrap
    return chunked(lambda x, y: _add(x, fa, y, fb, out, sign), a, b)


def _add(a, fa, b, fb, out, sign=1):
    e, sa, sb, lo, hi, wlo, whi = _add_ranges(fa, fb, sign)
    kind = _kind(wlo, whi)
    s = e - out.exp
    if kind == "w" and _kind(*_range(fa, sa)) == "i64" and _kind(*_range(fb, sb)) == "i64" \
            and a.dtype != U64 and b.dtype != U64:
        # the aligned operands fit int64, only their sum may not: modulo 2**64 when nothing
        # is dropped (a wrap keeps the low bits), else the floor by parts
        x, y = _aligned(a, fa, sa, "i64"), _aligned(b, fb, sb, "i64")
        if s <= 0:
            with np.errstate(over="ignore"):
                v = x + y if sign > 0 else x - y
            return finish(v.view(U64), 0, (1 << 64) - 1, e, out, overflow="wrap") \
                if s == 0 else _scale_up(v, -s, 0, 0, out, "wrap")
        q = _add_split(x, y, sign, s)
        lo2, hi2 = lo >> s, hi >> s
        if not (out.min_raw <= lo2 and hi2 <= out.max_raw):
            q = wrap(q, out, inplace=True)
        return to_raw(q, out)
    if kind == "w":
        x, y = _aligned(a, fa, sa, "w"), _aligned(b, fb, sb, "w")
        return finish(W.add(x, y) if sign > 0 else W.sub(x, y), lo, hi, e, out)
    x = ints(a, wlo, whi) if kind == "i64" else _objects(a)
    y = ints(b, wlo, whi) if kind == "i64" else _objects(b)
    if sa:
        x = x * (1 << sa)
    if sb:
        y = y * (1 << sb)
    return finish(x + y if sign > 0 else x - y, lo, hi, e, out, fresh=True)


def _unary_w(a, fa, lo, hi, fn, out):
    """A unary op whose result needs more than int64 (-min of a 64-bit format, ...)."""
    return finish(fn(W.from_raw(a)), lo, hi, fa.exp, out)


def neg(a, fa, out):
    lo, hi = -fa.max_raw, -fa.min_raw
    if _kind(lo, hi) == "i64" and a.dtype != U64:
        return finish(-a.astype(I64, copy=False), lo, hi, fa.exp, out)
    s = fa.exp - out.exp
    if a.dtype == I64 and s > 0:                  # -(2**63) has no int64 negation, but
        t = I64(s)                                # floor(-a / 2**s) = -ceil(a / 2**s)
        q = a >> t
        q += (a & I64((1 << s) - 1)) != 0
        np.negative(q, out=q)
        return finish(q, -(fa.max_raw >> s) - 1, -(fa.min_raw >> s), out.exp, out)
    return chunked(lambda x: _unary_w(x, fa, lo, hi, W.neg, out), a)


def absolute(a, fa, out):
    lo, hi = 0, max(fa.max_raw, -fa.min_raw)
    if a.dtype == U64:
        return finish(a, lo, hi, fa.exp, out)
    if _kind(lo, hi) == "i64":
        return finish(np.abs(a.astype(I64, copy=False)), lo, hi, fa.exp, out)
    if hi < (1 << 64):                            # |a| as uint64 (|-2**63| = 2**63 fits)
        return finish(_magnitude(a), lo, hi, fa.exp, out)
    return chunked(lambda x: _unary_w(x, fa, lo, hi, W.abs_, out), a)


def mul(a, fa, b, fb, out):
    corners = [x * y for x in (fa.min_raw, fa.max_raw) for y in (fb.min_raw, fb.max_raw)]
    lo, hi = min(corners), max(corners)
    kind = _kind(lo, hi)
    s = fa.exp + fb.exp - out.exp
    if a.dtype == I64 and b.dtype == I64 and 0 <= s <= 63 and \
            (kind == "i64" or s + out.size <= 64):
        fits = kind == "i64" and out.min_raw <= lo >> s and hi >> s <= out.max_raw
        return _mul_words(a, b, s, None if fits else out)
    if kind == "i64" and a.dtype != U64 and b.dtype != U64:
        return finish(a.astype(I64, copy=False) * b.astype(I64, copy=False), lo, hi,
                      fa.exp + fb.exp, out, fresh=True)
    return chunked(lambda x, y: finish(W.mul(x, y), lo, hi, fa.exp + fb.exp, out), a, b)


def _mul_words(a: np.ndarray, b: np.ndarray, s: int, wrap_to: FixedFormat | None) -> np.ndarray:
    """floor(a * b / 2**s) of int64 raws, wrapped into ``wrap_to`` (None: the caller knows it
    fits), computed in place in the result, CHUNK lanes at a time (in cache).  Exact where
    the product fits int64; otherwise numpy's product is a * b mod 2**64, which is enough
    when s + size <= 64: floor(P / 2**s) mod 2**size depends only on P mod 2**(s + size)."""
    res = np.empty(len(a), I64)
    sh = I64(s)
    if wrap_to is not None and wrap_to.signed and s + wrap_to.size == 64:
        wrap_to = None                          # the arithmetic shift leaves `size` signed bits
    top = None if wrap_to is None or wrap_to.size >= 64 else I64(64 - wrap_to.size)
    mask = None if top is None or wrap_to.signed else I64((1 << wrap_to.size) - 1)
    with np.errstate(over="ignore"):
        for lo in range(0, len(a), CHUNK):
            p = np.multiply(a[lo:lo + CHUNK], b[lo:lo + CHUNK], out=res[lo:lo + CHUNK])
            if s:
                p >>= sh
            if top is not None:
                if mask is not None:
                    p &= mask
                else:
                    p <<= top                   # the low `size` bits at the top,
                    p >>= top                   # sign-extended back down
    if wrap_to is not None and wrap_to.size == 64 and not wrap_to.signed:
        return res.view(U64)
    return res


def _magnitude(x: np.ndarray) -> np.ndarray:
    """|x| as uint64 (exact for every int64, the most negative included: |-2**63| wraps to
    -2**63, whose uint64 view is 2**63)."""
    if x.dtype == U64:
        return x
    return np.abs(x.astype(I64, copy=False)).view(U64)


def _negative(x: np.ndarray) -> np.ndarray:
    return x < 0 if x.dtype == I64 else np.zeros(x.shape, bool)


def div(a, fa, b, fb, out):
    return chunked(lambda x, y: _div(x, fa, y, fb, out), a, b)


def _div(a, fa, b, fb, out):
    """Quotient ``trunc(a / b)`` at ``out.exp``, wrapping; ``x/0`` saturates.

    a/b = (A / B) * 2**(eb - ea); at out.exp: Q = trunc(A * 2**s / B), s = out.exp - ea + eb,
    as magnitudes: uint64 words when A * 2**s and B * 2**-s fit 64 bits, else a 128-bit
    numerator over a 64-bit divisor (``int128.divmod_u``, which needs the quotient below
    2**64: its high part, floor(numerator_hi / B), only changes bits above the 64 kept)."""
    s = out.exp - fa.exp + fb.exp
    ma, mb = _magnitude(a), _magnitude(b)
    abits = max(abs(fa.min_raw), fa.max_raw).bit_length() + max(s, 0)
    bbits = max(abs(fb.min_raw), fb.max_raw).bit_length() + max(-s, 0)
    if bbits > 64 or abits > 128:
        return _div_object(a, fa, b, fb, out, s)
    zero = b == 0
    d = mb << U64(max(-s, 0)) if s < 0 else mb.copy()
    d[zero] = 1
    if abits <= 64:
        q = (ma << U64(s) if s > 0 else ma) // d
    else:
        n = W.shl(W.from_uint64(ma), s)
        nh = n.hi
        big = nh >= d                                   # quotient >= 2**64: its bits above
        if big.any():                                   # 2**64 drop (the wrap)
            nh = np.where(big, nh % d, nh)
        q, _ = W.divmod_u(W.W(nh, n.lo), d)
    neg_q = _negative(a) != _negative(b)
    m = -neg_q.view(np.uint8).astype(U64)               # all ones where the quotient is < 0
    q ^= m
    q -= m                                              # modulo 2**64: the wrap keeps it
    q = _wrap_u64(q, out)
    if zero.any():
        sat = np.where(_negative(a), out.min_raw, out.max_raw if out.max_raw <= _I64_HI else -1)
        q = np.where(zero, sat.astype(I64).view(q.dtype), q)
    return to_raw(q, out)


def _div_object(a, fa, b, fb, out, s):
    A, B = _objects(a), _objects(b)
    num, den = (A * (1 << s), B) if s >= 0 else (A, B * (1 << -s))
    zero = den == 0
    safe = np.where(zero, 1, den)
    q = abs_(num) // abs_(safe)
    q = np.where((num < 0) != (safe < 0), -q, q)
    q = wrap(q, out)
    sat = np.where(A >= 0, np.array(out.max_raw, dtype=object), np.array(out.min_raw, dtype=object))
    q = np.where(zero, sat, _objects(q))
    return to_raw(q, out)


def abs_(x):
    return np.where(x < 0, -x, x)


def mod(a, fa, b, fb, out):
    """RenderMan ``mod``: ``a - b*floor(a/b)`` (sign of ``b``); ``a % 0 = 0``."""
    return chunked(lambda x, y: _mod(x, fa, y, fb, out), a, b)


def _mod(a, fa, b, fb, out):
    e = max(fa.exp, fb.exp)
    sa, sb = e - fa.exp, e - fb.exp
    (alo, ahi), (blo, bhi) = _range(fa, sa), _range(fb, sb)
    lo, hi = min(0, blo), max(0, bhi)
    if _kind(min(alo, blo), max(ahi, bhi)) == "i64" and _kind(-bhi, -blo) == "i64" \
            and a.dtype != U64 and b.dtype != U64:
        x, y = _aligned(a, fa, sa, "i64"), _aligned(b, fb, sb, "i64")
        zero = y == 0
        y = y.copy()
        y[zero | (y == -1)] = 1                  # x % -1 = x % 1 = 0; x % 0 := 0 below
        r = np.remainder(x, y)                   # the sign of the divisor (floor)
        r[zero] = 0
        return finish(r, lo, hi, e, out)
    if _kind(alo, ahi) != "obj" and max(abs(blo), bhi) < (1 << 64):
        return finish(_mod_w(_aligned(a, fa, sa, "w"), b, sb), lo, hi, e, out)
    x, y = _aligned(a, fa, sa, "obj"), _aligned(b, fb, sb, "obj")
    zero = y == 0
    r = x % np.where(zero, 1, y)
    return finish(np.where(zero, 0, r), lo, hi, e, out)


def _mod_w(x: W.W, b: np.ndarray, sb: int) -> W.W:
    """x mod (b * 2**sb) with the divisor's sign, |b * 2**sb| < 2**64, b = 0 -> 0."""
    mb = _magnitude(b) << U64(sb) if sb else _magnitude(b)
    zero = mb == 0
    d = np.where(zero, U64(1), mb)
    xn = W.negative(x)
    mx = W.abs_(x)
    _, r = W.divmod_u(W.W(mx.hi % d, mx.lo), d)      # |x| mod d (r < d < 2**64: r.lo)
    r0 = r.lo
    bneg = (b < 0) if b.dtype == I64 else np.zeros(b.shape, bool)
    flip = (r0 != 0) & (xn != bneg)                    # floor: the divisor's sign
    r0 = np.where(flip, d - r0, r0)
    r0 = np.where(zero, U64(0), r0)
    res = W.from_uint64(r0)
    return W.where(bneg, W.neg(res), res)


def sqrt(a, fa, out):
    """``floor(sqrt(a))`` at ``out.exp``; negative inputs give 0."""
    shift = 2 * out.exp - fa.exp
    if fa.max_raw << shift < (1 << 64):
        x = np.maximum(a, I64(0)).view(U64) if a.dtype == I64 else a
        return to_raw(_isqrt_u64(x << U64(shift) if shift else x), out)
    x = _objects(np.maximum(a, 0)) * (1 << shift)
    flat = x.reshape(-1)
    from math import isqrt
    r = np.array([isqrt(int(v)) for v in flat], dtype=object)
    return to_raw(r.reshape(x.shape), out)


def _isqrt_u64(x: np.ndarray) -> np.ndarray:
    """Exact floor square root of uint64 values (a float64 estimate, corrected by one)."""
    # float64's sqrt of x rounded to 53 bits is within 2**-21 of the true root (< 2**32):
    # its floor is off by at most one either way
    r = np.minimum(np.sqrt(x.astype(np.float64)), 2.0 ** 32 - 1).astype(U64)
    r -= r * r > x                                        # r <= 2**32 - 1: r*r fits uint64
    r1 = r + U64(1)
    r += (r < U64(2 ** 32 - 1)) & (r1 * r1 <= x)
    return r.view(I64)


_TESTS = {"lt": np.less, "le": np.less_equal, "gt": np.greater, "ge": np.greater_equal,
          "eq": np.equal, "ne": np.not_equal}


def compare(a, fa, b, fb, op=None):
    """Sign of ``a - b`` (-1, 0, 1) as int8; with ``op`` ("lt", ..., "ne") that test of
    the values as a bool array."""
    e = max(fa.exp, fb.exp)
    sa, sb = e - fa.exp, e - fb.exp
    (alo, ahi), (blo, bhi) = _range(fa, sa), _range(fb, sb)
    kind = _kind(min(alo, blo), max(ahi, bhi))
    if kind == "i64" and a.dtype != U64 and b.dtype != U64:
        x, y = _aligned(a, fa, sa, "i64"), _aligned(b, fb, sb, "i64")
        if op is not None:
            return _TESTS[op](x, y)
        return (x > y).view(np.int8) - (x < y).view(np.int8)
    if op is not None:
        return _TESTS[op](compare(a, fa, b, fb), 0)
    if kind != "obj":
        return W.compare(_aligned(a, fa, sa, "w"), _aligned(b, fb, sb, "w"))
    x, y = _aligned(a, fa, sa, "obj"), _aligned(b, fb, sb, "obj")
    return np.array([(u > v) - (u < v) for u, v in zip(x.reshape(-1), y.reshape(-1))],
                    dtype=np.int8).reshape(x.shape)


def minmax(a, fa, b, fb, out, take_max):
    """The larger (smaller) value, exact at ``max(ea, eb)``, then stored in
    ``out`` (floored when the 64-bit cap lowered its exponent)."""
    c = compare(a, fa, b, fb)
    e = max(fa.exp, fb.exp)
    sa, sb = e - fa.exp, e - fb.exp
    (alo, ahi), (blo, bhi) = _range(fa, sa), _range(fb, sb)
    lo, hi = min(alo, blo), max(ahi, bhi)
    pick = (c > 0) if take_max else (c < 0)
    kind = _kind(lo, hi)
    if kind == "i64" and a.dtype != U64 and b.dtype != U64:
        x, y = _aligned(a, fa, sa, "i64"), _aligned(b, fb, sb, "i64")
        return finish(np.where(pick, x, y), lo, hi, e, out)
    if kind != "obj":
        return finish(W.where(pick, _aligned(a, fa, sa, "w"), _aligned(b, fb, sb, "w")),
                      lo, hi, e, out)
    x, y = _aligned(a, fa, sa, "obj"), _aligned(b, fb, sb, "obj")
    return finish(np.where(pick, x, y), lo, hi, e, out)


def shift(a, fa, k, left):
    """Raw shift within the format: ``a << k`` wraps, ``a >> k`` floors."""
    if left:
        u = a.view(U64) if a.dtype == I64 else a.astype(U64, copy=False)
        return to_raw(_wrap_u64(u << U64(k) if k < 64 else np.zeros_like(u), fa), fa)
    if a.dtype == U64:
        return a >> U64(k) if k < 64 else np.zeros_like(a)
    return a.astype(I64, copy=False) >> I64(min(k, 63))

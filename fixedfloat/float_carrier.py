"""Carrier paths of the fast float engine: an operation of any format done in numpy float32
or float64 (the *carrier*: the CPU's IEEE arithmetic, the same bits on every CPU), then
rounded once to the format, bit-exactly, in every rounding mode.

``decode`` gives the exact carrier values of encodings (every format of at most 11
exponent and 52 fraction bits is a subset of float64; of at most 8 and 23 of float32);
``encode`` rounds carrier values to the format with integer operations on the carrier's bits
(a fixed shift of ``k`` = the carrier's fraction bits minus the format's) and reports the
lanes it cannot do: results that are not normal finite numbers of the format (zeros,
subnormals, overflow, infinities, NaNs) and values below 2**emin where the carrier holds
them as its own subnormals.  The caller (``float_fast``) recomputes those lanes -- and the
lanes whose operands are infinities or NaNs -- with its exact integer path.  Why one
rounding of a carrier value is the correctly rounded result (``plan`` picks the case):

* **The carrier value is exact**: a product of two p-bit significands when the carrier
  has ``pc >= 2p`` bits; a sum when every sum of the format is (``2 bias + 1 + m <= pc``:
  all values are multiples of the smallest subnormal below 2**(emax+1)); a conversion.
* **Round to nearest in the carrier is innocuous** (the two roundings give the one;
  Figueroa 1995): + - and / for ``pc >= 2p + 1``, sqrt for ``pc >= 2p + 2``, in every
  nearest mode (the first rounding never lands on a midpoint of the format unless the exact
  value is one).  For the directed modes (and "odd") the same holds for / and sqrt when
  ``pc >= 2p``: an inexact quotient or root of p-bit numbers is at least 2**(e-2p+1) (/, e
  its exponent) or 2**(e-2p) (sqrt) from every p-bit number, farther than the carrier's
  rounding error 2**(e-pc), so the carrier value lies strictly between the same two
  neighbours.  "stochastic" reads six bits below the last place: the same argument on the
  (p+6)-bit grid needs ``pc >= 2p + 6`` (/) and ``pc >= 2p + 13`` (sqrt).
* **Otherwise an exact residual** makes the carrier's nearest result its round-to-odd
  (``_adjust``), and rounding to odd at pc >= p + 2 bits (p + 7 for "stochastic") then
  rounding once is rounding once (Boldo & Melquiond 2008).  Residuals are error-free
  transformations: TwoSum (Knuth) for + -, Dekker's product (Veltkamp splitting) for *
  and for the remainders x - q*y of / and x - s*s of sqrt (exact when no split overflows and
  no partial product underflows; lanes where that could fail are handed back).
* **p = pc** (binary32 in float32, binary64 in float64; plan "adjust"): the residual's sign
  (and, for + and *, whether it is exactly half an ulp) moves the carrier's nearest result to
  the neighbour the mode wants.
* **The CPU rounds in the direction** (plan "hw", for "zero", "down" and "up" where
  ``fpu_rounding.available()``): the carrier op rounded by the FPU toward zero, -inf or +inf,
  then once more in the same direction to the format, whose numbers (subnormals included) are
  all carrier numbers: rounding twice in one direction on nested grids is rounding once (the
  carrier value lies between the exact value and its rounding to the format).  Where the FPU
  cannot, the plans above give the same bits.

A result in the format's normal range is normal in the carrier (a carrier with as many
exponent bits has the same normal range), so the carrier rounds it with its full
precision.  tests/float/test_carrier.py checks every plan against the exact references.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from . import fpu_rounding
from . import rounding as R
from .float_format import FLOAT32, FLOAT64, FloatFormat

#: Lanes per pass (float32 / float64 carrier): the temporaries of one chunk stay in cache.
CHUNK = {"f32": 1 << 16, "f64": 1 << 16}


@dataclass(frozen=True)
class Carrier:
    """A numpy float type used as the carrier, with its integer views and constants."""

    name: str
    ftype: type
    utype: type
    itype: type
    fmt: FloatFormat
    split: float            # Veltkamp's constant 2**ceil(pc/2) + 1

    @property
    def width(self) -> int:
        return self.fmt.width

    @property
    def precision(self) -> int:
        return self.fmt.precision

    @property
    def eft_floor(self) -> float:
        """Products and sums at least this large have representable errors (and their ulp is
        a normal number)."""
        return 2.0 ** (self.fmt.emin + self.precision)


F32 = Carrier("f32", np.float32, np.uint32, np.int32, FLOAT32, 4097.0)
F64 = Carrier("f64", np.float64, np.uint64, np.int64, FLOAT64, 134217729.0)
CARRIERS = {"f32": F32, "f64": F64}


@dataclass(frozen=True)
class Plan:
    """How the fast engine computes one (op, format, mode): in ``carrier``; ``residual``:
    "ro" (an exact residual makes the carrier value round-to-odd), "adjust" (the format has
    the carrier's precision: the residual decides the neighbour) or None."""

    carrier: Carrier
    residual: str | None = None     # or "hw": the FPU rounds in the mode's direction

    @property
    def name(self) -> str:
        return self.carrier.name + ("" if self.residual is None else "/" + self.residual)


def _group(mode: str) -> str:
    if R.needs_random(mode):
        return "random"
    return "directed" if R.directed(mode) else "nearest"


#: pc - 2p needed for "round to nearest in the carrier, then once to the format" to be the
#: correctly rounded result (module docstring); None: never (a residual is needed).
_MARGIN = {
    "add": {"nearest": 1, "directed": None, "random": None},
    "mul": {"nearest": 0, "directed": 0, "random": 0},
    "div": {"nearest": 1, "directed": 0, "random": 6},
    "sqrt": {"nearest": 2, "directed": 0, "random": 13},
}
#: dropped bits a round-to-odd carrier value needs (round bit + sticky; RO7's six + sticky)
_RO_DROP = {"nearest": 2, "directed": 1, "random": 7}


def _fits(fmt: FloatFormat, C: Carrier) -> bool:
    return fmt.exp_bits <= C.fmt.exp_bits and fmt.man_bits <= C.fmt.man_bits


def _sums_exact(fmt: FloatFormat, C: Carrier) -> bool:
    """Every sum of two values of ``fmt`` is a carrier number."""
    return 2 * fmt.bias + 1 + fmt.man_bits <= C.precision


def _safe(op: str, fmt: FloatFormat, C: Carrier, mode: str) -> bool:
    if op == "add" and _sums_exact(fmt, C):
        return True
    margin = _MARGIN[op][_group(mode)]
    return margin is not None and C.precision - 2 * fmt.precision >= margin


def plan(op: str, fmt: FloatFormat, mode: str) -> Plan | None:
    """The carrier plan for ``op`` (+ - * / sqrt) of ``fmt`` in ``mode``, or None (the
    integer path; also for any other op)."""
    return _plan(op, fmt, mode, fpu_rounding.available())


@lru_cache(maxsize=None)
def _plan(op: str, fmt: FloatFormat, mode: str, fpu: bool) -> Plan | None:
    op = "add" if op == "sub" else op
    if op not in _MARGIN:
        return None
    group = _group(mode)
    fitting = [C for C in (F32, F64) if _fits(fmt, C)]
    for C in fitting:                             # no residual at all (float32 first; the FPU
        if _safe(op, fmt, C, mode):               # rounding in float32 before float64)
            return Plan(C)
        if fpu and mode in fpu_rounding.MODES:    # the FPU rounds in the direction
            return Plan(C, "hw")
    for C in (F32, F64):                          # a residual (float32: TwoSum only)
        if not _fits(fmt, C) or (C is F32 and op != "add"):
            continue
        k = C.fmt.man_bits - fmt.man_bits
        if k == 0 and group != "random":
            return Plan(C, "adjust")
        if k >= _RO_DROP[group]:
            return Plan(C, "ro")
    return None


# == decode =====================================================================================
@lru_cache(maxsize=None)
def _decoder(fmt: FloatFormat, C: Carrier):
    """bits -> a new array of their exact carrier values (see ``decode``)."""
    ut, it, ft = C.utype, C.itype, C.ftype
    if fmt == C.fmt:
        return lambda bits: bits.astype(ut).view(ft)
    if C is F64 and fmt == FLOAT32:
        return lambda bits: bits.view(np.float32).astype(np.float64) \
            if bits.dtype == np.uint32 else bits.astype(np.uint32).view(np.float32).astype(np.float64)
    shift = ut(C.width - fmt.width)
    d = C.fmt.exp_bits - fmt.exp_bits

    def widen(bits):
        if bits.dtype == ut:
            return np.left_shift(bits, shift) if shift else bits.copy()
        u = bits.astype(ut)
        if shift:
            u <<= shift
        return u

    if d == 0:
        return lambda bits: widen(bits).view(ft)
    # the sign at the top, the exponent field d places below the carrier's: an arithmetic
    # shift puts the field in the carrier's place (copies of the sign above it, cleared),
    # which reads as the value times 2**(bias - carrier bias); scaling back is exact
    sd = it(d)
    keep = ut(~(((1 << d) - 1) << (C.width - 1 - d)) & ((1 << C.width) - 1))
    scale = ft(2.0 ** (C.fmt.bias - fmt.bias))

    def dec(bits):
        u = widen(bits)
        v = u.view(it)
        v >>= sd
        u &= keep
        x = u.view(ft)
        x *= scale
        return x
    return dec


def decode(bits: np.ndarray, fmt: FloatFormat, C: Carrier) -> np.ndarray:
    """The exact carrier values of encodings of ``fmt`` (a new array).  Infinities and NaNs
    decode to infinities and NaNs when the carrier has as many exponent bits as ``fmt``,
    else to finite values beyond every finite one (``special_inputs`` flags them)."""
    return _decoder(fmt, C)(bits)


def _magnitude_minus_one(bits, fmt: FloatFormat, scratch=None):
    """The magnitude field of each encoding minus 1 (0 wraps to the largest word)."""
    dt = bits.dtype.type
    t = np.bitwise_and(bits, dt(fmt.sign_bit - 1), out=scratch)
    t -= dt(1)
    return t


def magnitude_in(bits: np.ndarray, fmt: FloatFormat, top: int, scratch=None) -> np.ndarray:
    """Lanes whose magnitude field is in [1, top] (``top = 2**m - 1``: the subnormals)."""
    return _magnitude_minus_one(bits, fmt, scratch) < bits.dtype.type(top)


def any_magnitude_in(bits: np.ndarray, fmt: FloatFormat, top: int, scratch=None) -> bool:
    """Whether some lane is ``magnitude_in``: the same subtraction and a minimum, in
    ``scratch`` if given -- cheaper than forming the lanes' mask when, as usual, none is."""
    if bits.size == 0:
        return False
    return bool(_magnitude_minus_one(bits, fmt, scratch).min() < bits.dtype.type(top))


def flushed_compare_fix(out: np.ndarray, a: np.ndarray, b: np.ndarray, fmt: FloatFormat,
                        op: str) -> None:
    """In place: comparison results ``out`` of encodings ``a``, ``b`` made those of their
    flush-to-zero values.  Nothing lies between a subnormal and a normal number but the
    zero, so only lanes where both are subnormal or zero change: they compare equal."""
    if a.size == 0:
        return
    e = np.bitwise_or(a, b)
    e &= a.dtype.type(fmt.inf_bits)                  # zero where both exponent fields are
    if e.min() != 0:
        return
    if op in ("le", "ge", "eq"):
        out |= e == 0
    else:
        out &= e != 0


def special_inputs(bits: np.ndarray, fmt: FloatFormat) -> np.ndarray:
    """Lanes whose encoding is an infinity or a NaN."""
    inf = bits.dtype.type(fmt.inf_bits)
    return (bits & inf) == inf


def flush_values(x: np.ndarray, fmt: FloatFormat) -> None:
    """Flush-to-zero of carrier values in place: magnitudes below 2**emin become zeros of
    their sign (infinities and NaNs stay)."""
    np.multiply(x, np.abs(x) >= x.dtype.type(2.0 ** fmt.emin), out=x)


# == encode =====================================================================================
def _residual7(rem, k: int, ut):
    """RO7 (``rounding.residual7``) of the ``k`` dropped bits ``rem``: 0..127."""
    if k <= 6:
        return rem << ut(7 - k)                 # exact values only (no sticky below)
    j = rem >> ut(k - 6)
    j <<= ut(1)
    rem &= ut((1 << (k - 6)) - 1)
    j |= rem != 0
    return j


def _rounder(k: int, mode: str, C: Carrier):
    """(U, random, dest) -> U >> k rounded in ``mode`` (magnitude form: ``rounding.increment``
    on the dropped bits), written into ``dest`` (an array of U's dtype, or U itself; U is
    overwritten)."""
    ut = C.utype
    sk, top = ut(k), ut(C.width - 1)
    if k == 0 or not R.may_increment(mode):
        def truncate(U, rnd, dest):
            return np.right_shift(U, sk, out=dest)
        return truncate
    low = ut((1 << k) - 1)
    if R.needs_random(mode):
        def stochastic(U, rnd, dest):
            inc = np.less(rnd, _residual7(U & low, k, ut))
            q = np.right_shift(U, sk, out=dest)
            q += inc
            return q
        return stochastic
    if mode == "odd":
        def odd(U, rnd, dest):
            t = U & low
            t += low
            t >>= sk                             # 1 where anything is dropped
            q = np.right_shift(U, sk, out=dest)
            q |= t
            return q
        return odd
    half = ut(1 << (k - 1))
    if mode == "half_away":
        def half_away(U, rnd, dest):
            U += half
            return np.right_shift(U, sk, out=dest)
        return half_away
    if mode == "half_even":
        hm1, one = ut((1 << (k - 1)) - 1), ut(1)

        def half_even(U, rnd, dest):
            t = U >> sk
            t &= one
            t += hm1
            U += t
            return np.right_shift(U, sk, out=dest)
        return half_even
    if mode == "half_up":
        def half_up(U, rnd, dest):
            s = U >> top                         # ties toward +inf: half - 1 if negative
            U += half
            U -= s
            return np.right_shift(U, sk, out=dest)
        return half_up
    one = ut(1)

    def directed(U, rnd, dest):                  # up / down: 2**k - 1 added by sign
        s = U >> top
        if mode == "up":
            s -= one                             # all ones where positive
        else:
            np.negative(s, out=s)                # all ones where negative
        s &= low
        U += s
        return np.right_shift(U, sk, out=dest)
    return directed


@lru_cache(maxsize=None)
def _encoder(fmt: FloatFormat, C: Carrier, mode: str, tiny_check: bool):
    """(U, out, rnd) -> bad: ``encode`` writing the encodings into ``out``."""
    ut = C.utype
    k, m, W = C.fmt.man_bits - fmt.man_bits, fmt.man_bits, fmt.width
    sign_at = C.width - 1 - k
    rnd_fn = _rounder(k, mode, C)
    mag_mask = ut((1 << sign_at) - 1)
    rebias = ut((C.fmt.bias - fmt.bias) << m)
    lo, span = ut(1 << m), ut((fmt.exp_mask - 1) << m)
    # values at most 2**emin: where the carrier rounds on its own subnormal grid in a directed
    # mode ("hw"), a value below 2**emin can come out as 2**emin itself
    tiny_bits = ut(int(np.array(2.0 ** fmt.emin, C.ftype).view(ut)) + 1)
    abs_mask = ut((1 << (C.width - 1)) - 1)
    s_sign, s_back = ut(sign_at), ut(W - 1)
    in_place = rebias == 0 and sign_at == W - 1 and fmt.bits_dtype == ut

    def enc(U, out, rnd):
        tiny = None
        if tiny_check and U.size:
            m = np.bitwise_and(U, abs_mask)
            if m.min() < tiny_bits:
                tiny = m < tiny_bits
        q = rnd_fn(U, rnd, out if in_place else U)
        mag = q & mag_mask
        if rebias:
            mag -= rebias
        bad = np.subtract(mag, lo, out=mag) >= span
        if tiny is not None:
            bad |= tiny
        if not in_place:
            if rebias:
                mag += lo                    # (mag was lowered by lo for the range test)
            else:
                mag = q & mag_mask
            q >>= s_sign
            q <<= s_back
            np.bitwise_or(q, mag, out=out, casting="unsafe")
        return bad
    return enc


def _tiny_check(fmt: FloatFormat, C: Carrier, mode: str, ftz: bool, exact: bool = False) -> bool:
    """Whether ``encode`` must hand back values of at most 2**emin before rounding: where a carrier
    with the format's exponent range holds an inexact value as its own subnormal (rounded on
    a coarser grid), or rounds an exact one on the subnormal grid where flush-to-zero wants the
    unbounded-exponent one; and for stochastic rounding, whose subnormal grid is not the
    normal one."""
    same = fmt.exp_bits == C.fmt.exp_bits
    return (same and (ftz or not exact)) or (R.needs_random(mode) and not ftz)


def encode(U: np.ndarray, fmt: FloatFormat, C: Carrier, mode: str, random=None,
           tiny_check: bool = False):
    """Carrier bits ``U`` (of an exact, round-to-odd or innocuously rounded value: module
    docstring; overwritten) rounded to ``fmt`` in ``mode``.  Returns (encodings in
    ``fmt.bits_dtype``, lanes not done: the result is not a normal finite number of
    ``fmt``).  ``random``: the lanes' numbers for "stochastic"; ``tiny_check``: also hand
    back values of at most 2**emin before rounding."""
    out = np.empty(len(U), fmt.bits_dtype)
    bad = _encoder(fmt, C, mode, tiny_check)(U, out, random)
    return out, bad


# == residuals ==================================================================================
def _two_sum_error(x, y, s):
    """Knuth's TwoSum: the exact x + y - s (s = x + y rounded to nearest)."""
    bb = s - x
    t = s - bb
    np.subtract(x, t, out=t)
    np.subtract(y, bb, out=bb)
    t += bb
    return t


def _split(a, C: Carrier):
    c = a * C.ftype(C.split)
    hi = c - a
    np.subtract(c, hi, out=hi)
    return hi, a - hi


def _two_product_error(a, b, p, C: Carrier):
    """Dekker's product: the exact a * b - p (p = a * b rounded to nearest); exact when no
    split overflows (else not finite) and the product is at least ``C.eft_floor``."""
    ah, al = _split(a, C)
    bh, bl = _split(b, C) if b is not a else (ah, al)
    e = ah * bh
    e -= p
    t = ah * bl
    e += t
    np.multiply(al, bh, out=t)
    e += t
    np.multiply(al, bl, out=t)
    e += t
    return e


def _adjust(U, inexact, negative, tie, mode, C: Carrier):
    """In place: move the carrier's nearest result (bits ``U``) to the neighbour of the exact
    value that ``mode`` wants, given where they differ (``inexact``), whether the exact value
    is below it there (``negative``: 0/1 in U's dtype) and, for the nearest modes, where it is
    exactly half-way (``tie``; None: never).  "odd" gives the round-to-odd value."""
    ut = C.utype
    if mode == "half_even" or (tie is None and not R.directed(mode)):
        return U
    sv = U >> ut(C.width - 1)
    if mode == "zero":                           # exact nearer zero: magnitude - 1
        np.not_equal(negative, sv, out=sv)
        sv &= inexact
        U -= sv
        return U
    if mode == "half_away":                      # a tie whose exact value is farther out
        np.equal(negative, sv, out=sv)
        sv &= tie
        U += sv
        return U
    if mode == "odd":              # the truncation (magnitude - 1 where the exact value is
        np.not_equal(negative, sv, out=sv)       # nearer zero), its lsb set where inexact
        sv &= inexact
        U -= sv
        U |= inexact
        return U
    if mode == "up":                             # toward +inf: magnitude + 1 if positive,
        need = inexact & (negative == 0)         # - 1 if negative
        away = sv
    elif mode == "down":
        need = inexact & (negative == 1)
        away = sv ^ ut(1)
    else:                                        # half_up: a tie with the exact value above
        need = tie & (negative == 0)             # goes toward +inf
        away = sv
    n = need.astype(ut)
    U += n
    n &= away
    n <<= ut(1)
    U -= n
    return U


def _is_half_ulp(U, e, C: Carrier):
    """|e| is exactly half the gap from the carrier value with bits U (>= C.eft_floor) to its
    neighbour on e's side: half an ulp, or a quarter toward zero from a power of two (the
    binade below is twice as fine)."""
    ut, m = C.utype, C.fmt.man_bits
    half = U & ut(((1 << C.fmt.exp_bits) - 1) << m)
    half -= ut((m + 1) << m)
    e_bits = e.view(ut)
    toward_zero = ((U ^ e_bits) >> ut(C.width - 1)).astype(bool)   # e's sign is not U's
    toward_zero &= (U & ut((1 << m) - 1)) == 0                      # and U is a power of 2
    half -= toward_zero.astype(ut) << ut(m)
    mag = e_bits & ut((1 << (C.width - 1)) - 1)
    return (mag == half) & (mag != 0)            # (at the floor a quarter ulp reads as 0)


def _sign_bits(x, C: Carrier):
    return x.view(C.utype) >> C.utype(C.width - 1)


# == the operations =============================================================================
_UFUNC = {"add": np.add, "sub": np.subtract, "mul": np.multiply, "div": np.divide}


@lru_cache(maxsize=None)
def _kernel(op: str, fmt: FloatFormat, mode: str, ftz: bool, P: Plan):
    """(a, b or None, out, rnd) -> bad: one chunk of an operation by plan ``P``."""
    C = P.carrier
    dec = _decoder(fmt, C)
    check_inputs = fmt.exp_bits < C.fmt.exp_bits
    inf, emin = fmt.bits_dtype(fmt.inf_bits), C.ftype(2.0 ** fmt.emin)
    base = "add" if op == "sub" else op
    hw = P.residual == "hw"
    residual = None if hw else P.residual
    # (the FPU's subnormal results are rounded in the mode's direction on a grid that holds
    # the format's: as good as exact unless flush-to-zero wants the unbounded exponent)
    enc = _encoder(fmt, C, mode, _tiny_check(fmt, C, mode, ftz, exact=base == "add" or hw))
    ufunc = _UFUNC.get(op)
    want_tie = residual == "adjust" and mode in ("half_up", "half_away") and base in ("add", "mul")
    # Dekker's errors may underflow, and the half-ulp test needs a normal ulp, below
    # C.eft_floor (TwoSum is exact everywhere): in formats whose range reaches there
    floor_check = fmt.emin < C.fmt.emin + C.precision and (base != "add" or want_tie)
    floor = C.ftype(C.eft_floor)

    # binary32 / binary64 operands are read as views unless the kernel writes them
    view = fmt == C.fmt and not (op == "sub" and residual is not None)
    sub_top = (1 << fmt.man_bits) - 1

    def operand(bits):
        x = bits.view(C.ftype) if view and bits.dtype == C.utype else dec(bits)
        if ftz and any_magnitude_in(bits, fmt, sub_top):   # subnormals read as zeros
            x = x * (np.abs(x) >= emin)
        return x

    def kernel(a, b, out, rnd):
        with np.errstate(all="ignore"):
            x = operand(a)
            y = None if op == "sqrt" else operand(b)
            fn, args = (np.sqrt, (x,)) if op == "sqrt" else (ufunc, (x, y))
            r = fpu_rounding.rounded(mode, fn, *args) if hw else fn(*args)
            special = None
            if residual is not None:
                if base == "add":
                    if op == "sub":
                        np.negative(y, out=y)
                    e = _two_sum_error(x, y, r)
                    inexact, neg, prod = e != 0, _sign_bits(e, C), r
                elif base == "mul":
                    e = _two_product_error(x, y, r, C)
                    inexact, neg, prod = e != 0, _sign_bits(e, C), r
                else:                               # the remainder x - r*y or x - r*r
                    z = r if op == "sqrt" else y
                    prod = r * z
                    e = _two_product_error(r, z, prod, C)
                    rem = x - prod
                    rem -= e
                    inexact, neg = rem != 0, _sign_bits(rem, C)
                    if op == "div":
                        neg ^= _sign_bits(y, C)        # x/y - r has the sign of rem * y
                special = ~np.isfinite(e)    # an operand or the result not finite, a split overflow
                if floor_check:
                    special |= np.abs(prod) < floor
                U = r.view(C.utype)
                tie = _is_half_ulp(U, e, C) if want_tie else None
                U = _adjust(U, inexact, neg, tie, "odd" if residual == "ro" else mode, C)
            else:
                U = r.view(C.utype)
        bad = enc(U, out, rnd)
        if check_inputs:                      # (the lanes' mask only where some operand is
            for v in (a, b):                  # an infinity or a NaN)
                if v is not None and v.size:
                    m = v & inf
                    if m.max() == inf:
                        bad |= m == inf
        if special is not None:
            bad |= special
        if bad.any():
            _exact_zeros(bad, out, a, b, x, y)
        return bad

    down = R.zero_sum_negative(mode)
    sign_at = fmt.bits_dtype(fmt.width - 1)
    # the addend y holds: negated in place by the residual plans' sub, else b's value
    negate_y = op == "sub" and residual is None

    def _exact_zeros(bad, out, a, b, x, y):
        """Done here, not handed back: lanes whose exact result is a zero, known from the
        operands (finite ones, no infinity or NaN encoding) -- x + y' = 0 (x == -y'),
        a zero factor, a zero dividend over a nonzero divisor, the root of a zero -- with
        IEEE's sign: the product's, the root's operand's, and for a sum that of two zeros of
        one sign, else -0 in "down" and +0 in the other modes."""
        idx = np.flatnonzero(bad)
        xi = x[idx]
        ok = np.isfinite(xi)
        sx = np.signbit(xi)
        if op == "sqrt":
            zero, sign = xi == 0, sx
        else:
            yi = -y[idx] if negate_y else y[idx]
            ok &= np.isfinite(yi)
            sy = np.signbit(yi)
            if base == "add":
                zero, sign = xi == -yi, (sx & sy) | ((sx | sy) & down)
            elif op == "mul":
                zero, sign = (xi == 0) | (yi == 0), sx ^ sy
            else:
                zero, sign = (xi == 0) & (yi != 0), sx ^ sy
        zero &= ok
        if check_inputs:
            for v in (a, b):
                if v is not None:
                    zero &= (v[idx] & inf) != inf
        if zero.any():
            zi = idx[zero]
            out[zi] = sign[zero].astype(fmt.bits_dtype) << sign_at
            bad[zi] = False
    return kernel


def _chunked(kernel, n: int, out: np.ndarray, arrays, random, chunk: int):
    """Run ``kernel(*chunks, out_chunk, random_chunk) -> bad`` over chunks: the indices of
    the lanes it handed back."""
    if n <= chunk:
        bad = kernel(*arrays, out, random)
        return np.zeros(0, np.intp) if bad is None else np.flatnonzero(bad)
    idx = []
    for lo in range(0, n, chunk):
        hi = min(lo + chunk, n)
        bad = kernel(*(None if x is None else x[lo:hi] for x in arrays), out[lo:hi],
                     None if random is None else random[lo:hi])
        if bad is not None and bad.any():
            idx.append(np.flatnonzero(bad) + lo)
    return np.concatenate(idx) if idx else np.zeros(0, np.intp)


def binary(op, a, b, fmt, mode, ftz, P: Plan, random=None):
    """+ - * / (``op``) of encodings ``a``, ``b`` by plan ``P``: (encodings, lanes handed
    back)."""
    out = np.empty(len(a), fmt.bits_dtype)
    return out, _chunked(_kernel(op, fmt, mode, ftz, P), len(a), out, (a, b), random,
                         CHUNK[P.carrier.name])


def sqrt(a, fmt, mode, ftz, P: Plan, random=None):
    out = np.empty(len(a), fmt.bits_dtype)
    return out, _chunked(_kernel("sqrt", fmt, mode, ftz, P), len(a), out, (a, None), random,
                         CHUNK[P.carrier.name])


def convert_carrier(src: FloatFormat, dst: FloatFormat) -> Carrier:
    """float32 where it holds both formats, else float64 (which holds every one)."""
    return F32 if _fits(src, F32) and _fits(dst, F32) else F64


@lru_cache(maxsize=None)
def _convert_kernel(src, dst, mode, ftz):
    C = convert_carrier(src, dst)
    dec = _decoder(src, C)
    enc = _encoder(dst, C, mode, _tiny_check(dst, C, mode, ftz, exact=True))
    emin, inf = C.ftype(2.0 ** src.emin), src.bits_dtype(src.inf_bits)
    sub_top = (1 << src.man_bits) - 1
    # a widening into the carrier's own format: every (flushed) operand is exactly a dst
    # value, and with flush-to-zero no result is below dst's 2**emin: the decoded value is
    # the result (no rounding, nothing to flush)
    exact = (dst == C.fmt and dst.man_bits >= src.man_bits and src.emax <= dst.emax
             and src.emin - src.man_bits >= dst.emin - dst.man_bits
             and (not ftz or src.emin >= dst.emin))

    def kernel(a, out, rnd):
        with np.errstate(all="ignore"):
            x = dec(a)
            if ftz and any_magnitude_in(a, src, sub_top):
                np.multiply(x, np.abs(x) >= emin, out=x)
        if exact:
            out[...] = x.view(C.utype)
            bad = None
        else:
            bad = enc(x.view(C.utype), out, rnd)
        # infinities and NaNs decode to numbers (or, exact widening, NaNs unquieted)
        if (exact or src.exp_bits < C.fmt.exp_bits) and a.size:
            m = a & inf
            if m.max() == inf:
                bad = (m == inf) if bad is None else bad | (m == inf)
        return bad
    return kernel


def convert(a, src, dst, mode, ftz, random=None):
    """Encodings of ``src`` rounded to ``dst``: decoded exactly into the carrier that holds
    both (``convert_carrier``), rounded once."""
    out = np.empty(len(a), dst.bits_dtype)
    return out, _chunked(_convert_kernel(src, dst, mode, ftz), len(a), out, (a,), random,
                         CHUNK[convert_carrier(src, dst).name])


def from_values(v, dst, mode, ftz, random=None):
    """float64 values (taken as exact) rounded to ``dst``: once by the float64 carrier's
    integer rounding, or -- formats inside binary32, in a direction the FPU rounds in -- by
    the FPU's float64 -> float32 cast, then once more in the same direction (nested grids)."""
    out = np.empty(len(v), dst.bits_dtype)
    v = np.asarray(v, np.float64)
    if mode in fpu_rounding.MODES and _fits(dst, F32) and fpu_rounding.available():
        enc = _encoder(dst, F32, mode, _tiny_check(dst, F32, mode, ftz, exact=True))

        def kernel(x, o, rnd):
            with np.errstate(all="ignore"):          # (overflow to inf: handed back)
                f = fpu_rounding.rounded(mode, np.ndarray.astype, x, np.float32)
            return enc(f.view(np.uint32), o, rnd)
        return out, _chunked(kernel, len(v), out, (v,), random, CHUNK["f32"])
    enc = _encoder(dst, F64, mode, _tiny_check(dst, F64, mode, ftz, exact=True))
    return out, _chunked(lambda x, o, rnd: enc(x.view(np.uint64).copy(), o, rnd), len(v), out,
                         (v,), random, CHUNK["f64"])


# == comparisons ================================================================================
_COMPARE = {"lt": np.less, "le": np.less_equal, "gt": np.greater, "ge": np.greater_equal,
            "eq": np.equal, "ne": np.not_equal}


def compare_carrier(fmt: FloatFormat) -> Carrier:
    """The narrower carrier that holds every value of ``fmt``."""
    return F32 if _fits(fmt, F32) else F64


def _order_view(fmt: FloatFormat, C: Carrier):
    """bits -> carrier numbers in the same order, with the same equalities (-0 == +0), for
    every encoding but NaNs: the encoding shifted to the carrier's top bits.  Magnitudes keep
    their integer order, which is the order of the carrier numbers they spell; the shifted
    patterns that are carrier NaNs all come from NaNs of ``fmt`` (its other NaNs read as
    numbers beyond its infinity: ``compare`` masks them)."""
    ut, ft, shift = C.utype, C.ftype, C.utype(C.width - fmt.width)

    def view(bits):
        u = np.left_shift(bits, shift) if bits.dtype == ut else bits.astype(ut) << shift
        return u.view(ft)
    return view


def compare(a, b, fmt: FloatFormat, op: str, ftz: bool = False) -> np.ndarray:
    """IEEE comparison ``op`` ("lt", "le", "gt", "ge", "eq", "ne") of encodings: the
    carrier's own (NaN unordered, -0 == +0) on numbers in the order of their values
    (``_order_view``), with ``flushed_compare_fix`` under flush-to-zero."""
    C = compare_carrier(fmt)
    dec, cmp = _order_view(fmt, C), _COMPARE[op]
    dt = a.dtype.type
    mag, inf = dt(fmt.sign_bit - 1), dt(fmt.inf_bits)
    narrow = fmt.exp_bits < C.fmt.exp_bits          # NaN encodings decode to numbers

    def kernel(x, y, out, rnd):
        with np.errstate(all="ignore"):
            cmp(dec(x), dec(y), out=out)
        if ftz:
            flushed_compare_fix(out, x, y, fmt, op)
        if narrow and x.size:
            mx, my = x & mag, y & mag
            if max(mx.max(), my.max()) > inf:
                nan = mx > inf
                nan |= my > inf
                if op == "ne":
                    out |= nan
                else:
                    out &= ~nan
        return None

    out = np.empty(len(a), bool)
    _chunked(kernel, len(a), out, (a, b), None, CHUNK[C.name])
    return out

"""The fitted kernels of ``mathlib/polynomials.json``, evaluated with emulated binary32 ops.

``kernel(name, variant)`` returns the json entry (loaded once, from the file next to this
module).  ``evaluate(name, variant, u)`` evaluates that kernel at the reduced argument ``u``
(a binary32 ``Float``): x = u - shift (only if shift != 0), then the form's op order of
``mathlib.kernel_forms`` -- the functions the fitting ran on numpy float32 (fitting.kernels),
here on ``ff.Float``.

Every step is one ``ff.Float`` op rounded in the current rounding mode (round-to-nearest-even
by default), so the cycles come from the cost table and on the fast engine the bits equal
numpy float32's.  Cycles depend only on (name, variant, ftz), never on the data.
``ftz`` ("horner" / "all") runs multiplies as flush-to-zero ops, cheaper on this machine;
``check_ftz_horner`` states (and checks on the json) why that keeps every bit.
"""
from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

import numpy as np

import fixedfloat as ff

from . import kernel_forms

_DATA = Path(__file__).with_name("polynomials.json")
VARIANTS = ("exact", "fast")


@lru_cache(maxsize=1)
def _table() -> dict:
    with open(_DATA, encoding="utf-8") as fh:
        data = json.load(fh)
    if data.get("format") != "pixelflow-polynomials-1":
        raise ValueError(f"{_DATA}: unknown format {data.get('format')!r}, "
                         f"expected 'pixelflow-polynomials-1'")
    return data["functions"]


def check_variant(variant: str) -> str:
    """``variant`` if it is "exact" or "fast", else ValueError."""
    if variant not in VARIANTS:
        raise ValueError(f"variant must be one of {VARIANTS}, got {variant!r}")
    return variant


def names() -> list:
    """Functions that have a kernel in the json."""
    return sorted(_table())


def kernel(name: str, variant: str = "exact") -> dict:
    """The json entry of kernel ``name`` / ``variant`` (form, coefficients, domain, error)."""
    check_variant(variant)
    table = _table()
    if name not in table:
        raise KeyError(f"no kernel {name!r} in {_DATA.name}; have {sorted(table)}")
    return table[name][variant]


def const(value_or_bits, *, bits: bool = False) -> ff.Float:
    """A scalar binary32 constant (``bits=True``: from its bit pattern, exactly)."""
    if bits:
        return ff.Float.from_bits(np.uint32(value_or_bits), ff.FLOAT32)
    return ff.Float.from_float(np.float32(value_or_bits), ff.FLOAT32)


@lru_cache(maxsize=None)
def coefficients(name: str, variant: str = "exact") -> tuple:
    """The kernel's binary32 coefficients c[0..n-1] as scalar ``Float`` constants."""
    return tuple(const(int(c["bits"], 16), bits=True)
                 for c in kernel(name, variant)["coefficients"])


@lru_cache(maxsize=None)
def domain(name: str, variant: str = "exact") -> tuple:
    """(lo, hi) of the reduced argument as Python floats (binary32 values)."""
    d = kernel(name, variant)["domain"]
    return float.fromhex(d["lo"]), float.fromhex(d["hi"])


def fmul(a, b, ftz: bool = False) -> ff.Float:
    """a * b, with ``ftz`` run as the flush-to-zero multiply (``ff.flush_to_zero``: subnormal
    operands read as zero, a subnormal result becomes zero; 254 instead of 461 cycles in
    binary32).  The caller must have proved that the flush cannot change its final result."""
    if not ftz:
        return a * b
    with ff.flush_to_zero():
        return a * b


def horner(coef: tuple, t: ff.Float, ftz: bool = False) -> ff.Float:
    """``kernel_forms.horner`` on binary32 ``Float``s (two roundings a step); ``ftz``: the
    multiplies flush to zero (see ``check_ftz_horner`` for when that is exact)."""
    p = kernel_forms.horner(coef, t, lambda a, b: fmul(a, b, ftz))
    # a one-coefficient polynomial would stay a scalar; give it the lanes' shape
    return p if p.shape == t.shape else p + const(0.0) * t


_CONSTS = {v: const(v) for v in (0.5, 1.0, 1.5)}
_ONE = _CONSTS[1.0]
_T_IS_X2, _NEEDS_X2 = kernel_forms.T_IS_X2, kernel_forms.NEEDS_X2


def _combine(form: str, x: ff.Float, x2, p: ff.Float, ftz_all: bool = False) -> ff.Float:
    """``kernel_forms.combine`` on ``Float``s; ``ftz_all``: its multiplies flush to zero."""
    return kernel_forms.combine(form, x, x2, p, _CONSTS.__getitem__,
                                lambda a, b: fmul(a, b, ftz_all))


def as_float32(x) -> ff.Float:
    """``x`` as a binary32 ``Float`` (a Float of another format raises TypeError)."""
    if isinstance(x, ff.Float):
        if x.fmt != ff.FLOAT32:
            raise TypeError(f"mathlib works on binary32; got a {x.fmt.name} Float "
                            f"(convert it with .to_format(ff.FLOAT32))")
        return x
    arr = np.asarray(x)
    if arr.dtype == np.float32:                   # bit for bit (NaN payloads, signalling NaNs)
        return ff.Float.from_bits(arr.view(np.uint32), ff.FLOAT32)
    return ff.Float.from_float(arr.astype(np.float32), ff.FLOAT32)


#: ``ftz`` levels of ``evaluate``: which of the kernel's multiplies flush to zero.
FTZ_LEVELS = (False, "horner", "all")


@lru_cache(maxsize=None)
def check_ftz_horner(name: str, variant: str = "exact") -> None:
    """ValueError unless kernel ``name``/``variant`` meets the bounds of the Horner lemma:

    Lemma (flush-to-zero in Horner is exact).  Let every coefficient c[0..n-1] be a normal
    binary32 with 2^-90 <= |c[j]|, let |T| <= 2^10 on the domain and every partial Horner
    value |p| <= 2^10 (bounded here by sum |c[j]| max(1, Tmax)^j, times 1.01 for the roundings).
    If an operand or the result of a step's p*T is subnormal, then |p*T| < 2^-126 * 2^10 =
    2^-116, and its flushed value is +-0; both lie below a quarter of ulp(c[j]) (>= 2^-115:
    a power-of-two c[j] has the smaller ulp below it), so RN(c[j] + p*T) = c[j] either way:
    every partial value, hence the Horner value, keeps its bits.  x2 = x*x flushes only for
    |x| < 2^-63: as a Horner operand the lemma covers it; where the combine step uses it
    (x*x2 of the odd form, x2*p of x_x2p, 1 + x2 of tan's correction) the product or sum is
    then below 2^-150 resp. absorbed by x or 1, with the same sign (x2 >= +0): same bits."""
    entry = kernel(name, variant)
    coef = [float(np.uint32(int(c["bits"], 16)).view(np.float32)) for c in entry["coefficients"]]
    lo, hi = domain(name, variant)
    shift = float.fromhex(entry["shift"])
    xmax = max(abs(lo - shift), abs(hi - shift))
    tmax = xmax * xmax if entry["form"] in _T_IS_X2 else xmax
    bound = 1.01 * sum(abs(c) * max(1.0, tmax) ** j for j, c in enumerate(coef))
    small = min(abs(c) for c in coef)
    if small < 2.0 ** -90 or tmax > 2.0 ** 10 or bound > 2.0 ** 10:
        raise ValueError(f"kernel {name}/{variant}: min |c| = {small:g}, max |T| = {tmax:g}, "
                         f"|p| <= {bound:g}; the flush-to-zero Horner lemma needs "
                         f"|c| >= 2^-90 and |T|, |p| <= 2^10")


def _check_ftz(name, variant, ftz):
    if ftz not in FTZ_LEVELS:
        raise ValueError(f"ftz must be one of {FTZ_LEVELS}, got {ftz!r}")
    if ftz:
        check_ftz_horner(name, variant)
    if ftz == "all" and kernel(name, variant)["form"] not in _FTZ_ALL_FORMS:
        raise ValueError(f"ftz='all' is defined for the forms {sorted(_FTZ_ALL_FORMS)}, "
                         f"kernel {name}/{variant} has {kernel(name, variant)['form']!r}")


#: forms whose combine multiplies may flush (ftz="all").  "one": 1 + x*p, a flushed x*p is
#: below 2^-116 and absorbed by 1 (always exact).  "xp", "x_x2p", "x15_xp": exact only if
#: x = u - shift is 0 or of magnitude >= 2^-24 and |p| is bounded away from 0, so that no
#: product is subnormal -- the caller's obligation (the log kernels: u a binary32 in
#: [1/2, 2), shift 1; proved by enumerating all 2^23 reduced arguments, in the tests).
_FTZ_ALL_FORMS = {"one", "poly", "xp", "x_x2p", "x15_xp"}


def _prepare(name, variant, u, ftz=False):
    _check_ftz(name, variant, ftz)
    entry = kernel(name, variant)
    u = as_float32(u)
    s = float.fromhex(entry["shift"])
    x = u - const(s) if s != 0 else u
    form = entry["form"]
    x2 = fmul(x, x, bool(ftz)) if form in _NEEDS_X2 else None
    t = x2 if form in _T_IS_X2 else x
    return form, x, x2, horner(coefficients(name, variant), t, bool(ftz))


def evaluate(name: str, variant: str, u, ftz=False) -> ff.Float:
    """Kernel ``name``/``variant`` at the reduced argument ``u`` (binary32), op order as
    ``fitting.kernels.evaluate``.  No range check: outside the kernel domain the value is
    just the polynomial's.  ``ftz``: False (IEEE multiplies), "horner" (x*x and the Horner
    multiplies flush to zero: always the same bits, ``check_ftz_horner``), "all" (every
    multiply: same bits only under the conditions of ``_FTZ_ALL_FORMS``)."""
    form, x, x2, p = _prepare(name, variant, u, ftz)
    return _combine(form, x, x2, p, ftz == "all")


def _select_coefficients(pick, first: tuple, second: tuple) -> tuple:
    """Per lane, ``first``'s coefficients where ``pick`` else ``second``'s (one select each)."""
    if len(first) != len(second):
        raise ValueError(f"kernels to merge need equal coefficient counts, got {len(first)} "
                         f"and {len(second)}")
    return tuple(ff.where(pick, a, b) for a, b in zip(first, second))


def evaluate_sin_or_cos(variant: str, u, want_sin, ftz=False) -> ff.Float:
    """Per lane, the fast sin kernel at ``u`` where ``want_sin`` (a bool array) else the fast
    cos kernel, with ONE Horner pass: the coefficient set is selected per lane first (SIMD: a
    single kernel runs on every lane instead of both).  Bit for bit
    ``evaluate("sin", "fast", u)`` resp. ``evaluate("cos", "fast", u)``: the forms (oddc /
    even) share their op shapes, y = m*p with m = x on sin lanes, 1 on cos lanes (1*p == p,
    NaN too).  ``ftz``: False or "horner" (x*x and the Horner multiplies flush to zero; the
    same bits by ``check_ftz_horner``, which both kernels must pass).  ``variant`` must be
    "fast" (the exact kernels run in fixed point: ``mathlib.fixed_kernels.sin_or_cos``);
    raises ValueError if the json forms are not these (the merge would not be exact)."""
    check_variant(variant)
    if variant != "fast":
        raise ValueError("evaluate_sin_or_cos evaluates the fast kernels; the exact ones run in "
                         "fixed point (mathlib.fixed_kernels.sin_or_cos)")
    if ftz not in (False, "horner"):
        raise ValueError(f"evaluate_sin_or_cos supports ftz False or 'horner', got {ftz!r}")
    if ftz:
        check_ftz_horner("sin", variant)
        check_ftz_horner("cos", variant)
    forms = (kernel("sin", variant)["form"], kernel("cos", variant)["form"])
    want = ("oddc", "even")
    if forms != want or any(float.fromhex(kernel(n, variant)["shift"]) != 0
                            for n in ("sin", "cos")):
        raise ValueError(f"sin/cos kernels have forms {forms}; the merged evaluation needs "
                         f"{want} without shift")
    x = as_float32(u)
    coef = _select_coefficients(want_sin, coefficients("sin", variant),
                                coefficients("cos", variant))
    p = horner(coef, fmul(x, x, bool(ftz)), bool(ftz))
    return ff.where(want_sin, x, _ONE) * p

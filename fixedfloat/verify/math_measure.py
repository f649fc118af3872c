"""The error measure of mathlib's functions against a float64 reference (shared by the ``math``
campaigns and ``reports.precision``).

On binary32 inputs ``x`` the reference is ``fixedfloat.reference.libm``'s float64 function on
``x`` (exact inputs; results within 4 float64 ulps of the exact value and the same bits on
every CPU, unlike numpy's np.sin & co.): ``errors(y, f)`` gives, per input,

* ``ulp``: binary32 steps between the result and the reference rounded to binary32 (0 =
  correctly rounded); NaN matches NaN, +-inf match; a NaN against a number is infinite;
* ``ulp_f64``: |y - f| / ulp32(f) with f the float64 value itself (``fitting.ulp``; finite
  f and y only);
* ``rel``: |y - f| / |f| over the normal range of binary32 results (|f| >= 2^-126);
* ``faithful``: y is one of the two binary32 neighbours of f (f itself when representable;
  NaN for a NaN f).  With the reference within 4 float64 ulps of the exact value, this is
  y's faithfulness to the exact value except where the exact value lies within 2^-27 ulp of
  a binary32 number and y is 1 ulp off; ``ulp_f64`` < 1 - 2^-27 everywhere excludes that.

mathlib is the code under test; it is imported when a function is evaluated (this module is
a tool layered above mathlib, not part of fixedfloat's arithmetic).
"""
from __future__ import annotations

import math

import numpy as np

import fixedfloat as ff
from fixedfloat.reference import libm, series

F32 = np.float32
BIG = float(np.finfo(F32).max)

REFERENCES = libm.REFERENCES
TWO_ARGS = ("atan2", "pow")


def bits_of(v: float) -> int:
    """The binary32 encoding of ``v`` rounded to binary32."""
    return int(np.array(v, dtype=F32).view(np.uint32))


def reduced_domains() -> dict:
    """name -> (lo, hi) of the reduced argument (binary32 values), where one exists."""
    from mathlib.polynomial import domain
    half_ln2 = float(F32(math.log(2) / 2))
    out = {"exp": (-half_ln2, half_ln2), "sqrt": (1.0, float(np.nextafter(F32(4), F32(0))))}
    for name, kname in (("sin", "sin"), ("cos", "cos"), ("tan", "tan"), ("asin", "asin"),
                        ("acos", "asin"), ("atan", "atan_r"), ("exp2", "exp2"), ("log", "ln"),
                        ("log2", "log2")):
        # atan: mathlib.atan's three-piece reduction feeds the atan_r kernel, whose domain
        # [-1/2, 1/2] is the sweep (the 11-term atan kernel is no longer used)
        out[name] = domain(kname, "exact")
    return out


def segments(lo: float, hi: float) -> list[tuple[int, int]]:
    """Every binary32 of [lo, hi] as ranges [start, stop) of encodings, in sweep order:
    the non-negative part upward from +0 (or lo), then the negative part upward in
    magnitude from -0's successor (or -hi); -0 is not repeated."""
    segs = []
    if hi >= 0:
        segs.append((bits_of(max(lo, 0.0)), bits_of(hi) + 1))
    if lo < 0:
        segs.append((0x80000000 + (1 if hi >= 0 else bits_of(-hi)), bits_of(lo) + 1))
    return segs


def _ordinal(a: np.ndarray) -> np.ndarray:
    b = a.view(np.int32).astype(np.int64)
    return np.where(b < 0, -(b & 0x7FFFFFFF), b)


def errors(y: np.ndarray, f: np.ndarray) -> dict:
    """Per-input error arrays of binary32 results y against float64 references f."""
    from fitting.ulp import ulp_error
    y = np.asarray(y, dtype=F32)
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        r = f.astype(F32)
        ulp = np.abs(_ordinal(y) - _ordinal(r)).astype(np.float64)
        ny, nr = np.isnan(y), np.isnan(r)
        ulp[ny & nr] = 0.0
        ulp[ny ^ nr] = np.inf
        af = np.abs(f)
        fin = np.isfinite(y) & (af <= BIG)        # (NaN f compares false)
        yd = y.astype(np.float64)
        frac = np.where(fin, ulp_error(yd, f), 0.0)               # elementwise: as on fin only
        nz = fin & (af >= 2.0 ** -126)           # relative error of normal results only
        rel = np.where(nz, np.abs(yd - f) / af, 0.0)
    return {"ulp": ulp, "ulp_f64": frac, "rel": rel, "faithful": faithful(y, f, r)}


def rel_bits(max_rel: float):
    """-log2(max_rel): None for 0, 0.0 for an infinite error (the deterministic log2)."""
    if max_rel == 0:
        return None
    return -series.log2(max_rel) if math.isfinite(max_rel) else 0.0


def faithful(y: np.ndarray, f: np.ndarray, r: np.ndarray | None = None) -> np.ndarray:
    """Whether each binary32 y is a faithful rounding of the float64 f (NaN for NaN);
    ``r``: f rounded to binary32, if the caller has it."""
    y = np.asarray(y, dtype=F32)
    with np.errstate(over="ignore", invalid="ignore"):
        r = f.astype(F32) if r is None else r
        rd = np.where(r.astype(np.float64) > f, np.nextafter(r, F32(-np.inf)), r)
        ru = np.where(r.astype(np.float64) < f, np.nextafter(r, F32(np.inf)), r)
    ok = (y == rd) | (y == ru)
    return np.where(np.isnan(f), np.isnan(y), ok)


def evaluate(name: str, variant: str, args) -> np.ndarray:
    """mathlib's function on binary32 arguments, fast engine, as float32."""
    import mathlib
    with ff.engine("fast"):
        return mathlib.FUNCTIONS[name](*args, variant=variant).to_numpy()


def evaluate_reduced(name: str, variant: str, x) -> np.ndarray:
    """``evaluate`` on inputs of the reduced domain: sin, cos, tan through
    ``mathlib.trig.on_reduced_domain`` (the same bits there, without the reduction)."""
    if name in ("sin", "cos", "tan"):
        from mathlib import trig
        with ff.engine("fast"):
            return trig.on_reduced_domain(name, x, variant).to_numpy()
    return evaluate(name, variant, (x,))


def reference(name: str, args) -> np.ndarray:
    """The deterministic float64 reference on the (binary32) arguments."""
    with np.errstate(all="ignore"):
        return REFERENCES[name](*(np.asarray(a).astype(np.float64) for a in args))

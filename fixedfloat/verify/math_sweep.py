"""Campaign kind ``math``: a mathlib function x variant on every binary32 of its reduced
domain (or of a given ``interval``), measured against the deterministic float64 reference
(``math_measure``).

A task's row: ``max_ulp`` / ``mean_ulp`` against the reference rounded to binary32,
``max_ulp_f64`` against the unrounded float64, ``max_rel`` / ``rel_bits``, ``argmax`` (the
first input of the largest ulp error, in sweep order), ``not_faithful`` (results that are not
one of the two binary32 neighbours of the reference), a ``histogram`` of the ulp errors and
the ``worst`` inputs by ``ulp_f64``.  ``max_ulp`` given in the spec (``--max-ulp``) makes
every input above it a mismatch; ``faithful`` (``--faithful``) every result that is not
faithfully rounded.  The merge adds the per-chunk integer-valued ulp sums in
chunk order, so the rows equal ``reports.precision``'s for any chunk size.
"""
from __future__ import annotations

import math

import numpy as np

from . import math_measure as M
from .fields import names

F32 = np.float32
ONE_ARG = tuple(n for n in M.REFERENCES if n not in M.TWO_ARGS)
VARIANTS = ("exact", "fast")
#: upper ends of the histogram bins of ulp errors: 0, 1, 2, 3-4, 5-8, ..., 2^19+1-2^20, more
HIST_UPPER = [0.0, 1.0] + [float(2 ** k) for k in range(1, 21)]
HIST_LABELS = ["0", "1", "2"] + [f"{2 ** (k - 1) + 1}-{2 ** k}" for k in range(2, 21)] + \
    [f">{2 ** 20}", "inf"]


def normalize(spec: dict) -> dict:
    out = dict(spec)
    out["functions"] = names(out.get("functions") or list(ONE_ARG), ONE_ARG,
                             "one-argument function (math campaigns sweep those)")
    out["variants"] = names(out.get("variants", list(VARIANTS)), VARIANTS, "variant")
    iv = out.get("interval")
    if iv is not None:
        lo, hi = (float(F32(v)) for v in iv)
        if not lo <= hi:
            raise ValueError(f"interval {iv!r}: expected lo <= hi")
        out["interval"] = [lo, hi]
    out["max_ulp"] = None if out.get("max_ulp") is None else float(out["max_ulp"])
    out["faithful"] = bool(out.get("faithful", False))
    out["worst"] = int(out.get("worst", 8))
    return out


def plan(spec: dict):
    tasks, skipped = [], []
    reduced = M.reduced_domains() if spec.get("interval") is None else {}
    for name in spec["functions"]:
        if spec.get("interval") is None and name not in reduced:
            skipped.append({"task": name, "reason": "no reduced domain: give an interval"})
            continue
        lo, hi = spec["interval"] if spec.get("interval") is not None else reduced[name]
        segs = M.segments(lo, hi)
        for variant in spec["variants"]:
            tasks.append({"name": f"{name} {variant}", "function": name, "variant": variant,
                          "sweep": "reduced" if spec.get("interval") is None else "interval",
                          "domain": [float(lo), float(hi)], "segments": [list(s) for s in segs],
                          "cases": sum(b - a for a, b in segs)})
    return tasks, skipped


def inputs(task, start: int, stop: int) -> np.ndarray:
    """The binary32 inputs of cases ``start..stop-1`` (the segments laid end to end)."""
    parts, base = [], 0
    for a, b in task["segments"]:
        lo, hi = max(start, base), min(stop, base + b - a)
        if lo < hi:
            parts.append(np.arange(a + lo - base, a + hi - base, dtype=np.uint64))
        base += b - a
    return np.concatenate(parts).astype(np.uint32).view(F32)


def _num(v: float):
    """JSON-safe float: an infinite value as the string "inf" (float("inf") reads it)."""
    return v if math.isfinite(v) else ("inf" if v > 0 else "nan")


def _blocked(fn, x):
    """fn over x a cache-sized block at a time (``mathlib.blocks.BLOCK`` inputs: 2-3x faster
    per lane than whole 2^22-input chunks; the bits do not depend on it)."""
    from mathlib.blocks import BLOCK
    return np.concatenate([fn(x[i:i + BLOCK]) for i in range(0, x.size, BLOCK)])


def run_chunk(spec, task, start, stop) -> dict:
    x = inputs(task, start, stop)
    name, variant = task["function"], task["variant"]
    if task["sweep"] == "reduced":
        y = _blocked(lambda b: M.evaluate_reduced(name, variant, b), x)
    else:
        y = _blocked(lambda b: M.evaluate(name, variant, (b,)), x)
    f = _blocked(lambda b: M.reference(name, (b,)), x)
    e = M.errors(y, f)
    ulp = e["ulp"]
    fin = np.isfinite(ulp)
    i = int(np.argmax(ulp))
    hist = np.bincount(np.where(fin, np.searchsorted(HIST_UPPER, ulp, side="left"),
                                len(HIST_UPPER) + 1), minlength=len(HIST_LABELS))
    k = min(spec["worst"], x.size)
    order = np.lexsort((np.arange(x.size), -ulp, -e["ulp_f64"]))[:k]
    worst = [_entry(start + int(j), x[j], y[j], ulp[j], e["ulp_f64"][j]) for j in order]
    bad = ulp > spec["max_ulp"] if spec["max_ulp"] is not None else np.zeros(x.size, bool)
    if spec.get("faithful"):
        bad |= ~e["faithful"]
    over = np.flatnonzero(bad)
    failures = [_entry(start + int(j), x[j], y[j], ulp[j], e["ulp_f64"][j], f[j])
                for j in over[:spec["max_failures"]]]
    return {"cases": int(x.size), "mismatches": int(over.size), "failures": failures,
            "ulp_sum": float(ulp[fin].sum()), "ulp_inf": bool((~fin).any()),
            "max_ulp": _num(float(ulp[i])), "argmax": [float(x[i])],
            "max_ulp_f64": float(e["ulp_f64"].max()), "max_rel": float(e["rel"].max()),
            "not_faithful": int((~e["faithful"]).sum()), "histogram": hist.tolist(),
            "worst": worst}


def _entry(case, x, y, ulp, ulp_f64, f=None):
    d = {"case": case, "x": float(x), "bits": f"0x{int(np.float32(x).view(np.uint32)):08x}",
         "y": _num(float(y)) if not np.isnan(y) else "nan", "ulp": _num(float(ulp)),
         "ulp_f64": float(ulp_f64)}
    if f is not None:
        d["reference"] = _num(float(f)) if not np.isnan(f) else "nan"
    return d


def merge_task(spec, task, results) -> dict:
    """The task's row (the fields of ``reports.precision``'s rows and the extras above)."""
    n, total, max_ulp, arg = 0, 0.0, 0.0, None
    for r in results:                                   # chunk order
        n += r["cases"]
        total += r["ulp_sum"] + (math.inf if r["ulp_inf"] else 0.0)
        if float(r["max_ulp"]) > max_ulp or arg is None:
            max_ulp, arg = float(r["max_ulp"]), r["argmax"]
    max_rel = max(r["max_rel"] for r in results)
    bits = M.rel_bits(max_rel)
    hist = np.sum([r["histogram"] for r in results], axis=0).tolist()
    worst = sorted((w for r in results for w in r["worst"]),
                   key=lambda w: (-w["ulp_f64"], -float(w["ulp"]), w["case"]))[:spec["worst"]]
    mean = total / max(n, 1)
    return {"name": task["function"], "variant": task["variant"], "sweep": task["sweep"],
            "method": "exhaustive", "domain": task["domain"], "inputs": n,
            "max_ulp": _num(max_ulp), "mean_ulp": _num(mean),
            "max_ulp_f64": max(r["max_ulp_f64"] for r in results), "max_rel": max_rel,
            "rel_bits": bits, "argmax": arg,
            "not_faithful": sum(r["not_faithful"] for r in results),
            "histogram": {lab: c for lab, c in zip(HIST_LABELS, hist) if c},
            "worst": worst, "max_ulp_allowed": spec["max_ulp"],
            "faithful_required": spec.get("faithful", False)}

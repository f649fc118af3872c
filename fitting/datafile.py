"""The data file mathlib/polynomials.json: entry layout, encoding, writing, loading.

Layout: {"format": ..., "forms": {name: formula}, "functions": {name: {"exact": entry,
"fast": entry}}, "notes": [...]}.  An entry:
  name, variant          e.g. "sin", "exact"
  domain                 {"lo", "hi"}: float.hex of the binary32 ends (inclusive) of the
                         kernel argument u; "lo_bits", "hi_bits" their bit patterns;
                         "symmetric": true when measured on [0, hi] and mirrored
  shift                  float.hex; the kernel first computes x = u - shift if nonzero
  form, formula          evaluation form (forms.py / kernels.py give the op order)
  terms                  number of stored coefficients n; degree = degree in x of y
  coefficients           [{"bits": "0x3e2aaaab", "hex": float.hex(value)}], c[0] first
  error                  measured binary32 error: max_ulp, mean_ulp, argmax_u (float.hex),
                         max_rel, rel_bits (= -log2 max_rel), inputs_measured,
                         inputs_covered (x2 when mirrored), method ("exhaustive"/"sample")
  exact only: fit {minimax_rel_f64, rounded_rel_f64} and search (the candidates tried)
  fast only:  hermite_f64 (float.hex of the coefficients before rounding)
Everything is written with sorted keys and fixed formatting, so regeneration is
byte-identical.
"""
import json
from pathlib import Path

import numpy as np

from .forms import FORMS
from fixedfloat.reference.series import log2 as ref_log2

PATH = Path(__file__).resolve().parent.parent / "mathlib" / "polynomials.json"
F32 = np.float32


def sig(v, digits=6):
    """float rounded to `digits` significant digits (stable text in the file)."""
    return float(f"{float(v):.{digits}g}")


def degree(form, n):
    inner = 2 * (n - 1) if form in ("odd", "oddc", "even", "even1", "cosw") else n - 1
    extra = {"poly": 0, "one": 1, "xp": 1, "x_xp": 1, "x_x2p": 2, "odd": 3, "oddc": 1,
             "even": 0, "even1": 2, "cosw": 4, "x15_xp": 1}[form]
    return inner + extra


def make_entry(spec, variant, form, coef32):
    coef32 = np.asarray(coef32, dtype=F32)
    bits = coef32.view(np.uint32)
    return {
        "name": spec.name,
        "variant": variant,
        "domain": {"lo": float.hex(float(spec.lo)), "hi": float.hex(float(spec.hi)),
                   "lo_bits": "0x%08x" % int(np.array(spec.lo, F32).view(np.uint32)),
                   "hi_bits": "0x%08x" % int(np.array(spec.hi, F32).view(np.uint32)),
                   "symmetric": bool(spec.symmetric)},
        "shift": float.hex(float(spec.shift)),
        "form": form,
        "formula": FORMS[form].formula,
        "terms": int(len(coef32)),
        "degree": degree(form, len(coef32)),
        "coefficients": [{"bits": "0x%08x" % int(b), "hex": float.hex(float(c))}
                         for b, c in zip(bits, coef32)],
    }


def error_record(st, method, mirrored):
    m, arg, total, rel, n = st
    u = float(np.array(arg, dtype=np.uint32).view(F32))
    return {"max_ulp": sig(m), "mean_ulp": sig(total / n), "argmax_u": float.hex(u),
            "max_rel": sig(rel), "rel_bits": sig(-ref_log2(rel), 4) if rel > 0 else None,
            "inputs_measured": int(n), "inputs_covered": int(2 * n if mirrored else n),
            "method": method}


def dumps(doc):
    return json.dumps(doc, sort_keys=True, indent=1) + "\n"


def load(path=PATH):
    with open(path) as fh:
        return json.load(fh)


def entry(doc, name, variant):
    return doc["functions"][name][variant]

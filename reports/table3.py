"""Table 3: exact and fast math functions on the 128x64 SIMD array, beside the paper.

Each entry is ``fixedfloat.count_cycles`` over one call of ``mathlib.FUNCTIONS[name]`` on a
binary32 array of 128x64 lanes (every lane of the array at once; the cycles do not depend on
the data, so any in-domain values do), converted to microseconds at ``fixedfloat.CLOCK_HZ``.
Nothing here is tuned: the cycles come from the micro-op cost table through the fixedfloat
ops the functions are made of.  The paper's values are ``reports.paper.TABLE3_US``; pow and
sqrt are not in the paper's table (their ``paper_us`` is null).

Each row also carries the cycles by operation (``by_op``) and the share spent in binary32
``+ - * /`` (the rest: conversions, ldexp/frexp, compares, selects, fixed-point ops).

Summary: how many entries are within 30% of the paper (|ours/paper - 1| <= 0.30) and the
median of ours/paper (the targets: all within 30%, median within 10%).
"""
from __future__ import annotations

import numpy as np

import fixedfloat as ff

from .paper import TABLE3_US, paper_cells

LANES = (128, 64)
VARIANTS = ("exact", "fast")
TOLERANCE = 0.30
MEDIAN_TOLERANCE = 0.10

#: one in-domain argument range per function (values are irrelevant to the cycles)
_ARGS = {"asin": (-0.9, 0.9), "acos": (-0.9, 0.9), "log": (0.1, 10.0), "log2": (0.1, 10.0),
         "sqrt": (0.1, 10.0), "pow": (0.1, 10.0)}


def _operands(name: str):
    lo, hi = _ARGS.get(name, (-3.0, 3.0))
    n = LANES[0] * LANES[1]
    x = ff.Float.from_float(np.linspace(lo, hi, n).reshape(LANES).astype(np.float32))
    if name in ("atan2", "pow"):
        y = ff.Float.from_float(np.linspace(-2.0, 2.0, n).reshape(LANES).astype(np.float32))
        return (y, x) if name == "atan2" else (x, y)
    return (x,)


def _count(name: str, variant: str):
    import mathlib
    args = _operands(name)
    with ff.count_cycles() as c:
        mathlib.FUNCTIONS[name](*args, variant=variant)
    return c


def cycles(name: str, variant: str) -> int:
    """Cycles of one call of ``name``/``variant`` on the whole 128x64 array."""
    return _count(name, variant).cycles


#: the binary32 arithmetic ops (their share of a function's cycles is shown per row)
ARITH = ("float.add", "float.sub", "float.mul", "float.div")


def _names() -> list:
    import mathlib
    paper = [n for n in TABLE3_US if n in mathlib.FUNCTIONS]
    return paper + sorted(n for n in mathlib.FUNCTIONS if n not in TABLE3_US)


def rows() -> list:
    out = []
    for name in _names():
        for i, variant in enumerate(VARIANTS):
            c = _count(name, variant)
            cyc = c.cycles
            us = ff.cycles_to_us(cyc)
            paper = TABLE3_US[name][i] if name in TABLE3_US else None
            by_op = {k: int(v) for k, v in sorted(c.by_op.items())}
            out.append({"function": name, "variant": variant, "cycles": cyc, "us": us,
                        "paper_us": paper, "ratio": (us / paper) if paper else None,
                        "by_op": by_op,
                        "arith_share": sum(by_op.get(k, 0) for k in ARITH) / cyc})
    return out


def summary(rs: list) -> dict:
    ratios = [r["ratio"] for r in rs if r["ratio"] is not None]
    within = sum(abs(q - 1) <= TOLERANCE for q in ratios)
    median = float(np.median(ratios)) if ratios else None
    fast_exact = {}
    for r in rs:
        if r["variant"] == "fast":
            exact = next(e for e in rs if e["function"] == r["function"] and e["variant"] == "exact")
            fast_exact[r["function"]] = r["cycles"] / exact["cycles"]
    return {"compared": len(ratios), "within_30pct": within, "median_ratio": median,
            "all_within_30pct": within == len(ratios),
            "median_within_10pct": median is not None and abs(median - 1) <= MEDIAN_TOLERANCE,
            "fast_over_exact": fast_exact}


def report() -> dict:
    rs = rows()
    return {"clock_hz": ff.CLOCK_HZ, "lanes": list(LANES), "rows": rs, "summary": summary(rs)}


def markdown(data: dict) -> str:
    s = data["summary"]
    lines = [
        "# Table 3: floating-point math functions on the 128x64 SIMD array",
        "",
        f"Clock {data['clock_hz'] / 1e6:g} MHz (assumed). Cycles from `fixedfloat.count_cycles` "
        "over one call on a 128x64-lane binary32 array; every entry is a prediction of the "
        "micro-op cost table (nothing tuned to this table).",
        "",
        "| function | variant | our cycles | our us | paper us | ours / paper | float +-*/ share |",
        "|---|---|---:|---:|---:|---:|---:|",
    ]
    for r in data["rows"]:
        paper, ratio = paper_cells(r)
        lines.append(f"| {r['function']} | {r['variant']} | {r['cycles']} | {r['us']:.2f} | "
                     f"{paper} | {ratio} | {r['arith_share']:.0%} |")
    med = f"{s['median_ratio']:.2f}" if s["median_ratio"] is not None else "-"
    lines += [
        "",
        f"Within 30% of the paper: {s['within_30pct']} of {s['compared']} entries "
        f"(target: all). Median ours/paper: {med} (target: within 10% of 1).",
        "",
        "Fast / exact cycles: " + ", ".join(f"{k} {v:.2f}" for k, v in s["fast_over_exact"].items())
        + " (the paper's fast/exact ratios are 0.37-0.74).",
    ]
    return "\n".join(lines) + "\n"

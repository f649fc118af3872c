"""mathlib on the fast engine beside numpy float32, per lane, measured in the same run.

Every function of ``mathlib.FUNCTIONS`` (exact and fast variants) at 1e6 lanes, and at
2^16 lanes (a cache-sized block: what the exhaustive precision sweeps evaluate at a time),
against numpy's float32 function on the same binary32 arguments (np.sin, np.arctan2,
np.power, ...).  Arguments: uniform over a typical range of each function (the cost does not
depend on the data: every path runs on every lane).  Each row: ns per lane, ours and numpy's
(best of repeats, ``timing.best_us``), and the ratio (target: at most 100x at 1e6 lanes).
The machine's load average at the start and the end is recorded with the rows (a loaded
machine slows both sides, but not equally).  ``python -m benchmarks bench_math``.
"""

from __future__ import annotations

import os

import numpy as np

import fixedfloat as ff

from .timing import best_us

NUMPY = {"sin": np.sin, "cos": np.cos, "tan": np.tan, "asin": np.arcsin, "acos": np.arccos,
         "atan": np.arctan, "atan2": np.arctan2, "exp": np.exp, "exp2": np.exp2,
         "log": np.log, "log2": np.log2, "pow": np.power, "sqrt": np.sqrt}
RANGES = {"sin": (-10, 10), "cos": (-10, 10), "tan": (-10, 10), "asin": (-1, 1),
          "acos": (-1, 1), "atan": (-10, 10), "atan2": (-10, 10), "exp": (-80, 80),
          "exp2": (-120, 120), "log": (1e-3, 1e3), "log2": (1e-3, 1e3), "pow": (0.1, 10),
          "sqrt": (0, 100)}
LANES = (1_000_000, 1 << 16)
TARGET_RATIO = 100


def _args(name, lanes, rng):
    lo, hi = RANGES[name]
    x = rng.uniform(lo, hi, lanes).astype(np.float32)
    if name == "atan2":
        return (rng.uniform(-10, 10, lanes).astype(np.float32), x)
    if name == "pow":
        return (x, rng.uniform(-4, 4, lanes).astype(np.float32))
    return (x,)


def run(names=None) -> dict:
    import mathlib
    rng = np.random.default_rng(2026)
    load_start = os.getloadavg()
    rows = []
    for name in names or sorted(mathlib.FUNCTIONS):
        if name not in NUMPY:
            continue
        for lanes in LANES:
            args = _args(name, lanes, rng)
            fargs = tuple(ff.Float.from_float(a) for a in args)
            with np.errstate(all="ignore"):
                np_us = best_us(lambda: NUMPY[name](*args), repeat=5)
            for variant in ("exact", "fast"):
                with ff.engine("fast"):
                    us = best_us(lambda: mathlib.FUNCTIONS[name](*fargs, variant=variant),
                                 repeat=3, number=1)
                rows.append({"function": name, "variant": variant, "lanes": lanes,
                             "ns_per_lane": round(us * 1e3 / lanes, 2),
                             "numpy_float32_ns_per_lane": round(np_us * 1e3 / lanes, 3),
                             "ratio_to_numpy": round(us / np_us, 1)})
    over = sorted({r["function"] for r in rows
                   if r["lanes"] == LANES[0] and r["ratio_to_numpy"] > TARGET_RATIO})
    return {"benchmark": "mathlib (fast engine) vs numpy float32, ns per lane",
            "target": f"at most {TARGET_RATIO}x numpy float32 at {LANES[0]} lanes",
            "over_target": over,
            "timings": {"load_average_start": [round(v, 2) for v in load_start],
                        "load_average_end": [round(v, 2) for v in os.getloadavg()]},
            "rows": rows}

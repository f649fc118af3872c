"""Fixed-point add and mul at 16 and 32 bits, both engines, beside numpy int64.

Lane counts: 8192 (one 128x64 region) and 1e6.  The microcode engine runs at
8192 lanes only (at 1e6 it is a byte-plane program over a million lanes and
measures nothing new).  Each row gives our time, numpy's time for the same
word operation on int64 measured in the same run, and their ratio.
"""

from __future__ import annotations

import numpy as np

import fixedfloat as ff
from fixedfloat import Fixed, FixedFormat

from .timing import best_us


def run() -> dict:
    rng = np.random.default_rng(1998)
    rows = []
    for bits in (16, 32):
        f = FixedFormat(bits, 0)
        for lanes in (8192, 1_000_000):
            a = Fixed.from_raw(rng.integers(f.min_raw, f.max_raw + 1, lanes), f)
            b = Fixed.from_raw(rng.integers(f.min_raw, f.max_raw + 1, lanes), f)
            ra, rb = a.raw, b.raw
            cases = {
                "add": (lambda: ff.add(a, b, out=f), lambda: ra + rb),
                "mul": (lambda: ff.mul(a, b), lambda: ra * rb),
            }
            for op, (ours, ref) in cases.items():
                numpy_us = best_us(ref)
                engines = ("fast", "microcode") if lanes <= 8192 else ("fast",)
                for eng in engines:
                    with ff.engine(eng):
                        us = best_us(ours, repeat=5 if eng == "fast" else 3)
                    rows.append({"op": op, "bits": bits, "lanes": lanes, "engine": eng,
                                 "us": round(us, 2), "numpy_int64_us": round(numpy_us, 2),
                                 "ratio_to_numpy": round(us / numpy_us, 2)})
    return {"benchmark": "fixed", "rows": rows}

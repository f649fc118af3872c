"""binary32 add, mul, div, sqrt (nearest-even): both engines beside numpy
float32 and apytypes' APyFloatArray, all measured in the same run.

Lane counts: 8192 (one 128x64 region) and 1e6.  The microcode engine runs at
8192 lanes only.  Operands: random binary32 values in [0.5, 1.5) (normal
numbers; the fast path's speed does not depend on the data).  Each row: our
time per call (best of repeats, ``timing.best_us``), numpy float32's time for
the same ufunc, apytypes' time (``APyFloatArray`` with exp_bits=8,
man_bits=23, default quantisation = nearest-even; it has no sqrt), and the
ratios.  ``python -m benchmarks bench_float`` prints and saves the JSON.
"""

from __future__ import annotations

import numpy as np

import fixedfloat as ff
from fixedfloat import FLOAT32, Float

from .timing import best_us

OPS = {"add": lambda x, y: x + y, "mul": lambda x, y: x * y,
       "div": lambda x, y: x / y, "sqrt": lambda x, y: ff.sqrt(x)}
NP = {"add": np.add, "mul": np.multiply, "div": np.divide, "sqrt": lambda x, y: np.sqrt(x)}
APY = {"add": lambda x, y: x + y, "mul": lambda x, y: x * y, "div": lambda x, y: x / y}


def _apytypes():
    try:
        import apytypes
    except ImportError:
        return None
    return apytypes


def run() -> dict:
    rng = np.random.default_rng(1998)
    apy = _apytypes()
    rows = []
    for lanes in (8192, 1_000_000):
        x = (rng.random(lanes, dtype=np.float32) + np.float32(0.5)).astype(np.float32)
        y = (rng.random(lanes, dtype=np.float32) + np.float32(0.5)).astype(np.float32)
        fx, fy = Float.from_float(x, FLOAT32), Float.from_float(y, FLOAT32)
        if apy is not None:
            ax = apy.APyFloatArray.from_float(x.astype(np.float64), exp_bits=8, man_bits=23)
            ay = apy.APyFloatArray.from_float(y.astype(np.float64), exp_bits=8, man_bits=23)
        for op, fn in OPS.items():
            numpy_us = best_us(lambda: NP[op](x, y))
            apy_us = None
            if apy is not None and op in APY:
                apy_us = best_us(lambda: APY[op](ax, ay), repeat=5)
            for eng in ("fast", "microcode") if lanes <= 8192 else ("fast",):
                with ff.engine(eng):
                    us = best_us(lambda: fn(fx, fy), repeat=7 if eng == "fast" else 3)
                row = {"op": op, "lanes": lanes, "engine": eng, "us": round(us, 2),
                       "numpy_float32_us": round(numpy_us, 2),
                       "ratio_to_numpy": round(us / numpy_us, 2)}
                if apy_us is not None:
                    row["apytypes_us"] = round(apy_us, 2)
                    row["apytypes_over_ours"] = round(apy_us / us, 2)
                rows.append(row)
    return {"benchmark": "binary32 half_even add/mul/div/sqrt; binary32 <-> fixed conversions",
            "conversion_rows": conversion_rows(),
            "apytypes": (f"apytypes {apy.__version__}" if apy is not None
                         else "not installed (pip install apytypes, the 'bench' extra)"),
            "rows": rows}


def conversion_rows() -> list:
    """Float <-> Fixed conversions, ldexp, frexp on the fast engine beside
    numpy float32 ``x + y`` and ``np.floor(x * 2**16).astype(np.int32)`` (the
    numpy form of a binary32 -> fixed<32,16> floor), all timed in this run.
    At 8192 lanes the exact int64 path (the fast engine's code before the
    native path; now its fallback for the lanes the native arithmetic cannot
    do) is timed as well.  Operands: binary32 in (-1000, 1000)."""
    from fixedfloat import FixedFormat, float_convert as fc

    rng = np.random.default_rng(1998)
    f16 = FixedFormat(32, 16)
    rows = []
    for lanes in (8192, 1_000_000):
        x = ((rng.random(lanes, dtype=np.float32) - np.float32(0.5)) * np.float32(2000)).astype(np.float32)
        y = rng.random(lanes, dtype=np.float32)
        k = rng.integers(-20, 20, lanes)
        fx = Float.from_float(x, FLOAT32)
        q = fx.to_fixed(f16)
        add_us = best_us(lambda: x + y)
        floor_us = best_us(lambda: np.floor(x * np.float32(2 ** 16)).astype(np.int32))
        b, r = fx.bits, q.raw
        cases = {
            "to_fixed binary32->fixed<32,16> down wrap":
                (lambda: fx.to_fixed(f16, "down"),
                 lambda: fc._int_to_fixed(b, FLOAT32, f16, "down", "wrap", False)),
            "to_fixed binary32->fixed<32,16> half_even saturate":
                (lambda: fx.to_fixed(f16, "half_even", "saturate"),
                 lambda: fc._int_to_fixed(b, FLOAT32, f16, "half_even", "saturate", False)),
            "from_fixed fixed<32,16>->binary32 half_even":
                (lambda: Float.from_fixed(q, FLOAT32),
                 lambda: fc._int_from_fixed(r, f16, FLOAT32, "half_even", False)),
            "ldexp binary32 half_even": (lambda: ff.ldexp(fx, k), None),
            "frexp binary32": (lambda: ff.frexp(fx), None),
        }
        with ff.engine("fast"):
            for name, (fn, int_fn) in cases.items():
                us = best_us(fn)
                row = {"op": name, "lanes": lanes, "engine": "fast", "us": round(us, 2),
                       "numpy_float32_add_us": round(add_us, 2),
                       "numpy_floor_to_int32_us": round(floor_us, 2),
                       "ratio_to_numpy_add": round(us / add_us, 2),
                       "ratio_to_numpy_floor_to_int32": round(us / floor_us, 2)}
                if int_fn is not None and lanes <= 8192:
                    row["int64_path_us"] = round(best_us(int_fn, repeat=3), 2)
                rows.append(row)
    return rows


if __name__ == "__main__":
    import json
    print(json.dumps(run(), indent=1))

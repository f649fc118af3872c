"""Benchmark: binary32 add/mul/div/sqrt, fast and microcode engines vs numpy float32.

``run() -> dict`` (JSON-able, seconds per op); ``python -m benchmarks.bench_float``
prints JSON.  Microcode runs at 8192 lanes only.
"""
import json
import time

import numpy as np

from fixedfloat.engine import engine
from fixedfloat.float_format import FLOAT32
from fixedfloat.floating import Float, fsqrt

OPS = {"add": lambda x, y: x + y, "mul": lambda x, y: x * y,
       "div": lambda x, y: x / y, "sqrt": lambda x, y: fsqrt(x)}
NP = {"add": np.add, "mul": np.multiply, "div": np.divide, "sqrt": lambda x, y: np.sqrt(x)}


def _time(fn, reps):
    fn()
    t = time.perf_counter()
    for _ in range(reps):
        fn()
    return (time.perf_counter() - t) / reps


def run() -> dict:
    rng = np.random.default_rng(0)
    out = {}
    for n in (8192, 10 ** 6):
        x = rng.random(n, dtype=np.float32) + 0.5
        y = rng.random(n, dtype=np.float32) + 0.5
        fx, fy = Float.from_float(x, FLOAT32), Float.from_float(y, FLOAT32)
        for name, op in OPS.items():
            row = {"numpy_float32": _time(lambda: NP[name](x, y), 20)}
            with engine("fast"):
                row["fast"] = _time(lambda: op(fx, fy), 10)
            if n == 8192:
                with engine("microcode"):
                    row["microcode"] = _time(lambda: op(fx, fy), 3)
            row["fast_over_numpy"] = row["fast"] / row["numpy_float32"]
            out[f"{name}@{n}"] = row
    try:
        import apytypes  # noqa: F401
        out["apytypes"] = "importable (not timed in this version)"
    except ImportError:
        out["apytypes"] = "not installed"
    return out


if __name__ == "__main__":
    print(json.dumps(run(), indent=1))

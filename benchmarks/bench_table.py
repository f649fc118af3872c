"""Issue 15's speed table, measured in one run: every Float operation in four
formats, two rounding modes, with and without flush-to-zero, beside APyTypes
and numpy float32; Fixed add/mul/div beside numpy int64; the microcode
engine's binary32 add and ``fixed<16,8>`` add at 8192 lanes.

Everything this module returns is wall clock, so all of it sits under the
top-level ``"timings"`` key (``ns_per_lane`` / ``us`` fields); the targets it
checks are stated beside each row (``target``, ``meets``).  Timings are best
of a few runs (``timing.best_us``); on a shared machine they vary by 2x or
more between runs.

* Float rows (fast engine, 1e6 lanes): add, sub, mul, div, sqrt, lt, eq,
  to_fixed (-> fixed<32,16>, the op's mode, wrap), from_fixed (fixed<32,16>
  ->), to_format (binary16/bfloat16 -> binary32, binary32 -> binary16,
  binary64 -> binary32), for binary16, bfloat16, binary32, binary64, modes
  "half_even" and "zero", ftz off/on.  APyTypes (the optional ``bench`` extra;
  a note says so when it is missing) runs the same format and quantisation
  (TIES_EVEN / TO_ZERO; it has no flush-to-zero, so its row is the same for
  both; no sqrt, and no float -> fixed conversion is timed for it).  numpy
  float32 runs the float32 form of the op (a conversion to fixed: multiply by
  2**16 and cast to int32; from fixed: int32 -> float32 and a multiply; between
  formats: float32 -> float16 for a narrowing, float16 -> float32 for binary16
  and bfloat16 -> binary32).
  Targets: at least as fast as APyTypes, and within 10x numpy float32 where
  the format has at most 24 significand bits.
* Fixed rows (fast engine, 1e6 lanes): add, mul, div of fixed<16,8>,
  fixed<48,16>, fixed<64,32> into their own format, beside numpy int64's
  ``+``, ``*``, ``//``.  Target: within 3x numpy int64 (mul of 64 bits: its
  exact product needs 128 bits, numpy's wraps at 64; shown, not judged).
* Microcode rows (8192 lanes): binary32 add nearest-even (target 500 us) and
  fixed<16,8> add (target 25 us).
"""

from __future__ import annotations

import numpy as np

import fixedfloat as ff
from fixedfloat import BFLOAT16, FLOAT16, FLOAT32, FLOAT64, Fixed, FixedFormat, Float

from .timing import best_us

LANES = 1_000_000
FORMATS = {"binary16": FLOAT16, "bfloat16": BFLOAT16, "binary32": FLOAT32, "binary64": FLOAT64}
MODES = ("half_even", "zero")
FIX32 = FixedFormat(32, 16)
CONVERT_TO = {"binary16": FLOAT32, "bfloat16": FLOAT32, "binary32": FLOAT16, "binary64": FLOAT32}
APY_MODE = {"half_even": "TIES_EVEN", "zero": "TO_ZERO"}


def _apytypes():
    try:
        import apytypes
    except ImportError:
        return None
    return apytypes


def _ns(us: float, lanes: int) -> float:
    return round(us * 1e3 / lanes, 3)


def _operands(rng, fmt, lanes):
    """Finite normal operands of ``fmt`` in [0.5, 4) (positive, so sqrt is defined)."""
    x = rng.random(lanes) * 3.5 + 0.5
    y = rng.random(lanes) * 3.5 + 0.5
    with ff.rounding("half_even"):
        return x, y, Float.from_float(x, fmt), Float.from_float(y, fmt)


def _ours(fx, fy, fq, name, fmt_name):
    return {
        "add": lambda: fx + fy, "sub": lambda: fx - fy, "mul": lambda: fx * fy,
        "div": lambda: fx / fy, "sqrt": lambda: ff.sqrt(fx),
        "lt": lambda: fx < fy, "eq": lambda: fx == fy,
        "to_fixed": lambda: fx.to_fixed(FIX32, ff.current_rounding()),
        "from_fixed": lambda: Float.from_fixed(fq, fx.fmt),
        "to_format": lambda: fx.to_format(CONVERT_TO[fmt_name]),
    }[name]


def _numpy32(x32, y32, q32, name):
    s = np.float32(2 ** 16)
    x16 = x32.astype(np.float16)
    return {
        "add": lambda: x32 + y32, "sub": lambda: x32 - y32, "mul": lambda: x32 * y32,
        "div": lambda: x32 / y32, "sqrt": lambda: np.sqrt(x32),
        "lt": lambda: x32 < y32, "eq": lambda: x32 == y32,
        "to_fixed": lambda: (x32 * s).astype(np.int32),
        "from_fixed": lambda: q32.astype(np.float32) * np.float32(2.0 ** -16),
        "to_format": lambda: x32.astype(np.float16),          # narrowing
        "to_format_widen": lambda: x16.astype(np.float32),
    }[name]


def _apy_fn(apy, ax, ay, name, fmt_name):
    tgt = CONVERT_TO[fmt_name]
    return {
        "add": lambda: ax + ay, "sub": lambda: ax - ay, "mul": lambda: ax * ay,
        "div": lambda: ax / ay, "lt": lambda: ax < ay, "eq": lambda: ax == ay,
        "to_format": lambda: ax.cast(exp_bits=tgt.exp_bits, man_bits=tgt.man_bits),
    }.get(name)


OPS = ("add", "sub", "mul", "div", "sqrt", "lt", "eq", "to_fixed", "from_fixed", "to_format")


def float_rows(lanes: int = LANES, repeat: int = 3) -> tuple[list, str]:
    rng = np.random.default_rng(1998)
    apy = _apytypes()
    note = (f"apytypes {apy.__version__}" if apy is not None
            else "apytypes not installed (pip install -e '.[bench]'): its column is skipped")
    rows = []
    x32 = (rng.random(lanes) * 3.5 + 0.5).astype(np.float32)
    y32 = (rng.random(lanes) * 3.5 + 0.5).astype(np.float32)
    q32 = (x32 * np.float32(2 ** 16)).astype(np.int32)
    np_ns = {name: _ns(best_us(_numpy32(x32, y32, q32, name), repeat=5, number=1), lanes)
             for name in OPS + ("to_format_widen",)}
    for fmt_name, fmt in FORMATS.items():
        x, y, fx, fy = _operands(rng, fmt, lanes)
        fq = Fixed.from_raw(np.round(x * 2 ** 16).astype(np.int64), FIX32)
        if apy is not None:
            ax = apy.APyFloatArray.from_float(fx.to_numpy().astype(np.float64),
                                              exp_bits=fmt.exp_bits, man_bits=fmt.man_bits)
            ay = apy.APyFloatArray.from_float(fy.to_numpy().astype(np.float64),
                                              exp_bits=fmt.exp_bits, man_bits=fmt.man_bits)
        for mode in MODES:
            apy_ns = {}
            if apy is not None:
                qm = getattr(apy.QuantizationMode, APY_MODE[mode])
                with apy.APyFloatQuantizationContext(qm):
                    for name in OPS:
                        fn = _apy_fn(apy, ax, ay, name, fmt_name)
                        if fn is not None:
                            apy_ns[name] = _ns(best_us(fn, repeat=repeat, number=1), lanes)
            for ftz in (False, True):
                for name in OPS:
                    with ff.engine("fast"), ff.rounding(mode), ff.flush_to_zero(ftz), \
                            np.errstate(all="ignore"):
                        ns = _ns(best_us(_ours(fx, fy, fq, name, fmt_name),
                                         repeat=repeat, number=1), lanes)
                    ref = np_ns["to_format_widen" if name == "to_format" and
                                CONVERT_TO[fmt_name] == FLOAT32 and fmt.precision < 24 else name]
                    row = {"op": name, "format": fmt_name, "mode": mode, "ftz": ftz,
                           "lanes": lanes, "ours_ns_per_lane": ns,
                           "numpy_float32_ns_per_lane": ref,
                           "ratio_to_numpy_float32": round(ns / ref, 1)}
                    checks = []
                    if name in apy_ns:
                        row["apytypes_ns_per_lane"] = apy_ns[name]
                        row["ratio_to_apytypes"] = round(ns / apy_ns[name], 2)
                        checks.append(ns <= apy_ns[name])
                    if fmt.precision <= 24:
                        checks.append(ns <= 10 * ref)
                    row["target"] = ("<= apytypes" if name in apy_ns else "") + \
                        (" and <= 10x numpy float32" if fmt.precision <= 24 else "")
                    row["meets"] = all(checks) if checks else None
                    rows.append(row)
    return rows, note


def fixed_rows(lanes: int = LANES) -> list:
    rng = np.random.default_rng(1998)
    rows = []
    for size, exp in ((16, 8), (48, 16), (64, 32)):
        f = FixedFormat(size, exp)
        lo, hi = max(f.min_raw, -(1 << 62)), min(f.max_raw, (1 << 62) - 1)
        ra = rng.integers(lo, hi + 1, lanes)
        rb = rng.integers(lo, hi + 1, lanes)
        rb[rb == 0] = 1
        a, b = Fixed.from_raw(ra, f), Fixed.from_raw(rb, f)
        cases = {"add": (lambda: ff.add(a, b, out=f), lambda: ra + rb),
                 "mul": (lambda: ff.mul(a, b, out=f), lambda: ra * rb),
                 "div": (lambda: ff.div(a, b, out=f), lambda: ra // rb)}
        for op, (ours, ref) in cases.items():
            with ff.engine("fast"), np.errstate(all="ignore"):
                us = best_us(ours, repeat=5, number=1)
                ref_us = best_us(ref, repeat=5, number=1)
            judged = not (op == "mul" and size == 64)
            ratio = us / ref_us
            rows.append({"op": op, "format": f"fixed<{size},{exp}>", "lanes": lanes,
                         "ours_ns_per_lane": _ns(us, lanes),
                         "numpy_int64_ns_per_lane": _ns(ref_us, lanes),
                         "ratio_to_numpy_int64": round(ratio, 2),
                         "target": "<= 3x numpy int64" if judged else
                         "none (the exact product needs 128 bits)",
                         "meets": ratio <= 3 if judged else None})
    return rows


def microcode_rows(lanes: int = 8192) -> list:
    rng = np.random.default_rng(1998)
    x = (rng.random(lanes) + 0.5).astype(np.float32)
    y = (rng.random(lanes) - 0.5).astype(np.float32)
    fx, fy = Float.from_float(x, FLOAT32), Float.from_float(y, FLOAT32)
    f = FixedFormat(16, 8)
    a = Fixed.from_raw(rng.integers(f.min_raw, f.max_raw + 1, lanes), f)
    b = Fixed.from_raw(rng.integers(f.min_raw, f.max_raw + 1, lanes), f)
    rows = []
    with ff.engine("microcode"), ff.rounding("half_even"):
        for name, fn, target, rep in (("binary32 add half_even", lambda: fx + fy, 500.0, 60),
                                      ("fixed<16,8> add", lambda: ff.add(a, b, out=f), 25.0, 600)):
            us = best_us(fn, repeat=rep, number=1)
            rows.append({"op": name, "engine": "microcode", "lanes": lanes, "us": round(us, 1),
                         "ns_per_lane": _ns(us, lanes), "target_us": target,
                         "meets": us <= target})
    return rows


def run() -> dict:
    frows, note = float_rows()
    return {"benchmark": "issue 15 speed table (fast engine at 1e6 lanes; microcode at 8192)",
            "apytypes": note,
            "timings": {"microcode": microcode_rows(), "fixed": fixed_rows(),
                        "float": frows}}


def table(result: dict) -> str:
    """The result as text tables (ns per lane)."""
    t = result["timings"]
    out = ["microcode (8192 lanes): op, us, target us, meets"]
    for r in t["microcode"]:
        out.append(f"  {r['op']:<24} {r['us']:>9.1f} {r['target_us']:>7.1f}  {r['meets']}")
    out.append("fixed (1e6 lanes, ns/lane): op format, ours, numpy int64, ratio, meets")
    for r in t["fixed"]:
        out.append(f"  {r['op']:<4} {r['format']:<14} {r['ours_ns_per_lane']:>8.2f} "
                   f"{r['numpy_int64_ns_per_lane']:>8.2f} {r['ratio_to_numpy_int64']:>7.2f}  {r['meets']}")
    out.append("float (1e6 lanes, ns/lane): op format mode ftz, ours, apytypes, numpy f32, "
               "ours/apy, ours/np, meets")
    for r in t["float"]:
        apy = r.get("apytypes_ns_per_lane")
        ra = r.get("ratio_to_apytypes")
        out.append(f"  {r['op']:<10} {r['format']:<9} {r['mode']:<9} {'ftz' if r['ftz'] else '   '} "
                   f"{r['ours_ns_per_lane']:>9.2f} {apy if apy is not None else '-':>8} "
                   f"{r['numpy_float32_ns_per_lane']:>7.2f} {ra if ra is not None else '-':>7} "
                   f"{r['ratio_to_numpy_float32']:>7.1f}  {r['meets']}")
    return "\n".join(out)


if __name__ == "__main__":
    import json
    res = run()
    print(json.dumps(res, indent=1))
    print(table(res))

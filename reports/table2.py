"""Table 2: fixed- and floating-point operation times on the 128x64 array.

Each of our entries is the cycle count of one operation from the cost table
(``fixedfloat.costs``), converted to microseconds at ``CLOCK_HZ``; a SIMD
operation costs the same for every lane count, so one lane suffices to count.

What "16-bit add" etc. means here (the paper does not say; our reading):

* ``+``    ``unsigned fixed<n,0> + unsigned fixed<n,0>`` into an n-bit result
           (wrapping), as pfman's top-down width pass emits for an n-bit
           destination;
* ``*``    the full product ``fixed<n,0> * fixed<n,0> -> fixed<2n,0>``
           (the seed's rule: sizes add);
* ``/``    ``fixed<n,0> / fixed<n,0> -> fixed<n,0>`` (truncating divider);
* ``sqrt`` ``fixed<n,0> -> fixed<n/2,0>``.

Operands are unsigned; the cycles of the signed versions are shown beside
them (``cycles_signed``): signed division pays for magnitudes and the
quotient's sign, the other operations cost the same or nearly.

float32 rows: binary32, nearest-even, full IEEE (``cycles``: gradual
underflow) and flush-to-zero (``cycles_ftz``, ``ratio_ftz``), both beside the
paper.  Which one the paper timed it does not say (3.1 Types: "32-bit IEEE
single precision format"); its own numbers point to flush-to-zero: its
multiply (2.04 us) is cheaper than its add (3.08 us).  With gradual underflow
a multiply must move its significand both ways with variable shifts (left to
normalise a subnormal operand, right to denormalise a tiny product) -- as
much shifting as an add's alignment and normalisation -- and pay the partial
products on top, so under any cost table where shifts cost the same in both
it is dearer than the add; a flush-to-zero multiply has no variable shift and
is cheaper than the add, as in the paper (the report shows both orderings).
"""

from __future__ import annotations

import numpy as np

import fixedfloat as ff
from fixedfloat import Fixed, FixedFormat

from .paper import TABLE2_US, paper_cells

FIXED_OPS = ("+", "*", "/", "sqrt")


def _fixed_cycles(op: str, bits: int, signed: bool) -> int:
    f = FixedFormat(bits, 0, signed)
    x = Fixed.from_raw(np.array([3]), f)
    y = Fixed.from_raw(np.array([2]), f)
    with ff.count_cycles() as c:
        if op == "+":
            ff.add(x, y, out=f)
        elif op == "*":
            ff.mul(x, y)
        elif op == "/":
            ff.div(x, y)
        else:
            ff.sqrt(x)
    return c.cycles


def _float_rows() -> list[dict]:
    """float32 rows from the floating-point library, when it is present."""
    try:
        from fixedfloat.floating import table2_float_rows
    except ImportError:
        return []
    cyc = table2_float_rows()
    return [{"op": op, "type": "float32", "cycles": cyc[op]["ieee"], "cycles_ftz": cyc[op]["ftz"],
             "us_ftz": ff.cycles_to_us(cyc[op]["ftz"])} for op in FIXED_OPS]


def _noise_rows() -> list[dict]:
    try:
        from mathlib.noise import table2_noise_rows
    except ImportError:
        return []
    return [dict(r) for r in table2_noise_rows()]


def rows() -> list[dict]:
    out = []
    for bits in (16, 32):
        for op in FIXED_OPS:
            cyc = _fixed_cycles(op, bits, False)
            out.append({"op": op, "type": f"fixed{bits}", "cycles": cyc,
                        "cycles_signed": _fixed_cycles(op, bits, True)})
    out += _float_rows() + _noise_rows()
    for r in out:
        r["us"] = ff.cycles_to_us(r["cycles"])
        r["paper_us"] = TABLE2_US.get((r["op"], r["type"]))
        r["ratio"] = (r["us"] / r["paper_us"]) if r["paper_us"] else None
        if "us_ftz" in r:
            r["ratio_ftz"] = (r["us_ftz"] / r["paper_us"]) if r["paper_us"] else None
    return out


def report() -> dict:
    return {"clock_hz": ff.CLOCK_HZ, "calibrated": list(ff.costs.CALIBRATED), "rows": rows()}


def markdown(data: dict) -> str:
    lines = [
        "# Table 2: operation times on the 128x64 SIMD array",
        "",
        f"Clock {data['clock_hz'] / 1e6:g} MHz (assumed). Calibrated cost-table constants: "
        f"{', '.join(data['calibrated'])} (mac on the 16-bit fixed multiply row, sqrt_setup on the "
        "two fixed sqrt rows; see fixedfloat/costs.py); every other "
        "entry is a prediction of the cost table.",
        "",
        "| op | type | our cycles | our us | paper us | ours / paper | signed cycles "
        "| flush-to-zero cycles | ftz / paper |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in data["rows"]:
        paper, ratio = paper_cells(r)
        signed = str(r.get("cycles_signed", "-"))
        ftz = str(r.get("cycles_ftz", "-"))
        ftz_ratio = f"{r['ratio_ftz']:.2f}" if r.get("ratio_ftz") is not None else "-"
        lines.append(f"| {r['op']} | {r['type']} | {r['cycles']} | {r['us']:.2f} | {paper} | "
                     f"{ratio} | {signed} | {ftz} | {ftz_ratio} |")
    for r in data["rows"]:
        if r["op"] == "noise" and "cycles_by_dims" in r:
            dims = ", ".join(f"{d}-D {c}" for d, c in sorted(r["cycles_by_dims"].items()))
            lines += ["", f"noise {r['type']}: the row is one {r['dims']}-D call "
                          f"(the paper does not say which it timed); cycles by dimension: {dims}."]
    lines += ["", "float32: binary32 nearest-even; \"our cycles\" with gradual underflow (full IEEE), "
              "beside it flush-to-zero. The paper's multiply is cheaper than its add, which only "
              "a multiply without variable shifts, i.e. flush-to-zero, reproduces (reasoning in "
              "`reports/table2.py`).",
              "", "Operand conventions: see `reports/table2.py`."]
    return "\n".join(lines) + "\n"

"""reports.table3: rows, units, the paper column, the summary arithmetic, data independence."""
import json

import numpy as np

import fixedfloat as ff
import mathlib
from reports import table3 as T
from reports.paper import TABLE3_US


def test_rows_cover_the_paper_and_units_are_consistent():
    data = T.report()
    json.dumps(data)
    rows = data["rows"]
    seen = {(r["function"], r["variant"]) for r in rows}
    assert {(n, v) for n in TABLE3_US for v in ("exact", "fast")} <= seen
    for r in rows:
        assert r["cycles"] > 0
        assert abs(r["us"] - r["cycles"] / ff.CLOCK_HZ * 1e6) < 1e-9
        assert sum(r["by_op"].values()) == r["cycles"] and 0 <= r["arith_share"] <= 1
        if r["function"] in TABLE3_US:
            assert r["paper_us"] == TABLE3_US[r["function"]][0 if r["variant"] == "exact" else 1]
            assert abs(r["ratio"] - r["us"] / r["paper_us"]) < 1e-12
        else:
            assert r["paper_us"] is None and r["ratio"] is None
    md = T.markdown(data)
    assert "| exp | exact |" in md and "Median ours/paper" in md


def test_cycles_are_one_call_on_the_array_and_do_not_depend_on_data():
    x = ff.Float.from_float(np.full(T.LANES, 0.25, dtype=np.float32))
    with ff.count_cycles() as c:
        mathlib.FUNCTIONS["exp"](x, variant="exact")
    assert T.cycles("exp", "exact") == c.cycles


def test_summary_arithmetic():
    rows = [{"function": "a", "variant": "exact", "cycles": 10, "ratio": 1.2},
            {"function": "a", "variant": "fast", "cycles": 5, "ratio": 0.5},
            {"function": "b", "variant": "exact", "cycles": 8, "ratio": 1.0},
            {"function": "b", "variant": "fast", "cycles": 6, "ratio": None}]
    s = T.summary(rows)
    assert s["compared"] == 3 and s["within_30pct"] == 2 and s["median_ratio"] == 1.0
    assert s["all_within_30pct"] is False and s["median_within_10pct"] is True
    assert s["fast_over_exact"] == {"a": 0.5, "b": 0.75}

"""reports.table2: rows, units, the paper column, the float32 IEEE and flush-to-zero columns."""
import json

import numpy as np

import fixedfloat as ff
from reports import table2 as T
from reports.paper import TABLE2_US


def _float32(rows):
    return {r["op"]: r for r in rows if r["type"] == "float32"}


def test_rows_cover_the_paper_and_units_are_consistent():
    data = T.report()
    json.dumps(data)
    rows = data["rows"]
    assert {(r["op"], r["type"]) for r in rows} == set(TABLE2_US)
    for r in rows:
        assert r["cycles"] > 0
        assert abs(r["us"] - r["cycles"] / ff.CLOCK_HZ * 1e6) < 1e-9
        assert r["paper_us"] == TABLE2_US[(r["op"], r["type"])]
        assert abs(r["ratio"] - r["us"] / r["paper_us"]) < 1e-12
    md = T.markdown(data)
    assert md.count("\n| ") == len(rows) + 1              # header + one line per row
    assert "| * | float32 |" in md and "flush-to-zero" in md


def test_float32_columns_are_the_library_cycles_with_and_without_ftz():
    one = ff.Float.from_float(np.ones(1, np.float32))
    f32 = _float32(T.rows())
    for op, fn in (("+", lambda x: x + x), ("*", lambda x: x * x), ("/", lambda x: x / x),
                   ("sqrt", ff.sqrt)):
        for ftz, key in ((False, "cycles"), (True, "cycles_ftz")):
            with ff.rounding("half_even"), ff.flush_to_zero(ftz), ff.count_cycles() as c:
                fn(one)
            assert f32[op][key] == c.cycles, (op, key)
        r = f32[op]
        assert abs(r["ratio_ftz"] - r["cycles_ftz"] / (r["paper_us"] * ff.CLOCK_HZ / 1e6)) < 1e-12
        assert r["cycles_ftz"] <= r["cycles"]              # flushing never costs cycles


def test_multiply_versus_add_ordering_the_docstring_argues_from():
    """table2's reading of the paper: with gradual underflow our multiply costs more than our
    add, with flush-to-zero less -- the paper's ordering (2.04 us < 3.08 us)."""
    f32 = _float32(T.rows())
    assert TABLE2_US[("*", "float32")] < TABLE2_US[("+", "float32")]
    assert f32["*"]["cycles"] > f32["+"]["cycles"]
    assert f32["*"]["cycles_ftz"] < f32["+"]["cycles_ftz"]

"""reports/table1.py: bytes free and us per region beside the paper's Table 1."""

import fixedfloat as ff
from reports import paper, table1


def test_table1_rows():
    data = table1.report()
    rows = {r["shader"]: r for r in data["rows"] if r["shader"]}
    assert {"brick", "ripple", "woodplanks", "matte", "mandelbrot_fixed"} <= set(rows)
    brick = rows["brick"]
    assert (brick["paper_bytes_free"], brick["paper_us"]) == paper.TABLE1["brick"]
    assert brick["us"] == round(brick["cycles"] * 1e6 / ff.CLOCK_HZ, 2)
    for r in rows.values():
        assert 0 <= r["bytes_free"] <= r["surface_bytes_free"] <= 256
        assert r["cycles"] > 0
    assert table1.measure("brick") == {k: brick[k] for k in table1.measure("brick")}
    paper_only = {r["paper_shader"] for r in data["rows"] if r["shader"] is None}
    assert "bowling pin" in paper_only
    md = table1.markdown(data)
    assert "| brick |" in md and "613.15" in md


def test_table1_and_table4_use_the_same_light_set_and_cycles():
    """Both reports take cycles from pfman.runtime.region_cost with
    STANDARD_LIGHTS: brick's row has the same cycles in both."""
    from pathlib import Path
    from pfman import runtime
    from reports import table4
    assert table1.LIGHTS is runtime.STANDARD_LIGHTS
    path = Path(table4.CORPUS) / "brick.pf"
    row4, _compile_ms = table4.row(path)     # (row, wall-clock ms for "timings")
    row1 = table1.measure("brick")
    assert row4["cycles"] == row1["cycles"] > 0
    assert row4["us"] == row4["cycles"] * 1e6 / ff.CLOCK_HZ

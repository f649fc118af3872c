"""reports/table1.py: Table 1 from rendered frames, beside the paper's.

The frames here are small (256x128, 32x32 regions, rendered in this process):
cycles per region do not depend on the image or region size, so the rows'
per-region numbers are those of the report's full-size frames."""

import numpy as np
import pytest

import fixedfloat as ff
import sim.gl as gl
from reports import paper, pictures, table1


@pytest.fixture(scope="module")
def small(request):
    mp = pytest.MonkeyPatch()
    mp.setattr(pictures, "SIZES", [(256, 128, 1)])
    mp.setattr(pictures, "EXECUTOR", gl.InlineExecutor())
    mp.setattr(pictures, "REGION", (32, 32))
    mp.setattr(table1, "EXTRA_ROWS", {})
    request.addfinalizer(mp.undo)
    return table1.report()


def test_rows_come_from_the_frames(small):
    rows = {r["paper_shader"]: r for r in small["rows"]}
    assert set(paper.TABLE1) <= set(rows)
    for name, (scene, function) in table1.ROWS.items():
        r = rows[name]
        assert (r["paper_bytes_free"], r["paper_us"]) == paper.TABLE1[name]
        assert r["shader"] == function and r["scene"] == scene
        f = pictures.frame(scene, 256, 128, 1)
        sid = next(s for s, n in f.instances.items() if n == function)
        alone = [x for x in f.regions if x.shader_ids == [sid]]
        assert alone, f"{scene}: no region with {function} alone"
        assert r["full_region_us"] == round(alone[0].cycles * 1e6 / ff.CLOCK_HZ, 2)
        assert r["bytes_free"] == alone[0].bytes_free and 0 < r["bytes_free"] < 256
        assert r["median_us"] <= r["max_us"]
        assert r["ratio"] == round(r["full_region_us"] / r["paper_us"], 3)
        assert r["time_target_met"] == (1 / 1.5 <= r["ratio"] <= 1.5)
        assert r["bytes_target_met"] == (abs(r["bytes_free"] - r["paper_bytes_free"]) <= 30)
        assert r["why"]["time"] and r["why"]["bytes"]
        fr = r["frames"][0]
        assert fr["frame_us_4_nodes"] >= fr["frame_us_16_nodes"] > 0
        assert fr["fps_4_nodes"] == round(1e6 / fr["frame_us_4_nodes"], 2)
    assert rows["nanoManipulator 2"]["shader"] is None


def test_markdown_has_the_paper_beside_ours(small):
    md = table1.markdown(small)
    assert "| brick | realbrick | 613.15 |" in md
    assert "nanoManipulator 1" in md and "no shader of ours" in md
    assert "frame ms (16 nodes)" in md and "Appendix" in md


def test_full_region_is_the_runtime_run_plus_the_machines_own_parts(small):
    """An independent path to the same cycles: pfman.runtime.Shader.run of the
    planks instance with the scene's uniform values and lights on a plain
    region; the frame adds only its pre-shade, select and load parts."""
    from pfman.runtime import Shader
    import pfman
    from sim import Region
    row = next(r for r in small["rows"] if r["shader"] == "planks")
    f = pictures.frame("wood_planks", 256, 128, 1)
    ctx_lights = [("ambientlight", {"intensity": 0.25}),
                  ("distantlight", {"intensity": 0.95})]
    lights = [(Shader(pfman.compile_file(str(table1.CORPUS / f"{n}.pf")), "fast"), u)
              for n, u in ctx_lights]
    surf = Shader(pfman.compile_file(str(table1.CORPUS / "planks.pf")), "fast")
    n = 16
    inputs = {"P": np.tile([0.0, 0.0, -3.0], (n, 1)), "N": np.tile([0.0, 1.0, 0.0], (n, 1)),
              "s": np.linspace(0, 1, n), "t": np.linspace(0, 1, n)}
    res = surf.run(Region(4, 4, textures={"1": np.full((4, 4, 3), 0.5)}), {"woodmap": "1"},
                   lights, inputs)
    machine_only = sum(row["parts"].get(k, 0) for k in ("pre-shade", "select", "load"))
    assert row["full_region_us"] * ff.CLOCK_HZ / 1e6 == pytest.approx(res.total + machine_only)
    assert f.lights and set(f.lights.values()) == {"ambientlight", "distantlight"}


def test_table1_and_table4_use_the_same_light_set_and_cycles():
    """The appendix and Table 4 both take cycles from pfman.runtime.region_cost
    with STANDARD_LIGHTS: brick's row has the same cycles in both."""
    from pathlib import Path
    from pfman import runtime
    from reports import table4
    assert table1.LIGHTS is runtime.STANDARD_LIGHTS
    path = Path(table4.CORPUS) / "brick.pf"
    row4, _compile_ms = table4.row(path)     # (row, wall-clock ms for "timings")
    row1 = table1.measure("brick")
    assert row4["cycles"] == row1["cycles"] > 0
    assert row4["us"] == row4["cycles"] * 1e6 / ff.CLOCK_HZ

"""reports/pictures.py on small frames: the images are written, every one the
Markdown shows exists, and the frame figures follow from the regions."""
import json

import pytest

import sim.gl as gl
from reports import pictures
from reports.html import markdown_to_html, references


@pytest.fixture(scope="module")
def small(request):
    mp = pytest.MonkeyPatch()
    mp.setattr(pictures, "SIZES", [(128, 64, 1), (64, 32, 4)])
    mp.setattr(pictures, "EXECUTOR", gl.InlineExecutor())
    mp.setattr(pictures, "REGION", (32, 32))
    mp.setattr(pictures, "SCENES", {k: pictures.SCENES[k] for k in ("brick_wall", "wood_planks")})
    request.addfinalizer(mp.undo)
    return pictures.report()


def test_report_and_images(small, tmp_path):
    golden = {k: v for k, v in small.items() if k != "timings"}
    json.dumps(golden)
    assert set(small["timings"]["render_s"]) == {"brick_wall_128x64", "brick_wall_64x32_4x",
                                                 "wood_planks_128x64", "wood_planks_64x32_4x"}
    pictures.write(tmp_path, small)
    md = pictures.markdown(golden)
    refs = set(references(markdown_to_html(md)))     # each image also links to itself
    assert len(refs) == 4 and all((tmp_path / r).stat().st_size > 100 for r in refs)


def test_frame_figures(small):
    for sc in small["scenes"]:
        for fr in sc["frames"]:
            f = pictures.frame(sc["scene"], fr["width"], fr["height"], fr["samples"])
            assert fr["frame_us_4_nodes"] == round(f.frame_us, 2)     # rendered on 4 nodes
            assert fr["frame_us_16_nodes"] <= fr["frame_us_4_nodes"]
            assert fr["fps_4_nodes"] == round(1e6 / fr["frame_us_4_nodes"], 2)
            assert fr["regions_shaded"] == sum(1 for r in f.regions if r.shader_ids)
            assert fr["bytes_per_pixel"] == round(f.bandwidth["bytes_per_pixel"], 2)
            assert fr["lights"] == ["ambientlight", "distantlight"]
        # same sample count at both sizes (one and four samples per pixel): same cycles
        a, b = sc["frames"]
        assert a["cycles_per_region"] == b["cycles_per_region"]

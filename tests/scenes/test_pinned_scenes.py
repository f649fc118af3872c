"""The scenes of scenes/*.py, pinned bit for bit: one 128x64 crop (one region)
of each scene's 1280x1024 frame, rendered on its own -- a window of the full
frame, through a viewport that places the full frame around it -- and
compared with tests/golden/pictures/<scene>.png.  The crop is the full frame's
pixels (checked on a small frame), so the pin covers the report's images.

After an intended change, regenerate with

    PIXELFLOW_UPDATE_GOLDEN=1 .venv/bin/python -m pytest tests/scenes/test_pinned_scenes.py

and say in the commit why the pictures changed."""
import os
import runpy
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import sim.gl as gl
from reports import pictures

GOLDEN = Path(__file__).resolve().parents[1] / "golden" / "pictures"
FULL = (1280, 1024)
#: scene -> top-left pixel (column, row from the top) of its pinned crop
CROPS = {"brick_wall": (256, 448), "ripple_mirror": (768, 640), "wood_planks": (512, 704),
         "bowling_pin": (512, 384), "mandelbrot": (896, 448)}


def render_crop(key, origin, full=FULL, size=(128, 64), **overrides):
    """Pixels [row, row + h) x [col, col + w) of scene ``key``'s ``full`` frame
    (one sample per pixel)."""
    (col, row), (w, h) = origin, size
    spec = pictures.SCENES[key]
    ctx = gl.Context(w, h, variant=spec["variant"], executor=gl.InlineExecutor())
    gl.glViewport(-col, -(full[1] - row - h), full[0], full[1])
    runpy.run_path(str(pictures.SCENE_DIR / spec["file"]), init_globals=overrides,
                   run_name="__pfman_render__")
    frame = gl.glFinish()
    ctx.close()
    return frame


@pytest.mark.parametrize("key", sorted(CROPS))
def test_scene_crop_pinned(key):
    frame = render_crop(key, CROPS[key])
    png = GOLDEN / f"{key}.png"
    if os.environ.get("PIXELFLOW_UPDATE_GOLDEN"):
        GOLDEN.mkdir(parents=True, exist_ok=True)
        frame.save(png)
    want = np.asarray(Image.open(png).convert("RGB"))
    assert frame.image.shape == (64, 128, 3)
    assert (frame.image == want).all(), f"{key}: {(frame.image != want).any(axis=2).sum()} " \
                                        f"pixels differ from {png}"
    assert len({tuple(p) for p in want.reshape(-1, 3)}) > 50      # not a flat crop
    assert frame.regions[0].shader_ids                           # a surface is in it


def test_a_crop_is_the_full_frames_pixels():
    full = gl.Context(256, 128, variant="fast", executor=gl.InlineExecutor())
    runpy.run_path(str(pictures.SCENE_DIR / "brick_wall.py"), run_name="__pfman_render__")
    whole = gl.glFinish()
    full.close()
    crop = render_crop("brick_wall", (128, 64), full=(256, 128))
    assert (crop.image == whole.image[64:128, 128:256]).all()
    assert crop.regions[0].cycles == whole.regions[3].cycles

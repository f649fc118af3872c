"""Whole frames: pinned images, composition across rendering nodes, bandwidth,
and an end-to-end check of the OpenGL shader against OpenGL's lighting
equation in float64.

The pinned images and region cycles are tests/golden/machine/*.png and
*.json; after an intended change regenerate them with

    PIXELFLOW_UPDATE_GOLDEN=1 .venv/bin/python -m pytest tests/machine/test_frame.py

and say in the commit why they changed.
"""
import json
import os
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import sim.gl as gl
from sim.gl import *

from . import scenes

GOLDEN = Path(__file__).resolve().parents[1] / "golden" / "machine"


def render(scene, width=64, height=48, samples=4, region=(32, 32), **kw):
    ctx = gl.Context(width, height, samples=samples, executor=gl.InlineExecutor(),
                     region=region, **kw)
    scene()
    frame = glFinish()
    ctx.close()
    return frame


@pytest.fixture(scope="module")
def mixed_frame():
    return render(scenes.mixed)


@pytest.mark.parametrize("name", ["mixed", "opengl_lit"])
def test_tiny_scene_pinned(name, mixed_frame):
    frame = mixed_frame if name == "mixed" else render(getattr(scenes, name))
    cycles = {"regions": [{"index": r.index, "cycles": r.cycles, "parts": r.parts,
                           "instances": r.instances, "lights": r.lights}
                          for r in frame.regions],
              "bandwidth_total_bytes": frame.bandwidth["total_bytes"]}
    png, js = GOLDEN / f"{name}.png", GOLDEN / f"{name}.json"
    if os.environ.get("PIXELFLOW_UPDATE_GOLDEN"):
        GOLDEN.mkdir(parents=True, exist_ok=True)
        frame.save(png)
        js.write_text(json.dumps(cycles, indent=1, sort_keys=True) + "\n")
    want = np.asarray(Image.open(png).convert("RGB"))
    assert frame.image.shape == (48, 64, 3)
    assert (frame.image == want).all(), f"{name}: {(frame.image != want).any(axis=2).sum()} " \
                                        f"pixels differ from {png}"
    assert cycles == json.loads(js.read_text())


def test_saved_png_round_trips(tmp_path, mixed_frame):
    mixed_frame.save(tmp_path / "f.png")
    assert (np.asarray(Image.open(tmp_path / "f.png")) == mixed_frame.image).all()


def test_three_rendering_nodes_equal_one(mixed_frame):
    three = render(scenes.mixed, render_nodes=3)
    assert (three.image == mixed_frame.image).all()
    assert [r.cycles for r in three.regions] == [r.cycles for r in mixed_frame.regions]
    assert three.bandwidth == mixed_frame.bandwidth


def test_triangles_are_spread_over_nodes():
    from sim.rendering_node import assign_nodes
    nodes = assign_nodes(range(300), 3)
    counts = np.bincount(nodes, minlength=3)
    assert counts.min() > 70                      # effectively random, all nodes used
    assert (assign_nodes(range(300), 3) == nodes).all()


def test_bandwidth_from_transfer_map_sizes():
    # Two instances split the viewport at x = 0 exactly (a pixel boundary):
    # each covers half the samples.  Transfer maps (seed 6.2.1: 2-byte shader ID
    # + the varying inputs the rendering nodes send, in their slot formats):
    #   brick.pf reads s, t, N, I, Os; I is rebuilt on the shading node:
    #       2 + 4 (s) + 4 (t) + 12 (N) + 12 (Os) = 34 bytes
    #   pf_brick.pf declares s, t (unsigned fixed<16,16>: 2 bytes each), N, I,
    #       Cs, Os (float[3]): 2 + 2 + 2 + 12 + 12 + 12 = 42 bytes
    def scene():
        scenes.ortho()
        glLoadExtensionCodeEXT("brick.pf")
        glLoadExtensionCodeEXT("pf_brick.pf")
        a = glNewShaderEXT("brick")
        glEndShaderEXT()
        b = glNewShaderEXT("pf_brick")
        glEndShaderEXT()
        glShaderEXT(a)
        scenes.quad(-1, -1, 0, 1)
        glShaderEXT(b)
        scenes.quad(0, -1, 1, 1)

    frame = render(scene, 32, 16, samples=4, region=(32, 16))
    half = 32 * 16 * 4 // 2
    bw = frame.bandwidth
    assert bw["per_instance"]["brick (ID 3)"] == {"map_bytes": 34, "samples": half,
                                                  "bytes": 34 * half}
    assert bw["per_instance"]["pf_brick (ID 4)"] == {"map_bytes": 42, "samples": half,
                                                     "bytes": 42 * half}
    assert bw["total_bytes"] == (34 + 42) * half
    assert bw["bytes_per_sample"] == (34 + 42) / 2
    assert bw["bytes_per_pixel"] == 4 * (34 + 42) / 2
    assert sum(r.transfer_bytes for r in frame.regions) == bw["total_bytes"]
    # the seed's budget: 5.6 GB/s at 30 Hz over this frame's samples
    assert bw["budget_bytes_per_sample_at_30hz"] == pytest.approx(5.6e9 / 30 / (2 * half))
    assert bw["seed_budget"]["bytes_per_pixel"] == 142


def test_nothing_drawn_costs_the_id_only():
    def scene():
        glClearColor(0.25, 0.5, 1.0, 1.0)
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)

    frame = render(scene, 20, 10, samples=1, region=(16, 8))
    assert (frame.image == np.array([64, 128, 255], dtype=np.uint8)).all()
    assert frame.bandwidth["total_bytes"] == 2 * 20 * 10       # image samples only
    assert all(r.cycles == 0 and not r.instances for r in frame.regions)
    assert frame.frame_us == 0


def _opengl_reference(P, N, mats, lights):
    """OpenGL 1.x's lighting equation in float64 (infinite viewer, one-sided)."""
    n = N / np.linalg.norm(N)
    color = mats["emission"] + 0.2 * mats["ambient"]
    for lt in lights:
        pos = lt["position"]
        if pos[3] == 0:
            vp, att = pos[:3] / np.linalg.norm(pos[:3]), 1.0
        else:
            d = pos[:3] / pos[3] - P
            dist = np.linalg.norm(d)
            vp = d / dist
            att = 1 / (1 + lt.get("quadratic", 0.0) * dist * dist)
        nl = float(n @ vp)
        color = color + att * mats["ambient"] * lt["ambient"]
        if nl > 0:
            h = vp + np.array([0, 0, 1.0])
            h = h / np.linalg.norm(h)
            nh = max(float(n @ h), 0.0)
            color = color + att * (nl * mats["diffuse"] * lt["diffuse"]
                                   + nh ** mats["shininess"] * mats["specular"] * lt["specular"])
    return color


def test_opengl_shader_follows_the_lighting_equation():
    # one flat triangle, constant normal and material, eye at the origin
    # looking down -z; compare shaded samples with the float64 equation at the
    # point where each sample's ray meets the triangle's plane
    W = H = 32

    def scene():
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
        glEnable(GL_LIGHTING)
        glMatrixMode(GL_PROJECTION)
        glLoadIdentity()
        glFrustum(-0.5, 0.5, -0.5, 0.5, 1.0, 10.0)
        glMatrixMode(GL_MODELVIEW)
        glLoadIdentity()
        glLightfv(GL_LIGHT0, GL_POSITION, (0.2, 0.4, 1.0, 0.0))
        glLightfv(GL_LIGHT0, GL_AMBIENT, (0.1, 0.1, 0.1, 1.0))
        glEnable(GL_LIGHT0)
        glLightfv(GL_LIGHT1, GL_POSITION, (-1.0, 1.0, -1.0, 1.0))
        glLightfv(GL_LIGHT1, GL_DIFFUSE, (0.5, 0.4, 0.3, 1.0))
        glLightfv(GL_LIGHT1, GL_SPECULAR, (0.5, 0.5, 0.5, 1.0))
        glLightf(GL_LIGHT1, GL_QUADRATIC_ATTENUATION, 0.25)
        glEnable(GL_LIGHT1)
        glMaterialfv(GL_FRONT, GL_DIFFUSE, (0.7, 0.3, 0.2, 1))
        glMaterialfv(GL_FRONT, GL_SPECULAR, (0.4, 0.4, 0.4, 1))
        glMaterialf(GL_FRONT, GL_SHININESS, 8.0)
        glNormal3f(0.2, 0.1, 1.0)
        glBegin(GL_TRIANGLES)
        glVertex3f(-2.0, -2.0, -3.0)
        glVertex3f(2.0, -1.5, -4.0)
        glVertex3f(0.0, 2.0, -2.5)
        glEnd()

    frame = render(scene, W, H, samples=1, region=(32, 32))
    lights = [{"position": np.array([0.2, 0.4, 1.0, 0.0]), "ambient": np.full(3, 0.1),
               "diffuse": np.ones(3), "specular": np.ones(3)},
              {"position": np.array([-1.0, 1.0, -1.0, 1.0]), "ambient": np.zeros(3),
               "diffuse": np.array([0.5, 0.4, 0.3]), "specular": np.full(3, 0.5),
               "quadratic": 0.25}]
    mats = {"ambient": np.full(3, 0.2), "diffuse": np.array([0.7, 0.3, 0.2]),
            "specular": np.full(3, 0.4), "emission": np.zeros(3), "shininess": 8.0}
    v = np.array([[-2.0, -2.0, -3.0], [2.0, -1.5, -4.0], [0.0, 2.0, -2.5]])
    plane_n = np.cross(v[1] - v[0], v[2] - v[0])
    checked = 0
    for py in range(2, H, 5):
        for px in range(2, W, 5):
            # the sample's ray: window centre -> the near plane z = -1
            ray = np.array([-0.5 + (px + 0.5) / W, 0.5 - (py + 0.5) / H, -1.0])
            t = (plane_n @ v[0]) / (plane_n @ ray)
            P = t * ray
            b = np.linalg.solve(np.stack([v[1] - v[0], v[2] - v[0], plane_n], axis=1), P - v[0])
            if b[0] < 0.02 or b[1] < 0.02 or b[0] + b[1] > 0.98:
                continue                            # not safely inside
            ref = np.clip(_opengl_reference(P, np.array([0.2, 0.1, 1.0]), mats, lights), 0, 1)
            got = frame.image[py, px] / 255.0
            assert np.abs(got - ref).max() <= 1.5 / 255, (px, py, got, ref)
            checked += 1
    assert checked > 15


def test_texture_memory_reaches_the_shader():
    # a 2x2 RGB texture (GL_UNSIGNED_BYTE) on constant-lit painted plastic:
    # Ka = 1, Kd = Ks = 0 and an ambient light of intensity 1, so the colour
    # is Cs * texel exactly: each quadrant of the quad shows one texel
    texels = np.array([[[255, 0, 0], [0, 255, 0]], [[0, 0, 255], [255, 255, 255]]], np.uint8)

    def scene():
        scenes.ortho()
        tex = glGenTextures(1)
        glBindTexture(GL_TEXTURE_2D, tex)
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, 2, 2, 0, GL_RGB, GL_UNSIGNED_BYTE,
                     texels.tobytes())
        glLoadExtensionCodeEXT("paintedplastic.pf")
        glLoadExtensionCodeEXT("ambientlight.pf")
        sid = glNewShaderEXT("paintedplastic")
        glBoundMaterialEXT(GL_FRONT, "texturename", tex)
        glBoundMaterialEXT(GL_FRONT, "Kd", 0.0)
        glBoundMaterialEXT(GL_FRONT, "Ks", 0.0)
        glEndShaderEXT()
        amb = glNewLightEXT("ambientlight")
        glEnable(amb)
        glShaderEXT(sid)
        glColor3f(1, 1, 1)
        glNormal3f(0, 0, 1)
        scenes.quad(-1, -1, 1, 1)

    frame = render(scene, 16, 16, samples=1, region=(16, 16))
    assert frame.bandwidth["bound_bytes_per_frame"] == 1 + 4 + 4    # "1", Kd, Ks
    img = frame.image
    # texture row 0 is t = 0, the bottom of the quad; image row 0 is the top
    assert (img[12, 3] == [255, 0, 0]).all() and (img[12, 12] == [0, 255, 0]).all()
    assert (img[3, 3] == [0, 0, 255]).all() and (img[3, 12] == [255, 255, 255]).all()


def test_kept_samples_are_what_the_image_blends(mixed_frame):
    """keep_samples: every sample's shaded colour (binary32, unclamped); the
    image is their clamped box-filter average, quantised (sim.framebuffer)."""
    kept = render(scenes.mixed, keep_samples=True)
    assert mixed_frame.samples is None
    s = kept.samples
    assert s.shape == (48 * 2, 64 * 2, 3) and s.dtype == np.float32
    c = np.clip(s.astype(np.float64), 0, 1)
    box = (c[0::2, 0::2] + c[0::2, 1::2] + c[1::2, 0::2] + c[1::2, 1::2]) / 4
    # the image blends the clear colour in binary64, the kept samples hold it in
    # binary32: compare the pixels whose four samples were all shaded
    clear = np.float32([0.1, 0.2, 0.3])
    drawn = (s != clear).any(axis=2)
    full = drawn[0::2, 0::2] & drawn[0::2, 1::2] & drawn[1::2, 0::2] & drawn[1::2, 1::2]
    assert full.mean() > 0.5
    assert (np.rint(box * 255).astype(np.uint8)[full] == kept.image[full]).all()
    assert (kept.image == mixed_frame.image).all()
    assert (s[0, 0] == clear).all()                        # nothing drawn: the clear colour


def test_frame_time_for_other_node_counts(mixed_frame):
    f = mixed_frame
    assert f.frame_us_for(f.shading_nodes) == f.frame_us
    assert f.frame_us_for(1) == pytest.approx(sum(r.us for r in f.regions))
    assert f.frame_us_for(len(f.regions)) == max(r.us for r in f.regions)
    with pytest.raises(ValueError, match="positive integer"):
        f.frame_us_for(0)


def test_bytes_free_of_a_region():
    """An unlit surface alone: what is left below the machine's 16 bytes and
    one select flag is 256 - 17 - the surface's own bytes; two instances in a
    region leave one flag byte less."""
    from pfman import compile_file
    from sim.shading_node import MACHINE_BASE
    used = compile_file(str(gl.shaders.CORPUS / "constant.pf")).allocation.used_bytes

    def scene():
        scenes.ortho()
        glShaderEXT(GL_OPENGL_SHADER_EXT)              # GL_LIGHTING off: constant.pf
        scenes.quad(-1, -1, 0, 1)
        glLoadExtensionCodeEXT("brick.pf")
        b = glNewShaderEXT("brick")
        glEndShaderEXT()
        glShaderEXT(b)
        scenes.quad(0, -1, 1, 1)

    frame = render(scene, 32, 16, samples=1, region=(16, 16))
    left, right = frame.regions
    assert left.shader_ids == [2] and right.shader_ids == [3]
    assert MACHINE_BASE == 240 and left.bytes_free == 240 - 1 - used
    assert 0 < right.bytes_free < 240 - 1
    both = render(scene, 32, 16, samples=1, region=(32, 16)).regions[0]
    assert both.shader_ids == [2, 3] and both.bytes_free == right.bytes_free - 1
    empty = render(lambda: scenes.ortho(), 16, 16, samples=1, region=(16, 16)).regions[0]
    assert empty.bytes_free is None and empty.shader_ids == []

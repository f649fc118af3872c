"""The depth pass (sim.gl.shadowpass): glBeginShadowMapEXT / glEndShadowMapEXT
render a ShadowMap into texture memory; shadow() in a surface or a light
reads it.  References are geometry written here (exact fractions or
float64), not the rasteriser."""
from fractions import Fraction

import numpy as np
import pytest

import sim.gl as gl
from sim import ShadowMap
from sim.gl import *

from . import scenes

#: A surface that is Cs where lit and black where shadow() says dark.
SHADOWED = """
surface shadowed(string shadowname = ""; float bias = 0.01)
{
    Oi = Os;
    Ci = Os * Cs * (1 - shadow(shadowname, P, "bias", bias));
}
"""
#: A point light whose colour is its intensity times the lit fraction, and a
#: surface that adds up the light colours.
LIGHT_AND_SUM = """
light shadowpoint(float intensity = 1; point from = point (0, 0, 0);
                  string shadowname = ""; float bias = 0.01)
{
    illuminate(from) {
        Cl = intensity * (1 - shadow(shadowname, Ps, "bias", bias));
    }
}

surface lightsum()
{
    color c = 0;
    illuminance(P) {
        c += Cl;
    }
    Oi = Os;
    Ci = Os * Cs * c;
}
"""

# The sheared scene: a receiver quad at z = -1/2 over [-1, 1]^2 and an
# occluder at z = 1/2 over [-1/4, 1/4]^2 (world coordinates), lit along the
# direction (1/2, 0, 1): the light's camera is glOrtho(-3/2, 3/2, -3/2, 3/2,
# -2, 2) after the shear x' = x - z/2 (an oblique parallel projection).
# Texels of a 24 x 24 map are 1/8 wide: every quad edge falls on a texel
# boundary, so coverage at the texel centres is unambiguous.
MAP = 24
SHEAR = [1, 0, 0, 0, 0, 1, 0, 0, -0.5, 0, 1, 0, 0, 0, 0, 1]      # column-major
CAMERA_Z = -1.5                      # the camera's view: glTranslatef(0, 0, -3/2)
RECEIVER = (-1, -1, 1, 1, Fraction(-1, 2))
OCCLUDER = (Fraction(-1, 4), Fraction(-1, 4), Fraction(1, 4), Fraction(1, 4), Fraction(1, 2))


def _matrices(projection, modelview=lambda: None):
    """Load the projection and modelview matrices made by two calls."""
    glMatrixMode(GL_PROJECTION)
    glLoadIdentity()
    projection()
    glMatrixMode(GL_MODELVIEW)
    glLoadIdentity()
    modelview()


def _draw_sheared_scene():
    for x0, y0, x1, y1, z in (RECEIVER, OCCLUDER):
        scenes.quad(float(x0), float(y0), float(x1), float(y1), float(z))


def _sheared_light_pass(tex, size=MAP):
    glBeginShadowMapEXT(tex, size, size)
    _matrices(lambda: glOrtho(-1.5, 1.5, -1.5, 1.5, -2, 2), lambda: glMultMatrixf(SHEAR))
    _draw_sheared_scene()
    glEndShadowMapEXT()


def _camera():
    _matrices(lambda: glOrtho(-1, 1, -1, 1, 0.5, 3), lambda: glTranslatef(0, 0, CAMERA_Z))


def _light_coords(x, y, z):
    """World point -> (s, t, window depth) of the sheared light, exactly."""
    xs = x - z / 2
    return (xs / Fraction(3, 2) + 1) / 2, (y / Fraction(3, 2) + 1) / 2, \
        (-z / 2 + 1) / 2           # glOrtho's z_ndc = -2 z / (far - near) - 0, near -2, far 2


def _context(**kw):
    return gl.Context(16, 16, executor=gl.InlineExecutor(), region=(16, 16), **kw)


def test_depth_map_of_a_known_scene_matches_exact_depths():
    ctx = _context(render_nodes=2)
    _camera()
    tex = glGenTextures(1)
    _sheared_light_pass(tex)
    smap = ctx.texture_objects[tex][0]
    assert isinstance(smap, ShadowMap)
    assert smap.depth.dtype == np.float32 and smap.depth.shape == (MAP, MAP)
    # the reference: which quad is closest at each texel centre, in light space
    ref = np.ones((MAP, MAP), dtype=np.float32)
    for j in range(MAP):                  # row j: t in [j/24, (j+1)/24), row 0 at t = 0
        for i in range(MAP):
            xs = -Fraction(3, 2) + (i + Fraction(1, 2)) * Fraction(1, 8)
            y = -Fraction(3, 2) + (j + Fraction(1, 2)) * Fraction(1, 8)
            best = None
            for x0, y0, x1, y1, z in (RECEIVER, OCCLUDER):
                x = xs + z / 2            # undo the shear on the quad's plane
                if x0 < x < x1 and y0 < y < y1:
                    d = _light_coords(x, y, z)[2]
                    best = d if best is None else min(best, d)
            if best is not None:
                ref[j, i] = np.float32(float(best))
    assert (smap.depth == ref).all()
    assert (smap.depth == np.float32(0.375)).sum() == 16        # the occluder's 4 x 4
    # the matrix takes the camera's eye space to the light's (s, t, depth)
    for world in ((0, 0, Fraction(-1, 2)), (Fraction(1, 3), Fraction(-2, 3), Fraction(1, 5)),
                  (-1, 1, 1)):
        eye = (world[0], world[1], world[2] + Fraction(CAMERA_Z))
        x, y, z, w = (float(c) for c in
                      np.array([*map(float, eye), 1.0]) @ np.array(smap.matrix).reshape(4, 4))
        want = [float(c) for c in _light_coords(*world)]
        assert np.allclose((x / w, y / w, z / w), want, rtol=0, atol=1e-15), (world, want)
    # the pass left the camera's state and the frame alone
    assert glGetFloatv(GL_MODELVIEW_MATRIX)[14] == CAMERA_Z
    assert glGetIntegerv(GL_VIEWPORT) == (0, 0, 16, 16)
    assert glGetIntegerv(GL_MATRIX_MODE) == GL_MODELVIEW
    assert ctx.batches == [] and ctx.depth_pass is None
    assert ctx.texture_bytes == MAP * MAP * 4
    ctx.close()


def test_perspective_depth_map_matches_float64_depths():
    # a light at the origin looking down -z at a quad facing it at z = -2:
    # window depth (z_ndc + 1) / 2 with z_ndc = ((f + n) d - 2 f n) / ((f - n) d)
    n, f, d = 0.5, 10.0, 2.0
    ctx = _context()
    tex = glGenTextures(1)
    glBeginShadowMapEXT(tex, 8, 8)
    _matrices(lambda: gluPerspective(90, 1, n, f))
    scenes.quad(-1, -1, 1, 1, -d)         # the central half of the 90-degree view
    glEndShadowMapEXT()
    depth = ctx.texture_objects[tex][0].depth
    z_w = np.float32((((f + n) * d - 2 * f * n) / ((f - n) * d) + 1) / 2)
    inside = np.zeros((8, 8), dtype=bool)
    inside[2:6, 2:6] = True
    # float64 interpolation rounded to binary32: equal, or one binary32 ulp off
    # when the float64 sum straddles a rounding boundary
    assert np.abs(depth[inside] - z_w).max() <= np.spacing(z_w)
    assert (depth[~inside] == 1).all()
    ctx.close()


def _sheared_frame(engine):
    ctx = _context(render_nodes=2, engine=engine)
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
    glEnable(GL_DEPTH_TEST)
    _camera()
    tex = glGenTextures(1)
    _sheared_light_pass(tex)
    glLoadExtensionCodeEXT(SHADOWED)
    sid = glNewShaderEXT("shadowed")
    glBoundMaterialEXT(GL_FRONT, "shadowname", tex)
    glEndShaderEXT()
    glShaderEXT(sid)
    glColor3f(1, 1, 1)
    _draw_sheared_scene()
    frame = glFinish()
    ctx.close()
    return frame


def _sheared_reference():
    """255 where lit, 0 in the occluder's shadow on the receiver: pixel
    centres (x, y) of the orthographic camera, the receiver's point (x, y,
    -1/2) is dark when its ray toward the light, (1/2, 0, 1), meets the
    occluder at z = 1/2, i.e. at (x + 1/2, y)."""
    img = np.zeros((16, 16), dtype=np.uint8)
    for r in range(16):
        for c in range(16):
            x = -1 + (c + Fraction(1, 2)) / 8
            y = 1 - (r + Fraction(1, 2)) / 8
            on_occluder = abs(x) < Fraction(1, 4) and abs(y) < Fraction(1, 4)
            behind = abs(x + Fraction(1, 2)) < Fraction(1, 4) and abs(y) < Fraction(1, 4)
            img[r, c] = 0 if behind and not on_occluder else 255
    return img


@pytest.mark.parametrize("engine", ["fast", "microcode"])
def test_surface_shadow_of_a_machine_rendered_map(engine):
    frame = _sheared_frame(engine)
    ref = _sheared_reference()
    assert (ref == 0).sum() == 16                      # the shadow: 4 x 4 pixels
    for k in range(3):
        assert (frame.image[:, :, k] == ref).all(), frame.image[:, :, k]


def test_engines_agree_on_the_shadowed_frame():
    fast, micro = _sheared_frame("fast"), _sheared_frame("microcode")
    assert (fast.image == micro.image).all()
    assert [r.cycles for r in fast.regions] == [r.cycles for r in micro.regions]


def test_light_shadow_of_a_machine_rendered_map():
    # a perspective point light above a floor and a hovering square; the
    # camera looks straight down.  Reference: the floor point's segment to
    # the light meets the square's plane inside the square (float64), away
    # from the shadow's edge by more than the map's texel footprint.
    light = (1.2, 3.0, 0.9)
    occ_y, half = 1.0, 0.35
    ctx = gl.Context(24, 24, executor=gl.InlineExecutor(), region=(24, 24))
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
    glEnable(GL_DEPTH_TEST)
    _matrices(lambda: glOrtho(-1.5, 1.5, -1.5, 1.5, 0.5, 10),
              lambda: gluLookAt(0, 5, 0, 0, 0, 0, 0, 0, -1))

    def floor_and_square():
        glBegin(GL_QUADS)
        for y, h in ((0.0, 1.5), (occ_y, half)):
            for x, z in ((-h, h), (h, h), (h, -h), (-h, -h)):
                glVertex3f(x, y, z)
        glEnd()

    tex = glGenTextures(1)
    glBeginShadowMapEXT(tex, 64, 64)
    _matrices(lambda: gluPerspective(90, 1, 0.5, 10),
              lambda: gluLookAt(*light, light[0], 0, light[2], 0, 0, -1))
    floor_and_square()
    glEndShadowMapEXT()
    glLoadExtensionCodeEXT(LIGHT_AND_SUM)
    lamp = glNewLightEXT("shadowpoint")
    glLightfv(lamp, "from", light)
    glLightfv(lamp, "shadowname", tex)
    glLightfv(lamp, "bias", 0.02)
    glEnable(lamp)
    sid = glNewShaderEXT("lightsum")
    glEndShaderEXT()
    glShaderEXT(sid)
    glColor3f(0.5, 0.5, 0.5)
    floor_and_square()
    frame = glFinish()
    ctx.close()
    img = frame.image[:, :, 0]
    texel = 2 * light[1] / 64                   # a texel's footprint on the floor (90 degrees)
    checked = {"dark": 0, "lit": 0}
    for r in range(24):
        for c in range(24):
            x = -1.5 + (c + 0.5) / 8               # camera at y = 5 looking down, up = -z
            z = -1.5 + (r + 0.5) / 8
            if max(abs(x), abs(z)) < half + 0.02:  # the square itself (lit, seen first)
                continue
            k = (light[1] - occ_y) / light[1]      # where the segment crosses y = occ_y
            qx, qz = light[0] + (x - light[0]) * k, light[2] + (z - light[2]) * k
            dist = half - max(abs(qx), abs(qz))    # > 0 inside the square
            if abs(dist) * light[1] / (light[1] - occ_y) < 1.5 * texel:
                continue                           # near the shadow's edge
            if dist > 0:
                assert img[r, c] == 0, (r, c)
                checked["dark"] += 1
            else:
                assert img[r, c] == 128, (r, c, img[r, c])   # 0.5 * intensity 1
                checked["lit"] += 1
    assert checked["dark"] >= 20 and checked["lit"] >= 100, checked


def test_pass_draws_do_not_change_the_frame():
    # the same frame with and without a depth pass in the middle of it
    def draw(with_pass):
        ctx = gl.Context(16, 8, executor=gl.InlineExecutor(), region=(16, 8), render_nodes=3)
        scenes.mixed()
        if with_pass:
            tex = glGenTextures(1)
            glBeginShadowMapEXT(tex, 8, 8)
            scenes.quad(-1, -1, 1, 1)
            glEndShadowMapEXT()
            glBegin(GL_TRIANGLES)
            glEnd()
        frame = glFinish()
        ctx.close()
        return frame
    a, b = draw(False), draw(True)
    assert (a.image == b.image).all()
    assert [r.cycles for r in a.regions] == [r.cycles for r in b.regions]


# ---------------------------------------------------------------- errors

@pytest.fixture
def ctx():
    c = _context()
    yield c
    c.close()


@pytest.mark.parametrize("texture", [0, -3, 1.5, "4", True, None])
def test_begin_needs_a_texture_object(ctx, texture):
    with pytest.raises(GLError, match=r"glBeginShadowMapEXT: \S+ is not a texture object: "
                                      r"expected a positive integer"):
        glBeginShadowMapEXT(texture, 8, 8)
    assert ctx.depth_pass is None


@pytest.mark.parametrize("size", [(0, 8), (8, -1), (8.0, 8), (8, "8"), (False, 8)])
def test_begin_needs_a_positive_size(ctx, size):
    with pytest.raises(GLError, match=r"glBeginShadowMapEXT: (width|height) \S+ is not valid: "
                                      r"expected a positive integer"):
        glBeginShadowMapEXT(1, *size)
    assert ctx.depth_pass is None


def test_begin_checks_texture_memory(ctx):
    with pytest.raises(GLError, match=r"\(8192, 4096\) texture memory exceeded: this depth map "
                                      r"needs 134217728 bytes"):
        glBeginShadowMapEXT(1, 8192, 4096)
    assert ctx.depth_pass is None


def test_end_checks_texture_memory_again(ctx):
    glBeginShadowMapEXT(1, 2048, 2048)                 # 16 MB
    glBindTexture(GL_TEXTURE_2D, 2)
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 2048, 2048, 0, GL_RGBA, GL_FLOAT,
                 np.zeros(2048 * 2048 * 4, np.float32))          # 64 MB
    with pytest.raises(GLError, match=r"glEndShadowMapEXT: \(2048, 2048\) texture memory "
                                      r"exceeded: this depth map needs 16777216 bytes"):
        glEndShadowMapEXT()
    assert 1 not in ctx.texture_objects and ctx.depth_pass is not None


def test_passes_do_not_nest(ctx):
    glBeginShadowMapEXT(1, 8, 8)
    with pytest.raises(GLError, match=r"glBeginShadowMapEXT: 2 called inside the depth pass of "
                                      r"texture 1 \(depth passes do not nest"):
        glBeginShadowMapEXT(2, 8, 8)
    glEndShadowMapEXT()
    assert set(ctx.texture_objects) == {1}            # the refused pass left nothing


def test_end_without_begin(ctx):
    with pytest.raises(GLError, match="glEndShadowMapEXT: without glBeginShadowMapEXT"):
        glEndShadowMapEXT()


@pytest.mark.parametrize("call", [
    lambda: glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT),
    lambda: glFinish(),
    lambda: glViewport(0, 0, 4, 4)])
def test_frame_calls_inside_a_pass_raise(ctx, call):
    glBeginShadowMapEXT(5, 8, 8)
    with pytest.raises(GLError, match=r"is not allowed inside a depth pass \(texture 5"):
        call()
    glEndShadowMapEXT()
    assert isinstance(ctx.texture_objects[5][0], ShadowMap)


def test_pass_inside_glbegin_raises(ctx):
    glBegin(GL_TRIANGLES)
    with pytest.raises(GLError, match="glBeginShadowMapEXT: is not allowed between glBegin"):
        glBeginShadowMapEXT(1, 8, 8)
    glEnd()


def test_singular_matrices_raise(ctx):
    glScalef(1, 0, 1)
    with pytest.raises(GLError, match="GL_MODELVIEW.*shading space.*singular"):
        glBeginShadowMapEXT(1, 8, 8)
    glLoadIdentity()
    glBeginShadowMapEXT(1, 8, 8)
    glMatrixMode(GL_PROJECTION)
    glLoadMatrixf([0] * 16)
    with pytest.raises(GLError, match="GL_PROJECTION.*light's projection matrix is singular"):
        glEndShadowMapEXT()
    assert ctx.depth_pass is not None and 1 not in ctx.texture_objects


# ---------------------------------------------------------------- environment maps

ENV_LOOKUP = """
surface envlook(string envname = "")
{
    Oi = Os;
    Ci = color environment(envname, normalize(N));
}
"""


def test_environment_map_from_glteximage2d_reaches_environment():
    # a 4 x 2 lat-long RGB map (sim.maps' convention: row floor(t h), t =
    # acos(d.y) / pi; column floor(s w), s = 1/2 + atan2(d.x, -d.z) / (2 pi));
    # eight quads, each with the normal pointing at one texel's centre
    texels = (np.arange(24, dtype=np.uint8).reshape(2, 4, 3) * 10 + 15)
    ctx = gl.Context(16, 8, executor=gl.InlineExecutor(), region=(16, 8))
    scenes.ortho()
    tex = glGenTextures(1)
    glBindTexture(GL_TEXTURE_2D, tex)
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, 4, 2, 0, GL_RGB, GL_UNSIGNED_BYTE, texels.tobytes())
    glLoadExtensionCodeEXT(ENV_LOOKUP)
    sid = glNewShaderEXT("envlook")
    glBoundMaterialEXT(GL_FRONT, "envname", tex)
    glEndShaderEXT()
    glShaderEXT(sid)
    for row in range(2):
        for col in range(4):
            theta = (row + 0.5) / 2 * np.pi
            phi = ((col + 0.5) / 4 - 0.5) * 2 * np.pi
            glNormal3f(np.sin(theta) * np.sin(phi), np.cos(theta), -np.sin(theta) * np.cos(phi))
            x0, y0 = -1 + col * 0.5, 1 - (row + 1)             # map row 0 on the top half
            scenes.quad(x0, y0, x0 + 0.5, y0 + 1)
    frame = glFinish()
    ctx.close()
    for row in range(2):
        for col in range(4):
            block = frame.image[4 * row:4 * row + 4, 4 * col:4 * col + 4]
            assert (block == texels[row, col]).all(), (row, col, block[0, 0], texels[row, col])


def test_shadow_demo_scene_darkens_only_where_the_square_hides_the_lamp():
    # the scene file at 48 x 40, then the same drawing with the lamp's map
    # unnamed (glFinish renders what was drawn again, with the lights then):
    # the map only darkens, and it darkens the floor on the side of the
    # square away from the lamp (the lamp is at +x: the image's right)
    import runpy
    from pathlib import Path
    scene = Path(__file__).resolve().parents[2] / "scenes" / "shadow_demo.py"
    ctx = gl.Context(48, 40, variant="fast", executor=gl.InlineExecutor(), region=(48, 40))
    names = runpy.run_path(str(scene), run_name="__pfman_render__")
    shadowed = glFinish().image.astype(int)
    glLightfv(names["lamp"], "shadowname", "")
    unshadowed = glFinish().image.astype(int)
    ctx.close()
    assert (shadowed <= unshadowed).all()
    dark = (shadowed < unshadowed).any(axis=2)
    rows, cols = np.nonzero(dark)
    assert len(rows) >= 20
    lit_square = (unshadowed[:, :, 0] > 2 * unshadowed[:, :, 1]) & ~dark   # the red square
    sq_rows, sq_cols = np.nonzero(lit_square)
    assert len(sq_rows) >= 10
    assert cols.mean() < sq_cols.mean() - 2    # cast toward -x: left of the square


# ---------------------------------------------------------------- maps that are not there

MISSING_MAPS = """
surface missing(string colourmap = ""; string shadowname = "")
{
    Oi = Os;
    Ci = color texture(colourmap, s, t, "fill", 0.25) * (1 - shadow(shadowname, P));
}
"""


def test_a_map_missing_from_texture_memory_gives_its_fill_in_a_frame():
    # RenderMan: a lookup in a map that is not there returns the fill value (texture's
    # "fill", default 0; shadow's 0: nothing shadowed), on the machine as on a region
    ctx = gl.Context(8, 8, executor=gl.InlineExecutor(), region=(8, 8))
    scenes.ortho()
    glLoadExtensionCodeEXT(MISSING_MAPS)
    sid = glNewShaderEXT("missing")
    glEndShaderEXT()
    glShaderEXT(sid)
    glColor3f(1, 1, 1)
    scenes.quad(-1, -1, 1, 1)
    frame = glFinish()
    ctx.close()
    # 0.25 in 8-bit colour: round(0.25 * 255) = 64 (the frame buffer's 8-bit rule)
    assert (frame.image == 64).all(), np.unique(frame.image)

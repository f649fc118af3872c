"""Primitive assembly, culling, clipping through the API, and the sample grids."""
import numpy as np
import pytest

import sim.gl as gl
from sim.gl import *
from sim.gl.vertices import triangle_indices

from . import scenes


def _frame(draw, width=16, height=16, samples=1, **kw):
    ctx = gl.Context(width, height, samples=samples, executor=gl.InlineExecutor(),
                     region=(16, 16), **kw)
    scenes.ortho()
    draw()
    frame = glFinish()
    ctx.close()
    return frame


def _covered(frame):
    return frame.image.any(axis=2)


HEXAGON = [(np.cos(a) * 0.9, np.sin(a) * 0.9) for a in np.arange(6) * np.pi / 3]


def _draw(mode, points):
    def draw():
        glColor3f(1, 1, 1)
        glBegin(mode)
        for x, y in points:
            glVertex3f(x, y, 0)
        glEnd()
    return draw


def test_fan_polygon_and_triangles_cover_the_same_samples():
    tris = [v for k in range(1, 5) for v in (HEXAGON[0], HEXAGON[k], HEXAGON[k + 1])]
    want = _covered(_frame(_draw(GL_TRIANGLES, tris)))
    assert want.sum() > 100
    for mode in (GL_TRIANGLE_FAN, GL_POLYGON):
        assert (_covered(_frame(_draw(mode, HEXAGON))) == want).all()


def test_strips_keep_their_winding():
    for mode, n in ((GL_TRIANGLE_STRIP, 7), (GL_QUAD_STRIP, 8)):
        tris = triangle_indices(mode, n)
        pts = np.array([(k // 2, k % 2) for k in range(n)], dtype=float)     # a zig-zag strip
        areas = [(pts[b, 0] - pts[a, 0]) * (pts[c, 1] - pts[a, 1])
                 - (pts[b, 1] - pts[a, 1]) * (pts[c, 0] - pts[a, 0]) for a, b, c in tris]
        assert len(set(np.sign(areas))) == 1
    assert triangle_indices(GL_QUADS, 9) == [(0, 1, 2), (0, 2, 3), (4, 5, 6), (4, 6, 7)]
    assert triangle_indices(GL_TRIANGLES, 5) == [(0, 1, 2)]


def test_back_faces_are_culled_when_asked():
    cw = [(-0.8, -0.8), (0.0, 0.8), (0.8, -0.8)]             # clockwise on screen
    assert _covered(_frame(_draw(GL_TRIANGLES, cw))).any()

    def culled():
        glEnable(GL_CULL_FACE)
        _draw(GL_TRIANGLES, cw)()
    assert not _covered(_frame(culled)).any()

    def front_cw():
        glEnable(GL_CULL_FACE)
        glFrontFace(GL_CW)
        _draw(GL_TRIANGLES, cw)()
    assert _covered(_frame(front_cw)).any()


def test_a_floor_through_the_near_plane_is_clipped():
    def floor():
        glMatrixMode(GL_PROJECTION)
        glLoadIdentity()
        gluPerspective(60, 1, 0.5, 50)
        glMatrixMode(GL_MODELVIEW)
        glLoadIdentity()
        glColor3f(0.5, 0.5, 0.5)
        glBegin(GL_QUADS)                    # from behind the eye to far away
        for x, z in ((-20, 5), (20, 5), (20, -40), (-20, -40)):
            glVertex3f(x, -1, z)
        glEnd()

    cov = _covered(_frame(floor))
    assert cov[-1].all() and not cov[0].any()          # the floor fills the bottom rows


@pytest.mark.parametrize("samples", [4, 16])
def test_antialiased_edges_blend(samples):
    frame = _frame(_draw(GL_TRIANGLES, [(-1, -1), (1, -1), (-1, 1)]), samples=samples)
    grey = frame.image[:, :, 0]
    partial = (grey > 0) & (grey < 255)
    assert partial.any() and len(np.unique(grey)) > 2    # edge pixels between 0 and 255
    assert (grey[-1, 0] == 255) and (grey[0, -1] == 0)

"""Host arithmetic of sim.gl: exact-series trigonometry and elementwise
matrices (independent references: Fractions and known values)."""
import math
from fractions import Fraction

import numpy as np
import pytest

import sim.gl as gl
from sim.gl import hostmath as hm
from sim.gl import *


def _ulps(a: float, b: float) -> float:
    return abs(a - b) / math.ulp(max(abs(b), 1e-300))


@pytest.mark.parametrize("deg", [0, 30, 45, 60, 90, 120, 180, 270, -90, 360, 720])
def test_special_angles(deg):
    s, c = hm.sin_cos_degrees(deg)
    exact = {0: (0, 1), 30: (0.5, None), 60: (None, 0.5), 90: (1, 0), 120: (None, -0.5),
             180: (0, -1), 270: (-1, 0), -90: (-1, 0), 360: (0, 1), 720: (0, 1)}.get(deg)
    if exact:
        if exact[0] is not None:
            assert s == exact[0]
        if exact[1] is not None:
            assert c == exact[1]
    assert s * s + c * c == pytest.approx(1.0, abs=4e-16)


def test_against_python_libm():
    # math.sin is glibc's (correctly rounded in practice); ours must agree within an ulp
    # (the reference's own argument rounding, |x| pi 2**-53 <= 4e-16, bounds the
    # agreement near zeros of sin and cos)
    rng = np.random.default_rng(3)
    for deg in rng.uniform(-180, 180, 300):
        s, c = hm.sin_cos_degrees(float(deg))
        x = float(Fraction(float(deg)) * Fraction(math.pi) / 180)
        assert _ulps(s, math.sin(x)) <= 2 or abs(s - math.sin(x)) < 4e-16
        assert _ulps(c, math.cos(x)) <= 2 or abs(c - math.cos(x)) < 4e-16
        assert hm.sin_cos_degrees(Fraction(float(deg)) + 720) == (s, c)   # exact reduction


def test_matrix_product_and_inverse_are_exact_enough():
    rng = np.random.default_rng(4)
    a = tuple(float(x) for x in rng.uniform(-3, 3, 16))
    b = tuple(float(x) for x in rng.uniform(-3, 3, 16))
    p = hm.mat_mul(a, b)
    for i in range(4):
        for j in range(4):
            exact = sum(Fraction(a[4 * i + k]) * Fraction(b[4 * k + j]) for k in range(4))
            assert abs(Fraction(p[4 * i + j]) - exact) <= 4 * Fraction(math.ulp(float(exact)))
    inv = hm.inverse(a)
    ident = hm.mat_mul(a, inv)
    assert np.allclose(np.array(ident).reshape(4, 4), np.eye(4), atol=1e-12)
    assert hm.inverse((0.0,) * 16) is None


def test_gl_matrices_match_the_opengl_formulas():
    gl.Context(8, 8, executor=gl.InlineExecutor())
    glMatrixMode(GL_MODELVIEW)
    glLoadIdentity()
    glRotatef(90, 0, 0, 1)
    m = np.array(glGetFloatv(GL_MODELVIEW_MATRIX)).reshape(4, 4).T     # column-major
    assert (m == np.array([[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])).all()
    glLoadIdentity()
    glTranslatef(1, 2, 3)
    glScalef(2, 2, 2)
    m = np.array(glGetFloatv(GL_MODELVIEW_MATRIX)).reshape(4, 4).T
    assert (m @ [1, 1, 1, 1] == [3, 4, 5, 1]).all()
    glMatrixMode(GL_PROJECTION)
    glLoadIdentity()
    gluPerspective(90, 2, 1, 3)
    p = np.array(glGetFloatv(GL_PROJECTION_MATRIX)).reshape(4, 4).T
    assert p[0, 0] == 0.5 and p[1, 1] == 1.0 and p[2, 2] == -2.0 and p[2, 3] == -3.0
    glLoadIdentity()
    glFrustum(-1, 1, -1, 1, 1, 3)
    assert (np.array(glGetFloatv(GL_PROJECTION_MATRIX)).reshape(4, 4).T
            == np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, -2, -3], [0, 0, -1, 0]])).all()
    glMatrixMode(GL_MODELVIEW)
    glLoadIdentity()
    gluLookAt(0, 0, 5, 0, 0, 0, 0, 1, 0)
    m = np.array(glGetFloatv(GL_MODELVIEW_MATRIX)).reshape(4, 4).T
    assert (m @ [0, 0, 0, 1] == [0, 0, -5, 1]).all()


def test_normals_use_the_inverse_transpose():
    nm = hm.normal_matrix((2.0, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, 1.0, 0, 0, 0, 0, 1))
    assert nm == (0.5, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)

"""Each bad API call raises at once, naming the call and the bad argument, and
changes nothing: what was drawn before it is kept (the frame rendered after
the error equals the frame rendered without it)."""
import pytest

import sim.gl as gl
from sim.gl import *

from . import scenes


def _context():
    return gl.Context(16, 8, executor=gl.InlineExecutor(), region=(16, 8))


def _triangle():
    glBegin(GL_TRIANGLES)
    glColor3f(1, 0.5, 0.25)
    glVertex3f(-1, -1, 0)
    glVertex3f(1, -1, 0)
    glVertex3f(0, 1, 0)
    glEnd()


@pytest.fixture(scope="module")
def reference_image():
    _context()
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
    _triangle()
    return glFinish().image


def _big_texture():
    tex = glGenTextures(1)
    glBindTexture(GL_TEXTURE_2D, tex)
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 4096, 4097, 0, GL_RGBA, GL_FLOAT, b"")


ERRORS = {
    "unknown parameter": (lambda: glMaterialfv(GL_FRONT, "bogus", (1, 2, 3)),
                          "glMaterialfv", "bogus"),
    "unknown light parameter": (lambda: glLightfv(GL_LIGHT0, "bogus", 1.0), "glLightfv",
                                "bogus"),
    "wrong length": (lambda: glMaterialfv(GL_FRONT, GL_DIFFUSE, (1, 0)), "glMaterialfv",
                     "gl_diffuse"),
    "wrong light length": (lambda: glLightfv(GL_LIGHT1, GL_POSITION, (1, 2, 3)), "glLightfv",
                           "gl_position"),
    "vertex outside begin": (lambda: glVertex3f(1, 2, 3), "glVertex3f", "outside glBegin"),
    "unknown shader ID": (lambda: glShaderEXT(999), "glShaderEXT", "999"),
    "unknown light ID": (lambda: glLightfv(0x4321, GL_DIFFUSE, (1, 1, 1)), "glLightfv",
                         str(0x4321)),
    "unknown capability": (lambda: glEnable(0x9999), "glEnable", str(0x9999)),
    "texture memory exceeded": (_big_texture, "glTexImage2D", "texture memory exceeded"),
    "unknown function": (lambda: glNewShaderEXT("nosuch"), "glNewShaderEXT", "nosuch"),
    "a light as a surface": (lambda: glNewShaderEXT("opengl_light"), "glNewShaderEXT",
                             "glNewLightEXT"),
    "uniform set by glMaterial": (lambda: glMaterialf(GL_FRONT, "gl_light_model_ambient", 1),
                                  "glMaterialf", "glBoundMaterialEXT"),
    "back material": (lambda: glMaterialfv(GL_BACK, GL_DIFFUSE, (1, 1, 1)), "glMaterialfv",
                      "GL_BACK"),
    "not a primitive": (lambda: glBegin(GL_POINTS), "glBegin", "points"),
    "stack underflow": (lambda: glPopMatrix(), "glPopMatrix", "underflow"),
    "bad source": (lambda: glLoadExtensionCodeEXT("surface broken( { }"),
                   "glLoadExtensionCodeEXT", "error"),
}


@pytest.mark.parametrize("case", sorted(ERRORS))
def test_api_error_raises_and_keeps_the_frame(case, reference_image):
    call, name, fragment = ERRORS[case]
    _context()
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
    _triangle()
    before = (gl.current().material, gl.current().texture_bytes, len(gl.current().batches))
    with pytest.raises(GLError) as err:
        call()
    msg = str(err.value)
    assert msg.startswith(name + ":"), msg
    assert fragment in msg, msg
    assert (gl.current().material, gl.current().texture_bytes,
            len(gl.current().batches)) == before
    assert (glFinish().image == reference_image).all()


def test_errors_inside_begin_end():
    _context()
    glBegin(GL_TRIANGLES)
    for call in (lambda: glBegin(GL_TRIANGLES), lambda: glTranslatef(1, 0, 0),
                 lambda: glShaderEXT(1), lambda: glFinish()):
        with pytest.raises(GLError, match="glBegin"):
            call()
    glEnd()
    with pytest.raises(GLError, match="glEnd: without glBegin"):
        glEnd()


def test_binding_errors():
    _context()
    glLoadExtensionCodeEXT("brick.pf")
    glNewShaderEXT("brick")
    with pytest.raises(GLError, match="glShaderParameterBindingEXT: 'Kd' is a uniform"):
        glShaderParameterBindingEXT("Kd", GL_MATERIAL_EXT)
    with pytest.raises(GLError, match="glShaderParameterBindingEXT: 'nope' is not a parameter"):
        glShaderParameterBindingEXT("nope", GL_BOUND_MATERIAL_EXT)
    with pytest.raises(GLError, match="glNewShaderEXT: 'brick' called while instance 3"):
        glNewShaderEXT("brick")
    with pytest.raises(GLError, match="glShaderEXT: 3 is still being defined"):
        glShaderEXT(3)
    glEndShaderEXT()
    glShaderEXT(3)


def test_three_colour_surface_with_one_colour_light_names_both():
    _context()
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
    glEnable(GL_LIGHTING)
    _, pt = scenes.renderman_lights()
    _triangle()                                # the OpenGL shader: three colours
    with pytest.raises(GLError) as err:
        glFinish()
    msg = str(err.value)
    assert "ambientlight" in msg and "opengl" in msg and "three" in msg
    # fix the lights and the same primitives render
    glDisable(pt)
    glDisable(pt - 1)
    glEnable(GL_LIGHT0)
    assert glFinish().image.any()


def test_no_current_context():
    import sim.gl.context as c
    saved, c._current = c._current, None
    try:
        with pytest.raises(GLError, match="no current context"):
            glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
    finally:
        c._current = saved


def test_context_arguments():
    with pytest.raises(GLError, match="samples must be 1, 4 or 16"):
        gl.Context(8, 8, samples=2)
    with pytest.raises(GLError, match="engine"):
        gl.Context(8, 8, engine="turbo")

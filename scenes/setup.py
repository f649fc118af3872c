"""What the scene files share: the view, the light set, texture upload, a quad.

* ``view(eye, center, fovy, near, far, clear)``: a new frame (glClearColor,
  glClear, the depth test) seen through gluPerspective (the viewport's aspect)
  and gluLookAt (y up).
* ``ambient_and_sun(ambient, intensity, direction)``: the light set of the
  picture scenes.  The seed does not say which lights its Table 1 was
  measured with; a real-time OpenGL application would typically light with an
  ambient term and an infinite (directional) light, so every picture scene
  uses the corpus lights ambientlight.pf and distantlight.pf (RenderMan's, one
  colour each).  ``direction`` is where the light comes from, in world
  coordinates: call it after ``view`` (glLightfv transforms by the modelview).
* ``texture(image)``: a new texture object holding a uint8 image (2-D:
  GL_LUMINANCE, (h, w, 3): GL_RGB); returns its name (a shader's string
  parameter takes it, sim.gl.ext).
* ``quad(position, texcoord)``: one GL_QUADS quad over the unit square's
  corners (s, t) in (0, 0), (1, 0), (1, 1), (0, 1), at ``position(s, t)``
  with ``texcoord(s, t)``.
"""
from sim.gl import (GL_COLOR_BUFFER_BIT, GL_DEPTH_BUFFER_BIT, GL_DEPTH_TEST, GL_LUMINANCE,
                    GL_MODELVIEW, GL_PROJECTION, GL_QUADS, GL_RGB, GL_TEXTURE_2D,
                    GL_UNSIGNED_BYTE, GL_VIEWPORT, glBegin, glBindTexture, glClear, glClearColor,
                    glEnable, glEnd, glGenTextures, glGetIntegerv, glLightfv, glLoadExtensionCodeEXT,
                    glLoadIdentity, glMatrixMode, glNewLightEXT, glTexCoord2f, glTexImage2D,
                    glVertex3f, gluLookAt, gluPerspective)

CORNERS = ((0, 0), (1, 0), (1, 1), (0, 1))


def view(eye, center, fovy: float = 40.0, near: float = 0.5, far: float = 20.0,
         clear=(0.05, 0.05, 0.1)) -> None:
    width, height = glGetIntegerv(GL_VIEWPORT)[2:]
    glClearColor(*clear, 1)
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
    glEnable(GL_DEPTH_TEST)
    glMatrixMode(GL_PROJECTION)
    glLoadIdentity()
    gluPerspective(fovy, width / height, near, far)
    glMatrixMode(GL_MODELVIEW)
    glLoadIdentity()
    gluLookAt(*eye, *center, 0, 1, 0)


def ambient_and_sun(ambient: float = 0.25, intensity: float = 0.95,
                    direction=(-0.5, 0.8, 0.6)) -> tuple:
    """Create and enable the two lights; returns their light IDs."""
    glLoadExtensionCodeEXT("ambientlight.pf")
    glLoadExtensionCodeEXT("distantlight.pf")
    amb = glNewLightEXT("ambientlight")
    glLightfv(amb, "intensity", ambient)
    glEnable(amb)
    sun = glNewLightEXT("distantlight")
    glLightfv(sun, "intensity", intensity)
    glLightfv(sun, "from", tuple(direction))
    glLightfv(sun, "to", (0.0, 0.0, 0.0))
    glEnable(sun)
    return amb, sun


def texture(image) -> int:
    fmt = GL_LUMINANCE if image.ndim == 2 else GL_RGB
    name = glGenTextures(1)
    glBindTexture(GL_TEXTURE_2D, name)
    glTexImage2D(GL_TEXTURE_2D, 0, fmt, image.shape[1], image.shape[0], 0, fmt,
                 GL_UNSIGNED_BYTE, image)
    return name


def quad(position, texcoord=lambda s, t: (s, t)) -> None:
    glBegin(GL_QUADS)
    for s, t in CORNERS:
        glTexCoord2f(*texcoord(s, t))
        glVertex3f(*position(s, t))
    glEnd()

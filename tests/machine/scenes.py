"""Tiny scenes for the machine tests (each draws on the current sim.gl context)."""
from sim.gl import *


def camera(fovy=40.0, eye=(0.3, 0.2, 3.0)):
    w, h = glGetIntegerv(GL_VIEWPORT)[2:]
    glMatrixMode(GL_PROJECTION)
    glLoadIdentity()
    gluPerspective(fovy, w / h, 0.5, 20)
    glMatrixMode(GL_MODELVIEW)
    glLoadIdentity()
    gluLookAt(*eye, 0, 0, 0, 0, 1, 0)


def ortho():
    """A new frame seen through glOrtho(-1, 1, -1, 1, -1, 1), identity modelview."""
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
    glMatrixMode(GL_PROJECTION)
    glLoadIdentity()
    glOrtho(-1, 1, -1, 1, -1, 1)
    glMatrixMode(GL_MODELVIEW)
    glLoadIdentity()


def quad(x0, y0, x1, y1, z=0.0, st=((0, 0), (1, 1))):
    (s0, t0), (s1, t1) = st
    glBegin(GL_QUADS)
    glTexCoord2f(s0, t0)
    glVertex3f(x0, y0, z)
    glTexCoord2f(s1, t0)
    glVertex3f(x1, y0, z)
    glTexCoord2f(s1, t1)
    glVertex3f(x1, y1, z)
    glTexCoord2f(s0, t1)
    glVertex3f(x0, y1, z)
    glEnd()


def renderman_lights(position=(1.5, 2.0, -1.0)):
    """The reports' light set (pfman.runtime.STANDARD_LIGHTS) as EXT lights
    (the point light at ``position``, world coordinates)."""
    glLoadExtensionCodeEXT("ambientlight.pf")
    glLoadExtensionCodeEXT("pointlight.pf")
    amb = glNewLightEXT("ambientlight")
    glLightfv(amb, "intensity", 0.2)
    glEnable(amb)
    pt = glNewLightEXT("pointlight")
    glLightfv(pt, "intensity", 12.0)
    glLightfv(pt, "from", position)
    glEnable(pt)
    return amb, pt


def mixed():
    """A brick wall behind a matte triangle strip (bound Kd) and an unlit
    triangle, with depth overlaps, lit by an ambient and a point light."""
    glClearColor(0.1, 0.2, 0.3, 1)
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
    glEnable(GL_DEPTH_TEST)
    camera()
    glLoadExtensionCodeEXT("brick.pf")
    glLoadExtensionCodeEXT("matte.pf")
    brick = glNewShaderEXT("brick")
    glEndShaderEXT()
    matte = glNewShaderEXT("matte")
    glBoundMaterialEXT(GL_FRONT, "Kd", 0.7)
    glEndShaderEXT()
    lights = renderman_lights((1.0, 1.5, 2.0))
    glShaderEXT(brick)
    glNormal3f(0, 0, 1)
    quad(-1.5, -1.0, 1.5, 1.0, -0.5, ((0, 0), (1.5, 1.0)))
    glShaderEXT(matte)
    glColor3f(0.2, 0.8, 0.3)
    glBegin(GL_TRIANGLE_STRIP)
    for x, y in ((-1.2, -0.9), (-1.0, 0.9), (-0.8, -0.9), (-0.6, 0.9)):
        glVertex3f(x, y, -0.2 + 0.3 * x)
    glEnd()
    glShaderEXT(GL_OPENGL_SHADER_EXT)        # GL_LIGHTING is off: the unlit surface
    glBegin(GL_TRIANGLES)
    glColor3f(1, 0.5, 0)
    glVertex3f(0.2, -0.8, 0.3)
    glColor3f(1, 1, 0)
    glVertex3f(1.3, -0.6, -0.9)
    glColor3f(0.5, 0, 1)
    glVertex3f(0.8, 0.8, 0.1)
    glEnd()
    return brick, matte, lights


def opengl_lit():
    """OpenGL lighting: two lights (directional GL_LIGHT0, positional GL_LIGHT1
    with attenuation), glMaterial per vertex, beside a brick quad (which uses
    only the lights' diffuse colour)."""
    glClearColor(0.0, 0.0, 0.0, 1)
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
    glEnable(GL_DEPTH_TEST)
    glEnable(GL_LIGHTING)
    camera(eye=(0.0, 0.0, 3.0))
    glLightfv(GL_LIGHT0, GL_POSITION, (0.3, 0.5, 1.0, 0.0))
    glLightfv(GL_LIGHT0, GL_AMBIENT, (0.1, 0.1, 0.1, 1))
    glEnable(GL_LIGHT0)
    glLightfv(GL_LIGHT1, GL_POSITION, (-1.0, 1.0, 1.0, 1.0))
    glLightfv(GL_LIGHT1, GL_DIFFUSE, (0.9, 0.6, 0.3, 1))
    glLightfv(GL_LIGHT1, GL_SPECULAR, (1, 1, 1, 1))
    glLightf(GL_LIGHT1, GL_QUADRATIC_ATTENUATION, 0.2)
    glEnable(GL_LIGHT1)
    glLoadExtensionCodeEXT("brick.pf")
    brick = glNewShaderEXT("brick")
    glEndShaderEXT()
    glShaderEXT(brick)
    glNormal3f(0, 0, 1)
    quad(-1.5, -1.0, 0.0, 1.0, -0.3, ((0, 0), (0.75, 1.0)))
    glShaderEXT(GL_OPENGL_SHADER_EXT)
    glMaterialfv(GL_FRONT, GL_SPECULAR, (0.6, 0.6, 0.6, 1))
    glMaterialf(GL_FRONT, GL_SHININESS, 12.0)
    glBegin(GL_TRIANGLES)
    glNormal3f(0.3, 0, 1)
    glMaterialfv(GL_FRONT, GL_DIFFUSE, (0.8, 0.1, 0.1, 1))
    glVertex3f(-0.2, -0.9, 0)
    glNormal3f(0, 0.3, 1)
    glMaterialfv(GL_FRONT, GL_DIFFUSE, (0.1, 0.8, 0.1, 1))
    glVertex3f(1.4, -0.7, 0)
    glNormal3f(-0.3, -0.2, 1)
    glMaterialfv(GL_FRONT, GL_DIFFUSE, (0.1, 0.1, 0.8, 1))
    glVertex3f(0.6, 0.9, 0.2)
    glEnd()
    return brick

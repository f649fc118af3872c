"""A mirror with an animated ripple (seed Figure 1b): one quad of ripplemirror.pf
that reflects an environment -- a sky with a sun over a checkered floor --
from a sphere map in texture memory (scenes.images.sphere_map, generated
here), with the waves of two drops on it.  ``PHASE`` (the animation's phase of
the waves) is a module variable a caller may set before running the file.
Lit by scenes.lighting's ambient and distant light (the distant light makes
the glints).  See scenes/brick_wall.py for how scene files are run.
"""
from sim.gl import *
from scenes.images import sphere_map
from scenes.lighting import ambient_and_sun

if __name__ == "__main__":
    Context(640, 512, variant="fast")
width, height = glGetIntegerv(GL_VIEWPORT)[2:]
PHASE = globals().get("PHASE", 0.0)

env = sphere_map(256)
envmap = glGenTextures(1)
glBindTexture(GL_TEXTURE_2D, envmap)
glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, env.shape[1], env.shape[0], 0, GL_RGB,
             GL_UNSIGNED_BYTE, env)

glLoadExtensionCodeEXT("ripplemirror.pf")
mirror = glNewShaderEXT("ripplemirror")
glBoundMaterialEXT(GL_FRONT, "envmap", envmap)
glBoundMaterialEXT(GL_FRONT, "phase", PHASE)
glEndShaderEXT()

glClearColor(0.12, 0.1, 0.08, 1)
glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
glEnable(GL_DEPTH_TEST)
glMatrixMode(GL_PROJECTION)
glLoadIdentity()
gluPerspective(40, width / height, 0.5, 20)
glMatrixMode(GL_MODELVIEW)
glLoadIdentity()
gluLookAt(0.6, 0.5, 4.0, 0, 0, 0, 0, 1, 0)
ambient_and_sun(direction=(0.3, 0.35, 1.0))

glShaderEXT(mirror)
glRotatef(-12, 0, 1, 0)
glRotatef(-8, 1, 0, 0)
glNormal3f(0, 0, 1)
glBegin(GL_QUADS)                        # 3.2 x 2.4 units; s, t over [0, 1)
for s, t in ((0, 0), (1, 0), (1, 1), (0, 1)):
    glTexCoord2f(s, t)
    glVertex3f(3.2 * s - 1.6, 2.4 * t - 1.2, 0)
glEnd()

if __name__ == "__main__":
    frame = glFinish()
    frame.save("ripple_mirror.png")
    print(frame.summary())

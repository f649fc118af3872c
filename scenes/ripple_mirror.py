"""A mirror with an animated ripple (seed Figure 1b): one quad of ripplemirror.pf
that reflects an environment -- a sky with a sun over a checkered floor --
from a sphere map in texture memory (scenes.images.sphere_map, generated
here), with the waves of two drops on it.  ``PHASE`` (the animation's phase of
the waves) is a module variable a caller may set before running the file.
Lit by scenes.setup's ambient and distant light (the distant light makes
the glints).  See scenes/brick_wall.py for how scene files are run.
"""
from sim.gl import *
from scenes.images import sphere_map
from scenes.setup import ambient_and_sun, quad, texture, view

if __name__ == "__main__":
    Context(640, 512, variant="fast")
PHASE = globals().get("PHASE", 0.0)

envmap = texture(sphere_map(256))

glLoadExtensionCodeEXT("ripplemirror.pf")
mirror = glNewShaderEXT("ripplemirror")
glBoundMaterialEXT(GL_FRONT, "envmap", envmap)
glBoundMaterialEXT(GL_FRONT, "phase", PHASE)
glEndShaderEXT()

view(eye=(0.6, 0.5, 4.0), center=(0, 0, 0), clear=(0.12, 0.1, 0.08))
ambient_and_sun(direction=(0.3, 0.35, 1.0))

glShaderEXT(mirror)
glRotatef(-12, 0, 1, 0)
glRotatef(-8, 1, 0, 0)
glNormal3f(0, 0, 1)
quad(lambda s, t: (3.2 * s - 1.6, 2.4 * t - 1.2, 0))     # 3.2 x 2.4 units; s, t over [0, 1)

if __name__ == "__main__":
    frame = glFinish()
    frame.save("ripple_mirror.png")
    print(frame.summary())

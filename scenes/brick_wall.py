"""Two brick walls: the two instances of seed Figure 5 -- fat red bricks and thin
yellow bricks -- of one shading function, realbrick.pf (the brick of seed
Figure 1a), with different bound values for the width, height, mortar and
colours of the bricks (seed 4.3: glNewShaderEXT / glBoundMaterialEXT /
glEndShaderEXT).  Lit by scenes.setup's ambient and distant light; the
walls turn a little toward the viewer.

A scene file is a short Python program using sim.gl on the current context:
``pfman render scenes/brick_wall.py -o wall.png [--size 1280x1024]
[--variant fast]`` makes the context (size, samples, nodes), runs this file,
calls glFinish and saves the frame.  Run on its own (``python
scenes/brick_wall.py``) it makes a 640x512 context itself and writes
brick_wall.png.
"""
from sim.gl import *
from scenes.setup import ambient_and_sun, quad, view

if __name__ == "__main__":
    Context(640, 512, variant="fast")
glLoadExtensionCodeEXT("realbrick.pf")
fat_red = glNewShaderEXT("realbrick")
glBoundMaterialEXT(GL_FRONT, "width", 0.25)
glBoundMaterialEXT(GL_FRONT, "height", 0.125)
glBoundMaterialEXT(GL_FRONT, "mortar", 0.012)
glBoundMaterialEXT(GL_FRONT, "brick_color", (0.62, 0.16, 0.09))
glEndShaderEXT()
thin_yellow = glNewShaderEXT("realbrick")
glBoundMaterialEXT(GL_FRONT, "width", 0.125)
glBoundMaterialEXT(GL_FRONT, "height", 0.0416)
glBoundMaterialEXT(GL_FRONT, "mortar", 0.004)
glBoundMaterialEXT(GL_FRONT, "brick_color", (0.86, 0.7, 0.34))
glBoundMaterialEXT(GL_FRONT, "mortar_color", (0.55, 0.53, 0.5))
glBoundMaterialEXT(GL_FRONT, "swirl", 0.2)
glEndShaderEXT()

view(eye=(0, 0.2, 5.4), center=(0, 0, 0), clear=(0.06, 0.06, 0.09))
ambient_and_sun(direction=(-0.4, 0.7, 0.8))

for shader, x, turn in ((fat_red, -1.12, 16.0), (thin_yellow, 1.12, -16.0)):
    glPushMatrix()
    glTranslatef(x, 0, 0)
    glRotatef(turn, 0, 1, 0)
    glShaderEXT(shader)
    glNormal3f(0, 0, 1)
    quad(lambda s, t: (2 * s - 1, 2 * t - 1, 0))      # 2 x 2 units; s, t over [0, 1)
    glPopMatrix()

if __name__ == "__main__":
    frame = glFinish()
    frame.save("brick_wall.png")
    print(frame.summary())

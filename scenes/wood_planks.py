"""A wooden floor (seed Figure 1c): one large quad of planks.pf seen at a low
angle, its boards showing parts of one wood image in texture memory
(scenes.images.wood, generated here).  Lit by scenes.lighting's ambient and
distant light.  See scenes/brick_wall.py for how scene files are run.
"""
from sim.gl import *
from scenes.images import wood
from scenes.lighting import ambient_and_sun

if __name__ == "__main__":
    Context(640, 512, variant="fast")
width, height = glGetIntegerv(GL_VIEWPORT)[2:]

image = wood()
woodmap = glGenTextures(1)
glBindTexture(GL_TEXTURE_2D, woodmap)
glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, image.shape[1], image.shape[0], 0, GL_RGB,
             GL_UNSIGNED_BYTE, image)

glLoadExtensionCodeEXT("planks.pf")
floor = glNewShaderEXT("planks")
glBoundMaterialEXT(GL_FRONT, "woodmap", woodmap)
glEndShaderEXT()

glClearColor(0.1, 0.09, 0.08, 1)
glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
glEnable(GL_DEPTH_TEST)
glMatrixMode(GL_PROJECTION)
glLoadIdentity()
gluPerspective(45, width / height, 0.3, 30)
glMatrixMode(GL_MODELVIEW)
glLoadIdentity()
gluLookAt(0.4, 1.6, 3.2, 0, 0, -1.5, 0, 1, 0)
ambient_and_sun(direction=(-0.6, 0.9, -0.4))

glShaderEXT(floor)
glNormal3f(0, 1, 0)
glBegin(GL_QUADS)                   # 8 x 12 units at y = 0; boards of 0.25 units
for s, t in ((0, 0), (1, 0), (1, 1), (0, 1)):
    glTexCoord2f(3.2 * s, 4.8 * t)
    glVertex3f(8 * s - 4, 0, 3 - 12 * t)
glEnd()

if __name__ == "__main__":
    frame = glFinish()
    frame.save("wood_planks.png")
    print(frame.summary())

"""A wooden floor (seed Figure 1c): one large quad of planks.pf seen at a low
angle, its boards showing parts of one wood image in texture memory
(scenes.images.wood, generated here).  Lit by scenes.setup's ambient and
distant light.  See scenes/brick_wall.py for how scene files are run.
"""
from sim.gl import *
from scenes.images import wood
from scenes.setup import ambient_and_sun, quad, texture, view

if __name__ == "__main__":
    Context(640, 512, variant="fast")
woodmap = texture(wood())

glLoadExtensionCodeEXT("planks.pf")
floor = glNewShaderEXT("planks")
glBoundMaterialEXT(GL_FRONT, "woodmap", woodmap)
glEndShaderEXT()

view(eye=(0.4, 1.6, 3.2), center=(0, 0, -1.5), fovy=45, near=0.3, far=30,
     clear=(0.1, 0.09, 0.08))
ambient_and_sun(direction=(-0.6, 0.9, -0.4))

glShaderEXT(floor)
glNormal3f(0, 1, 0)
quad(lambda s, t: (8 * s - 4, 0, 3 - 12 * t),          # 8 x 12 units at y = 0,
     lambda s, t: (3.2 * s, 4.8 * t))                  # boards of 0.25 units

if __name__ == "__main__":
    frame = glFinish()
    frame.save("wood_planks.png")
    print(frame.summary())

"""A brick wall: one quad of brick.pf (seed Figure 3) lit by an ambient light and a
point light, seen at a slight angle.

A scene file is a short Python program using sim.gl on the current context:
``pfman render scenes/brick_wall.py -o wall.png [--size 640x512]`` makes the
context (size, samples, nodes), runs this file, calls glFinish and saves the
frame.  Run on its own (``python scenes/brick_wall.py``) it makes a 640x512
context itself and writes brick_wall.png.
"""
from sim.gl import *

if __name__ == "__main__":
    Context(640, 512)
width, height = glGetIntegerv(GL_VIEWPORT)[2:]

glLoadExtensionCodeEXT("brick.pf")
glLoadExtensionCodeEXT("ambientlight.pf")
glLoadExtensionCodeEXT("pointlight.pf")
brick = glNewShaderEXT("brick")
glEndShaderEXT()

glClearColor(0.05, 0.05, 0.1, 1)
glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
glEnable(GL_DEPTH_TEST)
glMatrixMode(GL_PROJECTION)
glLoadIdentity()
gluPerspective(40, width / height, 0.5, 20)
glMatrixMode(GL_MODELVIEW)
glLoadIdentity()
gluLookAt(0.9, 0.3, 4.2, 0, 0, 0, 0, 1, 0)

ambient = glNewLightEXT("ambientlight")
glLightfv(ambient, "intensity", 0.2)
glEnable(ambient)
lamp = glNewLightEXT("pointlight")
glLightfv(lamp, "intensity", 6.0)
glLightfv(lamp, "from", (-1.0, 1.5, 2.0))          # world coordinates, as GL_POSITION
glEnable(lamp)

glShaderEXT(brick)
glNormal3f(0, 0, 1)
glBegin(GL_QUADS)                                   # 4 x 2.4 units; s, t in brick units
glTexCoord2f(0, 0)
glVertex3f(-2.0, -1.2, 0)
glTexCoord2f(2.0, 0)
glVertex3f(2.0, -1.2, 0)
glTexCoord2f(2.0, 1.2)
glVertex3f(2.0, 1.2, 0)
glTexCoord2f(0, 1.2)
glVertex3f(-2.0, 1.2, 0)
glEnd()

if __name__ == "__main__":
    frame = glFinish()
    frame.save("brick_wall.png")
    print(frame.summary())

"""A simple brick wall: one quad of brick.pf (seed Figure 3) lit by an ambient light
and a point light, seen at a slight angle -- the scene of benchmarks/bench_frame.py
(beside bench_brick's region of the same shader).

A scene file is a short Python program using sim.gl on the current context:
``pfman render scenes/brick_wall.py -o wall.png [--size 640x512]`` makes the
context (size, samples, nodes), runs this file, calls glFinish and saves the
frame.  Run on its own (``python scenes/brick_wall.py``) it makes a 640x512
context itself and writes brick_wall.png.
"""
from sim.gl import *
from scenes.setup import quad, view

if __name__ == "__main__":
    Context(640, 512)
glLoadExtensionCodeEXT("brick.pf")
glLoadExtensionCodeEXT("ambientlight.pf")
glLoadExtensionCodeEXT("pointlight.pf")
brick = glNewShaderEXT("brick")
glEndShaderEXT()

view(eye=(0.9, 0.3, 4.2), center=(0, 0, 0))

ambient = glNewLightEXT("ambientlight")
glLightfv(ambient, "intensity", 0.2)
glEnable(ambient)
lamp = glNewLightEXT("pointlight")
glLightfv(lamp, "intensity", 6.0)
glLightfv(lamp, "from", (-1.0, 1.5, 2.0))          # world coordinates, as GL_POSITION
glEnable(lamp)

glShaderEXT(brick)
glNormal3f(0, 0, 1)
quad(lambda s, t: (4.0 * s - 2.0, 2.4 * t - 1.2, 0),   # 4 x 2.4 units; s, t in brick units
     lambda s, t: (2.0 * s, 1.2 * t))

if __name__ == "__main__":
    frame = glFinish()
    frame.save("simple_brick.png")
    print(frame.summary())

"""Seed Figure 4: the Mandelbrot set computed with floating point (left,
mandelbrot_float.pf) and with fixed point (right, mandelbrot_fixed.pf), the
same window of the complex plane in both.  Each half of the viewport's width
holds one quad, half as tall as it is wide (square pixels), centred
vertically: at 256x64 each is exactly one 128x64 region.

Module variables a caller may set before running the file (defaults in
scenes.figure4: a boundary point, and a window where binary32 has visibly run
out of bits and fixed<32,29> has not): ``CENTER`` (re, im) -- give multiples
of 2^-29, exact in fixed<32,29> (the float shader rounds them to binary32,
which is part of what it gets wrong); ``WIDTH`` the window's width in the
complex plane; ``ITERATIONS``.  No lights: the shaders are unlit.  See
scenes/brick_wall.py for how scene files are run.
"""
from sim.gl import *
from scenes import figure4
from scenes.setup import quad

if __name__ == "__main__":
    Context(640, 512)
width, height = glGetIntegerv(GL_VIEWPORT)[2:]
CENTER = globals().get("CENTER", figure4.CENTER)
WIDTH = globals().get("WIDTH", figure4.WIDTH)
ITERATIONS = globals().get("ITERATIONS", figure4.ITERATIONS)

glLoadExtensionCodeEXT("mandelbrot_float.pf")
glLoadExtensionCodeEXT("mandelbrot_fixed.pf")
shaders = []
for name in ("mandelbrot_float", "mandelbrot_fixed"):
    shaders.append(glNewShaderEXT(name))
    glBoundMaterialEXT(GL_FRONT, "center_x", CENTER[0])
    glBoundMaterialEXT(GL_FRONT, "center_y", CENTER[1])
    glBoundMaterialEXT(GL_FRONT, "zoom", WIDTH / 2)
    glBoundMaterialEXT(GL_FRONT, "max_iterations", ITERATIONS)
    glEndShaderEXT()

glClearColor(0.08, 0.08, 0.1, 1)
glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
glMatrixMode(GL_PROJECTION)
glLoadIdentity()
glOrtho(0, width, 0, height, -1, 1)          # window coordinates
glMatrixMode(GL_MODELVIEW)
glLoadIdentity()
half = width / 2
top = (height + half / 2) / 2
for k, shader in enumerate(shaders):
    glShaderEXT(shader)
    quad(lambda s, t: (half * (k + s), top - half / 2 * (1 - t), 0),
         lambda s, t: (s, 0.25 + t / 2))     # s over [0, 1], t over [1/4, 3/4]

if __name__ == "__main__":
    frame = glFinish()
    frame.save("mandelbrot.png")
    print(frame.summary())

"""A bowling scene (seed Figure 1f): ten pins of bowlingpin.pf -- lathe surfaces
(scenes.lathe) with a decal texture, the red neck stripes and crown of
scenes.images.pin_decal, generated here -- standing on a lane of narrow
maple boards (an instance of planks.pf with its own bound values), the pit
dark behind them.  Units are inches.  Lit by scenes.setup's ambient and
distant light.  See scenes/brick_wall.py for how scene files are run.
"""
from sim.gl import *
from scenes.images import pin_decal, wood
from scenes.lathe import bowling_pin, draw_lathe
from scenes.setup import ambient_and_sun, quad, texture, view

if __name__ == "__main__":
    Context(640, 512, variant="fast")
rgb, mask = pin_decal()
decal, decal_mask = texture(rgb), texture(mask)
maple = texture(wood())

glLoadExtensionCodeEXT("bowlingpin.pf")
glLoadExtensionCodeEXT("planks.pf")
pin = glNewShaderEXT("bowlingpin")
glBoundMaterialEXT(GL_FRONT, "decal", decal)
glBoundMaterialEXT(GL_FRONT, "decal_mask", decal_mask)
glEndShaderEXT()
lane = glNewShaderEXT("planks")
glBoundMaterialEXT(GL_FRONT, "woodmap", maple)
glBoundMaterialEXT(GL_FRONT, "plank_width", 1.0)      # boards about an inch wide
glBoundMaterialEXT(GL_FRONT, "plank_length", 60.0)
glBoundMaterialEXT(GL_FRONT, "gap", 0.03)
glBoundMaterialEXT(GL_FRONT, "wood_width", 6.0)
glBoundMaterialEXT(GL_FRONT, "Ks", 0.4)
glEndShaderEXT()

view(eye=(8, 16, 70), center=(0, 9, -14), fovy=30, near=5, far=400, clear=(0.03, 0.03, 0.04))
ambient_and_sun(ambient=0.35, intensity=1.25, direction=(-0.4, 1.0, 0.8))

glShaderEXT(lane)
glNormal3f(0, 1, 0)
quad(lambda s, t: (42 * s - 21, 0, 60 - 120 * t),      # 42 inches wide, from the camera
     lambda s, t: (42 * s, 120 * t))                   # to the pit

glShaderEXT(pin)
profile = bowling_pin(20)
for row in range(4):                     # the triangle of ten pins, 12 inches apart
    for k in range(row + 1):
        glPushMatrix()
        glTranslatef(12 * (k - row / 2), 0, -10.392304845413264 * row)
        draw_lathe(profile, 24)
        glPopMatrix()

if __name__ == "__main__":
    frame = glFinish()
    frame.save("bowling_pin.png")
    print(frame.summary())

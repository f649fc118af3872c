"""A bowling scene (seed Figure 1f): ten pins of bowlingpin.pf -- lathe surfaces
(scenes.lathe) with a decal texture, the red neck stripes and crown of
scenes.images.pin_decal, generated here -- standing on a lane of narrow
maple boards (an instance of planks.pf with its own bound values), the pit
dark behind them.  Units are inches.  Lit by scenes.lighting's ambient and
distant light.  See scenes/brick_wall.py for how scene files are run.
"""
from sim.gl import *
from scenes.images import pin_decal, wood
from scenes.lathe import bowling_pin, draw_lathe
from scenes.lighting import ambient_and_sun

if __name__ == "__main__":
    Context(640, 512, variant="fast")
width, height = glGetIntegerv(GL_VIEWPORT)[2:]


def texture(image, fmt):
    name = glGenTextures(1)
    glBindTexture(GL_TEXTURE_2D, name)
    glTexImage2D(GL_TEXTURE_2D, 0, fmt, image.shape[1], image.shape[0], 0, fmt,
                 GL_UNSIGNED_BYTE, image)
    return name


rgb, mask = pin_decal()
decal, decal_mask = texture(rgb, GL_RGB), texture(mask, GL_LUMINANCE)
maple = texture(wood(), GL_RGB)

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

glClearColor(0.03, 0.03, 0.04, 1)
glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
glEnable(GL_DEPTH_TEST)
glMatrixMode(GL_PROJECTION)
glLoadIdentity()
gluPerspective(30, width / height, 5, 400)
glMatrixMode(GL_MODELVIEW)
glLoadIdentity()
gluLookAt(8, 16, 70, 0, 9, -14, 0, 1, 0)
ambient_and_sun(ambient=0.35, intensity=1.25, direction=(-0.4, 1.0, 0.8))

glShaderEXT(lane)
glNormal3f(0, 1, 0)
glBegin(GL_QUADS)                        # 42 inches wide, from the camera to the pit
for s, t in ((0, 0), (1, 0), (1, 1), (0, 1)):
    glTexCoord2f(42 * s, 120 * t)
    glVertex3f(42 * s - 21, 0, 60 - 120 * t)
glEnd()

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

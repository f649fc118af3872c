"""A shadow map rendered by the machine (our EXT pair, sim.gl.shadowpass): a
square hovers over a floor, both matte.pf, lit by an ambient light and a
point light whose shadow() map is drawn first in a depth pass from the
light (glBeginShadowMapEXT / glEndShadowMapEXT) into a texture object the
light's ``shadowname`` names.  Not one of the seed's pictures (the seed has
no shadow maps); run it as the other scene files (scenes/brick_wall.py).
"""
from sim.gl import *
from scenes.setup import quad, view

#: A point light dimmed by the fraction of its shadow map's taps in shadow.
SHADOW_LIGHT = """
light shadowpoint(float intensity = 1; color lightcolor = 1;
                  point from = point (0, 0, 0);
                  string shadowname = ""; float samples = 4; float blur = 0.004;
                  float bias = 0.01)
{
    illuminate(from) {
        Cl = intensity * lightcolor / (L . L);
        if (shadowname != "")
            Cl *= 1 - shadow(shadowname, Ps, "samples", samples, "blur", blur, "bias", bias);
    }
}
"""
LIGHT = (1.6, 3.2, 1.2)

if __name__ == "__main__":
    Context(640, 512, variant="fast")
glLoadExtensionCodeEXT("matte.pf")
glLoadExtensionCodeEXT("ambientlight.pf")
glLoadExtensionCodeEXT(SHADOW_LIGHT)
floor = glNewShaderEXT("matte")
glBoundMaterialEXT(GL_FRONT, "Kd", 0.8)
glEndShaderEXT()


def draw() -> None:
    glShaderEXT(floor)
    glColor3f(0.75, 0.72, 0.65)
    glNormal3f(0, 1, 0)
    quad(lambda s, t: (6 * s - 3, 0, 3 - 6 * t))
    glColor3f(0.7, 0.2, 0.15)
    quad(lambda s, t: (0.9 * s - 0.45, 0.9, 0.45 - 0.9 * t))


view(eye=(0, 3.5, 5.0), center=(0, 0, -0.3), fovy=45, near=0.5, far=30,
     clear=(0.08, 0.08, 0.1))
shadow_map = glGenTextures(1)
glBeginShadowMapEXT(shadow_map, 256, 256)         # the camera's view is the shading space
glMatrixMode(GL_PROJECTION)
glLoadIdentity()
gluPerspective(100, 1, 0.5, 20)
glMatrixMode(GL_MODELVIEW)
glLoadIdentity()
gluLookAt(*LIGHT, 0, 0, 0, 0, 1, 0)
draw()
glEndShadowMapEXT()                               # the camera's matrices are back

ambient = glNewLightEXT("ambientlight")
glLightfv(ambient, "intensity", 0.2)
glEnable(ambient)
lamp = glNewLightEXT("shadowpoint")
glLightfv(lamp, "intensity", 14.0)
glLightfv(lamp, "from", LIGHT)                    # world coordinates: after the view
glLightfv(lamp, "shadowname", shadow_map)
glEnable(lamp)
draw()

if __name__ == "__main__":
    frame = glFinish()
    frame.save("shadow_demo.png")
    print(frame.summary())

"""The light set of the picture scenes: one ambient light and one distant light.

The seed does not say which lights its Table 1 was measured with; a real-time
OpenGL application would typically light with an ambient term and an infinite
(directional) light, so every picture scene uses ``ambient_and_sun``: the
corpus lights ambientlight.pf and distantlight.pf (RenderMan's, one colour
each).  ``direction`` is where the light comes from, in world coordinates:
call it after the viewing transform (glLightfv transforms by the modelview).
"""
from sim.gl import glEnable, glLightfv, glLoadExtensionCodeEXT, glNewLightEXT


def ambient_and_sun(ambient: float = 0.25, intensity: float = 0.95,
                    direction=(-0.5, 0.8, 0.6)) -> tuple:
    """Create and enable the two lights; returns their light IDs."""
    glLoadExtensionCodeEXT("ambientlight.pf")
    glLoadExtensionCodeEXT("distantlight.pf")
    amb = glNewLightEXT("ambientlight")
    glLightfv(amb, "intensity", ambient)
    glEnable(amb)
    sun = glNewLightEXT("distantlight")
    glLightfv(sun, "intensity", intensity)
    glLightfv(sun, "from", tuple(direction))
    glLightfv(sun, "to", (0.0, 0.0, 0.0))
    glEnable(sun)
    return amb, sun

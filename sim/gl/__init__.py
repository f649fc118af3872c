"""sim.gl: the OpenGL-style API of the PixelFlow machine (seed 4) and its EXT calls.

    from sim.gl import *
    ctx = Context(640, 512, shading_nodes=4)
    glLoadExtensionCodeEXT("brick.pf")
    brick = glNewShaderEXT("brick"); glEndShaderEXT()
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
    glShaderEXT(brick)
    glBegin(GL_QUADS); ...; glEnd()
    frame = glFinish()            # sim.framebuffer.Frame
    frame.save("wall.png")

Modules, the way the data flows: ``context`` (the state; ``transform``
matrices, ``vertices`` primitives and set-up, ``ext`` materials, lights,
textures and the EXT calls, ``shaders`` loaded functions and instances,
``shadowpass`` the depth pass glBeginShadowMapEXT / glEndShadowMapEXT),
``frame`` (glFinish: sim.rendering_node -> sim.compose -> sim.shading_node ->
sim.framebuffer, and the executors), ``api`` (the module-level functions),
``constants``, ``hostmath``, ``errors``.
"""
from .constants import *  # noqa: F401,F403
from . import constants
from .api import *  # noqa: F401,F403
from .api import NAMES as _NAMES
from .context import Context, current
from .errors import GLError
from .frame import InlineExecutor

__all__ = (["Context", "current", "GLError", "InlineExecutor"] + list(_NAMES)
           + [n for n in dir(constants) if n.startswith("GL_")])

"""``sim.gl.Context``: one PixelFlow machine and its OpenGL state.

    ctx = sim.gl.Context(640, 512, samples=1, render_nodes=1, shading_nodes=4,
                         engine="fast", executor=None, workers=None)

A new context becomes the current one (``make_current()`` switches); the
module-level functions of ``sim.gl`` act on the current context and have
PyOpenGL's names and argument order.  ``glFinish()`` shades what was drawn
since the last ``glClear`` and returns a ``sim.framebuffer.Frame``; what was
drawn stays until the next glClear (glFinish again renders it again, with the
lights and bound values in effect then).  ``close()`` stops the context's
process pool (if it started one).

Parameters: ``samples`` image samples per pixel (1, 4 or 16: a regular n x n
grid, blended after shading, seed 5.1); ``render_nodes`` and
``shading_nodes`` (seed 5.1); ``engine`` the fixedfloat engine of the shading
nodes ("fast" or "microcode": same bits, same cycles); ``variant`` mathlib's
variant for every shader ("exact" or "fast", seed 6.1.4); ``executor`` and
``workers`` (sim.gl.frame); ``region`` the region size in samples (default
128 x 64, the seed's; smaller only for tests: cycles do not depend on it);
``node_seed`` the seed of the triangle-to-node assignment; ``progress`` a
callable ``(regions done, regions)`` called while regions shade;
``keep_samples`` keeps every sample's shaded colour in ``Frame.samples``
(binary32, unclamped: sim.framebuffer).

State choices where OpenGL leaves room or the machine differs (the rest is
OpenGL 1.x's): the depth test and glDepthFunc in effect at glFinish apply to
the whole frame -- the composition network compares one way per frame --
and with GL_DEPTH_TEST disabled the last primitive drawn wins; GL_EQUAL and
GL_NOTEQUAL have no closest-first composition and raise at glFinish.
``glClear`` without GL_DEPTH_BUFFER_BIT raises (the depth and colour of the
machine's regions are always cleared together).  The viewport, matrices and
colours at glBegin / glVertex apply to each primitive, as in OpenGL.
"""
from __future__ import annotations

import math

from ..raster import REGION_H, REGION_W, SampleGrid
from .constants import (GL_BACK, GL_CCW, GL_COLOR_BUFFER_BIT, GL_COLOR_MATERIAL, GL_CULL_FACE,
                        GL_CW, GL_DEPTH_BUFFER_BIT, GL_DEPTH_TEST, GL_FRONT, GL_FRONT_AND_BACK,
                        GL_LESS, GL_LIGHTING, GL_MATRIX_MODE, GL_MODELVIEW_MATRIX, GL_NORMALIZE,
                        GL_PROJECTION_MATRIX, GL_TEXTURE_2D, GL_TEXTURE_MATRIX, GL_VIEWPORT,
                        DEPTH_FUNC_NAMES, GL_MODELVIEW, GL_PROJECTION, GL_TEXTURE)
from .errors import GLError
from .ext import ShadingState
from .hostmath import to_column_major
from .transform import TransformState
from .vertices import VertexState

CAPABILITIES = (GL_DEPTH_TEST, GL_LIGHTING, GL_CULL_FACE, GL_COLOR_MATERIAL, GL_NORMALIZE,
                GL_TEXTURE_2D)
_current = None


def current() -> "Context":
    if _current is None:
        raise GLError("sim.gl", None, "no current context: create one with "
                      "sim.gl.Context(width, height)")
    return _current


class Context(TransformState, VertexState, ShadingState):
    """One machine and its state (module doc)."""

    def __init__(self, width: int, height: int, *, samples: int = 1, render_nodes: int = 1,
                 shading_nodes: int = 1, engine: str = "fast", executor=None,
                 workers: int | None = None, variant: str = "exact",
                 region: tuple = (REGION_W, REGION_H), node_seed: int = 0, progress=None,
                 keep_samples: bool = False):
        for name, v in (("width", width), ("height", height), ("render_nodes", render_nodes),
                        ("shading_nodes", shading_nodes)):
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise GLError("Context", v, f"{name} must be a positive integer")
        if engine not in ("fast", "microcode"):
            raise GLError("Context", engine, "engine must be 'fast' or 'microcode'")
        if variant not in ("exact", "fast"):
            raise GLError("Context", variant, "variant must be 'exact' or 'fast'")
        self.width, self.height = width, height
        self.grid = SampleGrid(width, height, samples)
        try:
            self.grid.n
        except ValueError as e:
            raise GLError("Context", samples, str(e)) from None
        self.samples, self.render_nodes, self.shading_nodes = samples, render_nodes, shading_nodes
        self.engine, self.variant = engine, variant
        self.region_w, self.region_h = (int(x) for x in region)
        if self.region_w % self.grid.n or self.region_h % self.grid.n:
            raise GLError("Context", region, f"a region must hold whole pixels of "
                          f"{self.grid.n}x{self.grid.n} samples")
        self.node_seed, self.progress = node_seed, progress
        self.keep_samples = bool(keep_samples)
        from .frame import as_executor, default_workers
        self._executor = as_executor(executor)
        self._own_pool = None
        self.workers = workers or (getattr(self._executor, "_max_workers", None)
                                   or default_workers())
        self.viewport = (0, 0, width, height)
        self.clear_color = (0.0, 0.0, 0.0, 0.0)
        self.clear_depth = 1.0
        self.depth_func = GL_LESS
        self.cull_face, self.front_face = GL_BACK, GL_CCW
        self.capabilities = set()
        self.last_view = None
        self._begin = None
        self._init_transform()
        self._init_vertices()
        self._init_shading()
        self.make_current()

    # -- context ------------------------------------------------------
    def make_current(self) -> "Context":
        global _current
        _current = self
        return self

    def shading_executor(self):
        if self._executor is not None:
            return self._executor
        if self._own_pool is None:
            import concurrent.futures as cf
            self._own_pool = cf.ProcessPoolExecutor(max_workers=self.workers)
        return self._own_pool

    def close(self) -> None:
        if self._own_pool is not None:
            self._own_pool.shutdown()
            self._own_pool = None

    # -- state --------------------------------------------------------
    def enabled(self, cap) -> bool:
        return cap in self.capabilities

    def _capability(self, call: str, cap, on: bool) -> None:
        self._outside_begin(call)
        if cap in self.lights:
            self.lights[cap].enabled = on
        elif cap in CAPABILITIES:
            (self.capabilities.add if on else self.capabilities.discard)(cap)
        else:
            raise GLError(call, cap, "is neither a capability the machine models "
                          "(GL_DEPTH_TEST, GL_LIGHTING, GL_CULL_FACE, GL_COLOR_MATERIAL, "
                          "GL_NORMALIZE, GL_TEXTURE_2D) nor a light ID")

    def glEnable(self, cap) -> None:
        """Enable a capability or a light (GL_LIGHTi or a glNewLightEXT ID)."""
        self._capability("glEnable", cap, True)

    def glDisable(self, cap) -> None:
        self._capability("glDisable", cap, False)

    def glIsEnabled(self, cap) -> bool:
        if cap in self.lights:
            return self.lights[cap].enabled
        return cap in self.capabilities

    def glViewport(self, x, y, width, height) -> None:
        self._outside_begin("glViewport")
        if width <= 0 or height <= 0:
            raise GLError("glViewport", (width, height), "needs a positive width and height")
        self.viewport = (int(x), int(y), int(width), int(height))

    def glClearColor(self, r, g, b, a) -> None:
        vals = [float(v) for v in (r, g, b, a)]
        self.clear_color = tuple(min(max(v, 0.0), 1.0) for v in vals)

    def glClearDepth(self, depth) -> None:
        d = float(depth)
        if not math.isfinite(d):
            raise GLError("glClearDepth", depth, "needs a finite depth")
        self.clear_depth = min(max(d, 0.0), 1.0)

    def glDepthFunc(self, func) -> None:
        if func not in DEPTH_FUNC_NAMES:
            raise GLError("glDepthFunc", func, "is not a depth function (GL_LESS, ...)")
        self.depth_func = func

    def glCullFace(self, mode) -> None:
        if mode not in (GL_FRONT, GL_BACK, GL_FRONT_AND_BACK):
            raise GLError("glCullFace", mode, "expected GL_FRONT, GL_BACK or GL_FRONT_AND_BACK")
        self.cull_face = mode

    def glFrontFace(self, mode) -> None:
        if mode not in (GL_CW, GL_CCW):
            raise GLError("glFrontFace", mode, "expected GL_CW or GL_CCW")
        self.front_face = mode

    def glClear(self, mask) -> None:
        """Start a new frame: forget what was drawn (colour and depth together)."""
        self._outside_begin("glClear")
        if not mask & GL_DEPTH_BUFFER_BIT or not mask & GL_COLOR_BUFFER_BIT:
            raise GLError("glClear", mask, "clears colour and depth together on this machine: "
                          "pass GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT")
        self.batches = []
        self._seq = 0
        self.last_view = None

    def glGetIntegerv(self, pname):
        if pname == GL_VIEWPORT:
            return tuple(self.viewport)
        if pname == GL_MATRIX_MODE:
            return self.matrix_mode
        raise GLError("glGetIntegerv", pname, "expected GL_VIEWPORT or GL_MATRIX_MODE")

    def glGetFloatv(self, pname):
        which = {GL_MODELVIEW_MATRIX: GL_MODELVIEW, GL_PROJECTION_MATRIX: GL_PROJECTION,
                 GL_TEXTURE_MATRIX: GL_TEXTURE}.get(pname)
        if which is None:
            raise GLError("glGetFloatv", pname, "expected GL_MODELVIEW_MATRIX, "
                          "GL_PROJECTION_MATRIX or GL_TEXTURE_MATRIX")
        return to_column_major(self.matrix(which))

    def glFlush(self) -> None:
        """Nothing to do: primitives are set up as they are drawn."""

    def glFinish(self):
        """Shade what was drawn since glClear; returns the Frame."""
        self._outside_begin("glFinish")
        from .frame import render
        return render(self)

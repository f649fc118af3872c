"""The depth pass: ``glBeginShadowMapEXT`` / ``glEndShadowMapEXT`` render a
shadow map (sim.maps.ShadowMap) into texture memory with the machine.

    view(camera)                               # the camera's projection and view
    glBeginShadowMapEXT(tex, 256, 256)         # tex from glGenTextures
    glMatrixMode(GL_PROJECTION); glLoadIdentity(); gluPerspective(...)   # the light's
    glMatrixMode(GL_MODELVIEW); glLoadIdentity(); gluLookAt(light, ...)  # camera
    draw_scene()
    glEndShadowMapEXT()                        # the camera's matrices are back
    glBoundMaterialEXT(GL_FRONT, "shadowname", tex)   # or glLightfv(lamp, ...)
    draw_scene(); glFinish()

(The calls are ours: the seed has no shadow maps.)

Contract
--------
* ``glBeginShadowMapEXT(texture, width, height)`` starts a depth pass into
  texture object ``texture`` (a positive integer, as glBindTexture takes) at
  ``width`` x ``height`` texels.  It records the modelview current at the
  call as the *shading space* E: the eye space the frame's shaders compute
  in (load the camera's view first, as for glLightfv positions).  It saves
  the matrix stacks, the matrix mode and the viewport, and sets the viewport
  to (0, 0, width, height).
* Primitives drawn until ``glEndShadowMapEXT`` go through the rendering
  nodes as any other (the modelview and projection at each vertex, clipping,
  snapping, the fill rule, glCullFace; sim.raster) but into the depth pass
  only: they are not part of the frame being drawn, keep no vertex
  parameters, and are numbered on their own (the frame's triangle numbers and
  node assignment are the same as without the pass).
* ``glEndShadowMapEXT()`` takes the projection P and modelview V current at
  the call as the light's camera, rasterises the pass (every rendering node
  of the context, merged by the composition network, sim.compose; no shading
  node runs, so the pass adds no PE cycles and is not part of any Frame),
  puts the map in texture memory under the texture's number (as a string:
  the name a shader's string parameter takes) and restores the stacks, the
  matrix mode and the viewport saved by glBeginShadowMapEXT.
* What is stored: texel (column i, row j), row 0 at the bottom (window y up,
  so t = 0 is row 0 as sim.maps reads it), holds the depth at the texel's
  centre (i + 1/2, j + 1/2) in window coordinates: the window depth z_w =
  (z/w + 1) / 2 of the closest triangle there (depth test GL_LESS whatever
  glDepthFunc says, one sample per texel), the binary32 value the
  composition network carries (sim.raster); 1 (the far plane) where nothing
  was drawn.
* The matrix: ``M = B P V E^-1`` with B = the bias taking NDC (-1..1) to
  (s, t, z_w) (0..1: 1/2 x + 1/2 per coordinate), computed exactly in
  rationals from the binary64 matrices and rounded once per element to
  binary64, stored transposed for RenderMan's row vectors: (x, y, z, w) = (P,
  1) M, s = x/w, t = y/w, depth z/w (sim.maps).  The lookup rounds each
  element to binary32 (sim.maps.ShadowLookup).  A point is in the light's
  view exactly when the shading space E maps the same world to eye space as
  the camera's modelview does: draw the scene with the same model
  transforms in both passes.
* Texture memory counts 4 bytes per texel (binary32 depth) against the 64 MB.
* Errors (GLError, nothing changed): a texture that is not a positive
  integer; a width or height that is not a positive integer; a map that does
  not fit in texture memory (checked at both calls: glTexImage2D may fill
  it during the pass); glBeginShadowMapEXT inside a pass (nesting) or
  glEndShadowMapEXT without one; glClear, glFinish and glViewport inside a
  pass; a projection at glEndShadowMapEXT or a shading space E that is
  singular.
"""
from __future__ import annotations

from fractions import Fraction

import numpy as np

from ..compose import MapLayout, compose
from ..maps import ShadowMap
from ..raster import SampleGrid, Triangles, region_origin, region_samples
from ..rendering_node import Geometry, RenderSetup, bin_geometry, render_region
from . import hostmath as hm
from .constants import GL_MODELVIEW, GL_PROJECTION, GL_TEXTURE, TEXTURE_MEMORY_BYTES
from .errors import GLError

#: NDC (-1..1) to map coordinates and window depth (0..1), column vectors.
BIAS = (0.5, 0.0, 0.0, 0.5,
        0.0, 0.5, 0.0, 0.5,
        0.0, 0.0, 0.5, 0.5,
        0.0, 0.0, 0.0, 1.0)
DEPTH_BYTES = 4
_STACKS = (GL_MODELVIEW, GL_PROJECTION, GL_TEXTURE)


class DepthPass:
    """One depth pass in progress (module doc)."""

    def __init__(self, texture: int, width: int, height: int, eye: tuple, saved: dict):
        self.texture, self.width, self.height = texture, width, height
        self.eye, self.saved = eye, saved
        self.batches: list = []
        self.seq = 0


def _positive_int(call: str, value, what: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise GLError(call, None, f"{what} {value!r} is not valid: expected a positive integer")
    return int(value)


def map_matrix(projection, modelview, eye) -> tuple | None:
    """``B P V E^-1`` (module doc) transposed for row vectors, 16 binary64
    row by row; None when E is singular."""
    inv = hm.inverse_exact(eye)
    if inv is None:
        return None

    def mul(a, b):
        return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]

    def rows(m):
        return [[Fraction(m[4 * i + j]) for j in range(4)] for i in range(4)]

    m = mul(mul(mul(rows(BIAS), rows(projection)), rows(modelview)), inv)
    return tuple(float(m[j][i]) for i in range(4) for j in range(4))


def depth_image(batches: list, width: int, height: int, render_nodes: int, node_seed: int,
                region: tuple) -> np.ndarray:
    """The (height, width) binary32 window depths of a pass's triangles, row 0
    at the bottom (module doc): rendering nodes and composition per region."""
    from ..rendering_node import assign_nodes
    grid = SampleGrid(width, height, 1)
    rw, rh = region
    image = np.ones((height, width), dtype=np.float32)          # top row first
    if not batches:
        return image[::-1].copy()
    tris = Triangles.concat([b["tris"] for b in batches])
    shader = np.ones(len(tris), dtype=np.int64)
    geo = Geometry(tris, shader, np.arange(len(tris)),
                   assign_nodes(tris.seq, render_nodes, node_seed), {1: {}})
    layouts = {1: MapLayout(1, ())}
    setup = RenderSetup(layouts, grid, render_nodes, "LESS", 1.0, rw, rh)
    bins = bin_geometry(geo, setup)
    nx, ny = grid.region_counts(rw, rh)
    for index in range(nx * ny):
        rows = bins.get(index)
        if rows is None:
            continue
        transfers = render_region(geo.subset(rows), setup, index)
        for t in transfers:               # no vertex parameters: zero-width payloads
            t.maps = {s: (lanes, np.zeros((len(lanes), 0), dtype=np.uint8))
                      for s, (lanes, _) in t.maps.items()}
        merged = compose(transfers, layouts, region_samples(grid, index, rw, rh))
        x0, y0 = region_origin(grid, index, rw, rh)
        z = merged.z.reshape(rh, rw)
        w, h = min(rw, width - x0), min(rh, height - y0)
        image[y0:y0 + h, x0:x0 + w] = z[:h, :w]
    return image[::-1].copy()


class ShadowPassState:
    """Mixin: glBeginShadowMapEXT / glEndShadowMapEXT (module doc)."""

    def _init_shadow_pass(self) -> None:
        self.depth_pass: DepthPass | None = None

    def _outside_depth_pass(self, call: str) -> None:
        if self.depth_pass is not None:
            raise GLError(call, None, f"is not allowed inside a depth pass (texture "
                          f"{self.depth_pass.texture}: call glEndShadowMapEXT first)")

    def _check_fits(self, call: str, texture: int, w: int, h: int) -> None:
        nbytes = w * h * DEPTH_BYTES
        old = self.texture_objects.get(texture, (None, 0))[1]
        if self.texture_bytes - old + nbytes > TEXTURE_MEMORY_BYTES:
            raise GLError(call, (w, h), f"texture memory exceeded: this depth map needs "
                          f"{nbytes} bytes, {self.texture_bytes - old} of "
                          f"{TEXTURE_MEMORY_BYTES} (64 MB) are in use")

    def glBeginShadowMapEXT(self, texture, width, height) -> None:
        """Start a depth pass into texture object ``texture``, ``width`` x
        ``height`` texels; the current modelview is the shading space."""
        call = "glBeginShadowMapEXT"
        self._outside_begin(call)
        if self.depth_pass is not None:
            raise GLError(call, texture, f"called inside the depth pass of texture "
                          f"{self.depth_pass.texture} (depth passes do not nest: call "
                          f"glEndShadowMapEXT first)")
        if isinstance(texture, bool) or not isinstance(texture, (int, np.integer)) \
                or texture < 1:
            raise GLError(call, None, f"{texture!r} is not a texture object: expected a "
                          f"positive integer (a name from glGenTextures)")
        w = _positive_int(call, width, "width")
        h = _positive_int(call, height, "height")
        self._check_fits(call, int(texture), w, h)
        if hm.inverse_exact(self.modelview) is None:
            raise GLError(call, "GL_MODELVIEW", "the modelview matrix (the shading space) is "
                          "singular")
        saved = {"stacks": {m: list(self.stacks[m]) for m in _STACKS},
                 "mode": self.matrix_mode, "viewport": self.viewport,
                 "seq": self._seq}
        self.depth_pass = DepthPass(int(texture), w, h, self.modelview, saved)
        self.viewport = (0, 0, w, h)
        self._seq = 0

    def glEndShadowMapEXT(self) -> None:
        """Render the depth pass and put its ShadowMap in texture memory."""
        call = "glEndShadowMapEXT"
        self._outside_begin(call)
        dp = self.depth_pass
        if dp is None:
            raise GLError(call, None, "without glBeginShadowMapEXT")
        if hm.inverse_exact(self.projection) is None:
            raise GLError(call, "GL_PROJECTION", "the light's projection matrix is singular")
        self._check_fits(call, dp.texture, dp.width, dp.height)   # textures loaded since
        matrix = map_matrix(self.projection, self.modelview, dp.eye)
        depth = depth_image(dp.batches, dp.width, dp.height, self.render_nodes,
                            self.node_seed, (self.region_w, self.region_h))
        self.texture_objects[dp.texture] = (ShadowMap(depth, matrix),
                                            dp.width * dp.height * DEPTH_BYTES)
        saved = dp.saved
        self.stacks = {m: list(s) for m, s in saved["stacks"].items()}
        self.matrix_mode, self.viewport, self._seq = saved["mode"], saved["viewport"], \
            saved["seq"]
        self.depth_pass = None

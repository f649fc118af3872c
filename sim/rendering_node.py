"""Rendering nodes: each rasterises its share of the triangles, region by region.

Seed 5.1: each rendering node is responsible for an effectively random subset
of the primitives; it handles one 128x64 region of samples at a time and sends
it into the composition network.  ``assign_nodes(seq, nodes, seed)`` picks a
triangle's node from its submission number with a fixed integer hash
(splitmix64), so the split is the same on every run and independent of how
many triangles follow.

``Geometry`` is a frame's set-up triangles (``sim.raster.Triangles``) with,
per triangle, its shader ID, its row in that instance's vertex-parameter
table and its node; ``params[shader ID][name]`` is an (m_i, 3, count) float64
array of the parameter at the triangle's three vertices (already in eye
space: transformation attributes are applied by the API when the vertex is
given).

``RenderingNode(k, geometry, layouts, grid, depth_func, clear_depth)``:
``transfer(index)`` rasterises the node's triangles that touch region
``index`` (sim.raster), interpolates every map field of each visible
sample's instance (perspective-correct) and encodes it (sim.compose.encode):
the ``NodeTransfer`` this node sends for the region.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .compose import NodeTransfer, encode
from .raster import REGION_H, REGION_W, SampleGrid, Triangles, bin_regions, interpolate, \
    rasterize_region

_MASK = (1 << 64) - 1


def _splitmix64(x: int) -> int:
    x = (x + 0x9E3779B97F4A7C15) & _MASK
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & _MASK
    return x ^ (x >> 31)


def assign_nodes(seq, nodes: int, seed: int = 0) -> np.ndarray:
    """The rendering node of each triangle number in ``seq``."""
    if nodes < 1:
        raise ValueError(f"render_nodes must be at least 1, got {nodes}")
    return np.array([_splitmix64(int(s) ^ (seed << 32)) % nodes for s in seq], dtype=np.int64)


@dataclass
class Geometry:
    tris: Triangles
    shader: np.ndarray            # (m,) shader ID
    local: np.ndarray             # (m,) row in params[shader ID]
    node: np.ndarray              # (m,) rendering node
    params: dict = field(default_factory=dict)

    @staticmethod
    def empty() -> "Geometry":
        z = np.zeros(0, dtype=np.int64)
        return Geometry(Triangles.empty(), z, z, z, {})


class RenderingNode:
    """Node ``k``'s triangles (see module doc)."""

    def __init__(self, k: int, geometry: Geometry, layouts: dict, grid: SampleGrid,
                 depth_func: str = "LESS", clear_depth: float = 1.0,
                 rw: int = REGION_W, rh: int = REGION_H):
        self.k, self.geometry, self.layouts, self.grid = k, geometry, layouts, grid
        self.depth_func, self.clear_depth = depth_func, clear_depth
        self.rw, self.rh = rw, rh
        self.rows = np.nonzero(geometry.node == k)[0]
        g = geometry.tris
        mine = Triangles(g.X[self.rows], g.Y[self.rows], g.Z[self.rows], g.inv_w[self.rows],
                         g.seq[self.rows])
        self.bins = {r: self.rows[ix] for r, ix in bin_regions(mine, grid, rw, rh).items()}

    def transfer(self, index: int) -> NodeTransfer:
        geo = self.geometry
        rows = self.bins.get(index, np.zeros(0, dtype=np.int64))
        frag = rasterize_region(geo.tris, rows, self.grid, index, self.depth_func,
                                self.clear_depth, self.rw, self.rh)
        hit = frag.tri >= 0
        ids = np.zeros(len(frag.tri), dtype=np.uint16)
        ids[hit] = geo.shader[frag.tri[hit]]
        out = NodeTransfer(ids, frag.key, frag.tie, frag.z)
        for sid in np.unique(ids[hit]):
            sid = int(sid)
            lanes = np.nonzero(ids == sid)[0]
            local = geo.local[frag.tri[lanes]]
            bary = frag.bary[lanes]
            layout = self.layouts[sid]
            values = {f.name: interpolate(bary, geo.params[sid][f.name][local])
                      for f in layout.fields}
            out.maps[sid] = (lanes, encode(layout, values))
        return out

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

``RenderingNode(k, geometry, setup)``: ``transfer(index)`` rasterises the
node's triangles of ``geometry`` into region ``index`` (sim.raster; give it
the triangles that touch the region, ``bin_geometry`` and
``Geometry.subset``), interpolates every map field of each visible sample's
instance (perspective-correct) and encodes it (sim.compose.encode): the
``NodeTransfer`` this node sends for the region.  ``render_region`` does it
for every node.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .compose import NodeTransfer, encode
from .raster import (REGION_H, REGION_W, SampleGrid, Triangles, bin_regions, interpolate,
                     rasterize_region)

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

    def __len__(self) -> int:
        return len(self.shader)

    @staticmethod
    def empty() -> "Geometry":
        z = np.zeros(0, dtype=np.int64)
        return Geometry(Triangles.empty(), z, z, z, {})

    def subset(self, rows) -> "Geometry":
        """The triangles ``rows`` (in that order), parameter tables cut down to them."""
        rows = np.asarray(rows, dtype=np.int64)
        t = self.tris
        shader, local = self.shader[rows], self.local[rows]
        new_local = np.zeros(len(rows), dtype=np.int64)
        params = {}
        for sid in np.unique(shader):
            sid = int(sid)
            mine = np.nonzero(shader == sid)[0]
            new_local[mine] = np.arange(len(mine))
            params[sid] = {n: a[local[mine]] for n, a in self.params[sid].items()}
        return Geometry(Triangles(t.X[rows], t.Y[rows], t.Z[rows], t.inv_w[rows], t.seq[rows]),
                        shader, new_local, self.node[rows], params)


@dataclass(frozen=True)
class RenderSetup:
    """What every rendering node knows for a frame: the instances' transfer
    maps (shader ID -> sim.compose.MapLayout), the sample grid, the number of
    nodes, the depth test (sim.raster.depth_key) and the region size."""

    layouts: dict
    grid: SampleGrid
    nodes: int = 1
    depth_func: str = "LESS"
    clear_depth: float = 1.0
    rw: int = REGION_W
    rh: int = REGION_H


def bin_geometry(geometry: Geometry, setup: RenderSetup) -> dict:
    """``{region index: rows of the triangles touching it}`` (all nodes)."""
    return bin_regions(geometry.tris, setup.grid, setup.rw, setup.rh)


def _interpolate(bary, tri, tables: dict, local) -> dict:
    """Every sample's value of each parameter (``tables[name]``: (m_i, 3, k)),
    all parameters in one ``sim.raster.interpolate`` (the same arithmetic per
    element as one by one)."""
    names = list(tables)
    if not names:
        return {}
    packed = np.concatenate([tables[n] for n in names], axis=2)
    values = interpolate(bary, packed[local[tri]])
    out, col = {}, 0
    for n in names:
        k = tables[n].shape[2]
        out[n] = values[:, col:col + k]
        col += k
    return out


class RenderingNode:
    """Node ``k``'s share of ``geometry`` (see module doc)."""

    def __init__(self, k: int, geometry: Geometry, setup: RenderSetup):
        self.k, self.geometry, self.setup = k, geometry, setup
        self.rows = np.nonzero(geometry.node == k)[0]

    def transfer(self, index: int) -> NodeTransfer:
        """This node's version of region ``index`` (its triangles of
        ``geometry`` that touch it: give it a region's subset)."""
        geo, st = self.geometry, self.setup
        frag = rasterize_region(geo.tris, self.rows, st.grid, index, st.depth_func,
                                st.clear_depth, st.rw, st.rh)
        hit = frag.tri >= 0
        ids = np.zeros(len(frag.tri), dtype=np.uint16)
        ids[hit] = geo.shader[frag.tri[hit]]
        out = NodeTransfer(ids, frag.key, frag.tie, frag.z)
        for sid in np.unique(ids[hit]):
            sid = int(sid)
            lanes = np.nonzero(ids == sid)[0]
            tri, bary = frag.tri[lanes], frag.bary[lanes]
            layout = st.layouts[sid]
            values = _interpolate(bary, tri, {f.name: geo.params[sid][f.name]
                                              for f in layout.fields}, geo.local)
            out.maps[sid] = (lanes, encode(layout, values))
        return out


def render_region(geometry: Geometry, setup: RenderSetup, index: int) -> list:
    """Every node's transfer of region ``index`` (``geometry``: the triangles
    touching it, e.g. ``Geometry.subset`` of ``bin_geometry``'s rows)."""
    return [RenderingNode(k, geometry, setup).transfer(index) for k in range(setup.nodes)]

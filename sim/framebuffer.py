"""The frame buffer node: shaded regions collected into a picture, and ``Frame``.

Seed 5.1: once shaded, each region goes (without compositing) to the frame
buffer node; with antialiasing the image samples are blended into pixels
after shading.

Contract
--------
* ``FrameBuffer(grid, clear_color, rw, rh)``: ``add(result)`` writes a
  region's shaded samples (``RegionResult.colors`` where its shader ID is not
  0); ``image()`` returns the (height, width, 3) uint8 picture, row 0 at the
  top: each colour component clamped to [0, 1], the n x n samples of a pixel
  averaged (a box filter, summed in a fixed order in binary64), times 255,
  rounded to nearest (ties to even).  Samples nothing was drawn on have the
  glClearColor.  With ``keep_samples=True`` it also keeps every sample's
  shaded colour as the array computed it (binary32, not clamped; the clear
  colour, rounded to binary32, where nothing was drawn): ``samples()``,
  (rows, columns, 3) float32, row 0 at the top -- for reading results back
  exactly (e.g. an escape count a shader writes into Ci), which the 8-bit
  image cannot.
* ``Frame``: ``image``, ``save(path)`` (PNG, 8-bit RGB), ``regions`` (one
  ``RegionRecord`` per region: index, shading node, cycles, us, instances
  and lights present (names), transfer bytes, cycles by part, cycles
  without light sharing, pixel-memory bytes free (sim.shading_node), the
  instances' shader IDs), ``frame_us`` (the busiest shading node's total:
  rendering and composition overlap with shading, seed 5.1/6.2), ``fps``
  (1e6 / frame_us), ``frame_us_for(S)`` the same for S shading nodes (node
  k shades regions k, k+S, ...; the regions' cycles do not depend on S),
  ``bandwidth`` (composition bytes per sample and per pixel, per instance
  and in total, beside the seed's budget), ``samples`` (the kept sample
  colours, or None), ``timings`` (wall-clock seconds per stage of the
  simulation: the only field that depends on the machine running it).
"""
from __future__ import annotations

import struct
import zlib
from dataclasses import dataclass, field

import numpy as np

from .raster import REGION_H, REGION_W, SampleGrid, region_origin


class FrameBuffer:
    def __init__(self, grid: SampleGrid, clear_color=(0.0, 0.0, 0.0), rw: int = REGION_W,
                 rh: int = REGION_H, keep_samples: bool = False):
        if rw % grid.n or rh % grid.n:
            raise ValueError(f"a {rw}x{rh} region does not hold whole pixels of "
                             f"{grid.n}x{grid.n} samples")
        self.grid, self.rw, self.rh = grid, rw, rh
        self.clear = np.asarray(clear_color, dtype=np.float64)[:3]
        nx, ny = grid.region_counts(rw, rh)
        # pixels, row 0 at the top, padded to whole regions
        self.pixels = np.zeros((ny * rh // grid.n, nx * rw // grid.n, 3), dtype=np.uint8)
        self.pixels[...] = self.quantize(self.clear[None, None, :])
        self.kept = None
        if keep_samples:
            self.kept = np.empty((ny * rh, nx * rw, 3), dtype=np.float32)
            self.kept[...] = self.clear.astype(np.float32)

    @staticmethod
    def quantize(c: np.ndarray) -> np.ndarray:
        return np.rint(np.clip(c, 0.0, 1.0) * 255.0).astype(np.uint8)

    def add(self, result, ids) -> None:
        """Blend region ``result.index``'s samples into its pixels (covered
        samples, ``ids`` != 0, have their colour, the rest the clear colour)."""
        n = self.grid.n
        x0, y0 = region_origin(self.grid, result.index, self.rw, self.rh)
        block = np.empty((self.rh, self.rw, 3))
        block[...] = self.clear
        covered = (np.asarray(ids) != 0).reshape(self.rh, self.rw, 1)
        np.copyto(block, np.asarray(result.colors).reshape(self.rh, self.rw, 3), where=covered)
        if self.kept is not None:
            self.kept[y0:y0 + self.rh, x0:x0 + self.rw] = block
        block = np.clip(block, 0.0, 1.0)
        acc = None
        for j in range(n):
            for i in range(n):
                part = block[j::n, i::n]
                acc = part.copy() if acc is None else acc + part
        self.pixels[y0 // n:(y0 + self.rh) // n, x0 // n:(x0 + self.rw) // n] = \
            np.rint(acc / float(n * n) * 255.0).astype(np.uint8)

    def image(self) -> np.ndarray:
        return self.pixels[:self.grid.height, :self.grid.width].copy()

    def samples(self):
        """The kept sample colours (module doc), or None."""
        if self.kept is None:
            return None
        return self.kept[:self.grid.rows, :self.grid.columns].copy()


def write_png(path, image: np.ndarray) -> None:
    """An 8-bit RGB PNG of an (h, w, 3) uint8 array (filter 0, zlib level 9)."""
    img = np.ascontiguousarray(image, dtype=np.uint8)
    if img.ndim != 3 or img.shape[2] != 3:
        raise ValueError(f"expected an (h, w, 3) image, got shape {img.shape}")
    h, w, _ = img.shape
    raw = b"".join(b"\x00" + img[y].tobytes() for y in range(h))

    def chunk(tag: bytes, data: bytes) -> bytes:
        return (struct.pack(">I", len(data)) + tag + data
                + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF))

    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
           + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))
    with open(path, "wb") as f:
        f.write(png)


@dataclass
class RegionRecord:
    index: int
    node: int
    cycles: int
    us: float
    instances: list
    lights: list
    transfer_bytes: int
    parts: dict = field(default_factory=dict)        # kind -> cycles
    cycles_unshared: int = 0
    unshared_lights: list = field(default_factory=list)
    bytes_free: int | None = None                    # pixel memory left (None: nothing shaded)
    shader_ids: list = field(default_factory=list)   # the instances present, by shader ID


@dataclass
class Frame:
    image: np.ndarray
    regions: list
    shading_nodes: int
    bandwidth: dict
    timings: dict = field(default_factory=dict)
    instances: dict = field(default_factory=dict)     # shader ID -> name
    lights: dict = field(default_factory=dict)        # light ID -> name
    samples: np.ndarray | None = None                 # kept sample colours (float32)

    def save(self, path) -> None:
        write_png(path, self.image)

    @property
    def node_us(self) -> list:
        """Each shading node's total microseconds."""
        out = [0.0] * self.shading_nodes
        for r in self.regions:
            out[r.node] += r.us
        return out

    @property
    def frame_us(self) -> float:
        return max(self.node_us) if self.regions else 0.0

    def frame_us_for(self, shading_nodes: int) -> float:
        """The frame time with ``shading_nodes`` nodes (module doc)."""
        if isinstance(shading_nodes, bool) or not isinstance(shading_nodes, int) \
                or shading_nodes < 1:
            raise ValueError(f"shading_nodes must be a positive integer, got {shading_nodes!r}")
        out = [0.0] * shading_nodes
        for r in self.regions:
            out[r.index % shading_nodes] += r.us
        return max(out) if self.regions else 0.0

    @property
    def fps(self) -> float:
        return 1e6 / self.frame_us if self.frame_us > 0 else float("inf")

    @property
    def cycles(self) -> int:
        return sum(r.cycles for r in self.regions)

    def summary(self) -> dict:
        """The figures ``pfman render`` prints (JSON-ready)."""
        cyc = sorted(r.cycles for r in self.regions)
        med = (cyc[(len(cyc) - 1) // 2] + cyc[len(cyc) // 2]) / 2 if cyc else 0
        return {"size": [int(self.image.shape[1]), int(self.image.shape[0])],
                "regions": len(self.regions),
                "regions_shaded": sum(1 for r in self.regions if r.instances),
                "cycles_per_region": {"min": cyc[0] if cyc else 0, "median": med,
                                      "max": cyc[-1] if cyc else 0},
                "shading_nodes": self.shading_nodes,
                "frame_us": round(self.frame_us, 2), "fps": round(self.fps, 2),
                "bandwidth": self.bandwidth}

"""Rendering nodes: clip, project, rasterise into 128x64 regions of samples.

One stage of the machine (seed 5.1): a rendering node gets an effectively
random subset of the triangles and, region by region, finds the closest
triangle at every image sample and the perspective-correct weights with
which that triangle's vertex parameters interpolate there.  Everything is
float64 with elementwise numpy operations, or exact integers: the same bits
on every CPU (no BLAS, no transcendental functions).

Contract
--------
``clip_polygons(rows, tris)``: ``rows`` is an (n, D) float64 array of
vertices whose first four columns are clip coordinates (x, y, z, w) and the
rest any attributes; ``tris`` an (m, 3) int array.  Returns new ``(rows,
tris)`` clipped against the near and far planes (-w <= z <= w) and a guard
band |x|, |y| <= GUARD * w; every column is interpolated linearly in clip
space (correct for attributes, which are linear in homogeneous space).  A
vertex created on a clipped edge is computed from the edge's inside end
toward its outside end, so two triangles sharing an edge get bit-identical
new vertices and the fill rule below still draws the shared edge once.

``window_coordinates(clip, viewport)``: perspective division and the viewport
transform: x_w = vx + (x/w + 1) * vw / 2, y_w likewise (y up, OpenGL window
coordinates), z_w = (z/w + 1) / 2 (depth range [0, 1]).

``snap(v)``: window coordinates to the sub-pixel grid, SUBPIXEL = 256 steps
per pixel, nearest (ties to even); exact int64 from then on.

Fill rule (shared edges drawn once)
-----------------------------------
A sample at p is covered by a triangle when p + (e, e**2), for an
infinitesimal e > 0, lies strictly inside it.  With the triangle counter-
clockwise and E_ab(p) = (xb - xa)(py - ya) - (yb - ya)(px - xa) (positive
inside), this means: every edge has E > 0, or E == 0 and the edge "owns" its
points -- (yb - ya) < 0, or (yb == ya and xb > xa).  Two triangles sharing an
edge traverse it in opposite directions, so exactly one owns it; a sample at
a vertex shared by a fan is covered by exactly one triangle of the fan (the
one that contains the displaced point).  The test is exact integer
arithmetic on the snapped coordinates (|coordinates| < 2**22, products
< 2**45).

Sample grid
-----------
``SampleGrid(width, height, samples)``: ``samples`` = n*n image samples per
pixel (n = 1, 2, 4) on a regular grid: sample (sx, sy) (sy counted from the
bottom, like window y) sits at ((sx + 1/2) / n, (sy + 1/2) / n) pixels, an
exact point of the sub-pixel grid.  Regions are 128x64 samples, numbered row
by row from the top-left of the image; a region's lane i is the sample at
column i % 128, row i // 128 of the region counted from its top.

Interpolation
-------------
``rasterize_region`` returns, per lane, the winning triangle (-1: none), its
depth key and the perspective-correct weights b_k (sum 1): with screen-space
barycentrics l_k = E_opposite(p) / (2 * area) (exact integers divided once),
b_k = l_k / w_k / sum_j(l_j / w_j).  A parameter's value is
(b_0 a_0 + b_1 a_1) + b_2 a_2 (``interpolate``).  Depth z_w is affine in the
screen: z = (l_0 z_0 + l_1 z_1) + l_2 z_2, rounded to binary32 -- the four
depth bytes every transfer carries (seed 6.2).

Depth keys
----------
The depth test and the composition network (sim.compose) compare the same
key, (primary, tie), smaller winning: ``depth_key`` maps glDepthFunc to it
(LESS: (z, seq); LEQUAL: (z, -seq); GREATER: (-z, seq); GEQUAL: (-z, -seq);
ALWAYS or the test disabled: (0, -seq), so the last primitive drawn wins).
``seq`` is the triangle's submission number, so equal depths resolve as
OpenGL's sequential test does, and a merge of any split of the triangles
gives the image of one node.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SUBPIXEL = 256                 # sub-pixel steps per pixel (8 bits)
GUARD = 4.0                    # guard band, in units of w (NDC)
REGION_W, REGION_H = 128, 64   # a region of samples (seed 5.1)

#: Clip planes: inside iff c0*x + c1*y + c2*z + c3*w >= 0.
CLIP_PLANES = ((0.0, 0.0, 1.0, 1.0), (0.0, 0.0, -1.0, 1.0),
               (1.0, 0.0, 0.0, GUARD), (-1.0, 0.0, 0.0, GUARD),
               (0.0, 1.0, 0.0, GUARD), (0.0, -1.0, 0.0, GUARD))

_BIG = np.iinfo(np.int64).max


# ---------------------------------------------------------------- clipping

def _plane_distance(plane, v):
    """Elementwise c . v for rows (or one row) of clip coordinates."""
    c0, c1, c2, c3 = plane
    return ((c0 * v[..., 0] + c1 * v[..., 1]) + c2 * v[..., 2]) + c3 * v[..., 3]


def _intersect(inside, outside, d_in, d_out):
    """The point on the segment where the plane distance is 0, computed from
    the inside end (see module doc)."""
    t = d_in / (d_in - d_out)
    return inside + t * (outside - inside)


def _clip_polygon(poly: list, plane) -> list:
    out = []
    n = len(poly)
    for i in range(n):
        cur, nxt = poly[i], poly[(i + 1) % n]
        dc, dn = float(_plane_distance(plane, cur)), float(_plane_distance(plane, nxt))
        if dc >= 0:
            out.append(cur)
            if dn < 0:
                out.append(_intersect(cur, nxt, dc, dn))
        elif dn >= 0:
            out.append(_intersect(nxt, cur, dn, dc))
    return out


def clip_polygons(rows: np.ndarray, tris: np.ndarray):
    """Clip triangles (see module doc); returns ``(rows, tris, source)``
    where ``source[j]`` is the input triangle output triangle j came from."""
    rows = np.asarray(rows, dtype=np.float64)
    tris = np.asarray(tris, dtype=np.int64).reshape(-1, 3)
    if tris.size == 0:
        return rows, tris, np.zeros(0, dtype=np.int64)
    inside = np.ones(len(tris), dtype=bool)
    outside = np.zeros(len(tris), dtype=bool)
    for plane in CLIP_PLANES:
        d = _plane_distance(plane, rows)[tris]            # (m, 3)
        inside &= (d >= 0).all(axis=1)
        outside |= (d < 0).all(axis=1)
    keep = inside & ~outside
    new_rows = [rows]
    new_tris = [tris[keep]]
    source = [np.nonzero(keep)[0]]
    base = len(rows)
    for j in np.nonzero(~inside & ~outside)[0]:
        poly = [rows[k] for k in tris[j]]
        for plane in CLIP_PLANES:
            poly = _clip_polygon(poly, plane)
            if len(poly) < 3:
                break
        if len(poly) < 3:
            continue
        new_rows.append(np.array(poly))
        fan = [(base, base + i, base + i + 1) for i in range(1, len(poly) - 1)]
        new_tris.append(np.array(fan, dtype=np.int64))
        source.append(np.full(len(fan), j, dtype=np.int64))
        base += len(poly)
    return (np.concatenate(new_rows), np.concatenate(new_tris),
            np.concatenate(source))


# ---------------------------------------------------------------- window

def window_coordinates(clip: np.ndarray, viewport) -> tuple:
    """``(x_w, y_w, z_w, inv_w)`` of (n, 4) clip coordinates (see module doc)."""
    vx, vy, vw, vh = (float(v) for v in viewport)
    w = clip[:, 3]
    with np.errstate(divide="ignore", invalid="ignore"):
        inv_w = 1.0 / w
        xn, yn, zn = clip[:, 0] * inv_w, clip[:, 1] * inv_w, clip[:, 2] * inv_w
    xw = vx + (xn + 1.0) * (vw * 0.5)
    yw = vy + (yn + 1.0) * (vh * 0.5)
    zw = np.clip((zn + 1.0) * 0.5, 0.0, 1.0)
    return xw, yw, zw, inv_w


def snap(v: np.ndarray) -> np.ndarray:
    """Window coordinates on the sub-pixel grid (nearest, ties to even), int64."""
    return np.rint(np.asarray(v, dtype=np.float64) * SUBPIXEL).astype(np.int64)


# ---------------------------------------------------------------- triangles

@dataclass
class Triangles:
    """Set-up triangles, one row each: snapped window ``X``, ``Y`` (m, 3)
    int64 (counter-clockwise order is not required), depth ``Z`` and ``inv_w``
    (m, 3) float64, submission number ``seq`` (m,)."""

    X: np.ndarray
    Y: np.ndarray
    Z: np.ndarray
    inv_w: np.ndarray
    seq: np.ndarray

    def __len__(self) -> int:
        return len(self.seq)

    @staticmethod
    def empty() -> "Triangles":
        z = np.zeros((0, 3))
        return Triangles(z.astype(np.int64), z.astype(np.int64), z, z, np.zeros(0, np.int64))

    @staticmethod
    def concat(parts) -> "Triangles":
        parts = [p for p in parts if len(p)]
        if not parts:
            return Triangles.empty()
        return Triangles(*(np.concatenate([getattr(p, f) for p in parts])
                           for f in ("X", "Y", "Z", "inv_w", "seq")))


def signed_area2(X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """Twice the signed area in sub-pixel units (positive: counter-clockwise)."""
    return (X[:, 1] - X[:, 0]) * (Y[:, 2] - Y[:, 0]) - (Y[:, 1] - Y[:, 0]) * (X[:, 2] - X[:, 0])


@dataclass(frozen=True)
class SampleGrid:
    """The image's samples (see module doc)."""

    width: int          # pixels
    height: int
    samples: int = 1

    @property
    def n(self) -> int:
        n = {1: 1, 4: 2, 16: 4}.get(self.samples)
        if n is None:
            raise ValueError(f"samples must be 1, 4 or 16 (an n x n grid per pixel with n = "
                             f"1, 2, 4), got {self.samples!r}")
        return n

    @property
    def columns(self) -> int:
        return self.width * self.n

    @property
    def rows(self) -> int:
        return self.height * self.n

    @property
    def step(self) -> int:
        return SUBPIXEL // self.n

    @property
    def offset(self) -> int:
        return SUBPIXEL // (2 * self.n)

    def region_counts(self, rw: int = REGION_W, rh: int = REGION_H) -> tuple:
        return -(-self.columns // rw), -(-self.rows // rh)


def bin_regions(tris: Triangles, grid: SampleGrid, rw: int = REGION_W,
                rh: int = REGION_H) -> dict:
    """``{region index: int64 array of triangle rows}`` for every region a
    triangle's sample bounding box touches (rows in submission order)."""
    if not len(tris):
        return {}
    step, off = grid.step, grid.offset
    sx0 = np.maximum(-(-(tris.X.min(axis=1) - off) // step), 0)
    sx1 = np.minimum((tris.X.max(axis=1) - off) // step, grid.columns - 1)
    sy0 = np.maximum(-(-(tris.Y.min(axis=1) - off) // step), 0)
    sy1 = np.minimum((tris.Y.max(axis=1) - off) // step, grid.rows - 1)
    nx, _ = grid.region_counts(rw, rh)
    bins: dict = {}
    order = np.argsort(tris.seq, kind="stable")
    for j in order:
        if sx0[j] > sx1[j] or sy0[j] > sy1[j]:
            continue
        r_top = (grid.rows - 1 - sy1[j]) // rh
        r_bot = (grid.rows - 1 - sy0[j]) // rh
        for ry in range(int(r_top), int(r_bot) + 1):
            for rx in range(int(sx0[j] // rw), int(sx1[j] // rw) + 1):
                bins.setdefault(ry * nx + rx, []).append(j)
    return {k: np.array(v, dtype=np.int64) for k, v in bins.items()}


# ---------------------------------------------------------------- depth keys

DEPTH_FUNCS = ("LESS", "LEQUAL", "GREATER", "GEQUAL", "ALWAYS", "NEVER")


def depth_key(func: str, z32: np.ndarray, seq):
    """(primary float32, tie int64) keys, smaller wins (module doc)."""
    seq = np.asarray(seq, dtype=np.int64)
    if func == "LESS":
        return z32, seq
    if func == "LEQUAL":
        return z32, -seq
    if func == "GREATER":
        return -z32, seq
    if func == "GEQUAL":
        return -z32, -seq
    if func == "ALWAYS":
        return np.zeros_like(z32), -seq
    raise ValueError(f"depth function {func!r} has no composition key; expected one of "
                     f"{DEPTH_FUNCS}")


def clear_key(func: str, clear_depth: float) -> tuple:
    """The key of a sample nothing has been drawn on (module doc)."""
    z = np.float32(clear_depth)
    if func == "LESS":
        return z, -_BIG
    if func == "LEQUAL":
        return z, _BIG
    if func == "GREATER":
        return -z, -_BIG
    if func == "GEQUAL":
        return -z, _BIG
    if func == "ALWAYS":
        return np.float32(0), _BIG
    return np.float32(-np.inf), -_BIG           # NEVER: nothing passes


# ---------------------------------------------------------------- rasterising

@dataclass
class Fragments:
    """One node's result for one region, per lane: ``tri`` (-1: none),
    ``key`` (float32) and ``tie`` (int64) of the depth key, ``z`` (binary32
    window depth), ``bary`` (lanes, 3) perspective-correct weights."""

    tri: np.ndarray
    key: np.ndarray
    tie: np.ndarray
    z: np.ndarray
    bary: np.ndarray


def region_origin(grid: SampleGrid, index: int, rw: int = REGION_W, rh: int = REGION_H):
    """(first sample column, first sample row from the top) of region ``index``."""
    nx, _ = grid.region_counts(rw, rh)
    return (index % nx) * rw, (index // nx) * rh


def region_samples(grid: SampleGrid, index: int, rw: int = REGION_W, rh: int = REGION_H) -> int:
    """How many lanes of region ``index`` are samples of the image."""
    x0, y0 = region_origin(grid, index, rw, rh)
    return max(0, min(rw, grid.columns - x0)) * max(0, min(rh, grid.rows - y0))


def empty_fragments(lanes: int, func: str, clear_depth: float) -> Fragments:
    k, t = clear_key(func, clear_depth)
    return Fragments(np.full(lanes, -1, dtype=np.int64), np.full(lanes, k, dtype=np.float32),
                     np.full(lanes, t, dtype=np.int64), np.ones(lanes, dtype=np.float32),
                     np.zeros((lanes, 3)))


def rasterize_region(tris: Triangles, rows: np.ndarray, grid: SampleGrid, index: int,
                     depth_func: str = "LESS", clear_depth: float = 1.0,
                     rw: int = REGION_W, rh: int = REGION_H) -> Fragments:
    """Rasterise triangles ``rows`` (indices into ``tris``, any order: they
    are depth-tested by key) into region ``index`` (module doc)."""
    frag = empty_fragments(rw * rh, depth_func, clear_depth)
    if depth_func == "NEVER":
        return frag
    cx0, r0 = region_origin(grid, index, rw, rh)
    step, off = grid.step, grid.offset
    tri_img = frag.tri.reshape(rh, rw)
    key_img, tie_img = frag.key.reshape(rh, rw), frag.tie.reshape(rh, rw)
    z_img, bary_img = frag.z.reshape(rh, rw), frag.bary.reshape(rh, rw, 3)
    for j in rows:
        X, Y = tris.X[j], tris.Y[j]
        area = int((X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]))
        if area == 0:
            continue
        order = (0, 1, 2) if area > 0 else (0, 2, 1)
        area = abs(area)
        # sample bounding box inside this region
        sx0 = max(-(-(int(X.min()) - off) // step), cx0)
        sx1 = min((int(X.max()) - off) // step, cx0 + rw - 1, grid.columns - 1)
        sy0 = max(-(-(int(Y.min()) - off) // step), grid.rows - r0 - rh)
        sy1 = min((int(Y.max()) - off) // step, grid.rows - 1 - r0, grid.rows - 1)
        if sx0 > sx1 or sy0 > sy1:
            continue
        px = (np.arange(sx0, sx1 + 1, dtype=np.int64) * step + off)[None, :]
        py = (np.arange(sy1, sy0 - 1, -1, dtype=np.int64) * step + off)[:, None]  # top row first
        inside = None
        lam = [None, None, None]
        for e in range(3):              # edge a -> b, opposite vertex c
            a, b, c = order[e], order[(e + 1) % 3], order[(e + 2) % 3]
            dx, dy = int(X[b] - X[a]), int(Y[b] - Y[a])
            E = dx * (py - int(Y[a])) - dy * (px - int(X[a]))
            owned = dy < 0 or (dy == 0 and dx > 0)
            ok = E >= 0 if owned else E > 0
            inside = ok if inside is None else inside & ok
            lam[c] = E
        if not inside.any():
            continue
        ys, xs = np.nonzero(inside)
        l0, l1, l2 = (lam[k][ys, xs].astype(np.float64) / area for k in range(3))
        z = (l0 * tris.Z[j, 0] + l1 * tris.Z[j, 1]) + l2 * tris.Z[j, 2]
        z32 = z.astype(np.float32)
        key, tie = depth_key(depth_func, z32, tris.seq[j])
        ry, rx = ys + (grid.rows - 1 - r0 - sy1), xs + (sx0 - cx0)
        cur_k, cur_t = key_img[ry, rx], tie_img[ry, rx]
        win = (key < cur_k) | ((key == cur_k) & (tie < cur_t))
        if not win.any():
            continue
        ry, rx = ry[win], rx[win]
        q0, q1, q2 = (l[win] * tris.inv_w[j, k] for k, l in enumerate((l0, l1, l2)))
        s = (q0 + q1) + q2
        tri_img[ry, rx] = j
        key_img[ry, rx] = key[win] if np.ndim(key) else key
        tie_img[ry, rx] = tie if np.ndim(tie) == 0 else tie[win]
        z_img[ry, rx] = z32[win]
        bary_img[ry, rx, 0] = q0 / s
        bary_img[ry, rx, 1] = q1 / s
        bary_img[ry, rx, 2] = q2 / s
    return frag


def interpolate(bary: np.ndarray, values: np.ndarray) -> np.ndarray:
    """(b0 a0 + b1 a1) + b2 a2 for (n, 3) weights and (n, 3, k) vertex values."""
    b = bary[:, :, None]
    return (b[:, 0] * values[:, 0] + b[:, 1] * values[:, 1]) + b[:, 2] * values[:, 2]

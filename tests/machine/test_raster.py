"""Rasterisation (sim.raster) against independent exact references.

Coverage: an exact rational inside test of the documented fill rule (the
sample displaced by (e, e^2), e -> 0+, strictly inside), evaluated with
Fractions and a symbolic perturbation -- no code shared with sim.raster.
Tilings: every sample inside a mesh of triangles sharing edges and vertices
is covered exactly once.  Interpolation: the perspective-correct value at a
sample against a float64 reference that fits the affine functions a/w and
1/w of screen space through the three vertices by Cramer's rule in exact
rationals.  Clipping: triangles sharing an edge through the near plane still
tile (no sample lost or doubled).
"""
from fractions import Fraction

import numpy as np
import pytest

from sim import raster
from sim.raster import SUBPIXEL, SampleGrid, Triangles


def _grid_tris(X, Y, Z=None, inv_w=None):
    X, Y = np.asarray(X, dtype=np.int64), np.asarray(Y, dtype=np.int64)
    m = len(X)
    Z = np.full((m, 3), 0.5) if Z is None else np.asarray(Z, dtype=float)
    inv_w = np.ones((m, 3)) if inv_w is None else np.asarray(inv_w, dtype=float)
    return Triangles(X, Y, Z, inv_w, np.arange(m, dtype=np.int64))


def _sample_points(grid, index, rw, rh):
    """Exact window coordinates (sub-pixel units) of every lane of a region."""
    x0, r0 = raster.region_origin(grid, index, rw, rh)
    n = grid.n
    out = []
    for lane in range(rw * rh):
        sx, srow = x0 + lane % rw, r0 + lane // rw
        sy = grid.rows - 1 - srow
        out.append((Fraction(2 * sx + 1, 2 * n) * SUBPIXEL, Fraction(2 * sy + 1, 2 * n) * SUBPIXEL,
                    sx < grid.columns and 0 <= sy))
    return out


def _perturbed_sign(ax, ay, bx, by, px, py):
    """Sign of cross(b - a, p + (e, e^2) - a) as e -> 0+."""
    e0 = (bx - ax) * (py - ay) - (by - ay) * (px - ax)
    if e0 != 0:
        return 1 if e0 > 0 else -1
    e1 = -(by - ay)               # coefficient of e
    if e1 != 0:
        return 1 if e1 > 0 else -1
    e2 = bx - ax                  # coefficient of e^2
    return (e2 > 0) - (e2 < 0)


def reference_inside(tri, p) -> bool:
    (x0, y0), (x1, y1), (x2, y2) = tri
    area = (x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0)
    if area == 0:
        return False
    if area < 0:
        (x1, y1), (x2, y2) = (x2, y2), (x1, y1)
    px, py = p
    return all(_perturbed_sign(ax, ay, bx, by, px, py) > 0
               for (ax, ay), (bx, by) in (((x0, y0), (x1, y1)), ((x1, y1), (x2, y2)),
                                          ((x2, y2), (x0, y0))))


def test_coverage_matches_exact_reference():
    rng = np.random.default_rng(13)
    grid = SampleGrid(16, 8, 4)          # 32 x 16 samples, one 32x16 region
    rw, rh = 32, 16
    # vertices on the sub-pixel grid, many of them on sample positions and
    # on sample rows/columns (the fill rule's hard cases)
    X = rng.integers(-2 * SUBPIXEL, 18 * SUBPIXEL, size=(60, 3))
    Y = rng.integers(-2 * SUBPIXEL, 10 * SUBPIXEL, size=(60, 3))
    snapped = rng.random((60, 3)) < 0.5
    X = np.where(snapped, (X // 64) * 64 + 32, X)          # sample centres of a 2x2 grid
    Y = np.where(snapped, (Y // 64) * 64 + 32, Y)
    points = _sample_points(grid, 0, rw, rh)
    for j in range(60):
        tris = _grid_tris(X[j:j + 1], Y[j:j + 1])
        frag = raster.rasterize_region(tris, np.array([0]), grid, 0, "ALWAYS", 1.0, rw, rh)
        tri = [(int(X[j, k]), int(Y[j, k])) for k in range(3)]
        want = np.array([ok and reference_inside(tri, (px, py)) for px, py, ok in points])
        got = frag.tri == 0
        assert (got == want).all(), f"triangle {j}: {tri}: {np.nonzero(got != want)[0][:5]}"


def _tiling():
    """A 6x4 grid of quads split both ways plus a fan around a sample point;
    vertices on sample positions so shared edges run through samples."""
    tris = []
    step = 3 * SUBPIXEL // 2
    for i in range(6):
        for j in range(4):
            a = (i * step + 128, j * step + 128)
            b = ((i + 1) * step + 128, j * step + 128)
            c = ((i + 1) * step + 128, (j + 1) * step + 128)
            d = (i * step + 128, (j + 1) * step + 128)
            tris += [(a, b, c), (a, c, d)] if (i + j) % 2 else [(a, b, d), (b, c, d)]
    return tris


def test_shared_edges_covered_exactly_once():
    grid = SampleGrid(16, 8, 1)
    rw, rh = 16, 8
    tris = _tiling()
    # every triangle rasterised alone; count how many cover each sample
    count = np.zeros(rw * rh, dtype=int)
    for k, t in enumerate(tris):
        tt = _grid_tris([[v[0] for v in t]], [[v[1] for v in t]])
        frag = raster.rasterize_region(tt, np.array([0]), grid, 0, "ALWAYS", 1.0, rw, rh)
        count += frag.tri == 0
    points = _sample_points(grid, 0, rw, rh)
    lo, hi = 128, 6 * (3 * SUBPIXEL // 2) + 128
    loy, hiy = 128, 4 * (3 * SUBPIXEL // 2) + 128
    interior = np.array([lo < px < hi and loy < py < hiy for px, py, _ in points])
    on_boundary_grid = np.array([px in (lo, hi) or py in (loy, hiy) for px, py, _ in points])
    assert (count[interior] == 1).all()
    assert count.max() == 1
    assert interior.sum() >= 40 and not (interior & on_boundary_grid).any()


def test_fan_around_a_sample_covers_it_once():
    grid = SampleGrid(8, 8, 1)
    c = (4 * SUBPIXEL + 128, 4 * SUBPIXEL + 128)          # exactly on a sample
    ring = [(c[0] + dx * SUBPIXEL, c[1] + dy * SUBPIXEL)
            for dx, dy in ((2, 0), (2, 2), (0, 2), (-2, 2), (-2, 0), (-2, -2), (0, -2), (2, -2))]
    count = np.zeros(64, dtype=int)
    for k in range(8):
        t = (c, ring[k], ring[(k + 1) % 8])
        tt = _grid_tris([[v[0] for v in t]], [[v[1] for v in t]])
        count += raster.rasterize_region(tt, np.array([0]), grid, 0, "ALWAYS", 1.0, 8, 8).tri == 0
    lane = (grid.rows - 1 - 4) * 8 + 4
    assert count[lane] == 1
    assert count.max() == 1


def _affine_fit(pts, vals):
    """Coefficients (a, b, c) of v = a x + b y + c through 3 points (exact)."""
    (x0, y0), (x1, y1), (x2, y2) = pts
    det = x0 * (y1 - y2) - y0 * (x1 - x2) + (x1 * y2 - x2 * y1)
    v0, v1, v2 = vals
    a = (v0 * (y1 - y2) - y0 * (v1 - v2) + (v1 * y2 - v2 * y1)) / det
    b = (x0 * (v1 - v2) - v0 * (x1 - x2) + (x1 * v2 - x2 * v1)) / det
    c = (x0 * (y1 * v2 - y2 * v1) - y0 * (x1 * v2 - x2 * v1) + v0 * (x1 * y2 - x2 * y1)) / det
    return a, b, c


def test_perspective_interpolation_against_reference():
    rng = np.random.default_rng(5)
    grid = SampleGrid(32, 16, 1)
    rw, rh = 32, 16
    X = np.array([[2 * SUBPIXEL, 30 * SUBPIXEL + 77, 12 * SUBPIXEL + 5]])
    Y = np.array([[1 * SUBPIXEL + 3, 4 * SUBPIXEL, 15 * SUBPIXEL - 9]])
    w = np.array([1.0, 3.5, 9.25])
    tris = _grid_tris(X, Y, Z=[[0.2, 0.5, 0.9]], inv_w=[1 / w])
    frag = raster.rasterize_region(tris, np.array([0]), grid, 0, "LESS", 1.0, rw, rh)
    attr = rng.uniform(-5, 5, size=(1, 3, 2))
    got = raster.interpolate(frag.bary, attr[np.zeros(rw * rh, dtype=int)])
    pts = [(Fraction(int(X[0, k])), Fraction(int(Y[0, k]))) for k in range(3)]
    inv = [1 / Fraction(float(x)) for x in w]
    fit_q = _affine_fit(pts, inv)
    covered = np.nonzero(frag.tri == 0)[0]
    assert len(covered) > 100
    points = _sample_points(grid, 0, rw, rh)
    for k in range(2):
        fit_a = _affine_fit(pts, [Fraction(float(attr[0, i, k])) * inv[i] for i in range(3)])
        for lane in covered:
            px, py, _ = points[lane]
            q = fit_q[0] * px + fit_q[1] * py + fit_q[2]
            a = fit_a[0] * px + fit_a[1] * py + fit_a[2]
            ref = float(a / q)
            assert got[lane, k] == pytest.approx(ref, rel=1e-12, abs=1e-12)
    # depth is affine in the screen, rounded to binary32
    fit_z = _affine_fit(pts, [Fraction(0.2), Fraction(0.5), Fraction(0.9)])
    for lane in covered[::7]:
        px, py, _ = points[lane]
        ref = float(fit_z[0] * px + fit_z[1] * py + fit_z[2])
        assert abs(float(frag.z[lane]) - ref) <= 2 ** -23


def test_depth_keys_resolve_like_sequential_less():
    grid = SampleGrid(8, 8, 1)
    full = [[-SUBPIXEL, 20 * SUBPIXEL, -SUBPIXEL]], [[-SUBPIXEL, -SUBPIXEL, 20 * SUBPIXEL]]
    X = np.concatenate([full[0]] * 3)
    Y = np.concatenate([full[1]] * 3)
    tris = _grid_tris(X, Y, Z=[[0.5] * 3, [0.5] * 3, [0.25] * 3])
    frag = raster.rasterize_region(tris, np.array([2, 1, 0]), grid, 0, "LESS", 1.0, 8, 8)
    assert (frag.tri == 2).all()               # nearest wins whatever the order
    tris = _grid_tris(X[:2], Y[:2], Z=[[0.5] * 3, [0.5] * 3])
    less = raster.rasterize_region(tris, np.array([1, 0]), grid, 0, "LESS", 1.0, 8, 8)
    lequal = raster.rasterize_region(tris, np.array([1, 0]), grid, 0, "LEQUAL", 1.0, 8, 8)
    assert (less.tri == 0).all() and (lequal.tri == 1).all()    # equal depth: first / last
    assert (raster.rasterize_region(tris, np.array([0, 1]), grid, 0, "NEVER").tri == -1).all()


def test_clipped_shared_edge_still_tiles():
    # two triangles sharing an edge that crosses the near plane (z = -w)
    rows = np.array([[-1.0, -1.0, -3.0, 1.0],     # behind the near plane
                     [1.0, -0.5, 0.2, 1.0],
                     [0.2, 1.0, 0.1, 1.0],
                     [-0.9, 0.8, 0.4, 1.0]])
    tris = np.array([[0, 1, 2], [0, 2, 3]])
    out_rows, out_tris, src = raster.clip_polygons(rows, tris)
    used = out_rows[np.unique(out_tris)]
    assert (used[:, 2] >= -used[:, 3] - 1e-12).all()
    xw, yw, zw, inv_w = raster.window_coordinates(out_rows[:, :4], (0, 0, 16, 16))
    X, Y = raster.snap(xw)[out_tris], raster.snap(yw)[out_tris]
    grid = SampleGrid(16, 16, 1)
    count = np.zeros(256, dtype=int)
    for k in range(len(out_tris)):
        tt = _grid_tris(X[k:k + 1], Y[k:k + 1])
        count += raster.rasterize_region(tt, np.array([0]), grid, 0, "ALWAYS", 1.0, 16, 16).tri == 0
    assert count.max() == 1 and count.sum() > 60
    # the clipped-in vertices on the shared edge are bit-identical in both triangles
    edge = [tuple(r) for r in out_rows[len(rows):]]
    assert len(set(edge)) < len(edge)

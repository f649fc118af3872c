"""Float64 oracles of the RenderMan-style run cases (tests/pfman/run/rsl/*.sl).

One function per case, written from the case's source and the RenderMan
Interface's definitions (never from pfman or the simulator):
``fn(params, g, lights=None, textures=None) -> {output name: values}``;
``params`` are the case's uniform values over the shader's defaults, ``g``
the scene (test_rsl_cases.scene).  Light oracles ``light_<name>(params, Ps)``
return ``{"Cl", "L" (from the light to Ps), "ambient"}`` like shader_oracles'.
"""
from __future__ import annotations

import numpy as np

from shader_oracles import _p, ambient, col, diffuse, dot, faceforward, length, mix, normalize


# ------------------------------------------------------------------ displacement
def displacement_ripples(params, g):
    p = _p({"Km": 0.1, "freq": 10.0}, params)
    Nn = normalize(g["N"])
    P = g["P"] + (p["Km"] * np.sin(p["freq"] * g["s"]))[:, None] * Nn
    return {"P": P, "N": Nn}


# ------------------------------------------------------------------ volume
def volume_fog(params, g):
    p = _p({"distance": 1.0, "background": 0.0}, params)
    d = 1 - np.exp(-length(g["I"]) / p["distance"])
    n = len(d)
    return {"Ci": mix(g["Ci"], col(p["background"], n), d), "Oi": mix(g["Oi"], np.ones((n, 3)), d)}


# ------------------------------------------------------------------ imager
def imager_background(params, g):
    p = _p({"bgcolor": 1.0, "background": 1.0}, params)
    n = len(g["alpha"])
    Ci = g["Ci"] + (1 - g["alpha"])[:, None] * col(p["bgcolor"], n) * p["background"]
    return {"Ci": Ci, "Oi": np.ones((n, 3)), "alpha": np.ones(n)}


# ------------------------------------------------------------------ lights
def light_patch(params, Ps):
    p = _p({"intensity": 1.0, "lightcolor": 1.0, "P": (0.0, 0.0, 0.0), "N": (0.0, 0.0, 1.0)}, params)
    N = np.asarray(p["N"], float) / np.linalg.norm(p["N"])
    L = Ps - np.asarray(p["P"], float)                 # light to surface
    inside = dot(normalize(L), np.broadcast_to(N, L.shape)) > 0   # within PI/2 of N
    Cl = p["intensity"] * col(p["lightcolor"], len(Ps)) * (dot(normalize(L), N) / dot(L, L))[:, None]
    return {"Cl": np.where(inside[:, None], Cl, 0.0), "L": L, "ambient": False}


# ------------------------------------------------------------------ surfaces
def surface_lambert(params, g, lights, textures=None):
    p = _p({"Kd": 1.0}, params)
    Nf = faceforward(normalize(g["N"]), g["I"])
    n = len(Nf)
    Ci = g["Os"] * g["Cs"] * (0.5 * ambient(lights, n) + p["Kd"] * diffuse(Nf, lights))
    return {"Ci": Ci, "Oi": g["Os"]}


# ------------------------------------------------------------------ neighbour differences
def _grid(values, w, h):
    v = np.asarray(values, dtype=np.float64)
    return v.reshape((h, w) + v.shape[1:])


def neighbour_difference(values, w, h, axis):
    """f(next) - f(self), and f(self) - f(previous) in the last column / row:
    the RenderMan derivative's finite difference on the region's grid (our
    model, sim.neighbours), in float64."""
    g = _grid(values, w, h)
    ax = 1 if axis == "x" else 0
    out = np.empty_like(g)
    n = g.shape[ax]
    if n == 1:
        out[...] = 0
    else:
        fwd = np.diff(g, axis=ax)
        idx = [slice(None)] * g.ndim
        idx[ax] = slice(0, n - 1)
        out[tuple(idx)] = fwd
        idx[ax] = n - 1
        last = [slice(None)] * g.ndim
        last[ax] = n - 2
        out[tuple(idx)] = fwd[tuple(last)]
    return out.reshape(np.asarray(values).shape)


def Du(values, g):
    w, h = g["width"], g["height"]
    d = neighbour_difference(values, w, h, "x")
    du = g["du"] if np.ndim(values) == 1 else g["du"][:, None]
    return d / du


def Dv(values, g):
    w, h = g["width"], g["height"]
    d = neighbour_difference(values, w, h, "y")
    dv = g["dv"] if np.ndim(values) == 1 else g["dv"][:, None]
    return d / dv


def displacement_bumps(params, g):
    p = _p({"Km": 0.1, "freq": 5.0}, params)
    amp = p["Km"] * np.sin(p["freq"] * g["s"]) * np.cos(p["freq"] * g["t"])
    P = g["P"] + amp[:, None] * normalize(g["N"])
    N = np.cross(Du(P, g), Dv(P, g))
    return {"P": P, "N": N}


def surface_derivatives(params, g):
    s, t = g["s"], g["t"]
    ss = s * s
    w = (np.abs(Du(s, g) * g["du"]) + np.abs(Dv(s, g) * g["dv"]))
    w = np.maximum(w, 1e-6)
    fs = np.clip((s + w / 2 - 0.5) / w, 0, 1)
    w2 = np.maximum(np.abs(0.25) * 2, 1e-6)
    fs2 = np.clip(((s + s + 0.25) / 2 + w2 / 2 - 0.4) / w2, 0, 1)
    dPu, dPv = Du(g["P"], g) * g["du"][:, None], Dv(g["P"], g) * g["dv"][:, None]
    col = np.stack([s, t, s * t], axis=-1)
    return {"du_ss": Du(ss, g), "dv_st": Dv(s * t, g),
            "deriv": Du(ss * t, g) / Du(s + t, g) + Dv(ss * t, g) / Dv(s + t, g),
            "a": np.linalg.norm(np.cross(dPu, dPv), axis=-1), "fs": fs, "fs2": fs2,
            "dcol": Du(col, g)}


# ------------------------------------------------------------------ splines
# RenderMan's bases (RI 3.2, RiBasis): P(u) = [u^3 u^2 u 1] M [P0 P1 P2 P3]^T,
# segments `step` knots apart; "linear" interpolates P1..P2 (like catmull-rom,
# the first and last knot are not interpolated).
SPLINES = {
    "catmull-rom": (np.array([[-1, 3, -3, 1], [2, -5, 4, -1], [-1, 0, 1, 0], [0, 2, 0, 0]]) / 2, 1),
    "bspline": (np.array([[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 0, 3, 0], [1, 4, 1, 0]]) / 6, 1),
    "bezier": (np.array([[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 3, 0, 0], [1, 0, 0, 0]]), 3),
    "hermite": (np.array([[2, 1, -2, 1], [-3, -2, 3, -1], [0, 1, 0, 0], [1, 0, 0, 0]]), 2),
    "power": (np.eye(4), 4),
    "linear": (np.array([[0, 0, 0, 0], [0, 0, 0, 0], [0, -1, 1, 0], [0, 1, 0, 0]]), 1),
}


def spline(basis, x, knots):
    M, step = SPLINES[basis]
    knots = np.asarray(knots, dtype=np.float64)
    nseg = (len(knots) - 4) // step + 1
    x = np.atleast_1d(np.asarray(x, dtype=np.float64))
    u = np.clip(x, 0, 1) * nseg
    seg = np.minimum(np.floor(u), nseg - 1).astype(int)
    u = u - seg
    powers = np.stack([u ** 3, u ** 2, u, np.ones_like(u)], axis=-1)       # (n, 4)
    weights = powers @ M                                                   # (n, 4)
    rows = np.stack([knots[seg * step + c] for c in range(4)], axis=1)     # (n, 4[, 3])
    return np.einsum("nc,nc...->n...", weights, rows)


def surface_splines(params, g):
    p = _p({"at": 0.6}, params)
    s, t = g["s"], g["t"]
    n = len(s)
    cols = [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0), (0.5, 0.5, 0.5)]
    var_knots = np.stack([np.stack([s, 0 * s, 0 * s], -1), np.stack([0 * s, t, 0 * s], -1),
                          np.tile([0.0, 0, 1], (n, 1)), np.stack([s, t, 0 * s + 1], -1)], 1)
    u = np.clip(s, 0, 1) * 1
    seg = np.minimum(np.floor(u), 0).astype(int)
    powers = np.stack([(u - seg) ** 3, (u - seg) ** 2, u - seg, np.ones(n)], axis=-1)
    var = np.einsum("nc,ncx->nx", powers @ SPLINES["catmull-rom"][0], var_knots)
    return {"cr": spline("catmull-rom", s, [0, 1, 4, 2, 8, 3]),
            "bs": spline("bspline", t, [1, 0, 2, -1, 3]),
            "bz": spline("bezier", s, [0, 2, -1, 1, 3, 0, 2]),
            "he": spline("hermite", s, [0, 1, 2, -1, 1, 0]),
            "li": spline("linear", s, [9, 1, 4, 2, 9]),
            "pw": spline("power", s, [1, -2, 3, 0.5]),
            "col": spline("catmull-rom", t, cols),
            "arr": spline("bspline", s, [2, 0, 1, 3, 1, 2]),
            "var": var,
            "uni": np.full(n, spline("catmull-rom", p["at"], [0, 1, 4, 2, 8, 3])[0])}


# ------------------------------------------------------------------ colour spaces
def _rgb(s, t):
    return np.stack([s, t, 1 - s * t], axis=-1)


# CIE XYZ of linear Rec. 709 RGB, white D65 (ITU-R BT.709); NTSC YIQ (FCC 1953)
XYZ_OF_RGB = np.array([[0.412453, 0.357580, 0.180423], [0.212671, 0.715160, 0.072169],
                       [0.019334, 0.119193, 0.950227]])
YIQ_OF_RGB = np.array([[0.299, 0.587, 0.114], [0.596, -0.274, -0.322], [0.211, -0.523, 0.312]])


def _rows(fn, colors):
    return np.array([fn(*c) for c in colors])


def _hls_to_hsl(hls):
    return hls[:, [0, 2, 1]]


def surface_colorspaces(params, g):
    import colorsys
    s, t = g["s"], g["t"]
    hsv_in = np.stack([s, 0.3 + 0.5 * t, 0.8 + 0 * s], -1)
    hsl_in = np.stack([s, 0.6 + 0 * s, 0.2 + 0.6 * t], -1)
    hsv = _rows(colorsys.hsv_to_rgb, hsv_in)
    hsl = _rows(lambda h, sat, light: colorsys.hls_to_rgb(h, light, sat), hsl_in)
    c = _rgb(s, t)
    xyz = c @ XYZ_OF_RGB.T
    total = xyz.sum(axis=1)
    return {"hsv": hsv, "hsl": hsl, "to_hsv": _rows(colorsys.rgb_to_hsv, c),
            "to_hsl": _hls_to_hsl(_rows(colorsys.rgb_to_hls, c)), "xyz": xyz,
            "yiq": c @ YIQ_OF_RGB.T,
            "xyY": np.stack([xyz[:, 0] / total, xyz[:, 1] / total, xyz[:, 1]], -1),
            "round_trip": c,          # the rgb colour `hsv`, read as (h, s, v), to hsl:
            "hsv_to_hsl": _hls_to_hsl(_rows(colorsys.rgb_to_hls, _rows(colorsys.hsv_to_rgb, hsv)))}


# ------------------------------------------------------------------ Fresnel's equations
def _fresnel(I, N, eta):
    """Unpolarised reflectance (Hecht, Optics, eqs. 4.42-4.43) and the
    refracted direction (Snell's law); I, N unit, I.N < 0."""
    cosi = -dot(I, N)
    sint2 = eta ** 2 * (1 - cosi ** 2)
    cost = np.sqrt(np.maximum(1 - sint2, 0))
    rs = (eta * cosi - cost) / (eta * cosi + cost)
    rp = (cosi - eta * cost) / (cosi + eta * cost)
    kr = np.where(sint2 > 1, 1.0, (rs ** 2 + rp ** 2) / 2)
    T = np.where((sint2 > 1)[:, None], 0.0, eta * I + (eta * cosi - cost)[:, None] * N)
    return kr, T


def surface_fresnel(params, g):
    p = _p({"eta": 0.75}, params)
    I = normalize(g["I"])
    N = faceforward(normalize(g["N"]), g["I"])
    kr, T = _fresnel(I, N, p["eta"])
    kr2, _ = _fresnel(I, N, 1 / p["eta"])
    tir, _ = _fresnel(I, N, 4.0)
    R = I - 2 * dot(I, N)[:, None] * N
    return {"kr": kr, "kt": 1 - kr, "refl": R, "refr": T, "kr2": kr2, "bent": T, "tir": tir,
            "Ci": np.repeat((1 - kr2)[:, None], 3, axis=1)}


# ------------------------------------------------------------------ components
def surface_components(params, g):
    s, t = g["s"], g["t"]
    n = len(s)
    c = np.stack([2 * t, t, s + t], -1)
    qx = s
    qy = qx + t
    q = np.stack([qx, qy, 3 * qy], -1)
    p0, p1 = np.zeros(3), np.array([1.0, 1, 0])
    Q = np.stack([s, 2 * t, 0.5 + 0 * s], -1)
    u = np.clip((Q - p0) @ (p1 - p0) / ((p1 - p0) @ (p1 - p0)), 0, 1)
    dist = np.linalg.norm(Q - (p0 + u[:, None] * (p1 - p0)), axis=-1)
    base = np.stack([s, t, 0.5 + 0 * s], -1) + 0.1
    M = np.array([[2.0, 0, 0, 0], [0, 3, 0, 0], [0, 0, 4, 0], [1, 2, 3, 1]])
    return {"c": c, "q": q, "r": np.floor(s * 5 - 2.3 + 0.5), "isq": 1 / np.sqrt(t + 1),
            "dist": dist, "pc": base ** 1.5,
            "mc": np.array([1.0, 0, 0]) * (1 - t)[:, None] + np.stack([s, t, 1 + 0 * s], -1) * t[:, None],
            "n": np.full(n, 8.0), "m": M[3, 1] * s + 1 + 2 * M[2, 2],
            "det": 24 + t / 24, "ix": s + 1}


# ------------------------------------------------------------------ cellnoise, random
def _cellnoise_reference():
    """tests/mathlib/test_cellnoise.py: mathlib.cellnoise's documented hash on Python integers."""
    import importlib.util
    from pathlib import Path
    path = Path(__file__).resolve().parents[2] / "mathlib" / "test_cellnoise.py"
    spec = importlib.util.spec_from_file_location("_cellnoise_reference", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def cellnoise(*coords):
    return _cellnoise_reference().reference_cellnoise(*coords)


def surface_cellnoise(params, g):
    from test_run_corpus import _noise_reference
    noise = _noise_reference()
    s, t, P = g["s"], g["t"], g["P"]
    f = np.float32
    sf, tf = s.astype(f), t.astype(f)
    Pf = P.astype(f)
    offsets = (0.0, 77.51, 153.13)                      # pfman.lower_builtins.NOISE_OFFSETS
    x, y = np.arange(len(s)) % g["width"], np.arange(len(s)) // g["width"]
    cell_value = _cellnoise_reference().cell_value
    rand = [np.array([cell_value([int(a) & 0xFF, int(b) & 0xFF, seed])
                      for a, b in zip(x, y)]) for seed in ((0 + 1998) & 0xFF, (1 + 1998) & 0xFF)]
    cc = np.stack([cellnoise(sf * f(3) + f(o), tf * f(2) + f(o)) for o in offsets], -1)
    nv = np.stack([noise(*[(Pf[:, a] * f(1.7) + f(o)).astype(np.float64) for a in range(3)])
                   for o in offsets], -1)
    # the host's uniform random(): xorshift32 (Marsaglia 2003) from the frame's
    # seed 1998 (pfman.environment), 24 bits
    x = (1998 * 2654435761 + 1) & 0xFFFFFFFF
    x ^= (x << 13) & 0xFFFFFFFF
    x ^= x >> 17
    x ^= (x << 5) & 0xFFFFFFFF
    return {"c1": cellnoise(sf * f(7)), "c2": cellnoise(sf * f(4), tf * f(3) - f(1)),
            "c3": cellnoise(*(Pf[:, a] * f(2.5) for a in range(3))), "cc": cc, "nv": nv,
            "r": rand[0], "r2": rand[1], "ru": np.full(len(s), (x >> 8) / 2.0 ** 24)}


# ------------------------------------------------------------------ frames: coordinate systems
# Matrices take a point in the named space to "current" (row vectors: p * M),
# as pfman.environment states; the numbers are ours.
FRAMES = {
    "spaces": {
        "spaces": {
            "world": (0.8, 0, -0.6, 0, 0, 1, 0, 0, 0.6, 0, 0.8, 0, 1, -2, 4, 1),
            "shader": (2, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 1, 0, 0.25, 0, -1, 1),
            "screen": (1.5, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1.1, 1, 0, 0, -0.2, 0),
        },
        "options": {"Format": (64, 32, 1), "Clipping": (0.5, 10)},
    },
}


def _m(values):
    return np.asarray(values, dtype=np.float64).reshape(4, 4)


def _inverse(m):
    """Gauss-Jordan in float64 (no LAPACK: the same everywhere)."""
    a = np.concatenate([m.astype(np.float64), np.eye(4)], axis=1)
    for c in range(4):
        p = c + int(np.argmax(np.abs(a[c:, c])))
        a[[c, p]] = a[[p, c]]
        a[c] = a[c] / a[c, c]
        for r in range(4):
            if r != c:
                a[r] = a[r] - a[r, c] * a[c]
    return a[:, 4:]


def _apply(points, m, w=1.0, divide=False):
    """Row vectors [p, w] * m (elementwise products and sums: no BLAS)."""
    p = np.asarray(points, dtype=np.float64)
    hom = np.concatenate([p, np.full((len(p), 1), w)], axis=1)
    out = np.sum(hom[:, :, None] * m[None, :, :], axis=1)
    return out[:, :3] / out[:, 3:4] if divide else out[:, :3]


def surface_transforms(params, g, frame):
    spaces = {k: _m(v) for k, v in frame["spaces"].items()}
    to_world = _inverse(spaces["world"])
    P, I, N = g["P"], g["I"], g["N"]
    n = len(P)
    st1 = np.stack([g["s"], g["t"], np.ones(n)], -1)
    M = _m((1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0.5, 0.25, 0, 1))
    frm = _apply(np.array([[1.0, 0.5, 2.0]]), spaces["shader"])
    return {"pw": _apply(P, to_world), "ps": _apply(P, spaces["shader"] @ to_world),
            "vw": _apply(I, to_world, w=0.0),
            "nw": _apply(N, spaces["world"].T, w=0.0),        # inverse transpose of to_world
            "pscr": _apply(P, _inverse(spaces["screen"]), divide=True),
            "pc": _apply(st1, spaces["shader"]), "pm": _apply(P, M),
            "fr": np.repeat(frm, n, axis=0), "uni": np.repeat(_apply(frm, to_world), n, axis=0),
            "mw": np.full(n, spaces["world"][3, 2])}


# ------------------------------------------------------------------ queries
def surface_queries(params, g, frame, textures):
    n = len(g["s"])
    xres, yres, aspect = frame["options"]["Format"]
    near, far = frame["options"]["Clipping"]
    th, tw = np.asarray(textures["grid"]).shape[:2]
    return {"fmt": np.full((n, 3), [xres, yres, aspect]), "clip": np.full(n, far - near),
            "found": np.full(n, 1 + 1 + 1 + 0 + 1), "rate": np.full(n, 1.0),
            "res": np.full((n, 3), [tw, th, 3]), "ver": np.full(n, 1.0),
            "strs": np.full(n, 1 + 0 + 1 + 1 + 10)}


# ------------------------------------------------------------------ maps
def make_grid():
    """A 4x8 image of 3 channels (texture memory for the map cases)."""
    rng = np.random.default_rng(23)
    return rng.uniform(0, 1, (4, 8, 3)).astype(np.float32)


def make_latlong():
    rng = np.random.default_rng(29)
    return rng.uniform(0, 1, (8, 16, 3)).astype(np.float32)


def make_shadow():
    """A shadow map looking down -z from (0, 0, -2)...: a plane of depths, and
    the matrix taking current space to its s, t (0..1 over x, y in -1.5..1.5)
    and depth (z + 2)."""
    import sim
    depth = np.full((8, 8), 6.0, dtype=np.float32)
    depth[:, :3] = 2.0                                   # an occluder over the left columns
    m = (1 / 3, 0, 0, 0, 0, 1 / 3, 0, 0, 0, 0, 1, 0, 0.5, 0.5, 2, 1)
    return sim.ShadowMap(depth, m)


def _texel(image, s, t, wrap=True):
    img = np.asarray(image, dtype=np.float64)
    h, w = img.shape[:2]
    col = np.floor(np.asarray(s, np.float32).astype(np.float64) * w)
    row = np.floor(np.asarray(t, np.float32).astype(np.float64) * h)
    col = np.mod(col, w) if wrap else np.clip(col, 0, w - 1)
    row = np.mod(row, h) if wrap else np.clip(row, 0, h - 1)
    return img[row.astype(int), col.astype(int)]


def surface_maps(params, g, textures):
    s, t = g["s"], g["t"]
    grid = textures["grid"]
    f = np.float32
    ss, tt = (s * f(2)).astype(f), (t * f(1.5) + f(0.1)).astype(f)
    one = _texel(grid, ss, tt)                            # (n, 3)
    b = 0.25
    taps = [_texel(grid, (ss + f(ds * b)).astype(f), (tt + f(dt * b)).astype(f))
            for ds, dt in ((-0.5, -0.5), (0.5, -0.5), (-0.5, 0.5), (0.5, 0.5))]
    blurred = (taps[0] + taps[1] + taps[2] + taps[3]) * 0.25
    # environment: d = normalize(R); s = 1/2 + atan2(d.x, -d.z)/(2 pi), t = acos(d.y)/pi
    R = normalize(g["I"] - 2 * dot(g["I"], normalize(g["N"]))[:, None] * normalize(g["N"]))
    es = 0.5 + np.arctan2(R[:, 0], -R[:, 2]) / (2 * np.pi)
    et = np.arccos(R[:, 1]) / np.pi
    env = _texel(textures["sky"], es, et)
    # shadow: (x, y, z, w) = (P, 1) M; the fraction of taps whose depth z/w is behind the map
    sm = textures["occluder"]
    M = np.asarray(sm.matrix, dtype=np.float64).reshape(4, 4)
    hom = np.sum(np.concatenate([g["P"], np.ones((len(s), 1))], 1)[:, :, None] * M[None], axis=1)
    ms, mt, mz = hom[:, 0] / hom[:, 3], hom[:, 1] / hom[:, 3], hom[:, 2] / hom[:, 3]
    total = np.zeros(len(s))
    side = 2
    for k in range(4):
        ds = ((k % side + 0.5) / side - 0.5) * 0.1
        dt = ((k // side + 0.5) / side - 0.5) * 0.1
        h, w = sm.depth.shape
        col, row = np.floor((ms + ds) * w), np.floor((mt + dt) * h)
        inside = (col >= 0) & (col < w) & (row >= 0) & (row < h)
        d = np.asarray(sm.depth, np.float64)[np.clip(row, 0, h - 1).astype(int),
                                              np.clip(col, 0, w - 1).astype(int)]
        total += (inside & (mz - 0.01 > d)).astype(float)
    return {"ch1": one[:, 1], "fill": np.stack([one[:, 2], np.full(len(s), 0.5), np.full(len(s), 0.5)], -1),
            "blur": blurred, "env": env, "sh": total / 4, "missing": np.full((len(s), 3), 0.25)}


def volume_depthcue(params, g, frame):
    p = _p({"mindistance": 0.0, "maxdistance": 1.0, "background": 0.0}, params)
    near, far = frame["options"]["Clipping"]
    depth = (g["P"][:, 2] - near) / (far - near)       # camera = current space
    d = np.clip((depth - p["mindistance"]) / (p["maxdistance"] - p["mindistance"]), 0, 1)
    return {"Ci": mix(g["Ci"], col(p["background"], len(d)), d)}


def imager_exposure(params, g):
    p = _p({"gain": 1.0, "gamma": 1.0, "one": 255.0, "min": 0.0, "max": 255.0}, params)
    c = (g["Ci"] * p["gain"]) ** (1 / p["gamma"])
    return {"Ci": np.clip(np.floor(p["one"] * c), p["min"], p["max"]),
            "Oi": np.repeat(g["alpha"][:, None], 3, axis=1)}


def light_shadowspot(params, Ps):
    p = _p({"intensity": 1.0, "lightcolor": 1.0, "from": (0, 0, -2), "to": (0, 0, 1),
            "coneangle": np.radians(60), "shadowname": "", "samples": 1, "blur": 0.0,
            "bias": 0.0}, params)
    frm, to = np.asarray(p["from"], float), np.asarray(p["to"], float)
    A = (to - frm) / np.linalg.norm(to - frm)
    L = Ps - frm
    inside = dot(normalize(L), A) > np.cos(p["coneangle"])
    Cl = p["intensity"] * col(p["lightcolor"], len(Ps)) / dot(L, L)[:, None]
    if p["shadowname"]:
        sm = make_shadow()
        M = np.asarray(sm.matrix, dtype=np.float64).reshape(4, 4)
        hom = np.sum(np.concatenate([Ps, np.ones((len(Ps), 1))], 1)[:, :, None] * M[None], axis=1)
        ms, mt, mz = hom[:, 0] / hom[:, 3], hom[:, 1] / hom[:, 3], hom[:, 2] / hom[:, 3]
        n = int(p["samples"])
        side = int(np.ceil(np.sqrt(n)))
        total = np.zeros(len(Ps))
        for k in range(n):
            ds = ((k % side + 0.5) / side - 0.5) * p["blur"] if side > 1 else 0.0
            dt = ((k // side + 0.5) / side - 0.5) * p["blur"] if side > 1 else 0.0
            h, w = sm.depth.shape
            c, r = np.floor((ms + ds) * w), np.floor((mt + dt) * h)
            ok = (c >= 0) & (c < w) & (r >= 0) & (r < h)
            d = np.asarray(sm.depth, np.float64)[np.clip(r, 0, h - 1).astype(int),
                                                  np.clip(c, 0, w - 1).astype(int)]
            total += (ok & (mz - p["bias"] > d)).astype(float)
        Cl = Cl * (1 - total / n)[:, None]
    return {"Cl": np.where(inside[:, None], Cl, 0.0), "L": L, "ambient": False}


def surface_resizable(params, g):
    s, t = g["s"], g["t"]
    n = len(s)
    # a: s, t, st, 2 (length 4), pop -> 2, push 5, push s + 1: s, t, st, 5, s + 1
    # b: t, then resized to 3 (the new elements are 0)
    return {"total": s + t + s * t + 5 + (s + 1) + t, "len": np.full(n, 4 * 10 + 5 + 300.0),
            "last": s + 1, "popped": np.full(n, 2.0)}

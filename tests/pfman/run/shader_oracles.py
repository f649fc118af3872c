"""Independent float64 numpy evaluations of every corpus shader's formula.

One function per shader, written by hand from the shader source and
RenderMan's definitions (never from the compiler or the simulator):

* lights: ``light_<name>(params, Ps) -> {"Cl": (n,3), "L": (n,3), "ambient": bool}``
  with ``L`` the light-side vector (from the light to ``Ps``; RenderMan's L
  inside ``illuminate``/``solar``).  Ambient lights (no illuminate/solar) have
  ``L = 0``.
* surfaces: ``surface_<name>(params, g, lights) -> {"Ci": (n,3), "Oi": (n,3)}``
  with ``g`` the standard parameters (``scene.surface_inputs``) and ``lights``
  a list of light results.  Inside ``illuminance`` the surface sees
  ``L = -light L`` (from the surface towards the light).

RenderMan definitions used (RenderMan Interface 3.1, shading language):
    ambient()              sum of Cl of the ambient lights
    diffuse(N)             sum over non-ambient lights with Ln.N > 0 of Cl * Ln.N
    specular(N, V, r)      sum over non-ambient lights with Ln.N > 0 of
                           Cl * max(0, N.H)^(1/r), H = normalize(Ln + V)
    illuminance(P, N, a)   the lights whose L lies within angle a of N
    faceforward(N, I)      N if I.N < 0 else -N  (2-argument form; Nref = N --
                           the scene sets Ng = N, so the Ng form agrees)
    smoothstep(a, b, x)    0 below a, 1 at/above b, else u*u*(3-2u), u = (x-a)/(b-a)
    step(a, x)             0 if x < a else 1
    mod(a, b)              a - b*floor(a/b)
    reflect(I, N)          I - 2*(I.N)*N
    mix(a, b, f)           a*(1-f) + b*f
Missing: ``noise`` -- pass a float64 reference of mathlib's algorithm as
``noise=`` (its definition lives with mathlib's issue).
"""

from __future__ import annotations

import numpy as np

# ------------------------------------------------------------------ helpers


def dot(a, b):
    return np.sum(a * b, axis=-1)


def normalize(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def length(v):
    return np.linalg.norm(v, axis=-1)


def faceforward(n, i):
    return np.where((dot(i, n) < 0)[..., None], n, -n)


def smoothstep(a, b, x):
    u = np.clip((x - a) / (b - a), 0.0, 1.0)
    return np.where(x < a, 0.0, np.where(x >= b, 1.0, u * u * (3 - 2 * u)))


def step(a, x):
    return np.where(x < a, 0.0, 1.0)


def mod(a, b):
    return a - b * np.floor(a / b)


def mix(a, b, f):
    f = np.asarray(f)
    if f.ndim and np.ndim(a) == 2 and f.ndim == 1:
        f = f[:, None]
    return a * (1 - f) + b * f


def col(c, n):
    """A colour parameter (scalar or triple) as (n, 3)."""
    return np.broadcast_to(np.asarray(c, dtype=np.float64), (n, 3)).astype(np.float64)


def _p(defaults: dict, params: dict | None) -> dict:
    out = dict(defaults)
    for k, v in (params or {}).items():
        if k not in defaults:
            raise KeyError(f"unknown parameter {k!r}; the shader has {sorted(defaults)}")
        out[k] = v
    return out


def ambient(lights, n):
    c = np.zeros((n, 3))
    for li in lights:
        if li["ambient"]:
            c += li["Cl"]
    return c


def _lit(lights, normal, angle=np.pi / 2):
    """(Cl, Ln) of the non-ambient lights within ``angle`` of ``normal``."""
    for li in lights:
        if li["ambient"]:
            continue
        Ls = -li["L"]
        Ln = normalize(Ls)
        inside = dot(Ln, normal) > np.cos(angle) if angle < np.pi / 2 else dot(Ln, normal) > 0
        yield li["Cl"] * inside[:, None], Ln, Ls, inside


def diffuse(normal, lights):
    c = np.zeros(normal.shape)
    for Cl, Ln, _, inside in _lit(lights, normal):
        c += Cl * np.where(inside, dot(Ln, normal), 0.0)[:, None]
    return c


def specular(normal, V, roughness, lights):
    c = np.zeros(normal.shape)
    for Cl, Ln, _, inside in _lit(lights, normal):
        H = normalize(Ln + V)
        c += Cl * np.where(inside, np.maximum(0.0, dot(normal, H)) ** (1 / roughness), 0.0)[:, None]
    return c


def _nf(g):
    return faceforward(normalize(g["N"]), g["I"])


def _v(g):
    return -normalize(g["I"])


# ------------------------------------------------------------------ lights

def light_ambientlight(params, Ps):
    p = _p({"intensity": 1.0, "lightcolor": 1.0}, params)
    n = len(Ps)
    return {"Cl": p["intensity"] * col(p["lightcolor"], n), "L": np.zeros((n, 3)),
            "ambient": True}


def light_pointlight(params, Ps):
    p = _p({"intensity": 1.0, "lightcolor": 1.0, "from": (0.0, 0.0, 0.0)}, params)
    L = Ps - np.asarray(p["from"], float)
    Cl = p["intensity"] * col(p["lightcolor"], len(Ps)) / dot(L, L)[:, None]
    return {"Cl": Cl, "L": L, "ambient": False}


def light_pf_pointlight(params, Ps):
    p = _p({"intensity": 1.0, "lightcolor": (1.0, 1.0, 1.0), "from": (0.0, 0.0, 0.0)}, params)
    return light_pointlight(p, Ps)


def light_distantlight(params, Ps):
    p = _p({"intensity": 1.0, "lightcolor": 1.0, "from": (0.0, 0.0, 0.0),
            "to": (0.0, 0.0, 1.0)}, params)
    axis = np.asarray(p["to"], float) - np.asarray(p["from"], float)
    n = len(Ps)
    return {"Cl": p["intensity"] * col(p["lightcolor"], n), "L": np.tile(axis, (n, 1)),
            "ambient": False}


def light_spotlight(params, Ps):
    p = _p({"intensity": 1.0, "lightcolor": 1.0, "from": (0.0, 0.0, 0.0), "to": (0.0, 0.0, 1.0),
            "coneangle": np.radians(30), "conedeltaangle": np.radians(5),
            "beamdistribution": 2.0}, params)
    frm, to = np.asarray(p["from"], float), np.asarray(p["to"], float)
    A = (to - frm) / np.linalg.norm(to - frm)
    outer = np.cos(p["coneangle"])
    inner = np.cos(p["coneangle"] - p["conedeltaangle"])
    L = Ps - frm
    cosangle = dot(L, A) / length(L)
    inside = cosangle >= np.cos(p["coneangle"])     # illuminate(from, A, coneangle)
    atten = np.abs(cosangle) ** p["beamdistribution"] / dot(L, L)
    atten = atten * smoothstep(outer, inner, cosangle)
    Cl = np.where(inside[:, None], atten[:, None] * p["intensity"] * col(p["lightcolor"], len(Ps)),
                  0.0)
    return {"Cl": Cl, "L": L, "ambient": False}


# ------------------------------------------------------------------ surfaces

def surface_constant(params, g, lights):
    _p({}, params)
    return {"Ci": g["Os"] * g["Cs"], "Oi": g["Os"]}


def surface_matte(params, g, lights):
    p = _p({"Ka": 1.0, "Kd": 1.0}, params)
    Nf = _nf(g)
    n = len(Nf)
    Ci = g["Os"] * g["Cs"] * (p["Ka"] * ambient(lights, n) + p["Kd"] * diffuse(Nf, lights))
    return {"Ci": Ci, "Oi": g["Os"]}


def surface_metal(params, g, lights):
    p = _p({"Ka": 1.0, "Ks": 1.0, "roughness": 0.1}, params)
    Nf, V = _nf(g), _v(g)
    n = len(Nf)
    Ci = g["Os"] * g["Cs"] * (p["Ka"] * ambient(lights, n)
                              + p["Ks"] * specular(Nf, V, p["roughness"], lights))
    return {"Ci": Ci, "Oi": g["Os"]}


_PLASTIC = {"Ka": 1.0, "Kd": 0.5, "Ks": 0.5, "roughness": 0.1, "specularcolor": 1.0}


def _plastic(p, g, lights, Ct):
    Nf, V = _nf(g), _v(g)
    n = len(Nf)
    Ci = g["Os"] * (Ct * (p["Ka"] * ambient(lights, n) + p["Kd"] * diffuse(Nf, lights))
                    + col(p["specularcolor"], n) * p["Ks"]
                    * specular(Nf, V, p["roughness"], lights))
    return {"Ci": Ci, "Oi": g["Os"]}


def surface_plastic(params, g, lights):
    return _plastic(_p(_PLASTIC, params), g, lights, g["Cs"])


def surface_paintedplastic(params, g, lights, textures=None):
    """``textures``: name -> (h, w, 3) image; nearest texel, repeat wrap."""
    p = _p({**_PLASTIC, "texturename": ""}, params)
    Ct = g["Cs"]
    if p["texturename"] != "":
        img = np.asarray(textures[p["texturename"]], float)
        th, tw = img.shape[:2]
        colx = np.floor(g["s"] * tw).astype(int) % tw
        row = np.floor(g["t"] * th).astype(int) % th
        Ct = Ct * img[row, colx]
    return _plastic(p, g, lights, Ct)


_BRICK = {"width": 0.25, "height": 0.08, "mortar": 0.01,
          "brick_color": (0.6, 0.15, 0.1), "mortar_color": (0.7, 0.7, 0.65), "Ka": 1.0, "Kd": 0.8}


def _brick(p, g, lights, ss, tt, row):
    n = len(ss)
    ss = np.where(mod(row, 2) == 0, ss + p["width"] / 2, ss)
    ss = mod(ss, p["width"])
    tt = mod(tt, p["height"])
    surface_color = np.where(((ss < p["mortar"]) | (tt < p["mortar"]))[:, None],
                             col(p["mortar_color"], n), col(p["brick_color"], n))
    Nf = _nf(g)
    Ci = g["Os"] * surface_color * (p["Ka"] * ambient(lights, n) + p["Kd"] * diffuse(Nf, lights))
    return {"Ci": Ci, "Oi": g["Os"]}


def surface_brick(params, g, lights):
    p = _p(_BRICK, params)
    # fixed<8,0> row = tt / height: the float -> fixed conversion rounds
    # down (fixed-point casts default to "down", fixedfloat.rounding)
    row = np.floor(g["t"] / p["height"])
    return _brick(p, g, lights, g["s"], g["t"], row)


def surface_pf_brick(params, g, lights):
    p = _p({**_BRICK, "height": 0.0625, "mortar": 0.0078125}, params)
    # s, t, width, height, mortar are unsigned fixed<16,16>: the scene's s, t
    # and the defaults are exact there, width/2 is exact, and fixed mod of
    # exact values is exact: the float64 formula is exact too
    row = np.floor(g["t"] / p["height"])
    return _brick(p, g, lights, g["s"], g["t"], row)


def surface_pf_plastic(params, g, lights):
    p = _p({"Ka": 0.25, "Kd": 0.5, "Ks": 0.5, "shininess": 20.0,
            "specularcolor": (1.0, 1.0, 1.0)}, params)
    Nf, V = _nf(g), _v(g)
    n = len(Nf)
    dsum, ssum = np.zeros((n, 3)), np.zeros((n, 3))
    for Cl, Ln, Ls, inside in _lit(lights, Nf):          # illuminance(P, Nf, PI/2)
        H = normalize(Ln + V)
        dsum += np.where(inside[:, None], Cl * dot(Nf, Ln)[:, None], 0.0)
        ssum += np.where(inside[:, None],
                         Cl * (np.maximum(0.0, dot(Nf, H)) ** p["shininess"])[:, None], 0.0)
    Ci = g["Os"] * (g["Cs"] * (p["Ka"] * ambient(lights, n) + p["Kd"] * dsum)
                    + col(p["specularcolor"], n) * p["Ks"] * ssum)
    return {"Ci": Ci, "Oi": g["Os"]}


def _mandel(p, g):
    cr = p["center_x"] + p["zoom"] * (2 * g["s"] - 1)
    ci = p["center_y"] + p["zoom"] * (2 * g["t"] - 1)
    zr = zi = np.zeros_like(cr)
    count = np.zeros_like(cr)
    i = 0.0
    while i < p["max_iterations"]:
        zr2, zi2 = zr * zr, zi * zi
        on = zr2 + zi2 <= 4
        prod = zr * zi
        zi = np.where(on, prod + prod + ci, zi)
        zr = np.where(on, zr2 - zi2 + cr, zr)
        count = count + on
        i += 1
    shade = count / p["max_iterations"]
    return {"Ci": np.stack([shade, shade * shade, np.sqrt(shade)], axis=-1), "Oi": g["Os"],
            "count": count}


_MANDEL = {"max_iterations": 64.0, "zoom": 1.5, "center_x": -0.5, "center_y": 0.0}


def surface_mandelbrot_float(params, g, lights):
    return _mandel(_p(_MANDEL, params), g)


def _wrap(n: int, bits: int) -> int:
    """An integer wrapped into ``bits``-bit two's complement."""
    return (n + (1 << (bits - 1))) % (1 << bits) - (1 << (bits - 1))


def surface_mandelbrot_fixed(params, g, lights):
    """Exact integer evaluation of the fixed<32,29> iteration (integers count
    2**-29 for z and c, 2**-42 for the squares and the product).

    The offset ``zoom*(2*s - 1)`` is binary32 (numpy float32 in the source's
    order), converted to fixed<32,29> rounding down (floor); the centre (a
    fixed<32,29> parameter: the defaults are exact) is added exactly.  Each
    iteration: zr2 = floor(zr*zr / 2**16) (the 2**-58 product truncated to
    fixed<48,42>), zi2 and p = floor(zr*zi / 2**16) likewise; while zr2 + zi2
    <= 4: zi = floor(clamp(2p + ci, -4, 4 - 2**-29) / 2**13) and zr likewise
    from zr2 - zi2 + cr -- the clamp at 2**-42, then the store's floor into
    fixed<32,29>; count += 1.  Stores wrap (two's complement), which the
    clamps make moot."""
    p = _p(_MANDEL, params)
    f = np.float32
    s, t = g["s"].astype(f), g["t"].astype(f)
    dr = f(p["zoom"]) * (f(2) * s - f(1))
    di = f(p["zoom"]) * (f(2) * t - f(1))
    one = 1 << 29
    lo, hi = -4 << 42, (4 << 42) - (1 << 13)
    cx, cy = (int(np.floor(p[k] * one)) for k in ("center_x", "center_y"))
    counts = []
    for a, b in zip(dr.astype(np.float64), di.astype(np.float64)):
        cr_i = _wrap(_wrap(int(np.floor(a * one)), 32) + cx, 32)
        ci_i = _wrap(_wrap(int(np.floor(b * one)), 32) + cy, 32)
        zr = zi = 0
        n = 0
        for _ in range(int(p["max_iterations"])):
            zr2, zi2 = (zr * zr) >> 16, (zi * zi) >> 16
            if zr2 + zi2 <= 4 << 42:
                prod = (zr * zi) >> 16
                zi = _wrap(min(max(prod + prod + (ci_i << 13), lo), hi) >> 13, 32)
                zr = _wrap(min(max(zr2 - zi2 + (cr_i << 13), lo), hi) >> 13, 32)
                n += 1
        counts.append(n)
    count = np.array(counts, dtype=np.float64)
    shade = count / p["max_iterations"]
    return {"Ci": np.stack([shade, shade * shade, np.sqrt(shade)], axis=-1), "Oi": g["Os"],
            "count": count}


def surface_ripple(params, g, lights):
    p = _p({"Ka": 0.2, "Kd": 0.3, "Ks": 0.8, "roughness": 0.05, "center_s": 0.5, "center_t": 0.5,
            "frequency": 40.0, "amplitude": 0.15, "damping": 3.0,
            "water_color": (0.05, 0.2, 0.3), "sky_color": (0.55, 0.7, 0.95),
            "horizon_color": (0.9, 0.9, 0.85)}, params)
    ds = g["s"] - p["center_s"]
    dt = g["t"] - p["center_t"]
    radius = np.sqrt(ds * ds + dt * dt)
    slope = p["amplitude"] * np.exp(-p["damping"] * radius) * p["frequency"] \
        * np.cos(p["frequency"] * radius)
    big = radius > 0.0001
    safe = np.where(big, radius, 1.0)
    ns = np.where(big, slope * ds / safe, 0.0)
    nt = np.where(big, slope * dt / safe, 0.0)
    Nr = normalize(normalize(g["N"]) - ns[:, None] * normalize(g["dPdu"])
                   - nt[:, None] * normalize(g["dPdv"]))
    Nf = faceforward(Nr, g["I"])
    V = _v(g)
    In = normalize(g["I"])
    R = In - 2 * dot(In, Nf)[:, None] * Nf
    up = np.clip(R[:, 2], 0, 1)
    n = len(Nf)
    reflected = mix(col(p["horizon_color"], n), col(p["sky_color"], n), up)
    Ci = g["Os"] * (col(p["water_color"], n) * (p["Ka"] * ambient(lights, n)
                                                + p["Kd"] * diffuse(Nf, lights))
                    + reflected * p["Ks"] * (0.3 + 0.7 * (1 - np.abs(dot(Nf, V))) ** 5)[:, None]
                    + p["Ks"] * specular(Nf, V, p["roughness"], lights))
    return {"Ci": Ci, "Oi": g["Os"]}


def surface_fancybrick(params, g, lights, noise=None):
    """``noise(*coords) -> float64 array``: mathlib's noise reference."""
    p = _p({"Ka": 1.0, "Kd": 0.8, "Ks": 0.1, "roughness": 0.3, "width": 0.25, "height": 0.08,
            "mortar": 0.01, "groove_depth": 0.4, "grain": 0.15, "swirl": 0.2,
            "brick_variation": 0.25, "brick_color": (0.6, 0.15, 0.1),
            "mortar_color": (0.7, 0.7, 0.65)}, params)
    if noise is None:
        raise NotImplementedError("fancybrick's oracle needs a noise reference (noise=...)")
    s, t = g["s"], g["t"]
    n = len(s)
    row = np.floor(t / p["height"])
    ss = np.where(mod(row, 2) == 0, s + p["width"] / 2, s)
    column = np.floor(ss / p["width"])
    ss = mod(ss, p["width"])
    tt = mod(t, p["height"])
    brick_id = column * 13 + row * 7
    per_brick = p["brick_variation"] * (noise(brick_id) - 0.5)
    swirls = p["swirl"] * (noise(s * 30, t * 30) - 0.5)
    grains = p["grain"] * (noise(s * 400, t * 400) - 0.5)
    clay = col(p["brick_color"], n) * (1 + per_brick + swirls)[:, None]
    w, h, m = p["width"], p["height"], p["mortar"]
    ws = smoothstep(0, m, ss) * (1 - smoothstep(w - m, w, ss))
    wt = smoothstep(0, m, tt) * (1 - smoothstep(h - m, h, tt))
    in_brick = ws * wt
    surface_color = mix(col(p["mortar_color"], n), clay, in_brick) * (1 + grains)[:, None]
    eps = m / 4
    ws_e = smoothstep(0, m, ss + eps) * (1 - smoothstep(w - m, w, ss + eps))
    wt_e = smoothstep(0, m, tt + eps) * (1 - smoothstep(h - m, h, tt + eps))
    dh_ds = p["groove_depth"] * (ws_e - ws) * wt / eps * m
    dh_dt = p["groove_depth"] * ws * (wt_e - wt) / eps * m
    Nb = normalize(normalize(g["N"]) - dh_ds[:, None] * normalize(g["dPdu"])
                   - dh_dt[:, None] * normalize(g["dPdv"]))
    Nf = faceforward(Nb, g["I"])
    V = _v(g)
    Ci = g["Os"] * (surface_color * (p["Ka"] * ambient(lights, n) + p["Kd"] * diffuse(Nf, lights))
                    + p["Ks"] * specular(Nf, V, p["roughness"], lights))
    return {"Ci": Ci, "Oi": g["Os"]}


def surface_woodplanks(params, g, lights, noise=None):
    p = _p({"Ka": 1.0, "Kd": 0.7, "Ks": 0.3, "roughness": 0.15, "plank_width": 0.1,
            "plank_length": 0.6, "gap": 0.004, "ring_scale": 25.0, "grain_scale": 6.0,
            "light_wood": (0.75, 0.55, 0.32), "dark_wood": (0.45, 0.27, 0.12),
            "gap_color": (0.1, 0.07, 0.04)}, params)
    if noise is None:
        raise NotImplementedError("woodplanks' oracle needs a noise reference (noise=...)")
    s, t = g["s"], g["t"]
    n = len(s)
    column = np.floor(s / p["plank_width"])
    ss = s - column * p["plank_width"]
    tt = t + column * 0.37 * p["plank_length"]
    row = np.floor(tt / p["plank_length"])
    tt = tt - row * p["plank_length"]
    plank_id = column * 17 + row * 5
    offset = 10 * noise(plank_id)
    x = ss * p["ring_scale"] + offset
    y = tt * 2 + offset
    wobble = noise(x * 0.5, y * p["grain_scale"])
    r = np.sqrt(x * x + 0.3 * y) + wobble
    ring = smoothstep(0.2, 0.8, r - np.floor(r))
    wood = mix(col(p["light_wood"], n), col(p["dark_wood"], n), ring)
    wood = wood * (0.85 + 0.3 * noise(ss * 200, tt * 8))[:, None]
    in_gap = 1 - step(p["gap"], ss) * step(p["gap"], tt)
    base = mix(wood, col(p["gap_color"], n), in_gap)
    Nf, V = _nf(g), _v(g)
    Ci = g["Os"] * (base * (p["Ka"] * ambient(lights, n) + p["Kd"] * diffuse(Nf, lights))
                    + (1 - in_gap)[:, None] * p["Ks"] * specular(Nf, V, p["roughness"], lights))
    return {"Ci": Ci, "Oi": g["Os"]}


# ------------------------------------------------------------------ the picture shaders
# (seed Figure 1: realbrick, ripplemirror, planks, bowlingpin).  Their light
# loops are `illuminance(P)`: every non-ambient light, no cone.

def _lights_all(lights):
    """(Cl, Ln) of every non-ambient light (``illuminance(P)``)."""
    for li in lights:
        if not li["ambient"]:
            yield li["Cl"], normalize(-li["L"])


def lookup(image, s, t):
    """Nearest texel with repeat wrap (sim.isa.TextureLookup): row floor(t h)
    mod h, column floor(s w) mod w."""
    img = np.asarray(image, float)
    th, tw = img.shape[:2]
    return img[np.floor(t * th).astype(int) % th, np.floor(s * tw).astype(int) % tw]


_V_INFINITE = np.array([0.0, 0.0, 1.0])


def _blinn(Nf, Ln, power):
    """max(0, Nf.H)^power, H = normalize(Ln + (0, 0, 1))."""
    return np.maximum(0.0, dot(Nf, normalize(Ln + _V_INFINITE))) ** power


def surface_realbrick(params, g, lights, noise=None):
    """s, t, width, height, mortar are unsigned fixed<16,16>: exact for the
    scene's s, t and sizes that are multiples of 2**-16 (the test's); the
    brick's row and column are floors (fixed<8,0> stores round down), and
    the half-brick offset wraps modulo 1 (a store into unsigned fixed<16,16>),
    which moves the column but not the brick coordinates when 1 is a whole
    number of bricks."""
    p = _p({"width": 0.0625, "height": 0.03125, "mortar": 0.003,
            "brick_color": (0.6, 0.15, 0.1), "mortar_color": (0.7, 0.7, 0.65), "Ka": 0.5,
            "Kd": 0.9, "groove": 0.6, "grain": 0.25, "swirl": 0.35, "variation": 0.35}, params)
    if noise is None:
        raise NotImplementedError("realbrick's oracle needs a noise reference (noise=...)")
    s, t = g["s"], g["t"]
    n = len(s)
    row = np.floor(t / p["height"])
    ss = mod(np.where(mod(row, 2) == 0, s + p["width"] / 2, s), 1.0)
    column = np.floor(ss / p["width"])
    ss = mod(ss, p["width"])
    tt = mod(t, p["height"])
    tone = 1 + p["variation"] * (noise(column * 13 + row * 7 + 0.5) - 0.5)
    swirls = p["swirl"] * (noise(s * 24, t * 24) - 0.5)
    grains = 1 + p["grain"] * (noise(s * 400, t * 400) - 0.5)
    color = col(p["brick_color"], n) * (tone + swirls)[:, None]
    in_s, in_t = ss < p["mortar"], tt < p["mortar"]
    color = np.where((in_s | in_t)[:, None], col(p["mortar_color"], n), color)
    slope_s = np.where(in_s, p["groove"] * (2 * ss / p["mortar"] - 1), 0.0)
    slope_t = np.where(in_t, p["groove"] * (2 * tt / p["mortar"] - 1), 0.0)
    color = color * grains[:, None]
    Nf = faceforward(normalize(normalize(g["N"]) - slope_s[:, None] * normalize(g["dPdu"])
                               - slope_t[:, None] * normalize(g["dPdv"])), g["I"])
    dsum = np.zeros((n, 3))
    for Cl, Ln in _lights_all(lights):
        dsum += Cl * np.maximum(0.0, dot(Nf, Ln))[:, None]
    Ci = color * (p["Ka"] * ambient(lights, n) + p["Kd"] * dsum)
    return {"Ci": Ci, "Oi": np.ones((n, 3))}


def surface_ripplemirror(params, g, lights, textures=None):
    p = _p({"Kr": 0.9, "Ks": 0.8, "drop1_s": 0.35, "drop1_t": 0.6, "drop2_s": 0.7,
            "drop2_t": 0.3, "frequency": 80.0, "amplitude": 0.0006, "damping": 5.0,
            "phase": 0.0, "envmap": "", "tint": (0.9, 0.93, 0.97)}, params)
    s, t = g["s"], g["t"]
    n = len(s)
    slope_s = slope_t = 0.0
    for cs, ct in ((p["drop1_s"], p["drop1_t"]), (p["drop2_s"], p["drop2_t"])):
        ds, dt = s - cs, t - ct
        r = np.sqrt(ds * ds + dt * dt) + 0.001
        k = (p["amplitude"] * p["frequency"] * np.cos(p["frequency"] * r - p["phase"])
             / (r * (1 + p["damping"] * r)))
        slope_s, slope_t = slope_s + k * ds, slope_t + k * dt
    Nr = normalize(normalize(g["N"]) - slope_s[:, None] * normalize(g["dPdu"])
                   - slope_t[:, None] * normalize(g["dPdv"]))
    In = normalize(g["I"])
    R = In - 2 * dot(In, Nr)[:, None] * Nr
    m = 0.5 / np.sqrt(R[:, 0] ** 2 + R[:, 1] ** 2 + (R[:, 2] + 1) ** 2)
    reflected = lookup(textures[p["envmap"]], R[:, 0] * m + 0.5, R[:, 1] * m + 0.5)
    spec = np.zeros((n, 3))
    for Cl, Ln in _lights_all(lights):
        spec += Cl * _blinn(Nr, Ln, 64)[:, None]
    Ci = p["Kr"] * col(p["tint"], n) * reflected + p["Ks"] * spec
    return {"Ci": Ci, "Oi": np.ones((n, 3))}


def _lit_plastic(p, g, lights, base, power):
    """Ka ambient() base + the light loop of planks and bowlingpin: where
    Nf.Ln > 0, Cl (Kd (Nf.Ln) base + Ks max(0, Nf.H)^power)."""
    Nf = normalize(g["N"])
    n = len(Nf)
    lit = np.zeros((n, 3))
    for Cl, Ln in _lights_all(lights):
        d = dot(Nf, Ln)
        term = Cl * (p["Kd"] * d[:, None] * base + p["Ks"] * _blinn(Nf, Ln, power)[:, None])
        lit += np.where((d > 0)[:, None], term, 0.0)
    return {"Ci": p["Ka"] * ambient(lights, n) * base + lit, "Oi": np.ones((n, 3))}


def surface_planks(params, g, lights, textures=None):
    p = _p({"Ka": 0.5, "Kd": 0.8, "Ks": 0.25, "plank_width": 0.1, "plank_length": 0.8,
            "gap": 0.004, "wood_width": 0.5, "woodmap": "", "gap_color": (0.08, 0.05, 0.03)},
           params)
    s, t = g["s"], g["t"]
    n = len(s)
    column = np.floor(s * (1 / p["plank_width"]))
    ss = s - column * p["plank_width"]
    tt = t + column * (0.37 * p["plank_length"])
    row = np.floor(tt * (1 / p["plank_length"]))
    tt = tt - row * p["plank_length"]
    ws = (ss + column * 0.13 + row * 0.29) * (1 / p["wood_width"])
    wt = (tt + column * 0.61 + row * 0.17) * (1 / p["plank_length"])
    base = lookup(textures[p["woodmap"]], ws, wt)
    base = np.where(((ss < p["gap"]) | (tt < p["gap"]))[:, None], col(p["gap_color"], n), base)
    return _lit_plastic(p, g, lights, base, 16)


def surface_bowlingpin(params, g, lights, textures=None):
    p = _p({"Ka": 0.35, "Kd": 0.75, "Ks": 0.5, "pin_color": (0.95, 0.93, 0.88),
            "decal_t0": 0.55, "decal_t1": 0.8, "decal": "", "decal_mask": ""}, params)
    s, t = g["s"], g["t"]
    n = len(s)
    dt = (t - p["decal_t0"]) * (1 / (p["decal_t1"] - p["decal_t0"]))
    a = lookup(textures[p["decal_mask"]], s, dt)
    a = np.where((dt < 0) | (dt >= 1), 0.0, a)
    base = mix(col(p["pin_color"], n), lookup(textures[p["decal"]], s, dt), a)
    return _lit_plastic(p, g, lights, base, 32)


# ------------------------------------------------------------------ OpenGL (three light colours)
# From OpenGL 1.1's lighting equation (section 2.13.1 of its specification):
# infinite viewer (V = +z), one-sided, normalised N.  Cla / Cls are the light's
# ambient and specular colours, already multiplied by attenuation and spot.

def light_opengl_light(params, Ps):
    p = _p({"gl_ambient": (0.0,) * 3, "gl_diffuse": (0.0,) * 3, "gl_specular": (0.0,) * 3,
            "gl_position": (0.0, 0.0, 1.0, 0.0), "gl_spot_direction": (0.0, 0.0, -1.0),
            "gl_spot_exponent": 0.0, "gl_spot_cos_cutoff": -1.0,
            "gl_constant_attenuation": 1.0, "gl_linear_attenuation": 0.0,
            "gl_quadratic_attenuation": 0.0}, params)
    n = len(Ps)
    pos = np.asarray(p["gl_position"], float)
    if pos[3] == 0:
        L, att = np.tile(-pos[:3], (n, 1)), np.ones(n)
    else:
        L = Ps - pos[:3] / pos[3]
        d = length(L)
        att = 1 / (p["gl_constant_attenuation"] + p["gl_linear_attenuation"] * d
                   + p["gl_quadratic_attenuation"] * d * d)
        if p["gl_spot_cos_cutoff"] > -1:
            c = dot(normalize(L), normalize(np.asarray(p["gl_spot_direction"], float)))
            att = np.where(c < p["gl_spot_cos_cutoff"], 0.0,
                           att * np.maximum(c, 1e-30) ** p["gl_spot_exponent"])
    a = att[:, None]
    return {"Cl": a * col(p["gl_diffuse"], n), "Cla": a * col(p["gl_ambient"], n),
            "Cls": a * col(p["gl_specular"], n), "L": L, "ambient": False}


def surface_opengl(params, g, lights):
    p = _p({"gl_ambient": (0.2,) * 3, "gl_diffuse": (0.8,) * 3, "gl_specular": (0.0,) * 3,
            "gl_emission": (0.0,) * 3, "gl_shininess": 0.0,
            "gl_light_model_ambient": (0.2,) * 3}, params)
    N = normalize(g["N"])
    n = len(N)
    amb, dif, spe = (col(p[k], n) for k in ("gl_ambient", "gl_diffuse", "gl_specular"))
    Ci = col(p["gl_emission"], n) + col(p["gl_light_model_ambient"], n) * amb
    for li in lights:
        Ln = normalize(-li["L"])
        d = dot(N, Ln)
        h = np.maximum(dot(N, normalize(Ln + np.array([0.0, 0.0, 1.0]))), 1e-30)
        lit = (d > 0)[:, None]
        Ci = Ci + li["Cla"] * amb + np.where(
            lit, d[:, None] * li["Cl"] * dif + (h ** p["gl_shininess"])[:, None] * li["Cls"] * spe,
            0.0)
    return {"Ci": Ci, "Oi": np.ones((n, 3))}


SURFACES = {name[len("surface_"):]: fn for name, fn in globals().items()
            if name.startswith("surface_")}
LIGHT_FNS = {name[len("light_"):]: fn for name, fn in globals().items()
             if name.startswith("light_")}


def evaluate_lights(lights, Ps) -> list[dict]:
    """``[(name, params), ...]`` -> the light results at ``Ps``."""
    return [LIGHT_FNS[name](params, Ps) for name, params in lights]


def ambiguous(fn, params, g, lights_spec, delta=2e-5, tol=1e-3, **kw) -> np.ndarray:
    """Pixels near a discontinuity of the formula (a step, floor, mod or
    comparison in s/t): where moving s and t by +-delta changes Ci by more
    than ``tol``.  binary32 (or fixed) rounding may put such a pixel on the
    other side, so run tests exclude them."""
    out = []
    for d in (-delta, delta):
        h = dict(g)
        h["s"], h["t"] = g["s"] + d, g["t"] + d
        out.append(fn(params, h, evaluate_lights(lights_spec, g["P"]), **kw)["Ci"])
    return np.abs(out[0] - out[1]).max(axis=-1) > tol

"""One 128x64 region of the brick shader (pfman/corpus/brick.pf) on the fast
engine, beside a hand-written numpy float32 version of the same formula,
timed in the same run.

Both shade the same 8192 pixels with the same two lights (reports.table1's
``LIGHTS`` = pfman.runtime.STANDARD_LIGHTS: an ambient light and a point light).  Ours: ``Shader.run`` of the
compiled brick (the instruction stream is generated once and cached, as on
PixelFlow; inputs loaded by the host each run).  numpy: the same formula in
float32 arrays (ss, tt, row, mod, brick/mortar select, normalize,
faceforward, ambient + Lambert diffuse of the point light).  The target is at
most 3x slower than numpy; the ratio is reported as measured.
``python -m benchmarks bench_brick`` prints and saves the JSON.
"""

from __future__ import annotations

import numpy as np

from .timing import best_us

W, H = 128, 64
F = np.float32


def _scene():
    i = np.arange(W * H)
    rng = np.random.default_rng(64)
    s = (i % W + 0.5) / W
    t = (i // W + 0.5) / H
    P = np.stack([2 * s - 1, 2 * t - 1, 3 + 0.3 * (2 * s - 1)], axis=-1)
    N = np.stack([rng.uniform(-0.5, 0.5, i.size), rng.uniform(-0.5, 0.5, i.size),
                  -np.ones(i.size)], axis=-1)
    return {"s": s, "t": t, "P": P, "N": N, "I": P.copy(), "Os": np.ones((i.size, 3))}


def numpy_brick(g, width=F(0.25), height=F(0.08), mortar=F(0.01), Ka=F(1), Kd=F(0.8),
                brick=np.array([0.6, 0.15, 0.1], F), mortar_c=np.array([0.7, 0.7, 0.65], F),
                amb=F(0.2), intensity=F(12.0), frm=np.array([1.5, 2.0, -1.0], F)):
    """brick.pf in numpy float32 (the same formula, vectorised)."""
    ss, tt = g["s"], g["t"]
    row = np.floor(tt / height)
    ss = np.where(row % 2 == 0, ss + width / F(2), ss)
    ss = ss - width * np.floor(ss / width)
    tt = tt - height * np.floor(tt / height)
    color = np.where(((ss < mortar) | (tt < mortar))[:, None], mortar_c, brick)
    N = g["N"] / np.sqrt(np.sum(g["N"] * g["N"], axis=1, keepdims=True))
    Nf = np.where((np.sum(g["I"] * N, axis=1) < 0)[:, None], N, -N)
    L = frm - g["P"]                                   # surface -> light
    Cl = intensity / np.sum(L * L, axis=1)
    Ln = L / np.sqrt(np.sum(L * L, axis=1, keepdims=True))
    diffuse = (Cl * np.maximum(np.sum(Ln * Nf, axis=1), F(0)))[:, None]
    return g["Os"] * color * (Ka * amb + Kd * diffuse)


def run() -> dict:
    from pfman import compile_file
    from pfman.runtime import Shader
    from reports.table1 import CORPUS, LIGHTS
    from sim import Region
    import fixedfloat as ff

    g = _scene()
    g32 = {k: v.astype(F) for k, v in g.items()}
    surf = Shader(compile_file(str(CORPUS / "brick.pf")))
    lights = [(Shader(compile_file(str(CORPUS / f"{n}.pf"))), u) for n, u in LIGHTS]
    region = Region(W, H)
    with ff.engine("fast"):
        ours = best_us(lambda: surf.run(region, {}, lights, g), repeat=15, number=1)
        res = surf.run(region, {}, lights, g)
    numpy_us = best_us(lambda: numpy_brick(g32), repeat=7, number=3)
    err = float(np.abs(res.outputs["Ci"] - numpy_brick(g32)).max())
    return {"shader": "brick", "region": f"{W}x{H}", "lights": [n for n, _ in LIGHTS],
            "engine": "fast", "ours_us": round(ours, 1), "numpy_float32_us": round(numpy_us, 1),
            "ratio": round(ours / numpy_us, 2), "target_ratio": 3.0,
            "instructions": sum(len(p) for _, p in surf.streams({})),
            "simulated_region_us": round(res.us, 2), "max_abs_diff_vs_numpy": err}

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
def surface_lambert(params, g, lights):
    p = _p({"Kd": 1.0}, params)
    Nf = faceforward(normalize(g["N"]), g["I"])
    n = len(Nf)
    Ci = g["Os"] * g["Cs"] * (0.5 * ambient(lights, n) + p["Kd"] * diffuse(Nf, lights))
    return {"Ci": Ci, "Oi": g["Os"]}

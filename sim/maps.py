"""Shadow and environment maps in texture memory, and their lookups.

What texture memory holds (``region.textures[name]``):

* ``ShadowMap(depth, matrix)``: a depth image ``(h, w)`` and the 4x4 matrix
  (16 numbers, row by row, RenderMan's row vectors) that takes a point in the
  shading space ("current") to the map's homogeneous coordinates: ``(x, y,
  z, w) = (P, 1) * M``, map position ``s = x/w, t = y/w`` (0..1 across the
  image; row ``floor(t * h)``, column ``floor(s * w)``) and depth ``z/w`` in
  the units of ``depth``.  Rendering such a map with the machine (a depth
  pass from the light) is the machine's job; here it is given.
* ``EnvironmentMap(image)``: a latitude-longitude image ``(h, w[, c])``: the
  direction ``d`` (normalised) is at row ``floor(t * h)``, ``t = acos(d.y)/pi``
  (row 0 looks along +y), column ``floor(s * w) mod w``, ``s = 1/2 +
  atan2(d.x, -d.z) / (2 pi)`` (the image's centre looks along -z).
  (Conventions ours; PRMan's latlong maps use their own.)

Lookups (sim.isa ``ShadowLookup``, ``EnvironmentLookup``) compute per PE
with fixedfloat binary32 ops and mathlib (so their cycles come from the cost
table), and read texels as ``TextureLookup`` does (``TEXTURE_ACCESS_CYCLES``
per tap plus a cycle per coordinate byte, a ``store`` per result byte):

* shadow: the transform (12 multiplies and adds, 3 divides), then per tap the
  depth texel and ``z/w - bias > depth`` (a float subtract and compare and a
  select of 1 or 0), summed and scaled by ``1/samples``.  A point outside the
  map or behind the light (``w <= 0``) is lit (0).
* environment: normalise, ``atan2`` and ``acos`` (mathlib, exact variant) and
  the scaling to s and t, then per tap one texel per channel, averaged.

Taps: ``samples`` taps on a square grid of ``ceil(sqrt(samples))`` columns,
row by row, spread evenly over ``[-blur/2, blur/2]`` in s and t (all at the
centre when blur is 0).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

import fixedfloat as ff
from fixedfloat import Float, alu
from fixedfloat.cycles import charge_micro
from fixedfloat.where import where

from . import isa
from .execute import FLOAT_ROUNDING, register
from .mathcalls import call_math
from .memory import Region

F32 = ff.FLOAT32


@dataclass(frozen=True, eq=False)
class ShadowMap:
    depth: np.ndarray
    matrix: tuple

    def info(self) -> dict:
        """What textureinfo() reports (pfman.environment.TextureInfo's fields)."""
        h, w = np.asarray(self.depth).shape[:2]
        return {"resolution": (int(w), int(h)), "channels": 1, "type": "shadow",
                "projectionmatrix": tuple(float(x) for x in self.matrix)}


@dataclass(frozen=True, eq=False)
class EnvironmentMap:
    image: np.ndarray

    def info(self) -> dict:
        arr = np.asarray(self.image)
        channels = 1 if arr.ndim == 2 else int(arr.shape[2])
        return {"resolution": (int(arr.shape[1]), int(arr.shape[0])), "channels": channels,
                "type": "environment"}


def tap_offsets(samples: int, blur: float) -> list:
    """The (ds, dt) of each tap (module doc)."""
    side = max(1, math.ceil(math.sqrt(samples)))
    out = []
    for k in range(samples):
        i, j = k % side, k // side
        fx = (i + 0.5) / side - 0.5 if side > 1 else 0.0
        fy = (j + 0.5) / side - 0.5 if side > 1 else 0.0
        out.append((fx * blur, fy * blur))
    return out


def _c(x: float) -> Float:
    return Float.from_float(np.float32(x), F32)


def _texel(image: np.ndarray, s: Float, t: Float, wrap: bool) -> tuple:
    """Fetch one texel per lane: (binary32 values, inside-the-map flags),
    charged like a TextureLookup of a binary32 result."""
    charge_micro("texture", isa.TEXTURE_ACCESS_CYCLES + 2 * 4)
    h, w = image.shape[:2]
    sf = s.to_numpy().astype(np.float64)
    tf = t.to_numpy().astype(np.float64)
    col = np.floor(sf * w)
    row = np.floor(tf * h)
    inside = (col >= 0) & (col < w) & (row >= 0) & (row < h)
    col = np.mod(col, w) if wrap else np.clip(col, 0, w - 1)
    row = np.clip(row, 0, h - 1)
    col = np.nan_to_num(col).astype(np.int64)
    row = np.nan_to_num(row).astype(np.int64)
    values = np.asarray(image, dtype=np.float64)[row, col]
    bits = Float.from_float(values, F32, rounding="half_even").bits.astype(np.uint32)
    for k in range(4):                               # one store per result byte
        alu.store(((bits >> np.uint32(8 * k)) & np.uint32(0xFF)).astype(np.uint8))
    return Float(bits, F32), inside


@register(isa.ShadowLookup)
def _shadow_lookup(ins: isa.ShadowLookup, region: Region) -> None:
    shadow = region.texture(ins.texture)
    if not isinstance(shadow, ShadowMap):
        raise TypeError(f"texture {ins.texture!r} is not a ShadowMap (sim.maps); shadow() needs "
                        f"a depth map and its matrix")
    P = [region.load_float(a, F32) for a in ins.P]
    m = [float(np.float32(v)) for v in shadow.matrix]
    with ff.rounding(FLOAT_ROUNDING):
        hom = []
        for j in range(4):
            acc = P[0] * _c(m[j]) + P[1] * _c(m[4 + j])
            acc = acc + P[2] * _c(m[8 + j])
            hom.append(acc + _c(m[12 + j]))
        x, y, z, w = hom
        s, t, depth = x / w, y / w, z / w - _c(ins.bias)
        zero, one = _c(0.0), _c(1.0)
        total = None
        for ds, dt in tap_offsets(ins.samples, ins.blur):
            stored, inside = _texel(np.asarray(shadow.depth), s + _c(ds), t + _c(dt), wrap=False)
            behind = alu.flag_and(np.asarray(depth > stored).astype(np.uint8),
                                  np.asarray(w > zero).astype(np.uint8))
            dark = where(alu.flag_and(behind, inside.astype(np.uint8)).astype(bool), one, zero)
            total = dark if total is None else total + dark
        region.store_float(ins.dst, total * _c(1.0 / ins.samples))


@register(isa.EnvironmentLookup)
def _environment_lookup(ins: isa.EnvironmentLookup, region: Region) -> None:
    env = region.texture(ins.texture)
    image = np.asarray(env.image if isinstance(env, EnvironmentMap) else env, dtype=np.float64)
    if image.ndim == 2:
        image = image[:, :, None]
    R = [region.load_float(a, F32) for a in ins.R]
    with ff.rounding(FLOAT_ROUNDING):
        length = ff.sqrt((R[0] * R[0] + R[1] * R[1]) + R[2] * R[2])
        d = [c / length for c in R]
        s = call_math("atan2", d[0], -d[2]) * _c(1.0 / (2.0 * math.pi)) + _c(0.5)
        t = call_math("acos", d[1]) * _c(1.0 / math.pi)
        sums = [None] * ins.channels
        have = min(ins.channels, max(0, image.shape[2] - ins.channel))
        for ds, dt in tap_offsets(ins.samples, ins.blur):
            for k in range(have):
                texel, _ = _texel(image[:, :, ins.channel + k], s + _c(ds), t + _c(dt), wrap=True)
                sums[k] = texel if sums[k] is None else sums[k] + texel
        scale = _c(1.0 / ins.samples)
        for k, total in enumerate(sums):
            if total is None:                        # a channel the map lacks: the fill value
                for _ in range(4):
                    alu.const(0, region.lanes)
                total = Float(np.full(region.lanes, _c(ins.fill).bits, dtype=np.uint32), F32)
            elif ins.samples > 1:
                total = total * scale
            region.store_float(ins.dst + 4 * k, total)

"""Procedural images for the scenes' texture memory: wood, an environment sphere map, a decal.

Every image is made here, by a deterministic program (no third-party picture):
integer hashing (``uint64`` arithmetic, which wraps the same way everywhere) and
elementwise IEEE binary64 ``+ - * /``, ``sqrt`` and ``floor`` -- operations that
are correctly rounded, so the bytes are the same on every CPU.  No numpy
transcendental function and no float reduction (whose summation order may
depend on the CPU's vector width) is involved.

Images are ``uint8`` arrays, row 0 first; uploaded with ``glTexImage2D`` row 0 is
the texture's t = 0 (``TextureLookup``: row ``floor(t * height)``).

* ``wood(width, height)``: (h, w, 3) straight-grained wood for a board, grain
  along the rows (t), periodic in both directions (so a repeat-wrapped lookup
  shows no seam): growth rings ``frac(rings * u + wobble)`` with a whole number
  of rings across, the wobble and the pores value noise on a periodic lattice.
* ``sphere_map(size)``: (size, size, 3) an environment as OpenGL's
  GL_SPHERE_MAP sees it (texel (u, v) is the reflection direction
  R = (2 n_z x, 2 n_z y, 2 n_z^2 - 1) with x = 2u - 1, y = 2v - 1 and
  n_z = sqrt(1 - x^2 - y^2); eye space: y up, +z toward the viewer): a sky
  gradient with a sun, a checkered ground plane fading into the horizon.
* ``pin_decal(width, height)``: ((h, w, 3) colour, (h, w) mask) of the band
  around a bowling pin's neck: two red stripes all the way round and a red
  crown on the front (s around 0.25); the mask is 255 where the paint is.
"""
from __future__ import annotations

import numpy as np

_M1 = np.uint64(0x9E3779B97F4A7C15)
_M2 = np.uint64(0xBF58476D1CE4E5B9)
_M3 = np.uint64(0x94D049BB133111EB)


def _mix(h: np.ndarray) -> np.ndarray:
    """splitmix64's finaliser on uint64 arrays (wrapping arithmetic)."""
    with np.errstate(over="ignore"):
        h = (h ^ (h >> np.uint64(30))) * _M2
        h = (h ^ (h >> np.uint64(27))) * _M3
    return h ^ (h >> np.uint64(31))


def lattice(ix: np.ndarray, iy: np.ndarray, seed: int) -> np.ndarray:
    """A value in [0, 1) for every integer lattice point (ix, iy): exact
    multiples of 2^-32 from a hash of the point and ``seed``."""
    x = np.asarray(ix, dtype=np.int64).astype(np.uint64)
    y = np.asarray(iy, dtype=np.int64).astype(np.uint64)
    with np.errstate(over="ignore"):
        h = _mix(x * _M1 + _mix(y + np.uint64(seed) * _M3))
    return (h >> np.uint64(32)).astype(np.float64) / 4294967296.0


def _fade(t: np.ndarray) -> np.ndarray:
    return t * t * (3.0 - 2.0 * t)


def value_noise(x, y, period_x: int, period_y: int, seed: int) -> np.ndarray:
    """Value noise in [0, 1): lattice values blended with the smoothstep fade,
    the lattice wrapped with the given periods (so the noise is periodic)."""
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    fx, fy = np.floor(x), np.floor(y)
    tx, ty = _fade(x - fx), _fade(y - fy)
    ix, iy = fx.astype(np.int64), fy.astype(np.int64)

    def at(dx, dy):
        return lattice((ix + dx) % period_x, (iy + dy) % period_y, seed)
    bottom = at(0, 0) + tx * (at(1, 0) - at(0, 0))
    top = at(0, 1) + tx * (at(1, 1) - at(0, 1))
    return bottom + ty * (top - bottom)


def _smoothstep(e0: float, e1: float, x: np.ndarray) -> np.ndarray:
    t = np.clip((x - e0) / (e1 - e0), 0.0, 1.0)
    return _fade(t)


def _mix3(a, b, t) -> np.ndarray:
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    t = np.asarray(t, dtype=np.float64)[..., None]
    return a + t * (b - a)


def to_bytes(rgb: np.ndarray) -> np.ndarray:
    """[0, 1] colours to uint8, rounded to nearest (ties to even)."""
    return np.rint(np.clip(rgb, 0.0, 1.0) * 255.0).astype(np.uint8)


def _texel_centres(width: int, height: int):
    u = (np.arange(width, dtype=np.float64) + 0.5) / width
    v = (np.arange(height, dtype=np.float64) + 0.5) / height
    return np.meshgrid(u, v)


LIGHT_WOOD = (0.80, 0.61, 0.40)
DARK_WOOD = (0.50, 0.31, 0.16)


def wood(width: int = 128, height: int = 512, rings: int = 14, seed: int = 7) -> np.ndarray:
    """Straight-grained board wood (module doc), (height, width, 3) uint8."""
    u, v = _texel_centres(width, height)
    # the rings wander slowly along the board and a little across it
    wobble = (0.6 * value_noise(u * 3, v * 2, 3, 2, seed)
              + 0.2 * value_noise(u * 7, v * 5, 7, 5, seed + 1))
    phase = rings * u + 1.2 * wobble
    p = phase - np.floor(phase)
    late = _smoothstep(0.55, 0.85, p) * (1.0 - _smoothstep(0.9, 1.0, p))
    colour = _mix3(LIGHT_WOOD, DARK_WOOD, 0.85 * late)
    # pores: fine streaks along the grain; a slow change of tone along the board
    pores = value_noise(u * 96, v * 8, 96, 8, seed + 2)
    tone = value_noise(u * 2, v * 3, 2, 3, seed + 3)
    shade = (0.86 + 0.2 * pores) * (0.9 + 0.2 * tone)
    return to_bytes(colour * shade[..., None])


SKY_ZENITH = (0.22, 0.42, 0.85)
SKY_HORIZON = (0.85, 0.90, 0.96)
SUN = (1.0, 0.97, 0.85)
TILE_A = (0.78, 0.74, 0.66)
TILE_B = (0.20, 0.26, 0.36)


def environment(rx, ry, rz) -> np.ndarray:
    """The scene around the mirror, as a colour per unit direction (eye space):
    sky above the horizon (y = 0) with a sun, a checkered floor 1 unit below
    the eye, fading into the horizon colour with distance."""
    rx, ry, rz = (np.asarray(a, dtype=np.float64) for a in (rx, ry, rz))
    up = np.clip(ry, 0.0, 1.0)
    k = (1.0 - up) * (1.0 - up)
    sky = _mix3(SKY_ZENITH, SKY_HORIZON, k)
    # the sun: up and to the left, behind the viewer
    sx, sy, sz = -0.48, 0.60, 0.64
    d = rx * sx + ry * sy + rz * sz
    glow = _smoothstep(0.96, 0.999, d)
    sky = _mix3(sky, SUN, glow)
    # the floor: where the ray hits y = -1
    down = np.maximum(-ry, 1e-6)
    gx, gz = rx / down, rz / down
    checker = (np.floor(gx * 0.5) + np.floor(gz * 0.5)) % 2.0
    floor = _mix3(TILE_A, TILE_B, checker)
    dist2 = gx * gx + gz * gz
    fog = 1.0 / (1.0 + dist2 * 0.004)
    floor = _mix3(SKY_HORIZON, floor, fog)
    return np.where((ry >= 0.0)[..., None], sky, floor)


def sphere_map(size: int = 256) -> np.ndarray:
    """The environment as a GL_SPHERE_MAP image (module doc), (size, size, 3) uint8.
    Texels outside the unit disc take the direction straight away from the viewer."""
    u, v = _texel_centres(size, size)
    x, y = 2.0 * u - 1.0, 2.0 * v - 1.0
    r2 = x * x + y * y
    inside = r2 < 1.0
    nz = np.sqrt(np.where(inside, 1.0 - r2, 0.0))
    x = np.where(inside, x, 0.0)
    y = np.where(inside, y, 0.0)
    rx, ry, rz = 2.0 * nz * x, 2.0 * nz * y, 2.0 * nz * nz - 1.0
    return to_bytes(environment(rx, ry, rz))


PAINT = (0.78, 0.06, 0.05)


def pin_decal(width: int = 256, height: int = 64) -> tuple:
    """The neck band of a bowling pin (module doc): (rgb, mask) uint8 arrays."""
    u, v = _texel_centres(width, height)
    stripes = ((v > 0.06) & (v < 0.2)) | ((v > 0.8) & (v < 0.94))
    # the crown, centred at s = 0.25 (what faces +z for the lathe of scenes.lathe)
    x = (u - 0.25) * (width / height)          # square units of the band's height
    y = v
    band = (np.abs(x) < 0.34) & (y > 0.3) & (y < 0.42)
    spikes = np.zeros_like(band)
    for cx, top in ((-0.26, 0.58), (0.0, 0.64), (0.26, 0.58)):
        half = 0.12 * (top - y) / (top - 0.42)
        spikes |= (y >= 0.42) & (y < top) & (np.abs(x - cx) < half)
    jewels = np.zeros_like(band)
    for cx, cy in ((-0.26, 0.61), (0.0, 0.67), (0.26, 0.61)):
        jewels |= (x - cx) * (x - cx) + (y - cy) * (y - cy) < 0.035 * 0.035
    paint = stripes | band | spikes | jewels
    rgb = np.empty(u.shape + (3,))
    rgb[...] = PAINT
    return to_bytes(rgb), np.where(paint, 255, 0).astype(np.uint8)

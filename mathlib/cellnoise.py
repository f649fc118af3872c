"""RenderMan's cellnoise: one pseudo-random value in [0, 1) per unit cell.

    cellnoise(x)   cellnoise(x, y)   cellnoise(x, y, z)   -- binary32 Floats
    cell_bytes(bytes_per_axis)                           -- the hash on lattice bytes

RenderMan (RI 3.2 15.1, PRMan 3.5): "cellnoise returns a value that is
constant over each unit cell of its domain, different (pseudo-randomly) from
cell to cell".  Ours is built from mathlib.noise's byte hash (its rounds
``R_{c,k}``, nine micro-ops each, so its cycles come from the cost table):

* each coordinate is floored to its cell (``Float.to_fixed`` to signed
  ``fixed<24,16>``, rounding down, as noise does) and the cell's integer mod
  256 is the lattice byte ``v_a`` of axis a (so the pattern repeats every 256
  cells along each axis, like noise);
* two hash bytes, each ``R_{0x1F,3}(R_{0x95,4}(sum_a R_{C_a,4}(v_a)))`` (sums
  mod 256) with the axis constants ``C = (0x3B, 0xA5, 0x6D)`` (noise's) for the
  high byte and ``(0xC7, 0x53, 0x29)`` for the low byte;
* the value is ``(256 * high + low) / 65536``: 16 bits, exact in binary32.

Cycles never depend on the data.
"""
from __future__ import annotations

import numpy as np

import fixedfloat as ff
from fixedfloat.fixed import Fixed
from fixedfloat.fixed_format import FixedFormat

__all__ = ["cellnoise"]
FUNCTIONS: dict = {}          # no variants: not in the precision report's registry
DOMAINS: dict = {}

HIGH_CONSTANTS = (0x3B, 0xA5, 0x6D)
LOW_CONSTANTS = (0xC7, 0x53, 0x29)
_U8 = FixedFormat(8, 0, False)
_OUT = FixedFormat(16, 16, False)


def _hash(lattice: list, constants: tuple) -> Fixed:
    from .noise import AXIS_SHIFT, CORNER_ROUNDS, hash_round
    h = None
    for v, c in zip(lattice, constants):
        r = hash_round(v, c, AXIS_SHIFT)
        h = r if h is None else ff.add(h, r, out=_U8)
    for c, k in CORNER_ROUNDS:
        h = hash_round(h, c, k)
    return h


def cell_bytes(lattice: list) -> Fixed:
    """The cell value of lattice bytes (unsigned fixed<8,0>, one per axis), as
    unsigned fixed<16,16>: high byte and low byte of the module doc."""
    high, low = _hash(lattice, HIGH_CONSTANTS), _hash(lattice, LOW_CONSTANTS)
    word = ff.add(ff.mul(high, 256, out=FixedFormat(16, 0, False)), low, out=FixedFormat(16, 0, False))
    return Fixed.from_raw(word.raw, _OUT)


def cellnoise(*coords) -> "ff.Float":
    """binary32 cellnoise of 1-3 coordinates (Floats or numbers), module doc."""
    if not 1 <= len(coords) <= 3:
        raise TypeError(f"cellnoise takes 1 to 3 coordinates, got {len(coords)}")
    fmt = FixedFormat(24, 16)
    lattice = []
    for c in coords:
        if not isinstance(c, ff.Float):
            c = ff.Float.from_float(c)
        lattice.append(c.to_fixed(fmt, rounding="down").cast(_U8))   # the cell, mod 256
    shape = np.broadcast_shapes(*(v.shape for v in lattice))
    lattice = [Fixed.from_raw(np.broadcast_to(v.raw, shape), _U8) for v in lattice]
    return ff.Float.from_fixed(cell_bytes(lattice), ff.FLOAT32)

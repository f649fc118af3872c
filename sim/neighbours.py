"""Differences between neighbouring samples of a region: what RenderMan's
derivatives (Du, Dv and the functions built on them) compute on the array.

The model (ours: seed 7 says PixelFlow "did not have derivative functions"
and points to [Olano98] for how they could be done; the seed documents no
link between PEs, so this is an assumption, priced by the cost table's
memory-access rule):

* the region is a grid of samples, lane ``i`` at ``(x, y) = (i % width,
  i // width)`` (sim.memory); a PE can receive the bytes of its neighbour
  at ``x + 1`` / ``x - 1`` (axis "x") or ``y + 1`` / ``y - 1`` (axis "y");
* ``NeighbourDifference`` gives every PE the forward difference
  ``f(x+1) - f(x)``; the last column (row) of the region has no neighbour
  at ``x + 1`` and takes the backward difference ``f(x) - f(x-1)``, which is
  its left neighbour's forward difference (a one-column region gives 0);
* samples of the next region are not visible (each region is shaded on its
  own), and a neighbour that shows another surface is not detected: a
  difference across a silhouette is the difference of the two samples.

Cost of one instruction on values of ``n`` bytes (binary32: ``n = 4``), every
PE at once, whatever the data (SIMD):

* two transfers of the value over the neighbour link (from ``x + 1`` and from
  ``x - 1``): ``2n`` ``move`` micro-ops (one read in the sending PE, one
  write in the receiving one: 2 cycles a byte);
* one ``flag`` to load the edge mask (the last column's PEs; a per-PE
  constant like the enable flag) and ``2n`` ``select``s (3 cycles a byte)
  that pick the pair (next, self) or, at the edge, (self, previous);
* the subtraction: a fixedfloat Float subtract (its cycles come from the
  cost table through the float operation).

For binary32 that is 16 + 1 + 24 = 41 cycles plus one float subtract;
pfman's ``Du(x) = NeighbourDifference(x, "x") / du`` adds one float divide
(pfman.codegen_maps), ``calculatenormal`` six differences, six divides and
a cross product (pfman.prelude).
"""
from __future__ import annotations

import numpy as np

import fixedfloat as ff
from fixedfloat import Float, alu, words

from .execute import FLOAT_ROUNDING, register
from .isa import NeighbourDifference
from .memory import Region


def _shifted(plane: np.ndarray, region: Region, axis: str, step: int) -> np.ndarray:
    """The byte plane as each PE receives it from its neighbour at +step along
    ``axis`` (a PE with no such neighbour receives its own byte)."""
    grid = plane.reshape(region.height, region.width)
    out = grid.copy()
    if axis == "x":
        if step > 0:
            out[:, :-1] = grid[:, 1:]
        else:
            out[:, 1:] = grid[:, :-1]
    else:
        if step > 0:
            out[:-1, :] = grid[1:, :]
        else:
            out[1:, :] = grid[:-1, :]
    return out.reshape(-1)


def edge_mask(region: Region, axis: str) -> np.ndarray:
    """1 in the PEs of the region's last column (axis x) or row (axis y)."""
    x, y = region.pixel_xy()
    last = (x == region.width - 1) if axis == "x" else (y == region.height - 1)
    return last.astype(np.uint8)


@register(NeighbourDifference)
def _neighbour_difference(ins: NeighbourDifference, region: Region) -> None:
    n = ins.fmt.nbytes
    own = region.planes(ins.src, n)
    after = [alu.move(_shifted(p, region, ins.axis, +1)) for p in own]
    before = [alu.move(_shifted(p, region, ins.axis, -1)) for p in own]
    edge = alu.flag_from(edge_mask(region, ins.axis))
    a = words.select_word(edge, own, after)          # the minuend: next, or self at the edge
    b = words.select_word(edge, before, own)         # the subtrahend: self, or previous at the edge
    bits = [np.zeros(region.lanes, dtype=np.uint64), np.zeros(region.lanes, dtype=np.uint64)]
    for k in range(n):
        bits[0] |= a[k].astype(np.uint64) << np.uint64(8 * k)
        bits[1] |= b[k].astype(np.uint64) << np.uint64(8 * k)
    dt = np.uint32 if ins.fmt.width <= 32 else np.uint64
    fa, fb = (Float(w.astype(dt), ins.fmt) for w in bits)
    with ff.rounding(FLOAT_ROUNDING):
        region.store_float(ins.dst, fa - fb)

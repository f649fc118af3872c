"""mathlib.cellnoise against its documented algorithm re-written on Python
integers (``cell_value``: also the reference of the shader oracles and of the
PixelRandom instruction's test), on both engines, cycles data-independent."""
import numpy as np

import fixedfloat as ff
import mathlib


def _round(v, c, k):
    """mathlib.noise's hash round R_{c,k}(v) = w ^ (w >> k), w = (v (2v+1) + c) mod 256."""
    w = (v * (2 * v + 1) + c) & 0xFF
    return w ^ (w >> k)


def _byte(lattice, constants):
    h = sum(_round(v, c, 4) for v, c in zip(lattice, constants)) & 0xFF
    return _round(_round(h, 0x95, 4), 0x1F, 3)


def cell_value(lattice) -> float:
    """The cell value of lattice bytes (0..255 per axis): (256 high + low) / 65536."""
    return (256 * _byte(lattice, (0x3B, 0xA5, 0x6D)) + _byte(lattice, (0xC7, 0x53, 0x29))) / 65536


def reference_cellnoise(*coords) -> np.ndarray:
    """float64 reference of cellnoise of binary32 coordinates (one array per axis)."""
    cells = [np.floor(np.asarray(c, dtype=np.float32).astype(np.float64)).astype(np.int64) & 0xFF
             for c in coords]
    return np.array([cell_value([int(c[i]) for c in cells]) for i in range(len(cells[0]))])


def test_cellnoise_matches_the_documented_hash_on_both_engines():
    rng = np.random.default_rng(8)
    coords = [rng.uniform(-300, 300, 64).astype(np.float32) for _ in range(3)]
    for dims in (1, 2, 3):
        want = reference_cellnoise(*coords[:dims])
        got = {}
        for engine in ("fast", "microcode"):
            with ff.engine(engine), ff.count_cycles() as c:
                value = mathlib.cellnoise(*[ff.Float.from_float(x) for x in coords[:dims]])
            got[engine] = (np.asarray(value).astype(np.float64), c.cycles)
        assert got["fast"][1] == got["microcode"][1] > 0
        assert np.array_equal(got["fast"][0], want) and np.array_equal(got["microcode"][0], want)


def test_cellnoise_is_constant_in_a_cell_and_repeats_every_256():
    x = np.array([2.0, 2.25, 2.999, 258.5, -254.0], dtype=np.float32)
    v = np.asarray(mathlib.cellnoise(ff.Float.from_float(x)))
    assert len(set(v.tolist())) == 1 and 0 <= v[0] < 1

"""The instructions behind pfman's RenderMan built-ins (sim.isa):
NeighbourDifference, TableLookup, PixelRandom, ShadowLookup,
EnvironmentLookup -- their results against independent references, their
cycles as the cost table's composition, both engines identical."""
import math

import numpy as np
import pytest

import fixedfloat as ff
from fixedfloat import FLOAT32, Fixed, FixedFormat, Float
from fixedfloat.costs import MICRO_OP_CYCLES as C
from sim import EnvironmentMap, Region, ShadowMap, isa, run

W, H = 5, 3


def _floats(region, addr, values):
    region.store_float(addr, Float.from_float(np.asarray(values, np.float32), FLOAT32), masked=False)


def _read(region, addr):
    return region.word(addr, 4).view(np.float32).astype(np.float64)


@pytest.mark.parametrize("axis", ["x", "y"])
def test_neighbour_difference_forward_inside_backward_at_the_edge(axis):
    rng = np.random.default_rng(5)
    f = rng.uniform(-2, 2, W * H).astype(np.float32)
    out = {}
    for engine in ("fast", "microcode"):
        region = Region(W, H)
        _floats(region, 0, f)
        res = run([isa.NeighbourDifference(8, 0, axis)], region, engine=engine)
        out[engine] = (_read(region, 8), res.total)
    assert np.array_equal(out["fast"][0], out["microcode"][0]) and out["fast"][1] == out["microcode"][1]
    g = f.reshape(H, W).astype(np.float64)
    want = np.empty_like(g)
    if axis == "x":
        want[:, :-1] = g[:, 1:] - g[:, :-1]
        want[:, -1] = g[:, -1] - g[:, -2]
    else:
        want[:-1, :] = g[1:, :] - g[:-1, :]
        want[-1, :] = g[-1, :] - g[-2, :]
    # each difference of two binary32 values, rounded once: the float32 of the exact difference
    assert np.array_equal(out["fast"][0], want.reshape(-1).astype(np.float32).astype(np.float64))
    # cycles: 2 transfers of 4 bytes (move), the edge mask (flag), 8 selects, one float sub
    with ff.count_cycles() as c:
        Float.from_float(f, FLOAT32) - Float.from_float(f, FLOAT32)
    assert out["fast"][1] == 8 * C["move"] + C["flag"] + 8 * C["select"] + c.cycles


def test_table_lookup_reads_host_entries_by_a_varying_index():
    idx_fmt = FixedFormat(16, 0)
    table = ((0.5, 1.0, 2.0), (-1.0, 0.25, 3.0), (7.0, 8.0, 9.0))
    index = np.array([0, 1, 2, 1, 5, 0, 2, -1, 1, 0, 2, 2, 1, 0, 1])
    out = {}
    for engine in ("fast", "microcode"):
        region = Region(W, H)
        region.store(0, Fixed.from_raw(index, idx_fmt), masked=False)
        res = run([isa.TableLookup(4, 0, idx_fmt, table, FLOAT32, 3)], region, engine=engine)
        out[engine] = (np.stack([_read(region, 4 + 4 * k) for k in range(3)], -1), res.total)
    assert np.array_equal(out["fast"][0], out["microcode"][0]) and out["fast"][1] == out["microcode"][1]
    want = np.array([table[i] if 0 <= i < 3 else (0, 0, 0) for i in index])
    assert np.array_equal(out["fast"][0], want)
    with ff.count_cycles() as c:
        Fixed.from_raw(index, idx_fmt) == Fixed.from_raw(np.zeros(15, np.int64), FixedFormat(32, 0))
    assert out["fast"][1] == 3 * c.cycles + 12 * C["const"] + 3 * 12 * (C["const"] + C["select"])


def _cell_value():
    """tests/mathlib/test_cellnoise.py's reference of the cell hash."""
    import importlib.util
    from pathlib import Path
    path = Path(__file__).resolve().parents[1] / "mathlib" / "test_cellnoise.py"
    spec = importlib.util.spec_from_file_location("_cellnoise_reference", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.cell_value


def test_pixel_random_is_the_cell_hash_of_the_pe_position_and_seed():
    out = {}
    for engine in ("fast", "microcode"):
        region = Region(W, H)
        res = run([isa.PixelRandom(0, 42)], region, engine=engine)
        out[engine] = (_read(region, 0), res.total)
    assert np.array_equal(out["fast"][0], out["microcode"][0]) and out["fast"][1] == out["microcode"][1]
    x, y = np.arange(W * H) % W, np.arange(W * H) // W
    cell_value = _cell_value()
    want = [cell_value((a, b, 42)) for a, b in zip(x, y)]
    assert np.array_equal(out["fast"][0], np.array(want))
    assert len(set(want)) == W * H                # a different number at every pixel here


def test_shadow_lookup_counts_the_taps_behind_the_map():
    depth = np.full((4, 4), 5.0, np.float32)
    depth[:, :2] = 1.0
    m = (0.25, 0, 0, 0, 0, 0.25, 0, 0, 0, 0, 1, 0, 0.5, 0.5, 0, 1)   # s = x/4 + 1/2, t = y/4 + 1/2
    rng = np.random.default_rng(2)
    P = np.stack([rng.uniform(-2.2, 2.2, W * H), rng.uniform(-2, 2, W * H),
                  rng.uniform(0.5, 6, W * H)], -1).astype(np.float32)
    out = {}
    for engine in ("fast", "microcode"):
        region = Region(W, H, textures={"sm": ShadowMap(depth, m)})
        for k in range(3):
            _floats(region, 4 * k, P[:, k])
        run([isa.ShadowLookup(12, (0, 4, 8), "sm", samples=4, blur=0.2, bias=0.05)], region,
            engine=engine)
        out[engine] = _read(region, 12)
    assert np.array_equal(out["fast"], out["microcode"])
    want = []
    for x, y, z in P.astype(np.float64):
        count = 0
        for k in range(4):
            ds, dt = ((k % 2 + 0.5) / 2 - 0.5) * 0.2, ((k // 2 + 0.5) / 2 - 0.5) * 0.2
            col, row = math.floor((x / 4 + 0.5 + ds) * 4), math.floor((y / 4 + 0.5 + dt) * 4)
            if 0 <= col < 4 and 0 <= row < 4 and z - 0.05 > depth[row, col]:
                count += 1
        want.append(count / 4)
    assert np.array_equal(out["fast"], np.array(want))
    assert len(set(want)) > 2


def test_environment_lookup_reads_the_lat_long_texel_of_the_direction():
    rng = np.random.default_rng(4)
    image = rng.uniform(0, 1, (6, 12, 3)).astype(np.float32)
    d = rng.normal(size=(W * H, 3)).astype(np.float32)
    out = {}
    for engine in ("fast", "microcode"):
        region = Region(W, H, textures={"sky": EnvironmentMap(image)})
        for k in range(3):
            _floats(region, 4 * k, d[:, k])
        run([isa.EnvironmentLookup(12, (0, 4, 8), "sky", channel=1, channels=3, fill=0.75)], region,
            engine=engine)
        out[engine] = np.stack([_read(region, 12 + 4 * k) for k in range(3)], -1)
    assert np.array_equal(out["fast"], out["microcode"])
    n = d.astype(np.float64) / np.linalg.norm(d.astype(np.float64), axis=1, keepdims=True)
    s = 0.5 + np.arctan2(n[:, 0], -n[:, 2]) / (2 * np.pi)
    t = np.arccos(n[:, 1]) / np.pi
    col = np.mod(np.floor(s * 12), 12).astype(int)
    row = np.clip(np.floor(t * 6), 0, 5).astype(int)
    # channels 1, 2 of the map; the third asked for is beyond its 3 channels: fill
    got = out["fast"]
    assert np.array_equal(got[:, :2], image[row, col, 1:3].astype(np.float64))
    assert np.all(got[:, 2] == 0.75)

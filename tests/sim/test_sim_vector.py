"""sim: varying booleans, vector builtins, light models, cone tests, float textures.

References: numpy float32 doing the same operations in the order
``sim.vector`` documents (each op rounded to nearest even), never sim itself."""

import numpy as np
import pytest

import fixedfloat as ff
from fixedfloat import FLOAT32, Fixed, FixedFormat, Float
from sim import (BoolLogic, CompareTo, ConeTest, EnableAnd, EnablePop, EnablePush, LightModel,
                 Region, TextureLookup, VectorCall, run)

F = np.float32


def _region(seed, ntriples=4, w=8, h=4):
    rng = np.random.default_rng(seed)
    r = Region(w, h)
    vs = []
    for k in range(ntriples):
        v = rng.uniform(-2, 2, (r.lanes, 3)).astype(F)
        for i in range(3):
            r.store_float(12 * k + 4 * i, Float.from_float(v[:, i]), masked=False)
        vs.append(v)
    return r, vs


def _tri(r, addr):
    return np.stack([r.load_float(addr + 4 * i, FLOAT32).to_numpy() for i in range(3)], axis=-1)


def _dot(a, b):
    return ((a[:, 0] * b[:, 0]).astype(F) + (a[:, 1] * b[:, 1]).astype(F)).astype(F) \
        + (a[:, 2] * b[:, 2]).astype(F)


def _normalize(a):
    n = np.sqrt(_dot(a, a).astype(F)).astype(F)
    return (a / n[:, None]).astype(F)


A = (0, 4, 8)
B = (12, 16, 20)


def test_dot_length_normalize_match_numpy_float32():
    r, (a, b, *_) = _region(1)
    run([VectorCall("dot", 100, A + B), VectorCall("length", 104, A),
         VectorCall("normalize", 108, A), VectorCall("cross", 120, A + B)], r)
    assert np.array_equal(r.load_float(100, FLOAT32).to_numpy(), _dot(a, b).astype(F))
    assert np.array_equal(r.load_float(104, FLOAT32).to_numpy(), np.sqrt(_dot(a, a)).astype(F))
    assert np.array_equal(_tri(r, 108), _normalize(a))
    cx = np.stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1], a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                   a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]], axis=-1).astype(F)
    assert np.array_equal(_tri(r, 120), cx)


def test_faceforward_and_reflect():
    r, (n, i, *_) = _region(2)
    run([VectorCall("faceforward", 100, A + B), VectorCall("reflect", 112, B + A)], r)
    want = np.where((_dot(i, n) < 0)[:, None], n, -n)
    assert np.array_equal(_tri(r, 100), want)
    t = (F(2) * _dot(i, n)).astype(F)
    assert np.array_equal(_tri(r, 112), (i - (t[:, None] * n).astype(F)).astype(F))


@pytest.mark.parametrize("ambient_light", [False, True])
def test_diffuse_and_ambient_models(ambient_light):
    r, (N, L, Cl, _) = _region(3)
    run([LightModel("diffuse", 100, A, B, (24, 28, 32), ambient_light),
         LightModel("ambient", 112, (), B, (24, 28, 32), ambient_light)], r)
    if ambient_light:
        assert not _tri(r, 100).any() and np.array_equal(_tri(r, 112), Cl)
    else:
        d = np.maximum(_dot(_normalize(L), N), F(0))
        assert np.array_equal(_tri(r, 100), (Cl * d[:, None]).astype(F))
        assert not _tri(r, 112).any()


def test_varying_booleans_and_enable_and():
    r, (a, b, *_) = _region(4)
    s = [CompareTo("lt", 200, 0, 12, FLOAT32, FLOAT32), CompareTo("gt", 201, 4, 16, FLOAT32,
                                                                    FLOAT32),
         BoolLogic("and", 202, 200, 201), BoolLogic("or", 203, 200, 201), BoolLogic("not", 204, 200),
         EnablePush(), EnableAnd(202)]
    run(s, r)
    c1, c2 = a[:, 0] < b[:, 0], a[:, 1] > b[:, 1]
    got = {k: r.mem[k].astype(bool) for k in (200, 201, 202, 203, 204)}
    assert np.array_equal(got[202], c1 & c2) and np.array_equal(got[203], c1 | c2)
    assert np.array_equal(got[204], ~c1) and np.array_equal(r.enabled, c1 & c2)
    assert set(np.unique(r.mem[200:205])) <= {0, 1}
    run([EnablePop()], r)
    assert r.enabled.all()


def test_fixed_compare_to_across_formats():
    r = Region(4, 1)
    r.store(0, Fixed.from_float([0.5, 3.75, 4.0, -1.0], FixedFormat(16, 8)), masked=False)
    r.store(2, Fixed.from_float([4, 4, 4, 4], FixedFormat(3, 0, False)), masked=False)
    run([CompareTo("lt", 4, 0, 2, FixedFormat(16, 8), FixedFormat(3, 0, False))], r)
    assert r.mem[4].tolist() == [1, 1, 0, 1]
    with pytest.raises(TypeError, match="both be Fixed or both the same Float"):
        CompareTo("lt", 4, 0, 2, FixedFormat(16, 8), FLOAT32)


def test_cone_test_with_varying_and_uniform_axis():
    r, (L, axis, *_) = _region(5)
    cos = 0.3
    run([EnablePush(), ConeTest(A, B, cos)], r)
    want = _dot(_normalize(L), _normalize(axis)) > F(cos)
    assert np.array_equal(r.enabled, want)
    run([EnablePop(), ConeTest(A, (), cos, axis_value=(0.0, 0.0, 2.0))], r)
    ax = np.tile(np.array([0, 0, 2], F), (r.lanes, 1))
    assert np.array_equal(r.enabled, _dot(_normalize(L), _normalize(ax)) > F(cos))
    assert 0 < r.enabled.sum() < r.lanes


def test_float_texture_lookup_of_a_colour_channel():
    rng = np.random.default_rng(6)
    img = rng.uniform(0, 1, (4, 8, 3))
    r = Region(8, 2, textures={"img": img})
    s = (np.arange(16) % 8 + 0.5) / 8
    t = (np.arange(16) // 8 + 0.5) / 2 + 1.0              # wraps (repeat)
    r.store_float(0, Float.from_float(s), masked=False)
    r.store_float(4, Float.from_float(t), masked=False)
    run([TextureLookup(8, 0, 4, "img", FLOAT32, FLOAT32, channel=1)], r)
    s32, t32 = s.astype(F).astype(float), t.astype(F).astype(float)
    want = img[np.floor(t32 * 4).astype(int) % 4, np.floor(s32 * 8).astype(int) % 8, 1]
    assert np.array_equal(r.load_float(8, FLOAT32).to_numpy(), want.astype(F))


def test_colour_lookup_of_a_luminance_texture_reads_it_in_every_channel():
    img = np.arange(8.0).reshape(2, 4) / 8
    r = Region(4, 1, textures={"lum": img, "rgb": np.zeros((2, 4, 3))})
    r.store_float(0, Float.from_float((np.arange(4) + 0.5) / 4), masked=False)
    r.store_float(4, Float.from_float(np.full(4, 0.75)), masked=False)
    run([TextureLookup(8 + 4 * c, 0, 4, "lum", FLOAT32, FLOAT32, channel=c) for c in range(3)], r)
    for c in range(3):
        assert r.load_float(8 + 4 * c, FLOAT32).to_numpy().tolist() == [0.5, 0.625, 0.75, 0.875]
    with pytest.raises(ValueError, match="channel 3 needs an"):
        run([TextureLookup(8, 0, 4, "rgb", FLOAT32, FLOAT32, channel=3)], r)


def test_vector_engines_agree():
    out = {}
    for eng in ("microcode", "fast"):
        r, _ = _region(7, w=4, h=1)
        res = run([VectorCall("normalize", 100, A), LightModel("diffuse", 112, A, B,
                                                              (24, 28, 32), False),
                   ConeTest(A, B, 0.1), CompareTo("ge", 124, 0, 12, FLOAT32, FLOAT32)],
                  r, engine=eng)
        out[eng] = (r.mem.copy(), res.cycles)
    assert np.array_equal(out["microcode"][0], out["fast"][0])
    assert out["microcode"][1] == out["fast"][1]

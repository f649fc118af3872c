"""Code generation of constructs the corpus does not use: varying loops,
varying conditionals and ?:, uniform loops, fixed-point arithmetic."""

import numpy as np

from pfman import compile_source
from pfman.runtime import Shader
from sim import Region, isa

W, H = 8, 2


def _run(src, uniforms=None, **inputs):
    sh = Shader(compile_source(src, "case.pf"))
    region = Region(W, H)
    i = np.arange(region.lanes)
    base = {"s": (i + 0.5) / region.lanes, "t": np.full(region.lanes, 0.25),
            "Os": np.ones((region.lanes, 3))}
    base.update(inputs)
    res = sh.run(region, uniforms or {}, [], inputs=base)
    return res, sh, base


def test_varying_while_loop_runs_until_no_pixel_is_enabled():
    src = """surface loop(float limit = 1)
    {
        float x = s;
        float n = 0;
        while (x < limit) { x = x * 2; n += 1; }
        Oi = Os;
        Ci = n;
    }"""
    res, sh, g = _run(src)
    x = g["s"].astype(np.float32)
    n = np.zeros_like(x)
    while (x < 1).any():
        n = np.where(x < 1, n + 1, n)
        x = np.where(x < 1, x * np.float32(2), x)
    assert np.array_equal(res.outputs["Ci"][:, 0], n)
    flat = [i for _, p in sh.streams({}) for i in p]
    assert any(isinstance(i, isa.WhileAny) for i in flat)


def test_varying_if_else_and_conditional_expression():
    src = """surface cond(float edge = 0.5)
    {
        float a;
        if (s < edge) a = s * 3; else a = 1 - s;
        float b = t > s ? a : -a;
        Oi = Os;
        Ci = b;
    }"""
    res, _, g = _run(src)
    s, t = g["s"].astype(np.float32), g["t"].astype(np.float32)
    a = np.where(s < np.float32(0.5), s * np.float32(3), np.float32(1) - s)
    want = np.where(t > s, a, -a)
    assert np.array_equal(res.outputs["Ci"][:, 0], want)


def test_uniform_loop_unrolls_on_the_host():
    src = """surface uloop(float n = 3)
    {
        float acc = s;
        uniform float i;
        for (i = 0; i < n; i += 1) acc = acc * 2 + 1;
        Oi = Os;
        Ci = acc;
    }"""
    res3, sh, g = _run(src, {"n": 3})
    acc = g["s"].astype(np.float32)
    for _ in range(3):
        acc = acc * np.float32(2) + np.float32(1)
    assert np.array_equal(res3.outputs["Ci"][:, 0], acc)
    adds3 = sum(isinstance(i, isa.FloatBinary) and i.op == "add"
                for _, p in sh.streams({"n": 3}) for i in p)
    adds5 = sum(isinstance(i, isa.FloatBinary) and i.op == "add"
                for _, p in sh.streams({"n": 5}) for i in p)
    assert (adds3, adds5) == (3, 5)


def test_fixed_point_arithmetic_is_exact():
    src = """surface fx(uniform fixed<16,8> k = 1.5)
    {
        fixed<16,12> a = s;
        fixed<16,8> b = a * k + 0.25;
        Oi = Os;
        Ci = b;
    }"""
    res, _, g = _run(src)
    from fractions import Fraction
    want = []
    for v in g["s"]:
        a = Fraction(int(np.floor(np.float32(v) * 2 ** 12)), 2 ** 12)  # float -> fixed: floor
        b = a * Fraction(3, 2) + Fraction(1, 4)
        want.append(float(Fraction(int(np.floor(b * 256)), 256)))       # store: floor
    assert np.array_equal(res.outputs["Ci"][:, 0], np.array(want))


def test_codegen_error_names_file_line_col_with_the_source_line_and_a_caret():
    """An IR construct codegen cannot emit (an illuminance under an if) is
    reported like a pfman diagnostic: the span of the illuminance is line 4,
    column 9 of the source below."""
    import pytest
    from pfman.codegen import CodegenError
    src = ("surface r(float k = 1) {\n    Ci = 0;\n    if (k > 0) {\n"
           "        illuminance(P) {\n            Ci += Cl;\n        }\n    }\n}\n")
    with pytest.raises(CodegenError) as info:
        Shader(compile_source(src, "r.pf")).streams({})
    lines = str(info.value).splitlines()
    assert lines[0] == "r.pf:4:9: error: illuminance inside control flow is not supported yet"
    assert lines[1] == "        illuminance(P) {"
    assert lines[2] == " " * 8 + "^"
    assert info.value.span.line == 4 and info.value.span.col == 9


def test_texture_with_explicit_coordinates_including_a_fixed_one():
    """texture(name, ss, tt): nearest texel, column floor(ss * w) mod w, row
    floor(tt * h) mod h (sim.isa.TextureLookup); a fixed-point coordinate is
    converted to binary32 first.  ss = 2s + 1/4 runs past 1 (the repeat wrap);
    tt = 3/4 is fixed<8,4> exact.  The image is 3 channels of 4x4 texels."""
    rng = np.random.default_rng(11)
    img = rng.uniform(0, 1, (4, 4, 3)).astype(np.float32)
    src = """surface tex(string map = "img")
    {
        fixed<8,4> tt = 0.75;
        float ss = s * 2 + 0.25;
        Oi = Os;
        Ci = color texture(map, ss, tt);
    }"""
    sh = Shader(compile_source(src, "case.pf"))
    region = Region(W, H, textures={"img": img})
    i = np.arange(region.lanes)
    s = ((i + 0.5) / region.lanes).astype(np.float32)
    res = sh.run(region, {}, [], inputs={"s": s, "Os": np.ones((region.lanes, 3))})
    ss = s * np.float32(2) + np.float32(0.25)
    col = np.floor(ss.astype(np.float64) * 4).astype(int) % 4
    row = int(np.floor(0.75 * 4)) % 4
    assert len(set(col)) == 4                      # every column visited, some wrapped
    np.testing.assert_array_equal(res.outputs["Ci"], img[row, col, :])


def _fixed_grid(x, frac_bits=8):
    """The width pass's store rule for float -> fixed<.,frac_bits>: floor to the grid."""
    return np.floor(np.asarray(x, dtype=np.float64) * 2 ** frac_bits) / 2 ** frac_bits


def test_fixed_arguments_of_float_builtins_are_converted_to_float():
    """mix / smoothstep ("same_float", "float" parameters) and length (a
    "triple") take fixed<16,8> arguments converted to binary32 (exactly: 16
    bits fit).  Reference: float64 numpy of the same formulas on the fixed
    values; tolerance 4e-7 = a few binary32 roundings of values below 2."""
    src = """surface fx()
    {
        fixed<16,8> x = s;
        fixed<16,8> v[3] = {x, 0.5, 0.25};
        Oi = Os;
        Ci = color(mix(0.0, 2.0, x), smoothstep(0, 1, x), length(v));
    }"""
    res, _, g = _run(src)
    x = _fixed_grid(g["s"].astype(np.float32))
    want = np.stack([2 * x, x * x * (3 - 2 * x), np.sqrt(x * x + 0.25 + 0.0625)], axis=-1)
    assert len(np.unique(x)) > 8
    np.testing.assert_allclose(res.outputs["Ci"], want, rtol=0, atol=4e-7)


def test_fixed_shading_helpers_stay_fixed_and_exact():
    """clamp / abs / floor / min on fixed<16,8> run on the array in fixed
    point (FixedMathCall): exact.  x = 4s - 2 is on the 1/256 grid (s =
    (i + 0.5) / 16), so the expected values are exact rationals."""
    from fractions import Fraction
    src = """surface fh()
    {
        fixed<16,8> x = s * 4 - 2;
        fixed<16,8> lo = -0.5;
        fixed<16,8> hi = 1.25;
        Oi = Os;
        Ci = color(clamp(x, lo, hi), abs(x), floor(x) + min(x, lo));
    }"""
    res, sh, g = _run(src)
    want = []
    for s in g["s"]:
        x = Fraction(s).limit_denominator(1 << 20) * 4 - 2
        want.append([min(max(x, Fraction(-1, 2)), Fraction(5, 4)), abs(x),
                     (x.numerator // x.denominator) + min(x, Fraction(-1, 2))])
    np.testing.assert_array_equal(res.outputs["Ci"], np.array(want, dtype=np.float64))
    flat = [i for _, p in sh.streams({}) for i in p]
    assert sum(isinstance(i, isa.FixedMathCall) for i in flat) == 4


_INDEX_SRC = """surface ix()
    {
        float a[4] = {10, 20, 30, 40};
        float k = s * 5;
        float got = a[k];
        a[k] = -1;
        if (s > 0.5) a[k - 1] = 7;
        Oi = Os;
        Ci = color(got, a[0] + a[1], a[2] + a[3]);
    }"""


def _index_reference(s):
    """Per lane, in Python: the index is floor(k) (lowering's float ->
    fixed<16,0> store rule); out of 0..3 a load gives 0 and a store does nothing."""
    rows = []
    for x in np.asarray(s, dtype=np.float32):
        arr = [10.0, 20.0, 30.0, 40.0]
        i = int(np.floor(np.float32(x * np.float32(5))))
        got = arr[i] if 0 <= i < 4 else 0.0
        if 0 <= i < 4:
            arr[i] = -1.0
        j = int(np.floor(np.float32(x * np.float32(5)) - np.float32(1)))
        if x > np.float32(0.5) and 0 <= j < 4:
            arr[j] = 7.0
        rows.append([got, arr[0] + arr[1], arr[2] + arr[3]])
    return np.array(rows)


def test_varying_array_index_loads_and_stores():
    res, sh, g = _run(_INDEX_SRC)
    np.testing.assert_array_equal(res.outputs["Ci"], _index_reference(g["s"]))
    assert res.outputs["Ci"][-1, 0] == 0                 # index 4: out of range
    flat = [i for _, p in sh.streams({}) for i in p]
    assert any(isinstance(i, isa.IndexedLoad) for i in flat)
    assert any(isinstance(i, isa.IndexedStore) for i in flat)


_FIXED_HELPERS_SRC = """surface fh2()
    {
        fixed<16,8> x = s * 4 - 2;
        fixed<12,4> y = t * 3;
        Oi = Os;
        Ci = color(clamp(x, -0.5, y), mod(x, y), sign(x) * ceil(x));
    }"""


def test_varying_index_and_fixed_helpers_engines_agree():
    """IndexedLoad / IndexedStore / FixedMathCall: identical cycles per
    stream and identical outputs on the microcode and fast engines."""
    for src in (_INDEX_SRC, _FIXED_HELPERS_SRC):
        _engines_agree(src)


def _engines_agree(src):
    sh = Shader(compile_source(src, "case.pf"))
    out = {}
    for engine in ("fast", "microcode"):
        region = Region(W, H)
        i = np.arange(region.lanes)
        res = sh.run(region, {}, [], inputs={"s": (i + 0.5) / region.lanes,
                                             "t": (i % 5 + 0.5) / 5,
                                             "Os": np.ones((region.lanes, 3))}, engine=engine)
        out[engine] = (res.parts, res.outputs["Ci"].copy())
    assert out["fast"][0] == out["microcode"][0]
    np.testing.assert_array_equal(out["fast"][1], out["microcode"][1])


def test_bool_to_number_is_a_clear_compile_error():
    """The checker rejects storing a comparison (bool <-> number is not part
    of the language); the message suggests ?: ."""
    import pytest
    from pfman.lower import CompileError
    with pytest.raises(CompileError) as info:
        compile_source("surface e() {\n    float b = s > 0.5;\n    Ci = b;\n}\n", "e.pf")
    assert str(info.value).startswith("e.pf:2:15: error: a comparison result cannot be stored")

"""Every corpus shader runs on a small array and matches its float64 oracle.

Oracles: ``shader_oracles`` (hand-written float64 numpy from the shader
sources and RenderMan's definitions; nothing from the compiler or the
simulator).  Scene: ``shader_scene`` (32x16 pixels, three lights).

Tolerance (``close``): ``|got - want| <= 1e-4 + 1e-4 |want|`` per colour
channel.  Why: the PE computes in binary32, each op rounded (relative error
<= 2^-24 = 6e-8); the longest dependent chains here (normalize -> dot ->
pow(x, 1/roughness) with exponents up to 20, then sums over three lights)
have a few tens of roundings and mathlib errors <= 4 ulp, and pow multiplies
its argument's relative error by the exponent: about 20 * 40 * 6e-8 = 5e-5
relative at worst, under 1e-4.  Noise (fancybrick, woodplanks) adds the
float path's documented error bound (<= 6e-5 before scaling by < 1) and the
binary32-vs-float64 difference of its floored coordinates.  Observed errors
are <= 7e-6.  Exact cases are tested exactly: mandelbrot_fixed (integer
oracle) must match the escape count of every pixel.

Pixels next to a discontinuity of the formula (brick edges, floor/mod/step
boundaries, Mandelbrot escape boundaries) may legitimately fall on the other
side in binary32; ``shader_oracles.ambiguous`` finds them by perturbing s, t
and they are left out (the test also requires them to be few).
"""

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE))
import shader_oracles as O  # noqa: E402
import shader_scene as S  # noqa: E402

import pfman as cc  # noqa: E402
from pfman.runtime import Shader  # noqa: E402
from sim import Region  # noqa: E402

CORPUS = Path(cc.__file__).parent / "corpus"
INPUTS = ("P", "N", "I", "s", "t", "dPdu", "dPdv", "Cs", "Os")


def _noise_reference():
    """mathlib's float noise, float64 reference (tests/mathlib/test_noise.py),
    on coordinates floored to 2^-16 as the float path does."""
    path = HERE.parent.parent / "mathlib" / "test_noise.py"
    spec = importlib.util.spec_from_file_location("_noise_ref_for_shaders", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)

    def noise(*coords):
        cs = [np.floor(np.asarray(c, float) * 65536) / 65536 for c in coords]
        return mod.reference_noise(cs, 16)[0]
    return noise


_compiled = {}


def shader(name):
    if name not in _compiled:
        _compiled[name] = Shader(cc.compile_file(str(CORPUS / f"{name}.pf")))
    return _compiled[name]


def shade(name, params=None, lights=S.LIGHTS, engine="fast", w=S.WIDTH, h=S.HEIGHT,
          textures=None):
    g = S.surface_inputs(w, h)
    region = Region(w, h, textures=textures)
    ls = [(shader(n), u) for n, u in lights]
    res = shader(name).run(region, params or {}, ls, inputs={k: g[k] for k in INPUTS},
                           engine=engine)
    return res, region, g


def close(got, want):
    return np.abs(got - want) <= 1e-4 + 1e-4 * np.abs(want)


SURFACES = {  # name -> (oracle keyword arguments, perturbation for `ambiguous`)
    "constant": ({}, 2e-5), "matte": ({}, 2e-5), "metal": ({}, 2e-5),
    "plastic": ({}, 2e-5), "paintedplastic": ({}, 2e-5), "brick": ({}, 2e-5),
    "pf_brick": ({}, 2e-5), "pf_plastic": ({}, 2e-5), "mandelbrot_float": ({}, 1e-6),
    "ripple": ({}, 1e-7), "fancybrick": ({"noise": True}, 1e-7),
    "woodplanks": ({"noise": True}, 1e-7),
}


def _check(name, params=None, lights=S.LIGHTS, delta=2e-5, **kw):
    if kw.pop("noise", False):
        kw["noise"] = _noise_reference()
    res, region, g = shade(name, params, lights, textures=kw.get("textures"))
    oracle = O.SURFACES[name]
    want = oracle(params or {}, g, O.evaluate_lights(lights, g["P"]), **kw)
    skip = O.ambiguous(oracle, params or {}, g, lights, delta=delta, **kw)
    assert skip.mean() <= 0.1, f"{skip.mean():.0%} of the pixels are near a discontinuity"
    ok = close(res.outputs["Ci"], want["Ci"]).all(axis=1) | skip
    bad = np.flatnonzero(~ok)
    assert bad.size == 0, (f"{bad.size} pixels differ, e.g. pixel {bad[0]}: "
                           f"{res.outputs['Ci'][bad[0]]} vs {want['Ci'][bad[0]]}")
    assert np.array_equal(res.outputs["Oi"], want["Oi"].astype(np.float32))
    assert res.total > 0
    return res


@pytest.mark.parametrize("name", sorted(SURFACES))
def test_corpus_surface_matches_oracle(name):
    kw, delta = SURFACES[name]
    _check(name, delta=delta, **dict(kw))


#: The picture shaders (seed Figure 1; scenes/*.py), with uniform values that
#: reach their branches on this scene and images in texture memory.
_RNG = np.random.default_rng(5)
PICTURE_TEXTURES = {"rgb": _RNG.uniform(0.2, 1.0, (8, 8, 3)),
                    "mask": (_RNG.uniform(size=(8, 8)) < 0.5).astype(float)}
PICTURES = {
    # sizes exact in unsigned fixed<16,16>; s = 1/64 mod 1/4 falls in the mortar
    # (name: uniform values, oracle keyword arguments, perturbation for `ambiguous`)
    "realbrick": ({"width": 0.25, "height": 0.125, "mortar": 0.0234375}, {"noise": True}, 1e-7),
    "ripplemirror": ({"envmap": "rgb", "amplitude": 0.004}, {"textures": PICTURE_TEXTURES},
                     1e-7),
    "planks": ({"woodmap": "rgb", "plank_width": 0.3, "plank_length": 0.45, "gap": 0.02},
               {"textures": PICTURE_TEXTURES}, 2e-5),
    "bowlingpin": ({"decal": "rgb", "decal_mask": "mask", "decal_t0": 0.3, "decal_t1": 0.7},
                   {"textures": PICTURE_TEXTURES}, 2e-5),
}


@pytest.mark.parametrize("name", sorted(PICTURES))
def test_picture_shader_matches_oracle(name):
    params, kw, delta = PICTURES[name]
    _check(name, params, delta=delta, **dict(kw))
    if name == "realbrick":        # the mortar (and its groove) is in the picture
        g = S.surface_inputs()
        assert ((g["s"] % 0.25) < 0.0234375).any()


def test_every_corpus_shader_is_covered():
    names = {p.stem for p in CORPUS.glob("*.pf")}
    lights = set(O.LIGHT_FNS)
    assert names == set(SURFACES) | set(PICTURES) | lights | {"mandelbrot_fixed", "opengl"}


#: The OpenGL shader runs with OpenGL lights (three colours): a directional
#: light and a positional spotlight with attenuation, in front of the plane.
GL_LIGHTS = [("opengl_light", {"gl_diffuse": (1.0, 0.9, 0.8), "gl_specular": (1.0, 1.0, 1.0),
                               "gl_ambient": (0.1, 0.1, 0.1), "gl_position": (0.3, 0.2, -1.0, 0.0)}),
             ("opengl_light", {"gl_diffuse": (0.6, 0.6, 1.0), "gl_specular": (0.5, 0.5, 0.5),
                               "gl_position": (0.5, 0.5, 0.0, 1.0),
                               "gl_spot_direction": (0.0, 0.0, 1.0), "gl_spot_exponent": 2.0,
                               "gl_spot_cos_cutoff": 0.8, "gl_quadratic_attenuation": 0.1})]


def test_opengl_shader_matches_oracle():
    params = {"gl_specular": (0.5, 0.5, 0.5), "gl_shininess": 10.0,
              "gl_emission": (0.05, 0.0, 0.0)}
    g = S.surface_inputs()
    # varying material parameters travel as inputs (the rendering nodes' map)
    res = shader("opengl").run(Region(S.WIDTH, S.HEIGHT), {},
                               [(shader(n), u) for n, u in GL_LIGHTS],
                               inputs={**{k: g[k] for k in ("P", "N")},
                                       **{k: np.tile(v, (len(g["s"]), 1)) if np.ndim(v)
                                          else np.full(len(g["s"]), v)
                                          for k, v in params.items()}})
    want = O.surface_opengl(params, g, O.evaluate_lights(GL_LIGHTS, g["P"]))
    assert close(res.outputs["Ci"], want["Ci"]).all()
    lit = O.evaluate_lights(GL_LIGHTS, g["P"])[1]["Cl"][:, 0]
    assert 0 < (lit > 0).mean() < 1                    # the spot cone cuts the plane


@pytest.mark.parametrize("light", [S.SPOT, ("pf_pointlight", {"intensity": 12.0,
                                                              "from": (1.5, 2.0, -1.0)})])
def test_other_lights_match_oracle(light):
    _check("matte", lights=[S.LIGHTS[0], light])


def test_uniform_parameters_change_the_result():
    params = {"Ka": 0.5, "Kd": 0.9, "width": 0.2, "mortar": 0.02,
              "brick_color": (0.3, 0.4, 0.5)}
    _check("brick", params)


def test_mandelbrot_fixed_matches_exact_integer_oracle():
    res, _, g = shade("mandelbrot_fixed", lights=[])
    want = O.surface_mandelbrot_fixed({}, g, [])
    got_count = np.round(res.outputs["Ci"][:, 0] * 64)
    assert np.array_equal(got_count, want["count"])
    assert len(np.unique(want["count"])) > 10          # the image is not trivial


def test_paintedplastic_with_a_texture():
    rng = np.random.default_rng(3)
    img = rng.uniform(0.2, 1.0, (8, 8, 3))
    params = {"texturename": "wood"}
    g = S.surface_inputs()
    res, _, _ = shade("paintedplastic", params, textures={"wood": img})
    want = O.surface_paintedplastic(params, g, O.evaluate_lights(S.LIGHTS, g["P"]),
                                    textures={"wood": img})
    assert close(res.outputs["Ci"], want["Ci"]).all()

"""RenderMan-style shaders (tests/pfman/run/rsl/*.sl) run on a region on both
engines and match a float64 oracle (rsl_oracles.py, written from the
RenderMan definitions, never from the compiler or the simulator).

Each case file says in comments what to run:

    // run: NAME k=v ...             the shader NAME of this file, these uniforms
                                     (numbers, or 1,2,3 for a triple, or "text")
    // lights: FILE:NAME k=v ... | ...   a surface's lights: FILE is 'corpus'
                                     (pfman/corpus) or 'this' (this file)
    // oracle: FUNCTION              rsl_oracles.FUNCTION(params, g, ...) -> outputs
    // compare: Ci Oi ...            the outputs compared (default: all the oracle gives)
    // tolerance: ATOL RTOL          |got - want| <= ATOL + RTOL |want| (default 2e-6 2e-6)
    // textures: NAME=MAKER ...      texture memory: rsl_oracles.MAKER() -> image
    // region: W H                   the region size (default 8 4)
    // frame: NAME                   the frame: rsl_oracles.FRAMES[NAME] (coordinate
                                     systems and options, pfman.environment)

The scene ``g`` is shader_scene.surface_inputs(W, H) plus, for a volume,
Ci and Oi from a seeded generator and, for an imager, the raster P and alpha
(``pfman.stages.imager_inputs``).  Both engines must give identical bits and
cycles; the fast engine's outputs are then compared with the oracle.
"""
from __future__ import annotations

import re
import sys
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE))
import rsl_oracles as O  # noqa: E402
import shader_oracles  # noqa: E402
import shader_scene as S  # noqa: E402

import pfman  # noqa: E402
from pfman import stages  # noqa: E402
from pfman.environment import Environment  # noqa: E402
from pfman.runtime import Shader  # noqa: E402
from sim import Region  # noqa: E402

CASES = sorted((HERE / "rsl").glob("*.sl"))
CORPUS = Path(pfman.__file__).parent / "corpus"


def _value(text: str):
    if text.startswith('"'):
        return text.strip('"')
    parts = [float(p) for p in text.split(",")]
    return parts[0] if len(parts) == 1 else tuple(parts)


def _settings(words) -> dict:
    out = {}
    for w in words:
        name, _, value = w.partition("=")
        out[name] = _value(value)
    return out


def read_case(path: Path) -> dict:
    spec = {"lights": [], "compare": None, "tolerance": (2e-6, 2e-6), "textures": {},
            "region": (8, 4), "frame": None}
    for line in path.read_text().splitlines():
        m = re.match(r"\s*//\s*(run|lights|oracle|compare|tolerance|textures|region|frame):\s*(.*)$",
                     line)
        if not m:
            continue
        key, rest = m.group(1), m.group(2).strip()
        if key == "run":
            name, *words = rest.split()
            spec["run"], spec["uniforms"] = name, _settings(words)
        elif key == "lights":
            for item in rest.split("|"):
                where, *words = item.split()
                spec["lights"].append((where, _settings(words)))
        elif key == "oracle":
            spec["oracle"] = rest
        elif key == "compare":
            spec["compare"] = rest.split()
        elif key == "tolerance":
            spec["tolerance"] = tuple(float(x) for x in rest.split())
        elif key == "textures":
            spec["textures"] = {k: getattr(O, v)() for k, v in
                                (w.split("=") for w in rest.split())}
        elif key == "region":
            spec["region"] = tuple(int(x) for x in rest.split())
        elif key == "frame":
            spec["frame"] = rest
    return spec


def _compile(path: Path, name: str):
    return pfman.compile_file(str(path), shader=name)


def _light(path: Path, where: str):
    file, _, name = where.partition(":")
    if file == "corpus":
        return Shader(pfman.compile_file(str(CORPUS / f"{name}.pf")))
    return Shader(_compile(path, name))


def scene(kind: str, w: int, h: int) -> dict:
    g = S.surface_inputs(w, h)
    g["width"], g["height"] = w, h
    region = Region(w, h)
    rng = np.random.default_rng(17)
    if kind in ("volume", "imager"):
        g["Ci"] = rng.uniform(0, 1, (w * h, 3))
        g["Oi"] = rng.uniform(0.5, 1, (w * h, 3))
    if kind == "imager":
        g["alpha"] = rng.uniform(0, 1, w * h)
        g.update(stages.imager_inputs(region, g))
    return g


def run_case(path: Path, engine: str):
    spec = read_case(path)
    shader = Shader(_compile(path, spec["run"]))
    w, h = spec["region"]
    g = scene(shader.kind, w, h)
    region = Region(w, h, textures=spec["textures"])
    reads = {name for name, _, _, _ in shader.allocation.fixed}
    inputs = {k: v for k, v in g.items() if k in reads}
    if shader.kind == "surface" and "P" not in inputs:
        inputs["P"] = g["P"]
    lights = [(_light(path, where), u) for where, u in spec["lights"]]
    env = Environment.make(**O.FRAMES[spec["frame"]]) if spec["frame"] else None
    result = shader.run(region, spec["uniforms"], lights, inputs, engine=engine, env=env)
    return spec, g, result


@pytest.mark.parametrize("path", CASES, ids=[p.stem for p in CASES])
def test_case_matches_its_oracle_on_both_engines(path):
    spec, g, fast = run_case(path, "fast")
    _, _, micro = run_case(path, "microcode")
    assert fast.parts == micro.parts
    for name, value in fast.outputs.items():
        assert np.array_equal(value, micro.outputs[name]), f"{name}: the engines differ"
    want = getattr(O, spec["oracle"])(spec["uniforms"], g, **oracle_extras(spec, g))
    names = spec["compare"] or sorted(want)
    atol, rtol = spec["tolerance"]
    for name in names:
        got, expected = fast.outputs[name], np.asarray(want[name], dtype=np.float64)
        bad = ~(np.abs(got - expected) <= atol + rtol * np.abs(expected))
        if bad.ndim > 1:
            bad = bad.any(axis=-1)
        k = np.flatnonzero(bad)
        assert k.size == 0, (f"{name}: {k.size} lanes differ, e.g. lane {k[0]}: got {got[k[0]]}, "
                             f"want {expected[k[0]]}")
    assert fast.total > 0


def oracle_extras(spec, g) -> dict:
    out = {}
    if spec["lights"]:
        out["lights"] = _oracle_lights(spec, g)
    if spec["textures"]:
        out["textures"] = spec["textures"]
    if spec["frame"]:
        out["frame"] = O.FRAMES[spec["frame"]]
    return out


def _oracle_lights(spec, g):
    out = []
    for where, u in spec["lights"]:
        file, _, name = where.partition(":")
        fn = shader_oracles.LIGHT_FNS.get(name) if file == "corpus" else getattr(O, f"light_{name}")
        out.append(fn(u, g["P"]))
    return out


def test_there_are_run_cases():
    assert len(CASES) >= 4


def test_displacement_surface_and_volume_chain_on_one_region():
    """pfman.stages.shade: the displaced P and N reach the surface (and its
    lights: the point light is evaluated at the displaced P), the surface's
    Ci and Oi reach the fog; each stage's cycles are listed."""
    w, h = 8, 4
    g = scene("surface", w, h)
    rsl = HERE / "rsl"
    disp = Shader(_compile(rsl / "displace_ripples.sl", "ripples"))
    surf = Shader(_compile(rsl / "light_area_patch.sl", "lambert"))
    fog = Shader(_compile(rsl / "volume_fog.sl", "fog"))
    point = ("pointlight", {"intensity": 12.0, "from": (1.5, 2.0, -1.0)})
    light = Shader(pfman.compile_file(str(CORPUS / "pointlight.pf")))
    inputs = {k: g[k] for k in ("P", "N", "I", "s", "Cs", "Os")}
    results = {}
    for engine in ("fast", "microcode"):
        results[engine] = stages.shade(Region(w, h), (surf, {"Kd": 0.7}), [(light, point[1])], inputs,
                                       displacement=(disp, {"Km": 0.05, "freq": 20}),
                                       volume=(fog, {"distance": 3}), engine=engine)
    res = results["fast"]
    assert res.parts == results["microcode"].parts
    names = [n for n, _ in res.parts]
    assert names[0].startswith("displacement ripples") and names[-1].startswith("volume fog")
    moved = O.displacement_ripples({"Km": 0.05, "freq": 20}, g)
    shaded_g = dict(g, P=moved["P"], N=moved["N"])
    lit = shader_oracles.evaluate_lights([point], moved["P"])
    shaded = O.surface_lambert({"Kd": 0.7}, shaded_g, lit)
    fogged = O.volume_fog({"distance": 3}, dict(g, Ci=shaded["Ci"], Oi=shaded["Oi"]))
    for name in ("Ci", "Oi"):
        assert np.array_equal(res.outputs[name], results["microcode"].outputs[name])
        assert np.allclose(res.outputs[name], fogged[name], atol=1e-5, rtol=1e-5)
    assert np.allclose(res.outputs["P"], moved["P"], atol=1e-6)


def test_every_stage_kind_has_a_cost_and_info(capsys):
    from pfman import cli
    from pfman.runtime import region_cost
    for path, name in (("displace_ripples.sl", "ripples"), ("volume_fog.sl", "fog"),
                       ("imager_background.sl", "background")):
        compiled = _compile(HERE / "rsl" / path, name)
        cycles, us = region_cost(compiled)
        assert cycles > 0 and us == cycles / 100
        assert cli.main(["info", str(HERE / "rsl" / path), "--shader", name]) == 0
        assert f"{compiled.kind} {name}" in capsys.readouterr().out

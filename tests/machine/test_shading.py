"""Shading nodes: a region's cycles against pfman.runtime.Shader.run, the light
sharing of seed 6.1.5.1, and determinism across executors, worker counts and
engines."""
import concurrent.futures as cf

import pytest

import pfman
import sim.gl as gl
from pfman.runtime import Shader, sample_inputs
from sim import Region
from sim.gl import *

from . import scenes

MACHINE_PARTS = ("pre-shade", "select", "load", "comm")
STREAM_PARTS = ("pre_illum", "illum", "post_illum", "light")


def _frame(scene, width=16, height=8, region=(16, 8), **kw):
    ctx = gl.Context(width, height, executor=kw.pop("executor", gl.InlineExecutor()),
                     region=region, **kw)
    scene()
    frame = glFinish()
    ctx.close()
    return frame


def _run(name, lights):
    """Shader.run's parts for corpus surface ``name`` with ``lights`` [(corpus light, uniforms)]."""
    surf = Shader(pfman.compile_file(f"pfman/corpus/{name}.pf"))
    ls = [(Shader(pfman.compile_file(f"pfman/corpus/{n}.pf")), u) for n, u in lights]
    res = surf.run(Region(8, 4), {}, ls, sample_inputs(8, 4))
    light = sum(c for label, c in res.parts if label.startswith("light "))
    return res.total, light, res.parts


RM_LIGHTS = [("ambientlight", {"intensity": 0.2}),
             ("pointlight", {"intensity": 12.0, "from": (1.5, 2.0, -1.0)})]


def test_one_instance_region_costs_shader_run():
    def scene():
        scenes.ortho()
        glLoadExtensionCodeEXT("brick.pf")
        brick = glNewShaderEXT("brick")
        glEndShaderEXT()
        scenes.renderman_lights()
        glShaderEXT(brick)
        glNormal3f(0, 0, 1)
        scenes.quad(-1, -1, 1, 1)

    rec = _frame(scene).regions[0]
    total, light, _ = _run("brick", RM_LIGHTS)
    assert sum(rec.parts[k] for k in STREAM_PARTS) == total
    assert rec.parts["light"] == light
    assert rec.cycles == total + sum(rec.parts.get(k, 0) for k in MACHINE_PARTS)
    assert rec.cycles_unshared == rec.cycles         # one surface: nothing to share
    assert rec.parts["pre-shade"] > 0 and "comm" not in rec.parts


def test_opengl_shader_with_opengl_lights_costs_shader_run():
    def scene():
        scenes.ortho()
        glEnable(GL_LIGHTING)
        glEnable(GL_LIGHT0)
        glLightfv(GL_LIGHT1, GL_POSITION, (1, 2, 3, 1))
        glEnable(GL_LIGHT1)
        glNormal3f(0, 0, 1)
        scenes.quad(-1, -1, 1, 1)

    rec = _frame(scene).regions[0]
    assert rec.instances == ["opengl"] and rec.lights == ["opengl_light", "opengl_light"]
    gl0 = {"gl_diffuse": (1, 1, 1), "gl_specular": (1, 1, 1)}
    total, light, _ = _run("opengl", [("opengl_light", gl0),
                                      ("opengl_light", {"gl_position": (1, 2, 3, 1)})])
    assert sum(rec.parts[k] for k in STREAM_PARTS) == total
    assert rec.parts["light"] == light


def _three_surfaces():
    scenes.ortho()
    for f in ("brick.pf", "matte.pf", "pf_plastic.pf"):
        glLoadExtensionCodeEXT(f)
    ids = []
    for name in ("brick", "matte", "pf_plastic"):
        ids.append(glNewShaderEXT(name))
        glEndShaderEXT()
    scenes.renderman_lights()
    glNormal3f(0, 0, 1)
    for k, sid in enumerate(ids):
        glShaderEXT(sid)
        scenes.quad(-1 + 2 * k / 3, -1, -1 + 2 * (k + 1) / 3, 1)


def test_lights_run_once_per_region_for_three_surfaces():
    rec = _frame(_three_surfaces).regions[0]
    assert rec.instances == ["brick", "matte", "pf_plastic"]
    runs = {n: _run(n, RM_LIGHTS) for n in rec.instances}
    amb = _run("brick", RM_LIGHTS[:1])[1]          # one execution of each light
    point = _run("brick", RM_LIGHTS[1:])[1]
    # pf_plastic has two illuminances: its explicit loop (which skips the
    # ambient light, RenderMan) and ambient()'s; brick's and matte's
    # ambient() and diffuse() share one.  Phase 0: the ambient light serves
    # brick and matte, the point light all three; phase 1: both serve
    # pf_plastic.  Without sharing: 2 + 2 + 3 light executions instead of 4.
    assert runs["pf_plastic"][1] == amb + 2 * point and runs["brick"][1] == amb + point
    assert rec.parts["light"] == 2 * (amb + point)
    shaded = sum(rec.parts[k] for k in ("pre_illum", "illum", "post_illum"))
    assert shaded == sum(t - lt for t, lt, _ in runs.values())
    extra = sum(rec.parts.get(k, 0) for k in ("pre-shade", "select", "load"))
    assert rec.cycles_unshared == sum(t for t, _, _ in runs.values()) + extra
    assert rec.cycles == rec.cycles_unshared - (amb + 2 * point) + rec.parts["comm"]
    assert rec.cycles < rec.cycles_unshared and not rec.unshared_lights


def test_bound_varying_parameter_is_loaded_not_sent():
    def scene():
        scenes.ortho()
        glLoadExtensionCodeEXT("opengl.pf")
        inst = glNewShaderEXT("opengl")
        glShaderParameterBindingEXT(GL_DIFFUSE, GL_BOUND_MATERIAL_EXT)
        glBoundMaterialEXT(GL_FRONT, GL_DIFFUSE, (0.0, 1.0, 0.0, 1.0))
        glEndShaderEXT()
        glEnable(GL_LIGHT0)
        glShaderEXT(inst)
        glMaterialfv(GL_FRONT, GL_DIFFUSE, (1.0, 0.0, 0.0, 1.0))   # not this instance's
        glNormal3f(0, 0, 1)
        scenes.quad(-1, -1, 1, 1)

    frame = _frame(scene)
    (name, d), = frame.bandwidth["per_instance"].items()
    assert d["map_bytes"] == 66 - 12                 # gl_diffuse is not in the map
    assert frame.bandwidth["bound_bytes_per_frame"] == 12
    assert frame.regions[0].parts["load"] > 12       # broadcast into its samples
    r, g, b = frame.image[4, 8]
    assert g > 150 and r < 80                        # the bound green, not glMaterial's red


@pytest.fixture(scope="module")
def inline_mixed():
    return _frame(scenes.mixed, 32, 24, region=(16, 8), samples=4)


def _same(a, b):
    assert (a.image == b.image).all()
    assert [(r.cycles, r.parts) for r in a.regions] == [(r.cycles, r.parts) for r in b.regions]


@pytest.mark.parametrize("workers", [1, 2, 4])
def test_process_workers_identical(workers, inline_mixed):
    with cf.ProcessPoolExecutor(max_workers=workers) as pool:
        frame = _frame(scenes.mixed, 32, 24, region=(16, 8), samples=4, executor=pool,
                       workers=workers)
    _same(frame, inline_mixed)


def test_default_process_pool(inline_mixed):
    frame = _frame(scenes.mixed, 32, 24, region=(16, 8), samples=4, executor=None, workers=2)
    _same(frame, inline_mixed)


def test_dask_client_identical(inline_mixed):
    distributed = pytest.importorskip("distributed")
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=2,
                            dashboard_address=None) as client:
        frame = _frame(scenes.mixed, 32, 24, region=(16, 8), samples=4, executor=client)
    _same(frame, inline_mixed)


def test_microcode_engine_identical():
    kw = dict(width=24, height=8, region=(8, 8))
    fast = _frame(scenes.mixed, **kw)
    micro = _frame(scenes.mixed, engine="microcode", **kw)
    _same(fast, micro)
    assert sum(len(r.instances) for r in fast.regions) >= 4


def test_shading_nodes_frame_time():
    frame = _frame(scenes.mixed, 32, 24, region=(16, 8), samples=4, shading_nodes=3)
    per_node = [sum(r.us for r in frame.regions if r.index % 3 == k) for k in range(3)]
    assert [r.node for r in frame.regions] == [r.index % 3 for r in frame.regions]
    assert frame.frame_us == max(per_node) and frame.fps == pytest.approx(1e6 / max(per_node))


def test_streams_stay_cached_across_frames_until_a_uniform_changes():
    from sim import shading_node
    ctx = gl.Context(16, 8, executor=gl.InlineExecutor(), region=(16, 8))
    scenes.ortho()
    glLoadExtensionCodeEXT("brick.pf")
    sid = glNewShaderEXT("brick")
    glEndShaderEXT()
    scenes.renderman_lights()
    glShaderEXT(sid)
    scenes.quad(-1, -1, 1, 1)
    first = glFinish()
    shader = next(s for (role, ident, _, _), s in shading_node._SHADERS.items()
                  if role == "surface" and ident == sid and s.name == "brick")
    generations = shader.generations
    again = glFinish()                                # the same primitives, a new frame
    assert shader.generations == generations
    assert (again.image == first.image).all()
    glBoundMaterialEXT(GL_FRONT, "Kd", 0.3)           # a uniform changes: regenerate
    darker = glFinish()
    assert shader.generations > generations
    assert darker.image.sum() < first.image.sum()
    ctx.close()


def test_light_runs_per_surface_when_the_shared_area_does_not_fit():
    # two instances of the OpenGL shader (212 bytes each): its retained
    # high-water mark, a 48-byte communication area (L, Cl, Cla, Cls) and the
    # light's working area do not fit below the machine's bytes together
    def scene():
        scenes.ortho()
        glEnable(GL_LIGHT0)
        ids = []
        for colour in ((1.0, 0.0, 0.0, 1.0), (0.0, 0.0, 1.0, 1.0)):
            ids.append(glNewShaderEXT("opengl"))
            glBoundMaterialEXT(GL_FRONT, GL_DIFFUSE, colour)
            glEndShaderEXT()
        glNormal3f(0, 0, 1)
        for k, sid in enumerate(ids):
            glShaderEXT(sid)
            scenes.quad(-1 + k, -1, k, 1)

    frame = _frame(scene)
    rec = frame.regions[0]
    assert [lid for lid, _ in rec.unshared_lights] == [GL_LIGHT0]
    assert rec.cycles == rec.cycles_unshared
    left, right = frame.image[4, 2], frame.image[4, 13]
    assert left[0] > 150 > left[2] and right[2] > 150 > right[0]

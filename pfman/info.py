"""What a compiled shader needs and costs (like OSL's oslinfo; ``pfman info``).

    info = describe(compiled, {"Ka": 0.5}, [(pfman.compile_file("pointlight.pf"), {})])
    print(render(info))

``describe`` gives the parameters (kind, type, uniform/varying, default), the
pixel-memory map (pfman.allocate), the bytes free of the PE's 256, and the
cycles and microseconds of one 128x64 region for the given uniform values.
Cycles do not depend on the pixels or the region size (SIMD: every PE runs
every instruction), so they are measured on a small region.  A surface is run
with the given lights (none: its illum streams then run zero times); a light,
displacement, volume or imager is run on its own (pfman.stages).
"""
from __future__ import annotations

import numpy as np

from fixedfloat.costs import cycles_to_us
from sim import Region, run

from .ir import Const
from . import stages
from .environment import DEFAULT as DEFAULT_ENVIRONMENT
from .runtime import Shader

#: Measuring region: cycles are the same as on 128x64 (see module doc).
MEASURE_W, MEASURE_H = 8, 4


def _default_text(p) -> str:
    """A parameter's default (folded by pfman.lower), or "-" when it has none."""
    if not isinstance(p.default, Const):
        return "-"
    v = p.default.value
    if isinstance(v, str):
        return repr(v)
    if isinstance(v, tuple):
        return "(" + ", ".join(f"{float(x):g}" for x in v) + ")"
    return f"{float(v):g}"


def describe(compiled, uniforms: dict, lights: list, variant: str = "exact") -> dict:
    """The info of one compiled shader as a dict (what ``pfman info --json`` prints);
    ``lights``: [(compiled light, uniforms)], ``variant``: mathlib's "exact" or "fast"."""
    shader = Shader(compiled, variant=variant)
    alloc = compiled.allocation
    params = []
    for p in compiled.ssa.params:
        params.append({"name": p.name, "kind": "output" if p.output else "input",
                       "type": str(p.value.type),
                       "detail": "uniform" if p.value.uniform else "varying",
                       "default": _default_text(p)})
    region = Region(MEASURE_W, MEASURE_H)
    n = region.lanes
    i = np.arange(n)
    inputs = {"s": (i % MEASURE_W + 0.5) / MEASURE_W, "t": (i // MEASURE_W + 0.5) / MEASURE_H,
              "P": np.tile([0.0, 0.0, 3.0], (n, 1)), "N": np.tile([0.0, 0.0, -1.0], (n, 1)),
              "I": np.tile([0.0, 0.0, 1.0], (n, 1)), "Cs": np.ones((n, 3)),
              "Os": np.ones((n, 3)), "dPdu": np.tile([1.0, 0, 0], (n, 1)),
              "dPdv": np.tile([0, 1.0, 0], (n, 1)),
              "u": (i % MEASURE_W + 0.5) / MEASURE_W, "v": (i // MEASURE_W + 0.5) / MEASURE_H,
              "du": np.full(n, 1 / MEASURE_W), "dv": np.full(n, 1 / MEASURE_H)}
    env = DEFAULT_ENVIRONMENT.with_textures({})      # empty texture memory: lookups give their fill
    if shader.kind == "surface":
        result = shader.run(region, uniforms, [(Shader(c, variant=variant), u) for c, u in lights],
                            inputs, env=env)
        parts, cycles = result.parts, result.total
    elif shader.kind in stages.ALONE_KINDS:
        result = shader.run(region, uniforms, (), stages.sample_inputs(shader, region, inputs),
                            env=env)
        parts, cycles = result.parts, result.total
    else:
        parts = [(name, run(s, region).total) for name, s in shader.streams(uniforms, env=env)]
        cycles = sum(c for _, c in parts)
    return {"shader": compiled.name, "kind": compiled.kind, "file": compiled.filename,
            "parameters": params, "memory_map": compiled.memory_map,
            "bytes_used": alloc.used_bytes, "bytes_free": alloc.bytes_free,
            "memory_bytes": alloc.memory_bytes,
            "lights": [c.name for c, _ in lights], "streams": parts, "math": variant,
            "cycles": cycles, "us": round(cycles_to_us(cycles), 2)}


def render(info: dict) -> str:
    lines = [f"{info['kind']} {info['shader']}  ({info['file']})", "parameters:"]
    w = max([len(p["name"]) for p in info["parameters"]] + [4])
    for p in info["parameters"]:
        lines.append(f"  {p['name']:<{w}}  {p['kind']:<6}  {p['detail']:<7}  {p['type']:<34}"
                     f"  default {p['default']}")
    if not info["parameters"]:
        lines.append("  (none)")
    lines.append(info["memory_map"].rstrip("\n"))
    lines.append(f"bytes free: {info['bytes_free']} of {info['memory_bytes']}")
    lights = ", ".join(info["lights"]) or "no lights"
    lines.append(f"time per 128x64 region ({lights}; {info['math']} math): {info['cycles']} "
                 f"cycles = {info['us']} us")
    for name, c in info["streams"]:
        lines.append(f"  {name:<28} {c:>10} cycles")
    return "\n".join(lines) + "\n"

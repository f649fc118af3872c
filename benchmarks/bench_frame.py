"""Whole frames on the simulated machine: the brick wall (scenes/simple_brick.py,
brick.pf with an ambient and a point light) at 640x512 and at 1280x1024 with 4
samples per pixel, on the fast engine with the default process pool (one
worker per CPU), beside ``bench_brick``'s time for one 128x64 region of the
same shader measured in the same run (``Shader.run``: bench_brick's best
run, and the mean of 15 runs on fresh regions, comparable with the frame's
stage sums, which are means over its regions).

Targets (issue 13; measured, never asserted): 640x512 in at most 3 s of wall
time, worker start-up included (a new context and pool per run: from
``Context(...)`` through ``glFinish()``; ``command_s`` is the whole
``pfman render`` command, interpreter start-up and imports included);
1280x1024 x 4 samples (640 regions) in at most 20 s.  ``stages`` is the
frame's own profile (sim.gl.frame: raster, composition, transport, shading,
frame buffer: sums over regions, so with several workers they exceed the wall
time).  The machine may be shared: ``load_average`` is os.getloadavg() before
and after.  ``python -m benchmarks bench_frame`` prints and saves the JSON.
"""
from __future__ import annotations

import os
import runpy
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SCENE = Path(__file__).resolve().parents[1] / "scenes" / "simple_brick.py"


def frame_once(width: int, height: int, samples: int, workers=None) -> dict:
    import sim.gl as gl
    t0 = time.perf_counter()
    ctx = gl.Context(width, height, samples=samples, shading_nodes=4, workers=workers)
    runpy.run_path(str(SCENE), run_name="__pfman_render__")
    frame = gl.glFinish()
    wall = time.perf_counter() - t0
    ctx.close()
    return {"regions": len(frame.regions),
            "regions_shaded": sum(1 for r in frame.regions if r.instances),
            "frame_us_4_shading_nodes": round(frame.frame_us, 2),
            "timings": {"wall_s": round(wall, 3),
                        "stages_s": {k: round(v, 3) for k, v in frame.timings.items()}}}


def command_once(size: str, samples: int) -> float:
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "pfman", "render", str(SCENE), "-o",
                        os.path.join(d, "f.png"), "--size", size, "--samples", str(samples),
                        "--quiet"], check=True, stdout=subprocess.DEVNULL)
        return time.perf_counter() - t0


def region_mean_ms(repeat: int = 15) -> float:
    """bench_brick's region (Shader.run, fast engine) as a mean of ``repeat``
    runs on fresh regions -- the frame's stage sums are means too, while
    bench_brick reports the best run."""
    import fixedfloat as ff
    from pfman import compile_file
    from pfman.runtime import Shader
    from reports.table1 import CORPUS, LIGHTS
    from sim import Region
    from . import bench_brick
    g = bench_brick._scene()
    surf = Shader(compile_file(str(CORPUS / "brick.pf")))
    lights = [(Shader(compile_file(str(CORPUS / f"{n}.pf"))), u) for n, u in LIGHTS]
    with ff.engine("fast"):
        surf.run(Region(128, 64), {}, lights, g)
        t0 = time.perf_counter()
        for _ in range(repeat):
            surf.run(Region(128, 64), {}, lights, g)
    return (time.perf_counter() - t0) / repeat * 1000


def run() -> dict:
    from . import bench_brick
    load_before = os.getloadavg()
    region = bench_brick.run()
    per_region_ms = region["ours_us"] / 1000
    mean_ms = region_mean_ms()
    small = [frame_once(640, 512, 1) for _ in range(3)]
    cmd = [command_once("640x512", 1) for _ in range(2)]
    big = frame_once(1280, 1024, 4)
    return {
        "scene": "scenes/simple_brick.py", "engine": "fast", "workers": os.cpu_count(),
        "bench_brick_region_ms": round(per_region_ms, 2),
        "bench_brick_region_mean_ms": round(mean_ms, 2),
        "640x512": {
            "regions": small[0]["regions"], "regions_shaded": small[0]["regions_shaded"],
            "frame_us_4_shading_nodes": small[0]["frame_us_4_shading_nodes"],
            "target_s": 3.0,
            "timings": {"wall_s": [s["timings"]["wall_s"] for s in small],
                        "command_s": [round(c, 3) for c in cmd],
                        "regions_x_bench_brick_s": round(small[0]["regions_shaded"]
                                                         * per_region_ms / 1000, 3),
                        "regions_x_bench_brick_mean_s": round(small[0]["regions_shaded"]
                                                              * mean_ms / 1000, 3),
                        "stages_s": min(small, key=lambda s: s["timings"]["wall_s"])
                        ["timings"]["stages_s"]}},
        "1280x1024x4": {
            "regions": big["regions"], "regions_shaded": big["regions_shaded"],
            "frame_us_4_shading_nodes": big["frame_us_4_shading_nodes"], "target_s": 20.0,
            "timings": {"wall_s": big["timings"]["wall_s"],
                        "regions_x_bench_brick_s": round(big["regions_shaded"]
                                                         * per_region_ms / 1000, 3),
                        "regions_x_bench_brick_mean_s": round(big["regions_shaded"]
                                                              * mean_ms / 1000, 3),
                        "stages_s": big["timings"]["stages_s"]}},
        "timings": {"load_average_before": [round(x, 2) for x in load_before],
                    "load_average_after": [round(x, 2) for x in os.getloadavg()]},
    }

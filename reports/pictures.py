"""The paper's pictures, rendered on the simulated machine: seed Figures 1, 4 and 5.

Each scene file of ``scenes/`` (a Python program using sim.gl, as ``pfman
render`` runs it) is rendered at the two sizes of seed 6.1 -- 1280x1024 and
640x512 with 4 samples per pixel, 160 regions of 128x64 samples each -- on a
machine with 4 shading nodes, with the math variant the scene lists
(``SCENES``).  The report lists, per frame, the image, the cycles per region
(min / median / max over the regions with a surface), the frame time and
frames per second with 4 and with 16 shading nodes (seed 6.1: 30 frames per
second is 825 us per region on 4 nodes, 3.3 ms on 16), and the composition
bytes per pixel beside the seed's 142 (seed 6.2).

``frame(key, width, height, samples, **overrides)`` renders a scene (module
variables of the scene file may be overridden, e.g. the Mandelbrot window)
once per process and keeps the ``sim.framebuffer.Frame``: Table 1
(``reports.table1``) and Figure 4 (``reports.mandelbrot_report``) take their
numbers from these frames.  Wall-clock seconds go under ``timings``.
"""
from __future__ import annotations

import runpy
import statistics
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENE_DIR = ROOT / "scenes"

#: The scenes: key -> file, caption, math variant and why, the shading
#: functions it shows and the seed's picture.  Every Figure 1 shader is
#: written for real time, so it runs mathlib's fast variants (seed 6.1.4:
#: "visually accurate"); the Mandelbrot shaders call no math function but sqrt,
#: whose variants are the same.
SCENES = {
    "brick_wall": {"file": "brick_wall.py", "figure": "Figures 1a and 5",
                   "caption": "two instances of realbrick.pf: fat red bricks and thin yellow "
                              "bricks (one function, different bound values)",
                   "variant": "fast", "functions": ["realbrick"]},
    "ripple_mirror": {"file": "ripple_mirror.py", "figure": "Figure 1b",
                      "caption": "ripplemirror.pf: a mirror with the ripples of two drops, "
                                 "reflecting a sphere map in texture memory",
                      "variant": "fast", "functions": ["ripplemirror"]},
    "wood_planks": {"file": "wood_planks.py", "figure": "Figure 1c",
                    "caption": "planks.pf: a floor of boards showing parts of one wood image",
                    "variant": "fast", "functions": ["planks"]},
    "bowling_pin": {"file": "bowling_pin.py", "figure": "Figure 1f",
                    "caption": "bowlingpin.pf: ten lathe-surface pins with a decal texture, "
                               "on a lane of planks.pf",
                    "variant": "fast", "functions": ["bowlingpin", "planks"]},
    "mandelbrot": {"file": "mandelbrot.py", "figure": "Figure 4",
                   "caption": "mandelbrot_float.pf (left) and mandelbrot_fixed.pf (right), "
                              "the same window: binary32 has run out of bits, fixed<32,29> "
                              "has not",
                   "variant": "exact", "functions": ["mandelbrot_float", "mandelbrot_fixed"]},
}
VARIANT_REASON = ("the Figure 1 shaders are real-time shaders, so they use mathlib's fast "
                  "variants (seed 6.1.4); the Mandelbrot shaders call only sqrt, whose two "
                  "variants are the same")
#: (width, height, samples per pixel): seed 6.1's two screens of 160 regions.
SIZES = [(1280, 1024, 1), (640, 512, 4)]
SHADING_NODES = (4, 16)
SHADING_NODES_RENDERED = 4
#: seed 6.1: 33 ms per frame at 30 Hz; 160 regions over 4 (16) nodes -> 825 us (3.3 ms)
TARGET_FPS = 30
SEED_REGION_BUDGET_US = {4: 825, 16: 3300}
SEED_BYTES_PER_PIXEL = 142

#: How frames are rendered (sim.gl.Context's executor/workers/region): the
#: defaults (a process pool of the CPU count, 128x64 regions) for the report;
#: tests set an InlineExecutor and small regions (cycles per region do not
#: depend on the region's size).
EXECUTOR = None
WORKERS = None
REGION = None

_FRAMES: dict = {}
_SECONDS: dict = {}


def frame_name(key: str, width: int, height: int, samples: int) -> str:
    return f"{key}_{width}x{height}" + (f"_{samples}x" if samples > 1 else "")


def frame(key: str, width: int, height: int, samples: int = 1, **overrides):
    """The ``Frame`` of scene ``key`` at this size (rendered once per process;
    ``overrides`` set module variables of the scene file first)."""
    memo = (key, width, height, samples, tuple(sorted(overrides.items())), REGION)
    if memo not in _FRAMES:
        import sim.gl as gl
        spec = SCENES[key]
        began = time.perf_counter()
        extra = {"region": REGION} if REGION else {}
        ctx = gl.Context(width, height, samples=samples, shading_nodes=SHADING_NODES_RENDERED,
                         variant=spec["variant"], workers=WORKERS, executor=EXECUTOR,
                         keep_samples=bool(overrides.pop("keep_samples", False)), **extra)
        try:
            runpy.run_path(str(SCENE_DIR / spec["file"]), init_globals=dict(overrides),
                           run_name="__pfman_render__")
            _FRAMES[memo] = gl.glFinish()
        finally:
            ctx.close()
        _SECONDS[memo] = time.perf_counter() - began
    return _FRAMES[memo]


def seconds(key: str, width: int, height: int, samples: int = 1, **overrides) -> float:
    """Wall-clock seconds ``frame`` took (a timing, not golden data)."""
    return _SECONDS[(key, width, height, samples, tuple(sorted(overrides.items())), REGION)]


def summary(f) -> dict:
    """A frame's numbers (module doc), JSON-ready."""
    shaded = [r for r in f.regions if r.shader_ids]
    cycles = [r.cycles for r in shaded]
    out = {"regions": len(f.regions), "regions_shaded": len(shaded),
           "cycles_per_region": {"min": min(cycles), "median": statistics.median(cycles),
                                 "max": max(cycles)} if cycles else None,
           "bytes_per_pixel": round(f.bandwidth["bytes_per_pixel"], 2),
           "bytes_per_sample": round(f.bandwidth["bytes_per_sample"], 2),
           "seed_bytes_per_pixel": SEED_BYTES_PER_PIXEL}
    for n in SHADING_NODES:
        us = f.frame_us_for(n)
        out[f"frame_us_{n}_nodes"] = round(us, 2)
        out[f"fps_{n}_nodes"] = round(1e6 / us, 2) if us else None
    return out


def report() -> dict:
    scenes, timings = [], {}
    for key, spec in SCENES.items():
        frames = []
        for w, h, n in SIZES:
            f = frame(key, w, h, n)
            name = frame_name(key, w, h, n)
            timings[name] = round(seconds(key, w, h, n), 2)
            frames.append({"width": w, "height": h, "samples": n, "image": f"{name}.png",
                           "instances": {str(k): v for k, v in sorted(f.instances.items())},
                           "lights": sorted(set(f.lights.values())), **summary(f)})
        scenes.append({"scene": key, "file": f"scenes/{spec['file']}", "figure": spec["figure"],
                       "caption": spec["caption"], "variant": spec["variant"],
                       "functions": spec["functions"], "frames": frames})
    return {"title": "The paper's pictures, rendered on the simulated machine",
            "shading_nodes_rendered": SHADING_NODES_RENDERED, "target_fps": TARGET_FPS,
            "seed_region_budget_us": {str(k): v for k, v in SEED_REGION_BUDGET_US.items()},
            "variant_reason": VARIANT_REASON, "scenes": scenes,
            "timings": {"render_s": timings}}


def markdown(data: dict) -> str:
    lines = [f"# {data['title']}", "",
             "Each scene file of `scenes/` rendered by `reports.pictures` (as `pfman render` "
             "runs it) at seed 6.1's two screens of 160 regions.  Frame time: the busiest "
             "shading node's total (node k shades regions k, k+S, ...); the seed's target is "
             f"{data['target_fps']} frames/s, i.e. {data['seed_region_budget_us']['4']} us per "
             f"region with 4 nodes and {data['seed_region_budget_us']['16']} us with 16.  "
             f"Math variant: {data['variant_reason']}.", "",
             "| scene | seed | size | us per region (min / median / max) | frame ms, 4 nodes "
             "| fps, 4 nodes | frame ms, 16 nodes | fps, 16 nodes | bytes/pixel (seed budget) |",
             "|---|---|---|---|---:|---:|---:|---:|---:|"]
    for sc in data["scenes"]:
        for fr in sc["frames"]:
            c = fr["cycles_per_region"]
            span = (f"{c['min'] / 100:.0f} / {c['median'] / 100:.0f} / {c['max'] / 100:.0f}"
                    if c else "-")
            size = f"{fr['width']}x{fr['height']}" + (f" x{fr['samples']}" if fr["samples"] > 1
                                                      else "")
            lines.append(f"| {sc['scene']} | {sc['figure']} | {size} | {span} | "
                         f"{fr['frame_us_4_nodes'] / 1000:.2f} | {fr['fps_4_nodes']:.1f} | "
                         f"{fr['frame_us_16_nodes'] / 1000:.2f} | {fr['fps_16_nodes']:.1f} | "
                         f"{fr['bytes_per_pixel']:.1f} ({fr['seed_bytes_per_pixel']}) |")
    lines += ["", "(us per region at the assumed 100 MHz clock: cycles / 100.)", ""]
    for sc in data["scenes"]:
        lines += [f"## {sc['scene']} ({sc['figure']})", "",
                  f"{sc['caption']}.  Scene file `{sc['file']}`, variant {sc['variant']}, "
                  f"lights: {', '.join(sc['frames'][0]['lights']) or 'none'}.", ""]
        for fr in sc["frames"]:
            lines.append(f"![{sc['scene']} at {fr['width']}x{fr['height']}, {fr['samples']} "
                         f"sample(s) per pixel]({fr['image']})")
        lines.append("")
    return "\n".join(lines)


def write(out_dir: Path, data: dict) -> None:
    """The frames' PNGs (the ones ``report`` rendered in this process)."""
    for sc in data["scenes"]:
        for fr in sc["frames"]:
            f = frame(sc["scene"], fr["width"], fr["height"], fr["samples"])
            f.save(Path(out_dir) / fr["image"])

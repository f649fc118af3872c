"""`pfman render SCENE.py -o out.png`: render a scene on the simulated PixelFlow machine.

    pfman render scenes/brick_wall.py -o wall.png [--size 640x512] [--samples 4]
                 [--shading-nodes 4] [--render-nodes 2] [--workers N]
                 [--engine fast|microcode] [--variant exact|fast] [--json summary.json]

A scene file is a short Python program using ``sim.gl`` on the current
context (``from sim.gl import *``): this command makes the context (size,
samples, nodes, workers), runs the file (``__name__`` is
``"__pfman_render__"``), calls ``glFinish()`` and saves the frame as PNG.
While regions shade it shows a progress bar (tqdm when installed, else a
plain counter on stderr), then prints the summary: regions, cycles per region
(min / median / max), frame time and fps for the shading nodes given,
composition bandwidth per pixel beside the seed's budget, and the wall-clock
seconds by stage (which depend on the computer running the simulation; the
cycles and the image do not).  ``--json`` also writes the summary, with the
wall-clock figures under "timings".

Exit codes: 0 rendered, 1 the scene raised (an API error, a shader error),
2 usage or I/O error.
"""
from __future__ import annotations

import json
import runpy
import sys
import time
import traceback

from .exit_status import EXIT_ERRORS, EXIT_OK, EXIT_USAGE


def parse_size(text: str) -> tuple:
    try:
        w, h = (int(x) for x in text.lower().split("x"))
    except ValueError:
        raise ValueError(f"--size expects WIDTHxHEIGHT (e.g. 640x512), got {text!r}") from None
    if w < 1 or h < 1:
        raise ValueError(f"--size needs a positive width and height, got {text!r}")
    return w, h


class _Progress:
    """tqdm if installed, else a counter line on stderr."""

    def __init__(self, quiet: bool):
        self.quiet, self.bar = quiet, None

    def __call__(self, done: int, total: int) -> None:
        if self.quiet:
            return
        if self.bar is None:
            try:
                from tqdm import tqdm
                self.bar = tqdm(total=total, desc="shading regions", unit="region",
                                file=sys.stderr)
            except ImportError:
                self.bar = False
        if self.bar:
            self.bar.update(done - self.bar.n)
        else:
            print(f"\rshading regions: {done}/{total}", end="" if done < total else "\n",
                  file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.bar:
            self.bar.close()


def summary_lines(frame, args) -> list:
    s = frame.summary()
    c = s["cycles_per_region"]
    bw = frame.bandwidth
    lines = [
        f"image: {s['size'][0]}x{s['size'][1]}, {args.samples} sample(s) per pixel -> {args.out}",
        f"regions: {s['regions']} ({s['regions_shaded']} with surfaces), "
        f"{args.render_nodes} rendering node(s), {args.shading_nodes} shading node(s)",
        f"cycles per region: min {c['min']}, median {c['median']:g}, max {c['max']}",
        f"frame time: {frame.frame_us:.1f} us on the busiest of {args.shading_nodes} shading "
        f"node(s) -> {frame.fps:.1f} frames/s",
        f"bandwidth: {bw['bytes_per_pixel']:.1f} bytes/pixel ({bw['bytes_per_sample']:.1f} per "
        f"sample; budget at 30 Hz for this size {bw['budget_bytes_per_sample_at_30hz']:.0f} per "
        f"sample, the seed's {bw['seed_budget']['bytes_per_pixel']} at 1280x1024)",
    ]
    for name, d in bw["per_instance"].items():
        lines.append(f"  {name}: {d['map_bytes']} bytes/sample x {d['samples']} samples")
    t = frame.timings
    lines.append("wall clock (this computer): " + ", ".join(
        f"{k[:-2]} {v:.2f} s" for k, v in t.items() if k.endswith("_s")))
    return lines


def run_render(args) -> int:
    try:
        size = parse_size(args.size)
    except ValueError as e:
        print(f"pfman render: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    try:
        with open(args.scene, encoding="utf-8"):
            pass
    except OSError as e:
        print(f"pfman render: error: cannot read '{args.scene}': {e.strerror or e}",
              file=sys.stderr)
        return EXIT_USAGE
    import sim.gl as gl
    began = time.perf_counter()
    progress = _Progress(args.quiet)
    try:
        ctx = gl.Context(size[0], size[1], samples=args.samples, render_nodes=args.render_nodes,
                         shading_nodes=args.shading_nodes, engine=args.engine,
                         variant=args.variant, workers=args.workers, progress=progress,
                         executor=gl.InlineExecutor() if args.workers == 0 else None)
    except gl.GLError as e:
        print(f"pfman render: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    try:
        runpy.run_path(args.scene, run_name="__pfman_render__")
        frame = gl.glFinish()
    except Exception as e:              # noqa: BLE001 - the scene's error, reported
        progress.close()
        where = traceback.extract_tb(e.__traceback__)
        scene_frames = [f for f in where if f.filename == args.scene]
        at = f"{args.scene}:{scene_frames[-1].lineno}: " if scene_frames else ""
        print(f"pfman render: {at}error: {type(e).__name__}: {e}", file=sys.stderr)
        ctx.close()
        return EXIT_ERRORS
    progress.close()
    ctx.close()
    try:
        frame.save(args.out)
    except OSError as e:
        print(f"pfman render: error: cannot write '{args.out}': {e.strerror or e}",
              file=sys.stderr)
        return EXIT_USAGE
    frame.timings["command_s"] = time.perf_counter() - began
    for line in summary_lines(frame, args):
        print(line)
    if args.json:
        data = frame.summary()
        data["timings"] = frame.timings
        data["regions_detail"] = [r.__dict__ for r in frame.regions]
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(data, f, indent=2, default=str)
    return EXIT_OK


def add_render_command(subparsers) -> None:
    p = subparsers.add_parser("render", help="render a sim.gl scene file to a PNG")
    p.add_argument("scene", metavar="SCENE.py", help="a Python program using sim.gl")
    p.add_argument("-o", "--out", required=True, metavar="OUT.png", help="the PNG to write")
    p.add_argument("--size", default="640x512", help="WIDTHxHEIGHT in pixels (640x512)")
    p.add_argument("--samples", type=int, default=1, choices=(1, 4, 16),
                   help="image samples per pixel (1)")
    p.add_argument("--shading-nodes", type=int, default=4,
                   help="shading nodes (4, the seed's example system of section 6.1)")
    p.add_argument("--render-nodes", type=int, default=1, help="rendering nodes (1)")
    p.add_argument("--workers", type=int, default=None,
                   help="processes shading regions (default: the CPU count; 0: this process)")
    p.add_argument("--engine", default="fast", choices=("fast", "microcode"))
    p.add_argument("--variant", default="exact", choices=("exact", "fast"),
                   help="mathlib variant for every shader (exact)")
    p.add_argument("--json", default=None, metavar="FILE", help="also write the summary as JSON")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(handler=run_render)

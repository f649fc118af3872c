"""glFinish: the frame through rendering nodes, composition, shading nodes and
the frame buffer; and the executors it runs on.

``render(ctx) -> Frame``:

1. the frame's plan (seed 6.2.2: what travels once per frame over the
   geometry network): each instance drawn (shader source, uniform and bound
   varying values, transfer map), the lights enabled at glFinish in ID order,
   texture memory, and the pre-shade (``preshade_for``) of the projection and
   viewport of the last primitive drawn -- one per frame, as the shading nodes
   rebuild P from depth with one inverse projection: draw a frame with one
   projection for the surface positions to be right;
2. the triangles binned to the regions they touch (the host's share of the
   rendering nodes' work; the per-vertex set-up was done at glEnd);
3. region by region, in index order, a task (``region_task``) for the
   executor: every rendering node's transfer of the region (sim.rendering_node),
   their merge (sim.compose) and the shading (sim.shading_node) -- the
   simulation of the three stages for one region runs in one worker, so all of
   it runs in parallel; at most ``2 x workers + 2`` regions are in flight;
4. the results go into the frame buffer (sim.framebuffer) as they arrive.

``Frame.timings`` adds up, over the regions, the wall-clock seconds of each
stage of the simulation (raster = binning + rasterisation and interpolation,
composition, shading, transport = pickling and the executor's round trip,
frame buffer) and the frame's ``wall_s``; with several workers the stage
sums exceed the wall time.

Executors (``executor=`` of ``sim.gl.Context``): ``None`` -- a process pool the
context starts on first use (``workers`` processes, default the CPU count)
and keeps for later frames; any ``concurrent.futures.Executor``; a
``dask.distributed.Client`` (its ``get_executor()``); or ``InlineExecutor()``
(this process, no pool).  The frame's plan is pickled once and unpickled once
per worker (kept by digest).  The image and every cycle count do not depend
on the executor or its number of workers.
"""
from __future__ import annotations

import concurrent.futures as cf
import hashlib
import os
import pickle
import time
from fractions import Fraction

import numpy as np

from ..compose import ID_BYTES, SEED_BUDGET, budget_bytes_per_sample, compose
from ..framebuffer import Frame, FrameBuffer, RegionRecord
from ..raster import Triangles, region_samples
from ..rendering_node import Geometry, RenderSetup, bin_geometry, render_region
from ..shading_node import FramePlan, InstanceSpec, LightSpec, PreShade, RegionJob, \
    shade_region
from . import hostmath as hm
from .constants import DEPTH_FUNC_NAMES, GL_DEPTH_TEST
from .errors import GLError


class InlineExecutor(cf.Executor):
    """Runs every task at once in the calling process (no pool)."""

    def submit(self, fn, /, *args, **kwargs):
        f = cf.Future()
        try:
            f.set_result(fn(*args, **kwargs))
        except BaseException as e:       # noqa: BLE001 - handed to the caller via the future
            f.set_exception(e)
        return f


def as_executor(executor):
    """A concurrent.futures executor from what Context accepted."""
    if executor is None or isinstance(executor, cf.Executor):
        return executor
    if hasattr(executor, "get_executor"):            # a dask.distributed Client
        return executor.get_executor()
    raise TypeError(f"executor must be a concurrent.futures.Executor or a dask.distributed "
                    f"Client, got {type(executor).__name__}")


# ---------------------------------------------------------------- worker side

_PLANS: dict = {}


def region_task(setup: RenderSetup, plan: FramePlan, index: int, geometry: Geometry) -> tuple:
    """One region through the machine: every rendering node's transfer
    (sim.rendering_node), their composition (sim.compose), one shading node
    (sim.shading_node).  Returns (RegionResult, ids per lane, seconds by stage)."""
    t0 = time.perf_counter()
    transfers = render_region(geometry, setup, index)
    t1 = time.perf_counter()
    region = compose(transfers, setup.layouts,
                     region_samples(setup.grid, index, setup.rw, setup.rh))
    t2 = time.perf_counter()
    job = RegionJob(index, region.ids, region.z, region.maps, region.bytes)
    result = shade_region(plan, job)
    t3 = time.perf_counter()
    result.samples = {s: len(lanes) for s, (lanes, _) in region.maps.items()}
    return result, region.ids, {"raster_s": t1 - t0, "composition_s": t2 - t1,
                                "shading_s": t3 - t2}


def _region_blob(digest: str, plan_blob: bytes, task_blob: bytes) -> tuple:
    """Worker entry: unpickle (the frame's plan once per worker, by digest),
    run ``region_task``, pickle the result; returns (bytes, seconds)."""
    t0 = time.perf_counter()
    plans = _PLANS.get(digest)
    if plans is None:
        plans = pickle.loads(plan_blob)
        if len(_PLANS) > 4:
            _PLANS.clear()
        _PLANS[digest] = plans
    index, geometry = pickle.loads(task_blob)
    t1 = time.perf_counter()
    result, ids, stages = region_task(*plans, index, geometry)
    t2 = time.perf_counter()
    result.colors = result.colors.astype(np.float32)   # binary32 values: exact
    out = pickle.dumps((result, ids, stages), protocol=pickle.HIGHEST_PROTOCOL)
    return out, (t1 - t0) + (time.perf_counter() - t2)


# ---------------------------------------------------------------- the plan

def preshade_for(projection, viewport) -> PreShade:
    """The pre-shade of ``projection`` and ``viewport`` (sim.shading_node.PreShade):
    window (X, Y, Z) -> NDC (2 (X - vx) / vw - 1, 2 (Y - vy) / vh - 1, 2 Z - 1)
    -> eye through the exact inverse projection; the eye point E is the exact
    null vector of the projection's x, y and w rows (perspective: the origin;
    orthographic: a direction, I = the unit view direction)."""
    inv = hm.inverse_exact(projection)
    if inv is None:
        raise GLError("glFinish", "GL_PROJECTION", "the projection matrix is singular: no "
                      "surface positions can be rebuilt from depth")
    vx, vy, vw, vh = (Fraction(v) for v in viewport)
    sx, sy = 2 / vw, 2 / vh
    ox, oy = -2 * vx / vw - 1, -2 * vy / vh - 1
    A = tuple(inv[i][0] * sx for i in range(4))
    B = tuple(inv[i][1] * sy for i in range(4))
    C = tuple(inv[i][2] * 2 for i in range(4))
    D = tuple(inv[i][0] * ox + inv[i][1] * oy - inv[i][2] + inv[i][3] for i in range(4))
    w_constant = A[3] == 0 and B[3] == 0 and C[3] == 0 and D[3] == 1
    m = [[Fraction(projection[4 * r + c]) for c in range(4)] for r in (0, 1, 3)]

    def det3(cols):
        a = [[m[r][c] for c in cols] for r in range(3)]
        return (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
                - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
                + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))

    e = [(-1) ** j * det3([c for c in range(4) if c != j]) for j in range(4)]
    if e[3] != 0:
        pt = tuple(x / e[3] for x in e[:3])
        eye = "origin" if all(x == 0 for x in pt) else ("point", tuple(float(x) for x in pt))
    else:
        near = [sum(inv[i][k] * v for k, v in enumerate((0, 0, -1, 1))) for i in range(4)]
        far = [sum(inv[i][k] * v for k, v in enumerate((0, 0, 1, 1))) for i in range(4)]
        view = [far[i] / far[3] - near[i] / near[3] for i in range(3)]
        d = [float(x) for x in e[:3]]
        if sum(float(v) * x for v, x in zip(view, d)) < 0:
            d = [-x for x in d]
        n = hm.sqrt(sum(x * x for x in d))
        eye = ("direction", tuple(-x / n for x in d))
    f = float
    return PreShade(tuple(map(f, A)), tuple(map(f, B)), tuple(np.float32(f(c)).item() for c in C),
                    tuple(map(f, D)), w_constant, eye)


def frame_plan(ctx, shader_ids) -> FramePlan:
    ctx.check_light_colours(shader_ids)
    instances = {}
    names = set()
    for sid in shader_ids:
        inst = ctx.instances[sid]
        uniforms = ctx.uniform_values(inst)
        names |= {v for v in uniforms.values() if isinstance(v, str)}
        instances[sid] = InstanceSpec(sid, inst.name, inst.function.source, ctx.variant,
                                      uniforms, ctx.bound_varying(inst), inst.layout)
    lights = [LightSpec(lt.light_id, lt.name, lt.function.source, dict(lt.uniforms), ctx.variant)
              for lid, lt in sorted(ctx.lights.items()) if lt.enabled]
    textures = {str(k): img for k, (img, _) in ctx.texture_objects.items() if str(k) in names}
    view = ctx.last_view or (ctx.projection, ctx.viewport)
    return FramePlan(instances, lights, preshade_for(*view), ctx.grid, ctx.region_w,
                     ctx.region_h, textures, ctx.engine)


def geometry(ctx) -> Geometry:
    batches = ctx.batches
    if not batches:
        return Geometry.empty()
    tris = Triangles.concat([b["tris"] for b in batches])
    shader = np.concatenate([np.full(len(b["tris"]), b["shader"], dtype=np.int64)
                             for b in batches])
    node = np.concatenate([b["node"] for b in batches])
    local = np.zeros(len(shader), dtype=np.int64)
    params: dict = {}
    counts: dict = {}
    start = 0
    for b in batches:
        sid, m = b["shader"], len(b["tris"])
        local[start:start + m] = counts.get(sid, 0) + np.arange(m)
        counts[sid] = counts.get(sid, 0) + m
        for name, arr in b["params"].items():
            params.setdefault(sid, {}).setdefault(name, []).append(arr)
        params.setdefault(sid, {})
        start += m
    params = {sid: {n: np.concatenate(v) for n, v in d.items()} for sid, d in params.items()}
    return Geometry(tris, shader, local, node, params)


# ---------------------------------------------------------------- the frame

def render(ctx) -> Frame:
    t_start = time.perf_counter()
    timings = {"raster_s": 0.0, "composition_s": 0.0, "transport_s": 0.0, "shading_s": 0.0,
               "frame_buffer_s": 0.0, "plan_s": 0.0}
    if DEPTH_FUNC_NAMES.get(ctx.depth_func) in ("EQUAL", "NOTEQUAL"):
        raise GLError("glFinish", DEPTH_FUNC_NAMES[ctx.depth_func],
                      "has no closest-first composition; use GL_LESS, GL_LEQUAL, GL_GREATER, "
                      "GL_GEQUAL, GL_ALWAYS or GL_NEVER")
    depth_func = DEPTH_FUNC_NAMES[ctx.depth_func] if ctx.enabled(GL_DEPTH_TEST) else "ALWAYS"
    geo = geometry(ctx)
    shader_ids = sorted({int(s) for s in geo.shader})
    plan = frame_plan(ctx, shader_ids)
    layouts = {sid: ctx.instances[sid].layout for sid in shader_ids}
    grid = ctx.grid
    setup = RenderSetup(layouts, grid, ctx.render_nodes, depth_func, ctx.clear_depth,
                        ctx.region_w, ctx.region_h)
    t = time.perf_counter()
    bins = bin_geometry(geo, setup)
    t_bin = time.perf_counter()
    plan_blob = pickle.dumps((setup, plan), protocol=pickle.HIGHEST_PROTOCOL)
    digest = hashlib.sha256(plan_blob).hexdigest()
    timings["raster_s"] += t_bin - t
    timings["transport_s"] += time.perf_counter() - t_bin
    timings["plan_s"] = t - t_start
    executor = ctx.shading_executor()
    window = 2 * ctx.workers + 2
    nx, ny = grid.region_counts(ctx.region_w, ctx.region_h)
    total = nx * ny
    fb = FrameBuffer(grid, ctx.clear_color, ctx.region_w, ctx.region_h, ctx.keep_samples)
    records, pending = {}, {}
    per_instance = {sid: 0 for sid in shader_ids}
    done = 0
    empty = np.zeros(0, dtype=np.int64)

    def collect(futures):
        nonlocal done
        for fut in futures:
            index = pending.pop(fut)
            t0 = time.perf_counter()
            blob, worker_s = fut.result()
            res, ids, stages = pickle.loads(blob)
            timings["transport_s"] += time.perf_counter() - t0 + worker_s
            for k, v in stages.items():
                timings[k] += v
            t0 = time.perf_counter()
            fb.add(res, ids)
            for sid, n in res.samples.items():
                per_instance[sid] += n
            parts: dict = {}
            for kind, _, c in res.parts:
                parts[kind] = parts.get(kind, 0) + c
            records[index] = RegionRecord(
                index, index % ctx.shading_nodes, res.cycles, res.us,
                [plan.instances[s].name for s in res.instances],
                [lt.name for lt in plan.lights if lt.light_id in res.lights],
                res.transfer_bytes, parts, res.cycles_unshared, res.unshared_lights,
                res.bytes_free if res.instances else None, list(res.instances))
            timings["frame_buffer_s"] += time.perf_counter() - t0
            done += 1
            if ctx.progress is not None:
                ctx.progress(done, total)

    for index in range(total):
        t0 = time.perf_counter()
        task_blob = pickle.dumps((index, geo.subset(bins.get(index, empty))),
                                 protocol=pickle.HIGHEST_PROTOCOL)
        timings["transport_s"] += time.perf_counter() - t0
        pending[executor.submit(_region_blob, digest, plan_blob, task_blob)] = index
        if len(pending) >= window:
            finished, _ = cf.wait(list(pending), return_when=cf.FIRST_COMPLETED)
            collect(finished)
    while pending:
        finished, _ = cf.wait(list(pending), return_when=cf.FIRST_COMPLETED)
        collect(finished)
    t0 = time.perf_counter()
    image = fb.image()
    timings["frame_buffer_s"] += time.perf_counter() - t0
    regions = [records[i] for i in range(total)]
    samples = grid.columns * grid.rows
    total_bytes = sum(r.transfer_bytes for r in regions)
    bandwidth = {
        "bytes_per_sample": total_bytes / samples,
        "bytes_per_pixel": total_bytes / (grid.width * grid.height),
        "total_bytes": total_bytes,
        "per_instance": {plan.instances[s].name + f" (ID {s})": {
            "map_bytes": layouts[s].bytes, "samples": per_instance[s],
            "bytes": layouts[s].bytes * per_instance[s]} for s in shader_ids},
        "nothing_drawn": {"samples": int(samples - sum(per_instance.values())),
                          "bytes": ID_BYTES * int(samples - sum(per_instance.values()))},
        "budget_bytes_per_sample_at_30hz": budget_bytes_per_sample(samples),
        "seed_budget": SEED_BUDGET,
        "bound_bytes_per_frame": sum(_bound_bytes(ctx, s) for s in shader_ids),
    }
    timings["wall_s"] = time.perf_counter() - t_start
    return Frame(image, regions, ctx.shading_nodes, bandwidth, timings,
                 {s: plan.instances[s].name for s in shader_ids},
                 {lt.light_id: lt.name for lt in plan.lights}, fb.samples())


def _bound_bytes(ctx, sid) -> int:
    """Bytes of an instance's bound values (geometry network, once per frame):
    binary32 or the fixed format's bytes per element; strings as UTF-8."""
    from pfman import codegen
    inst = ctx.instances[sid]
    n = 0
    for name in inst.bound:
        p = inst.function.params[name]
        if p.is_string:
            n += len(str(inst.bound[name]).encode())
        else:
            n += codegen.count(p.value.type) * codegen.elem_fmt(p.value.type).nbytes
    return n


def default_workers() -> int:
    return os.cpu_count() or 1

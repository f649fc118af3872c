"""Table 1: bytes free and time per 128x64 region, from rendered frames, beside the paper's.

Every number of the main table comes from the frames of ``reports.pictures``
(scenes/*.py rendered on the simulated machine at 1280x1024 and at 640x512
with 4 samples; 4 shading nodes rendered, 16 computed from the same regions):

* ``full_region_us`` -- what seed Table 1 measured: one 128x64 region of the
  shader, its lights and the machine's own parts (pre-shade, select flags,
  bound loads) -- the cycles of a region in which this instance is the only
  surface (cycles do not depend on how many of its samples it covers: every
  PE runs every instruction);
* ``median_us`` / ``max_us`` over the regions the instance covers at all (a
  region with several surfaces costs all of them);
* ``bytes_free`` -- pixel memory left in such a region, as the shading node
  laid it out (``sim.shading_node``: the instance's fixed area -- its transfer
  map, the globals, the light communication slots -- and working area, the
  lights' slots and working areas above its high-water marks, and the
  machine's own 17 bytes: P, the shader ID, the compare constant and the
  select flag);
* frame time and frames per second with 4 and 16 shading nodes at both sizes
  (``Frame.frame_us_for``) against the seed's 30 Hz (825 us per region on 4
  nodes, 3.3 ms on 16), and the composition bytes per pixel against its 142.

Targets (issue 14): each of brick, ripple reflection, planks and bowling pin
within 1.5x of the paper's time either way and within 30 bytes free of the
paper's; ``WHY`` says per row what makes ours differ, next to the row's
breakdown (cycles by part, memory by area) computed here.

The appendix runs every corpus surface on the sample region with the standard
lights (``pfman.runtime.region_cost``, ``STANDARD_LIGHTS``; Table 4's cycles
come from the same call): ``measure``.
"""
from __future__ import annotations

import statistics
from pathlib import Path

from fixedfloat.costs import CLOCK_HZ, cycles_to_us

from . import pictures
from .paper import TABLE1

CORPUS = Path(__file__).resolve().parents[1] / "pfman" / "corpus"
#: Lights of the appendix: the reports' standard set (pfman.runtime.STANDARD_LIGHTS).
from pfman.runtime import STANDARD_LIGHTS as LIGHTS  # noqa: E402

#: paper row -> (scene of reports.pictures, shading function measured there)
ROWS = {"brick": ("brick_wall", "realbrick"),
        "ripple reflection": ("ripple_mirror", "ripplemirror"),
        "planks": ("wood_planks", "planks"),
        "bowling pin": ("bowling_pin", "bowlingpin")}
#: rows of ours the paper's table does not have (seed Figure 4's two shaders)
EXTRA_ROWS = {"mandelbrot_float": ("mandelbrot", "mandelbrot_float"),
              "mandelbrot_fixed": ("mandelbrot", "mandelbrot_fixed")}
TIME_FACTOR = 1.5           # target: within 1.5x of the paper's time either way
BYTES_MARGIN = 30           # target: within 30 bytes free of the paper's
NOT_OURS = ("the UNC nanoManipulator project's surface-visualisation shaders (seed 6.1): "
            "not published, so there is nothing to rebuild")

#: What the shader is, and what makes its numbers differ from the paper's
#: (a sentence per measure; the numbers they discuss are computed in the row).
WHY = {
    "brick": {
        "shader": "realbrick.pf: seed Figure 3's brick with section 3's additions (bumped "
                  "mortar, grains, swirls, brick-to-brick colour: three float noise calls and "
                  "four normalize), its normal faced forward as in the simple brick, diffuse "
                  "only, brick coordinates in 16-bit fixed point; the two Figure 5 instances",
        "time": "ours is a reconstruction of Figure 1a's brick from its description (Table 1's "
                "brick: 'the first four shaders appear in Figure 1'); its noise is float "
                "(pfman has no fixed-point noise call; seed Table 2's 16-bit noise costs about "
                "a quarter of the float one), and our binary32 multiply costs more than the "
                "paper's (reports/table2.md: gradual underflow)",
        "bytes": "ours leaves more: our allocator needs less working memory than the paper's "
                 "compiler did (seed Table 4: its fancy brick allocated 101 bytes; realbrick's "
                 "working area is on the memory line below)",
    },
    "ripple reflection": {
        "shader": "ripplemirror.pf: the waves of two drops (a fast cos, a sqrt and a divide "
                  "each) tilt the normal, the eye ray is reflected and looked up in a sphere "
                  "map in texture memory, the lights add glints",
        "time": "ours is a reconstruction from one sentence (seed 6.1.4) and the picture: the "
                "paper's may have had more waves, fewer normalize or another reflection lookup",
        "bytes": "ours keeps I, dPdu and dPdv in its fixed area (36 bytes) for the reflection "
                 "and the tilted normal",
    },
    "planks": {
        "shader": "planks.pf: boards with staggered ends, each a part of one wood image in "
                  "texture memory, gaps, diffuse and a Blinn highlight (exponent by squaring)",
        "time": "a textured board with one highlight: mostly normalize and dot products, as a "
                "1998 real-time shader would be",
        "bytes": "ours leaves fewer: every value is binary32 and the globals (P, N, s, t, Ci, "
                 "Oi) and the light slots (L, Cl) sit in its fixed area at 12 bytes per colour "
                 "or vector; the paper's 105 suggests a leaner map (e.g. colours in 8-bit fixed "
                 "point: seed 3.1 cites 8 to 16 bits as enough for colours)",
    },
    "bowling pin": {
        "shader": "bowlingpin.pf: a decal (a colour image and its mask in texture memory) on a "
                  "white lathe surface, diffuse and a Blinn highlight (exponent by squaring)",
        "time": "ours is a little slower: our binary32 multiply and add cost more than the "
                "paper's (reports/table2.md: gradual underflow; flush-to-zero would be "
                "closer), and a shader of this kind is mostly normalize and dot products",
        "bytes": "the same fixed area as planks (binary32 globals and light slots), so a few "
                 "bytes fewer than the paper's",
    },
}


def _full_region(f, sid: int):
    """(cycles, bytes free, parts) of the regions where ``sid`` is the only surface
    (they are all the same; None if there is no such region)."""
    alone = [r for r in f.regions if r.shader_ids == [sid]]
    if not alone:
        return None
    cyc = {r.cycles for r in alone}
    free = {r.bytes_free for r in alone}
    if len(cyc) != 1 or len(free) != 1:
        raise AssertionError(f"regions of shader ID {sid} alone differ: cycles {sorted(cyc)}, "
                             f"bytes free {sorted(free)}")
    return cyc.pop(), free.pop(), dict(alone[0].parts)


def instance_numbers(f, sid: int) -> dict:
    """An instance's Table 1 numbers in one frame (module doc)."""
    full = _full_region(f, sid)
    covered = [r.cycles for r in f.regions if sid in r.shader_ids]
    per = {k: v for k, v in f.bandwidth["per_instance"].items() if k.endswith(f"(ID {sid})")}
    (inst,) = per.values()
    return {"full_region_cycles": full[0] if full else None,
            "full_region_us": round(cycles_to_us(full[0], CLOCK_HZ), 2) if full else None,
            "bytes_free": full[1] if full else None,
            "parts": full[2] if full else None,
            "regions_covered": len(covered), "regions_alone": sum(
                1 for r in f.regions if r.shader_ids == [sid]),
            "median_us": round(cycles_to_us(statistics.median(covered), CLOCK_HZ), 2)
            if covered else None,
            "max_us": round(cycles_to_us(max(covered), CLOCK_HZ), 2) if covered else None,
            "map_bytes": inst["map_bytes"]}


def memory_areas(function: str) -> dict:
    """The surface's own memory, by area: fixed-area slots (name -> bytes) and
    the working area of its allocation."""
    from pfman import compile_file
    a = compile_file(str(CORPUS / f"{function}.pf")).allocation
    return {"fixed": {n: nb for n, _, _, nb in a.fixed}, "fixed_bytes": a.fixed_bytes,
            "working_bytes": a.peak}


def row(paper_name: str | None, key: str, function: str) -> dict:
    spec = pictures.SCENES[key]
    out = {"paper_shader": paper_name, "shader": function, "scene": key,
           "variant": spec["variant"], "frames": []}
    for w, h, n in pictures.SIZES:
        f = pictures.frame(key, w, h, n)
        sids = sorted(s for s, name in f.instances.items() if name == function)
        numbers = [instance_numbers(f, s) for s in sids]
        fr = {"width": w, "height": h, "samples": n, "instances": sids,
              "lights": sorted(set(f.lights.values())), **pictures.summary(f)}
        fr["per_instance"] = {str(s): nb for s, nb in zip(sids, numbers)}
        out["frames"].append(fr)
    # the instance numbers of the first size that has a region of the shader alone
    first = next((nb for fr in out["frames"] for nb in fr["per_instance"].values()
                  if nb["full_region_us"] is not None), None)
    for k in ("full_region_us", "bytes_free", "median_us", "max_us", "map_bytes", "parts"):
        out[k] = first[k] if first else None
    out["lights"] = out["frames"][0]["lights"]
    out["memory"] = memory_areas(function)
    if paper_name in TABLE1:
        pfree, pus = TABLE1[paper_name]
        out["paper_bytes_free"], out["paper_us"] = pfree, pus
        if out["full_region_us"] is not None:
            ratio = out["full_region_us"] / pus
            out["ratio"] = round(ratio, 3)
            out["time_target_met"] = 1 / TIME_FACTOR <= ratio <= TIME_FACTOR
            out["bytes_difference"] = out["bytes_free"] - pfree
            out["bytes_target_met"] = abs(out["bytes_free"] - pfree) <= BYTES_MARGIN
        out["why"] = WHY.get(paper_name)
    return out


def measure(name: str, lights=LIGHTS) -> dict:
    """Appendix row: compile a corpus surface, run one sample region, count
    bytes and cycles (exact math, and with the fast variants as ``us_fast``).
    Textures: region_cost's sample image."""
    from pfman import compile_file
    from pfman.runtime import Shader, region_cost
    compiled = compile_file(str(CORPUS / f"{name}.pf"))
    surf = Shader(compiled)
    ls = [(Shader(compile_file(str(CORPUS / f"{n}.pf"))), u) for n, u in lights]
    cycles, us = region_cost(surf, {}, ls)
    fast_cycles, fast_us = region_cost(Shader(compiled, variant="fast"), {}, ls)
    alloc = surf.allocation
    peak = alloc.used_bytes
    for k, part in surf.ir.streams():
        if k == "illum" and ls:
            hw = surf.high_water(part)
            fixed = {n for n, *_ in alloc.fixed}
            comm = sum(12 for g in ("L", "Cl", "P") if g not in fixed)
            peak = max(peak, hw + comm + max(lt.allocation.peak for lt, _ in ls))
    return {"shader": name, "bytes_free": alloc.memory_bytes - peak,
            "surface_bytes_free": alloc.bytes_free, "cycles": cycles,
            "us": round(us, 2), "us_fast": round(fast_us, 2),
            "lights": [n for n, _ in lights]}


def _surfaces() -> list:
    out = []
    for p in sorted(CORPUS.glob("*.pf")):
        if any(line.startswith("surface ") for line in p.read_text().splitlines()):
            out.append(p.stem)
    return out


def report() -> dict:
    rows = [row(p, *ROWS[p]) for p in ROWS]
    rows += [{"paper_shader": p, "shader": None, "paper_bytes_free": free, "paper_us": us,
              "why": {"shader": NOT_OURS}}
             for p, (free, us) in TABLE1.items() if p not in ROWS]
    rows += [row(None, *v) for v in EXTRA_ROWS.values()]
    return {"title": "Table 1: memory and performance per 128x64 region, from the frames",
            "clock_hz": CLOCK_HZ, "sizes": [list(s) for s in pictures.SIZES],
            "variant_reason": pictures.VARIANT_REASON, "time_factor": TIME_FACTOR,
            "bytes_margin": BYTES_MARGIN,
            "seed_region_budget_us": {str(k): v for k, v in
                                      pictures.SEED_REGION_BUDGET_US.items()},
            "seed_bytes_per_pixel": pictures.SEED_BYTES_PER_PIXEL,
            "rows": rows,
            "corpus": {"lights": [n for n, _ in LIGHTS],
                       "rows": [measure(n) for n in _surfaces()]}}


def _f(v, fmt="{}"):
    return "-" if v is None else fmt.format(v)


def _size(fr) -> str:
    return f"{fr['width']}x{fr['height']}" + (f" x{fr['samples']}" if fr["samples"] > 1 else "")


def markdown(data: dict) -> str:
    lines = [f"# {data['title']}", "",
             f"Clock {data['clock_hz'] / 1e6:g} MHz (assumed: the paper gives none).  Ours: "
             "the frames of `reports/pictures.md` (scenes/*.py on the simulated machine); "
             "'us' is one full 128x64 region of the shader alone with its lights and the "
             "machine's own parts, as the seed's table measured; median / max are over every "
             "region the shader covers (a region with other surfaces costs them too).  Bytes "
             "free: the pixel memory the shading node leaves in such a region, after the "
             "transfer map, globals, light slots, working areas and the machine's own 17 "
             f"bytes.  Math variant: {data['variant_reason']}.  Targets: time within "
             f"{data['time_factor']}x of the paper's either way, bytes free within "
             f"{data['bytes_margin']}.", "",
             "| paper shader | ours | paper us | ours us | ratio | paper bytes free "
             "| ours bytes free | median / max us | lights | variant | targets |",
             "|---|---|---:|---:|---:|---:|---:|---|---|---|---|"]
    for r in data["rows"]:
        if r["shader"] is None:
            lines.append(f"| {r['paper_shader']} | - | {r['paper_us']:.2f} | - | - | "
                         f"{r['paper_bytes_free']} | - | - | - | - | no shader of ours |")
            continue
        met = "-"
        if r.get("ratio") is not None:
            met = ("time " + ("met" if r["time_target_met"] else "missed") + ", bytes "
                   + ("met" if r["bytes_target_met"] else "missed"))
        lines.append(
            f"| {_f(r['paper_shader'])} | {r['shader']} | {_f(r.get('paper_us'), '{:.2f}')} | "
            f"{_f(r['full_region_us'], '{:.2f}')} | {_f(r.get('ratio'), '{:.2f}')} | "
            f"{_f(r.get('paper_bytes_free'))} | {_f(r['bytes_free'])} | "
            f"{_f(r['median_us'], '{:.0f}')} / {_f(r['max_us'], '{:.0f}')} | "
            f"{', '.join(r['lights']) or 'none'} | {r['variant']} | {met} |")
    lines += ["", "## Frame time, frames per second and bandwidth", "",
              f"Seed 6.1: 30 frames/s is {data['seed_region_budget_us']['4']} us per region on "
              f"4 shading nodes, {data['seed_region_budget_us']['16']} us on 16; seed 6.2: "
              f"{data['seed_bytes_per_pixel']} bytes per pixel at 1280x1024 and 30 Hz.", "",
              "| scene | size | frame ms (4 nodes) | fps (4) | frame ms (16 nodes) | fps (16) "
              "| 30 Hz on 4 / 16 nodes | bytes/pixel (budget 142) |",
              "|---|---|---:|---:|---:|---:|---|---:|"]
    seen = set()
    for r in data["rows"]:
        if r["shader"] is None or r["scene"] in seen:
            continue
        seen.add(r["scene"])
        for fr in r["frames"]:
            hz = " / ".join("yes" if fr[f"fps_{n}_nodes"] >= 30 else "no" for n in (4, 16))
            lines.append(f"| {r['scene']} | {_size(fr)} | {fr['frame_us_4_nodes'] / 1000:.2f} | "
                         f"{fr['fps_4_nodes']:.1f} | {fr['frame_us_16_nodes'] / 1000:.2f} | "
                         f"{fr['fps_16_nodes']:.1f} | {hz} | {fr['bytes_per_pixel']:.1f} |")
    lines += ["", "## Per row: what the shader is and what makes ours differ", ""]
    for r in data["rows"]:
        why = r.get("why") or {}
        if not why:
            continue
        lines.append(f"### {r['paper_shader']}" + (f" ({r['shader']})" if r["shader"] else ""))
        lines.append("")
        if r["shader"] is None:
            lines += [f"{why['shader']}.", ""]
            continue
        lines.append(f"* Shader: {why['shader']}.")
        if r.get("ratio") is not None:
            lines.append(f"* Time: {r['full_region_us']:.2f} us against {r['paper_us']:.2f} "
                         f"({r['ratio']:.2f}x; target "
                         f"{'met' if r['time_target_met'] else 'missed'}): {why['time']}.")
            lines.append(f"* Bytes free: {r['bytes_free']} against {r['paper_bytes_free']} "
                         f"({r['bytes_difference']:+d}; target "
                         f"{'met' if r['bytes_target_met'] else 'missed'}): {why['bytes']}.")
        parts = r.get("parts") or {}
        lines.append("* Cycles by part: " + ", ".join(f"{k} {v}" for k, v in parts.items())
                     + ".")
        mem = r["memory"]
        lines.append(f"* Memory: fixed area {mem['fixed_bytes']} bytes ("
                     + ", ".join(f"{n} {b}" for n, b in mem["fixed"].items())
                     + f"), working area {mem['working_bytes']}, transfer map "
                       f"{r['map_bytes']} bytes per sample.")
        lines.append("")
    c = data["corpus"]
    lines += ["## Appendix: every corpus surface on the sample region", "",
              f"`pfman.runtime.region_cost` with the standard lights ({', '.join(c['lights'])}), "
              "the cycles Table 4 shows too.", "",
              "| shader | bytes free | surface alone | us | us (fast math) |",
              "|---|---:|---:|---:|---:|"]
    for r in c["rows"]:
        lines.append(f"| {r['shader']} | {r['bytes_free']} | {r['surface_bytes_free']} | "
                     f"{_f(r['us'])} | {_f(r['us_fast'])} |")
    return "\n".join(lines) + "\n"

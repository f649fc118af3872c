"""Table 1: bytes free and time per 128x64 region, per corpus surface shader.

Each surface is compiled (pfman.compile_file), its streams generated with the
default uniform values and run (fast engine; the cycles are the microcode's)
with a fixed light set, ``LIGHTS``: one ambient light and one point light --
the paper does not say which lights its Table 1 used (``pfman.runtime.
STANDARD_LIGHTS``, also Table 4's).  Cycles come from
``pfman.runtime.region_cost``: every PE runs every instruction, so they are
counted on a small region and are those of a 128x64 region (a varying loop
runs until no PE is enabled: its passes depend on the sample pixels); microseconds
at ``fixedfloat.CLOCK_HZ`` (100 MHz, an assumption: the paper gives no clock).

``us_fast``: the same with mathlib's fast variants for every math call and
the light models' pow (the paper's ripple used fast sine waves, seed 6.1.4).

``bytes_free`` = 256 minus the most bytes in use at any time: the surface's
fixed area + working area, or its high-water mark at an illuminance + the
light communication area + the greediest light's working area, whichever is
larger (the paper's Table 1 subtracts "the shading parameters, shader,
light, and all overhead").  ``surface_bytes_free`` is the surface's alone.

Paper rows without a shader of ours (bowling pin, nanoManipulator 1-3) are
listed with nulls; ours without a paper row have nulls on the paper side.
"""

from __future__ import annotations

from pathlib import Path

from fixedfloat.costs import CLOCK_HZ

from .paper import TABLE1

CORPUS = Path(__file__).resolve().parents[1] / "pfman" / "corpus"
#: Lights every surface runs with: (corpus light, uniform values).  The same
#: set as Table 4's cycles column: both come from pfman.runtime.region_cost.
from pfman.runtime import STANDARD_LIGHTS as LIGHTS  # noqa: E402
#: Our shader -> the paper's Table 1 row it corresponds to.
PAPER_NAME = {"brick": "brick", "ripple": "ripple reflection", "woodplanks": "planks"}
_W, _H = 8, 4


def measure(name: str, lights=LIGHTS) -> dict:
    """One row: compile, run one region, count bytes and cycles (exact math,
    and with mathlib's fast variants as ``us_fast``)."""
    from pfman import compile_file
    from pfman.runtime import Shader, region_cost
    compiled = compile_file(str(CORPUS / f"{name}.pf"))
    surf = Shader(compiled)
    ls = [(Shader(compile_file(str(CORPUS / f"{n}.pf"))), u) for n, u in lights]
    cycles, us = region_cost(surf, {}, ls, width=_W, height=_H)
    fast_cycles, fast_us = region_cost(Shader(compiled, variant="fast"), {}, ls,
                                       width=_W, height=_H)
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
    rows = []
    for name in _surfaces():
        row = measure(name)
        paper = TABLE1.get(PAPER_NAME.get(name, ""))
        row["paper_shader"] = PAPER_NAME.get(name)
        row["paper_bytes_free"] = paper[0] if paper else None
        row["paper_us"] = paper[1] if paper else None
        rows.append(row)
    mapped = set(PAPER_NAME.values())
    for pname, (free, us) in TABLE1.items():
        if pname not in mapped:
            rows.append({"shader": None, "paper_shader": pname, "paper_bytes_free": free,
                         "paper_us": us, "bytes_free": None, "cycles": None, "us": None,
                         "us_fast": None})
    return {"title": "Table 1: memory and performance per 128x64 region",
            "clock_hz": CLOCK_HZ, "lights": [n for n, _ in LIGHTS], "rows": rows}


def markdown(data: dict) -> str:
    lines = [f"# {data['title']}", "",
             f"Lights: {', '.join(data['lights'])}; clock {data['clock_hz'] / 1e6:g} MHz "
             f"(assumed).  Ours: fast engine, cycles from the microcode cost table.", "",
             "| shader | bytes free | surface alone | us | us (fast math) | paper shader "
             "| paper bytes free | paper us | us ratio |",
             "|---|---:|---:|---:|---:|---|---:|---:|---:|"]

    def f(v):
        return "" if v is None else str(v)
    for r in data["rows"]:
        ratio = (f"{r['us'] / r['paper_us']:.2f}" if r.get("us") and r.get("paper_us") else "")
        lines.append(f"| {f(r['shader'])} | {f(r['bytes_free'])} | "
                     f"{f(r.get('surface_bytes_free'))} | {f(r['us'])} | {f(r['us_fast'])} | "
                     f"{f(r['paper_shader'])} | "
                     f"{f(r['paper_bytes_free'])} | {f(r['paper_us'])} | {ratio} |")
    return "\n".join(lines) + "\n"

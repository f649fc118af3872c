"""Table 4: shader memory usage in bytes, per corpus shader, beside the paper's.

What the paper's columns count (reconstructed from seed 6.3; the paper gives
no formula, so this is our reading, stated once here and in the report):

* 6.3 subtracts "the shader input parameters and an area used for
  communication between the light shaders and surface shaders" from the 256
  bytes before anything else, and Table 1 reports what is left "after the
  shading parameters, shader, light, and all overhead".  So Table 4 is the
  shader's *own* memory: the fixed area (varying parameters, standard
  globals such as P, N, Ci, L, Cl) is not in any of its three columns; we
  report it beside them as ``fixed``.
* 6.3.3: "even the simplest of shaders may define more than 256 bytes of
  varying variables, most shaders do not use that many variables at once" --
  the unallocated columns count *variables*, each with a home of its own for
  the whole run: every named local (inlined functions' parameters and locals,
  once per inlined call; the compiler-made light-model accumulators and exit
  flags included, as named variables of the code it generates) at its type's
  size, however many SSA versions it has.  An expression's temporaries are
  not variables: even without lifetime analysis a compiler reuses them once
  their statement is done, so they add only the most temporary bytes (with
  the scratch of calls) live at one point.
* 6.3.1: uniform values live in host memory; "total (uniform + varying)" is
  the memory if they did not: the uniform shader parameters and uniform
  variables and temporaries at their pixel-memory size (strings 0).

Columns (bytes of one PE's pixel memory):

* ``total``     named uniform and varying variables + uniform parameters, each
                once, + the peak of all temporaries (uniform and varying) and
                call scratch live at one point;
* ``varying``   the varying variables, each once, + the peak of the varying
                temporaries and call scratch (no allocation);
* ``allocated`` the working area after pfman.allocate's allocation (varying
                variables and temporaries, SSA webs mapped when live);
* ``max_live``  the most bytes live at any one point: the allocation's lower bound;
* ``variables`` / ``temporaries``: the two parts of ``varying``;
* ``fixed``     the fixed area (varying parameters and standard globals);
* ``bytes_free`` 256 - fixed - allocated;
* ``cycles``/``us`` one 128x64 region from ``pfman.runtime.region_cost``:
                a surface with ``STANDARD_LIGHTS`` (the light set of Table 1),
                a light alone; null if the runtime cannot run the shader;
Wall clock: ``timings.compile_ms`` (shader -> ms), the compile time of the whole back end;
kept apart from the rows so they stay golden data.

The paper's rows come from reports.paper.TABLE4 for the four shaders it
names; the mapping to corpus files is PAPER_NAMES.  Our corpus shaders are
reconstructions (the paper's sources are not published), so the rows compare
definitions and orders of magnitude, not the same code.
"""
from __future__ import annotations

import time
from pathlib import Path

from reports.paper import TABLE4

CORPUS = Path(__file__).resolve().parent.parent / "pfman" / "corpus"

#: paper shader name -> corpus file stem
PAPER_NAMES = {"simple brick": "brick", "fancy brick": "fancybrick",
               "ripple reflection": "ripple", "wood planks": "woodplanks"}


#: The column definitions, for the report (see the module docstring for the reasons).
DEFINITIONS = (
    "`total` (uniform + varying): every named variable once at its type's size (locals, inlined "
    "functions' parameters and locals, light-model accumulators, exit flags), uniform ones and the "
    "uniform shader parameters included, plus the most expression-temporary and call-scratch bytes "
    "live at one point; no allocation (seed 6.3.1: uniforms would otherwise take pixel memory).",
    "`varying`: the same for the varying values only (`variables` + `temporaries`): each varying "
    "variable with its own home for the whole run (seed 6.3.3: shaders 'define' more varying "
    "variables than they use at once); temporaries are reused after their statement.",
    "`allocated`: the working area after SSA lifetime analysis and allocation (seed 6.3.3); "
    "`max_live` is its lower bound, the most bytes live at one point.",
    "Not in these three columns: the fixed area (`fixed`: varying shader parameters and standard "
    "globals such as P, N, Ci, L, Cl), which seed 6.3 subtracts separately as the input "
    "parameters and the light/surface communication area.  `bytes free` = 256 - fixed - allocated.",
)


def unallocated_bytes(compiled) -> tuple:
    """(total, varying) without allocation; see the module docstring."""
    parts = unallocated_parts(compiled)
    total = parts["uniform_variables"] + parts["variables"] + parts["all_temporaries"]
    return total, parts["variables"] + parts["temporaries"]


def unallocated_parts(compiled) -> dict:
    """Bytes without allocation: ``variables`` / ``uniform_variables`` (each
    named variable once; uniform shader parameters with the uniform ones),
    ``temporaries`` (peak of varying temporaries + call scratch at one point)
    and ``all_temporaries`` (the same peak with the uniform temporaries too)."""
    lt = compiled.lifetimes
    named: dict = {}
    globals_ = set(id(v) for v in compiled.ssa.globals.values())
    for p in compiled.ssa.params:
        if id(p.value) not in globals_ and p.value.uniform:
            named[id(p.value)] = (p.value.nbytes, True)
    temporary_webs = []
    for web in lt.webs:
        variables = [m for m in web.members if m.kind == "var"]
        if not variables:
            temporary_webs.append(web)
        for m in variables:
            origin = getattr(m, "origin", m)
            named[id(origin)] = (origin.nbytes, origin.uniform)
    return {"uniform_variables": sum(n for n, uniform in named.values() if uniform),
            "variables": sum(n for n, uniform in named.values() if not uniform),
            "temporaries": _peak(lt, [w for w in temporary_webs if not w.uniform]),
            "all_temporaries": _peak(lt, temporary_webs)}


def _peak(lt, webs) -> int:
    """The most bytes of `webs` plus call scratch live at one program point."""
    deltas = [0] * (lt.points + 2)
    for w in webs:
        deltas[w.start] += w.nbytes
        deltas[w.end + 1] -= w.nbytes
    best = running = 0
    for p in range(lt.points):
        running += deltas[p]
        best = max(best, running + lt.scratch.get(p, 0))
    return best


def _region_cost(compiled):
    try:
        from pfman import runtime
    except ImportError:
        return None, None
    cost = getattr(runtime, "region_cost", None)
    if cost is None:
        return None, None
    try:
        cycles, us = cost(compiled)
    except Exception:       # the runtime may not support every shader yet
        return None, None
    return cycles, us


def row(path: Path) -> tuple[dict, float]:
    """The shader's row and its compile time in ms (wall clock, for ``timings``)."""
    from pfman import compile_file
    began = time.perf_counter()
    compiled = compile_file(str(path))
    ms = (time.perf_counter() - began) * 1000
    a = compiled.allocation
    total, varying = unallocated_bytes(compiled)
    parts = unallocated_parts(compiled)
    cycles, us = _region_cost(compiled)
    return {"shader": path.stem, "total": total, "varying": varying, "allocated": a.peak,
            "max_live": a.max_live, "bytes_free": a.bytes_free, "fixed": a.fixed_bytes,
            "variables": parts["variables"], "temporaries": parts["temporaries"],
            "cycles": cycles, "us": us}, round(ms, 2)


def report() -> dict:
    rows, compile_ms = [], {}
    for p in sorted(CORPUS.glob("*.pf")):
        r, compile_ms[p.stem] = row(p)
        rows.append(r)
    paper = [{"shader": name, "corpus": PAPER_NAMES[name], "total": v[0], "varying": v[1],
              "allocated": v[2]} for name, v in TABLE4.items()]
    return {"rows": rows, "paper": paper, "definitions": list(DEFINITIONS),
            "note": "total/varying/allocated leave out the fixed area (varying parameters and globals)",
            "timings": {"compile_ms": compile_ms}}


def markdown(data: dict) -> str:
    by_stem = {r["shader"]: r for r in data["rows"]}
    out = ["# Table 4: shader memory usage (bytes)", "",
           "Paper (Olano & Lastra 1998, Table 4) beside ours.  Our corpus shaders are "
           "reconstructions, not the paper's code.", "",
           "Column definitions (our reading of seed 6.3; the paper gives no formula):", ""]
    out += [f"* {line}" for line in DEFINITIONS]
    out += ["",
           "| shader | corpus | paper total | ours total | paper varying | ours varying | "
           "paper allocated | ours allocated | max_live | fixed | bytes free |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    for p in data["paper"]:
        r = by_stem.get(p["corpus"], {})
        out.append(f"| {p['shader']} | {p['corpus']} | {p['total']} | {r.get('total')} | {p['varying']} | "
                   f"{r.get('varying')} | {p['allocated']} | {r.get('allocated')} | {r.get('max_live')} | "
                   f"{r.get('fixed')} | {r.get('bytes_free')} |")
    out += ["", "## Every corpus shader", "",
            "| shader | total | varying | (variables | temporaries) | allocated | max_live | alloc/max_live | "
            "fixed | bytes free | cycles | us |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in data["rows"]:
        ratio = r["allocated"] / r["max_live"] if r["max_live"] else 1.0
        out.append(f"| {r['shader']} | {r['total']} | {r['varying']} | {r['variables']} | {r['temporaries']} | "
                   f"{r['allocated']} | {r['max_live']} | "
                   f"{ratio:.3f} | {r['fixed']} | {r['bytes_free']} | {r['cycles']} | {r['us']} |")
    return "\n".join(out) + "\n"

"""Figure 4, quantified: the compiled float and fixed Mandelbrot shaders on the machine, zoomed.

The paper (seed 3.1): "a Mandelbrot fractal shader has an insatiable appetite
for precision, but only over the range [-2,2] ... it makes much more sense to
use a fixed-point format instead of a 32 bit floating-point format: the
floating-point format wastes one of the four bytes for an exponent that is
hardly used."

The sweep: scenes/mandelbrot.py rendered on the simulated machine at 256x64
-- mandelbrot_float.pf in one 128x64 region, mandelbrot_fixed.pf in the
other, the same window -- at ``WIDTHS`` (4 down to 1e-8, two per decade)
around ``scenes.figure4.CENTER``, a boundary point with no interior near it,
``ITERATIONS`` iterations.  Each pixel's escape count is read back exactly
from the kept binary32 sample colours (Ci.r = count / iterations).  Per depth:
the share of pixels whose count differs from the float64 reference, for the
two shaders (binary32, fixed<32,29>) and, for contrast, library runs (the
same iteration in ``fixedfloat`` directly) in binary16, bfloat16 and
fixed<16,13>; the depth from which fixed<32,29> beats binary32 at every
deeper depth (``crossover``); the plot; image strips at three depths; the
shaders' cycles per region.

The iteration, everywhere (the shaders' order of operations): z = 0, then
while |z|^2 <= 4, up to ``iterations`` times: count += 1, zr2 = zr*zr,
zi2 = zi*zi, p = zr*zi, zi = p + p + ci, zr = zr2 - zi2 + cr.

* ``float64``: numpy float64 (IEEE, elementwise: deterministic), pixel c on
  the exact grid ``grid``: the reference.
* float formats (binary32, binary16, bfloat16): ``fixedfloat.Float``, round to
  nearest even, c rounded once from float64.
* fixed formats: ``fixedfloat.Fixed``: z in ``fmt``; squares and product in
  ``wide`` (truncated); each new z clamped into ``fmt``'s range and stored
  rounding down -- what mandelbrot_fixed.pf does with fixed<32,29> and
  fixed<48,42>; fixed<16,13> uses fixed<32,26> (exact products).  c is
  rounded half-even from float64.

The machine's shaders form c themselves: the float shader as
center + zoom (2s - 1) in binary32 (the centre rounded to binary32), the fixed
shader with the offset in binary32 and the centre added in fixed point.
``compute`` runs the library formats at any window (and the tests).
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

import fixedfloat as ff

FIXED = ff.FixedFormat(32, 29)
FIXED_WIDE = ff.FixedFormat(48, 42)
FIXED16 = ff.FixedFormat(16, 13)
FIXED16_WIDE = ff.FixedFormat(32, 26)
WIDTH, HEIGHT = 128, 64                     # one PixelFlow region

#: the zoom sequence: window widths, two per decade, 4 down to 1e-8 (decimal
#: literals: the same numbers everywhere)
WIDTHS = (4.0, 1.0, 0.3, 0.1, 0.03, 0.01, 0.003, 0.001, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6,
          3e-7, 1e-7, 3e-8, 1e-8)
ITERATIONS = 200
STRIP_WIDTHS = (0.01, 3e-5, 1e-7)
#: the formats of the sweep: name -> (source, how it is run)
MACHINE = ("binary32", "fixed<32,29>")
LIBRARY = ("binary16", "bfloat16", "fixed<16,13>")
KINDS = ("float64", "binary32", "fixed")       # compute()'s library runs


def grid(width: int, height: int, center, span: float) -> tuple[np.ndarray, np.ndarray]:
    """float64 pixel-centre coordinates ``(cr, ci)``, shape ``(height, width)``;
    square pixels of side ``span / width``; row 0 at the top (largest ci)."""
    step = span / width
    xs = center[0] + (np.arange(width) + 0.5 - width / 2) * step
    ys = center[1] - (np.arange(height) + 0.5 - height / 2) * step
    return np.meshgrid(xs, ys)


def _escape(cr, ci, iterations: int, squares, update, inside) -> np.ndarray:
    """The iteration (module doc) on flat arrays of any number type, escaped
    pixels frozen: ``squares(zr, zi) -> (zr2, zi2, p)``, ``update(zr2, zi2, p,
    cr, ci) -> (zr, zi)``, ``inside(zr2, zi2) -> bool array`` (|z|^2 <= 4)."""
    n = cr.shape[0]
    counts = np.zeros(n, dtype=np.int64)
    active = np.arange(n)
    zr = zi = None
    for k in range(iterations):
        if k == 0:                                     # z_0 = 0 is inside: z_1 = c
            counts[:] = 1
            zr, zi = cr, ci
            continue
        zr2, zi2, p = squares(zr, zi)
        keep = np.asarray(inside(zr2, zi2))
        active = active[keep]
        if active.size == 0:
            break
        zr2, zi2, p, cr, ci = zr2[keep], zi2[keep], p[keep], cr[keep], ci[keep]
        counts[active] += 1
        zr, zi = update(zr2, zi2, p, cr, ci)
    return counts


def escape_float64(cr: np.ndarray, ci: np.ndarray, iterations: int) -> np.ndarray:
    return _escape(cr.reshape(-1), ci.reshape(-1), iterations,
                   lambda zr, zi: (zr * zr, zi * zi, zr * zi),
                   lambda zr2, zi2, p, cr, ci: (zr2 - zi2 + cr, p + p + ci),
                   lambda zr2, zi2: zr2 + zi2 <= 4.0).reshape(cr.shape)


def escape_float(cr: np.ndarray, ci: np.ndarray, iterations: int,
                 fmt: ff.FloatFormat = ff.FLOAT32) -> np.ndarray:
    """The iteration in an emulated IEEE format (round to nearest even)."""
    four = ff.Float.from_float(4.0, fmt)
    return _escape(ff.Float.from_float(cr.reshape(-1), fmt), ff.Float.from_float(ci.reshape(-1), fmt),
                   iterations, lambda zr, zi: (zr * zr, zi * zi, zr * zi),
                   lambda zr2, zi2, p, cr, ci: (zr2 - zi2 + cr, p + p + ci),
                   lambda zr2, zi2: zr2 + zi2 <= four).reshape(cr.shape)


escape_binary32 = escape_float


def escape_fixed(cr: np.ndarray, ci: np.ndarray, iterations: int,
                 fmt: ff.FixedFormat = FIXED, wide: ff.FixedFormat = FIXED_WIDE) -> np.ndarray:
    """The iteration in fixed point as mandelbrot_fixed.pf does it (module doc)."""
    def store(x):                       # clamp into fmt's range, then round down
        return x.cast(fmt, rounding="down", overflow="saturate")

    def squares(zr, zi):
        return tuple(x.cast(wide, rounding="down") for x in (zr * zr, zi * zi, zr * zi))

    def update(zr2, zi2, p, cr, ci):
        return store(zr2 - zi2 + cr), store(p + p + ci)
    return _escape(ff.Fixed.from_float(cr.reshape(-1), fmt, rounding="half_even"),
                   ff.Fixed.from_float(ci.reshape(-1), fmt, rounding="half_even"),
                   iterations, squares, update,
                   lambda zr2, zi2: ~((zr2 + zi2) > 4)).reshape(cr.shape)


def library_counts(name: str, cr, ci, iterations: int) -> np.ndarray:
    """A format of the sweep run in the library (``LIBRARY`` and the two machine ones)."""
    if name == "float64":
        return escape_float64(cr, ci, iterations)
    floats = {"binary32": ff.FLOAT32, "binary16": ff.FLOAT16, "bfloat16": ff.BFLOAT16}
    if name in floats:
        return escape_float(cr, ci, iterations, floats[name])
    fixed = {"fixed<32,29>": (FIXED, FIXED_WIDE), "fixed<16,13>": (FIXED16, FIXED16_WIDE)}
    return escape_fixed(cr, ci, iterations, *fixed[name])


def compute(width: int = WIDTH, height: int = HEIGHT, center=None, span: float = 1e-5,
            iterations: int = 200) -> dict:
    """Library escape counts (``(height, width)`` int arrays) for float64,
    binary32 and fixed<32,29> at one window, the mismatch shares against
    float64 (exact counts, and counts off by more than 5%) and the seconds
    each took."""
    from scenes.figure4 import CENTER
    center = CENTER if center is None else center
    cr, ci = grid(width, height, center, span)
    counts, seconds = {}, {}
    for kind, name in zip(KINDS, ("float64", "binary32", "fixed<32,29>")):
        t = time.perf_counter()
        counts[kind] = library_counts(name, cr, ci, iterations)
        seconds[kind] = time.perf_counter() - t
    ref = counts["float64"]
    return {"width": width, "height": height, "center": [float(center[0]), float(center[1])],
            "span": float(span), "iterations": int(iterations), "counts": counts,
            "mismatch": {k: float(np.mean(counts[k] != ref)) for k in KINDS},
            "mismatch_5pct": {k: float(np.mean(np.abs(counts[k] - ref) > 0.05 * ref))
                              for k in KINDS},
            "seconds": seconds}


# ---------------------------------------------------------------- the sweep on the machine

def machine_counts(width: float, iterations: int | None = None, center=None) -> dict:
    """The two shaders' escape counts at one depth, read back from the
    machine's frame (reports.pictures), and each region's cycles."""
    from scenes.figure4 import CENTER
    from . import pictures
    center = CENTER if center is None else center
    iterations = ITERATIONS if iterations is None else iterations
    f = pictures.frame("mandelbrot", 2 * WIDTH, HEIGHT, 1, CENTER=tuple(center), WIDTH=width,
                       ITERATIONS=iterations, keep_samples=True)
    counts = np.rint(f.samples[:, :, 0].astype(np.float64) * iterations).astype(np.int64)
    by_name = {f.instances[r.shader_ids[0]]: r.cycles for r in f.regions}
    return {"binary32": counts[:, :WIDTH], "fixed<32,29>": counts[:, WIDTH:],
            "cycles": {"binary32": by_name["mandelbrot_float"],
                       "fixed<32,29>": by_name["mandelbrot_fixed"]}}


#: the error share at which ``first_width_over`` reads off each format's depth
OVER = 0.1


def first_width_over(depths: list, name: str, share: float = OVER):
    """The shallowest width at which format ``name`` gets at least ``share`` of
    the escape counts wrong (None if it never does)."""
    return next((d["width"] for d in depths if d["mismatch"][name] >= share), None)


def crossover(depths: list):
    """The first width from which fixed<32,29> mismatches on fewer pixels than
    binary32 at that depth and every deeper one (None if it never does)."""
    for k, d in enumerate(depths):
        if all(e["mismatch"]["fixed<32,29>"] < e["mismatch"]["binary32"] for e in depths[k:]):
            return d["width"]
    return None


def sweep(widths=None, iterations: int | None = None, center=None) -> tuple:
    """(per-depth results, counts per depth for the strips, cycles, seconds);
    defaults ``WIDTHS``, ``ITERATIONS``, scenes.figure4.CENTER."""
    from scenes.figure4 import CENTER
    center = CENTER if center is None else center
    widths = WIDTHS if widths is None else widths
    iterations = ITERATIONS if iterations is None else iterations
    depths, counts, cycles, seconds = [], {}, {}, {"machine_s": 0.0, "library_s": 0.0}
    for w in widths:
        t0 = time.perf_counter()
        got = machine_counts(w, iterations, center)
        t1 = time.perf_counter()
        cr, ci = grid(WIDTH, HEIGHT, center, w)
        ref = escape_float64(cr, ci, iterations)
        for name in LIBRARY:
            got[name] = library_counts(name, cr, ci, iterations)
        seconds["machine_s"] += t1 - t0
        seconds["library_s"] += time.perf_counter() - t1
        for name, c in got.pop("cycles").items():
            cycles.setdefault(name, set()).add(c)
        depths.append({"width": w, "pixel_spacing": w / WIDTH,
                       "interior": float(np.mean(ref >= iterations)),
                       "mismatch": {n: float(np.mean(got[n] != ref)) for n in MACHINE + LIBRARY}})
        counts[w] = {"float64": ref, **got}
    return depths, counts, cycles, seconds


_LAST: dict = {}


def report() -> dict:
    from scenes.figure4 import CENTER
    from fixedfloat.costs import CLOCK_HZ, cycles_to_us
    depths, counts, cycles, seconds = sweep()
    _LAST["counts"] = counts
    iterations = ITERATIONS
    for name, c in cycles.items():
        if len(c) != 1:
            raise AssertionError(f"{name}: cycles per region differ between depths: {sorted(c)}")
    per_region = {n: {"cycles": c.pop(), "iterations": iterations} for n, c in cycles.items()}
    for v in per_region.values():
        v["us"] = round(cycles_to_us(v["cycles"], CLOCK_HZ), 2)
        v["cycles_per_iteration"] = round(v["cycles"] / iterations, 1)
    return {"title": "Figure 4: Mandelbrot in fixed<32,29> versus binary32, zoomed in",
            "center": [float(CENTER[0]), float(CENTER[1])],
            "center_numerators_2_29": [int(CENTER[0] * 2 ** 29), int(CENTER[1] * 2 ** 29)],
            "iterations": iterations, "region": [WIDTH, HEIGHT], "widths": list(WIDTHS),
            "machine_formats": list(MACHINE), "library_formats": list(LIBRARY),
            "fixed_resolution": FIXED.ulp, "binary32_ulp_at_center": [
                float(np.spacing(np.float32(abs(CENTER[0])))),
                float(np.spacing(np.float32(abs(CENTER[1]))))],
            "depths": depths, "crossover_width": crossover(depths),
            "over_share": OVER,
            "first_width_over": {n: first_width_over(depths, n) for n in MACHINE + LIBRARY},
            "max_interior": max(d["interior"] for d in depths),
            "cycles_per_region": per_region, "strip_widths": list(STRIP_WIDTHS),
            "timings": seconds}


def markdown(data: dict) -> str:
    c = data["center"]
    names = data["machine_formats"] + data["library_formats"]
    lines = [f"# {data['title']}", "",
             f"scenes/mandelbrot.py on the simulated machine: mandelbrot_float.pf and "
             f"mandelbrot_fixed.pf, each in one {data['region'][0]}x{data['region'][1]} region, "
             f"around c = ({c[0]:.14f}, {c[1]:.14f}) (a Misiurewicz point of the set's boundary, "
             f"rounded to 2^-29: scenes/figure4.py), {data['iterations']} iterations, window "
             f"widths from {data['widths'][0]:g} to {data['widths'][-1]:g}.  The share of the "
             f"region's pixels whose escape count differs from float64's, for the compiled "
             f"shaders (machine) and, for contrast, the same iteration in the library "
             f"(fixedfloat) in 16-bit formats.  Interior (never escaping) pixels: at most "
             f"{100 * data['max_interior']:.1f}% at any depth.  fixed<32,29> steps by "
             f"{data['fixed_resolution']:.3g}; binary32's ulp at the centre is "
             f"{data['binary32_ulp_at_center'][0]:.3g} (re) and "
             f"{data['binary32_ulp_at_center'][1]:.3g} (im).", "",
             "| width | pixel spacing | interior | " + " | ".join(
                 f"{n} ({'machine' if n in data['machine_formats'] else 'library'})"
                 for n in names) + " |",
             "|---:|---:|---:|" + "---:|" * len(names)]
    for d in data["depths"]:
        lines.append(f"| {d['width']:g} | {d['pixel_spacing']:.2g} | "
                     f"{100 * d['interior']:.1f}% | "
                     + " | ".join(f"{100 * d['mismatch'][n]:.2f}%" for n in names) + " |")
    over = data["first_width_over"]
    lines.append("| first width with " + f"{100 * data['over_share']:.0f}% wrong | | | "
                 + " | ".join("-" if over[n] is None else f"{over[n]:g}" for n in names) + " |")
    x = data["crossover_width"]
    first = data["depths"][0]
    if x is None:
        verdict = "fixed<32,29> does not stay ahead of binary32 at every deeper depth."
    elif x == first["width"]:
        verdict = (f"fixed<32,29> gets fewer escape counts wrong than binary32 at every depth of "
                   f"the sweep, so it beats binary32 from the shallowest one on (width {x:g}: "
                   f"{100 * first['mismatch']['binary32']:.2f}% against "
                   f"{100 * first['mismatch']['fixed<32,29>']:.2f}%).  Near the boundary the "
                   f"orbit's |z| is of order 1, where fixed<32,29>'s step of 2^-29 is finer than "
                   f"binary32's 2^-24 relative one; binary32 would be the finer only while "
                   f"|z| < 1/32.")
    else:
        verdict = (f"from width {x:g} on (pixel spacing {x / data['region'][0]:.2g}), "
                   f"fixed<32,29> gets fewer escape counts wrong than binary32 at every depth.")
    b32, fx = over["binary32"], over["fixed<32,29>"]
    depth = ""
    if b32 is not None and fx is not None:
        depth = (f"  Each reaches {100 * data['over_share']:.0f}% wrong counts at a depth of its "
                 f"own: binary32 at width {b32:g}, fixed<32,29> at {fx:g}, {b32 / fx:.0f}x deeper "
                 f"(on the sweep's grid of depths; 29 fraction bits against binary32's 24 would "
                 f"predict 2^5 = 32).")
    lines += ["", "Crossover: " + verdict + depth, ""]
    cr = data["cycles_per_region"]
    lines += ["The speed side (seed 3.1, Table 2): cycles per 128x64 region at "
              f"{data['iterations']} iterations (the loop is uniform, so every depth costs "
              "the same):", "",
              "| shader | cycles per region | us per region | cycles per iteration |",
              "|---|---:|---:|---:|"]
    for n, label in (("binary32", "mandelbrot_float.pf"), ("fixed<32,29>", "mandelbrot_fixed.pf")):
        lines.append(f"| {label} | {cr[n]['cycles']} | {cr[n]['us']:.2f} | "
                     f"{cr[n]['cycles_per_iteration']} |")
    ratio = cr["binary32"]["cycles"] / cr["fixed<32,29>"]["cycles"]
    lines += ["", f"The fixed-point shader is {ratio:.1f}x faster than the float one, and more "
              "accurate from the crossover on.", "",
              "![mismatch share against depth](mandelbrot_sweep.png)", "",
              "![the two shaders at three depths](mandelbrot_strips.png)", "",
              "Iteration and conventions: `reports/mandelbrot_report.py`.", ""]
    return "\n".join(lines)


def _colour(counts, iterations: int):
    """count / iterations on a square-root scale (never escaped: NaN, drawn
    black); sqrt, not log: correctly rounded, the same pixels on every CPU."""
    cnt = np.asarray(counts, dtype=float)
    return np.where(cnt >= iterations, np.nan, np.sqrt(cnt / iterations))


def write(out_dir: Path, data: dict) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    names = data["machine_formats"] + data["library_formats"]
    widths = [d["width"] for d in data["depths"]]
    fig, ax = plt.subplots(figsize=(8, 4.2))
    for n in names:
        style = "-o" if n in data["machine_formats"] else "--."
        ax.plot(widths, [100 * d["mismatch"][n] for d in data["depths"]], style, label=n,
                markersize=4)
    if data["crossover_width"] is not None:
        ax.axvline(data["crossover_width"], color="grey", linewidth=0.8, linestyle=":")
    ax.set_xscale("log")
    ax.invert_xaxis()
    ax.set_xlabel("window width (deeper to the right)")
    ax.set_ylabel("pixels whose escape count differs from float64 (%)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out_dir / "mandelbrot_sweep.png", dpi=100)
    plt.close(fig)

    counts = _LAST.get("counts")
    if counts is None:
        return
    it = data["iterations"]
    strips = [w for w in data["strip_widths"] if w in counts]
    fig, axes = plt.subplots(len(strips), 3, figsize=(12, 2.3 * len(strips)), squeeze=False)
    cmap = plt.get_cmap("magma").with_extremes(bad="black")
    for row, w in zip(axes, strips):
        ref = counts[w]["float64"]
        escaped = ref[ref < it]
        lo, hi = (_colour(np.array([escaped.min(), escaped.max()]), it) if escaped.size
                  else (0.0, 1.0))
        for ax, (key, title) in zip(row, (("float64", "float64 (reference)"),
                                          ("binary32", "mandelbrot_float.pf"),
                                          ("fixed<32,29>", "mandelbrot_fixed.pf"))):
            c = counts[w][key]
            ax.imshow(_colour(c, it), cmap=cmap, interpolation="nearest", vmin=float(lo),
                      vmax=float(hi) if hi > lo else float(lo) + 1e-3)
            wrong = "" if key == "float64" else f": {100 * np.mean(c != ref):.1f}% differ"
            ax.set_title(f"{title}, width {w:g}{wrong}", fontsize=9)
            ax.set_xticks([])
            ax.set_yticks([])
    fig.tight_layout()
    fig.savefig(out_dir / "mandelbrot_strips.png", dpi=100)
    plt.close(fig)

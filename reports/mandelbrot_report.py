"""Figure 4: a Mandelbrot shader in fixed point beside binary32 floating point.

The paper (section on fixed point): "a Mandelbrot fractal shader has an
insatiable appetite for precision, but only over the range [-2,2] ... it
makes much more sense to use a fixed-point format instead of a 32 bit
floating-point format: the floating-point format wastes one of the four
bytes for an exponent that is hardly used."

We run the same escape-time iteration ``z <- z^2 + c`` (``z_0 = 0``) on one
PixelFlow region (128x64 pixels) three ways:

* ``float64``  numpy, the reference;
* ``binary32`` the library's ``Float`` (``FLOAT32``, round to nearest even);
* ``fixed``    the library's ``Fixed`` ``fixed<32,29>`` (range [-4,4),
  resolution 2^-29 ~ 1.9e-9).  Products and sums grow as the library's format
  rules say (``fixed<32,29>*fixed<32,29> -> fixed<64,58>``; sums past 64 bits
  drop low bits, truncating); each new ``z`` component is cast back to
  ``fixed<32,29>`` with rounding "down" and overflow "saturate".  Saturation
  matters only for the step on which ``z`` leaves the disc ``|z| <= 2``:
  ``|z^2 + c|`` may then reach beyond 4, where wrapping would fold it back to
  a small value that has not escaped; saturated at +-4 it escapes on the next
  test exactly as the true value does.

Per pixel we record the escape count: the first ``n`` with ``|z_n|^2 > 4``
(``iterations`` if none up to there).  Escaped pixels are frozen (only the
still-active pixels are iterated).  The reported numbers are the shares of
pixels whose count differs from float64's.

The default window is ``DEFAULT_SPAN`` wide (pixel spacing ~1.6e-8) around a
boundary point in the "seahorse valley": the spacing is well above fixed's
2^-29 but below binary32's ulp near |c| ~ 0.75 (2^-24 ~ 6e-8), so binary32
cannot even represent ``c`` for neighbouring pixels, let alone iterate them.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

import fixedfloat as ff

FIXED = ff.FixedFormat(32, 29)
WIDTH, HEIGHT = 128, 64                     # one PixelFlow region
DEFAULT_CENTER = (-0.743643887, 0.131825904)
DEFAULT_SPAN = 2e-6                         # window width (height = span * H / W)
DEFAULT_ITERATIONS = 500                    # at 200 every pixel of this window stays inside

KINDS = ("float64", "binary32", "fixed")


def grid(width: int, height: int, center, span: float) -> tuple[np.ndarray, np.ndarray]:
    """float64 pixel-centre coordinates ``(cr, ci)``, shape ``(height, width)``;
    square pixels of side ``span / width``; row 0 at the top (largest ci)."""
    step = span / width
    xs = center[0] + (np.arange(width) + 0.5 - width / 2) * step
    ys = center[1] - (np.arange(height) + 0.5 - height / 2) * step
    return np.meshgrid(xs, ys)


def _escape(cr, ci, iterations: int, step, mag2, four) -> np.ndarray:
    """Generic escape-time loop on flat arrays of any number type.

    ``step(zr, zi, cr, ci) -> (zr', zi')`` and ``mag2(zr, zi) -> |z|^2``
    work on whatever the number type is; ``four`` is compared against."""
    n = cr.shape[0]
    counts = np.zeros(n, dtype=np.int64)
    active = np.arange(n)
    zr, zi = cr, ci                                    # z_1 = c (z_0 = 0)
    counts[:] = 1
    for _ in range(iterations - 1):
        keep = ~(mag2(zr, zi) > four)                  # still inside |z| <= 2
        active = active[keep]
        if active.size == 0:
            break
        zr, zi, cr, ci = zr[keep], zi[keep], cr[keep], ci[keep]
        counts[active] += 1
        zr, zi = step(zr, zi, cr, ci)
    return counts


def escape_float64(cr: np.ndarray, ci: np.ndarray, iterations: int) -> np.ndarray:
    def step(zr, zi, cr, ci):
        return zr * zr - zi * zi + cr, zr * zi * 2.0 + ci
    return _escape(cr.reshape(-1), ci.reshape(-1), iterations, step,
                   lambda zr, zi: zr * zr + zi * zi, 4.0).reshape(cr.shape)


def escape_binary32(cr: np.ndarray, ci: np.ndarray, iterations: int) -> np.ndarray:
    fr = ff.Float.from_float(cr.reshape(-1), ff.FLOAT32)
    fi = ff.Float.from_float(ci.reshape(-1), ff.FLOAT32)
    two = ff.Float.from_float(2.0, ff.FLOAT32)

    def step(zr, zi, cr, ci):
        return zr * zr - zi * zi + cr, zr * zi * two + ci
    return _escape(fr, fi, iterations, step, lambda zr, zi: zr * zr + zi * zi,
                   ff.Float.from_float(4.0, ff.FLOAT32)).reshape(cr.shape)


def escape_fixed(cr: np.ndarray, ci: np.ndarray, iterations: int,
                 fmt: ff.FixedFormat = FIXED) -> np.ndarray:
    xr = ff.Fixed.from_float(cr.reshape(-1), fmt, rounding="half_even")
    xi = ff.Fixed.from_float(ci.reshape(-1), fmt, rounding="half_even")

    def step(zr, zi, cr, ci):
        re = zr * zr - zi * zi + cr                    # fixed<64,56>
        p = zr * zi                                    # fixed<64,58>
        im = p + p + ci                                # fixed<64,56>
        return (re.cast(fmt, rounding="down", overflow="saturate"),
                im.cast(fmt, rounding="down", overflow="saturate"))
    return _escape(xr, xi, iterations, step, lambda zr, zi: zr * zr + zi * zi,
                   4).reshape(cr.shape)


def compute(width: int = WIDTH, height: int = HEIGHT, center=DEFAULT_CENTER,
            span: float = DEFAULT_SPAN, iterations: int = DEFAULT_ITERATIONS) -> dict:
    """Escape counts (int arrays, ``(height, width)``) for the three number
    types, the mismatch shares against float64, and the seconds each took."""
    cr, ci = grid(width, height, center, span)
    counts, seconds = {}, {}
    for kind, fn in (("float64", escape_float64), ("binary32", escape_binary32),
                     ("fixed", escape_fixed)):
        t = time.perf_counter()
        counts[kind] = fn(cr, ci, iterations)
        seconds[kind] = time.perf_counter() - t
    ref = counts["float64"]
    mismatch = {k: float(np.mean(counts[k] != ref)) for k in KINDS}
    # a looser measure: counts off by more than 5% of float64's
    mismatch_5pct = {k: float(np.mean(np.abs(counts[k] - ref) > 0.05 * ref)) for k in KINDS}
    return {"width": width, "height": height, "center": [float(center[0]), float(center[1])],
            "span": float(span), "iterations": int(iterations), "counts": counts,
            "mismatch": mismatch,
            "mismatch_5pct": mismatch_5pct, "seconds": seconds}


def report() -> dict:
    r = compute()
    step = r["span"] / r["width"]
    ulp32 = float(np.spacing(np.float32(abs(r["center"][0]))))
    return {
        "width": r["width"], "height": r["height"], "center": r["center"], "span": r["span"],
        "iterations": r["iterations"], "pixel_spacing": step,
        "fixed_format": str(FIXED), "fixed_resolution": FIXED.ulp,
        "binary32_ulp_at_center_re": ulp32,
        "mismatch": r["mismatch"], "mismatch_5pct": r["mismatch_5pct"],
        "inside_share": {k: float(np.mean(r["counts"][k] >= r["iterations"])) for k in KINDS},
        "timings": {"seconds": r["seconds"]},
        "counts": {k: r["counts"][k].tolist() for k in KINDS},
    }


def markdown(data: dict) -> str:
    m = data["mismatch"]
    c = data["center"]
    lines = [
        "# Figure 4: Mandelbrot in fixed<32,29> versus binary32",
        "",
        f"Window: {data['width']}x{data['height']} pixels (one region), centre "
        f"({c[0]:.9f}, {c[1]:.9f}), width {data['span']:.3g} "
        f"(pixel spacing {data['pixel_spacing']:.3g}); at most {data['iterations']} iterations "
        f"of z <- z^2 + c. fixed<32,29> resolution {data['fixed_resolution']:.3g}; binary32 ulp "
        f"at |Re c| {data['binary32_ulp_at_center_re']:.3g}.",
        "",
        "| number type | escape count differs from float64 | differs by > 5% | never escaping |",
        "|---|---:|---:|---:|",
    ]
    for k, label in (("float64", "float64 (reference)"), ("binary32", "binary32 (library Float)"),
                     ("fixed", f"{data['fixed_format']} (library Fixed)")):
        lines.append(f"| {label} | {100 * m[k]:.1f}% | "
                     f"{100 * data['mismatch_5pct'][k]:.1f}% | {100 * data['inside_share'][k]:.1f}% |")
    lines += [
        "",
        f"At this zoom binary32 gets {100 * m['binary32']:.1f}% of the escape counts wrong and "
        f"fixed<32,29> {100 * m['fixed']:.1f}%: the pixel spacing is below binary32's ulp, so "
        "neighbouring pixels share one float c and the image breaks into blocks, while the "
        "32-bit fixed format spends the exponent byte on fraction bits and still resolves it "
        "(the paper's point: over [-2,2] the exponent is wasted). "
        "Fixed point is not exact either: near the set's boundary an error of one 2^-29 "
        "step is amplified by about 2|z| per iteration, so some boundary pixels still "
        "change their count. "
        "See mandelbrot.png (float64 | binary32 | fixed<32,29>).",
        "",
        "Iteration and conventions: `reports/mandelbrot_report.py`.",
    ]
    return "\n".join(lines) + "\n"


def write(out_dir: Path, data: dict) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    it = data["iterations"]
    fig, axes = plt.subplots(1, 3, figsize=(15, 3.4))
    titles = {"float64": "float64 (reference)",
              "binary32": f"binary32: {100 * data['mismatch']['binary32']:.1f}% differ",
              "fixed": f"{data['fixed_format']}: {100 * data['mismatch']['fixed']:.1f}% differ"}
    for ax, k in zip(axes, KINDS):
        cnt = np.asarray(data["counts"][k], dtype=float)
        img = np.where(cnt >= it, np.nan, np.log(cnt))    # never escaped: black
        cmap = plt.get_cmap("magma").with_extremes(bad="black")
        ax.imshow(img, cmap=cmap, interpolation="nearest",
                  vmin=np.log(max(1, np.min(cnt))), vmax=np.log(it))
        ax.set_title(titles[k], fontsize=10)
        ax.set_xticks([])
        ax.set_yticks([])
    c = data["center"]
    fig.suptitle(f"escape counts, centre ({c[0]:.9f}, {c[1]:.9f}), width {data['span']:.3g}, "
                 f"{it} iterations", fontsize=10)
    fig.tight_layout()
    fig.savefig(Path(out_dir) / "mandelbrot.png", dpi=100)
    plt.close(fig)

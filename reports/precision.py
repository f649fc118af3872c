"""Precision of every ``mathlib`` function and variant against a deterministic float64 reference.

For each name in ``mathlib.FUNCTIONS`` and each variant ("exact", "fast") two sweeps:

* ``domain``  a dense sample of the stated domain ``mathlib.DOMAINS[name]``: half uniform in
              value, half uniform over the bit patterns (every binade equally, both signs when
              the domain has them), plus the domain's ends; two-argument functions: atan2 on
              independent (y, x) from the same mix, pow on x over its domain with y chosen so
              that |y log2 x| <= 149 (the finite-result range), plus negative x with integer y;
* ``reduced`` the reduced domain the kernel sees (``REDUCED``: from the kernels' domains in
              ``mathlib/polynomials.json``; exp: |x| <= ln2/2; sqrt: [1, 4)), a dense
              uniform sample by default, every binary32 in it with ``exhaustive=True``
              (``python -m reports.precision --exhaustive [--workers N | --dask ADDRESS]``:
              a ``math`` campaign of ``fixedfloat.verify`` per row, which also defines the
              error measure; hours for the 2^31-input domains).
              sin, cos, tan are swept there through ``mathlib.trig.on_reduced_domain``: the
              same program minus the Payne-Hanek reduction whose result those lanes discard
              (k = 0, u = x; same bits, tests/mathlib/test_trig.py), ~30x faster.

Errors, all against ``fixedfloat.reference.libm`` (float64, within 4 float64 ulps of the
exact value, the same bits on every CPU) on the same binary32 inputs:

* ``max_ulp``/``mean_ulp``: distance in ulps (number of binary32 steps) between the result
  and the reference rounded to binary32 -- 0 for a correctly rounded result; a faithful
  result is at most 1 from it; NaN matches NaN, +-inf match; a NaN against a number counts
  as infinite;
* ``max_ulp_f64``: |y - f| / ulp32(f) with f the float64 value itself, i.e. against the exact
  value to within the reference's 2^-27 ulp (fitting.ulp's convention, the one
  ``polynomials.json`` quotes; finite f and y only);
* ``not_faithful``: the results that are not one of the two binary32 neighbours of f
  (``math_measure.faithful``): the exact variants' target is 0;
* ``max_rel``/``rel_bits`` (both variants, the point of the fast ones): max |y - f|/|f| and
  -log2 of it, over the normal range of binary32 results (|f| >= 2^-126; subnormal results
  have fewer bits by definition, their error is in the ulp columns).

JSON: ``{"functions": [{"name", "variant", "sweep", "method", "max_ulp", "mean_ulp",
"max_ulp_f64", "not_faithful", "max_rel", "rel_bits", "argmax", "domain": [lo, hi],
"inputs", "target_ulp", "meets_target"}, ...], "targets": {...}}``.  ``write`` saves one PNG
error plot per function (matplotlib Agg).
Runs on the fast engine (same bits as the microcode; tests check that).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from fixedfloat.reference import libm
from fixedfloat.verify.math_measure import (REFERENCES, TWO_ARGS, bits_of, errors, evaluate,
                                            reduced_domains, reference, rel_bits)

F32 = np.float32
DENSE = 1 << 17            # inputs per dense sweep
PLOT_N = 20_000
SEED = 19980719            # SIGGRAPH 98
CHUNK = 1 << 22            # exhaustive sweeps: inputs per chunk of the math campaign
TINY = float(np.uint32(1).view(F32))


#: The target of the exact variants (issue 15): faithful on every sweep -- every result one of
#: the two binary32 neighbours of the exact value (``not_faithful`` 0), hence at most 1 ulp
#: from the rounded reference.  The fast variants have no ulp target (their rel bits matter).
TARGET_ULP = 1


# -- inputs ------------------------------------------------------------------------------------
def _bits_uniform(rng, lo: float, hi: float, n: int) -> np.ndarray:
    """n binary32 uniform over the bit patterns of [lo, hi], 0 <= lo < hi."""
    a, b = bits_of(lo), bits_of(hi)
    return rng.integers(a, b + 1, n).astype(np.uint32).view(F32)


def domain_sample(lo: float, hi: float, n: int, rng) -> np.ndarray:
    """The dense mix described in the module docstring (binary32, length ~n)."""
    parts = [rng.uniform(lo, hi, n // 2).astype(F32), np.array([lo, hi], dtype=F32)]
    m = n - n // 2
    pos_lo = max(lo, TINY)
    neg_hi = max(-hi, TINY)
    if hi > 0 and lo < 0:
        parts += [_bits_uniform(rng, TINY, hi, m // 2), -_bits_uniform(rng, neg_hi, -lo, m - m // 2),
                  np.array([0.0, -0.0], dtype=F32)]
    elif hi > 0:
        parts.append(_bits_uniform(rng, pos_lo, hi, m))
    else:
        parts.append(-_bits_uniform(rng, neg_hi, -lo, m))
    x = np.concatenate(parts).astype(F32)
    return x[(x >= F32(lo)) & (x <= F32(hi))]


def _pow_inputs(n: int, rng):
    import mathlib
    lo, hi = mathlib.DOMAINS["pow"]
    x = np.concatenate([_bits_uniform(rng, max(lo, TINY), hi, n // 3),
                        rng.uniform(0.5, 2.0, n // 3).astype(F32)])
    with np.errstate(divide="ignore"):
        y = (rng.uniform(-149, 127, x.size) / libm.log2(x.astype(np.float64))).astype(F32)
    ok = np.isfinite(y)
    x, y = x[ok], y[ok]
    k = n - x.size
    xn = -rng.uniform(0.25, 4.0, k).astype(F32)
    yn = rng.integers(-60, 61, k).astype(F32)
    return np.concatenate([x, xn]), np.concatenate([y, yn])


def inputs(name: str, sweep: str, n: int, rng):
    """Argument arrays of ``name`` for a dense sweep ("domain" or "reduced")."""
    import mathlib
    if name == "pow":
        return _pow_inputs(n, rng)
    lo, hi = mathlib.DOMAINS[name] if sweep == "domain" else reduced_domains()[name]
    if name == "atan2":
        y, x = domain_sample(lo, hi, n, rng), domain_sample(lo, hi, n, rng)
        m = min(y.size, x.size)
        return y[:m], rng.permutation(x)[:m]
    if sweep == "reduced":
        return (np.concatenate([rng.uniform(lo, hi, n).astype(F32),
                                np.array([lo, hi], dtype=F32)]),)
    return (domain_sample(lo, hi, n, rng),)


class _Acc:
    """Running max / sum of the error arrays over chunks."""

    def __init__(self):
        self.n, self.sum, self.max_ulp, self.max_f64, self.max_rel, self.arg = 0, 0.0, 0.0, 0.0, 0.0, None
        self.not_faithful = 0

    def add(self, args, e):
        self.n += e["ulp"].size
        fin = np.isfinite(e["ulp"])
        self.sum += float(e["ulp"][fin].sum()) + (np.inf if (~fin).any() else 0.0)
        i = int(np.argmax(e["ulp"]))
        if e["ulp"][i] > self.max_ulp or self.arg is None:
            self.max_ulp = float(e["ulp"][i])
            self.arg = [float(a[i]) for a in args]
        self.max_f64 = max(self.max_f64, float(e["ulp_f64"].max()))
        self.max_rel = max(self.max_rel, float(e["rel"].max()))
        self.not_faithful += int((~e["faithful"]).sum())

    def row(self):
        bits = rel_bits(self.max_rel)
        return {"max_ulp": self.max_ulp, "mean_ulp": self.sum / max(self.n, 1),
                "max_ulp_f64": self.max_f64, "max_rel": self.max_rel, "rel_bits": bits,
                "argmax": self.arg, "inputs": self.n, "not_faithful": self.not_faithful}


ROW_KEYS = ("name", "variant", "sweep", "method", "domain", "max_ulp", "mean_ulp", "max_ulp_f64",
            "max_rel", "rel_bits", "argmax", "inputs", "not_faithful")


def exhaustive_row(name: str, variant: str, **runner) -> dict:
    """The exhaustive reduced-domain row: a ``math`` campaign of ``fixedfloat.verify``
    (``runner``: its ``workers``, ``dask``, ``checkpoint``, ``quiet`` arguments)."""
    from fixedfloat import verify
    doc = verify.run({"kind": "math", "functions": [name], "variants": [variant],
                      "chunk_size": CHUNK}, **runner).document
    (task,) = doc["tasks"]
    return {k: task[k] for k in ROW_KEYS}


def measure(name: str, variant: str, sweep: str, n: int = DENSE, exhaustive: bool = False,
            runner: dict | None = None) -> dict:
    """One row of the report (exhaustive rows through ``exhaustive_row``)."""
    import mathlib
    acc = _Acc()
    if exhaustive and sweep == "reduced":
        return exhaustive_row(name, variant, **(runner or {}))
    else:
        rng = np.random.default_rng([SEED, sorted(REFERENCES).index(name), sweep == "reduced"])
        args = inputs(name, sweep, n, rng)
        acc.add(args, errors(evaluate(name, variant, args), reference(name, args)))
    dom = mathlib.DOMAINS[name] if sweep == "domain" else reduced_domains()[name]
    row = {"name": name, "variant": variant, "sweep": sweep,
           "method": "exhaustive" if (exhaustive and sweep == "reduced") else "dense",
           "domain": [float(dom[0]), float(dom[1])]}
    row.update(acc.row())
    return row


def _target(row):
    return TARGET_ULP if row["variant"] == "exact" else None


def _meets(row, target):
    if target is None:
        return None
    return row["not_faithful"] == 0 and row["max_ulp"] != "inf" and row["max_ulp"] <= target


def report(exhaustive: bool = False, names=None, n: int = DENSE, variants=("exact", "fast"),
           runner: dict | None = None) -> dict:
    import mathlib
    reduced = reduced_domains()
    rows = []
    for name in sorted(names or mathlib.FUNCTIONS):
        if name not in REFERENCES:
            continue
        for variant in variants:
            for sweep in ("reduced", "domain"):
                if sweep == "reduced" and name not in reduced:
                    continue
                row = measure(name, variant, sweep, n, exhaustive, runner)
                t = _target(row)
                row["target_ulp"] = t
                row["meets_target"] = _meets(row, t)
                rows.append(row)
    for row in rows:                     # strict JSON: an infinite error is the string "inf"
        for key, v in row.items():
            if isinstance(v, float) and not math.isfinite(v):
                row[key] = "inf" if v > 0 else "nan"
    data = {"functions": rows, "dense_inputs": n, "seed": SEED,
            "targets": {"exact": "faithful (not_faithful 0, max ulp <= 1)"}}
    if not exhaustive and RECORDED.exists():
        data["exhaustive_recorded"] = [r for r in json.loads(RECORDED.read_text())["functions"]
                                       if r.get("method") == "exhaustive"]
    return data


#: The exhaustive sweeps take hours, so the default report shows the last recorded run:
#: ``make precision-exhaustive`` writes this file (every reduced-domain input of the functions
#: it was run for; see its "functions" rows with method "exhaustive").
RECORDED = Path(__file__).with_name("precision_exhaustive.json")


def _fmt(v, spec="{:.3g}"):
    if v is None:
        return "-"
    return v if isinstance(v, str) else spec.format(v)


def markdown(data: dict) -> str:
    lines = [
        "# Precision of the math library (binary32, against a deterministic float64 reference)",
        "",
        "ulp = binary32 steps between our result and the float64 reference rounded to "
        "binary32 (0 = correctly rounded); ulp vs f64 = |y - f| / ulp(f) unrounded "
        "(the convention of `mathlib/polynomials.json`); rel bits = -log2(max relative error). "
        f"Dense sweeps: {data['dense_inputs']} inputs, seed {data['seed']}.",
        "",
        "| function | variant | sweep | domain | inputs | max ulp | mean ulp | max ulp vs f64 "
        "| not faithful | rel bits | met |",
        "|---|---|---|---|---:|---:|---:|---:|---:|---:|---|",
    ]
    for r in data["functions"]:
        dom = f"[{r['domain'][0]:.4g}, {r['domain'][1]:.4g}]"
        met = "-" if r.get("meets_target") is None else ("yes" if r["meets_target"] else "**no**")
        lines.append(
            f"| {r['name']} | {r['variant']} | {r['sweep']} ({r['method']}) | {dom} | {r['inputs']} | "
            f"{_fmt(r['max_ulp'], '{:.0f}')} | {_fmt(r['mean_ulp'], '{:.4f}')} | "
            f"{_fmt(r['max_ulp_f64'], '{:.3f}')} | {r['not_faithful']} | "
            f"{_fmt(r['rel_bits'], '{:.2f}')} | {met} |")
    bad = [f"{r['name']}/{r['sweep']}" for r in data["functions"] if r["meets_target"] is False]
    lines += ["", "Target (issue 15, exact variants): faithful on every sweep (no result off the "
              "two binary32 neighbours of the exact value: not faithful 0, max ulp <= 1). "
              + ("All met." if not bad else "Not met: " + ", ".join(bad) + ".")]
    recorded = data.get("exhaustive_recorded")
    if recorded:
        lines += ["", "## Exhaustive sweeps of the reduced domains (recorded)", "",
                  f"Every binary32 input of the reduced domain, from `{RECORDED.name}` (written by "
                  "`make precision-exhaustive`; only the functions listed were run; sin, cos and "
                  "tan through `mathlib.trig.on_reduced_domain`, the same bits without the "
                  "reduction those inputs skip).", "",
                  "| function | variant | domain | inputs | max ulp | mean ulp | max ulp vs f64 "
                  "| not faithful | rel bits |", "|---|---|---|---:|---:|---:|---:|---:|---:|"]
        for r in recorded:
            dom = f"[{r['domain'][0]:.4g}, {r['domain'][1]:.4g}]"
            lines.append(f"| {r['name']} | {r['variant']} | {dom} | {r['inputs']} | "
                         f"{_fmt(r['max_ulp'], '{:.0f}')} | {_fmt(r['mean_ulp'], '{:.4f}')} | "
                         f"{_fmt(r['max_ulp_f64'], '{:.3f}')} | {r.get('not_faithful', '-')} | "
                         f"{_fmt(r['rel_bits'], '{:.2f}')} |")
    return "\n".join(lines) + "\n"


def write(out_dir, data: dict) -> None:
    """One PNG per function: exact-variant error (ulps vs f64) and fast-variant relative
    error over the reduced domain (the stated domain where there is none)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    out_dir = Path(out_dir)
    reduced = reduced_domains()
    for name in sorted({r["name"] for r in data["functions"]}):
        sweep = "reduced" if name in reduced else "domain"
        rng = np.random.default_rng([SEED, 7])
        args = inputs(name, sweep, PLOT_N, rng)
        f = reference(name, args)
        xs = args[0] if name not in TWO_ARGS else (
            libm.atan2(args[0], args[1]) if name == "atan2"
            else args[1].astype(np.float64) * libm.log2(np.abs(args[0].astype(np.float64))))
        xlabel = {"atan2": "atan2(y, x)", "pow": "y log2|x|"}.get(name, "x")
        fig, axes = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
        for ax, variant in zip(axes, ("exact", "fast")):
            e = errors(evaluate(name, variant, args), f)
            if variant == "exact":
                ax.plot(xs, e["ulp_f64"], ",", color="C0")
                ax.set_ylabel("exact: ulps vs f64")
            else:
                ax.plot(xs, np.log2(np.maximum(e["rel"], 2.0 ** -40)), ",", color="C3")
                ax.set_ylabel("fast: log2 rel. error")
        where = "reduced domain" if sweep == "reduced" else "stated domain"
        axes[0].set_title(f"{name}: error over the {where} ({len(xs)} inputs)")
        axes[1].set_xlabel(xlabel)
        fig.tight_layout()
        fig.savefig(out_dir / f"precision_{name}.png", dpi=80)
        plt.close(fig)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m reports.precision", description=__doc__.splitlines()[0])
    p.add_argument("--exhaustive", action="store_true",
                   help="every binary32 of each reduced domain (hours for the 2^31-input ones)")
    p.add_argument("--names", nargs="*", help="only these functions")
    p.add_argument("--variants", nargs="*", choices=("exact", "fast"), default=("exact", "fast"),
                   help="only these variants")
    p.add_argument("--workers", type=int, help="exhaustive sweeps: local processes (default all cores)")
    p.add_argument("--dask", help="exhaustive sweeps: a dask scheduler tcp://HOST:8786 or local:N")
    p.add_argument("--json", action="store_true")
    p.add_argument("--out", type=Path, help="write precision.md/.json and the PNGs here")
    args = p.parse_args(argv)
    data = report(exhaustive=args.exhaustive, names=args.names, variants=args.variants,
                  runner={"workers": args.workers, "dask": args.dask, "quiet": False})
    stem = "precision_exhaustive" if args.exhaustive else "precision"
    if args.out:
        args.out.mkdir(parents=True, exist_ok=True)
        (args.out / f"{stem}.json").write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")
        (args.out / f"{stem}.md").write_text(markdown(data))
        write(args.out, data)
    elif args.json:
        print(json.dumps(data, indent=2, sort_keys=True))
    else:
        print(markdown(data), end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())

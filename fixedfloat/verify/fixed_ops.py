"""Campaign kind ``fixed``: ``Fixed`` operations and casts over format pairs, an engine
against the independent reference ``fixedfloat.reference.fixed_rational`` (Python ints and
Fractions) or against the other engine.

Tasks: every binary op (add sub mul div mod min max) over every ordered pair of the given
formats, every unary op (neg abs sqrt) over each format (result formats by the library's
rules, which the reference states on its own), and every cast from each format to each
format in every rounding mode (``fixedfloat.ROUNDING_MODES`` at run time) and overflow mode.
The result format must agree as well as every raw result.  Cases: every operand (pair) with
``exhaustive`` (operands of at most 16 bits), else the boundary raws (``cases.fixed_boundary``)
and ``cases`` random ones.
"""
from __future__ import annotations

from fractions import Fraction

import numpy as np

from .. import fixed as _fx
from ..engine import ENGINES, engine as _engine
from ..fixed import Fixed
from ..fixed_format import FixedFormat
from ..reference import fixed_rational as R
from ..rounding import OVERFLOW_MODES
from . import cases as C
from .fields import SEEDED_MODES, common, names
from .formats import format_name, parse_format
from .hooks import load


BINARY = {"add": (_fx.add, R.op_add), "sub": (_fx.sub, R.op_sub), "mul": (_fx.mul, R.op_mul),
          "div": (_fx.div, R.op_div), "mod": (_fx.mod, R.op_mod),
          "min": (_fx.minimum, R.op_min), "max": (_fx.maximum, R.op_max)}
UNARY = {"neg": (_fx.neg, R.op_neg), "abs": (_fx.absolute, R.op_abs), "sqrt": (_fx.sqrt, R.op_sqrt)}
OPS = tuple(BINARY) + tuple(UNARY) + ("cast",)
EXHAUSTIVE_MAX_BITS = 16


def normalize(spec: dict) -> dict:
    out = dict(spec)
    fmts = [parse_format(n) for n in out.get("formats", ["fixed<8,4>", "ufixed<8,0>"])]
    for f in fmts:
        if not isinstance(f, FixedFormat):
            raise ValueError(f"fixed campaigns take fixed<S,E> / ufixed<S,E> formats; "
                             f"{format_name(f)} is floating point (use the 'ops' kind)")
        if out.get("exhaustive") and f.size > EXHAUSTIVE_MAX_BITS:
            raise ValueError(f"--exhaustive covers operands of at most {EXHAUSTIVE_MAX_BITS} bits; "
                             f"{format_name(f)} has {f.size} (use --cases N)")
    out["formats"] = [format_name(f) for f in fmts]
    out["overflows"] = names(out.get("overflows", "all"), OVERFLOW_MODES, "overflow mode")
    return common(out, OPS, ("reference", "microcode"), "reference", 20_000)


def _tup(f: FixedFormat):
    return (f.size, f.exp, f.signed)


def _mode_note(mode):
    if mode in SEEDED_MODES:
        return f"rounding mode {mode!r} needs a caller-given seed: not campaigned"
    try:
        R.round_frac(Fraction(1, 2), mode)
    except ValueError:
        return f"the fixed reference does not know rounding mode {mode!r}"
    return None


def plan(spec: dict):
    tasks, skipped = [], []
    names = spec["formats"]
    for op in spec["ops"]:
        if op in BINARY:
            combos = [((a, b), {}) for a in names for b in names]
        elif op in UNARY:
            combos = [((a,), {}) for a in names]
        else:
            combos = [((a,), {"to": o, "mode": m, "overflow": v})
                      for a in names for o in names for m in spec["modes"] for v in spec["overflows"]]
        for fmts, extra in combos:
            title = " ".join([op, *fmts] + ([f"-> {extra['to']} {extra['mode']} {extra['overflow']}"]
                                            if extra else []))
            if extra and _mode_note(extra["mode"]):
                skipped.append({"task": title, "reason": _mode_note(extra["mode"])})
                continue
            ff = [parse_format(n) for n in fmts]
            if spec["exhaustive"]:
                n = C.total_exhaustive([1 << f.size for f in ff])
            else:
                n = C.total_exhaustive([len(C.fixed_boundary(f)) for f in ff]) + spec["cases"]
            tasks.append({"name": title, "op": op, "formats": list(fmts), **extra, "cases": n})
    return tasks, skipped


def operands(spec, task, start, stop):
    fmts = [parse_format(n) for n in task["formats"]]
    if spec["exhaustive"]:
        idx = C.exhaustive(start, stop, [1 << f.size for f in fmts])
        return [i + f.min_raw for i, f in zip(idx, fmts)]
    pats = [C.fixed_boundary(f) for f in fmts]
    npat = C.total_exhaustive([len(p) for p in pats])
    out = [[] for _ in fmts]
    if start < npat:
        idx = C.exhaustive(start, min(stop, npat), [len(p) for p in pats])
        for k, (i, p) in enumerate(zip(idx, pats)):
            out[k].append(p[i])
    if stop > npat:
        rnd = C.blocks(spec["seed"], C.stable_key(task["name"]), max(start, npat) - npat,
                       stop - npat, C.fixed_random(fmts))
        for k, r in enumerate(rnd):
            out[k].append(r)
    return [np.concatenate(o) for o in out]


def _library(task, raws, fmts, engine):
    op = task["op"]
    xs = [Fixed.from_raw(np.array([int(v) for v in r], dtype=object) if r.dtype == object else r, f)
          for r, f in zip(raws, fmts)]
    with _engine(engine):
        if op == "cast":
            res = _fx.cast(xs[0], parse_format(task["to"]), task["mode"], task["overflow"])
        else:
            res = (BINARY.get(op) or UNARY[op])[0](*xs)
    return _tup(res.fmt), [int(v) for v in res.raw.reshape(-1).tolist()]


def _reference(task, raws, fmts):
    op, ts = task["op"], [_tup(f) for f in fmts]
    cols = [r.tolist() for r in raws]
    if op == "cast":
        to = _tup(parse_format(task["to"]))
        pairs = [R.op_cast(int(x), ts[0], to, task["mode"], task["overflow"]) for x in cols[0]]
    elif op in BINARY:
        fn = BINARY[op][1]
        pairs = [fn(int(x), ts[0], int(y), ts[1]) for x, y in zip(*cols)]
    else:
        fn = UNARY[op][1]
        pairs = [fn(int(x), ts[0]) for x in cols[0]]
    return (pairs[0][0] if pairs else None), [p[1] for p in pairs]


def run_chunk(spec, task, start, stop) -> dict:
    fmts = [parse_format(n) for n in task["formats"]]
    raws = operands(spec, task, start, stop)
    if spec.get("under_test"):
        extra = {k: task[k] for k in ("to", "mode", "overflow") if k in task}
        rf, got = load(spec["under_test"])(task["op"], raws, fmts, extra)
        got_fmt, got = _tup(rf), [int(v) for v in got]
    else:
        got_fmt, got = _library(task, raws, fmts, spec["engine"])
    if task.get("against", spec["against"]) == "microcode":
        other = [e for e in ENGINES if e != spec["engine"]][0]
        want_fmt, want = _library(task, raws, fmts, other)
    else:
        want_fmt, want = _reference(task, raws, fmts)
    bad = [i for i, (g, w) in enumerate(zip(got, want)) if g != w or got_fmt != want_fmt]
    failures = [{"case": start + i, "operands": [int(r[i]) for r in raws], "got": got[i],
                 "want": want[i], "got_format": _name(got_fmt), "want_format": _name(want_fmt)}
                for i in bad[:spec["max_failures"]]]
    return {"cases": stop - start, "mismatches": len(bad), "failures": failures,
            "result_format": _name(want_fmt)}


def _name(t):
    return None if t is None else format_name(FixedFormat(*t))


def merge_task(spec, task, results) -> dict:
    row = {k: task[k] for k in ("op", "formats", "to", "mode", "overflow") if k in task}
    row["result_format"] = next((r["result_format"] for r in results if r["result_format"]), None)
    return row

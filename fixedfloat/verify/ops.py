"""Campaign kind ``ops``: IEEE + - * / sqrt of ``FloatFormat``s, an engine against an
independent reference or against the other engine.

Tasks: every format x op x rounding mode x flush-to-zero setting.  The modes are
``fixedfloat.ROUNDING_MODES`` read at run time ("all"); a mode the references do not know,
or one that needs more than its name (a seeded mode such as "stochastic"), is skipped with a
note.  ``against``:

* ``"auto"``: numpy (``fixedfloat.reference.float_numpy``) for nearest-even without
  flush-to-zero on binary16/32/64, else ``"int"``;
* ``"numpy"``, ``"int"`` (``reference.float_int``, exact integers), ``"rational"``
  (``reference.float_rational``, Fractions); flush-to-zero through ``reference.float_ftz``;
* ``"microcode"``: the ``engine`` against the other engine, bits and cycles.

A NaN a Python reference gives ("nan") matches any NaN; numpy and the other engine are
compared bit for bit (the x86 NaN rule; except numpy float16's two-NaN add and mul, see
``reference.float_numpy``).  Cases: ``cases.exhaustive`` (``exhaustive``, formats
of at most 16 bits) or the TestFloat-style boundary pairs plus ``cases`` random operands.
"""
from __future__ import annotations

import numpy as np

from ..cycles import count_cycles
from ..engine import ENGINES, engine as _engine
from ..float_format import FloatFormat
from ..floating import Float, flush_to_zero, sqrt
from ..rounding import rounding as rounding_mode
from ..reference import float_ftz, float_int, float_numpy, float_rational
from . import cases as C
from .fields import SEEDED_MODES, common
from .formats import format_name, parse_format
from .hooks import load


U64 = np.uint64
OPS = ("add", "sub", "mul", "div", "sqrt")
AGAINST = ("auto", "numpy", "int", "rational", "microcode")
REFERENCES = {"int": float_int, "rational": float_rational}
EXHAUSTIVE_MAX_BITS = 16


_PUBLIC = {"add": lambda x, y: x + y, "sub": lambda x, y: x - y, "mul": lambda x, y: x * y,
           "div": lambda x, y: x / y, "sqrt": lambda x, y: sqrt(x)}


def normalize(spec: dict) -> dict:
    """Defaults filled in, names checked (ValueError naming the bad value)."""
    out = dict(spec)
    fmts = [parse_format(n) for n in out.get("formats", ["binary16"])]
    for f in fmts:
        if not isinstance(f, FloatFormat):
            raise ValueError(f"ops campaigns take float formats; {format_name(f)} is fixed point "
                             "(use the 'fixed' kind)")
        if out.get("exhaustive") and f.width > EXHAUSTIVE_MAX_BITS:
            raise ValueError(f"--exhaustive covers formats of at most {EXHAUSTIVE_MAX_BITS} bits; "
                             f"{format_name(f)} has {f.width} (use --cases N)")
    out["formats"] = [format_name(f) for f in fmts]
    ftz = out.get("ftz", "off")
    out["ftz"] = {"off": [False], "on": [True], "both": [False, True]}[ftz] if isinstance(ftz, str) \
        else [bool(v) for v in ftz]
    return common(out, OPS, AGAINST, "auto", 100_000)


def _against(spec, fmt, mode, ftz):
    a = spec["against"]
    if a == "auto":
        if mode == "half_even" and not ftz and float_numpy.has(fmt.exp_bits, fmt.man_bits):
            return "numpy"
        return "int"
    return a


def _mode_note(spec, fmt, mode, ftz, against):
    """Why this mode cannot be campaigned against ``against``, or None."""
    if mode in SEEDED_MODES:
        return f"rounding mode {mode!r} needs a caller-given seed: not campaigned"
    if against == "numpy":
        if mode != "half_even" or ftz or not float_numpy.has(fmt.exp_bits, fmt.man_bits):
            return "numpy is a reference for binary16/32/64 half_even without ftz only"
        return None
    if against == "microcode":
        return None
    ref = REFERENCES[against]
    one, three = fmt.bias << fmt.man_bits, ((fmt.bias + 1) << fmt.man_bits) | fmt.quiet_bit
    try:                                    # 1/3 rounds in every format
        ref.op("div", one, three, ref.Fmt(fmt.exp_bits, fmt.man_bits), mode)
    except (ValueError, KeyError):
        return f"reference {against!r} does not know rounding mode {mode!r}"
    return None


def plan(spec: dict):
    """(tasks, skipped) of a normalized spec."""
    tasks, skipped = [], []
    for name in spec["formats"]:
        fmt = parse_format(name)
        for op in spec["ops"]:
            arity = 1 if op == "sqrt" else 2
            if spec["exhaustive"]:
                n = (1 << fmt.width) ** arity
            else:
                n = C.pattern_cases(C.boundary(fmt), arity) + spec["cases"]
            for mode in spec["modes"]:
                for ftz in spec["ftz"]:
                    against = _against(spec, fmt, mode, ftz)
                    title = f"{op} {name} {mode} ftz={'on' if ftz else 'off'}"
                    note = _mode_note(spec, fmt, mode, ftz, against)
                    if note:
                        skipped.append({"task": title, "reason": note})
                        continue
                    tasks.append({"name": title, "op": op, "format": name, "mode": mode,
                                  "ftz": ftz, "against": against, "cases": n})
    return tasks, skipped


def operands(spec, task, start, stop):
    fmt = parse_format(task["format"])
    arity = 1 if task["op"] == "sqrt" else 2
    if spec["exhaustive"]:
        ops = C.exhaustive(start, stop, [1 << fmt.width] * arity)
        return tuple(o.astype(U64) for o in ops)
    return C.operands(start, stop, arity, C.boundary(fmt), C.float_random(fmt, arity),
                      spec["seed"], C.stable_key(task["name"]))


def evaluate(op, a, b, fmt, mode, ftz, engine):
    """The public ``Float`` operator on ``engine``: (result encodings, cycles)."""
    fa = Float.from_bits(a, fmt)
    fb = None if b is None else Float.from_bits(b, fmt)
    with _engine(engine), rounding_mode(mode), flush_to_zero(ftz), count_cycles() as c:
        r = _PUBLIC[op](fa, fb)
    return r.bits.astype(U64), c.cycles


def reference(task, a, b, fmt):
    """Reference encodings (uint64) and a mask of the cases where any NaN is right."""
    op, mode, against = task["op"], task["mode"], task["against"]
    if against == "numpy":
        return float_numpy.op(op, a, b, fmt.exp_bits, fmt.man_bits)
    ref = REFERENCES[against]
    e, m = fmt.exp_bits, fmt.man_bits
    f = ref.Fmt(e, m)
    al = a.tolist()
    bl = [None] * len(al) if b is None else b.tolist()
    if task["ftz"]:
        r = [float_ftz.op(ref, op, x, y, e, m, mode) for x, y in zip(al, bl)]
    else:
        r = [ref.op(op, x, y, f, mode) for x, y in zip(al, bl)]
    anynan = np.array([v == "nan" for v in r], dtype=bool)
    want = np.array([0 if v == "nan" else v for v in r], dtype=U64)
    return want, anynan


def run_chunk(spec, task, start, stop) -> dict:
    """Cases ``start..stop-1`` of ``task``: counts, the first failures, cycles."""
    fmt = parse_format(task["format"])
    op, mode, ftz = task["op"], task["mode"], task["ftz"]
    ops = operands(spec, task, start, stop)
    a, b = ops[0], (ops[1] if len(ops) > 1 else None)
    out = {}
    if spec.get("under_test"):
        got, cyc = np.asarray(load(spec["under_test"])(op, a, b, fmt, mode, ftz), U64), None
    else:
        got, cyc = evaluate(op, a, b, fmt, mode, ftz, spec["engine"])
        out["cycles"] = cyc
    if task["against"] == "microcode":
        other = [e for e in ENGINES if e != spec["engine"]][0]
        want, cyc_other = evaluate(op, a, b, fmt, mode, ftz, other)
        anynan = np.zeros(want.shape, bool)
        out["cycles_other"] = cyc_other
    else:
        want, anynan = reference(task, a, b, fmt)
    is_nan = (got & U64(fmt.sign_bit - 1)) > U64(fmt.inf_bits)
    bad = np.flatnonzero(np.where(anynan, ~is_nan, got != want))
    digits = -(-fmt.width // 4)
    hx = lambda v: f"0x{int(v):0{digits}x}"
    failures = []
    for i in bad[:spec["max_failures"]].tolist():
        failures.append({"case": start + i, "a": hx(a[i]), "b": None if b is None else hx(b[i]),
                         "got": hx(got[i]), "want": "nan" if anynan[i] else hx(want[i])})
    out.update({"cases": stop - start, "mismatches": int(bad.size), "failures": failures})
    return out


def merge_task(spec, task, results) -> dict:
    """Kind-specific fields of a task's row: the cycles (one value: they are data-independent;
    every value seen if not) and, against the other engine, whether they agree."""
    row = {k: task[k] for k in ("op", "format", "mode", "ftz", "against")}
    for key in ("cycles", "cycles_other"):
        seen = sorted({r[key] for r in results if r.get(key) is not None})
        if seen:
            row[key] = seen[0] if len(seen) == 1 else seen
    if "cycles_other" in row and "cycles" in row:        # (an under_test hook has no cycles)
        row["cycles_agree"] = row["cycles"] == row["cycles_other"]
    return row

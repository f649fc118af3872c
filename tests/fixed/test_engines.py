"""3./4. Both engines give identical bits and cycles; cycles never depend on data."""

from __future__ import annotations

import random

import numpy as np
import pytest

import fixedfloat as ff
import importlib
_engine = importlib.import_module("fixedfloat.engine")
from fixedfloat.reference import fixed_rational as R
from fxhelp import F, fmt_id, fx

LANES = 10_000
T_, F_ = True, False
ENGINE_PAIRS = [
    ((16, 8, T_), (16, 4, F_)),
    ((24, 0, F_), (8, 3, T_)),
    ((32, 16, T_), (32, 16, T_)),
    ((12, -2, T_), (20, 25, F_)),
]


@pytest.fixture(autouse=True)
def fresh_costs():
    """Forget cached costs so the fast engine derives its own each time."""
    _engine._cost_cache.clear()
    yield
    _engine._cost_cache.clear()


def raws(rng, t, n):
    lo, hi = R.lo_of(t), R.hi_of(t)
    edge = [v for v in (0, 1, -1, lo, hi, lo + 1, hi - 1) if lo <= v <= hi]
    return edge + [rng.randint(lo, hi) if i % 3 else rng.choice(edge) for i in range(n - len(edge))]


def all_ops(fa, fb):
    """(name, function of (a, b)) for every op on a format pair."""
    out = (max(fa[0], fb[0]) // 2 + 1, max(fa[1], fb[1]) - 1, True)
    ops = [
        ("add", lambda a, b: a + b), ("sub", lambda a, b: a - b), ("mul", lambda a, b: a * b),
        ("div", lambda a, b: a / b), ("mod", lambda a, b: a % b),
        ("min", ff.minimum), ("max", ff.maximum),
        ("lt", lambda a, b: a < b), ("le", lambda a, b: a <= b), ("gt", lambda a, b: a > b),
        ("ge", lambda a, b: a >= b), ("eq", lambda a, b: a == b), ("ne", lambda a, b: a != b),
        ("neg", lambda a, b: -a), ("abs", lambda a, b: abs(a)), ("sqrt", lambda a, b: ff.sqrt(a)),
        ("shl3", lambda a, b: a << 3), ("shr5", lambda a, b: a >> 5),
    ]
    for name, fn in (("add", ff.add), ("sub", ff.sub), ("mul", ff.mul), ("div", ff.div),
                     ("mod", ff.mod)):
        ops.append((f"{name}_out", lambda a, b, fn=fn: fn(a, b, out=F(out))))
    ops.append(("neg_out", lambda a, b: ff.neg(a, out=F(out))))
    ops.append(("abs_out", lambda a, b: ff.absolute(a, out=F(out))))
    target = (fa[0] // 2 + 1, fa[1] - 3, not fa[2])
    for mode in R.MODES:
        for ov in R.OVERFLOWS:
            ops.append((f"cast_{mode}_{ov}",
                        lambda a, b, m=mode, o=ov: a.cast(F(target), rounding=m, overflow=o)))
    return ops


def run(engine, fn, a, b):
    with ff.engine(engine), ff.count_cycles() as c:
        r = fn(a, b)
    bits = r.raw if isinstance(r, ff.Fixed) else np.asarray(r)
    fmt = r.fmt if isinstance(r, ff.Fixed) else None
    return bits, fmt, c.cycles, dict(c.by_micro)


@pytest.mark.parametrize("fa,fb", ENGINE_PAIRS, ids=[f"{fmt_id(a)}-{fmt_id(b)}" for a, b in ENGINE_PAIRS])
def test_engines_agree(fa, fb):
    rng = random.Random(fa[0] * 101 + fb[0])
    a, b = fx(raws(rng, fa, LANES), fa), fx(raws(rng, fb, LANES), fb)
    bad = []
    for name, fn in all_ops(fa, fb):
        fbits, ffmt, fcyc, fmic = run("fast", fn, a, b)       # fast first: derives its own cost
        mbits, mfmt, mcyc, mmic = run("microcode", fn, a, b)
        if ffmt != mfmt:
            bad.append(f"{name}: formats {ffmt} vs {mfmt}")
        if not np.array_equal(fbits, mbits):
            i = int(np.flatnonzero(fbits != mbits)[0])
            bad.append(f"{name}: bits differ, e.g. raws ({a.raw[i]}, {b.raw[i]}): "
                       f"fast {fbits[i]}, microcode {mbits[i]}")
        if fcyc != mcyc or fmic != mmic:
            bad.append(f"{name}: cycles fast {fcyc} vs microcode {mcyc}")
        if mcyc <= 0 and not (name.startswith("abs") and not fa[2]) and name != "shl0":
            bad.append(f"{name}: no cycles charged")
    assert not bad, "\n".join(bad)


def datasets(t, n, rng):
    lo, hi = R.lo_of(t), R.hi_of(t)
    sets = {"zeros": [0] * n, "max": [hi] * n, "ones": [1] * n if hi >= 1 else [0] * n,
            "mixed": raws(rng, t, n)}
    if t[2]:
        sets["min"] = [lo] * n
        sets["negative"] = [rng.randint(lo, -1) for _ in range(n)]
    return sets


@pytest.mark.parametrize("engine", ["fast", "microcode"])
@pytest.mark.parametrize("fa,fb", ENGINE_PAIRS[:3], ids=[f"{fmt_id(a)}-{fmt_id(b)}" for a, b in ENGINE_PAIRS[:3]])
def test_cycles_independent_of_data(fa, fb, engine):
    rng = random.Random(7)
    n = 256
    sa, sb = datasets(fa, n, rng), datasets(fb, n, rng)
    combos = [(x, y) for x in sa for y in sb]
    bad = []
    for name, fn in all_ops(fa, fb):
        seen = {}
        for x, y in combos:
            _, _, cyc, _ = run(engine, fn, fx(sa[x], fa), fx(sb[y], fb))
            seen.setdefault(cyc, []).append(f"{x}/{y}")
        # one lane, too: the cost does not depend on the number of lanes
        _, _, cyc1, _ = run(engine, fn, fx([0], fa), fx([0], fb))
        seen.setdefault(cyc1, []).append("single-lane")
        if len(seen) != 1:
            bad.append(f"{name}: cycles vary with data: " +
                       "; ".join(f"{c}: {v[:3]}" for c, v in seen.items()))
    assert not bad, "\n".join(bad)

"""Error measurement of binary32 kernels: exhaustive over a domain, or on a sample.

The measured set of a Spec (functions.py) is every binary32 value u in [lo, hi]
(both zeros included when 0 is inside), except that for symmetric specs only
[0, hi] is measured: the odd/even forms evaluate -u to exactly the negated/same bits
(every op is sign-symmetric under round-to-nearest-even), which
tests/fitting/test_kernels.py checks on a sample.

Error = fitting.ulp.ulp_error against spec.reference in float64 (ulp of the binade of
the exact value); relative error |y - f| / |f|.  Exhaustive runs are split into
chunks of CHUNK bit patterns, evaluated by a process pool and merged in chunk order,
so the result (including the mean) does not depend on scheduling.
"""
import multiprocessing as mp

import numpy as np

from . import kernels
from .functions import BY_NAME, f32_bits
from .ulp import inv_ulp32

F32 = np.float32
CHUNK = 1 << 22
SUB = 1 << 16


def segments(spec):
    """Measured bit-pattern ranges [start, stop) of spec (see module docstring)."""
    hi = f32_bits(spec.hi)
    if spec.symmetric:
        return [(0, hi + 1)]
    lo = float(spec.lo)
    if lo < 0:
        return [(0x80000000, 0x80000000 + f32_bits(-spec.lo) + 1), (0, hi + 1)]
    return [(f32_bits(spec.lo), hi + 1)]


def count(spec):
    return sum(b - a for a, b in segments(spec))


def stats(entries_y, f, x):
    """Per-entry (max ulp, argmax u bits, sum ulp, max rel, n) at points x with reference f."""
    inv = inv_ulp32(f)
    af = np.abs(f)
    out = []
    for y in entries_y:
        d = np.abs(y.astype(np.float64) - f)
        e = d * inv
        i = int(np.argmax(e))
        with np.errstate(divide="ignore", invalid="ignore"):
            rel = np.where(d == 0, 0.0, d / af)
        out.append((float(e[i]), int(x[i:i + 1].view(np.uint32)[0]), float(np.sum(e)),
                    float(np.max(rel)), len(x)))
    return out


def merge(a, b):
    """Merge two stats tuples; ties of the maximum keep the first."""
    if a is None:
        return b
    m, arg = (a[0], a[1]) if a[0] >= b[0] else (b[0], b[1])
    return (m, arg, a[2] + b[2], max(a[3], b[3]), a[4] + b[4])


def _chunk(task):
    name, entries, start, stop = task
    spec = BY_NAME[name]
    acc = [None] * len(entries)
    for a in range(start, stop, SUB):
        x = np.arange(a, min(a + SUB, stop), dtype=np.uint32).view(F32)
        f = spec.reference(x.astype(np.float64))
        ys = [kernels.evaluate(e, x) for e in entries]
        for k, s in enumerate(stats(ys, f, x)):
            acc[k] = merge(acc[k], s)
    return acc


def tasks(spec, entries):
    for a, b in segments(spec):
        for s in range(a, b, CHUNK):
            yield (spec.name, entries, s, min(s + CHUNK, b))


def exhaustive(jobs, processes=2):
    """jobs: list of (spec, [entry, ...]); returns per job a list of stats per entry."""
    all_tasks, owner = [], []
    for j, (spec, entries) in enumerate(jobs):
        for t in tasks(spec, entries):
            all_tasks.append(t)
            owner.append(j)
    results = [[None] * len(entries) for _, entries in jobs]
    ctx = mp.get_context("fork")
    with ctx.Pool(processes) as pool:
        for j, acc in zip(owner, pool.imap(_chunk, all_tasks, chunksize=1)):
            results[j] = [merge(r, s) for r, s in zip(results[j], acc)]
    return results


def sample(spec, n=1 << 20, seed=1998):
    """Deterministic sample of the measured set: strided + random + both ends of each
    segment (the ends, where the errors of these kernels peak, get 2^15 points each)."""
    rng = np.random.default_rng(seed)
    parts = []
    for a, b in segments(spec):
        share = max(1, int(n * (b - a) / count(spec)))
        parts.append(np.linspace(a, b - 1, share // 2).astype(np.uint64))
        parts.append(rng.integers(a, b, share // 2, dtype=np.uint64))
        parts.append(np.arange(a, min(b, a + (1 << 15)), dtype=np.uint64))
        parts.append(np.arange(max(a, b - (1 << 15)), b, dtype=np.uint64))
    bits = np.unique(np.concatenate(parts)).astype(np.uint32)
    return bits.view(F32)

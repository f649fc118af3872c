"""Error measurement of binary32 kernels: exhaustive over a domain, or on a sample.

The measured set of a Spec (functions.py) is every binary32 value u in [lo, hi]
(both zeros included when 0 is inside), except that for symmetric specs only
[0, hi] is measured: the odd/even forms evaluate -u to exactly the negated/same bits
(every op is sign-symmetric under round-to-nearest-even), which
tests/fitting/test_kernels.py checks on a sample.

Error = fitting.ulp.ulp_error against spec.reference in float64 (ulp of the binade of
the exact value); relative error |y - f| / |f|.  Exhaustive runs are split into
chunks of CHUNK bit patterns (each swept in slices of SUB), evaluated by a process
pool and merged in each job's chunk order, so the result does not depend on scheduling or
on the number of processes.  The sum behind the mean is exact: each ulp error is truncated
to a multiple of 2^-32 ulp and summed as integers (``exact_sum``), so no summation order
(numpy's pairwise blocking, SIMD width) can change it.
Chunks of specs with the same reference function and the same chunk start (atan and
atan_r: np.arctan on [0, 1/2]) are swept together, so f is computed once for both;
each spec still sees exactly its own slices, so its numbers are those of a lone sweep.
"""
import ctypes
import multiprocessing as mp

import numpy as np

from . import kernels, linalg
from .functions import BY_NAME, f32_bits
from .pcg64 import PCG64Stream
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


_SUM_SCALE = float(2 ** 32)


def exact_sum(e) -> float:
    """sum of the nonnegative float64 values e, each truncated to a multiple of 2^-32,
    computed exactly (Python integers) and rounded once to float64 (inf if any is inf).
    int64 parts while every value is below 2^30 and a slice has at most 2^22 lanes."""
    scaled = np.floor(np.asarray(e, dtype=np.float64) * _SUM_SCALE)
    if scaled.size and not scaled.max() < 2.0 ** 62:       # huge errors (or inf): exact ints
        return float(sum(int(v) for v in scaled.tolist())) / 2 ** 32 if np.isfinite(
            scaled).all() else float("inf")
    q = scaled.astype(np.int64)
    hi, lo = q >> 24, q & ((1 << 24) - 1)           # each part's sum fits in int64
    total = (int(hi.sum()) << 24) + int(lo.sum())
    return total / 2 ** 32


def stats(entries_y, f, x, below=None):
    """Per-entry (max ulp, argmax u bits, sum ulp, max rel, n) at points x with reference f.

    max rel is the max of d/|f| with 0 where d = 0: d/|f| is +0 there unless f = 0 too
    (NaN, which fmax skips; the initial 0 stands in for it), inf where only f = 0."""
    inv = inv_ulp32(f, below)
    af = np.abs(f)
    out = []
    for y in entries_y:
        d = np.abs(y.astype(np.float64) - f)
        e = d * inv
        i = int(np.argmax(e))
        with np.errstate(divide="ignore", invalid="ignore"):
            rel = np.fmax.reduce(d / af, initial=0.0)
        out.append((float(e[i]), int(x[i:i + 1].view(np.uint32)[0]), exact_sum(e),
                    float(rel), len(x)))
    return out


def merge(a, b):
    """Merge two stats tuples; ties of the maximum keep the first."""
    if a is None:
        return b
    m, arg = (a[0], a[1]) if a[0] >= b[0] else (b[0], b[1])
    return (m, arg, a[2] + b[2], max(a[3], b[3]), a[4] + b[4])


def _sweep(task):
    """Stats of several (entries, start, stop) members sharing one reference function
    and one start: f is computed once per SUB slice over the longest member; each
    member sees the slices [a, min(a + SUB, its stop)) exactly as an unfused task."""
    name, members = task
    spec = BY_NAME[name]
    start = members[0][1]
    stop = max(m[2] for m in members)
    accs = [[None] * len(m[0]) for m in members]
    for a in range(start, stop, SUB):
        x = np.arange(a, min(a + SUB, stop), dtype=np.uint32).view(F32)
        f = spec.reference(x.astype(np.float64))
        for (entries, _, m_stop), acc in zip(members, accs):
            if a >= m_stop:
                continue
            k = min(a + SUB, m_stop) - a
            xs, fs = x[:k], f[:k]
            ys = [kernels.evaluate(e, xs) for e in entries]
            for j, s in enumerate(stats(ys, fs, xs, spec.below(xs, fs))):
                acc[j] = merge(acc[j], s)
    return accs


def tasks(spec, entries):
    for a, b in segments(spec):
        for s in range(a, b, CHUNK):
            yield (spec.name, entries, s, min(s + CHUNK, b))


def fused_tasks(jobs):
    """Sweep tasks for jobs [(spec, entries)], with the chunks of specs sharing a
    reference function (the same object, e.g. atan and atan_r: np.arctan) and a chunk
    start merged into one sweep.  Returns [((name, members), [job index per member])]."""
    groups = {}
    order = []
    for j, (spec, entries) in enumerate(jobs):
        for name, ents, s, e in tasks(spec, entries):
            key = (id(spec.reference), s)
            if key not in groups:
                groups[key] = (name, [], [])
                order.append(key)
            groups[key][1].append((ents, s, e))
            groups[key][2].append(j)
    return [((groups[k][0], groups[k][1]), groups[k][2]) for k in order]


def tune_malloc():
    """Keep freed numpy work arrays in the heap (glibc): without this, every fresh
    array above 128 KiB is a new mmap whose pages fault on first touch, which cost more
    than the arithmetic.  No effect on any value; a no-op where mallopt is missing."""
    try:
        libc = ctypes.CDLL("libc.so.6")
        libc.mallopt(-3, 1 << 28)   # M_MMAP_THRESHOLD
        libc.mallopt(-1, 1 << 30)   # M_TRIM_THRESHOLD
    except (OSError, AttributeError):
        pass


class Pending:
    """Sweeps of jobs [(spec, entries)] submitted to a pool (or run in-process when
    pool is None); ``results()`` merges them in each job's chunk order, so the result
    does not depend on scheduling or on the number of processes."""

    def __init__(self, jobs, pool=None):
        self.jobs = jobs
        self.fused = fused_tasks(jobs)
        work = [t for t, _ in self.fused]
        if pool is None:
            self.outputs = [_sweep(t) for t in work]
        else:
            self.outputs = [pool.apply_async(_sweep, (t,)) for t in work]

    def results(self):
        per_job = [{} for _ in self.jobs]   # chunk start -> stats, per job
        for (task, owners), out in zip(self.fused, self.outputs):
            accs = out if isinstance(out, list) else out.get()
            for (_, s, _), j, acc in zip(task[1], owners, accs):
                per_job[j][s] = acc
        results = []
        for j, (spec, entries) in enumerate(self.jobs):
            res = [None] * len(entries)
            for _, _, s, _ in tasks(spec, entries):
                res = [merge(r, st) for r, st in zip(res, per_job[j][s])]
            results.append(res)
        return results


def exhaustive(jobs, processes=2, pool=None):
    """jobs: list of (spec, [entry, ...]); returns per job a list of stats per entry
    (see Pending).  ``pool``: an open fork pool to use instead of starting one."""
    tune_malloc()
    if pool is not None or processes <= 1:
        return Pending(jobs, pool).results()
    with mp.get_context("fork").Pool(processes) as p:
        return Pending(jobs, p).results()


def sample(spec, n=1 << 20, seed=1998):
    """Deterministic sample of the measured set: strided + random + both ends of each
    segment (the ends, where the errors of these kernels peak, get 2^15 points each).
    The random part is numpy's default_rng(seed).integers stream, fixed in fitting.pcg64 so
    that it cannot change with numpy's version."""
    rng = PCG64Stream(seed)
    parts = []
    for a, b in segments(spec):
        share = max(1, int(n * (b - a) / count(spec)))
        parts.append(linalg.linspace(float(a), float(b - 1), share // 2).astype(np.uint64))
        parts.append(rng.integers(a, b, share // 2))
        parts.append(np.arange(a, min(b, a + (1 << 15)), dtype=np.uint64))
        parts.append(np.arange(max(a, b - (1 << 15)), b, dtype=np.uint64))
    bits = np.unique(np.concatenate(parts)).astype(np.uint32)
    return bits.view(F32)

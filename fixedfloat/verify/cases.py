"""Case generation: which operands a campaign's case number ``i`` stands for.

Every case is a pure function of the campaign and its number, so any chunk of cases can be
rebuilt anywhere (a worker, a resumed run) with the same operands.

* Exhaustive: case ``i`` of a binary op over ``n`` encodings is ``(i // n, i % n)``; of a
  unary op, ``i``.
* TestFloat-style (not exhaustive): first every pair of the boundary patterns
  (``boundary``), then ``cases`` seeded random operands (``random_bits``) generated in
  blocks of ``RANDOM_BLOCK`` cases, block ``k`` from ``numpy.random.default_rng([seed, key,
  k])``: the operands do not depend on how the cases are chunked.
"""
from __future__ import annotations

import zlib

import numpy as np

from ..fixed_format import FixedFormat
from ..float_format import FloatFormat

U64 = np.uint64
RANDOM_BLOCK = 1 << 12


def stable_key(text: str) -> int:
    """A seed component from a task name, the same in every process (crc32)."""
    return zlib.crc32(text.encode())


# -- floating point ------------------------------------------------------------------------------
def boundary(fmt: FloatFormat) -> np.ndarray:
    """Boundary encodings: exponents at 0/1/2, around the bias and 2**(p+1),
    near the top, inf/NaN; significands 0, 1, 2, all ones, all ones - 1, the
    top bit, walking ones, runs of leading and trailing ones; both signs."""
    m, b, top = fmt.man_bits, fmt.bias, fmt.exp_mask
    p = fmt.precision
    exps = sorted({0, 1, 2, b - p - 1, b - 2, b - 1, b, b + 1, b + 2, b + p, b + p + 1,
                   top - 2, top - 1, top} & set(range(0, top + 1)))
    full = (1 << m) - 1
    sigs = {0, 1, 2, full, full - 1, 1 << (m - 1)}
    sigs |= {1 << k for k in range(0, m, 3)}
    sigs |= {full ^ ((1 << k) - 1) for k in range(1, m, 4)}
    sigs |= {(1 << k) - 1 for k in range(1, m, 4)}
    out = {(s << (fmt.width - 1)) | (e << m) | g for s in (0, 1) for e in exps for g in sigs}
    return np.array(sorted(out), dtype=U64)


def random_bits(rng, fmt: FloatFormat, n: int) -> np.ndarray:
    """Uniform bit patterns mixed with close exponents (cancellation), tiny and
    huge exponents (underflow / overflow)."""
    m, b, top = fmt.man_bits, fmt.bias, fmt.exp_mask
    hi = min(fmt.width, 63)
    raw = rng.integers(0, 1 << hi, n, dtype=np.uint64)
    if fmt.width == 64:
        raw |= rng.integers(0, 2, n, dtype=np.uint64) << U64(63)
    keep = raw & U64(fmt.sign_bit | ((1 << m) - 1))
    def at(lo, hi):                  # exponent fields in [lo, hi), clipped to the format's
        lo, hi = max(lo, 0), min(hi, top + 1)
        return keep | (rng.integers(lo, hi, n).astype(U64) << U64(m))
    k = rng.integers(0, 4, n)
    return np.choose(k, [raw, at(b - 12, b + 12), at(0, 24), at(top - 24, top + 1)]).astype(U64)


def blocks(seed: int, key: int, start: int, stop: int, make) -> list:
    """Random cases ``start..stop-1`` (numbering from 0): ``make(rng, n)`` returns a tuple of
    arrays of n cases for one block; the blocks covering the range, sliced to it."""
    parts = []
    for k in range(start // RANDOM_BLOCK, -(-stop // RANDOM_BLOCK)):
        arrays = make(np.random.default_rng([seed, key, k]), RANDOM_BLOCK)
        lo, hi = max(start - k * RANDOM_BLOCK, 0), min(stop - k * RANDOM_BLOCK, RANDOM_BLOCK)
        parts.append(tuple(a[lo:hi] for a in arrays))
    return [np.concatenate([p[j] for p in parts]) for j in range(len(parts[0]))]


def pattern_cases(patterns: np.ndarray, arity: int) -> int:
    """How many cases the boundary patterns give: every pair (binary) or each (unary)."""
    return len(patterns) ** arity


def exhaustive(start: int, stop: int, sizes) -> tuple:
    """Cases ``start..stop-1`` of every combination of ``range(n)`` for each n in ``sizes``
    (the first operand varies slowest), as int64 arrays."""
    i = np.arange(start, stop, dtype=np.int64)
    out = []
    for n in reversed(sizes[1:]):
        out.append(i % n)
        i = i // n
    return tuple([i] + out[::-1])


def total_exhaustive(sizes) -> int:
    t = 1
    for n in sizes:
        t *= n
    return t


def operands(start: int, stop: int, arity: int, patterns, random_make, seed: int, key: int):
    """Operand arrays of cases ``start..stop-1`` of a TestFloat-style task: the patterns'
    cases first, then random ones from ``random_make``."""
    i = np.arange(start, stop, dtype=np.int64)
    npat = pattern_cases(patterns, arity)
    out = []
    if start < npat:
        j = i[i < npat]
        if arity == 1:
            out.append((patterns[j],))
        else:
            out.append((patterns[j // len(patterns)], patterns[j % len(patterns)]))
    if stop > npat:
        out.append(tuple(blocks(seed, key, max(start, npat) - npat, stop - npat, random_make)))
    return tuple(np.concatenate([o[k] for o in out]) for k in range(arity))


def float_random(fmt: FloatFormat, arity: int):
    def make(rng, n):
        return tuple(random_bits(rng, fmt, n) for _ in range(arity))
    return make


# -- fixed point ---------------------------------------------------------------------------------
def fixed_boundary(fmt: FixedFormat) -> np.ndarray:
    """Raws at the ends and the middle of the range, and +-powers of two (object ints)."""
    lo, hi = fmt.min_raw, fmt.max_raw
    vals = {lo, lo + 1, lo + 2, -2, -1, 0, 1, 2, hi - 2, hi - 1, hi}
    vals |= {(1 << k) for k in range(fmt.size)} | {(1 << k) - 1 for k in range(fmt.size)}
    vals |= {-v for v in list(vals)}
    return np.array(sorted(v for v in vals if lo <= v <= hi), dtype=object)


def fixed_random(fmts):
    """``make`` for random raws of each format in ``fmts`` (uniform over the range)."""
    def make(rng, n):
        out = []
        for f in fmts:
            span = f.max_raw - f.min_raw + 1
            r = rng.integers(0, 1 << min(f.size, 63), n, dtype=np.uint64)
            if f.size == 64:
                r = r.astype(object) + (rng.integers(0, 2, n).astype(object) << 63)
            out.append(np.array([f.min_raw + int(v) % span for v in r], dtype=object))
        return tuple(out)
    return make

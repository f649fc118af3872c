"""Cache-sized blocks: the math functions on large arrays, evaluated a block of lanes at a time.

``blocked(fn)`` wraps an elementwise function of binary32 arguments (``fn(*args,
variant=...)``, every argument a ``Float`` or anything ``as_float32`` takes, broadcast
together).  On the fast engine, with no cycle counter or recording frame active, arrays of
more than ``BLOCK`` lanes are cut into blocks of ``BLOCK`` lanes, ``fn`` runs on each and the
results are put back in order and shape.  The bits are those of one call: every function in
``mathlib.FUNCTIONS`` computes each lane from that lane's arguments alone (SIMD; the fast
engine's per-lane fix-ups are per lane too), which tests/mathlib/test_blocks.py checks.
Anything else (the microcode engine, a cycle count, small arrays) calls ``fn`` once, so the
cycles charged are those of one SIMD program, as the paper counts them.

Why: a 1e6-lane evaluation keeps dozens of 8 MB temporaries, which do not fit the CPU's
caches; 2^16 lanes (0.5 MB per int64 array) run 2-9x faster per lane on this machine
(benchmarks/bench_math.py measures both sizes).
"""
from __future__ import annotations

import functools
import inspect

import numpy as np

import fixedfloat as ff
from fixedfloat.cycles import counting
from fixedfloat.engine import current_engine

from .polynomial import as_float32

#: lanes per block (fixedfloat.verify.math_sweep evaluates its chunks in blocks of this size too)
BLOCK = 1 << 16

__all__ = ["BLOCK", "blocked"]


def blocked(fn):
    """``fn`` evaluated in blocks of ``BLOCK`` lanes where that cannot change what it
    returns or charges (module docstring)."""
    arity = [p.name for p in inspect.signature(fn).parameters.values()].index("variant")

    @functools.wraps(fn)
    def run(*args, variant: str = "exact"):
        if len(args) > arity:                     # the variant given by position
            if len(args) > arity + 1:
                raise TypeError(f"{fn.__name__}() takes {arity} arguments and a variant, "
                                f"got {len(args)} positional arguments")
            args, variant = args[:arity], args[arity]
        if current_engine() != "fast" or counting():
            return fn(*args, variant=variant)
        xs = [as_float32(a) for a in args]
        bits = np.broadcast_arrays(*(x.bits for x in xs))
        shape = bits[0].shape
        n = int(np.prod(shape, dtype=np.int64))
        if n <= BLOCK:
            return fn(*args, variant=variant)
        flat = [b.reshape(-1) for b in bits]
        parts = [fn(*(ff.Float(b[i:i + BLOCK], ff.FLOAT32) for b in flat),
                    variant=variant).bits for i in range(0, n, BLOCK)]
        return ff.Float(np.concatenate(parts).reshape(shape), ff.FLOAT32)
    return run

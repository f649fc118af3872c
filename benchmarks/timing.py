"""Best-of-N wall-clock timing used by every benchmark."""

from __future__ import annotations

import time


def best_us(fn, repeat: int = 7, number: int = 3) -> float:
    """Best mean time of ``number`` calls of ``fn`` over ``repeat`` runs, in us."""
    fn()  # warm up (and derive any cached cycle costs)
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        for _ in range(number):
            fn()
        best = min(best, (time.perf_counter() - t) / number)
    return best * 1e6

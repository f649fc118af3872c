"""Deterministic chunks: each task's cases cut into ``chunk_size`` pieces, in task order.

A chunk is ``(task index, chunk index, start, stop)``; its id ``"t{task}.c{chunk}"`` names it
in checkpoints, failures and dask keys.  The chunking depends on the spec only (never on the
worker count), and results are merged in this order.
"""
from __future__ import annotations

from typing import NamedTuple


class Chunk(NamedTuple):
    task: int
    index: int
    start: int
    stop: int

    @property
    def id(self) -> str:
        return f"t{self.task}.c{self.index}"

    @property
    def cases(self) -> int:
        return self.stop - self.start


def split(tasks, chunk_size: int) -> list[Chunk]:
    """Every task's cases ``0..cases-1`` in chunks of at most ``chunk_size``, in order."""
    out = []
    for t, task in enumerate(tasks):
        n = task["cases"]
        for k, start in enumerate(range(0, n, chunk_size)):
            out.append(Chunk(t, k, start, min(start + chunk_size, n)))
    return out

"""What a worker runs: one chunk of one task, the same function in every backend."""
from __future__ import annotations

import json
import time

from .campaign import kind_module


def execute_chunk(spec: dict, task: dict, chunk) -> dict:
    """The kind's ``run_chunk`` on ``chunk`` (a ``chunking.Chunk`` or its tuple), as the JSON
    round trip of its result (what a checkpoint would give back), with its compute time
    under ``"timings"``."""
    _, _, start, stop = chunk
    t0 = time.perf_counter()
    result = kind_module(spec).run_chunk(spec, task, start, stop)
    result = json.loads(json.dumps(result, allow_nan=False))
    result["timings"] = {"chunk_s": time.perf_counter() - t0}
    return result

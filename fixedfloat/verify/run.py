"""Running a campaign: plan, chunk, execute on a backend, checkpoint, merge.

    from fixedfloat import verify
    result = verify.run({"kind": "ops", "formats": ["float<4,3>"], "exhaustive": True},
                        workers=2, checkpoint="run.ckpt")
    result.document["mismatches"], result.timings["wall_s"]
    verify.write("out/run.json", result)          # + run.md + run.timings.json

Chunks are submitted in chunk order, at most ``backend.slots`` at a time; each result is
checkpointed as it arrives.  A chunk whose worker died is submitted again (first in the
queue), at most ``max_attempts`` times in all.  With ``stop_at_first`` the run stops at the
first chunk, in chunk order, that has a mismatch: the chunks before it still run, those after
it are not merged, so even a stopped run's document does not depend on the worker count.
"""
from __future__ import annotations

import time
from collections import Counter, deque
from dataclasses import dataclass

from . import backends, report
from .campaign import fingerprint, kind_module, normalize
from .checkpoint import Checkpoint
from .chunking import split
from .progress import Progress


@dataclass
class Result:
    document: dict        # deterministic (report.py's schema)
    timings: dict         # wall-clock figures only

    @property
    def ok(self) -> bool:
        return self.document["ok"]

    def markdown(self) -> str:
        return report.markdown(self.document)


class ChunkFailed(RuntimeError):
    pass


def run(spec: dict, *, workers: int | None = None, dask: str | None = None, checkpoint=None,
        quiet: bool = True, stop_at_first: bool = False, max_chunks: int | None = None,
        max_attempts: int = 4) -> Result:
    """Run the campaign ``spec`` (``campaign.normalize``) and merge its document.

    ``workers``: local processes (default: all cores; 1 runs in this process); ``dask``:
    "tcp://HOST:PORT" or "local:N"; ``checkpoint``: a file to resume from and append to;
    ``quiet``: no progress bar; ``max_chunks``: run at most this many chunks now (the next
    ones in chunk order; with a checkpoint, a campaign then runs in slices), the document
    merging the chunks done so far (``complete`` false until all are)."""
    t_start = time.perf_counter()
    spec = normalize(spec)
    fp = fingerprint(spec)
    mod = kind_module(spec)
    tasks, skipped = mod.plan(spec)
    chunks = split(tasks, spec["chunk_size"])
    order = {c.id: i for i, c in enumerate(chunks)}
    ckpt = Checkpoint(checkpoint, spec, fp) if checkpoint else None
    results = {c.id: ckpt.done[c.id] for c in chunks if ckpt and c.id in ckpt.done}
    resumed = len(results)
    stop = None                                   # chunk-order index of the first failing chunk
    if stop_at_first:
        stop = min((order[i] for i, r in results.items() if r["mismatches"]), default=None)
    pending = deque(c for c in chunks if c.id not in results)
    if max_chunks is not None:
        pending = deque(list(pending)[:max_chunks])
    t_plan = time.perf_counter() - t_start
    backend = backends.make(workers, dask)
    t_backend = time.perf_counter() - t_start - t_plan
    bar = Progress(sum(c.cases for c in chunks), sum(results[i]["cases"] for i in results), quiet)
    inflight, attempts = {}, Counter()
    wait_s = ckpt_s = compute_s = 0.0
    lost = 0
    try:
        while pending or inflight:
            while pending and len(inflight) < backend.slots:
                c = pending.popleft()
                if stop is not None and order[c.id] > stop:
                    continue
                inflight[backend.submit(spec, tasks[c.task], c, attempts[c.id])] = c
            if not inflight:
                break
            t0 = time.perf_counter()
            done = backend.wait_any(list(inflight))
            wait_s += time.perf_counter() - t0
            for fut in sorted(done, key=lambda f: order[inflight[f].id]):
                c = inflight.pop(fut)
                t0 = time.perf_counter()
                try:
                    r = backend.result(fut)           # dask: fetched from the worker
                except Exception as e:
                    if not backend.lost(e):
                        raise ChunkFailed(f"chunk {c.id} of task {tasks[c.task]['name']!r} "
                                          f"(cases {c.start}..{c.stop - 1}) raised "
                                          f"{type(e).__name__}: {e}") from e
                    attempts[c.id] += 1
                    lost += 1
                    if attempts[c.id] >= max_attempts:
                        raise ChunkFailed(f"chunk {c.id} of task {tasks[c.task]['name']!r} lost "
                                          f"its worker {attempts[c.id]} times") from e
                    backend.recover(fut)
                    pending.appendleft(c)
                    continue
                wait_s += time.perf_counter() - t0
                compute_s += r.pop("timings", {}).get("chunk_s", 0.0)
                results[c.id] = r
                if ckpt:
                    t0 = time.perf_counter()
                    ckpt.add(c.id, r)
                    ckpt_s += time.perf_counter() - t0
                bar.update(c.cases)
                if stop_at_first and r["mismatches"] and (stop is None or order[c.id] < stop):
                    stop = order[c.id]
    finally:
        bar.close()
        t0 = time.perf_counter()
        backend.close()
        t_stop = time.perf_counter() - t0
        if ckpt:
            ckpt.close()
    t0 = time.perf_counter()
    merged = [c for c in (chunks if stop is None else chunks[:stop + 1]) if c.id in results]
    for r in results.values():
        r.pop("timings", None)
    doc = report.document(spec, fp, tasks, skipped, merged, results,
                          None if stop is None else chunks[stop].id, mod, len(chunks))
    merge_s = time.perf_counter() - t0
    wall = time.perf_counter() - t_start
    ran = len(results) - resumed
    timings = {"wall_s": wall, "plan_s": t_plan, "backend_start_s": t_backend,
               "backend_stop_s": t_stop, "wait_s": wait_s,
               "checkpoint_s": ckpt_s, "merge_s": merge_s, "compute_s": compute_s,
               "backend": backend.name, "workers": backend.workers, "chunks_run": ran,
               "chunks_resumed": resumed, "worker_losses": lost,
               "cases_per_s": doc["cases"] / wall if wall > 0 else None,
               # the runner's own work in this process (planning, submitting, checkpoints,
               # merging): wall time not spent computing chunks (serial), waiting for them or
               # starting and stopping workers
               "runner_s": (wall - compute_s) if backend.name == "serial"
               else (wall - wait_s - t_backend - t_stop),
               "parallel_efficiency": compute_s / (wall * backend.workers) if wall > 0 else None}
    timings["runner_share"] = timings["runner_s"] / wall if wall > 0 else None
    return Result(doc, timings)


def write(path, result: Result) -> None:
    """The document (``path``), its Markdown (``.md``) and timings (``.timings.json``)."""
    report.write(path, result.document, result.timings)

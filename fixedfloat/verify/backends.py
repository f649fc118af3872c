"""Where chunks run: in this process, on local worker processes, or on a dask.distributed
cluster.  No scheduler of our own: local processes are a ``concurrent.futures``
``ProcessPoolExecutor`` (spawned, so a worker starts clean); dask places and retries tasks
itself.

Each backend offers ``slots`` (chunks to keep in flight), ``submit``, ``wait_any``,
``result``, ``lost(exc)`` (did the chunk fail because its worker died?), ``recover`` and
``close``.  A chunk whose worker died is handed back to the runner, which submits it again:
the process pool is rebuilt first (a dead process breaks it); dask has already retried it
on other workers (``distributed.scheduler.allowed-failures``) before it reports
``KilledWorker``.
"""
from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os

from .worker import execute_chunk


class Serial:
    """Every chunk runs in this process, at submission."""

    name = "serial"
    workers = slots = 1

    def submit(self, spec, task, chunk, attempt=0):
        fut = cf.Future()
        try:
            fut.set_result(execute_chunk(spec, task, tuple(chunk)))
        except Exception as e:      # reported by result(), as from a worker
            fut.set_exception(e)
        return fut

    def wait_any(self, futures, timeout=None):
        return [f for f in futures if f.done()]

    def result(self, fut):
        return fut.result()

    def lost(self, exc) -> bool:
        return False

    def recover(self, fut):
        pass

    def close(self):
        pass


class LocalProcesses:
    """A ProcessPoolExecutor of ``workers`` spawned processes."""

    name = "processes"

    def __init__(self, workers: int):
        self.workers = workers
        self.slots = 2 * workers
        self._ctx = multiprocessing.get_context("spawn")
        self._generation = 0
        self._pool = self._new_pool()
        self._gen_of, self._last_generation = {}, None

    def _new_pool(self):
        return cf.ProcessPoolExecutor(max_workers=self.workers, mp_context=self._ctx)

    def submit(self, spec, task, chunk, attempt=0):
        fut = self._pool.submit(execute_chunk, spec, task, tuple(chunk))
        self._gen_of[fut] = self._generation
        return fut

    def wait_any(self, futures, timeout=None):
        done, _ = cf.wait(futures, timeout=timeout, return_when=cf.FIRST_COMPLETED)
        return list(done)

    def result(self, fut):
        self._last_generation = self._gen_of.pop(fut, None)
        return fut.result()

    def lost(self, exc) -> bool:
        return isinstance(exc, cf.process.BrokenProcessPool)

    def recover(self, fut):
        """A worker died: the pool is broken (all its futures fail); build a new one, once
        (``fut``'s result was just asked for: its pool generation is the last one seen)."""
        if self._last_generation == self._generation:
            self._pool.shutdown(wait=False, cancel_futures=True)
            self._generation += 1
            self._pool = self._new_pool()

    def close(self):
        self._pool.shutdown(wait=True, cancel_futures=True)


class Dask:
    """A dask.distributed client: ``tcp://HOST:PORT`` of a running scheduler, or ``local:N``
    for a LocalCluster of N single-threaded worker processes started (and stopped) here."""

    name = "dask"

    def __init__(self, address: str):
        try:
            import distributed
        except ImportError:
            raise RuntimeError("--dask needs dask.distributed: pip install -e '.[dask]'") from None
        self._d = distributed
        self._cluster = None
        if address.startswith("local:"):
            n = int(address.split(":", 1)[1] or os.cpu_count() or 1)
            self._cluster = distributed.LocalCluster(n_workers=n, threads_per_worker=1,
                                                     processes=True, dashboard_address=None)
            self.client = distributed.Client(self._cluster)
        else:
            self.client = distributed.Client(address)
        threads = sum(self.client.nthreads().values()) or 1
        self.workers = threads
        self.slots = 2 * threads

    def submit(self, spec, task, chunk, attempt=0):
        return self.client.submit(execute_chunk, spec, task, tuple(chunk), pure=False,
                                  key=f"verify-{chunk[0]}.{chunk[1]}-{attempt}-{id(self)}")

    def wait_any(self, futures, timeout=None):
        done, _ = self._d.wait(futures, timeout=timeout, return_when="FIRST_COMPLETED")
        return list(done)

    def result(self, fut):
        return fut.result()

    def lost(self, exc) -> bool:
        return isinstance(exc, self._d.KilledWorker)

    def recover(self, fut):
        pass

    def close(self):
        self.client.close()
        if self._cluster is not None:
            self._cluster.close()


def make(workers: int | None = None, dask: str | None = None):
    """The backend for ``--workers N`` (1: this process) or ``--dask ADDRESS``."""
    if dask:
        return Dask(dask)
    n = workers or os.cpu_count() or 1
    if n < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    return Serial() if n == 1 else LocalProcesses(n)

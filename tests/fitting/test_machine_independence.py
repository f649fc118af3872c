"""The polynomial data file regenerates identically under other BLAS kernels and thread counts.

Each run is a subprocess with its own OPENBLAS_CORETYPE / OPENBLAS_NUM_THREADS (OpenBLAS reads
them when it loads) re-deriving, with ``--check --chosen-only --no-measure``, the chosen exact
kernel and the fast kernel of one function of every fitted form (sin: odd, oddc; cos: cosw,
even; exp2: one, poly; log2: x15_xp, xp; ln: x_x2p, xp), and it must print ``identical``.
The full check (``python -m fitting --check``) covers the rest: the search rows and the
exhaustive measurements, whose code uses no BLAS at all.  Runs go two at a time (2 cores).
"""
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from itertools import product
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
KERNELS = ["Prescott", "Haswell", "SkylakeX"]
THREADS = ["1", "2"]
FUNCTIONS = "sin,cos,exp2,log2,ln"


def _check(coretype, threads):
    env = dict(os.environ, OPENBLAS_CORETYPE=coretype, OPENBLAS_NUM_THREADS=threads)
    cmd = [sys.executable, "-m", "fitting", "--check", "--chosen-only", "--no-measure",
           "--only", FUNCTIONS, "--processes", "1", "--quiet"]
    run = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=900)
    return run.stdout.strip(), run.stderr[-2000:]


def test_regeneration_identical_under_each_blas_kernel_and_thread_count():
    configs = list(product(KERNELS, THREADS))
    with ThreadPoolExecutor(2) as pool:
        results = list(pool.map(lambda c: _check(*c), configs))
    bad = [(c, out, err) for c, (out, err) in zip(configs, results) if out != "identical"]
    assert not bad, bad

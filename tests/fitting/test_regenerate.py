"""Regenerating one function reproduces its committed entries byte for byte, search rows and
exhaustive measurement included, under a BLAS kernel other than the machine's default (the full
file: `python -m fitting --check`, a few minutes)."""
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_regenerate_ln_identical_under_another_blas_kernel():
    env = dict(os.environ, OPENBLAS_CORETYPE="Prescott", OPENBLAS_NUM_THREADS="2")
    run = subprocess.run([sys.executable, "-m", "fitting", "--check", "--only", "ln",
                          "--processes", "1", "--quiet"], cwd=ROOT, env=env,
                         capture_output=True, text=True, timeout=900)
    assert run.stdout.strip() == "identical", run.stderr[-2000:]

"""Reports are golden data: the same bytes on every run and under another BLAS kernel.

A fast subset of the reports is written twice -- in this process, and in a subprocess under
another OpenBLAS kernel and thread count -- and every file they write must be identical,
except the NAME.timings.json files, which hold the wall-clock figures and nothing else
(reports/__main__.py).  `make report` writes them all; the slow ones (precision, pictures,
table1, mandelbrot) are compared the same way by hand before a release (see the README).
``index`` (the HTML page) runs last, over what the others wrote."""
import os
import subprocess
import sys
from pathlib import Path

from reports.__main__ import main as reports_main

ROOT = Path(__file__).resolve().parents[1]
NAMES = ["table2", "table3", "table4", "noise", "index"]


def _files(folder: Path) -> dict:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())
            if not p.name.endswith(".timings.json")}


def test_reports_identical_across_runs_and_blas_kernels(tmp_path):
    here, there = tmp_path / "here", tmp_path / "there"
    for name in NAMES:
        assert reports_main([name, "--out", str(here)]) == 0
    env = dict(os.environ, OPENBLAS_CORETYPE="Haswell", OPENBLAS_NUM_THREADS="1")
    code = ("import sys; from reports.__main__ import main; "
            f"sys.exit(max(main([n, '--out', {str(there)!r}]) for n in {NAMES!r}))")
    run = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env,
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr[-2000:]
    a, b = _files(here), _files(there)
    assert sorted(a) == sorted(b) and len(a) >= 2 * len(NAMES)
    assert [n for n in a if a[n] != b[n]] == []
    assert (here / "table4.timings.json").exists()      # the wall clock went to its own file

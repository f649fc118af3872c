"""A campaign SIGKILLed mid-run (the command line, its worker processes with it) and started
again with the same checkpoint finishes with the bytes of an uninterrupted run, and its
checkpoint holds every chunk exactly once."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
from campaigns import ALL_PAIRS

#: the command line of conftest.ALL_PAIRS
ARGS = ["ops", "--format", "float<4,3>", "--exhaustive", "--modes", "all", "--against",
        "microcode", "--chunk-size", str(ALL_PAIRS["chunk_size"]), "--quiet"]


def _cli(*extra, **kw):
    return subprocess.Popen([sys.executable, "-m", "fixedfloat.verify", *ARGS, *extra], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, **kw)


def _chunk_lines(path):
    return len(path.read_bytes().split(b"\n")) - 2 if path.exists() else 0


def test_resume_after_sigkill_equals_the_uninterrupted_run(tmp_path, all_pairs_serial_json):
    import fixedfloat
    modes = len(fixedfloat.ROUNDING_MODES) - len(fixedfloat.SEEDED_MODES)   # seeded: skipped
    chunks = modes * (4 * 65536 // ALL_PAIRS["chunk_size"] + 1)
    ckpt = tmp_path / "run.ckpt"
    victim = _cli("--workers", "2", "--checkpoint", str(ckpt), "--out", str(tmp_path / "never.json"),
                  start_new_session=True)
    deadline = time.monotonic() + 120
    while _chunk_lines(ckpt) < 5 and victim.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    os.killpg(victim.pid, signal.SIGKILL)          # the main process and its workers
    victim.wait()
    assert victim.returncode == -signal.SIGKILL, "the run ended before it could be killed"
    killed_at = _chunk_lines(ckpt)
    assert 5 <= killed_at < chunks and not (tmp_path / "never.json").exists()

    assert _cli("--workers", "2", "--checkpoint", str(ckpt), "--out", str(tmp_path / "resumed.json")).wait() == 0
    assert (tmp_path / "resumed.json").read_text() == all_pairs_serial_json

    timings = json.loads((tmp_path / "resumed.timings.json").read_text())
    assert timings["chunks_resumed"] >= killed_at - 1 and \
        timings["chunks_resumed"] + timings["chunks_run"] == chunks
    ids = [json.loads(line)["chunk"] for line in ckpt.read_text().splitlines()[1:]]
    assert len(ids) == len(set(ids)) == chunks

"""``under_test`` hooks for the runner's tests (imported by spawned workers: this directory is
on sys.path under pytest, and spawn hands sys.path to the children)."""
import os
import signal

import numpy as np

from fixedfloat.verify.ops import evaluate

#: the broken add: wrong in the last bit when a == BROKEN_A and b in BROKEN_B (float<4,3>:
#: 0x31 = 0.5625, b = 0x30..0x3f = 0.5 .. 0.97: finite normal sums)
BROKEN_A, BROKEN_B = 0x31, range(0x30, 0x40)


def broken_add(op, a, b, fmt, mode, ftz):
    got, _ = evaluate(op, a, b, fmt, mode, ftz, "fast")
    if op != "add":
        return got
    bad = (a == BROKEN_A) & (b >= BROKEN_B.start) & (b < BROKEN_B.stop)
    return np.where(bad, got ^ np.uint64(1), got)


#: the chunk whose worker dies: the first one with operand a == DIE_AT_A in its first case
DIE_AT_A = 0x80


def dies_once(op, a, b, fmt, mode, ftz):
    """The fast engine, except that the first process to reach the chunk starting at
    a == DIE_AT_A kills itself with SIGKILL (once: a marker file remembers)."""
    marker = os.environ["VERIFY_TEST_DIE_MARKER"]
    if int(a[0]) == DIE_AT_A and int(b[0]) == 0 and not os.path.exists(marker):
        open(marker, "w").close()
        os.kill(os.getpid(), signal.SIGKILL)
    return evaluate(op, a, b, fmt, mode, ftz, "fast")[0]

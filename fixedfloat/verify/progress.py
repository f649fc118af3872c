"""Progress: a tqdm bar (cases, cases/s, time left) when tqdm is installed, else a plain
line every ``PLAIN_EVERY_S`` seconds; nothing with ``quiet``.  Written to stderr."""
from __future__ import annotations

import sys
import time

PLAIN_EVERY_S = 10.0


class Progress:
    def __init__(self, total: int, initial: int = 0, quiet: bool = False, desc: str = "verify"):
        self.total, self.done, self.quiet = total, initial, quiet
        self._bar = None
        self._t0 = self._last = time.monotonic()
        self._start = initial
        if quiet:
            return
        try:
            from tqdm import tqdm
        except ImportError:
            tqdm = None
        if tqdm is not None:
            self._bar = tqdm(total=total, initial=initial, unit="case", unit_scale=True,
                             desc=desc, file=sys.stderr, smoothing=0.1, dynamic_ncols=True)

    def update(self, n: int) -> None:
        self.done += n
        if self._bar is not None:
            self._bar.update(n)
        elif not self.quiet and time.monotonic() - self._last >= PLAIN_EVERY_S:
            self._last = time.monotonic()
            print(self.line(), file=sys.stderr, flush=True)

    def line(self) -> str:
        dt = time.monotonic() - self._t0
        rate = (self.done - self._start) / dt if dt > 0 else 0.0
        left = (self.total - self.done) / rate if rate > 0 else float("inf")
        return (f"verify: {self.done}/{self.total} cases ({100 * self.done / max(self.total, 1):.1f}%), "
                f"{rate:.3g} cases/s, {left:.0f} s left")

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()

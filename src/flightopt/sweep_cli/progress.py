"""The sweep's progress line on a terminal: points done, rate, time left."""

from __future__ import annotations

import sys
import time


def _duration(seconds: float) -> str:
    if seconds < 60:
        return f"{seconds:.0f} s"
    if seconds < 3600:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


class Progress:
    """Redraws one line on stderr at most every `interval` seconds; silent when off."""

    def __init__(self, total: int, done: int = 0, enabled: bool = True, interval=0.2):
        self.total, self.done, self.enabled, self.interval = total, done, enabled, interval
        self._start_done = done
        self._start = time.perf_counter()
        self._drawn = 0.0

    def advance(self, points: int) -> None:
        self.done += points
        now = time.perf_counter()
        if self.enabled and (now - self._drawn >= self.interval or self.done >= self.total):
            self._drawn = now
            elapsed = now - self._start
            rate = (self.done - self._start_done) / elapsed if elapsed > 0 else 0.0
            left = (self.total - self.done) / rate if rate > 0 else float("inf")
            eta = _duration(left) if left != float("inf") else "?"
            share = self.done / self.total if self.total else 1.0
            sys.stderr.write(
                f"\r{self.done}/{self.total} points ({share:.0%})  {rate:,.0f} points/s  "
                f"ETA {eta}   "
            )
            sys.stderr.flush()

    def finish(self) -> None:
        if self.enabled:
            sys.stderr.write("\n")
            sys.stderr.flush()

"""A progress line for long runs: cells done / total and an ETA, only on a terminal."""

from __future__ import annotations

import sys
import time
from typing import TextIO

__all__ = ["Progress"]


class Progress:
    """Call :meth:`advance` as cells finish; prints nothing unless ``stream`` is a terminal."""

    def __init__(self, total: int, stream: TextIO | None = None) -> None:
        self.total = total
        self.done = 0
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = bool(getattr(self.stream, "isatty", lambda: False)())
        self._start = time.monotonic()

    def advance(self, cells: int, label: str = "") -> None:
        """Record ``cells`` more finished cells."""
        self.done += cells
        if not self.enabled:
            return
        elapsed = time.monotonic() - self._start
        eta = elapsed / self.done * (self.total - self.done) if self.done else 0.0
        bar = "#" * int(30 * self.done / max(self.total, 1))
        self.stream.write(f"\r[{bar:<30}] {self.done}/{self.total} cells, "
                          f"ETA {eta:4.0f} s {label[:30]:<30}")
        if self.done >= self.total:
            self.stream.write("\n")
        self.stream.flush()

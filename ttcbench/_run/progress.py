"""A progress line for long runs: cells and frames done, and an ETA, only on a terminal."""

from __future__ import annotations

import sys
import time
from typing import TextIO

__all__ = ["Progress"]


class Progress:
    """Call :meth:`advance` as cells finish and :meth:`frames` as frames are segmented.

    The bar and the ETA follow the frames (a sequence's frames are most of its time); prints
    nothing unless ``stream`` is a terminal.
    """

    def __init__(self, total: int, stream: TextIO | None = None, *,
                 frames: dict[str, int] | None = None) -> None:
        self.total = total
        self.done = 0
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = bool(getattr(self.stream, "isatty", lambda: False)())
        self._start = time.monotonic()
        self._frames_total = dict(frames or {})
        self._frames_done: dict[str, int] = {}

    def frames(self, sequence: str, n: int) -> None:
        """``n`` frames of ``sequence`` segmented so far."""
        self._frames_done[sequence] = n
        self._show(sequence)

    def advance(self, cells: int, label: str = "") -> None:
        """Record ``cells`` more finished cells (of sequence ``label``)."""
        self.done += cells
        if label in self._frames_total:
            self._frames_done[label] = self._frames_total[label]
        self._show(label)
        if self.enabled and self.done >= self.total:
            self.stream.write("\n")
            self.stream.flush()

    def _show(self, label: str) -> None:
        if not self.enabled:
            return
        total = sum(self._frames_total.values())
        done = sum(self._frames_done.values())
        share = done / total if total else self.done / max(self.total, 1)
        elapsed = time.monotonic() - self._start
        eta = elapsed / share * (1 - share) if share > 0 else 0.0
        frames = f", {done}/{total} frames" if total else ""
        bar = "#" * int(30 * share)
        self.stream.write(f"\r[{bar:<30}] {self.done}/{self.total} cells{frames}, "
                          f"ETA {eta:4.0f} s {label[:30]:<30}")
        self.stream.flush()

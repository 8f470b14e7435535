"""The progress of a tune on stderr: trials done of all, the study running, the time left."""

from __future__ import annotations

import sys
import time
from types import TracebackType

__all__ = ["TrialBar"]


class TrialBar:
    """One line, rewritten in place on a terminal (a line per study otherwise)."""

    def __init__(self, total: int) -> None:
        self.total, self.done, self.t0 = total, 0, time.perf_counter()
        self.tty = sys.stderr.isatty()
        self._last = ""

    def advance(self, study: str) -> None:
        """One trial of ``study`` finished."""
        self.done += 1
        spent = time.perf_counter() - self.t0
        left = spent / self.done * max(self.total - self.done, 0)
        line = (f"ttcbench: tune {self.done}/{self.total} trials ({study}), "
                f"{spent:.0f} s, about {left:.0f} s left")
        if self.tty:
            sys.stderr.write("\r" + line[:99].ljust(99))
            sys.stderr.flush()
        elif study != self._last:
            print(line, file=sys.stderr)
        self._last = study

    def __enter__(self) -> TrialBar:
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        if self.tty and self.done:
            sys.stderr.write("\n")

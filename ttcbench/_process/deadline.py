"""Time limits on plugin code: a segmenter's or a model's time on one sequence.

A limit is an interval timer (``SIGALRM``) whose handler raises :class:`CellTimeout` inside
the plugin's code, so a plugin stuck in Python (a loop, a sleep, a wait) fails its own cells
and the run goes on. It works in the main thread of a process (the serial runner and every
pool worker); where it cannot (a Dask worker thread) no limit applies, and a plugin stuck in
native code that never returns to Python is stopped by the pool, which kills its worker
(:mod:`ttcbench._run.pool`).
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from types import FrameType

__all__ = ["Budget", "CellTimeout", "auto_cell_timeout"]

#: the default limit: generous for any plugin that runs at all, finite for one that hangs
BASE_S, PER_FRAME_S = 60.0, 1.0


def auto_cell_timeout(frames: int) -> float:
    """The default limit of one plugin on a sequence of ``frames`` frames, s."""
    return BASE_S + PER_FRAME_S * frames


class CellTimeout(BaseException):
    """A plugin exceeded its time limit.

    A BaseException, so that a plugin's ``except Exception`` cannot swallow it.
    """


def _usable() -> bool:
    return hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread()


class Budget:
    """``seconds`` of plugin time on one sequence, spent over any number of calls.

    ``with budget.running():`` arms the timer for what is left; leaving it disarms the timer
    and books the time used. Without a limit (``seconds`` None) or outside the main thread it
    does nothing.
    """

    def __init__(self, seconds: float | None, what: str) -> None:
        self.seconds, self.what, self.left = seconds, what, seconds
        self.active = seconds is not None and _usable()

    def _expire(self, signum: int, frame: FrameType | None) -> None:
        raise CellTimeout(f"{self.what} timed out after {self.seconds:g} s "
                          "(raise the limit with --cell-timeout or run.cell_timeout_s)")

    @contextlib.contextmanager
    def running(self) -> Iterator[None]:
        """Run the body against what is left of the budget."""
        if not self.active or self.left is None:
            yield
            return
        if self.left <= 0:
            self._expire(signal.SIGALRM, None)
        previous = signal.signal(signal.SIGALRM, self._expire)
        signal.setitimer(signal.ITIMER_REAL, self.left)
        try:
            yield
        finally:
            remaining, _ = signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, previous)
            self.left = remaining if remaining > 0 else 0.0

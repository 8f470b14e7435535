"""A pool worker: ``python -m ttcbench._run.child PARENT_PID`` (see :mod:`._run.pool`).

Reads ``(index, SequenceJob)`` messages from stdin and answers on the original stdout with
``("frames", k)`` as frames are read (at most a few a second) and ``("done", JobResult)``;
everything else written to stdout (a plugin's prints) goes to stderr instead. Exits at the end
of its input, or when its parent dies: on Linux the kernel kills it at once
(``PR_SET_PDEATHSIG``), even while a plugin holds the GIL in native code; elsewhere, and as a
second guard, a watcher thread sees the re-parenting within half a second.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from collections.abc import Callable
from typing import Any

__all__ = ["main"]

#: least time between two progress messages, s
_PROGRESS_S = 0.25


def _die_with_parent(parent: int) -> None:
    """Ask the kernel to SIGKILL this process when its parent dies (Linux; else nothing).

    The watcher thread needs the GIL, which a plugin stuck in a C loop never gives up; the
    kernel's signal does not. The pool spawns its workers from the thread that waits for them,
    so the parent thread outlives them.
    """
    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes
        import signal

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)  # 1 = PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        return
    if os.getppid() != parent:  # the parent died before the request took effect
        os._exit(70)


def _watch_parent(parent: int) -> None:
    while True:
        time.sleep(0.5)
        if os.getppid() != parent:  # re-parented: the run is gone, so is this work
            os._exit(70)


class _Throttled:
    """``("frames", k)`` to the parent, at most every ``_PROGRESS_S``."""

    def __init__(self, replies: Any, send: Callable[[Any, Any], None]) -> None:
        self.replies, self.send, self.last = replies, send, 0.0

    def __call__(self, k: int) -> None:
        now = time.monotonic()
        if now - self.last >= _PROGRESS_S:
            self.last = now
            self.send(self.replies, ("frames", k))


def main(argv: list[str]) -> int:
    """Serve jobs until the input ends."""
    parent = int(argv[1]) if len(argv) > 1 else os.getppid()
    _die_with_parent(parent)
    threading.Thread(target=_watch_parent, args=(parent,), daemon=True).start()
    replies = os.fdopen(os.dup(sys.stdout.fileno()), "wb")
    os.dup2(sys.stderr.fileno(), sys.stdout.fileno())  # plugin prints never reach the pipe
    requests = sys.stdin.buffer

    import cv2

    from ttcbench._run.jobs import run_job
    from ttcbench._run.pool import read_message, write_message

    cv2.setNumThreads(1)
    while True:
        try:
            _index, job = read_message(requests)
        except EOFError:
            return 0
        write_message(replies, ("done", run_job(job, _Throttled(replies, write_message))))


if __name__ == "__main__":
    sys.exit(main(sys.argv))

"""Progress of a run on stderr: cells and frames, then scoring and the report as their own steps.

On a terminal a ``rich`` bar follows the frames (a sequence's frames are most of its time)
with the cells done and an ETA; elsewhere (CI logs, ``2> file``) one plain line every
``every_s`` seconds and one per step, so a long run is never silent.
"""

from __future__ import annotations

import sys
import time
from typing import Any, TextIO

__all__ = ["Progress"]


class Progress:
    """Progress of one run's cells and steps.

    Call :meth:`frames` as frames are segmented, :meth:`advance` as cells finish and
    :meth:`step` as the run moves to scoring and writing; :meth:`close` at the end.

    Parameters
    ----------
    total : int
        Cells of the run.
    stream : TextIO, optional
        Where to write (stderr).
    frames : dict, optional
        Frames per sequence, for the bar and the ETA.
    every_s : float
        Seconds between two plain lines when ``stream`` is not a terminal.
    """

    def __init__(self, total: int, stream: TextIO | None = None, *,
                 frames: dict[str, int] | None = None, every_s: float = 10.0) -> None:
        self.total = total
        self.done = 0
        self.stream = stream if stream is not None else sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.every_s = every_s
        self._start = time.monotonic()
        self._last_line = self._start
        self._frames_total = dict(frames or {})
        self._frames_done: dict[str, int] = {}
        self._bar: Any = None
        self._task: Any = None
        self._step = ""
        if self.tty:
            self._open_bar()

    def _open_bar(self) -> None:
        from rich.console import Console
        from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

        console = Console(file=self.stream, stderr=self.stream is sys.stderr)
        self._bar = Progress(TextColumn("{task.description}"), BarColumn(bar_width=30),
                             TextColumn("{task.fields[status]}"), TimeRemainingColumn(),
                             console=console, transient=False)
        self._bar_total = max(self._frames_sum(), 1)
        self._task = self._bar.add_task("cells", total=self._bar_total, status=self._status())
        self._bar.start()

    def _frames_sum(self) -> int:
        return sum(self._frames_total.values())

    def _status(self) -> str:
        total = self._frames_sum()
        frames = f", {sum(self._frames_done.values())}/{total} frames" if total else ""
        return f"{self.done}/{self.total} cells{frames}"

    def frames(self, sequence: str, n: int) -> None:
        """``n`` frames of ``sequence`` segmented so far."""
        self._frames_done[sequence] = n
        self._show()

    def advance(self, cells: int, label: str = "") -> None:
        """Record ``cells`` more finished cells (of sequence ``label``)."""
        self.done += cells
        if label in self._frames_total:
            self._frames_done[label] = self._frames_total[label]
        self._show()

    def step(self, name: str) -> None:
        """The run moved on to ``name`` (``scoring and summary plots``, ``report``)."""
        self._step = name
        elapsed = time.monotonic() - self._start
        if self._bar is not None:
            self._bar.update(self._task, completed=self._bar_total, status=self._status())
            self._bar.stop()
            self._bar = None
        self._line(f"{self._status()} in {elapsed:.0f} s; {name}")

    def close(self) -> None:
        """Stop the bar (the run is over, or failed)."""
        if self._bar is not None:
            self._bar.stop()
            self._bar = None

    def _show(self) -> None:
        if self._bar is not None:
            self._bar.update(self._task, completed=self._share() * self._bar_total,
                             status=self._status())
            return
        now = time.monotonic()
        if not self.tty and now - self._last_line >= self.every_s:
            self._line(f"{self._status()}, {now - self._start:.0f} s{self._eta()}")

    def _share(self) -> float:
        """The run's share done: frames read and cells finished count half each.

        A sequence's frames are read as it is segmented; its models may run on after.
        """
        cells = self.done / max(self.total, 1)
        total = self._frames_sum()
        return (sum(self._frames_done.values()) / total + cells) / 2 if total else cells

    def _eta(self) -> str:
        share = self._share()
        if share <= 0:
            return ""
        elapsed = time.monotonic() - self._start
        return f", about {elapsed / share * (1 - share):.0f} s of cells left"

    def _line(self, text: str) -> None:
        self._last_line = time.monotonic()
        self.stream.write(f"ttcbench: {text}\n")
        self.stream.flush()

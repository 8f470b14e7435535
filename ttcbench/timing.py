"""Frame timing: recorded timestamps mapped onto the nominal frame grid.

ttcbench's contract counts time in frames of one nominal rate (``Camera.fps``). A source that
knows when each image was taken (KITTI timestamps, bag messages, video presentation times)
maps its images onto that grid with :func:`frame_grid`:

- the nominal rate is the given ``fps``, else the median rate of the timestamps (robust to a
  few gaps and to jitter);
- image i goes to frame k_i = round((t_i - a) x fps), on a grid a + k / fps fitted to the
  timestamps (the offset a as the median residual, and with an inferred rate the rate too,
  by least squares), so that neither the first image's jitter nor a slightly wrong rate
  shifts later images into the wrong frame; frame 0 holds the first image;
- a frame no image maps to is a *gap*: the source yields ``None`` there (a missing
  measurement, which the models coast through);
- an image that maps to a frame already taken, or whose time goes backwards, is a *duplicate*
  and is dropped (the first image of a frame wins).

The run notes how many of each (:meth:`FrameGrid.notes`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from typing import TypeVar

import numpy as np
from numpy.typing import NDArray

from ttcbench._api.values import MAX_FPS, MIN_FPS
from ttcbench.errors import DataError

__all__ = ["FrameGrid", "frame_grid"]

T = TypeVar("T")

#: the longest gap, in nominal frames, before a recording is refused as not one sequence
MAX_GAP_FRAMES = 10_000


@dataclass(frozen=True)
class FrameGrid:
    """Where each recorded image goes on the nominal frame grid.

    Attributes
    ----------
    fps : float
        Nominal frames per second.
    start_s : float
        Time of frame 0 (the first image), seconds on the recording's clock.
    slots : tuple of int or None
        For every nominal frame, the index of the recorded image shown there, or None (gap).
    duplicates : int
        Images dropped because their frame was already taken or their time went backwards.
    """

    fps: float
    start_s: float
    slots: tuple[int | None, ...]
    duplicates: int

    def __len__(self) -> int:
        return len(self.slots)

    @property
    def gaps(self) -> int:
        """Frames without an image."""
        return sum(s is None for s in self.slots)

    @property
    def times_s(self) -> NDArray[np.float64]:
        """Nominal time of every frame, seconds on the recording's clock."""
        return self.start_s + np.arange(len(self.slots)) / self.fps

    def place(self, recorded: Iterable[T]) -> Iterator[T | None]:
        """Stream the recorded items (in recording order) onto the grid.

        Yields one value per nominal frame: the item shown there, or None in a gap;
        dropped duplicates are skipped (read, not yielded). Pass cheap items (messages, file
        names) and decode what is yielded, so that nothing dropped is decoded.
        """
        slots, k = self.slots, 0
        for i, item in enumerate(recorded):
            while k < len(slots) and slots[k] is None:
                yield None
                k += 1
            if k == len(slots):
                return
            if slots[k] == i:
                yield item
                k += 1

    def notes(self) -> list[str]:
        """What the mapping did, for the run's notes (empty when every image fitted)."""
        out = []
        if self.gaps:
            out.append(f"{self.gaps} of {len(self)} frames missing in the recording at "
                       f"{self.fps:g} fps (gaps: missing measurements)")
        if self.duplicates:
            out.append(f"{self.duplicates} duplicate or out-of-order images dropped")
        return out


def _median_fps(times: NDArray[np.float64]) -> float:
    steps = np.diff(times)
    steps = steps[steps > 0]
    if steps.size == 0:
        raise DataError("frame timing: timestamps do not increase; cannot infer the frame "
                        "rate (give 'fps')")
    return float(1.0 / np.median(steps))


def frame_grid(times_s: Sequence[float] | NDArray[np.float64], fps: float | None = None
               ) -> FrameGrid:
    """Map recorded image times (seconds, any origin) onto the nominal grid.

    Parameters
    ----------
    times_s : sequence of float
        The time of every recorded image, in recording order.
    fps : float, optional
        The nominal rate; default: the median rate of ``times_s``.

    Raises
    ------
    DataError
        No images, non-finite times, no rate to be had, or a rate outside a camera's
        (``MIN_FPS`` to ``MAX_FPS``: a clock in the wrong unit).
    """
    fps_given = fps
    times = np.asarray(times_s, dtype=float)
    if times.size == 0:
        raise DataError("frame timing: the recording has no images")
    if not np.isfinite(times).all():
        raise DataError("frame timing: timestamps must be finite numbers")
    if fps is None:
        fps = _median_fps(times) if times.size > 1 else 1.0
    if not (math.isfinite(fps) and fps > 0):
        raise DataError(f"frame timing: 'fps' must be > 0 (got {fps})")
    slot_of, offset, fps = _fit_grid(times, float(fps), fit_rate=fps_given is None)
    if not MIN_FPS <= fps <= MAX_FPS:  # a clock in another unit (ns read as s, or ms)
        raise DataError(f"frame timing: the timestamps give {fps:g} fps, not a camera's rate "
                        f"({MIN_FPS:g} to {MAX_FPS:g}); check their unit or give 'fps'")
    last = int(slot_of.max())
    if last >= MAX_GAP_FRAMES * max(times.size, 1):
        raise DataError(f"frame timing: {times.size} images span {last + 1} frames at "
                        f"{fps:g} fps; the timestamps are not one recording")
    slots: list[int | None] = [None] * (last + 1)
    duplicates, newest = 0, -1
    for i, k in enumerate(slot_of.tolist()):
        if k <= newest:  # also an image older than the first (k < 0)
            duplicates += 1
            continue
        slots[k], newest = i, k
    return FrameGrid(fps=fps, start_s=offset, slots=tuple(slots), duplicates=duplicates)


def _fit_grid(times: NDArray[np.float64], fps: float, fit_rate: bool
              ) -> tuple[NDArray[np.int64], float, float]:
    """Frame of every image, time of frame 0 and the rate, on a grid fitted to ``times``.

    The first assignment counts frames step by step (each step's length in periods, rounded):
    a rate that is slightly off (the median of jittery steps) then cannot drift images into
    the wrong frame over a long recording, as one global rounding would. The grid is then
    fitted to the assignment and the images placed on it.
    """
    steps = np.maximum(np.rint(np.diff(times) * fps), 0).astype(np.int64)
    slot_of = np.concatenate([[0], np.cumsum(steps)])
    offset = float(times[0])
    for _ in range(3):
        # the first image of each frame only: duplicates would bias the fit
        first = np.r_[True, slot_of[1:] > np.maximum.accumulate(slot_of)[:-1]]
        if fit_rate and first.sum() >= 3:
            slope, _ = np.polyfit(slot_of[first], times[first], 1)
            if slope > 0:
                fps = float(1.0 / slope)
        offset = float(np.median(times - slot_of / fps))
        slot_of = np.rint((times - offset) * fps).astype(np.int64)
    base = int(slot_of[0])  # frame 0 is the first image's
    return slot_of - base, offset + base / fps, fps

"""A segmenter that measures candidates inside a tracked search window."""

from __future__ import annotations

import abc
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ttcbench import Detection, Segmenter

from .tracker import Box, Tracker, TrackingParams

__all__ = ["Candidate", "TrackedSegmenter", "touches_image_border"]


class Candidate(NamedTuple):
    """A region a segmenter found: its box and area in image pixels, its size and border flag."""

    box: Box
    area: float
    size: float
    touches_border: bool


def touches_image_border(x: int, y: int, w: int, h: int, shape: tuple[int, ...]) -> bool:
    """The pixel box (x, y, w, h) touches the border of the *image* (never of a window)."""
    return x <= 0 or y <= 0 or x + w >= shape[1] or y + h >= shape[0]


class TrackedSegmenter(Segmenter, abc.ABC):
    """Segment only inside the tracker's search window and keep to the tracked obstacle.

    Subclasses implement :meth:`candidates` for one window; the :class:`Tracker` (see
    :mod:`ttcbench_segmenters.tracker`) chooses among them. ``target.roi`` is the initial
    search region (and, with ``track: false``, the region of every frame). Frames too small
    to segment give None, never an exception.
    """

    params: TrackingParams

    def reset(self) -> None:
        """Forget the track."""
        roi = self.target.roi
        initial = Box(*(float(v) for v in roi)) if roi is not None else None
        self.tracker = Tracker(self.params, initial)

    @abc.abstractmethod
    def candidates(self, frame: NDArray[np.uint8],
                   window: tuple[int, int, int, int]) -> list[Candidate]:
        """Regions found inside ``window`` = (x0, y0, x1, y1) of ``frame``, image coordinates.

        A segmenter may look at pixels around the window for context (a local threshold).
        """

    def segment(self, frame: NDArray[np.uint8]) -> Detection | None:
        """Detect the tracked obstacle in the search window, or None."""
        if frame.ndim != 3 or frame.shape[2] != 3 or min(frame.shape[:2]) < 3:
            return None
        region = self.tracker.search_region(frame.shape)
        x0, y0, x1, y1 = region.window(frame.shape)
        found: list[Candidate] = []
        if x1 - x0 >= 3 and y1 - y0 >= 3:
            found = self.candidates(frame, (x0, y0, x1, y1))
        i = self.tracker.choose([c.box for c in found], [c.area for c in found], region,
                                [c.touches_border for c in found])
        if i is None:
            self.tracker.update(None)
            return None
        c = found[i]
        self.tracker.update(c.box)
        return Detection(bbox=(c.box.x, c.box.y, c.box.w, c.box.h), area=c.area, size=c.size,
                         touches_border=c.touches_border)

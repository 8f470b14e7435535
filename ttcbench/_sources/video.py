"""The ``video`` source: a video file decoded with OpenCV, streamed frame by frame.

Frame times are the presentation timestamps, mapped onto the grid of the nominal rate
(:mod:`ttcbench.timing`): a variable-rate or damaged file's gaps become missing frames.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from ttcbench._api.interfaces import Source
from ttcbench._api.params import Params
from ttcbench._api.values import Camera, GroundTruth
from ttcbench._sources.gtcsv import read_ground_truth
from ttcbench._sources.imageio import to_bgr8
from ttcbench.errors import DataError
from ttcbench.timing import FrameGrid, frame_grid

__all__ = ["VideoSource"]

_AV_LOG_QUIET = -8


class VideoParams(Params):
    """The video file and its camera."""

    path: str = Field(description="video file, relative to the config file")
    fps: float | None = Field(None, gt=0, description="frames per second; default: the file's")
    focal_px: float | None = Field(None, gt=0, description="focal length in pixels")
    ground_truth: str | None = Field(None, description="ground-truth CSV")


def _grid(stamps: list[float], fps: float) -> FrameGrid:
    """The frames on the nominal grid by their presentation times.

    A container without usable times (all zero, or not increasing) is read frame by frame.
    """
    t = np.asarray(stamps)
    if len(t) > 1 and np.all(np.diff(t) >= 0) and t[-1] > t[0]:
        return frame_grid(t, fps)
    return FrameGrid(fps=fps, start_s=0.0, slots=tuple(range(len(t))), duplicates=0)


class VideoSource(Source):
    """A video file read with OpenCV, streamed frame by frame onto its timestamps' grid."""

    name = "video"
    Params = VideoParams
    params: VideoParams
    path_param = "path"

    def __init__(self, base_dir: Any = ".", **params: Any) -> None:
        super().__init__(base_dir, **params)
        p = self.params
        self.path = self.resolve(p.path)
        if not self.path.is_file():  # also keeps OpenCV from reading 'img%03d.png' as a pattern
            raise DataError(f"video source: no such file '{self.path}'")
        # FFmpeg writes its own lines to the process's stderr ("moov atom not found") before
        # the one line that names the file; the level is read when the backend starts
        os.environ.setdefault("OPENCV_FFMPEG_LOGLEVEL", str(_AV_LOG_QUIET))
        cap = cv2.VideoCapture(str(self.path))
        try:
            if not cap.isOpened():
                raise DataError(f"video source: cannot open '{self.path}' (damaged, or not a "
                                "video OpenCV's FFmpeg reads; OPENCV_FFMPEG_LOGLEVEL=16 shows "
                                "FFmpeg's reason)")
            file_fps = cap.get(cv2.CAP_PROP_FPS)
            w, h = int(cap.get(cv2.CAP_PROP_FRAME_WIDTH)), int(cap.get(cv2.CAP_PROP_FRAME_HEIGHT))
            stamps: list[float] = []
            while cap.grab():  # the container's frame count is unreliable: count for real
                stamps.append(cap.get(cv2.CAP_PROP_POS_MSEC) / 1000.0)
        finally:
            cap.release()
        if not stamps:
            raise DataError(f"video source: '{self.path}' has no decodable frames")
        fps = p.fps or (file_fps if file_fps and file_fps > 0 else None)
        if fps is None or p.focal_px is None:
            key = "fps" if fps is None else "focal_px"
            raise DataError(f"video source '{self.path}': '{key}' is required")
        # the file's own rate lays the grid; a given fps only labels the seconds columns
        self.grid = _grid(stamps, float(file_fps) if file_fps and file_fps > 0 else float(fps))
        self._recorded = len(stamps)
        self._camera = Camera(focal_px=p.focal_px, fps=float(fps), width=w, height=h)
        gt_path = self.resolve(p.ground_truth) if p.ground_truth else None
        self._gt = read_ground_truth(gt_path, len(self.grid)) if gt_path else None

    @property
    def camera(self) -> Camera:
        """Camera from the parameters and the file's frame rate."""
        return self._camera

    def __len__(self) -> int:
        return len(self.grid)

    def frames(self) -> Iterator[NDArray[np.uint8] | None]:
        """Decode the frames onto the nominal grid (None in gaps of the timestamps)."""
        cap = cv2.VideoCapture(str(self.path))
        try:
            for frame in self.grid.place(cap.read()[1] for _ in range(self._recorded)):
                yield None if frame is None else to_bgr8(frame)
        finally:
            cap.release()

    def missing_frames(self) -> int:
        """The gaps of the frame grid (see :meth:`notes`)."""
        return self.grid.gaps

    def notes(self) -> list[str]:
        """Gaps and duplicates in the presentation timestamps."""
        return self.grid.notes()

    def ground_truth(self) -> GroundTruth | None:
        """The ground-truth CSV, if given."""
        return self._gt

    def fingerprint(self) -> dict[str, Any]:
        """Parameters plus the file's size and mtime."""
        return {**super().fingerprint(), "file": self.file_facts([self.path])[0]}

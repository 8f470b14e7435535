"""The ``video`` source: a video file decoded with OpenCV, streamed frame by frame."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from ttcbench._api.interfaces import Source
from ttcbench._api.params import Params
from ttcbench._api.values import Camera, GroundTruth
from ttcbench._sources.folder import _resolve
from ttcbench._sources.gtcsv import read_ground_truth
from ttcbench._sources.imageio import to_bgr8
from ttcbench.errors import DataError

__all__ = ["VideoSource"]


class VideoParams(Params):
    """The video file and its camera."""

    path: str = Field(description="video file, relative to the config file")
    fps: float | None = Field(None, gt=0, description="frames per second; default: the file's")
    focal_px: float | None = Field(None, gt=0, description="focal length in pixels")
    ground_truth: str | None = Field(None, description="ground-truth CSV")


class VideoSource(Source):
    """A video file read with OpenCV, streamed frame by frame."""

    name = "video"
    Params = VideoParams
    params: VideoParams
    path_param = "path"

    def __init__(self, base_dir: Any = ".", **params: Any) -> None:
        super().__init__(base_dir, **params)
        p = self.params
        self.path = _resolve(self.base_dir, p.path)
        cap = cv2.VideoCapture(str(self.path))
        try:
            if not cap.isOpened():
                raise DataError(f"video source: cannot open '{self.path}'")
            file_fps = cap.get(cv2.CAP_PROP_FPS)
            w, h = int(cap.get(cv2.CAP_PROP_FRAME_WIDTH)), int(cap.get(cv2.CAP_PROP_FRAME_HEIGHT))
            n = 0
            while cap.grab():  # the container's frame count is unreliable: count for real
                n += 1
        finally:
            cap.release()
        if n == 0:
            raise DataError(f"video source: '{self.path}' has no decodable frames")
        fps = p.fps or (file_fps if file_fps and file_fps > 0 else None)
        if fps is None or p.focal_px is None:
            key = "fps" if fps is None else "focal_px"
            raise DataError(f"video source '{self.path}': '{key}' is required")
        self._n = n
        self._camera = Camera(focal_px=p.focal_px, fps=float(fps), width=w, height=h)
        gt_path = _resolve(self.base_dir, p.ground_truth) if p.ground_truth else None
        self._gt = read_ground_truth(gt_path, n) if gt_path else None

    @property
    def camera(self) -> Camera:
        """Camera from the parameters and the file's frame rate."""
        return self._camera

    def __len__(self) -> int:
        return self._n

    def frames(self) -> Iterator[NDArray[np.uint8] | None]:
        """Decode the frames in order."""
        cap = cv2.VideoCapture(str(self.path))
        try:
            for _ in range(self._n):
                ok, frame = cap.read()
                yield to_bgr8(frame) if ok and frame is not None else None
        finally:
            cap.release()

    def ground_truth(self) -> GroundTruth | None:
        """The ground-truth CSV, if given."""
        return self._gt

    def fingerprint(self) -> dict[str, Any]:
        """Parameters plus the file's size and mtime."""
        st = self.path.stat()
        return {**super().fingerprint(), "file": (self.path.name, st.st_size, st.st_mtime_ns)}

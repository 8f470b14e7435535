"""The ``contour`` segmenter: intensity threshold, contours, the tracked obstacle's region."""

from __future__ import annotations

import math
from typing import Any, Literal

import cv2
import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from ttcbench import Target

from .regions import Dimension, clean_mask, robust_extent
from .tracked import Candidate, TrackedSegmenter, touches_image_border
from .tracking import Box, TrackingParams

__all__ = ["ContourParams", "ContourSegmenter"]


class ContourParams(TrackingParams):
    """Options of the ``contour`` segmenter."""

    threshold: Literal["adaptive", "otsu"] = Field(
        "adaptive", description="adaptive (local mean, robust to uneven light) or global Otsu")
    polarity: Literal["dark", "light"] = Field(
        "dark", description="the obstacle is darker (dark) or lighter than its surroundings")
    block_frac: float = Field(0.3, gt=0, le=1,
                              description="adaptive block size, fraction of the shorter side")
    offset: float = Field(25.0, ge=0, le=255,
                          description="adaptive: grey levels beyond the local mean")
    blur_px: int = Field(5, ge=0, le=31, description="Gaussian blur before thresholding, 0 = off")
    open_px: int = Field(5, ge=0, le=31, description="opening kernel (cuts thin links)")
    min_area_frac: float = Field(0.0005, ge=0, lt=1, description="smallest region, of the image")
    dimension: Dimension = Field("height", description="measured size: height, width, sqrt_area")


def _odd(n: float) -> int:
    k = max(round(n), 3)
    return k if k % 2 else k + 1


class ContourSegmenter(TrackedSegmenter):
    """Grey-level threshold, external contours, the tracked obstacle's contour.

    For obstacles that colour cannot separate. Inside the tracker's search window (see
    :mod:`ttcbench_segmenters.tracking`; with half a threshold block of context around it), the
    frame is converted to grey, blurred and thresholded (adaptive local mean by default, which
    tolerates uneven lighting, or Otsu); the mask is opened to cut thin links, and each
    external contour is filled. The tracker picks the contour that continues the track (at
    acquisition: the largest, weighted toward the centre of ``target.roi`` or the image). Its
    size is the mean of the per-row (``width``) or per-column (``height``) extents within
    1.5 px of their median (sub-pixel, robust to supports, shadows and floor texture merged at
    its sides), or ``sqrt_area``.
    """

    name = "contour"
    Params = ContourParams
    params: ContourParams

    def __init__(self, target: Target | None = None, **params: Any) -> None:
        super().__init__(target, **params)

    def _mask(self, grey: NDArray[np.uint8], block: int) -> NDArray[np.uint8]:
        p = self.params
        if p.blur_px > 1:
            grey = np.asarray(cv2.GaussianBlur(grey, (_odd(p.blur_px), _odd(p.blur_px)), 0),
                              np.uint8)
        inv = cv2.THRESH_BINARY_INV if p.polarity == "dark" else cv2.THRESH_BINARY
        if p.threshold == "otsu":
            _, mask = cv2.threshold(grey, 0, 255, inv + cv2.THRESH_OTSU)
        else:
            # OpenCV compares with (local mean - C): C > 0 finds dark, C < 0 light regions
            c = p.offset if p.polarity == "dark" else -p.offset
            mask = cv2.adaptiveThreshold(grey, 255, cv2.ADAPTIVE_THRESH_MEAN_C, inv, block, c)
        return clean_mask(np.asarray(mask, np.uint8), p.open_px, 0)

    def candidates(self, frame: NDArray[np.uint8],
                   window: tuple[int, int, int, int]) -> list[Candidate]:
        """Every large enough external contour inside the window."""
        ih, iw = frame.shape[:2]
        block = _odd(self.params.block_frac * min(ih, iw))
        x0, y0, x1, y1 = window
        pad = block // 2 if self.params.threshold == "adaptive" else 0
        cx0, cy0 = max(x0 - pad, 0), max(y0 - pad, 0)
        cx1, cy1 = min(x1 + pad, iw), min(y1 + pad, ih)
        grey = np.asarray(cv2.cvtColor(frame[cy0:cy1, cx0:cx1], cv2.COLOR_BGR2GRAY), np.uint8)
        if min(grey.shape) < 3:
            return []
        full = self._mask(grey, min(block, _odd(min(grey.shape)) - 2) if block > 3 else 3)
        mask = np.ascontiguousarray(full[y0 - cy0:y1 - cy0, x0 - cx0:x1 - cx0])
        found, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
        min_area = max(self.params.min_area_frac * ih * iw, 4.0)
        out = []
        for c in found:
            if cv2.contourArea(c) < min_area:
                continue
            x, y, w, h = cv2.boundingRect(c)
            region = np.zeros((h, w), np.uint8)
            cv2.drawContours(region, [c], 0, 255, thickness=-1, offset=(-x, -y))
            filled = region > 0
            area = float(np.count_nonzero(filled))
            dim = self.params.dimension
            size = (math.sqrt(area) if dim == "sqrt_area"
                    else robust_extent(filled, axis=1 if dim == "width" else 0))
            gx, gy = x + x0, y + y0
            out.append(Candidate(Box(float(gx), float(gy), float(w), float(h)), area, size,
                                 touches_image_border(gx, gy, w, h, frame.shape)))
        return out

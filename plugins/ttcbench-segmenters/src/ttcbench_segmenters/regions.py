"""From a binary mask to a :class:`ttcbench.Detection`: region choice and size measures."""

from __future__ import annotations

import math
from typing import Literal

import cv2
import numpy as np
from numpy.typing import NDArray

from ttcbench import Detection

__all__ = ["Dimension", "clean_mask", "crop_to_roi", "largest_region", "measure"]

Dimension = Literal["height", "width", "sqrt_area"]


def measure(dimension: Dimension, w: float, h: float, area: float) -> float:
    """The apparent size S' (px) of a region by the chosen ``dimension``."""
    if dimension == "height":
        return h
    if dimension == "width":
        return w
    return math.sqrt(area)


def clean_mask(mask: NDArray[np.uint8], open_px: int, close_px: int) -> NDArray[np.uint8]:
    """Remove specks (opening) and fill pinholes (closing) with square kernels."""
    if open_px > 1:
        kernel = np.ones((open_px, open_px), np.uint8)
        mask = np.asarray(cv2.morphologyEx(mask, cv2.MORPH_OPEN, kernel), np.uint8)
    if close_px > 1:
        kernel = np.ones((close_px, close_px), np.uint8)
        mask = np.asarray(cv2.morphologyEx(mask, cv2.MORPH_CLOSE, kernel), np.uint8)
    return mask


def crop_to_roi(frame: NDArray[np.uint8],
                roi: tuple[int, int, int, int] | None) -> tuple[NDArray[np.uint8], int, int]:
    """The part of ``frame`` inside ``roi`` (clipped to the image) and its offset."""
    if roi is None:
        return frame, 0, 0
    x, y, w, h = roi
    x0, y0 = max(int(x), 0), max(int(y), 0)
    x1, y1 = min(int(x + w), frame.shape[1]), min(int(y + h), frame.shape[0])
    return frame[y0:max(y1, y0), x0:max(x1, x0)], x0, y0


def largest_region(mask: NDArray[np.uint8], min_area: int, offset: tuple[int, int],
                   image_shape: tuple[int, int], dimension: Dimension) -> Detection | None:
    """The largest 8-connected region of ``mask`` as a detection in image coordinates."""
    if mask.size == 0:
        return None
    n, _, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    if n <= 1:
        return None
    best = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
    x, y, w, h, area = (int(v) for v in stats[best, :5])
    if area < min_area:
        return None
    mh, mw = mask.shape
    touches = x == 0 or y == 0 or x + w >= mw or y + h >= mh
    x, y = x + offset[0], y + offset[1]
    ih, iw = image_shape
    touches = touches or x == 0 or y == 0 or x + w >= iw or y + h >= ih
    return Detection(bbox=(float(x), float(y), float(w), float(h)), area=float(area),
                     size=measure(dimension, w, h, area), touches_border=touches)

"""From a binary mask to a :class:`ttcbench.Detection`: region choice and size measures."""

from __future__ import annotations

import math
from typing import Literal

import cv2
import numpy as np
from numpy.typing import NDArray

__all__ = ["Dimension", "clean_mask", "crop_to_roi", "robust_extent", "size_of"]

Dimension = Literal["height", "width", "sqrt_area"]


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


def robust_extent(mask: NDArray[np.bool_], axis: int, quantile: float = 50.0) -> float:
    """Typical per-row (axis=1: width) or per-column (axis=0: height) extent, sub-pixel.

    A region's bounding box is set by its longest line, which may be a support or a shadow
    merged with the obstacle, and rounded ends make other lines shorter. The ``quantile`` of
    the line extents (the median by default; a high one for a clean colour mask, whose longest
    lines are the obstacle's nearest silhouette) is the obstacle's own, and averaging the
    extents within 1.5 px of it turns whole pixels into a sub-pixel value. A constant factor
    between this and the true size does not change TTC = S'/(dS'/dt). Each line's extent runs
    from its first to its last pixel, so the union of two separate regions (two tail lamps)
    spans the gap.
    """
    lines = mask if axis == 1 else mask.T
    has = lines.any(axis=1)
    if not has.any():
        return math.nan
    lines = lines[has]
    first = lines.argmax(axis=1)
    last = lines.shape[1] - 1 - lines[:, ::-1].argmax(axis=1)
    extents = (last - first + 1).astype(float)
    q = float(np.percentile(extents, quantile))
    near = extents[np.abs(extents - q) <= 1.5]
    return float(near.mean()) if near.size else q


def size_of(mask: NDArray[np.bool_], dimension: Dimension, area: float,
            quantile: float = 50.0) -> float:
    """The apparent size S' (px) of a region given as a boolean mask of its bounding box."""
    if dimension == "sqrt_area":
        return math.sqrt(area)
    return robust_extent(mask, axis=1 if dimension == "width" else 0, quantile=quantile)

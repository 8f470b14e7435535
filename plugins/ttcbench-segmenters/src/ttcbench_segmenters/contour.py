"""The ``contour`` segmenter: intensity threshold, contours, a robustly chosen obstacle."""

from __future__ import annotations

import math
from typing import Any, Literal

import cv2
import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from ttcbench import Detection, Params, Segmenter, Target

from .regions import Dimension, clean_mask, crop_to_roi

__all__ = ["ContourParams", "ContourSegmenter"]

Box = tuple[int, int, int, int]


class ContourParams(Params):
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
    centre_sigma: float = Field(0.35, gt=0, description="first-frame preference for the centre")
    dimension: Dimension = Field("height", description="measured size: height, width, sqrt_area")


def _odd(n: float) -> int:
    k = max(round(n), 3)
    return k if k % 2 else k + 1


def _iou(a: Box, b: Box) -> float:
    ax, ay, aw, ah = a
    bx, by, bw, bh = b
    iw = max(0, min(ax + aw, bx + bw) - max(ax, bx))
    ih = max(0, min(ay + ah, by + bh) - max(ay, by))
    inter = iw * ih
    union = aw * ah + bw * bh - inter
    return inter / union if union else 0.0


def _robust_extent(mask: NDArray[np.uint8], axis: int) -> float:
    """Typical per-row (axis=1) or per-column (axis=0) extent of a region, sub-pixel.

    A region's bounding box is set by its widest row, which is often a support or a shadow
    merged with the obstacle, and rounded ends make other rows narrower; the median row extent
    is the obstacle's own width. Averaging the extents within 1.5 px of the median turns the
    whole-pixel median into a sub-pixel value.
    """
    filled = mask > 0
    lines = filled if axis == 1 else filled.T
    has = lines.any(axis=1)
    if not has.any():
        return math.nan
    lines = lines[has]
    first = lines.argmax(axis=1)
    last = lines.shape[1] - 1 - lines[:, ::-1].argmax(axis=1)
    extents = (last - first + 1).astype(float)
    med = float(np.median(extents))
    near = extents[np.abs(extents - med) <= 1.5]
    return float(near.mean()) if near.size else med


class ContourSegmenter(Segmenter):
    """Grey-level threshold, external contours, the obstacle's contour chosen robustly.

    For obstacles that colour cannot separate. The frame is converted to grey, blurred and
    thresholded (adaptive local mean by default, which tolerates uneven lighting, or Otsu);
    the mask is opened to cut thin links, and each external contour is filled. The obstacle is
    the contour inside ``target.roi`` when one is given, else the one that best overlaps the
    previous frame's box (IoU, then the smallest size change), else the largest weighted by its
    closeness to the image centre. Its size is the mean of the middle half of its per-row
    (``width``) or per-column (``height``) extents, in sub-pixel units, or ``sqrt_area``.
    """

    name = "contour"
    Params = ContourParams
    params: ContourParams

    def __init__(self, target: Target | None = None, **params: Any) -> None:
        super().__init__(target, **params)

    def reset(self) -> None:
        """Forget the previous frame's box."""
        self._prev: Box | None = None

    def _mask(self, grey: NDArray[np.uint8]) -> NDArray[np.uint8]:
        p = self.params
        if p.blur_px > 1:
            grey = np.asarray(cv2.GaussianBlur(grey, (_odd(p.blur_px), _odd(p.blur_px)), 0),
                              np.uint8)
        inv = cv2.THRESH_BINARY_INV if p.polarity == "dark" else cv2.THRESH_BINARY
        if p.threshold == "otsu":
            _, mask = cv2.threshold(grey, 0, 255, inv + cv2.THRESH_OTSU)
        else:
            block = _odd(p.block_frac * min(grey.shape))
            # OpenCV compares with (local mean - C): C > 0 finds dark, C < 0 light regions
            c = p.offset if p.polarity == "dark" else -p.offset
            mask = cv2.adaptiveThreshold(grey, 255, cv2.ADAPTIVE_THRESH_MEAN_C, inv, block, c)
        return clean_mask(np.asarray(mask, np.uint8), p.open_px, 0)

    def _choose(self, contours: list[NDArray[Any]], shape: tuple[int, int],
                offset: tuple[int, int]) -> int | None:
        h, w = shape
        boxes: list[Box] = [tuple(cv2.boundingRect(c)) for c in contours]  # type: ignore[misc]
        areas = [cv2.contourArea(c) for c in contours]
        if self._prev is not None and boxes:
            px, py, pw, ph = self._prev
            prev = (px - offset[0], py - offset[1], pw, ph)
            scored = [(_iou(b, prev), -abs(math.log(max(b[2] * b[3], 1) / max(pw * ph, 1))), i)
                      for i, b in enumerate(boxes)]
            best = max(scored)
            if best[0] > 0.1:
                return best[2]
        def centred(i: int) -> float:
            x, y, bw, bh = boxes[i]
            d = math.hypot((x + bw / 2 - w / 2) / w, (y + bh / 2 - h / 2) / h)
            return areas[i] * math.exp(-((d / self.params.centre_sigma) ** 2))
        return max(range(len(contours)), key=centred) if contours else None

    def segment(self, frame: NDArray[np.uint8]) -> Detection | None:
        """Return the chosen contour's detection, or None."""
        crop, x0, y0 = crop_to_roi(frame, self.target.roi)
        if crop.size == 0 or min(crop.shape[:2]) < 3:
            return None
        grey = np.asarray(cv2.cvtColor(crop, cv2.COLOR_BGR2GRAY), np.uint8)
        mask = self._mask(grey)
        found, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
        min_area = self.params.min_area_frac * mask.size
        contours = [c for c in found if cv2.contourArea(c) >= max(min_area, 4)]
        i = self._choose(contours, mask.shape[:2], (x0, y0))
        if i is None:
            self._prev = None
            return None
        x, y, w, h = cv2.boundingRect(contours[i])
        region = np.zeros((h, w), np.uint8)
        cv2.drawContours(region, contours, i, 255, thickness=-1, offset=(-x, -y))
        area = float(np.count_nonzero(region))
        dim = self.params.dimension
        size = (math.sqrt(area) if dim == "sqrt_area"
                else _robust_extent(region, axis=1 if dim == "width" else 0))
        mh, mw = mask.shape[:2]
        ih, iw = frame.shape[:2]
        gx, gy = x + x0, y + y0
        touches = (x == 0 or y == 0 or x + w >= mw or y + h >= mh or gx == 0 or gy == 0
                   or gx + w >= iw or gy + h >= ih)
        self._prev = (gx, gy, w, h)
        return Detection(bbox=(float(gx), float(gy), float(w), float(h)), area=area, size=size,
                         touches_border=touches)

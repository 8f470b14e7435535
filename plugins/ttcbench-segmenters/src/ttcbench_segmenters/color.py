"""The ``color`` segmenter: pre-calibrated HSV thresholds (the paper's Sec. 3.1)."""

from __future__ import annotations

from typing import Annotated, Any, Literal

import cv2
import numpy as np
from numpy.typing import NDArray
from pydantic import Field, field_validator

from ttcbench import ParamError, Params, Target, tunable

from .lamps import PairGeometry, lamp_pairs
from .regions import Dimension, clean_mask, size_of
from .tracker import Box, TrackingParams
from .windowed import Candidate, TrackedSegmenter, touches_image_border

__all__ = ["PRESETS", "ColorParams", "ColorSegmenter"]

HSV = tuple[int, int, int]
#: OpenCV HSV ranges (H 0-179, S and V 0-255); red wraps around H = 0 and needs two
PRESETS: dict[str, list[tuple[HSV, HSV]]] = {
    "red": [((0, 90, 50), (10, 255, 255)), ((170, 90, 50), (179, 255, 255))],
    "green": [((40, 80, 40), (85, 255, 255))],
    "blue": [((95, 90, 40), (130, 255, 255))],
    "yellow": [((20, 90, 70), (35, 255, 255))],
}
_HSV_MAX = (179, 255, 255)
#: a colour mask has no supports merged in: its long lines are the nearest silhouette
_QUANTILE = 100.0


class ColorRanges(Params):
    """Explicit HSV ranges: a union of ``[[h, s, v], [h, s, v]]`` low/high pairs."""

    ranges: Annotated[list[tuple[HSV, HSV]], Field(min_length=1)]

    @field_validator("ranges")
    @classmethod
    def _in_bounds(cls, ranges: list[tuple[HSV, HSV]]) -> list[tuple[HSV, HSV]]:
        for i, pair in enumerate(ranges):
            for bound in pair:
                for ch, v, hi in zip("HSV", bound, _HSV_MAX, strict=True):
                    if not 0 <= v <= hi:
                        raise ValueError(f"range {i}: {ch} must be in 0..{hi} (got {v})")
            if any(lo > hi for lo, hi in zip(pair[0], pair[1], strict=True)):
                raise ValueError(f"range {i}: low {list(pair[0])} exceeds high {list(pair[1])}")
        return ranges


class ColorParams(TrackingParams):
    """Options of the ``color`` segmenter."""

    color: str | dict[str, Any] | None = Field(
        None, description="preset name or {ranges: ...}; default: the sequence's target.color")
    dimension: Dimension = Field("height", description="measured size: height, width, sqrt_area")
    open_px: int = Field(3, ge=0, le=31, description="opening kernel (removes specks), 0 = off",
                         json_schema_extra=tunable(0, 7))
    close_px: int = Field(3, ge=0, le=31, description="closing kernel (fills holes), 0 = off",
                          json_schema_extra=tunable(0, 7))
    min_area_px: int = Field(12, ge=1, description="smaller regions count as no detection")
    regions: Literal["auto", "tracked", "largest", "union", "pair"] = Field(
        "auto", description="the region that continues the track, the largest region, the "
        "union of every region in the search window, a pair of like regions side by side (a "
        "car's tail lamps), or auto: pair where the colour covers little of target.roi, "
        "else tracked")
    part_fraction: float = Field(0.25, gt=0, le=1, description="auto: the colour covering "
                                 "less of target.roi than this marks parts of the obstacle")

    @field_validator("color")
    @classmethod
    def _known_color(cls, color: str | dict[str, Any] | None) -> str | dict[str, Any] | None:
        if color is not None:
            _resolve_ranges(color)
        return color


def _resolve_ranges(color: str | dict[str, Any] | None) -> list[tuple[HSV, HSV]]:
    if color is None:
        raise ParamError("segmenter 'color': no colour given; set its 'color' parameter or the "
                         "sequence's target.color")
    if isinstance(color, str):
        if color not in PRESETS:
            raise ParamError(f"segmenter 'color': unknown colour preset '{color}'; expected one "
                             f"of {', '.join(PRESETS)} or {{ranges: [[[h,s,v],[h,s,v]], ...]}}")
        return PRESETS[color]
    try:
        return list(ColorRanges.model_validate(color).ranges)
    except ValueError as exc:
        problems = "; ".join(str(e["msg"]).removeprefix("Value error, ")
                             for e in getattr(exc, "errors", lambda: [])()) or str(exc)
        raise ParamError(f"colour {color!r}: {problems}") from None


class ColorSegmenter(TrackedSegmenter):
    """HSV colour thresholds in a tracked window; the obstacle's region and its extent.

    The search window (see :mod:`ttcbench_segmenters.tracker`) is converted to HSV (OpenCV
    convention, H 0-179), thresholded by the union of the colour's ranges and cleaned by a light
    opening and closing (the paper, Sec. 3.1). ``regions``: ``tracked`` (default) takes the
    8-connected region that continues the track (at acquisition: the largest, weighted toward
    the centre of ``target.roi`` or the image), ``largest`` the largest region in the window,
    ``union`` all target-coloured regions together, ``pair`` two like regions side by side
    (:mod:`ttcbench_segmenters.lamps`: a car's tail lamps; the size is the distance between
    their centroids, a width, and the box the obstacle's, kept in proportion to the pair as
    ``target.roi`` was at the start). ``auto`` (default) decides at the start: ``pair`` when
    ``target.roi`` is given and the colour covers less than ``part_fraction`` of it (the
    colour marks parts of a larger obstacle), else ``tracked``. The size is the region's
    ``height`` (the paper's S', default) or ``width`` as a sub-pixel typical line extent (see
    :func:`~ttcbench_segmenters.regions.robust_extent`), or ``sqrt_area``.
    """

    name = "color"
    Params = ColorParams
    params: ColorParams

    def __init__(self, target: Target | None = None, **params: Any) -> None:
        super().__init__(target, **params)
        color = self.params.color if self.params.color is not None else self.target.color
        bounds = _resolve_ranges(color)
        self._ranges = [(np.array(lo, np.uint8), np.array(hi, np.uint8)) for lo, hi in bounds]

    def reset(self) -> None:
        """Forget the track and the region mode ``auto`` chose."""
        super().reset()
        self._mode: str | None = None if self.params.regions == "auto" else self.params.regions
        self._pair: PairGeometry | None = None

    def extent(self) -> Literal["height", "width"]:
        """A pair's size is a width (the lamps' separation); else the ``dimension``."""
        if self._mode == "pair":
            return "width"
        return "width" if self.params.dimension == "width" else "height"

    def _choose_mode(self, frame: NDArray[np.uint8]) -> str:
        roi = self.target.roi
        if roi is None:
            return "tracked"
        x, y, w, h = (int(v) for v in roi)
        crop = frame[max(y, 0):max(y + h, 0), max(x, 0):max(x + w, 0)]
        if crop.size == 0:
            return "tracked"
        covered = float(np.count_nonzero(self._mask(crop))) / (crop.shape[0] * crop.shape[1])
        return "pair" if covered < self.params.part_fraction else "tracked"

    def _mask(self, crop: NDArray[np.uint8]) -> NDArray[np.uint8]:
        hsv = cv2.cvtColor(crop, cv2.COLOR_BGR2HSV)
        mask = np.asarray(cv2.inRange(hsv, *self._ranges[0]), np.uint8)
        for lo, hi in self._ranges[1:]:
            np.bitwise_or(mask, np.asarray(cv2.inRange(hsv, lo, hi), np.uint8), out=mask)
        return clean_mask(mask, self.params.open_px, self.params.close_px)

    def candidates(self, frame: NDArray[np.uint8],
                   window: tuple[int, int, int, int]) -> list[Candidate]:
        """The target-coloured regions of the window (one, their union, with ``union``)."""
        x0, y0, x1, y1 = window
        offset, shape = (x0, y0), frame.shape
        if self._mode is None:
            self._mode = self._choose_mode(frame)
        mask = self._mask(frame[y0:y1, x0:x1])
        n, labels, stats, cents = cv2.connectedComponentsWithStats(mask, connectivity=8)
        keep = [i for i in range(1, n) if stats[i, cv2.CC_STAT_AREA] >= self.params.min_area_px]
        if self._mode == "pair":
            return self._pairs(np.asarray(stats[keep], np.int32),
                               np.asarray(cents[keep], np.float64), offset, shape)
        if self._mode == "union":
            return [self._candidate(np.isin(labels, keep), offset, shape)] if keep else []
        if self._mode == "largest" and keep:
            keep = [max(keep, key=lambda i: stats[i, cv2.CC_STAT_AREA])]
        return [self._candidate(labels == i, offset, shape) for i in keep]

    def _candidate(self, region: NDArray[np.bool_], offset: tuple[int, int],
                   shape: tuple[int, ...]) -> Candidate:
        ys, xs = np.nonzero(region)
        x, y = int(xs.min()), int(ys.min())
        w, h = int(xs.max()) - x + 1, int(ys.max()) - y + 1
        area = float(xs.size)
        size = size_of(region[y:y + h, x:x + w], self.params.dimension, area, _QUANTILE)
        gx, gy = x + offset[0], y + offset[1]
        return Candidate(Box(float(gx), float(gy), float(w), float(h)), area, size,
                         touches_image_border(gx, gy, w, h, shape))

    def _pairs(self, stats: NDArray[np.int32], cents: NDArray[np.float64],
               offset: tuple[int, int], shape: tuple[int, ...]) -> list[Candidate]:
        """Lamp pairs as candidates: the obstacle's box in proportion to the pair."""
        found = lamp_pairs(stats, cents, offset)
        if self._pair is None:  # the start: the widest pair inside the ROI fixes the geometry
            roi = self.target.roi
            if roi is None or not found:
                return []
            x, y, w, h = (float(v) for v in roi)
            inside = [p for p in found if x <= p.left and p.right <= x + w
                      and y <= p.cy <= y + h]
            if not inside:
                return []
            first = max(inside, key=lambda p: p.separation)
            self._pair = PairGeometry.of(first, Box(x, y, w, h))
            found = [first]
        out = []
        for p in found:
            box = self._pair.box(p)
            cut = touches_image_border(int(p.left), int(p.top), int(p.right - p.left),
                                       int(p.bottom - p.top), shape)
            out.append(Candidate(box, box.area, p.separation, cut))
        return out

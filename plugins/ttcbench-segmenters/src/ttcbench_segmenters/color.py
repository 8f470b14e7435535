"""The ``color`` segmenter: pre-calibrated HSV thresholds (the paper's Sec. 3.1)."""

from __future__ import annotations

from typing import Annotated, Any

import cv2
import numpy as np
from numpy.typing import NDArray
from pydantic import Field, field_validator

from ttcbench import Detection, ParamError, Params, Segmenter, Target

from .regions import Dimension, clean_mask, crop_to_roi, largest_region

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


class ColorParams(Params):
    """Options of the ``color`` segmenter."""

    color: str | dict[str, Any] | None = Field(
        None, description="preset name or {ranges: ...}; default: the sequence's target.color")
    dimension: Dimension = Field("height", description="measured size: height, width, sqrt_area")
    open_px: int = Field(3, ge=0, le=31, description="opening kernel (removes specks), 0 = off")
    close_px: int = Field(3, ge=0, le=31, description="closing kernel (fills holes), 0 = off")
    min_area_px: int = Field(12, ge=1, description="smaller regions count as no detection")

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


class ColorSegmenter(Segmenter):
    """HSV colour thresholds, largest connected region, its bounding box (paper Sec. 3.1).

    The frame is converted to HSV (OpenCV convention, H 0-179), thresholded by the union of the
    colour's ranges, cleaned by a light opening and closing, and the largest 8-connected region
    inside ``target.roi`` (if any) is the obstacle. Its bounding-box ``height`` (the paper's S',
    default), ``width`` or ``sqrt_area`` is the apparent size in whole pixels.
    """

    name = "color"
    Params = ColorParams
    params: ColorParams

    def __init__(self, target: Target | None = None, **params: Any) -> None:
        super().__init__(target, **params)
        color = self.params.color if self.params.color is not None else self.target.color
        bounds = _resolve_ranges(color)
        self._ranges = [(np.array(lo, np.uint8), np.array(hi, np.uint8)) for lo, hi in bounds]

    def segment(self, frame: NDArray[np.uint8]) -> Detection | None:
        """Return the largest region of the target colour, or None."""
        crop, x0, y0 = crop_to_roi(frame, self.target.roi)
        if crop.size == 0:
            return None
        hsv = cv2.cvtColor(crop, cv2.COLOR_BGR2HSV)
        mask = np.asarray(cv2.inRange(hsv, *self._ranges[0]), np.uint8)
        for lo, hi in self._ranges[1:]:
            np.bitwise_or(mask, np.asarray(cv2.inRange(hsv, lo, hi), np.uint8), out=mask)
        mask = clean_mask(mask, self.params.open_px, self.params.close_px)
        return largest_region(mask, self.params.min_area_px, (x0, y0), frame.shape[:2],
                              self.params.dimension)

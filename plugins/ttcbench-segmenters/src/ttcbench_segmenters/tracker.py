"""Tracking shared by every segmenter: a predicted box, a search window, gated association.

The track state is the box centre (px) and the logarithms of its width and height, with
their rates per frame, smoothed by an alpha-beta filter: a constant-velocity model in
position and in log-scale, which is what an approaching obstacle does (its size grows
geometrically while TTC is long). Each frame:

1. **predict** the box from the previous state (or, with no track, search around
   ``target.roi``, the obstacle's box at the start, else the whole image);
2. **search window**: the predicted box grown by ``search_margin`` times its size on every
   side (at least ``min_search_px``), clipped to the image; segmenters work only inside it;
3. **associate**: candidates must overlap the prediction (IoU >= ``gate_iou``) and keep its
   scale (|log area ratio| <= ``gate_scale``); the best IoU wins, then the smallest scale
   change. Without a track, the largest candidate weighted by its closeness to the centre of
   the search region wins, among those lying mostly (at least half their area) inside the
   start region and at least ``min_roi_fraction`` of its area: ``target.roi`` says where
   the obstacle is and how large, so a track never starts on something beside it (a red
   truck in the next lane) or on a detail of it (a lamp, a shadow under a grey car). A
   region touching the image border is chosen only when no other is found;
4. **coast** through up to ``max_coast`` frames without an associated candidate (the
   prediction moves on), then drop the track and search the initial region again
   (re-acquisition).

A candidate that comes closer (grows) faster than the gate allows, or lies away from the
prediction, cannot steal an established track.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from pydantic import Field

from ttcbench import Params

__all__ = ["Box", "Tracker", "TrackingParams", "centred_weight"]


@dataclass(frozen=True)
class Box:
    """An axis-aligned box ``(x, y, w, h)`` in image pixels (floats)."""

    x: float
    y: float
    w: float
    h: float

    @property
    def area(self) -> float:
        """W x h."""
        return self.w * self.h

    @property
    def centre(self) -> tuple[float, float]:
        """(cx, cy)."""
        return self.x + self.w / 2, self.y + self.h / 2

    def iou(self, other: Box) -> float:
        """Intersection over union."""
        iw = max(0.0, min(self.x + self.w, other.x + other.w) - max(self.x, other.x))
        ih = max(0.0, min(self.y + self.h, other.y + other.h) - max(self.y, other.y))
        inter = iw * ih
        union = self.area + other.area - inter
        return inter / union if union > 0 else 0.0

    def grown(self, margin: float, min_px: float) -> Box:
        """The box grown by ``margin`` x its size (at least ``min_px``) on every side.

        A negative ``margin`` shrinks it (``min_px`` is then ignored).
        """
        if margin < 0:
            dx, dy = margin * self.w, margin * self.h
        else:
            dx, dy = max(margin * self.w, min_px), max(margin * self.h, min_px)
        return Box(self.x - dx, self.y - dy, self.w + 2 * dx, self.h + 2 * dy)

    def window(self, shape: tuple[int, ...]) -> tuple[int, int, int, int]:
        """Integer ``(x0, y0, x1, y1)`` of the box clipped to an image of ``shape`` (h, w)."""
        h, w = shape[0], shape[1]
        x0 = min(max(math.floor(self.x), 0), w)
        y0 = min(max(math.floor(self.y), 0), h)
        x1 = min(max(math.ceil(self.x + self.w), x0), w)
        y1 = min(max(math.ceil(self.y + self.h), y0), h)
        return x0, y0, x1, y1


class TrackingParams(Params):
    """Options of the tracker every segmenter has."""

    track: bool = Field(True, description="follow the obstacle from frame to frame; false: "
                        "search target.roi (or the whole image) in every frame")
    search_margin: float = Field(0.75, ge=0, le=10, description="search window around the "
                                 "predicted box, in box sizes on each side")
    min_search_px: int = Field(12, ge=0, description="least margin of the search window, px")
    gate_iou: float = Field(0.1, ge=0, le=1, description="least overlap with the prediction")
    gate_scale: float = Field(0.4, gt=0, description="largest |log area ratio| to the "
                              "prediction in one frame")
    max_coast: int = Field(15, ge=0, description="frames a track survives without a match")
    centre_sigma: float = Field(0.35, gt=0, description="acquisition: preference for the "
                                "centre of the search region (fraction of its size)")
    min_roi_fraction: float = Field(0.2, ge=0, le=1, description="acquisition: a region "
                                    "smaller than this share of target.roi's area is a part "
                                    "of the scene, not the obstacle the ROI frames")


def centred_weight(box: Box, region: Box, sigma: float) -> float:
    """exp(-(d / sigma)^2), d the box centre's distance from the region's, in region sizes."""
    (bx, by), (rx, ry) = box.centre, region.centre
    d = math.hypot((bx - rx) / max(region.w, 1.0), (by - ry) / max(region.h, 1.0))
    return math.exp(-((d / sigma) ** 2))


_GAIN = 0.5  # weight of the newest observed motion in the rate estimate
_CUT_WEIGHT = 1e-3  # acquisition: a border-cut region only when no whole one is found


class Tracker:
    """The track of one obstacle over a sequence (see the module docstring)."""

    def __init__(self, params: TrackingParams, initial: Box | None) -> None:
        self.params, self.initial = params, initial
        self.reset()

    def reset(self) -> None:
        """Forget the track."""
        self._drop()
        self.start = self.initial

    def _drop(self) -> None:
        self.state: tuple[float, float, float, float] | None = None  # cx, cy, log w, log h
        self.rate = (0.0, 0.0, 0.0, 0.0)
        self.misses = 0

    @property
    def tracking(self) -> bool:
        """A track is established (and not lost)."""
        return self.state is not None

    def predicted(self) -> Box | None:
        """The box expected in the coming frame, or None without a track."""
        if self.state is None:
            return None
        ahead = self.misses + 1  # frames since the last observation
        cx, cy, lw, lh = (s + ahead * r for s, r in zip(self.state, self.rate, strict=True))
        w, h = math.exp(lw), math.exp(lh)
        return Box(cx - w / 2, cy - h / 2, w, h)

    def search_region(self, shape: tuple[int, ...]) -> Box:
        """Where to look in the coming frame: around the prediction, else the initial region."""
        pred = self.predicted() if self.params.track else None
        if pred is not None:
            return pred.grown(self.params.search_margin, self.params.min_search_px)
        if self.start is not None:  # the obstacle's box at the start: look around it
            if not self.params.track:
                return self.start
            return self.start.grown(self.params.search_margin, self.params.min_search_px)
        return Box(0.0, 0.0, float(shape[1]), float(shape[0]))

    def choose(self, boxes: Sequence[Box], areas: Sequence[float], region: Box,
               cut: Sequence[bool] | None = None) -> int | None:
        """The index of the candidate that continues (or starts) the track, or None.

        ``cut`` flags candidates that touch the image border: a track is not started on one
        while another candidate is whole (its size would be truncated, and regions that run
        off the image are mostly floor, road or sky).
        """
        if not boxes:
            return None
        pred = self.predicted() if self.params.track else None
        if pred is None:
            cut = cut if cut is not None else [False] * len(boxes)
            weights = [a * centred_weight(b, region, self.params.centre_sigma)
                       * (_CUT_WEIGHT if c else 1.0) * self._inside_start(b)
                       for b, a, c in zip(boxes, areas, cut, strict=True)]
            start = max(range(len(boxes)), key=weights.__getitem__)
            return start if weights[start] > 0 else None
        best: tuple[float, float, int] | None = None
        for i, b in enumerate(boxes):
            iou = b.iou(pred)
            scale = abs(math.log(max(b.area, 1e-9) / max(pred.area, 1e-9)))
            if iou < self.params.gate_iou or scale > self.params.gate_scale:
                continue
            if best is None or (iou, -scale) > best[:2]:
                best = (iou, -scale, i)
        return None if best is None else best[2]

    def _inside_start(self, box: Box) -> float:
        """1 when ``box`` may start the track in the start region (always without one).

        At least half of ``box`` inside the region, and ``box`` at least
        ``min_roi_fraction`` of the region's area.
        """
        if self.start is None:
            return 1.0
        s = self.start
        if box.area <= 0 or box.area < self.params.min_roi_fraction * s.area:
            return 0.0
        iw = max(0.0, min(box.x + box.w, s.x + s.w) - max(box.x, s.x))
        ih = max(0.0, min(box.y + box.h, s.y + s.h) - max(box.y, s.y))
        return 1.0 if iw * ih >= 0.5 * box.area else 0.0

    def update(self, box: Box | None) -> None:
        """Advance one frame with the associated box (None: a miss, coast)."""
        if not self.params.track:
            return
        if box is None:
            if self.state is not None:
                self.misses += 1
                if self.misses > self.params.max_coast:
                    self._drop()
            return
        cx, cy = box.centre
        obs = (cx, cy, math.log(max(box.w, 1e-3)), math.log(max(box.h, 1e-3)))
        if self.state is not None:
            steps = self.misses + 1
            seen = [(o - s) / steps for o, s in zip(obs, self.state, strict=True)]
            r = [(1 - _GAIN) * r + _GAIN * v for r, v in zip(self.rate, seen, strict=True)]
            self.rate = (r[0], r[1], r[2], r[3])
        self.state, self.misses = obs, 0

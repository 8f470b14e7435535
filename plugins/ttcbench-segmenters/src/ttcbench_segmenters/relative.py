"""Segmenters that measure the *change* of scale between frames, not an outline.

For a textured obstacle (a car's rear, a printed box, a door) or a looming wall there is no
outline to threshold, but consecutive frames are related by a similarity: the obstacle's image
grows by a factor s_k per frame. Integrating, the apparent size is

    S'_k = S'_0 * prod_{j <= k} s_j,

with S'_0 the initial box's size (``target.roi``, else the central ``window_frac`` of the
image). To keep the product from drifting, each frame is compared with a *key frame*, not
with its predecessor: S'_k = S'_key x s(key -> k); the key frame moves on when the scale since
it exceeds ``rekey_scale`` or the comparison fails (then the previous frame becomes the key).
The absolute scale is arbitrary, which every size model tolerates, since TTC =
S' / (dS'/dt) does not depend on it; it is therefore a *relative* size (a constant factor
from the true one). A frame whose scale cannot be measured is a missing measurement and the
box coasts; after ``max_coast`` such frames the scale chain restarts from the last box.
"""

from __future__ import annotations

import abc
import math
from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from ttcbench import Detection, Params, Segmenter, tunable

from .regions import Dimension
from .tracker import Box

__all__ = ["RelativeParams", "RelativeScaleSegmenter", "Similarity"]


class RelativeParams(Params):
    """Options shared by the relative-scale segmenters."""

    window_frac: float = Field(1 / 3, gt=0, le=1, description="without target.roi: the "
                               "central part of the image (fraction of each side) to follow")
    margin: float = Field(0.25, ge=0, le=2, description="context around the box searched "
                          "for the next frame, in box sizes")
    max_coast: int = Field(5, ge=0, description="frames without a scale before the chain "
                           "restarts")
    max_scale_step: float = Field(0.25, gt=0, lt=1, description="largest |log scale| change "
                                  "accepted in one frame")
    rekey_scale: float = Field(0.2, gt=0, lt=1, description="|log scale| since the key frame "
                               "after which the current frame becomes the key",
                               json_schema_extra=tunable(0.02, 0.4, log=True))
    dimension: Dimension = Field("height", description="reported size: box height, width or "
                                 "sqrt_area (all scale alike)")
    inset: float = Field(0.1, ge=0, lt=0.5, description="measure the scale on the box less "
                         "this fraction of its size on each side (its outline mixes in "
                         "background, whose scale is not the obstacle's)")


class Similarity:
    """x' = s R x + t in image pixels: the frame-to-frame motion of the followed region."""

    def __init__(self, scale: float, tx: float, ty: float, centre: tuple[float, float]) -> None:
        self.scale, self.tx, self.ty, self.centre = scale, tx, ty, centre

    def apply(self, box: Box) -> Box:
        """The box moved by the similarity (rotation ignored: boxes stay axis-aligned)."""
        cx, cy = box.centre
        ox, oy = self.centre
        nx = ox + self.scale * (cx - ox) + self.tx
        ny = oy + self.scale * (cy - oy) + self.ty
        w, h = box.w * self.scale, box.h * self.scale
        return Box(nx - w / 2, ny - h / 2, w, h)


def _grey(frame: NDArray[np.uint8]) -> NDArray[np.uint8]:
    return np.asarray(cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY), np.uint8)


class RelativeScaleSegmenter(Segmenter, abc.ABC):
    """Follow a box by the similarity between consecutive frames; size = S'_0 x prod(s)."""

    params: Any

    def reset(self) -> None:
        """Forget the key frame and the accumulated scale."""
        self.box: Box | None = None
        self.size = math.nan
        self.key: tuple[NDArray[np.uint8], Box, float] | None = None  # image, box, size
        self.prev: tuple[NDArray[np.uint8], Box, float] | None = None
        self.misses = 0

    def _initial_box(self, shape: tuple[int, ...]) -> Box:
        if self.target.roi is not None:
            return Box(*(float(v) for v in self.target.roi))
        h, w = shape[0], shape[1]
        f = self.params.window_frac
        return Box(w * (1 - f) / 2, h * (1 - f) / 2, w * f, h * f)

    def _measure(self, box: Box) -> float:
        dim: Dimension = self.params.dimension
        return box.h if dim == "height" else box.w if dim == "width" else math.sqrt(box.area)

    @abc.abstractmethod
    def step(self, prev: NDArray[np.uint8], cur: NDArray[np.uint8], box: Box,
             search: Box) -> Similarity | None:
        """The similarity taking ``box`` of ``prev`` into ``cur`` (grey images), or None.

        ``search`` is where the box is expected in ``cur``.
        """

    def _advance(self, ref: tuple[NDArray[np.uint8], Box, float],
                 cur: NDArray[np.uint8]) -> tuple[Box, float, float] | None:
        assert self.box is not None
        motion = self.step(ref[0], cur, ref[1], self.box)
        if motion is None or not motion.scale > 0:
            return None
        size = ref[2] * motion.scale
        if abs(math.log(size / self.size)) > self.params.max_scale_step:
            return None
        return motion.apply(ref[1]), size, abs(math.log(motion.scale))

    def segment(self, frame: NDArray[np.uint8]) -> Detection | None:
        """Move the box by the similarity to the key frame; the relative size."""
        if frame.ndim != 3 or frame.shape[2] != 3 or min(frame.shape[:2]) < 8:
            return None
        cur = _grey(frame)
        if self.key is None or self.key[0].shape != cur.shape or self.box is None:
            box = self.box if self.box is not None else self._initial_box(cur.shape)
            self.box, self.size = box, (self._measure(box) if math.isnan(self.size)
                                        else self.size)
            self.key = self.prev = (cur, box, self.size)
            self.misses = 0
            return self._detection(frame.shape)
        found = self._advance(self.key, cur)
        if found is None and self.prev is not None and self.prev is not self.key:
            self.key = self.prev  # the key is too far: compare with the previous frame
            found = self._advance(self.key, cur)
        if found is None:
            self.misses += 1
            if self.misses > self.params.max_coast:
                self.key = None  # restart the chain from the last box
            return None
        self.box, self.size, since_key = found
        self.prev, self.misses = (cur, self.box, self.size), 0
        if since_key > self.params.rekey_scale:
            self.key = self.prev
        if self.box.w < 4 or self.box.h < 4:
            self.key = None
            return None
        return self._detection(frame.shape)

    def _detection(self, shape: tuple[int, ...]) -> Detection | None:
        b = self.box
        if b is None or not (math.isfinite(self.size) and self.size > 0):
            return None
        # the size is an accumulated scale, not an outline: a box running off the image is
        # not truncated (its scale comes from the part in view)
        x0, y0, x1, y1 = b.window(shape)
        return Detection(bbox=(float(x0), float(y0), float(x1 - x0), float(y1 - y0)),
                         area=float((x1 - x0) * (y1 - y0)), size=self.size,
                         touches_border=False)

    def inner(self, box: Box) -> Box:
        """The box less ``inset`` of its size on each side: the part that is the obstacle."""
        return box.grown(-self.params.inset, 0.0) if self.params.inset > 0 else box

    def region(self, shape: tuple[int, ...], box: Box) -> tuple[int, int, int, int]:
        """The box grown by the margin, clipped: where the next frame is searched."""
        return box.grown(self.params.margin, 4.0).window(shape)

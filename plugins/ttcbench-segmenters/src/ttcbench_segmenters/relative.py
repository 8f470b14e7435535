r"""Segmenters that measure the *change* of scale between frames, not an outline.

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

Across a restart the scale is not observed: nothing relates the new key frame to the old
chain. The obstacle kept growing meanwhile, and a chain that went on from the last measured
size would tell the models that it had stood still for the whole gap (a plateau, then growth
again: a TTC far too long, or none, for as long as their rate estimates remember it). The new
chain therefore starts from the last size carried over the gap at the growth rate of the
last measured frames, :math:`S'_{restart} = S'_{last} \exp(r\,g)` (``r`` the robust slope
of :math:`\log S'` over the last ``_TRAIL`` measured frames, per frame, not below 0; ``g`` the
frames since the last measured one, or since the last restart: a chain that fails again
carries the size over each gap in turn), the coasting a size model does itself; the restart
frame is not a measurement (it reports nothing), the frames after it are measured against it.
"""

from __future__ import annotations

import abc
import math
from collections import deque
from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from ttcbench import Detection, Params, Segmenter, tunable

from .regions import Dimension
from .tracker import Box

__all__ = ["RelativeParams", "RelativeScaleSegmenter", "Similarity"]

_TRAIL = 8  # measured frames whose growth rate carries the size across a chain restart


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
        self._frames = 0  # frames seen
        self._trail: deque[tuple[int, float]] = deque(maxlen=_TRAIL)  # (frame, log size)
        self._sized = 0  # the frame self.size is of (measured, or carried to at a restart)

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
        self._frames += 1
        if frame.ndim != 3 or frame.shape[2] != 3 or min(frame.shape[:2]) < 8:
            return None
        cur = _grey(frame)
        if self.key is None or self.key[0].shape != cur.shape or self.box is None:
            return self._start(cur, frame.shape)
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
        self._trail.append((self._frames, math.log(self.size)))
        self._sized = self._frames
        if since_key > self.params.rekey_scale:
            self.key = self.prev
        if self.box.w < 4 or self.box.h < 4:
            self.key = None
            return None
        return self._detection(frame.shape)

    def _start(self, cur: NDArray[np.uint8], shape: tuple[int, ...]) -> Detection | None:
        """Start a chain on ``cur``: the initial box, or the last one carried over the gap.

        The first start measures the initial box (a detection); a restart has no
        measurement of its own (None), its size is the last one grown as it was growing.
        """
        first = self.box is None or math.isnan(self.size)
        if first:
            self.box = self.box if self.box is not None else self._initial_box(cur.shape)
            self.size = self._measure(self.box)
            self._trail.append((self._frames, math.log(self.size)))
        else:  # a restart: the size carried from the frame it was last sized at, and the
            # box grown with it (it holds the part of the obstacle it held before the gap)
            assert self.box is not None
            growth = self._growth()
            self.box = Similarity(growth, 0.0, 0.0, self.box.centre).apply(self.box)
            self.size *= growth
        self._sized = self._frames
        self.key = self.prev = (cur, self.box, self.size)
        self.misses = 0
        return self._detection(shape) if first else None

    def _growth(self) -> float:
        """exp(r g): the size's growth over the frames since it was last sized.

        ``r`` is the Theil-Sen slope of the trail's log sizes (the median of the pairwise
        slopes: the frames just before a chain fails are often the ones that made it fail,
        an occluder or a blur that pulled the scale), at least 0 (a chain restarts in an
        approach; a shrink carried over the gap is more often that bias than a receding
        obstacle) and at most ``max_scale_step`` a frame.
        """
        if len(self._trail) < 2:
            return 1.0
        t = np.array([f for f, _ in self._trail], float)
        y = np.array([v for _, v in self._trail])
        i, j = np.triu_indices(len(t), 1)
        rate = float(np.median((y[j] - y[i]) / (t[j] - t[i])))  # log size per frame
        step = self.params.max_scale_step  # the most a frame's scale may change
        return math.exp(min(max(rate, 0.0), step) * (self._frames - self._sized))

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

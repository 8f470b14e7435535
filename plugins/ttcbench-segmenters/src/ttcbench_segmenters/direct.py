"""The ``direct`` segmenter: the box's scale change by photometric alignment (no features)."""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from ttcbench import tunable

from .photometric import Alignment, Pyramid, align
from .relative import RelativeParams, RelativeScaleSegmenter, Similarity
from .seeding import COAST_SCALES
from .tracker import Box

__all__ = ["DirectParams", "DirectSegmenter"]

_LEVELS = 5  # pyramids are built this deep; a box uses the levels its size allows
_CACHED = 3  # key, previous and current frame
# the alignments tried per ``rotation`` option, in order: with the roll fitted or not
_ROLLS = {"never": (False,), "when-needed": (False, True), "always": (True,)}


class DirectParams(RelativeParams):
    """Options of the ``direct`` segmenter."""

    inset: float = Field(0.0, ge=0, lt=0.5, description="measure the scale on the box less "
                         "this fraction of its size on each side (0: the whole box; its "
                         "outline is where a door's or a car's texture is, and the robust "
                         "loss discounts the background there)")
    max_pixels: int = Field(20000, ge=256, le=1_000_000, description="intensities compared "
                            "per pyramid level at most (a regular subsample of the box)")
    iterations: int = Field(20, ge=1, le=200, description="Gauss-Newton steps per level at "
                            "most")
    min_level_px: float = Field(40.0, ge=8, description="the coarsest pyramid level keeps "
                                "the box's short side at least this long, px")
    search: float = Field(0.03, ge=0, le=0.5, description="shake searched between two "
                          "frames, fraction of the image width (3 %: 2 degrees of a "
                          "77-degree lens); a periodic texture aliases beyond half its "
                          "period")
    rotation: Literal["never", "when-needed", "always"] = Field(
        "never", description="fit the camera's roll between two frames too: never, "
        "where the fit of scale and shift alone fails the min_ncc and max_scale_std checks "
        "(a hand-held or flying camera that rolled by degrees), or always")
    min_ncc: float = Field(0.5, ge=0, lt=1, description="least correlation of the aligned "
                           "intensities: below it the frame is not measured",
                           json_schema_extra=tunable(0.3, 0.8))
    max_scale_std: float = Field(0.01, gt=0, description="largest standard error of the "
                                 "scale change (residual scatter through the normal matrix): "
                                 "a box with too little texture to fix its scale is not "
                                 "measured", json_schema_extra=tunable(0.003, 0.03, log=True))


class DirectSegmenter(RelativeScaleSegmenter):
    r"""Scale change of the followed box by direct alignment of its intensities.

    Where ``keypoints`` needs corners and ``expansion`` a flow with strong gradients, this
    matches the intensities themselves (:mod:`ttcbench_segmenters.photometric`): the key
    frame's box, inset by ``inset``, is aligned to the current frame by a scale about its
    centre and a translation (and a roll, where the camera rolled: ``rotation``), with a gain
    and offset for exposure changes, coarse to fine,
    robust (Huber) to pixels that move otherwise. Low, smooth texture is enough: the faint
    mottle of a painted wall, a door's panels, a car's rear under blur and JPEG. The size is
    the initial box's times the accumulated scale, a *relative* size (see
    :mod:`ttcbench_segmenters.relative`); without ``target.roi`` the box is the central part
    of the image, about the focus of expansion of a camera moving straight. A frame whose
    alignment correlates less than ``min_ncc`` or whose scale has a standard error above
    ``max_scale_std`` is a missing measurement; after one, the next alignment's start is
    searched over scales too (:data:`~ttcbench_segmenters.seeding.COAST_SCALES`), since the
    obstacle kept growing while the box coasted.
    """

    name = "direct"
    Params = DirectParams
    params: DirectParams
    bench_fps_target = 25.0  # a few Gauss-Newton passes over <= 20,000 samples per level

    def reset(self) -> None:
        """Forget the key frame and the pyramids."""
        super().reset()
        self._pyramids: list[tuple[NDArray[np.uint8], Pyramid]] = []

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        state["_pyramids"] = []  # rebuilt on demand: no need to pickle image stacks
        return state

    def _pyramid(self, image: NDArray[np.uint8]) -> Pyramid:
        for held, pyramid in self._pyramids:
            if held is image:
                return pyramid
        pyramid = Pyramid(image, _LEVELS)
        self._pyramids = [*self._pyramids[-(_CACHED - 1):], (image, pyramid)]
        return pyramid

    def step(self, prev: NDArray[np.uint8], cur: NDArray[np.uint8], box: Box,
             search: Box) -> Similarity | None:
        """The similarity of ``box`` from ``prev`` to ``cur`` by photometric alignment."""
        inner = self.inner(box)
        if inner.w < 8 or inner.h < 8:
            return None
        (cx, cy), (sx, sy) = box.centre, search.centre
        guess = (search.h / box.h if box.h > 0 else 1.0, sx - cx, sy - cy)
        for rotation in _ROLLS[self.params.rotation]:
            found = self._align(prev, cur, inner, guess, rotation)
            if found is not None:
                return Similarity(found.scale, found.tx, found.ty, (cx, cy))
        return None

    def _align(self, prev: NDArray[np.uint8], cur: NDArray[np.uint8], inner: Box,
               guess: tuple[float, float, float], rotation: bool) -> Alignment | None:
        """The alignment of ``inner`` if it passes the quality checks, else None."""
        p = self.params
        found = align(self._pyramid(prev), self._pyramid(cur),
                      (inner.x, inner.y, inner.w, inner.h), guess,
                      min_level_px=p.min_level_px, max_pixels=p.max_pixels,
                      iterations=p.iterations, search=p.search,
                      scales=COAST_SCALES if self.misses else (1.0,), rotation=rotation)
        if found is None or found.ncc < p.min_ncc or not found.scale_std <= p.max_scale_std:
            return None
        return found

"""The ``expansion`` segmenter: the divergence of the dense optical flow in the followed box."""

from __future__ import annotations

from typing import Any, Literal

import cv2
import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from ttcbench import tunable

from .relative import RelativeParams, RelativeScaleSegmenter, Similarity
from .tracker import Box

__all__ = ["ExpansionParams", "ExpansionSegmenter"]

_PRESETS = {"ultrafast": cv2.DISOPTICAL_FLOW_PRESET_ULTRAFAST,
            "fast": cv2.DISOPTICAL_FLOW_PRESET_FAST,
            "medium": cv2.DISOPTICAL_FLOW_PRESET_MEDIUM}


class ExpansionParams(RelativeParams):
    """Options of the ``expansion`` segmenter."""

    preset: Literal["ultrafast", "fast", "medium"] = Field(
        "fast", description="cv2.DISOpticalFlow preset (speed against accuracy)")
    step_px: int = Field(2, ge=1, le=16, description="flow vectors used: every n-th pixel")
    min_gradient: float = Field(4.0, ge=0, description="ignore flow where the image has no "
                                "texture (grey-level gradient below this)",
                                json_schema_extra=tunable(1.0, 16.0, log=True))
    rekey_scale: float = Field(0.05, gt=0, lt=1, description="|log scale| since the key "
                               "frame after which the current frame becomes the key (the "
                               "flow is local: keys are kept close)",
                               json_schema_extra=tunable(0.02, 0.3, log=True))


class ExpansionSegmenter(RelativeScaleSegmenter):
    r"""Dense expansion of the followed box from optical flow (cv2.DISOpticalFlow).

    The flow (u, v) from the previous to the current frame is computed in the box grown by
    ``margin`` and, on the textured pixels of the box, fitted by least squares to the
    linearised similarity about the box centre (x, y relative to it):
    :math:`u = t_x + d\,x - r\,y`, :math:`v = t_y + r\,x + d\,y`, reweighted twice (Huber)
    so that other motions in the box count less. :math:`1 + d` is the frame's scale change
    (the divergence of the flow over two), integrated into a relative size like
    ``keypoints``. For looming surfaces with no object boundary (a wall, a door): without
    ``target.roi`` the followed box is the central part of the image, about the focus of
    expansion of a robot driving straight.
    """

    name = "expansion"
    Params = ExpansionParams
    params: ExpansionParams
    bench_fps_target = 60.0  # dense flow in the box, on one core

    def reset(self) -> None:
        """Forget the previous frame."""
        super().reset()
        self._flow = cv2.DISOpticalFlow.create(_PRESETS[self.params.preset])

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        state.pop("_flow", None)  # OpenCV objects do not pickle: rebuilt on load
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._flow = cv2.DISOpticalFlow.create(_PRESETS[self.params.preset])

    def step(self, prev: NDArray[np.uint8], cur: NDArray[np.uint8], box: Box,
             search: Box) -> Similarity | None:
        """The similarity of the box between ``prev`` and ``cur`` from the flow's divergence."""
        x0, y0, x1, y1 = self.region(cur.shape, box)
        if x1 - x0 < 16 or y1 - y0 < 16:
            return None
        a = np.ascontiguousarray(prev[y0:y1, x0:x1])
        b = np.ascontiguousarray(cur[y0:y1, x0:x1])
        flow = np.asarray(self._flow.calc(a, b, None), np.float32)  # type: ignore[call-overload]
        bx0, by0, bx1, by1 = self.inner(box).window(cur.shape)
        st = self.params.step_px
        ys, xs = np.mgrid[by0:by1:st, bx0:bx1:st]
        if ys.size < 16:
            return None
        gy, gx = np.gradient(a.astype(np.float32))
        grad = np.hypot(gx, gy)[ys - y0, xs - x0]
        keep = grad >= self.params.min_gradient
        if keep.sum() < 16:
            return None
        cx, cy = box.centre
        px, py = (xs[keep] - cx).astype(np.float64), (ys[keep] - cy).astype(np.float64)
        f = flow[ys[keep] - y0, xs[keep] - x0].astype(np.float64)
        return self._fit(px, py, f[:, 0], f[:, 1], (cx, cy))

    @staticmethod
    def _fit(px: NDArray[np.float64], py: NDArray[np.float64], u: NDArray[np.float64],
             v: NDArray[np.float64], centre: tuple[float, float]) -> Similarity | None:
        n = len(px)
        ones, zeros = np.ones(n), np.zeros(n)
        design = np.vstack([np.column_stack([ones, zeros, px, -py]),
                            np.column_stack([zeros, ones, py, px])])
        obs = np.concatenate([u, v])
        w = np.ones(2 * n)
        sol = np.zeros(4)
        for _ in range(3):  # least squares, then two Huber reweightings
            sw = np.sqrt(w)
            sol, *_ = np.linalg.lstsq(design * sw[:, None], obs * sw, rcond=None)
            res = np.abs(obs - design @ sol)
            k = 1.345 * max(float(np.median(res)) / 0.6745, 1e-3)
            w = np.where(res <= k, 1.0, k / np.maximum(res, 1e-12))
        tx, ty, d, _ = (float(x) for x in sol)
        if not np.all(np.isfinite(sol)) or 1.0 + d <= 0:
            return None
        return Similarity(1.0 + d, tx, ty, centre)

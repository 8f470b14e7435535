"""Reference plugins for the core's tests, written as a third party would.

``saturated``: the largest region of strongly coloured pixels (HSV saturation and value above
thresholds), its bounding-box height. ``inverse-line``: a least-squares line through the last
``window`` inverse sizes y = f/S'; TTC = -y / y_rate. ``slow-line``: the same, sleeping
``delay_ms`` per frame, for tests that must interrupt a run.
"""

from __future__ import annotations

import math
import time
from collections import deque
from typing import Any

import cv2
import numpy as np
from pydantic import Field

from ttcbench import (
    Detection,
    Params,
    Segmenter,
    SizeModel,
    SizeModelParams,
    hookimpl,
    tunable,
)
from ttcbench.geometry import inverse_size_estimate


class Saturated(Segmenter):
    """Largest strongly coloured region; its bounding-box height."""

    name = "saturated"

    class Params(Params):
        s_min: int = Field(100, ge=0, le=255, description="least HSV saturation",
                           json_schema_extra=tunable(40, 200))
        v_min: int = Field(40, ge=0, le=255, description="least HSV value")
        min_area_px: int = Field(12, ge=1, description="smaller regions are no detection")
        notes: dict[str, Any] = Field({}, description="free-form values, recorded with the "
                                      "run and otherwise unused")

    def segment(self, frame):
        if frame.shape[0] < 2 or frame.shape[1] < 2:
            return None
        hsv = cv2.cvtColor(frame, cv2.COLOR_BGR2HSV)
        p = self.params
        mask = ((hsv[..., 1] >= p.s_min) & (hsv[..., 2] >= p.v_min)).astype(np.uint8)
        n, _, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
        if n <= 1:
            return None
        best = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
        x, y, w, h, area = (int(v) for v in stats[best, :5])
        if area < p.min_area_px:
            return None
        ih, iw = mask.shape
        return Detection(bbox=(float(x), float(y), float(w), float(h)), area=float(area),
                         size=float(h),
                         touches_border=x == 0 or y == 0 or x + w >= iw or y + h >= ih)


class InverseLine(SizeModel):
    """Least-squares line through the last inverse sizes; TTC = -y / y_rate."""

    name = "inverse-line"

    class Params(SizeModelParams):
        # a search space, declared as any plugin does: ttcbench tune gives it the same budget
        window: int = Field(10, ge=2, le=1000, description="frames in the line fit",
                            json_schema_extra=tunable(3, 30))

    def reset(self):
        self.y = deque(maxlen=self.params.window)
        self.est = inverse_size_estimate(math.nan, math.nan, self.camera.focal_px)
        self.line = (math.nan, math.nan)

    def update(self, z):
        size = self.usable(z)
        self.y.append(math.nan if size is None else self.camera.focal_px / size)
        y = np.asarray(self.y, float)
        t = np.arange(len(y), dtype=float)
        ok = np.isfinite(y)
        if ok.sum() >= 2 and np.ptp(t[ok]) > 0:
            rate, level = np.polyfit(t[ok], y[ok], 1)
            self.line = (float(level + rate * t[-1]), float(rate))
            self.est = inverse_size_estimate(*self.line, self.camera.focal_px)
        return self.est

    def forecast(self, steps):
        y, rate = self.line
        j = np.arange(1, steps + 1)
        with np.errstate(divide="ignore", invalid="ignore"):
            return self.camera.focal_px / (y + rate * j)


class SlowLine(InverseLine):
    """``inverse-line`` that takes ``delay_ms`` per frame."""

    name = "slow-line"

    class Params(InverseLine.Params):
        delay_ms: float = Field(2.0, ge=0, le=1000, description="sleep per frame")

    def update(self, z):
        time.sleep(self.params.delay_ms / 1000)
        return super().update(z)


@hookimpl
def ttcbench_segmenters():
    return [Saturated]


@hookimpl
def ttcbench_size_models():
    return [InverseLine, SlowLine]

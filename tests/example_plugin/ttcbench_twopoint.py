"""A minimal third-party size model: TTC from the last two inverse sizes."""

import math

import numpy as np
from pydantic import Field

from ttcbench import Estimate, SizeModel, SizeModelParams, hookimpl


class TwoPoint(SizeModel):
    """Two-point inverse size: tau = y_k / (y_(k-gap) - y_k) * gap, y = 1/S'."""

    name = "twopoint"

    class Params(SizeModelParams):  # adds 'border' (skip or use border-cut regions)
        gap: int = Field(1, ge=1, le=100, description="frames between the two sizes")

    def reset(self):
        self.y = []
        self.est = Estimate(size=math.nan, size_rate=math.nan, ttc_frames=math.nan)

    def update(self, z):
        size = self.usable(z)  # None for a missing, invalid or (by default) border-cut one
        self.y.append(math.nan if size is None else 1.0 / size)
        g = self.params.gap
        if len(self.y) > g and math.isfinite(self.y[-1]) and math.isfinite(self.y[-1 - g]):
            y, dy = self.y[-1], (self.y[-1] - self.y[-1 - g]) / g
            ttc = -y / dy if dy < 0 else math.inf
            self.est = Estimate(size=1 / y, size_rate=-dy / y**2, ttc_frames=ttc, contact_in=ttc)
        return self.est

    def forecast(self, steps):
        ttc, j = self.est.ttc_frames, np.arange(1, steps + 1)
        if not 0 < ttc < math.inf:
            return np.full(steps, self.est.size)
        with np.errstate(divide="ignore"):
            return self.est.size / (1 - j / ttc)  # 1/S' falls linearly to 0 at ttc


@hookimpl
def ttcbench_size_models():
    return [TwoPoint]

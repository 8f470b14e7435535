"""A model with an extra per-frame output (``Estimate.extra``)."""

import math

import numpy as np

from ttcbench import Estimate, SizeModel, hookimpl


class Confident(SizeModel):
    """Reports a growing 'confidence' beside a constant estimate."""

    name = "confident"

    def reset(self):
        self.k = 0

    def update(self, z):
        est = Estimate(size=math.nan, size_rate=math.nan, ttc_frames=math.inf,
                       extra={"confidence": self.k / 10})
        self.k += 1
        return est

    def forecast(self, steps):
        return np.full(steps, np.nan)


@hookimpl
def ttcbench_size_models():
    return [Confident]

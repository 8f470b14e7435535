"""Faulty third-party models: one raises mid-sequence, one returns a negative TTC."""

import math

import numpy as np

from ttcbench import Estimate, SizeModel, hookimpl


class Crashes(SizeModel):
    """Raises on frame 15."""

    name = "crashes"

    def reset(self):
        self.k = 0

    def update(self, z):
        self.k += 1
        if self.k == 15:
            raise RuntimeError("boom on frame 15")
        return Estimate(size=math.nan, size_rate=math.nan, ttc_frames=math.inf)

    def forecast(self, steps):
        return np.full(steps, np.nan)


class Negative(Crashes):
    """Returns a negative TTC."""

    name = "negative"

    def update(self, z):
        return Estimate(size=1.0, size_rate=1.0, ttc_frames=-3.0)


@hookimpl
def ttcbench_size_models():
    return [Crashes, Negative]

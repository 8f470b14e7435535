"""A well-behaved third-party plugin module (registers one model)."""

import math

import numpy as np

from ttcbench import Estimate, SizeModel, hookimpl


class Constant(SizeModel):
    """Always says 'not approaching'."""

    name = "constant"

    def reset(self):
        pass

    def update(self, z):
        return Estimate(size=math.nan, size_rate=math.nan, ttc_frames=math.inf)

    def forecast(self, steps):
        return np.full(steps, np.nan)


@hookimpl
def ttcbench_size_models():
    return [Constant]

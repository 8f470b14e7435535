"""Hostile plugins that call sys.exit inside their methods."""

import math
import sys

import numpy as np

from ttcbench import Estimate, Segmenter, SizeModel, hookimpl


class ExitsModel(SizeModel):
    """Calls sys.exit(3) on frame 5."""

    name = "exits-model"

    def reset(self):
        self.k = 0

    def update(self, z):
        self.k += 1
        if self.k == 5:
            sys.exit(3)
        return Estimate(size=math.nan, size_rate=math.nan, ttc_frames=math.inf)

    def forecast(self, steps):
        return np.full(steps, np.nan)


class ExitsSegmenter(Segmenter):
    """Raises SystemExit on its third frame."""

    name = "exits-segmenter"

    def reset(self):
        self.k = 0

    def segment(self, frame):
        self.k += 1
        if self.k == 3:
            raise SystemExit("segmenter gave up")
        return None


@hookimpl
def ttcbench_size_models():
    return [ExitsModel]


@hookimpl
def ttcbench_segmenters():
    return [ExitsSegmenter]

"""A size model that raises on frame 20 and a segmenter that raises on frame 10."""

import math

import numpy as np

from ttcbench import Detection, Estimate, Segmenter, SizeModel, hookimpl


class RaisesMidway(SizeModel):
    """Raises on its 20th frame."""

    name = "raises-midway"

    def reset(self):
        self.k = 0

    def update(self, z):
        self.k += 1
        if self.k == 20:
            raise ZeroDivisionError("the plugin divided by zero on frame 20")
        return Estimate(size=math.nan, size_rate=math.nan, ttc_frames=math.nan)

    def forecast(self, steps):
        return np.full(steps, np.nan)


class SegmenterRaises(Segmenter):
    """Finds the whole frame, then raises on frame 10."""

    name = "segmenter-raises"

    def reset(self):
        self.k = 0

    def segment(self, frame):
        self.k += 1
        if self.k == 10:
            raise MemoryError("the segmenter ran out of memory on frame 10")
        h, w = frame.shape[:2]
        return Detection(bbox=(0, 0, w, h), area=float(w * h), size=float(h))


@hookimpl
def ttcbench_size_models():
    return [RaisesMidway]


@hookimpl
def ttcbench_segmenters():
    return [SegmenterRaises]

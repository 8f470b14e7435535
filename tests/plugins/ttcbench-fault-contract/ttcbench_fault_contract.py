"""Size models that return a negative TTC, a wrong type, a string, and a nan-size detection."""

import math

import numpy as np

from ttcbench import Detection, Estimate, Segmenter, SizeModel, hookimpl


class _Base(SizeModel):
    def reset(self):
        pass

    def forecast(self, steps):
        return np.full(steps, np.nan)


class NegativeTTC(_Base):
    """Negative TTC for a receding obstacle."""

    name = "negative-ttc"

    def update(self, z):
        return Estimate(size=10.0, size_rate=-1.0, ttc_frames=-10.0)


class WrongType(_Base):
    """Returns a tuple."""

    name = "wrong-type"

    def update(self, z):
        return (1.0, 2.0, 3.0)


class StringTTC(_Base):
    """Returns a TTC as text."""

    name = "string-ttc"

    def update(self, z):
        return Estimate(size=1.0, size_rate=1.0, ttc_frames="soon")


class NanSize(Segmenter):
    """Returns a detection of nan size."""

    name = "nan-size"

    def segment(self, frame):
        return Detection(bbox=(0, 0, 1, 1), area=1.0, size=math.nan)


@hookimpl
def ttcbench_size_models():
    return [NegativeTTC, WrongType, StringTTC]


@hookimpl
def ttcbench_segmenters():
    return [NanSize]

"""The conformance kit must catch broken plugins, not only pass good ones."""

import math
import random

import numpy as np
import pytest

from ttcbench import Detection, Estimate, Segmenter, SizeModel
from ttcbench.testing import check_segmenter, check_size_model, size_model_checks


class GoodModel(SizeModel):
    """Exact tau on the last two sizes of a constant-speed approach."""

    name = "good"

    def reset(self):
        self.prev = math.nan
        self.last = Estimate(size=math.nan, size_rate=math.nan, ttc_frames=math.nan)

    def update(self, z):
        s = z.size if z is not None and 1e-3 < z.size < 1e6 else math.nan
        if math.isfinite(s) and math.isfinite(self.prev):
            y0, y1 = 1 / self.prev, 1 / s
            ttc = y1 / (y0 - y1) if y0 > y1 else math.inf
            self.last = Estimate(size=s, size_rate=s - self.prev, ttc_frames=ttc)
        if math.isfinite(s):
            self.prev = s
        return self.last

    def forecast(self, steps):
        j = np.arange(1, steps + 1)
        t = self.last.ttc_frames
        if not math.isfinite(t) or t <= 0:
            return np.full(steps, self.last.size)
        with np.errstate(divide="ignore"):
            return self.last.size / (1 - j / t)


class NegativeTTC(GoodModel):
    """Reports receding obstacles with a negative TTC."""

    def update(self, z):
        est = super().update(z)
        if est.ttc_frames == math.inf:
            return Estimate(size=est.size, size_rate=est.size_rate, ttc_frames=-1.0)
        return est


class Noisy(GoodModel):
    """Not deterministic."""

    def update(self, z):
        est = super().update(z)
        return Estimate(size=est.size + random.random(), size_rate=est.size_rate,
                        ttc_frames=est.ttc_frames)


class Lagging(GoodModel):
    """TTC biased by 20 %."""

    def update(self, z):
        est = super().update(z)
        return Estimate(size=est.size, size_rate=est.size_rate, ttc_frames=est.ttc_frames * 1.2)


class Unpicklable(GoodModel):
    """Keeps a lambda."""

    def reset(self):
        super().reset()
        self.hook = lambda x: x


def test_good_model_passes():
    check_size_model(GoodModel, registered=False)


@pytest.mark.parametrize(("cls", "check"), [
    (NegativeTTC, "negative TTC"),
    (Noisy, "deterministic"),
    (Lagging, "noiseless_accuracy"),
    (Unpicklable, "pickle"),
])
def test_broken_models_are_caught(cls, check):
    with pytest.raises(AssertionError, match=check):
        for c in size_model_checks(cls, registered=False):
            c()


def test_unregistered_model_is_caught():
    with pytest.raises(AssertionError, match="'registered': raised PluginError: unknown model"):
        check_size_model(GoodModel)


class WrongSize(Segmenter):
    """Reports the whole frame."""

    name = "wrong-size"

    def segment(self, frame):
        h, w = frame.shape[:2]
        return Detection(bbox=(0, 0, w, h), area=w * h, size=float(h))


def test_wrong_segmenter_is_caught():
    with pytest.raises(AssertionError, match="size_on_rendered_frame"):
        check_segmenter(WrongSize, registered=False)


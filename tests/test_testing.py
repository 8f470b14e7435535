"""The conformance kit must catch broken plugins, not only pass good ones."""

import math
import random

import numpy as np
import pytest

from ttcbench import Detection, Estimate, Segmenter, SizeModel
from ttcbench.testing import check_segmenter, check_size_model, size_model_checks


class GoodModel(SizeModel):
    """Tau of a line through the last 15 inverse sizes; no approach unless it is significant."""

    name = "good"

    def reset(self):
        self.ys = []
        self.last = Estimate(size=math.nan, size_rate=math.nan, ttc_frames=math.nan)

    def update(self, z):
        s = z.size if z is not None and 1e-3 < z.size < 1e6 else math.nan
        if math.isfinite(s):
            self.ys = [*self.ys, 1 / s][-15:]
        if len(self.ys) >= 3:
            t = np.arange(len(self.ys)) - (len(self.ys) - 1) / 2
            y = np.asarray(self.ys)
            slope = float(t @ y / (t @ t))
            resid = y - y.mean() - slope * t
            se = math.sqrt(float(resid @ resid) / max(len(y) - 2, 1) / float(t @ t))
            y_now = float(y.mean() + slope * t[-1])
            ttc = y_now / -slope if slope < -3 * se and y_now > 0 else math.inf
            self.last = Estimate(size=1 / y_now, size_rate=-slope / y_now ** 2, ttc_frames=ttc)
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



def test_a_kit_without_hypothesis_names_the_extra_not_the_plugin(monkeypatch):
    import sys

    from ttcbench.testing import KitDependencyError

    monkeypatch.setitem(sys.modules, "hypothesis", None)  # as if it were not installed
    with pytest.raises(KitDependencyError, match=r"needs 'hypothesis'.*no fault of the plugin"
                                                 r".*robot-ttcbench\[testing\]"):
        check_size_model(GoodModel, registered=False)

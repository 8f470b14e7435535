"""A model with an extra per-frame output (``Estimate.extra``) and a policy that reads it."""

import math

import numpy as np

from ttcbench import Estimate, Policy, SizeModel, hookimpl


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


class ConfidenceGate(Policy):
    """Warns once the model is at least half sure."""

    name = "confidence-gate"

    def decide(self, est):
        value = est.extra.get("confidence")
        return value is not None and value >= 0.5


@hookimpl
def ttcbench_size_models():
    return [Confident]


@hookimpl
def ttcbench_policies():
    return [ConfidenceGate]

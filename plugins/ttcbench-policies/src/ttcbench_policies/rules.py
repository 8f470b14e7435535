"""Warning rules on the point estimate: ``threshold`` (the baseline) and ``hysteresis``."""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from ttcbench import Estimate, Params, Policy

__all__ = ["Hysteresis", "HysteresisParams", "Threshold", "ThresholdParams", "time_s"]


def time_s(est: Estimate, on: Literal["ttc", "contact"], fps: float) -> float:
    """The estimate's TTC or time to the forecast contact, in seconds (nan when unknown)."""
    frames = est.ttc_frames if on == "ttc" else est.contact_in
    if frames is None or math.isnan(frames) or frames < 0:
        return math.nan
    return frames / fps


class ThresholdParams(Params):
    """Options of ``threshold``."""

    ttc_s: float = Field(2.0, gt=0, description="warn while the time is below this, s")
    on: Literal["ttc", "contact"] = Field(
        "ttc", description="the predicted TTC (tau margin) or the time to the forecast contact")


class Threshold(Policy):
    """Warn on every frame whose predicted TTC is below ``ttc_s`` (the baseline rule).

    With ``on: contact`` the time is that to the model's forecast contact within the horizon
    (for a model with acceleration, inf when it expects the robot to stop short).
    """

    name = "threshold"
    Params = ThresholdParams
    params: ThresholdParams

    def decide(self, est: Estimate) -> bool:
        """Warn when the time is known and below ``ttc_s``."""
        return time_s(est, self.params.on, self.fps) < self.params.ttc_s


class HysteresisParams(Params):
    """Options of ``hysteresis``."""

    on_s: float = Field(2.0, gt=0, description="switch on when the TTC falls below this, s")
    off_s: float = Field(2.5, gt=0, description="switch off only when it rises above this, s")
    min_on_s: float = Field(0.5, ge=0, description="least time a warning stays on, s")

    @model_validator(mode="after")
    def _ordered(self) -> HysteresisParams:
        if self.off_s < self.on_s:
            raise ValueError(f"'off_s' must be >= 'on_s' (got {self.off_s} < {self.on_s})")
        return self


class Hysteresis(Policy):
    """Switch on below ``on_s``, off above ``off_s`` after at least ``min_on_s``.

    A TTC that hovers about one threshold no longer toggles the warning: it takes a rise of
    ``off_s`` - ``on_s`` (and the minimum on-time) to end a warning, so one approach gives one
    alarm. An unknown TTC keeps the current state.
    """

    name = "hysteresis"
    Params = HysteresisParams
    params: HysteresisParams

    def reset(self) -> None:
        """Start switched off."""
        self.on = False
        self.on_frames = 0

    def decide(self, est: Estimate) -> bool:
        """Apply the two thresholds and the minimum on-time."""
        t = time_s(est, "ttc", self.fps)
        if not self.on:
            if t < self.params.on_s:
                self.on, self.on_frames = True, 0
            return self.on
        self.on_frames += 1
        held = self.on_frames >= self.params.min_on_s * self.fps
        if held and (t > self.params.off_s or t == math.inf):
            self.on = False
        return self.on

r"""Policies that use what a model knows beyond its point estimate.

``probabilistic`` reads the model's predictive interval as a belief on the expansion rate
(:mod:`ttcbench.intervals`); ``stop-aware`` uses the acceleration of the apparent size to
tell a robot that will stop short from one that will not.
"""

from __future__ import annotations

import math
from collections import deque

from pydantic import Field, model_validator

from ttcbench import Estimate, Params, Policy
from ttcbench.intervals import prob_within, rate_belief

from .rules import time_s

__all__ = ["Probabilistic", "ProbabilisticParams", "StopAware", "StopAwareParams", "tau_rate"]


class ProbabilisticParams(Params):
    """Options of ``probabilistic``."""

    ttc_s: float = Field(2.0, gt=0, description="the horizon of the contact probability, s")
    p: float = Field(0.9, gt=0, lt=1, description="warn when P(contact within ttc_s) > p")
    p_off: float = Field(0.5, gt=0, lt=1, description="a warning ends when the probability "
                         "falls below this (<= p: a probability that hovers about p does not "
                         "toggle it)")
    always_s: float = Field(1.2, ge=0, description="below this TTC always warn, s")


    @model_validator(mode="after")
    def _ordered(self) -> ProbabilisticParams:
        if self.p_off > self.p:
            raise ValueError(f"'p_off' must be <= 'p' (got {self.p_off} > {self.p})")
        return self


class Probabilistic(Policy):
    r"""Warn when the probability that contact comes within ``ttc_s`` exceeds ``p``.

    The model's contact interval (else its TTC interval) is read as a Gaussian belief
    :math:`r \sim N(\hat r, \sigma_r^2)` on the rate 1/TTC (:func:`ttcbench.intervals.rate_belief`)
    and :math:`P = P(r > 1/W)`, W = ``ttc_s`` x fps frames. With p = 0.5 this is the threshold
    rule on the belief's centre; p = 0.9 warns only when the interval's upper end at 80 %
    two-sided coverage is within ``ttc_s``: wide intervals (a lost track, a model not yet
    settled, a robot that may be stopping) wait for evidence, and the 1 s a warning needs
    before contact leaves room for that. Below ``always_s`` (the 1 s lead a warning needs,
    plus a margin) there is no time left to wait: a point TTC below it warns whatever the
    interval, so an obstacle lost at close range (grown out of the image) is not missed.
    A warning, once on, lasts while the probability stays above ``p_off``. Without an
    interval: the threshold rule on the point estimate.
    """

    name = "probabilistic"
    Params = ProbabilisticParams
    params: ProbabilisticParams

    def reset(self) -> None:
        """Start switched off."""
        self.on = False

    def probability(self, est: Estimate) -> float:
        """P(contact within ``ttc_s``) by the model's interval (nan without one)."""
        interval, point = est.contact_interval, est.contact_in
        if interval is None:
            interval, point = est.ttc_interval, est.ttc_frames
        if interval is None:
            return math.nan
        rate, std = rate_belief(math.nan if point is None else point, interval, est.level)
        return prob_within(self.params.ttc_s * self.fps, rate, std)

    def decide(self, est: Estimate) -> bool:
        """Warn when the probability exceeds ``p`` (no interval: TTC below ``ttc_s``)."""
        t = time_s(est, "ttc", self.fps)
        prob = self.probability(est)
        if math.isnan(prob):
            self.on = t < self.params.ttc_s
        else:
            self.on = (prob > (self.params.p_off if self.on else self.params.p)
                       or t < self.params.always_s)
        return self.on


def tau_rate(est: Estimate) -> float:
    r"""The rate of change of the TTC from the size's acceleration: :math:`1 - S\ddot S/\dot S^2`.

    For tau = S/Ṡ (S the apparent size), :math:`\dot\tau = 1 - S\ddot S/\dot S^2`: -1 at
    constant closing speed; nan without an acceleration or an approach.
    """
    s, v, a = est.size, est.size_rate, est.size_accel
    if not (math.isfinite(s) and math.isfinite(v) and math.isfinite(a)) or v <= 0:
        return math.nan
    v2 = v * v
    if v2 == 0.0:  # a rate so small that its square underflows: no measurable approach
        return math.nan
    rate = 1.0 - s * a / v2
    return rate if math.isfinite(rate) else math.nan


class StopAwareParams(Params):
    """Options of ``stop-aware``."""

    ttc_s: float = Field(2.0, gt=0, description="warn below this TTC unless stopping, s")
    stop_tau_rate: float = Field(-0.5, ge=-1, lt=0, description="a TTC falling slower than "
                                 "this per frame means the robot stops short (Lee, 1976)")
    window_s: float = Field(0.5, gt=0, description="models without acceleration: the TTC "
                            "slope is fitted over this time, s")
    always_s: float = Field(1.2, ge=0, description="below this TTC always warn, s")


class StopAware(Policy):
    r"""Warn below ``ttc_s`` unless the robot is braking hard enough to stop short.

    Under a constant deceleration the TTC's rate :math:`\dot\tau = -1 + d\ddot d/\dot d^2`
    tells whether the robot stops before contact: it does exactly when :math:`\dot\tau >
    -1/2` (Lee, 1976), and at constant speed :math:`\dot\tau = -1`. The rate comes from the
    model's size acceleration (:func:`tau_rate`) where it estimates one, else from a
    least-squares slope of the TTCs of the last ``window_s``. Below ``always_s`` it warns
    whatever the braking: the decision then is the brakes', and the estimate of
    :math:`\dot\tau` must not be what stands between the robot and a missed warning.
    """

    name = "stop-aware"
    Params = StopAwareParams
    params: StopAwareParams

    def reset(self) -> None:
        """Forget the TTC history."""
        self.history: deque[float] = deque(maxlen=max(int(self.params.window_s * self.fps), 3))

    def _slope(self) -> float:
        values = list(self.history)
        m = len(values)
        if m < 3 or not all(math.isfinite(v) for v in values):
            return math.nan
        centre = (m - 1) / 2.0
        tt = sum((i - centre) ** 2 for i in range(m))
        return sum((i - centre) * v for i, v in enumerate(values)) / tt

    def decide(self, est: Estimate) -> bool:
        """Warn when the TTC is below ``ttc_s`` and the robot is not stopping short."""
        self.history.append(est.ttc_frames)
        t = time_s(est, "ttc", self.fps)
        if not t < self.params.ttc_s:
            return False
        if t < self.params.always_s:
            return True
        rate = tau_rate(est)
        if math.isnan(rate):
            rate = self._slope()
        return not rate > self.params.stop_tau_rate

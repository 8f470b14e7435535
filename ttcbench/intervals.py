r"""Predictive intervals of the TTC, read as a Gaussian belief on the expansion rate.

The expansion rate :math:`r = \dot S'/S' = 1/\tau` (1/frame) is what a size model measures:
it is linear in the states of the models on the inverse size (:math:`r = -\dot y/y`), it
is 0 when the robot stands still and negative when it backs off, so a Gaussian belief
:math:`r \sim N(\hat r, \sigma_r^2)` covers approach, standstill and retreat with one
distribution, and "never" is simply :math:`r \le 0`. A belief at level L gives the TTC
interval

.. math:: [1/(\hat r + z\sigma_r),\; 1/(\hat r - z\sigma_r)], \quad z = \Phi^{-1}((1+L)/2),

an end being ``inf`` where its rate is <= 0, and the probability of contact within W frames
:math:`P(r > 1/W) = 1 - \Phi((1/W - \hat r)/\sigma_r)`.

Models use :func:`rate_interval` to state their intervals; warning policies and the
calibration metrics read any model's interval back with :func:`rate_belief`, so for the
built-in models (whose intervals are symmetric in r) the reading is exact. Units: frames.
"""

from __future__ import annotations

import math
from collections import deque
from functools import lru_cache
from statistics import NormalDist

import numpy as np
from numpy.typing import NDArray

from ttcbench._api.values import Estimate

__all__ = ["NIS_WINDOW", "InnovationWindow", "inverse_size_rate", "prob_within", "rate_belief",
           "rate_belief_arrays",
           "rate_interval", "relative_rate", "with_intervals", "z_score"]

_NORMAL = NormalDist()
#: innovations whose mean normalised square scales an interval's covariance
NIS_WINDOW = 30
Interval = tuple[float, float]


@lru_cache(maxsize=64)
def z_score(level: float) -> float:
    """The two-sided standard-normal quantile of coverage ``level`` (1.645 for 0.9)."""
    if not 0.0 < level < 1.0:
        raise ValueError(f"'level' must be in (0, 1) (got {level!r})")
    return _NORMAL.inv_cdf(0.5 + level / 2.0)


def rate_interval(rate: float, rate_std: float, level: float) -> Interval | None:
    """The TTC interval (frames) of the belief r ~ N(rate, rate_std²), or None if undefined.

    ``(lo, hi)`` with ``hi = inf`` when r <= 0 (no contact) is within the interval and
    ``(inf, inf)`` when the whole interval is r <= 0.
    """
    if not (math.isfinite(rate) and math.isfinite(rate_std) and rate_std >= 0):
        return None
    half = z_score(level) * rate_std
    top, bottom = rate + half, rate - half
    return (1.0 / top if top > 0 else math.inf, 1.0 / bottom if bottom > 0 else math.inf)


def rate_belief(ttc: float, interval: Interval | None, level: float) -> tuple[float, float]:
    """Read a TTC interval back as a Gaussian belief on r: ``(rate, rate_std)``.

    Both ends finite: the midpoint and half-width in r. Upper end inf (no contact is within
    the interval): the belief is centred on the point estimate 1/ttc and its spread comes
    from the lower end; with an infinite point too, the centre is taken as 0 (standing
    still), the most alarming reading that agrees with the interval. ``(nan, nan)`` without
    an interval.
    """
    if interval is None:
        return math.nan, math.nan
    lo, hi = interval
    if not (math.isfinite(lo) or math.isfinite(hi)):
        return -math.inf, 0.0  # surely not approaching
    if math.isnan(lo) or math.isnan(hi):
        return math.nan, math.nan
    z = z_score(level)
    top = 1.0 / lo if lo > 0 else math.inf
    if math.isinf(top):
        return math.inf, 0.0  # contact now
    if math.isfinite(hi):
        bottom = 1.0 / hi
        return (top + bottom) / 2.0, (top - bottom) / (2.0 * z)
    centre = 1.0 / ttc if math.isfinite(ttc) and ttc > 0 else 0.0
    centre = min(centre, top)
    return centre, (top - centre) / z


def prob_within(frames: float, rate: float, rate_std: float) -> float:
    """P(contact within ``frames``) = P(r > 1/frames) under r ~ N(rate, rate_std²)."""
    if math.isnan(rate) or math.isnan(rate_std) or frames <= 0:
        return math.nan if math.isnan(rate) else 0.0
    threshold = 1.0 / frames
    if rate_std <= 0 or math.isinf(rate):
        return 1.0 if rate > threshold else 0.0
    return 1.0 - _NORMAL.cdf((threshold - rate) / rate_std)


def inverse_size_rate(y: float, v: float, p_yy: float, p_yv: float,
                      p_vv: float) -> tuple[float, float]:
    r"""Expansion rate and its std for a state on the inverse size (delta method).

    :math:`r = -\dot y/y` with gradient :math:`(\dot y/y^2, -1/y)` and the covariance
    entries of :math:`(y, \dot y)`: :math:`\sigma_r^2 = g P g^T`.
    """
    if not (y > 0 and math.isfinite(v)):
        return math.nan, math.nan
    g0, g1 = v / (y * y), -1.0 / y
    var = g0 * g0 * p_yy + 2.0 * g0 * g1 * p_yv + g1 * g1 * p_vv
    return -v / y, math.sqrt(max(var, 0.0))


def relative_rate(x: float, x_rate: float, p_xx: float, p_xr: float,
                  p_rr: float) -> tuple[float, float]:
    r"""Expansion rate and its std for a state on the size or the angle (delta method).

    :math:`r = \dot x/x` (x = S' or theta, which grow while approaching) with gradient
    :math:`(-\dot x/x^2, 1/x)` and the covariance entries of :math:`(x, \dot x)`.
    """
    if not (x > 0 and math.isfinite(x_rate)):
        return math.nan, math.nan
    g0, g1 = -x_rate / (x * x), 1.0 / x
    var = g0 * g0 * p_xx + 2.0 * g0 * g1 * p_xr + g1 * g1 * p_rr
    return x_rate / x, math.sqrt(max(var, 0.0))


def with_intervals(est: Estimate, ttc_interval: Interval | None,
                   contact_interval: Interval | None, level: float,
                   size_accel: float | None = None) -> Estimate:
    """``est`` with its intervals (and acceleration) set.

    A direct copy, for the per-frame path: ``dataclasses.replace`` costs about 10 us.
    """
    return Estimate(size=est.size, size_rate=est.size_rate, ttc_frames=est.ttc_frames,
                    contact_in=est.contact_in, ttc_interval=ttc_interval,
                    contact_interval=contact_interval, level=level,
                    size_accel=est.size_accel if size_accel is None else size_accel,
                    extra=est.extra)


def rate_belief_arrays(ttc: NDArray[np.float64], lo: NDArray[np.float64],
                       hi: NDArray[np.float64], level: NDArray[np.float64]
                       ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """:func:`rate_belief` of whole columns (nan where a frame has no interval)."""
    z = np.array([z_score(float(v)) if 0 < v < 1 else np.nan for v in level.tolist()])
    with np.errstate(divide="ignore", invalid="ignore"):
        top = np.where(lo > 0, 1.0 / lo, np.inf)
        bottom = np.where(np.isfinite(hi), 1.0 / hi, np.nan)
        centre = np.where(np.isfinite(ttc) & (ttc > 0), 1.0 / ttc, 0.0)
        centre = np.minimum(centre, top)
        both = np.isfinite(hi)
        rate = np.where(both, (top + bottom) / 2.0, centre)
        std = np.where(both, (top - bottom) / (2.0 * z), (top - centre) / z)
    never = np.isinf(lo) & np.isinf(hi)
    rate, std = np.where(never, -np.inf, rate), np.where(never, 0.0, std)
    now = np.isinf(top) & ~never
    rate, std = np.where(now, np.inf, rate), np.where(now, 0.0, std)
    missing = np.isnan(lo) | np.isnan(hi) | np.isnan(z)
    return np.where(missing, np.nan, rate), np.where(missing, np.nan, std)


class InnovationWindow:
    r"""Mean normalised innovation squared (NIS) of the last updates: a consistency factor.

    A filter whose model and noise are right has innovations :math:`\nu` of variance S, a
    mean NIS :math:`\overline{\nu^2/S}` near 1. When the measurements scatter more than the
    filter expects (a segmenter noisier than ``sigma_px``, a speed change), the mean NIS
    exceeds 1 and the filter's covariance is too small by about that factor; the intervals
    use :math:`P \cdot \max(1, \overline{\nu^2/S})` (covariance matching), the filter itself
    is unchanged.
    """

    def __init__(self, n: int = NIS_WINDOW) -> None:
        self.values: deque[float] = deque(maxlen=n)
        self._sum = 0.0

    def push(self, innovation: float, variance: float) -> None:
        """Record one update's innovation and its predicted variance."""
        if variance > 0 and math.isfinite(innovation):
            if len(self.values) == self.values.maxlen:
                self._sum -= self.values[0]
            nis = innovation * innovation / variance
            self.values.append(nis)
            self._sum += nis

    def factor(self, cap: float = 100.0) -> float:
        """The covariance factor: the mean NIS, at least 1 and at most ``cap``."""
        if not self.values:
            return 1.0
        return min(max(self._sum / len(self.values), 1.0), cap)

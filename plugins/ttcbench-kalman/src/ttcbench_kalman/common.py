"""Pieces shared by the Kalman size models: rate estimation, innovation statistics, intervals."""

from __future__ import annotations

import functools
import math
from collections import deque

import numpy as np
from numpy.typing import NDArray

from ttcbench.geometry import IntervalsOf
from ttcbench.intervals import inverse_size_rate, rate_interval

Interval = tuple[float, float]

__all__ = ["SlopeWindow", "contact_rate", "inverse_intervals",
           "size_accel"]

class SlopeWindow:
    """Least-squares slope (per frame) of the last ``n`` values of a series."""

    def __init__(self, n: int) -> None:
        self.values: deque[float] = deque(maxlen=n)

    def push(self, value: float) -> None:
        """Append the newest value (one per frame)."""
        self.values.append(value)

    def fit(self) -> tuple[float, float, float]:
        """Least-squares line through the window: (value at its centre, slope, lag).

        The line estimates value and slope at the window's centre, ``lag = (m - 1) / 2``
        frames before the newest value; all nan with fewer than 2 values. Sets
        ``residual_var``, the residuals' variance (nan with fewer than 3 values), and ``tt``,
        the sum of the squared centred times.
        """
        m = len(self.values)
        self.residual_var = math.nan
        if m < 2:
            return math.nan, math.nan, math.nan
        t, tt = _centred_times(m)
        v = np.fromiter(self.values, float, m)
        mean, slope = float(v.mean()), float(t @ v) / tt
        if m > 2:  # the residual sum of squares of a line fit, from sums
            rss = float(v @ v) - m * mean * mean - slope * slope * tt
            self.residual_var = max(rss, 0.0) / (m - 2)
        self.tt = tt
        return mean, slope, (m - 1) / 2.0


@functools.lru_cache(maxsize=64)
def _centred_times(m: int) -> tuple[NDArray[np.float64], float]:
    t = np.arange(m, dtype=np.float64) - (m - 1) / 2.0
    return t, float(t @ t)


def size_accel(y: float, v: float, a: float, focal_px: float) -> float:
    r"""d²S'/dt² (px/frame²) of S' = f/y: :math:`f(2\dot y^2/y^3 - \ddot y/y^2)`."""
    if not (y > 0 and math.isfinite(v) and math.isfinite(a)):
        return math.nan
    return focal_px * (2.0 * v * v / y ** 3 - a / (y * y))


def contact_rate(y: float, v: float, a: float, c: float,
                 P: list[list[float]]) -> tuple[float, float]:
    r"""The contact rate g = 1/c and its std, c the first root of :math:`y + vt + at^2/2`.

    Implicit differentiation of the root: :math:`dc = -(dy + c\,dv + c^2/2\,da)/(v + ac)`,
    and :math:`dg = -dc/c^2` (delta method with the covariance P of (y, v, a), as nested
    lists: indexing numpy scalars would cost more than the arithmetic).
    """
    slope = v + a * c
    if not (math.isfinite(c) and c > 0 and slope < 0):
        return math.nan, math.nan
    k = 1.0 / (slope * c * c)
    g = (k, k * c, k * 0.5 * c * c)
    p0, p1, p2 = P[0], P[1], P[2]
    var = (g[0] * (g[0] * p0[0] + 2.0 * (g[1] * p0[1] + g[2] * p0[2]))
           + g[1] * (g[1] * p1[1] + 2.0 * g[2] * p1[2]) + g[2] * g[2] * p2[2])
    return 1.0 / c, math.sqrt(max(var, 0.0))


def inverse_intervals(x: NDArray[np.float64], P: NDArray[np.float64], level: float,
                      scale: float = 1.0) -> IntervalsOf:
    """The intervals of a state on the inverse size, for :func:`inverse_size_estimate`.

    ``x`` = (y, y_rate[, y_accel]) with covariance ``scale`` x ``P``: the TTC interval of the
    rate r = -y_rate/y (delta method); with an acceleration the contact interval comes from
    :func:`contact_rate`, and a contact the model does not expect (the robot stops short)
    keeps the TTC's lower end and 'never'; without, the contact's is the TTC's.
    """
    xs, Ps = x.tolist(), P.tolist()

    def intervals(ttc: float, contact: float) -> tuple[Interval | None, Interval | None]:
        y, v = xs[0], xs[1]
        root = math.sqrt(scale)
        r, s = inverse_size_rate(y, v, Ps[0][0], Ps[0][1], Ps[1][1])
        ttc_iv = rate_interval(r, s * root, level)
        if ttc_iv is None or len(xs) < 3:
            return ttc_iv, ttc_iv
        if not math.isfinite(contact):
            return ttc_iv, (ttc_iv[0], math.inf)
        g, sg = contact_rate(y, v, xs[2], contact, Ps)
        return ttc_iv, rate_interval(g, sg * root, level) or (ttc_iv[0], math.inf)

    return intervals

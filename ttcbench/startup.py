r"""A forecast from the first few measurements: the weighted line through the inverse sizes.

A model that needs many frames before its own fit (an ARIMA fit, a system identification
window) would stay silent for half of a short approach: a 5 fps camera closing on a wall at
1 m/s has 20 frames in all. :func:`startup_estimate` answers from the third usable
measurement with what the first frames support, and an interval that says how little that is.

Model: the inverse size :math:`y = f/S'` (= Z/H, distance in obstacle sizes) is linear in
time at constant closing speed, :math:`y_k = a + b\,t_k` with :math:`t_k` the frame index
relative to the newest frame (so a is the level now and b the rate, per frame). The line is
fitted by weighted least squares with weights :math:`1/\sigma_k^2`,
:math:`\sigma_k = f\sigma_{S'}/S_k'^2` (a size error of :math:`\sigma_{S'}` px seen through
:math:`y = f/S'`). The noise :math:`\sigma_{S'}` is the larger of ``noise_px`` (a box edge
read to about half a pixel at each side) and what the residuals show (their reduced
chi-square, once there are residual degrees of freedom). The parameters' covariance is
:math:`\hat s^2 (X^T W X)^{-1}`.

TTC: :math:`\tau = -a/b` frames (inf when :math:`b \ge 0`). Interval: the expansion rate
:math:`r = -b/a` and its std by the delta method (:func:`~ttcbench.intervals.inverse_size_rate`),
widened by the ratio of Student's t quantile with n - 2 degrees of freedom to the normal one
(a residual variance from three points is itself uncertain: at n = 3 the interval is about
four times as wide as the normal one would be). Units: frames, pixels.

A line is one closing speed over its whole span, and the speed of a robot wanders: the line
gives the mean rate over the span T (s), not the rate now. With the fractional speed a random
walk of ``speed_change`` per square-root second (0.11: :data:`SPEED_CHANGE`, the same as
``inverse-kalman``'s), the rate now differs from the span's mean by a variance
:math:`(\text{speed\_change}\,r)^2\,T/3` (the endpoint of a random walk against its
average), added to :math:`\sigma_r^2` (when ``fps`` is given). Without it the statistical
std shrinks as the span grows while the error of the one-speed assumption grows: on the
shipped low-rate suites the line's 90 % interval held 26 % of the frames after 2-3 s.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike

from ttcbench._api.values import Estimate
from ttcbench.geometry import inverse_size_estimate
from ttcbench.intervals import inverse_size_rate, rate_interval, with_intervals, z_score

__all__ = ["MIN_STARTUP_POINTS", "SPEED_CHANGE", "startup_estimate", "startup_forecast",
           "t_quantile", "t_widening"]

#: the fewest usable measurements a line is fitted through (two fix it exactly, with no
#: word on its error; the third gives the first residual)
MIN_STARTUP_POINTS = 3
#: how much a closing speed wanders: the fractional speed's random walk per square-root second
SPEED_CHANGE = 0.11


def t_quantile(q: float, dof: int) -> float:
    """Student's t quantile ``q`` (> 0.5) with ``dof`` degrees of freedom.

    Exact for 1 and 2 degrees of freedom; otherwise the Cornish-Fisher expansion of Hill
    (Abramowitz & Stegun 26.7.5), within 0.1 % of the tables from 3 degrees of freedom on.
    """
    if dof == 1:
        return math.tan(math.pi * (q - 0.5))
    if dof == 2:
        return (2.0 * q - 1.0) / math.sqrt(2.0 * q * (1.0 - q))
    z = z_score(2.0 * q - 1.0)
    v = float(dof)
    return (z + (z**3 + z) / (4 * v) + (5 * z**5 + 16 * z**3 + 3 * z) / (96 * v**2)
            + (3 * z**7 + 19 * z**5 + 17 * z**3 - 15 * z) / (384 * v**3)
            + (79 * z**9 + 776 * z**7 + 1482 * z**5 - 1920 * z**3 - 945 * z)
            / (92160 * v**4))


@lru_cache(maxsize=256)
def t_widening(dof: int, level: float) -> float:
    """Student's t quantile over the normal one at two-sided coverage ``level``.

    The factor on a normal interval whose variance was estimated with ``dof`` degrees of
    freedom.
    """
    return t_quantile(0.5 + level / 2.0, dof) / z_score(level)


def startup_estimate(sizes: ArrayLike, focal_px: float, level: float = 0.9, *,
                     noise_px: float = 0.5, fps: float | None = None,
                     speed_change: float = SPEED_CHANGE) -> Estimate:
    """The estimate of the line through the inverse sizes ``sizes`` (oldest first, px).

    ``sizes`` holds one apparent size per frame up to the newest, nan where a frame had none
    (its time still counts). Fewer than :data:`MIN_STARTUP_POINTS` usable sizes give
    :meth:`Estimate.unknown`. The estimate has TTC and contact intervals at ``level``; with
    the frame rate ``fps`` they allow for a speed that wanders by ``speed_change`` (see the
    module).
    """
    s = np.asarray(sizes, float)
    t = np.arange(len(s), dtype=float) - (len(s) - 1)
    ok = np.isfinite(s) & (s > 0)
    n = int(ok.sum())
    if n < MIN_STARTUP_POINTS:
        return Estimate.unknown()
    t, s = t[ok], s[ok]
    y = focal_px / s
    sigma = focal_px * noise_px / (s * s)
    w = 1.0 / (sigma * sigma)
    X = np.stack([np.ones(n), t], axis=1)
    XtW = X.T * w
    info = XtW @ X
    if not np.isfinite(info).all() or abs(np.linalg.det(info)) < 1e-300:
        return Estimate.unknown()
    cov = np.linalg.inv(info)
    a, b = (float(v) for v in cov @ (XtW @ y))
    dof = n - 2
    chi2 = float(np.sum(w * (y - (a + b * t)) ** 2)) / dof
    cov = cov * max(chi2, 1.0)
    est = inverse_size_estimate(a, b, focal_px)
    if math.isnan(est.ttc_frames) or a <= 0:  # no line, or contact already: no interval
        return est
    r, r_std = inverse_size_rate(a, b, cov[0, 0], cov[0, 1], cov[1, 1])
    r_std *= t_widening(dof, level)
    if fps is not None and fps > 0:
        span_s = float(t[-1] - t[0]) / fps
        r_std = math.hypot(r_std, speed_change * r * math.sqrt(span_s / 3.0))
    iv = rate_interval(r, r_std, level)
    return est if iv is None else with_intervals(est, iv, iv, level)


def startup_forecast(est: Estimate, steps: int, focal_px: float) -> np.ndarray:
    """S' (px) for the next ``steps`` frames along the line of ``est`` (nan without one).

    The path of a :func:`startup_estimate`: :math:`f/(a + b j)`, j = 1..steps (negative
    past contact, as :meth:`~ttcbench.SizeModel.forecast` allows).
    """
    if not (math.isfinite(est.size) and est.size > 0 and math.isfinite(est.size_rate)):
        return np.full(steps, np.nan)
    a = focal_px / est.size
    b = -est.size_rate * focal_px / (est.size * est.size)
    j = np.arange(1, steps + 1, dtype=float)
    with np.errstate(divide="ignore"):
        return np.asarray(focal_px / (a + b * j), float)

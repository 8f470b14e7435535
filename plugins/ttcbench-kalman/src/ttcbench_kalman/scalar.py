"""The paper's scalar Kalman filter on the apparent angle (``scalar-kalman``)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from ttcbench import Estimate, Measurement, SizeModel, SizeModelParams, tunable
from ttcbench.calibration import ByTtc
from ttcbench.geometry import tau
from ttcbench.intervals import rate_interval
from ttcbench.startup import t_widening

from .common import SlopeWindow

__all__ = ["ScalarKalman", "ScalarKalmanParams"]


class ScalarKalmanParams(SizeModelParams):
    """Options of ``scalar-kalman``."""

    interval_scale: float = Field(
        1.4, gt=0, le=1000, description="calibration of the intervals (SizeModelParams): the "
        "split-conformal factor on the sound cells of the shipped suites' dev splits "
        "(ttcbench calibrate, docs/protocol.md)")
    interval_scale_by_ttc: ByTtc = Field(
        (8.52, 1.4, 0.7, 1.35), description="calibration by forecast time (SizeModelParams): the "
        "factors per bin on the same cells (forecasts below 1, 3, 6 s and beyond)")
    sigma_px: float = Field(1.0, gt=0, description="measurement noise std of S', px",
                            json_schema_extra=tunable(0.2, 5.0, log=True))
    process_std: float = Field(
        0.02, ge=0, description="process noise std per frame, as a fraction of theta",
        json_schema_extra=tunable(0.001, 0.3, log=True))
    mu_p: float = Field(0.0, description="drift of the state model (Eq. 5), rad per frame")
    rate_window_s: float = Field(
        0.33, gt=0, le=60, description="time spanned by the size-rate fit, s (at least 3 "
        "frames; 0.33 s: the former 10 frames at 30 fps)",
        json_schema_extra=tunable(0.1, 2.0, log=True))


class ScalarKalman(SizeModel):
    r"""Scalar Kalman filter on the apparent angle theta, TTC by the tau margin (the paper).

    State: the apparent angle :math:`\theta = 2\arctan(S'/2f)` in radians (Eqs. 3-4) with
    variance :math:`s^2` (rad²); S' is the measured size in px and f the focal length in px.

    Predict (Eq. 5, F = 1): :math:`\theta_1 = \mu_p + \theta`, :math:`s_1^2 = s^2 + q` with the
    process noise :math:`q = (\text{process\_std}\,\theta)^2` rad² per frame, i.e. a relative
    random walk (scale-free: the same default fits near and far obstacles).

    Update (Eqs. 6-12) with the measurement :math:`\theta_2` of variance
    :math:`s_2^2 = (\sigma_{px}\,d\theta/dS')^2`, :math:`d\theta/dS' = 1/(f(1+(S'/2f)^2))`:
    :math:`K = s_1^2/(s_1^2+s_2^2)`, :math:`\hat\theta = \theta_1 + K(\theta_2-\theta_1)`,
    :math:`\hat s^2 = (1-K)s_1^2`. A missing, non-positive or non-finite measurement (and, by
    default, a border-cut one) skips the update; the TTC then counts down one frame per frame
    (constant closing speed) instead of decaying with a stale rate.

    TTC (Eq. 2): a least-squares line through the filtered sizes
    :math:`\hat S' = 2f\tan(\hat\theta/2)` (px) of the last
    :math:`m = \max(3, \mathrm{round}(\text{rate\_window\_s} \cdot fps))` frames gives
    the size :math:`\bar S'` and rate :math:`d\hat S'/dt` (px/frame) at the window's centre,
    (m - 1)/2 frames ago, so :math:`\tau = \bar S'/(d\hat S'/dt) - (m-1)/2` frames (positive
    when approaching, clipped at 0, ``inf`` when the size does not grow). Contact is at k + tau;
    the size path forecast is the constant-closing-speed one, :math:`S'(k+j) = \hat S'/(1-j/\tau)`.

    The window is a time, not a number of frames: the line lags a change of speed by half its
    span, and a span of 10 frames, the paper's at 30 fps, is 2 s at 5 fps, so long that a
    braking robot's TTC came out a second short.

    Intervals: the sizes in the fit scatter by :math:`\sigma^2 = \max(\text{residual
    variance} \cdot (t_\nu/z)^2, (dS'/d\theta)^2 s^2)` px² (the filter's own variance in px),
    the residual variance averaged over about a second of fits (one fit of m = 3 sizes has a
    single degree of freedom) and widened by Student's t quantile over the normal one with
    :math:`\nu` = m - 2 plus one per further fit pooled, so the rate has
    variance :math:`\sigma^2/\sum t^2` and the centre :math:`\sigma^2/m`; by the delta method
    :math:`\sigma_\tau^2 = (\bar S'/\dot S'^2)^2 \sigma_{\dot S'}^2 + \sigma_{\bar S'}^2/\dot S'^2`
    and :math:`\sigma_r = \sigma_\tau/\tau^2` for r = 1/tau; TTC and contact interval
    :math:`1/(r \pm z\sigma_r)`. While coasting they move on with the TTC.
    """

    name = "scalar-kalman"
    Params = ScalarKalmanParams
    params: ScalarKalmanParams
    bench_fps_target = 300.0  # a few dozen flops per frame: segmentation dominates

    def reset(self) -> None:
        """Forget all data."""
        self.x = math.nan  # theta, rad
        self.P = math.nan  # variance, rad^2
        self._sizes = SlopeWindow(max(3, round(self.params.rate_window_s * self.camera.fps)))
        # the fits' residual variance, pooled over about a second of fits (see _pool)
        self._resid_var, self._resid_weight = math.nan, 0.0
        self._last = Estimate.unknown()

    def _measurement_variance(self, size: float) -> float:
        f = self.camera.focal_px
        dtheta = 1.0 / (f * (1.0 + (size / (2.0 * f)) ** 2))
        return (self.params.sigma_px * dtheta) ** 2

    def predict(self) -> None:
        """Eq. 5 with F = 1: theta1 = mu_p + theta, s1^2 = s^2 + q."""
        if math.isnan(self.x):
            return
        self.x = min(self.x + self.params.mu_p, math.pi - 1e-9)
        self.P = self.P + (self.params.process_std * self.x) ** 2

    def update_theta(self, theta2: float, s2: float) -> None:
        """Eqs. 6-12: fuse the prediction with a measurement of mean theta2, variance s2."""
        if math.isnan(self.x):
            self.x, self.P = theta2, s2
            return
        gain = self.P / (self.P + s2)
        self.x = self.x + gain * (theta2 - self.x)
        self.P = (1.0 - gain) * self.P

    def update(self, z: Measurement | None) -> Estimate:
        """Predict, fuse the measurement if usable, and compute the tau margin."""
        self.predict()
        size = self.usable(z)
        if size is None:
            return self._coast()
        f = self.camera.focal_px
        # geometry.size_to_angle and angle_to_size on floats: math is 1 us cheaper than numpy
        theta2 = 2.0 * math.atan(size / (2.0 * f))
        self.update_theta(theta2, self._measurement_variance(size))
        s_hat = 2.0 * f * math.tan(self.x / 2.0)
        self._sizes.push(s_hat)
        centre, rate, lag = self._sizes.fit()
        self._pool(self._sizes.residual_var)
        # the fit gives size and rate at the window's centre, `lag` frames ago
        ttc = max(tau(centre, rate) - lag, 0.0) if not math.isnan(rate) else math.nan
        iv = self._interval(centre, rate, ttc)
        self._last = Estimate(size=s_hat, size_rate=rate, ttc_frames=ttc, contact_in=ttc,
                              ttc_interval=iv, contact_interval=iv,
                              level=self.params.interval_level)
        return self._last

    def _pool(self, residual_var: float) -> None:
        """Average the fits' residual variances with a memory of one second (>= m fits).

        One fit's residual variance has m - 2 degrees of freedom: 1 at m = 3, where it is
        nearly zero as often as it is twice its mean. Consecutive fits share all but one
        frame, so the pooled variance of about a second of fits has about that many more.
        """
        if not math.isfinite(residual_var):
            return
        memory = max(float(len(self._sizes.values)), self.camera.fps)
        self._resid_weight = (1.0 - 1.0 / memory) * self._resid_weight + 1.0
        if math.isnan(self._resid_var):
            self._resid_var = residual_var
        else:
            self._resid_var += (residual_var - self._resid_var) / self._resid_weight

    def _interval(self, centre: float, rate: float, ttc: float) -> tuple[float, float] | None:
        """The TTC interval of the rate fit (see the class docstring)."""
        m = len(self._sizes.values)
        if m < 3 or not (math.isfinite(ttc) or ttc == math.inf) or centre <= 0:
            return None
        dsize = self.camera.focal_px * (1.0 + math.tan(self.x / 2.0) ** 2)
        # each new fit adds about one residual degree of freedom to the m - 2 of the first
        dof = m - 2 + max(round(self._resid_weight) - 1, 0)
        widen = t_widening(dof, self.params.interval_level)
        var = max(self._resid_var * widen * widen, dsize * dsize * self.P)
        var_rate, var_centre = var / self._sizes.tt, var / m
        if not math.isfinite(ttc) or rate <= 0:
            return rate_interval(rate / centre, math.sqrt(var_rate) / centre,
                                 self.params.interval_level)
        if ttc <= 0:
            return (0.0, 0.0)
        var_ttc = (centre / rate ** 2) ** 2 * var_rate + var_centre / rate ** 2
        return rate_interval(1.0 / ttc, math.sqrt(var_ttc) / ttc ** 2,
                             self.params.interval_level)

    def _coast(self) -> Estimate:
        """No usable measurement: move the tau estimate one frame on (constant closing speed).

        The random-walk state model alone would hold the size flat and let the rate, hence the
        TTC, decay toward "not approaching" during a dropout, which is wrong for a robot that
        keeps driving.
        """
        last = self._last
        if not math.isfinite(last.ttc_frames):
            return last
        ttc = max(last.ttc_frames - 1.0, 0.0)
        size = last.size / (1.0 - 1.0 / last.ttc_frames) if last.ttc_frames > 1 else math.inf
        iv = last.ttc_interval
        if iv is not None:
            iv = (max(iv[0] - 1.0, 0.0), max(iv[1] - 1.0, ttc))
        self._last = Estimate(size=size, size_rate=size / ttc if ttc > 0 else math.inf,
                              ttc_frames=ttc, contact_in=ttc, ttc_interval=iv,
                              contact_interval=iv, level=last.level)
        return self._last

    def forecast(self, steps: int) -> NDArray[np.float64]:
        """Constant closing speed: 1/S' falls linearly to zero at tau."""
        j = np.arange(1, steps + 1, dtype=float)
        est = self._last
        if math.isnan(est.ttc_frames):
            return np.full(steps, np.nan)
        if math.isinf(est.ttc_frames):
            return np.full(steps, est.size)
        if est.ttc_frames <= 0:
            return np.full(steps, np.inf)
        with np.errstate(divide="ignore"):
            return est.size / (1.0 - j / est.ttc_frames)

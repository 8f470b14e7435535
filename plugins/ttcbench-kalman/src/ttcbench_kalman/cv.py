"""Constant-velocity Kalman filter on the apparent angle (``cv-kalman``)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from ttcbench import Estimate, SizeModelParams, tunable
from ttcbench.calibration import ByTtc
from ttcbench.geometry import angle_to_size
from ttcbench.intervals import rate_interval, relative_rate

from .base import LinearKalmanModel, make_filter, white_noise_q

if TYPE_CHECKING:
    from filterpy.kalman import KalmanFilter

__all__ = ["CVKalman", "CVKalmanParams"]


class CVKalmanParams(SizeModelParams):
    """Options of ``cv-kalman``."""

    interval_scale: float = Field(
        2.4, gt=0, le=1000, description="calibration of the intervals (SizeModelParams): the "
        "split-conformal factor on the sound cells of the shipped suites' dev splits "
        "(ttcbench calibrate, docs/protocol.md)")
    interval_scale_by_ttc: ByTtc = Field(
        (1.6, 0.54, 0.7, 1.44), description="calibration by forecast time (SizeModelParams): the "
        "factors per bin on the same cells (forecasts below 1, 3, 6 s and beyond)")
    sigma_px: float = Field(1.0, gt=0, description="measurement noise std of S', px",
                            json_schema_extra=tunable(0.2, 5.0, log=True))
    accel_floor: float = Field(
        1e-4, ge=0, description="least acceleration std, fraction of theta per frame^2")
    accel_scale: float = Field(
        3.0, gt=0, description="acceleration std in units of the constant-speed acceleration",
        json_schema_extra=tunable(0.3, 30.0, log=True))


class CVKalman(LinearKalmanModel):
    r"""Constant-velocity Kalman filter on the apparent angle; TTC = theta / theta_rate.

    State :math:`x = [\theta, \dot\theta]` (rad, rad/frame), transition
    :math:`F = [[1, 1], [0, 1]]`, measurement :math:`\theta = 2\arctan(S'/2f)` with variance
    :math:`(\sigma_{px}\, d\theta/dS')^2`, :math:`d\theta/dS' = 1/(f(1 + (S'/2f)^2))`.

    Process noise: discrete white acceleration of std
    :math:`\sigma_a = c \cdot 2\dot\theta^2/\theta` rad/frame², c = ``accel_scale``:
    :math:`2\dot\theta^2/\theta` is the angle's own acceleration under a constant closing
    speed (small-angle form), which a constant-velocity model leaves unmodelled; a persistent
    acceleration treated as white noise needs a std a few times its size (c = 3) or the rate
    lags. At least ``accel_floor`` x theta per frame².

    TTC: :math:`\tau = \theta/\dot\theta` frames (inf when :math:`\dot\theta \le 0`); contact is
    forecast at k + tau (the tau margin). :meth:`forecast` extrapolates the state literally,
    :math:`\theta + j\dot\theta`, whose contact (theta = pi) comes much later than tau.

    Intervals: :math:`r = \dot\theta/\theta = 1/\tau` with delta-method variance
    :math:`g P g^T`, :math:`g = (-\dot\theta/\theta^2, 1/\theta)`, P scaled by the recent mean
    NIS (at least 1); TTC and contact interval :math:`1/(r \pm z\sigma_r)`.
    """

    name = "cv-kalman"
    Params = CVKalmanParams
    params: CVKalmanParams
    bench_fps_target = 300.0  # a few dozen flops per frame: segmentation dominates

    def observe(self, size: float) -> tuple[float, float]:
        """Angle and its variance."""
        f = self.camera.focal_px
        dtheta = 1.0 / (f * (1.0 + (size / (2.0 * f)) ** 2))
        # geometry.size_to_angle on a float: math is 1 us cheaper than numpy
        return 2.0 * math.atan(size / (2.0 * f)), (self.params.sigma_px * dtheta) ** 2

    def initial(self, z: float, r: float) -> KalmanFilter:
        """Start at the measured angle with an unknown rate (TTC of ~10 frames, 1 sigma)."""
        return make_filter(np.array([[1.0, 1.0], [0.0, 1.0]]), np.array([z, 0.0]),
                           np.diag([r, (z / 10.0) ** 2]))

    def process_noise(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        """White acceleration of the size of the angle's constant-speed acceleration."""
        theta, rate = max(float(x[0]), 1e-9), float(x[1])
        p = self.params
        sigma = max(p.accel_scale * 2.0 * rate * rate / theta, p.accel_floor * theta)
        return white_noise_q(2, sigma * sigma)

    def estimate(self, x: NDArray[np.float64], P: NDArray[np.float64],
                 scale: float) -> Estimate:
        """Size S' = 2f tan(theta/2), its rate, tau = theta / theta_rate and its interval."""
        theta, rate = float(x[0]), float(x[1])
        f = self.camera.focal_px
        half = math.tan(theta / 2.0) if math.isfinite(theta) else math.nan
        size = 2.0 * f * half  # geometry.angle_to_size on a float
        size_rate = f * (1.0 + half * half) * rate
        if not (math.isfinite(theta) and math.isfinite(rate)):
            return Estimate(size=size, size_rate=size_rate, ttc_frames=math.nan)
        if theta <= 0:  # extrapolated through a gap to no size at all: nothing is near
            return Estimate(size=max(size, 0.0), size_rate=size_rate, ttc_frames=math.inf,
                            contact_in=math.inf, ttc_interval=(math.inf, math.inf),
                            contact_interval=(math.inf, math.inf),
                            level=self.params.interval_level)
        ttc = theta / rate if rate > 0 else math.inf
        Ps = P.tolist()
        r, s = relative_rate(theta, rate, Ps[0][0], Ps[0][1], Ps[1][1])
        iv = rate_interval(r, s * math.sqrt(scale), self.params.interval_level)
        return Estimate(size=size, size_rate=size_rate, ttc_frames=ttc, contact_in=ttc,
                        ttc_interval=iv, contact_interval=iv, level=self.params.interval_level)

    def forecast(self, steps: int) -> NDArray[np.float64]:
        """S' along the constant-rate angle path (negative past theta = pi)."""
        path = self.state_path(steps)
        return np.asarray(angle_to_size(path[:, 0], self.camera.focal_px), float)

"""Kalman filter on the inverse apparent size (``inverse-kalman``)."""

from __future__ import annotations

import math
from collections import deque
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from ttcbench import Estimate, Measurement, SizeModelParams, tunable
from ttcbench.calibration import ByTtc
from ttcbench.geometry import inverse_size_estimate

from .base import LinearKalmanModel, make_filter, white_noise_q
from .common import inverse_intervals, size_accel

if TYPE_CHECKING:
    from filterpy.kalman import KalmanFilter

__all__ = ["InverseKalman", "InverseKalmanParams", "first_root"]

_F = {
    "cv": np.array([[1.0, 1.0], [0.0, 1.0]]),
    "ca": np.array([[1.0, 1.0, 0.5], [0.0, 1.0, 1.0], [0.0, 0.0, 1.0]]),
}


class InverseKalmanParams(SizeModelParams):
    """Options of ``inverse-kalman``."""

    interval_scale: float = Field(
        1.9, gt=0, le=1000, description="calibration of the intervals (SizeModelParams): the "
        "split-conformal factor on the sound cells of the shipped suites' dev splits "
        "(ttcbench calibrate, docs/protocol.md)")
    interval_scale_by_ttc: ByTtc = Field(
        (3.14, 0.76, 0.74, 2.07), description="calibration by forecast time (SizeModelParams): the "
        "factors per bin on the same cells (forecasts below 1, 3, 6 s and beyond)")
    motion: Literal["cv", "ca"] = Field(
        "cv", description="constant closing speed (cv) or constant acceleration (ca)")
    sigma_px: float = Field(1.0, gt=0, description="measurement noise std of S', px",
                            json_schema_extra=tunable(0.2, 5.0, log=True))
    speed_change: float = Field(
        0.11, ge=0, description="cv: std of the closing-speed change over one second, "
        "fraction of the speed, per square-root second (0.11: the former 0.02 per frame at "
        "30 fps)", json_schema_extra=tunable(0.01, 1.5, log=True))
    jerk: float = Field(
        0.33, ge=0, description="ca: std of the acceleration change over one second, "
        "fraction of the speed per second, per square-root second (0.33: the former 0.002 "
        "per frame at 30 fps)", json_schema_extra=tunable(0.02, 8.0, log=True))
    floor: float = Field(0.016, ge=0, description="least process std: a white closing "
                         "acceleration of this fraction of y per second^(3/2) (0.016: the "
                         "former 1e-4 of y per frame at 30 fps)")
    adaptive: bool = Field(False, description="scale the process noise by the recent "
                           "normalised innovations (covariance matching)")
    adapt_window: int = Field(15, ge=2, le=1000, description="adaptive: innovations averaged")
    adapt_max: float = Field(30.0, ge=1, description="adaptive: largest process-noise factor")


def first_root(y: float, v: float, a: float) -> float:
    """Smallest t > 0 with y + v t + a t^2 / 2 = 0 (inf if none)."""
    if abs(a) < 1e-15:
        return -y / v if v < 0 else math.inf
    disc = v * v - 2.0 * a * y
    if disc < 0:
        return math.inf
    sq = math.sqrt(disc)
    roots = [t for t in ((-v - sq) / a, (-v + sq) / a) if t > 0]
    return min(roots) if roots else math.inf


class InverseKalman(LinearKalmanModel):
    r"""Kalman filter on the inverse size y = f/S', exactly linear at constant closing speed.

    For a surface of extent H at depth Z, S' = f H / Z, so :math:`y = f/S' = Z/H`: a constant
    closing speed makes y fall linearly to 0 at contact, whatever the size. State
    :math:`x = [y, \dot y]` (``motion: cv``, :math:`F = [[1, 1], [0, 1]]`) or
    :math:`[y, \dot y, \ddot y]` (``motion: ca``, braking or accelerating robots), in units of H
    and frames. The measurement noise is heteroscedastic: a size error of ``sigma_px`` gives
    :math:`R = (\sigma_{px} f / S'^2)^2` each frame, so large (near) sizes weigh more.

    Process noise, in seconds (so that one default holds at 5 fps and at 30; a per-frame std
    would let a slower camera's filter believe the speed changes less per second): cv,
    discrete white acceleration whose per-frame speed step has std ``speed_change``
    :math:`|\dot y| / \sqrt{fps}` (a random walk of the fractional speed of ``speed_change``
    per square-root second); ca, white jerk whose per-frame acceleration step has std
    ``jerk`` :math:`|\dot y| / fps^{3/2}`; both at least ``floor`` :math:`y / fps^{3/2}`
    (ca: a tenth of it). With ``adaptive: true`` the
    variance is multiplied by :math:`\alpha_k = \mathrm{clip}(\overline{\nu^2 / S}, 1,`
    ``adapt_max``:math:`)`, the mean normalised innovation squared of the last
    ``adapt_window`` updates (innovation :math:`\nu`, its predicted variance S): when the
    measurements depart from the model more than it expects, as when the speed changes, the
    filter trusts its model less; at constant speed the NIS is about 1 and nothing changes.

    TTC: :math:`\tau = -y/\dot y` frames (inf when :math:`\dot y \ge 0`), exact for a plane at
    constant speed, with no small-angle bias. Contact: at k + tau (cv) or at the first root of
    :math:`y + \dot y t + \ddot y t^2/2 = 0` (ca; inf when the robot stops before contact).

    Intervals (at ``interval_level``): the expansion rate :math:`r = -\dot y/y = 1/\tau` has,
    by the delta method, variance :math:`g P g^T` with :math:`g = (\dot y/y^2, -1/y)` and P
    the state covariance times the mean NIS of the last 30 updates (at least 1); the TTC
    interval is :math:`1/(r \pm z\sigma_r)` (:func:`ttcbench.intervals.rate_interval`, 'never'
    where r <= 0). The ca contact interval comes from the root's own derivative
    (:func:`~ttcbench_kalman.common.contact_rate`).
    """

    name = "inverse-kalman"
    Params = InverseKalmanParams
    params: InverseKalmanParams
    bench_fps_target = 300.0  # a few dozen flops per frame: segmentation dominates

    def observe(self, size: float) -> tuple[float, float]:
        """Y = f/S' and its variance."""
        f = self.camera.focal_px
        return f / size, (self.params.sigma_px * f / (size * size)) ** 2

    def initial(self, z: float, r: float) -> KalmanFilter:
        """Start at the measured y, speed unknown (TTC of ~10 frames at 1 sigma)."""
        n = 2 if self.params.motion == "cv" else 3
        p0 = np.diag([r, (z / 10.0) ** 2, (z / 100.0) ** 2][:n])
        return make_filter(_F[self.params.motion], np.zeros(n) + np.eye(1, n)[0] * z, p0)

    def reset(self) -> None:
        """Forget all data, including the innovation history of the adaptive option."""
        super().reset()
        self._nis: deque[float] = deque(maxlen=self.params.adapt_window)

    def noise_factor(self) -> float:
        """The adaptive process-noise factor: the mean NIS of the window, in [1, adapt_max]."""
        if not (self.params.adaptive and self._nis):
            return 1.0
        return min(max(sum(self._nis) / len(self._nis), 1.0), self.params.adapt_max)

    def process_noise(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        """White acceleration (cv) or jerk (ca) scaled by the closing speed (and the factor)."""
        p, root = self.params, math.sqrt(self.camera.fps)
        y, v = abs(float(x[0])), abs(float(x[1]))
        least = p.floor * y / root ** 3
        if p.motion == "cv":
            sigma = max(p.speed_change * v / root, least)
            return white_noise_q(2, sigma * sigma * self.noise_factor())
        sigma = max(p.jerk * v / root ** 3, least * 0.1)
        return white_noise_q(3, sigma * sigma * self.noise_factor())

    def update(self, z: Measurement | None) -> Estimate:
        """One frame (see the base class); records the normalised innovation when adaptive."""
        had = self.kf is not None
        est = super().update(z)
        if self.params.adaptive and had and self.kf is not None and self.usable(z) is not None:
            s = float(self.kf.S[0, 0])
            if s > 0:
                self._nis.append(float(self.kf.y[0, 0]) ** 2 / s)
        return est

    def estimate(self, x: NDArray[np.float64], P: NDArray[np.float64],
                 scale: float) -> Estimate:
        """Size f/y, its rate, tau = -y/y_rate, the contact and their intervals."""
        y, v = float(x[0]), float(x[1])
        a = float(x[2]) if len(x) > 2 else 0.0
        if not math.isfinite(a):
            return Estimate.unknown()
        contact = None if self.params.motion == "cv" else (lambda: first_root(y, v, a))
        f = self.camera.focal_px
        return inverse_size_estimate(
            y, v, f, contact, intervals=inverse_intervals(x, P, self.params.interval_level, scale),
            level=self.params.interval_level,
            size_accel=size_accel(y, v, a, f) if len(x) > 2 else math.nan)

    def forecast(self, steps: int) -> NDArray[np.float64]:
        """S' = f / y along the model's noise-free path (negative past contact)."""
        y = self.state_path(steps)[:, 0]
        with np.errstate(divide="ignore"):
            return np.where(y == 0, np.inf, self.camera.focal_px / y)

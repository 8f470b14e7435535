"""Interacting multiple models on the inverse size (``imm``)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from ttcbench import Estimate, Measurement, SizeModel, SizeModelParams
from ttcbench.geometry import inverse_size_estimate

from .inverse import first_root

if TYPE_CHECKING:
    from filterpy.kalman import IMMEstimator, KalmanFilter

__all__ = ["ImmKalman", "ImmParams", "transition_matrix"]

#: the regimes, in the order of the mode probabilities
REGIMES = ("steady", "agile", "accelerating")
_F_CV = np.array([[1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]])
_F_CA = np.array([[1.0, 1.0, 0.5], [0.0, 1.0, 1.0], [0.0, 0.0, 1.0]])
_G_CV = np.array([0.5, 1.0, 0.0])
_G_CA = np.array([0.5, 1.0, 1.0])


class ImmParams(SizeModelParams):
    """Options of ``imm``."""

    sigma_px: float = Field(1.0, gt=0, description="measurement noise std of S', px")
    steady: float = Field(0.005, ge=0, description="steady regime: std of the closing-speed "
                          "change per frame, fraction of the speed")
    agile: float = Field(0.05, ge=0, description="agile regime: the same, for a platform "
                         "changing speed by tens of percent within a second or two")
    jerk: float = Field(0.01, ge=0, description="accelerating regime: std of the acceleration "
                        "change per frame, fraction of the speed")
    stay: float = Field(0.95, gt=0, lt=1, description="probability of staying in a regime "
                        "from one frame to the next")
    floor: float = Field(1e-4, ge=0, description="least process std, fraction of y per frame")


def transition_matrix(stay: float) -> NDArray[np.float64]:
    """Regime transitions: stay with ``stay``, else move to either other regime alike."""
    n = len(REGIMES)
    m = np.full((n, n), (1.0 - stay) / (n - 1))
    np.fill_diagonal(m, stay)
    return m


class ImmKalman(SizeModel):
    r"""Interacting multiple model (filterpy ``IMMEstimator``) on the inverse size y = f/S'.

    State :math:`x = [y, \dot y, \ddot y]` (units of the obstacle size and frames), shared by
    three Kalman filters, the regimes:

    - *steady*: constant velocity (:math:`F` keeps y and :math:`\dot y`, zeroes
      :math:`\ddot y`), white acceleration of std ``steady`` x :math:`|\dot y|`;
    - *agile*: the same model with std ``agile`` x :math:`|\dot y|` (a speed that keeps
      changing);
    - *accelerating*: constant acceleration, white jerk of std ``jerk`` x :math:`|\dot y|`
      (braking, speeding up).

    Every std is at least ``floor`` x y. Measurement: y with :math:`R = (\sigma_{px} f /
    S'^2)^2`. Regime transitions (:func:`transition_matrix`): stay with probability ``stay``
    (0.95: a regime lasts 20 frames on average), else move to either other regime. Each frame
    the IMM mixes the filters by their regime probabilities, predicts and updates each, and
    reweights the regimes by their measurement likelihoods.

    TTC from the mixed state: :math:`\tau = -y/\dot y` frames (inf when not approaching);
    contact: the first root of :math:`y + \dot y t + \ddot y t^2/2`. The most probable regime
    and its probability are reported as ``regime`` (0 steady, 1 agile, 2 accelerating) and
    ``regime_p``.
    """

    name = "imm"
    Params = ImmParams
    params: ImmParams
    bench_fps_target = 300.0  # three small filters per frame

    def reset(self) -> None:
        """Forget all data (and import filterpy now, not inside a timed frame)."""
        import filterpy.kalman  # noqa: F401 - warms the import

        self.imm: IMMEstimator | None = None
        self._last = Estimate(size=math.nan, size_rate=math.nan, ttc_frames=math.nan)

    def _filters(self, y: float, r: float) -> list[KalmanFilter]:
        from filterpy.kalman import KalmanFilter

        out = []
        for f in (_F_CV, _F_CV, _F_CA):
            kf = KalmanFilter(dim_x=3, dim_z=1)
            kf.F, kf.H = f.copy(), np.eye(1, 3)
            kf.x = np.array([[y], [0.0], [0.0]])
            kf.P = np.diag([r, (y / 10.0) ** 2, (y / 100.0) ** 2])
            out.append(kf)
        return out

    def _process_noise(self, x: NDArray[np.float64]) -> None:
        assert self.imm is not None
        p = self.params
        y, v = abs(float(x[0])), abs(float(x[1]))
        least = p.floor * y
        for kf, scale, g in zip(self.imm.filters, (p.steady, p.agile, p.jerk),
                                (_G_CV, _G_CV, _G_CA), strict=True):
            sigma = max(scale * v, least)
            kf.Q = sigma * sigma * np.outer(g, g) + np.diag([0.0, 0.0, 1e-12])

    def update(self, z: Measurement | None) -> Estimate:
        """One frame: mix, predict, update with a usable measurement, estimate."""
        from filterpy.kalman import IMMEstimator

        size = self.usable(z)
        f = self.camera.focal_px
        if self.imm is None:
            if size is None:
                return self._last
            y, r = f / size, (self.params.sigma_px * f / (size * size)) ** 2
            self.imm = IMMEstimator(self._filters(y, r), np.array([0.6, 0.2, 0.2]),
                                    transition_matrix(self.params.stay))
        else:
            self._process_noise(self.imm.x[:, 0])
            self.imm.predict()
            if size is not None:
                r = (self.params.sigma_px * f / (size * size)) ** 2
                for kf in self.imm.filters:
                    kf.R = np.array([[r]])
                self.imm.update(np.array([[f / size]]))
        self._last = self._estimate()
        return self._last

    def _estimate(self) -> Estimate:
        assert self.imm is not None
        x = self.imm.x[:, 0]
        y, v, a = float(x[0]), float(x[1]), float(x[2])
        est = inverse_size_estimate(y, v, self.camera.focal_px, lambda: first_root(y, v, a))
        mu = np.asarray(self.imm.mu, float)
        regime = int(np.argmax(mu))
        extra: dict[str, float] = {"regime": float(regime), "regime_p": float(mu[regime])}
        return Estimate(size=est.size, size_rate=est.size_rate, ttc_frames=est.ttc_frames,
                        contact_in=est.contact_in, extra=extra)

    def forecast(self, steps: int) -> NDArray[np.float64]:
        """S' = f / y along the mixed state's constant-acceleration path."""
        if self.imm is None:
            return np.full(steps, np.nan)
        y, v, a = (float(c) for c in self.imm.x[:, 0])
        j = np.arange(1, steps + 1, dtype=float)
        path = y + v * j + 0.5 * a * j * j
        with np.errstate(divide="ignore"):
            return np.where(path == 0, np.inf, self.camera.focal_px / path)

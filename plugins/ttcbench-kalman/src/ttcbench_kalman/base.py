"""Shared frame loop of the filterpy-based models: initialise, predict, update, estimate."""

from __future__ import annotations

import abc
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ttcbench import Estimate, Measurement, SizeModel
from ttcbench.intervals import InnovationWindow

if TYPE_CHECKING:  # filterpy (and scipy) load only when a model runs
    from filterpy.kalman import KalmanFilter

__all__ = ["LinearKalmanModel", "make_filter", "white_noise_q"]


def white_noise_q(dim: int, var: float) -> NDArray[np.float64]:
    """Process noise of a piecewise-constant white highest derivative, one-frame steps.

    dim 2 (acceleration): var [[1/4, 1/2], [1/2, 1]]; dim 3 (jerk):
    var [[1/4, 1/2, 1/2], [1/2, 1, 1], [1/2, 1, 1]], as filterpy's Q_discrete_white_noise.
    """
    return var * _UNIT_Q[dim]


_UNIT_Q = {n: np.outer(g, g) for n, g in ((2, np.array([0.5, 1.0])),
                                          (3, np.array([0.5, 1.0, 1.0])))}


def make_filter(F: NDArray[np.float64], x0: NDArray[np.float64],
                P0: NDArray[np.float64]) -> KalmanFilter:
    """A filterpy filter observing the first state component."""
    from filterpy.kalman import KalmanFilter

    n = len(x0)
    kf = KalmanFilter(dim_x=n, dim_z=1)
    kf.F = F
    kf.H = np.eye(1, n)
    kf.x = x0.reshape(n, 1).astype(float)
    kf.P = P0.astype(float)
    return kf


class LinearKalmanModel(SizeModel, abc.ABC):
    """A linear Kalman filter on a transform of the size, observed directly each frame.

    Subclasses define the transform (:meth:`observe`), its measurement variance, the filter's
    initial state, the process noise of each step and how the state maps back to an estimate
    with its intervals (from the covariance scaled by the recent innovations,
    :class:`ttcbench.intervals.InnovationWindow`). A missing, invalid or (by default)
    border-cut measurement means predict only.
    """

    kf: KalmanFilter | None

    def reset(self) -> None:
        """Forget all data (and import filterpy now, not inside a timed frame)."""
        import filterpy.kalman  # noqa: F401 - warms the import

        self.kf = None
        self._innovations = InnovationWindow()
        self._last = Estimate.unknown()

    @abc.abstractmethod
    def observe(self, size: float) -> tuple[float, float]:
        """The transformed measurement and its variance for a size S' in px."""

    @abc.abstractmethod
    def initial(self, z: float, r: float) -> KalmanFilter:
        """A filter started from the first transformed measurement ``z``."""

    @abc.abstractmethod
    def process_noise(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        """The process noise covariance Q of the step from state ``x``."""

    @abc.abstractmethod
    def estimate(self, x: NDArray[np.float64], P: NDArray[np.float64],
                 scale: float) -> Estimate:
        """Size, rate, TTC, contact and their intervals of state ``x``, covariance ``scale P``."""

    def update(self, z: Measurement | None) -> Estimate:
        """One frame: predict, update if the measurement is usable, estimate."""
        size = self.usable(z)
        if self.kf is None:
            if size is None:
                return self._last
            self.kf = self.initial(*self.observe(size))
        else:
            self.kf.Q = self.process_noise(self.kf.x[:, 0])
            self.kf.predict()
            if size is not None:
                zt, r = self.observe(size)
                self.kf.update(np.array([[zt]]), R=np.array([[r]]))
                self._innovations.push(float(self.kf.y[0, 0]), float(self.kf.S[0, 0]))
        self._last = self.estimate(self.kf.x[:, 0].copy(), self.kf.P,
                                   self._innovations.factor())
        return self._last

    def state_path(self, steps: int) -> NDArray[np.float64]:
        """Noise-free extrapolation of the state, shape (steps, n)."""
        if self.kf is None:
            return np.full((steps, 1), np.nan)
        out = np.empty((steps, self.kf.F.shape[0]))
        x = self.kf.x[:, 0].copy()
        for j in range(steps):
            x = self.kf.F @ x
            out[j] = x
        return out

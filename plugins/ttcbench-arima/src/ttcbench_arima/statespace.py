"""One-step Kalman updates and forecasts of a fitted statsmodels state-space model."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["StateSpaceFilter"]

_POWERS = 1024


@dataclass
class StateSpaceFilter:
    r"""The predicted state of a fitted ARIMA and its system matrices.

    Observation :math:`y_t = Z a_t + d + \varepsilon_t`, :math:`\varepsilon \sim N(0, H)`;
    transition :math:`a_{t+1} = T a_t + c + R \eta_t`, :math:`\eta \sim N(0, Q)`. ``a`` and
    ``P`` are the one-step-ahead predicted state and covariance. :meth:`step` is the
    predicted-state form of the Kalman filter (a nan observation only propagates), the same
    computation as statsmodels' ``results.extend`` for one observation.
    """

    a: NDArray[np.float64]
    P: NDArray[np.float64]
    T: NDArray[np.float64]
    Z: NDArray[np.float64]
    H: float
    RQR: NDArray[np.float64]
    c: NDArray[np.float64]
    d: float
    _rows: NDArray[np.float64] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        # Z T^j for j = 0..N-1, so that a forecast is one matrix-vector product
        rows = np.empty((_POWERS, len(self.a)))
        row = self.Z.copy()
        for j in range(_POWERS):
            rows[j] = row
            row = row @ self.T
        self._rows = rows

    @classmethod
    def from_results(cls, results: Any) -> StateSpaceFilter:
        """The filter at the end of a statsmodels ``MLEResults``."""
        fr = results.filter_results
        sel, q = fr.selection[:, :, -1], fr.state_cov[:, :, -1]
        return cls(a=np.array(fr.predicted_state[:, -1], float),
                   P=np.array(fr.predicted_state_cov[:, :, -1], float),
                   T=np.array(fr.transition[:, :, -1], float),
                   Z=np.array(fr.design[0, :, -1], float), H=float(fr.obs_cov[0, 0, -1]),
                   RQR=np.asarray(sel @ q @ sel.T, float),
                   c=np.array(fr.state_intercept[:, -1], float),
                   d=float(fr.obs_intercept[0, -1]))

    def step(self, y: float) -> tuple[float, float]:
        """Absorb observation ``y`` (nan: none) and predict the next state.

        Returns the one-step prediction error and its variance (nan, nan without ``y``).
        """
        v = f = math.nan
        if math.isfinite(y):
            pz = self.P @ self.Z
            f = float(self.Z @ pz) + self.H
            if f > 0:
                v = y - float(self.Z @ self.a) - self.d
                self.a = self.a + pz * (v / f)
                self.P = self.P - np.outer(pz, pz) / f
        self.a = self.T @ self.a + self.c
        self.P = self.T @ self.P @ self.T.T + self.RQR
        return v, f

    def level_rate_cov(self) -> NDArray[np.float64]:
        """Covariance (2, 2) of the level now and its rate, as the estimate defines them.

        The estimate takes the rate as the step between the first two forecasts,
        :math:`(ZT - Z) a`, and the level now as one step back from the first,
        :math:`(2Z - ZT) a`; both linear in the predicted state a of covariance P.
        """
        zt = self._rows[1]
        J = np.stack([2.0 * self.Z - zt, zt - self.Z])
        return np.asarray(J @ self.P @ J.T, float)

    def forecast(self, steps: int) -> NDArray[np.float64]:
        """Expected y for the next ``steps`` frames."""
        if steps <= _POWERS and not self.c.any():
            return np.asarray(self._rows[:steps] @ self.a + self.d, float)
        out, a = np.empty(steps), self.a.copy()
        for j in range(steps):
            out[j] = float(self.Z @ a) + self.d
            a = self.T @ a + self.c
        return out

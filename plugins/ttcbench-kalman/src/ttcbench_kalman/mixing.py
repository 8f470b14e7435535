"""The interacting-multiple-model recursion, for a bank of linear filters with a scalar measurement.

The filters share one state space (dimension d) and measure its first component. The bank is
held as stacked arrays (``x`` of shape (n, d), ``P`` of shape (n, d, d)) so that one frame costs
a handful of vectorised numpy operations instead of n filterpy objects; the recursion is that of
filterpy's ``IMMEstimator`` (Bar-Shalom, Li & Kirubarajan, *Estimation with Applications to
Tracking and Navigation*, 2001, sec. 11.6.6), with which the tests compare it step by step.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = ["ImmBank"]

Array = NDArray[np.float64]


class ImmBank:
    r"""n Kalman filters mixed by Markov regime probabilities.

    Parameters
    ----------
    x, P : ndarray
        Initial states (n, d) and covariances (n, d, d) of the filters.
    F : ndarray
        Transition matrices (n, d, d).
    M : ndarray
        Regime transition matrix (n, n); ``M[i, j]`` is P(regime j at k+1 | regime i at k).
    mu : ndarray
        Initial regime probabilities (n,).

    Notes
    -----
    One frame, given process noises :math:`Q_j` and a measurement z of variance r:

    1. predicted regime probabilities :math:`\bar c_j = \sum_i M_{ij} \mu_i` and mixing weights
       :math:`\omega_{ij} = M_{ij} \mu_i / \bar c_j`;
    2. mixed initial conditions :math:`x^0_j = \sum_i \omega_{ij} x_i`,
       :math:`P^0_j = \sum_i \omega_{ij} (P_i + (x_i - x^0_j)(x_i - x^0_j)^T)`;
    3. prediction :math:`x_j = F_j x^0_j`, :math:`P_j = F_j P^0_j F_j^T + Q_j`;
    4. update with :math:`H = [1, 0, ...]`: innovation
       :math:`\nu_j = z - x_{j,0}`, :math:`S_j = P_{j,00} + r`, :math:`K_j = P_j H^T / S_j`,
       :math:`P_j \leftarrow P_j - S_j K_j K_j^T`;
       likelihood :math:`L_j = N(\nu_j; 0, S_j)`; :math:`\mu_j \propto \bar c_j L_j`.
       Without a measurement the regimes keep their predicted probabilities,
       :math:`\mu = \bar c`;
    5. output: :math:`x = \sum_j \mu_j x_j`, :math:`P = \sum_j \mu_j (P_j + (x_j - x)(x_j - x)^T)`.

    ``innovation`` and ``innovation_var`` hold the last update's innovation of the mixture's
    predicted measurement, :math:`\nu = z - \sum_j \bar c_j x_{j,0}`, and its variance
    :math:`\sum_j \bar c_j (S_j + (x_{j,0} - \bar x_0)^2)` (nan after a frame without one).
    """

    def __init__(self, *, x: Array, P: Array, F: Array, M: Array, mu: Array) -> None:
        self.xs = np.array(x, dtype=float)
        self.Ps = np.array(P, dtype=float)
        self.F = np.asarray(F, dtype=float)
        self.Ft = np.ascontiguousarray(self.F.transpose(0, 2, 1))
        self.M = np.asarray(M, dtype=float)
        self.mu = np.array(mu, dtype=float)
        self.innovation = self.innovation_var = math.nan
        self.x, self.P = self._combine()

    @staticmethod
    def _flat(P: Array) -> Array:
        return P.reshape(P.shape[0], -1)

    def _combine(self) -> tuple[Array, Array]:
        x = self.mu @ self.xs
        d = self.xs - x
        P = (self.mu @ self._flat(self.Ps)).reshape(d.shape[1], -1) + (d.T * self.mu) @ d
        return x, P

    def step(self, Q: Array, z: float | None, r: float) -> None:
        """Mix, predict with process noises ``Q`` (n, d, d), update with ``z`` (or coast)."""
        cbar = self.mu @ self.M
        omega = self.M * self.mu[:, None] / cbar[None, :]
        x0 = omega.T @ self.xs
        d = self.xs[None, :, :] - x0[:, None, :]  # (j, i, d)
        spread = (d * omega.T[:, :, None]).transpose(0, 2, 1) @ d
        P0 = (omega.T @ self._flat(self.Ps)).reshape(spread.shape) + spread
        self.xs = (self.F @ x0[:, :, None])[:, :, 0]
        self.Ps = self.F @ P0 @ self.Ft + Q
        if z is None:
            self.mu = cbar
            self.innovation = self.innovation_var = math.nan
        else:
            self._update(cbar, z, r)
        self.x, self.P = self._combine()

    def _update(self, cbar: Array, z: float, r: float) -> None:
        S = self.Ps[:, 0, 0] + r
        K = self.Ps[:, :, 0] / S[:, None]
        nu = z - self.xs[:, 0]
        mean = float(cbar @ self.xs[:, 0])
        self.innovation = z - mean
        self.innovation_var = float(cbar @ (S + (self.xs[:, 0] - mean) ** 2))
        self.xs = self.xs + K * nu[:, None]
        # the optimal gain's P - S K K^T (equal to the Joseph form, symmetric by construction,
        # a fraction of its cost)
        self.Ps = self.Ps - S[:, None, None] * K[:, :, None] * K[:, None, :]
        loglik = -0.5 * (np.log(2.0 * math.pi * S) + nu * nu / S)
        w = cbar * np.exp(loglik - loglik.max())
        self.mu = w / w.sum()

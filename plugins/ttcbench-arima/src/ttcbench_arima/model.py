"""The ``arima`` size model: incremental ARIMA on a transform of the apparent size."""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, field_validator

from ttcbench import Estimate, Measurement, SizeModel, SizeModelParams, tunable
from ttcbench.calibration import ByTtc
from ttcbench.geometry import contact_from_path, inverse_size_estimate
from ttcbench.intervals import (
    InnovationWindow,
    inverse_size_rate,
    rate_interval,
    relative_rate,
    with_intervals,
)
from ttcbench.startup import startup_estimate, startup_forecast

from .statespace import StateSpaceFilter
from .transforms import Transform, from_size, to_size

__all__ = ["ArimaModel", "ArimaParams"]

#: how far ahead the model looks for the contact it reports (the runner caps it at its horizon)
_CONTACT_STEPS = 1024


class ArimaParams(SizeModelParams):
    """Options of ``arima``."""

    interval_scale: float = Field(
        1.2, gt=0, le=1000, description="calibration of the intervals (SizeModelParams): the "
        "split-conformal factor on the sound cells of the shipped suites' dev splits "
        "(ttcbench calibrate, docs/protocol.md)")
    interval_scale_by_ttc: ByTtc = Field(
        (1.59, 0.72, 0.71, 1.66), description="calibration by forecast time (SizeModelParams): the "
        "factors per bin on the same cells (forecasts below 1, 3, 6 s and beyond)")
    order: tuple[int, int, int] = Field((0, 2, 1), description="ARIMA (p, d, q)")
    transform: Transform = Field("inverse", description="fit on f/S' (inverse), S', or theta")
    min_frames: int = Field(15, ge=5, description="valid frames before the first fit",
                            json_schema_extra=tunable(5, 40))
    refit_every: int = Field(30, ge=1, description="frames between refits (1 = naive)")
    fit_window: int = Field(150, ge=10, description="most recent frames used by a refit")
    warm_start: bool = Field(True, description="start each refit from the last fit's optimum")
    trend_memory_s: float = Field(
        0.33, gt=0, description="orders (p, 2, 1): longest memory of the trend (the closing "
        "speed), s; the MA coefficient is held >= -(1 - 1/(fps x trend_memory_s))",
        json_schema_extra=tunable(0.1, 3.0, log=True))

    @field_validator("order")
    @classmethod
    def _small_order(cls, order: tuple[int, int, int]) -> tuple[int, int, int]:
        if any(v < 0 or v > 5 for v in order):
            raise ValueError(f"p, d, q must each be in 0..5 (got {list(order)})")
        return order


class ArimaModel(SizeModel):
    r"""ARIMA(p, d, q) on a transform y of the apparent size, updated online (statsmodels).

    Default: y = f/S' (the inverse size, = Z/H: linear in time at constant closing speed) and
    order (0, 2, 1). Two differences make a linear trend the model's forecast: with d = 1 and
    no drift the forecast is a flat line that never reaches contact, and a drift term would be
    fixed at fitting time; the MA(1) term smooths the measurement noise. Its coefficient
    :math:`\theta` sets how fast the slope, the closing speed, follows the data: the one-step
    forecast is :math:`\hat y_{t+1} = y_t + b_t` with :math:`b_t = b_{t-1} + (1 + \theta)
    e_t` (e the forecast error, frames). On a steady approach maximum likelihood finds
    :math:`\theta` near -1, a trend frozen for good (after a stop such a model forecast a
    contact for a whole second), so :math:`\theta` is held at or above
    :math:`-(1 - 1/(fps \cdot m))`, m = ``trend_memory_s`` (0.33 s: -0.9 at 30 fps; a robot
    braking hard stops within half a second); the other fitted parameters are kept and the
    model refiltered. Missing frames enter as nan (the state-space Kalman filter skips them).

    Until the first fit, from the third usable measurement on, it answers with the weighted
    line through the inverse sizes so far and its interval
    (:func:`ttcbench.startup.startup_estimate`): a short approach is not silent.

    Cost: the model is fitted once ``min_frames`` valid frames exist, refitted every
    ``refit_every`` frames on the last ``fit_window`` frames starting from the previous
    parameters, and between refits extended by one observation: one step of the Kalman filter
    of the fitted state-space form (what ``results.extend`` computes, without building a new
    results object per frame).

    TTC: from the one-step-ahead forecast, :math:`\dot y = \hat y_{k+1} - \hat y_{k}` and
    :math:`\tau = -y/\dot y` frames for the inverse transform, :math:`S'/\dot S'` for the
    others (inf when not approaching). Contact: the first step at which the forecast path of
    1/S' reaches 0 (inverse transform: computed here; others: searched by the runner).

    Intervals: the level and rate are linear in the fitted state-space model's predicted
    state a, :math:`(y, \dot y) = J a` with :math:`J = [2Z - ZT;\; ZT - Z]`, so their
    covariance is :math:`J P J^T` (P the state covariance of the model as fitted by maximum
    likelihood: what statsmodels' forecast intervals are made of), scaled by the mean NIS of
    the last 30 one-step prediction errors (at least 1: covariance matching); the expansion rate
    :math:`r = -\dot y/y` (inverse) or :math:`\dot y/y` (size, angle) gets its std by the delta
    method and the TTC interval is :math:`1/(r \pm z\sigma_r)`. The forecast is a linear
    trend, so the contact interval is the TTC's (widened to hold the path's own contact).
    """

    name = "arima"
    Params = ArimaParams
    params: ArimaParams

    def reset(self) -> None:
        """Forget all data (and import statsmodels now, not inside a timed frame)."""
        from statsmodels.tsa.arima.model import ARIMA  # noqa: F401 - warms the import

        self._history: list[float] = []
        self._filter: StateSpaceFilter | None = None
        self._params: NDArray[np.float64] | None = None  # the model's, after the hold
        self._start: NDArray[np.float64] | None = None  # the likelihood's optimum
        self._since_fit = 0
        self._innovations = InnovationWindow()
        self._last = Estimate.unknown()
        self._sizes: list[float] = []  # S' per frame until the first fit (nan: none)

    def _observe(self, z: Measurement | None) -> float:
        size = self.usable(z)
        if size is None:
            return math.nan
        return float(from_size(np.array([size]), self.params.transform, self.camera.focal_px)[0])

    def _fit(self) -> None:
        from statsmodels.tsa.arima.model import ARIMA

        data = np.asarray(self._history[-self.params.fit_window:])
        start = self._start if self.params.warm_start else None
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                model = ARIMA(data, order=self.params.order)
                # cov_type none: the parameters' own covariance (a numerical Hessian) is unused
                results = model.fit(start_params=start, cov_type="none")
                # the next refit starts from the likelihood's own optimum (near it: few steps)
                fitted = np.asarray(results.params)
                held = self._held_ma(results)
                if held is not None:
                    results = model.filter(held, cov_type="none")
            except (ValueError, np.linalg.LinAlgError):
                return  # keep the previous model; a later refit may succeed
        self._start, self._params = fitted, np.asarray(results.params)
        self._filter = StateSpaceFilter.from_results(results)
        self._since_fit = 0

    def _held_ma(self, results: Any) -> NDArray[np.float64] | None:
        """The fitted parameters with the MA(1) coefficient raised to its bound, if below it.

        With d = 2 and q = 1 the slope (the closing speed) is updated by a gain 1 + theta per
        frame: theta near -1 (what maximum likelihood finds on a steady approach) freezes it
        for good. Holding theta >= -(1 - 1/(fps m)) keeps the memory of the trend within
        m = ``trend_memory_s``.
        """
        _, d, q = self.params.order
        names = list(results.model.param_names)
        if d != 2 or q != 1 or "ma.L1" not in names:
            return None
        least = -max(0.0, 1.0 - 1.0 / (self.camera.fps * self.params.trend_memory_s))
        params = np.array(results.params, float)
        i = names.index("ma.L1")
        if params[i] >= least:
            return None
        params[i] = least
        return params

    def _advance(self, y: float) -> None:
        n_valid = int(np.isfinite(self._history).sum())
        if n_valid < self.params.min_frames:
            return
        due = self._filter is None or self._since_fit + 1 >= self.params.refit_every
        if due and math.isfinite(y):
            self._fit()
            return
        if self._filter is not None:
            self._innovations.push(*self._filter.step(y))
            self._since_fit += 1

    def update(self, z: Measurement | None) -> Estimate:
        """Append the frame's value, refit or extend, and estimate from the forecast."""
        y = self._observe(z)
        self._history.append(y)
        self._advance(y)
        if self._filter is None:
            # before the first fit: the line through the first sizes, from the third one
            size = self.usable(z)
            self._sizes.append(math.nan if size is None else size)
            self._last = startup_estimate(self._sizes, self.camera.focal_px,
                                          self.params.interval_level, fps=self.camera.fps)
            return self._last
        self._sizes = []
        self._last = self._estimate()
        return self._last

    def _path(self, steps: int) -> NDArray[np.float64]:
        """Forecast of y for the next ``steps`` frames (see :class:`StateSpaceFilter`)."""
        assert self._filter is not None
        return self._filter.forecast(steps)

    def _estimate(self) -> Estimate:
        f = self.camera.focal_px
        kind = self.params.transform
        ahead = self._path(2)
        # the filtered level now, by one step back along the forecast's linear trend
        rate = float(ahead[1] - ahead[0])
        y_now = float(ahead[0]) - rate
        if kind == "inverse":
            est = inverse_size_estimate(y_now, rate, f, lambda: contact_from_path(
                to_size(self._path(_CONTACT_STEPS), kind, f)))
        else:
            est = self._direct_estimate(y_now, rate)
        return self._with_interval(est, y_now, rate)

    def _with_interval(self, est: Estimate, y_now: float, rate: float) -> Estimate:
        assert self._filter is not None
        cov = self._filter.level_rate_cov()
        moments = (inverse_size_rate if self.params.transform == "inverse" else relative_rate)
        r, s = moments(y_now, rate, cov[0, 0], cov[0, 1], cov[1, 1])
        iv = rate_interval(r, s * math.sqrt(self._innovations.factor()),
                           self.params.interval_level)
        if iv is None or math.isnan(est.ttc_frames):
            return est
        c = est.contact_in
        contact_iv = iv if c is None or math.isnan(c) else (min(iv[0], c), max(iv[1], c))
        return with_intervals(est, iv, contact_iv, self.params.interval_level)

    def _direct_estimate(self, y_now: float, rate: float) -> Estimate:
        kind, f = self.params.transform, self.camera.focal_px
        if not (math.isfinite(y_now) and math.isfinite(rate)):
            return Estimate.unknown()
        size = float(to_size(np.array([y_now]), kind, f)[0])
        s_next = float(to_size(np.array([y_now + rate]), kind, f)[0])
        size_rate = s_next - size
        ttc = size / size_rate if size > 0 and size_rate > 0 else math.inf
        return Estimate(size=size, size_rate=size_rate, ttc_frames=ttc)

    def forecast(self, steps: int) -> NDArray[np.float64]:
        """S' along the ARIMA forecast of y (negative or inf past contact)."""
        if self._filter is None:
            return startup_forecast(self._last, steps, self.camera.focal_px)
        return np.asarray(to_size(self._path(steps), self.params.transform,
                                  self.camera.focal_px), float)

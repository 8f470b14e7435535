"""The ``sysid`` size model: sliding-window ERA on the inverse apparent size."""

from __future__ import annotations

import math
from collections import deque

import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from ttcbench import Estimate, Measurement, SizeModel, SizeModelParams, tunable
from ttcbench.calibration import ByTtc
from ttcbench.geometry import contact_from_path, inverse_size_estimate
from ttcbench.intervals import InnovationWindow, inverse_size_rate, rate_interval, with_intervals
from ttcbench.startup import startup_estimate, startup_forecast

from .era import StabilisedModel, identify

__all__ = ["SysIdModel", "SysIdParams"]

#: how far ahead the model looks for the contact it reports (the runner caps it at its horizon)
_CONTACT_STEPS = 1024
#: the startup line's memory, in windows (before the first model)
_EARLY_WINDOWS = 4


class SysIdParams(SizeModelParams):
    """Options of ``sysid``."""

    interval_scale: float = Field(
        6.0, gt=0, le=1000, description="calibration of the intervals (SizeModelParams): the "
        "split-conformal factor on the sound cells of the shipped suites' dev splits "
        "(ttcbench calibrate, docs/protocol.md)")
    interval_scale_by_ttc: ByTtc = Field(
        (7.65, 1.14, 0.79, 1.16), description="calibration by forecast time (SizeModelParams): the "
        "factors per bin on the same cells (forecasts below 1, 3, 6 s and beyond)")
    window: int = Field(30, ge=8, le=2000, description="frames in the identification window",
                        json_schema_extra=tunable(10, 90))
    min_frames: int = Field(10, ge=6, description="valid frames before the first model",
                            json_schema_extra=tunable(6, 30))
    max_order: int = Field(3, ge=2, le=10, description="largest model order")
    sv_factor: float = Field(5.0, gt=1, description="Hankel singular values above this x "
                             "their median count toward the order",
                             json_schema_extra=tunable(2.0, 20.0, log=True))
    snap: float = Field(0.1, gt=0, lt=1, description="poles within this of 1 are set to 1",
                        json_schema_extra=tunable(0.02, 0.3, log=True))


class SysIdModel(SizeModel):
    r"""System identification (ERA, python-control) of the inverse size over a sliding window.

    Signal: y = f/S' (= Z/H, linear in time at constant closing speed). Each frame, the last
    ``window`` frames of y (gaps filled by linear interpolation) are treated as the free
    response of a discrete linear system and identified with the Eigensystem Realization
    Algorithm (``control.eigensys_realization``), the order chosen from the Hankel singular
    values. Noise makes ERA degenerate (the double pole at z = 1 drifts inside the unit circle
    and the forecast never reaches contact), so the poles are stabilised toward the
    constant-velocity structure (see :mod:`ttcbench_sysid.era`): poles near 1 are set to 1,
    at least two of them, and the output map is refitted by least squares.

    State: the identified model's state at the newest frame; its first component is y and its
    second :math:`\dot y` (the Jordan chain at z = 1). TTC: :math:`\tau = -y/\dot y` frames
    (inf when not approaching). Contact: where 1/S' of the model's free response reaches 0;
    :meth:`forecast` simulates the identified ``StateSpace`` forward with
    ``control.initial_response``, and the contact is computed from the same response in closed
    form (C A^j x), so that no simulation is needed per frame.

    Until the first model, from the third usable measurement on, it answers with the weighted
    line through the inverse sizes so far and its interval
    (:func:`ttcbench.startup.startup_estimate`): a short approach is not silent.

    Intervals: the refit's state covariance :math:`s^2 (B^T B)^{-1}` (s² the residual
    variance of the identified model on its window, B its basis), moved to the newest frame,
    gives the covariance of :math:`(y, \dot y) = (C x, C(A - I) x)`; the rate
    :math:`r = -\dot y/y` gets its std by the delta method, scaled by the mean NIS of the
    last 30 one-step prediction errors (at least 1: residuals of a window fit are
    correlated and understate the error), and the TTC interval is
    :math:`1/(r \pm z\sigma_r)`; the contact interval is the TTC's, widened to hold the
    model's own contact.
    """

    name = "sysid"
    Params = SysIdParams
    params: SysIdParams

    def reset(self) -> None:
        """Forget all data (and import python-control now, not inside a timed frame)."""
        import control  # noqa: F401 - warms the import

        self._window: deque[float] = deque(maxlen=self.params.window)
        # the frames before the first model, for the startup line: the window alone would
        # drop a first measurement that is more than a window old when the third comes (an
        # obstacle seen three times in 40 frames)
        self._early: deque[float] = deque(maxlen=_EARLY_WINDOWS * self.params.window)
        self._model: StabilisedModel | None = None
        self._innovations = InnovationWindow()
        self._last = Estimate.unknown()

    def _observe(self, z: Measurement | None) -> float:
        size = self.usable(z)
        if size is None:
            return math.nan
        return self.camera.focal_px / size

    def _filled(self) -> NDArray[np.float64] | None:
        y = np.asarray(self._window, float)
        ok = np.isfinite(y)
        if ok.sum() < self.params.min_frames or ok.sum() < 0.5 * len(y):
            return None
        idx = np.arange(len(y))
        first = int(np.flatnonzero(ok)[0])
        y, ok, idx = y[first:], ok[first:], idx[first:]
        return np.asarray(np.interp(idx, idx[ok], y[ok]), float)

    def update(self, z: Measurement | None) -> Estimate:
        """Slide the window, re-identify, and estimate from the model's state."""
        y = self._observe(z)
        if self._model is not None and math.isfinite(y):
            predicted, var = self._model.predict_next()
            self._innovations.push(y - predicted, var)
        self._window.append(y)
        if math.isnan(y) and self._model is not None:
            self._model = self._model.advanced()
        else:
            data = self._filled()
            if data is not None and len(data) >= 8:
                p = self.params
                self._model = identify(data, max_order=p.max_order, sv_factor=p.sv_factor,
                                       snap=p.snap)
        if self._model is not None:
            self._last = self._estimate(self._model)
        else:  # before the first model: the line through the first sizes, from the third
            f = self.camera.focal_px
            self._early.append(y)
            self._last = startup_estimate(f / np.asarray(self._early, float), f,
                                          self.params.interval_level, fps=self.camera.fps)
        return self._last

    def _estimate(self, model: StabilisedModel) -> Estimate:
        f = self.camera.focal_px
        y_now = float(model.C @ model.x_last)
        rate = float(model.C @ (model.A @ model.x_last)) - y_now
        def contact() -> float:
            with np.errstate(divide="ignore"):
                return contact_from_path(f / model.path(_CONTACT_STEPS))

        est = inverse_size_estimate(y_now, rate, f, contact)
        if model.x_cov is None or math.isnan(est.ttc_frames):
            return est
        J = np.stack([model.C, model.C @ (model.A - np.eye(len(model.C)))])
        cov = J @ model.x_cov @ J.T
        r, s = inverse_size_rate(y_now, rate, cov[0, 0], cov[0, 1], cov[1, 1])
        iv = rate_interval(r, s * math.sqrt(self._innovations.factor()),
                           self.params.interval_level)
        if iv is None:
            return est
        c = est.contact_in
        contact_iv = iv if c is None or math.isnan(c) else (min(iv[0], c), max(iv[1], c))
        return with_intervals(est, iv, contact_iv, self.params.interval_level)

    def forecast(self, steps: int) -> NDArray[np.float64]:
        """Simulate the identified ``StateSpace`` forward; S' = f / y (negative past contact)."""
        if self._model is None:
            return startup_forecast(self._last, steps, self.camera.focal_px)
        import control

        m = self._model
        n = m.A.shape[0]
        sys = control.ss(m.A, np.zeros((n, 1)), m.C.reshape(1, n), 0.0, dt=True)
        resp = control.initial_response(sys, T=np.arange(steps + 1), X0=m.x_last)
        y = np.asarray(resp.outputs, float).reshape(-1)[1:]
        with np.errstate(divide="ignore"):
            return np.where(y == 0, np.inf, self.camera.focal_px / y)

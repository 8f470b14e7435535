"""Interacting multiple models on the inverse size (``imm``)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import Field

from ttcbench import Estimate, Measurement, SizeModel, SizeModelParams, tunable
from ttcbench.calibration import ByTtc
from ttcbench.geometry import inverse_size_estimate
from ttcbench.intervals import InnovationWindow

from .common import inverse_intervals, size_accel
from .inverse import first_root
from .mixing import ImmBank
from .noise import NoiseEstimate

__all__ = ["ImmKalman", "ImmParams", "stay_probability", "transition_matrix"]

#: the regimes, in the order of the mode probabilities
REGIMES = ("steady", "agile", "accelerating", "manoeuvring")
_F_CV = np.array([[1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]])
_F_CA = np.array([[1.0, 1.0, 0.5], [0.0, 1.0, 1.0], [0.0, 0.0, 1.0]])
_CA = np.array([False, False, True, True])
# the regimes a platform holds for long (a cruise, a steady braking), against the changes
_HELD = (True, False, True, False)
_F = np.where(_CA[:, None, None], _F_CA, _F_CV)
# the noise enters as a speed increment (cv) or an acceleration increment (ca)
_G = np.where(_CA[:, None], [0.5, 1.0, 1.0], [0.5, 1.0, 0.0])
_GG = _G[:, :, None] * _G[:, None, :]
# keeps the zeroed acceleration of the cv regimes from making P singular
_EPS = np.diag([0.0, 0.0, 1e-12])
_MU0 = np.full(len(REGIMES), 1.0 / len(REGIMES))


class ImmParams(SizeModelParams):
    """Options of ``imm``."""

    interval_scale: float = Field(
        1.7, gt=0, le=1000, description="calibration of the intervals (SizeModelParams): the "
        "split-conformal factor on the sound cells of the shipped suites' dev splits "
        "(ttcbench calibrate, docs/protocol.md)")
    interval_scale_by_ttc: ByTtc = Field(
        (3.04, 0.99, 0.68, 1.7), description="calibration by forecast time (SizeModelParams): the "
        "factors per bin on the same cells (forecasts below 1, 3, 6 s and beyond)")
    sigma_px: float = Field(0.41, gt=0, description="measurement noise std of S', px (the "
                            "least, by default: two box edges each quantised to a pixel)",
                            json_schema_extra=tunable(0.2, 3.0, log=True))
    steady: float = Field(0.01, ge=0, description="steady regimes: std of the closing-speed "
                          "change (cv) or of the acceleration change (ca) over one second, "
                          "fraction of the speed (per second): a speed-controlled cruise",
                          json_schema_extra=tunable(0.002, 0.05, log=True))
    agile: float = Field(0.3, ge=0, description="agile regime: the same, for a platform "
                         "changing speed by tens of percent within a second or two",
                         json_schema_extra=tunable(0.05, 1.0, log=True))
    jerk: float = Field(0.5, ge=0, description="manoeuvring regime: std of the change of "
                        "acceleration over one second, fraction of the speed per second",
                        json_schema_extra=tunable(0.05, 3.0, log=True))
    noise: Literal["at-least", "learnt", "fixed"] = Field(
        "at-least", description="measurement noise: learnt from the measurements' scatter but "
        "at least sigma_px (at-least), learnt with sigma_px its prior (learnt), or sigma_px")
    hold_s: float = Field(5.0, gt=0, description="mean time a held regime lasts (the steady "
                          "cruise, a steady braking or speeding up), s",
                          json_schema_extra=tunable(1.0, 20.0, log=True))
    regime_s: float = Field(2.0, gt=0, description="mean time a changing regime lasts "
                            "(agile, manoeuvring), s",
                            json_schema_extra=tunable(0.5, 5.0, log=True))
    floor: float = Field(1e-5, ge=0, description="least process std, fraction of y per frame "
                         "(only for a nearly static scene: above it the regimes' noise rules)")
    accel: float = Field(0.0, ge=0, description="least closing acceleration every regime "
                         "allows: std of the speed change over one second, fraction of the "
                         "distance per second (1/s^2); a platform's braking is bounded in "
                         "m/s^2, not in proportion to its speed (0: off)")


def stay_probability(regime_s: float, fps: float) -> float:
    """Probability of keeping a regime for one more frame, for a mean duration ``regime_s``.

    A regime's duration in frames is geometric with mean 1 / (1 - stay); at least two frames.
    """
    return 1.0 - 1.0 / max(regime_s * fps, 2.0)


def transition_matrix(stay: float | Sequence[float],
                      n: int = len(REGIMES)) -> NDArray[np.float64]:
    """Transitions among ``n`` regimes: stay, else move to any other alike.

    ``stay`` is the probability of staying, one for every regime or one per regime.
    """
    stays = np.broadcast_to(np.asarray(stay, dtype=float), (n,))
    m = np.repeat(((1.0 - stays) / (n - 1))[:, None], n, axis=1)
    np.fill_diagonal(m, stays)
    return m


class ImmKalman(SizeModel):
    r"""Interacting multiple model on the inverse size y = f/S'.

    State :math:`x = [y, \dot y, \ddot y]` (units of the obstacle size and frames), shared by
    four Kalman filters, the regimes:

    - *steady*: constant velocity (:math:`F` keeps y and :math:`\dot y`, zeroes
      :math:`\ddot y`), white acceleration: the closing speed random-walks by a fraction
      ``steady`` of itself per square-root second, a per-frame std of
      ``steady`` :math:`|\dot y| / \sqrt{fps}`;
    - *agile*: the same model with ``agile`` (a speed that keeps changing by tens of percent
      within a second or two);
    - *accelerating*: constant acceleration, white jerk: the acceleration random-walks by
      ``steady`` x the speed per second per square-root second, a per-frame std of
      ``steady`` :math:`|\dot y| / fps^{3/2}` (steady braking or speeding up);
    - *manoeuvring*: the same model with ``jerk`` (braking that sets in or lets go).

    The options are physical (seconds), so one default serves 10 Hz drives and 30 fps robots
    alike. With ``accel`` > 0 every regime's std is at least ``accel`` :math:`y / fps^{3/2}`:
    white acceleration whose speed change over one second has std ``accel`` x the distance
    (y). A platform's acceleration is bounded in m/s², not as a share of its speed: a car
    creeping at 0.6 m/s 8 m behind another brakes or speeds up by 0.5-1 m/s² (about 0.1 of
    the distance per s²); with noise relative to the speed alone, a slow approach is taken as
    unable to change and the forecast lags. It is off by default: at 0.1 it costs the
    rendered constant-speed scenes at 30 fps (their cruise is exact) more than it gains on a
    real drive (see the README's real-data section). Every std is also at least ``floor`` x y.

    Measurement: y with :math:`R = (\sigma_{px} f / S'^2)^2`, :math:`\sigma` learnt from
    the measurements' scatter about a local quadratic of y
    (:class:`~ttcbench_kalman.noise.NoiseEstimate`, windows of 0.5 s and at least 7 frames,
    forgetting time 3 s, ``sigma_px`` the prior with a weight of 1 s) and by default at least
    ``sigma_px`` (``noise: at-least``). The default 0.41 px is the quantisation limit of an
    extent between two pixel-accurate edges: each edge's rounding error is uniform over a
    pixel (variance 1/12), the extent's std :math:`\sqrt{2/12}`; a smaller scatter is not
    trusted (a sub-pixel average can look smoother than the edges it averages), and a
    segmenter that scatters more, on real video, is taken at its scatter. Measured: 1 px
    instead cost `expansion / imm` 0.146 against 0.113 and `keypoints / imm` 0.275 against
    0.133 on the real KITTI drive (true TTC 2-14 s), 0.140 against 0.095 fed the exact size of
    the car at the lidar distance, for 0.0064 against 0.0071 on the hard suite's `color /
    imm` (1-3 s). ``noise: learnt`` drops the bound, ``fixed`` uses ``sigma_px``.

    Regime transitions (:func:`transition_matrix`): the held regimes (steady, accelerating)
    last ``hold_s`` on average, the changing ones (agile, manoeuvring) ``regime_s`` (stay
    with :func:`stay_probability`: 0.993 and 0.983 per frame at 30 fps for 5 s and 2 s: a
    platform cruises or brakes for seconds, longer than it takes to change its speed), else
    move to any other regime alike; the regimes start equally likely. Each frame the IMM
    mixes the filters by their regime probabilities, predicts and updates each, and reweights
    the regimes by their measurement likelihoods (:class:`~ttcbench_kalman.mixing.ImmBank`:
    the recursion of filterpy's ``IMMEstimator`` on stacked arrays; a frame without a
    measurement keeps the predicted regime probabilities).

    TTC from the mixed state: :math:`\tau = -y/\dot y` frames (inf when not approaching);
    contact: the first root of :math:`y + \dot y t + \ddot y t^2/2`. The most probable regime
    and its probability are reported as ``regime`` (0 steady, 1 agile, 2 accelerating,
    3 manoeuvring) and ``regime_p``.

    Intervals: from the mixed state and covariance as in ``inverse-kalman`` (the rate
    :math:`r = -\dot y/y` by the delta method, the contact from the root's derivative), the
    covariance scaled by the mean NIS of the mixture's last 30 innovations (at least 1).
    """

    name = "imm"
    Params = ImmParams
    params: ImmParams
    bench_fps_target = 300.0  # four filters, vectorised: its <= 200 us are a bench item

    def reset(self) -> None:
        """Forget all data."""
        self.bank: ImmBank | None = None
        self._innovations = InnovationWindow()
        fps = self.camera.fps
        self._noise = NoiseEstimate(self.params.sigma_px, window=max(round(0.5 * fps), 7),
                                    memory=3.0 * fps, prior_weight=fps)
        self._last = Estimate.unknown()

    def _start(self, y: float, r: float) -> ImmBank:
        n = len(REGIMES)
        x = np.tile([y, 0.0, 0.0], (n, 1))
        P = np.tile(np.diag([r, (y / 10.0) ** 2, (y / 100.0) ** 2]), (n, 1, 1))
        p, root = self.params, math.sqrt(self.camera.fps)
        # per-frame stds per unit of |dy/dt|: a speed step is std/sqrt(fps), an acceleration
        # step (in 1/frame) std/fps^(3/2)
        self._per_frame = np.array([p.steady / root, p.agile / root,
                                    p.steady / root ** 3, p.jerk / root ** 3])
        # the least speed increment per frame, per unit of y (white acceleration accel y)
        self._least = max(p.floor, p.accel / root ** 3)
        stay = [stay_probability(p.hold_s if held else p.regime_s, self.camera.fps)
                for held in _HELD]
        return ImmBank(x=x, P=P, F=_F, M=transition_matrix(stay), mu=_MU0)

    def process_noise(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        """Each regime's Q (4, 3, 3) around the mixed state ``x``: std scale x |dy/dt|."""
        y, v = abs(float(x[0])), abs(float(x[1]))
        sigmas = np.maximum(self._per_frame * v, self._least * y)
        q: NDArray[np.float64] = (sigmas * sigmas)[:, None, None] * _GG + _EPS
        return q

    def noise_std(self) -> float:
        """The measurement noise std of S' (px) the filter uses now (see ``noise``)."""
        p = self.params
        if p.noise == "fixed":
            return p.sigma_px
        learnt = self._noise.sigma
        return max(learnt, p.sigma_px) if p.noise == "at-least" else learnt

    def update(self, z: Measurement | None) -> Estimate:
        """One frame: mix, predict, update with a usable measurement, estimate."""
        size = self.usable(z)
        f = self.camera.focal_px
        if self.params.noise != "fixed":
            self._noise.push(size, f)  # every frame: a gap breaks the window's run
        r = math.nan if size is None else (self.noise_std() * f / (size * size)) ** 2
        if self.bank is None:
            if size is None:
                return self._last
            self.bank = self._start(f / size, r)
        else:
            self.bank.step(self.process_noise(self.bank.x), None if size is None else f / size, r)
            self._innovations.push(self.bank.innovation, self.bank.innovation_var)
        self._last = self._estimate()
        return self._last

    def _estimate(self) -> Estimate:
        assert self.bank is not None
        y, v, a = (float(c) for c in self.bank.x)
        mu = self.bank.mu
        regime = int(np.argmax(mu))
        f, level = self.camera.focal_px, self.params.interval_level
        return inverse_size_estimate(
            y, v, f, lambda: first_root(y, v, a),
            intervals=inverse_intervals(self.bank.x, self.bank.P, level,
                                        self._innovations.factor()),
            level=level, size_accel=size_accel(y, v, a, f),
            extra={"regime": float(regime), "regime_p": float(mu[regime])})

    def forecast(self, steps: int) -> NDArray[np.float64]:
        """S' = f / y along the mixed state's constant-acceleration path."""
        if self.bank is None:
            return np.full(steps, np.nan)
        y, v, a = (float(c) for c in self.bank.x)
        j = np.arange(1, steps + 1, dtype=float)
        path = y + v * j + 0.5 * a * j * j
        with np.errstate(divide="ignore"):
            return np.where(path == 0, np.inf, self.camera.focal_px / path)

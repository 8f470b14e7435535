"""Conformance checks of a size model class (``check_model_*``)."""

from __future__ import annotations

import math
import pickle
from collections.abc import Iterable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ttcbench._api.contract import check_estimate
from ttcbench._api.interfaces import SizeModel
from ttcbench._api.values import Camera, Estimate, Measurement
from ttcbench.errors import PluginContractError
from ttcbench.geometry import contact_from_path
from ttcbench.testing._common import Check, bind, fail, registered_check, require

__all__ = [
    "CAMERA",
    "check_model_builds_from_params",
    "check_model_deterministic",
    "check_model_forecast_approaching",
    "check_model_interface_types",
    "check_model_intervals",
    "check_model_missing_and_non_finite",
    "check_model_noiseless_accuracy",
    "check_model_not_approaching",
    "check_model_pickles",
    "check_model_random_streams",
    "size_model_checks",
]

#: camera and scene of the model checks: a 0.3 m obstacle seen with f = 500 px at 30 fps,
#: approached from 3 m at 0.01 m per frame (TTC 300 frames at frame 0)
CAMERA = Camera(focal_px=500.0, fps=30.0, width=640, height=480)
_H_M, _Z0_M, _STEP_M, _FRAMES = 0.3, 3.0, 0.01, 120
Params = dict[str, Any]


def _truth_sizes(frames: int = _FRAMES) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    z = _Z0_M - _STEP_M * np.arange(frames, dtype=np.float64)
    return np.asarray(CAMERA.focal_px * _H_M / z, np.float64), np.asarray(z / _STEP_M, np.float64)


def _stream(model: SizeModel, sizes: Iterable[float | None], cls: type,
            check: str) -> list[Estimate]:
    out = []
    for s in sizes:
        z = None if s is None else Measurement(size=float(s))
        try:
            out.append(check_estimate(model.update(z), cls.name))  # type: ignore[attr-defined]
        except PluginContractError as exc:  # the runner's own contract check
            raise fail(cls, check, str(exc)) from None
    return out


def _same(a: Estimate, b: Estimate) -> bool:
    def eq(x: Any, y: Any) -> bool:
        return bool(x == y or (isinstance(x, float) and isinstance(y, float)
                               and math.isnan(x) and math.isnan(y)))

    return all(eq(x, y) for x, y in zip((a.size, a.size_rate, a.ttc_frames, a.contact_in),
                                        (b.size, b.size_rate, b.ttc_frames, b.contact_in),
                                        strict=True)) and dict(a.extra) == dict(b.extra)


def check_model_builds_from_params(cls: type[SizeModel], *, params: Params,
                                   noiseless_params: Params) -> None:
    """Builds from ``{}`` and from ``params``; ``get_params()`` rebuilds the same."""
    for p in ({}, params):
        obj = cls(CAMERA, **p)
        if cls(CAMERA, **obj.get_params()).get_params() != obj.get_params():
            raise fail(cls, "builds_from_params", "get_params() does not round-trip")


def check_model_interface_types(cls: type[SizeModel], *, params: Params,
                                noiseless_params: Params) -> None:
    """update() returns valid Estimates; forecast(n) a float array of shape (n,)."""
    m = cls(CAMERA)
    _stream(m, _truth_sizes(40)[0], cls, "interface_types")
    path = m.forecast(25)
    if not (isinstance(path, np.ndarray) and path.shape == (25,)):
        raise fail(cls, "interface_types", f"forecast(25) returned {path!r:.80}, "
                   "expected a float array of shape (25,)")


def check_model_deterministic(cls: type[SizeModel], *, params: Params,
                              noiseless_params: Params) -> None:
    """Two runs on the same input give the same estimates."""
    rng = np.random.default_rng(0)
    sizes = _truth_sizes()[0] + rng.normal(0, 1, _FRAMES)
    a = _stream(cls(CAMERA, **params), sizes, cls, "deterministic")
    b = _stream(cls(CAMERA, **params), sizes, cls, "deterministic")
    if not all(_same(x, y) for x, y in zip(a, b, strict=True)):
        raise fail(cls, "deterministic", "two runs on the same input differ")


def check_model_missing_and_non_finite(cls: type[SizeModel], *, params: Params,
                                       noiseless_params: Params) -> None:
    """None, nan, inf, 0, negative and absurd sizes never raise nor break the contract."""
    sizes, _ = _truth_sizes(60)
    bad: list[float | None] = [None, math.nan, math.inf, -math.inf, 0.0, -5.0, 1e300, 1e-300]
    stream = [bad[k % len(bad)] if k % 3 == 0 else s for k, s in enumerate(sizes)]
    _stream(cls(CAMERA), [None] * 5 + stream, cls, "missing_and_non_finite")


def check_model_random_streams(cls: type[SizeModel], *, params: Params,
                               noiseless_params: Params) -> None:
    """Random measurement streams (hypothesis) never raise nor break the contract."""
    require("hypothesis")  # a clear line naming the extra when it is missing
    from hypothesis import given, settings
    from hypothesis import strategies as st

    size = st.one_of(st.none(), st.floats(0.5, 5000.0), st.floats(allow_nan=True))

    @settings(max_examples=40, deadline=None, database=None)
    @given(st.lists(size, min_size=1, max_size=50))
    def run(stream: list[float | None]) -> None:
        m = cls(CAMERA)
        _stream(m, stream, cls, "random_streams")
        m.forecast(10)

    run()


def check_model_noiseless_accuracy(cls: type[SizeModel], *, params: Params,
                                   noiseless_params: Params) -> None:
    """On a noiseless constant-speed approach the TTC is within 5 % from frame 30 on."""
    sizes, ttc = _truth_sizes()
    ests = _stream(cls(CAMERA, **noiseless_params), sizes, cls, "noiseless_accuracy")
    for k in range(30, _FRAMES):
        err = abs(ests[k].ttc_frames - ttc[k]) / ttc[k]
        if not err <= 0.05:
            raise fail(cls, "noiseless_accuracy", f"frame {k}: TTC {ests[k].ttc_frames:.2f}"
                       f" vs true {ttc[k]:.2f} ({err:.1%} > 5 %)")


def check_model_pickles(cls: type[SizeModel], *, params: Params,
                        noiseless_params: Params) -> None:
    """An instance pickles mid-stream and its copy continues identically."""
    m = cls(CAMERA, **params)
    sizes, _ = _truth_sizes(50)
    _stream(m, sizes[:30], cls, "pickles")
    clone = pickle.loads(pickle.dumps(m))
    a = _stream(m, sizes[30:], cls, "pickles")
    b = _stream(clone, sizes[30:], cls, "pickles")
    if not all(_same(x, y) for x, y in zip(a, b, strict=True)):
        raise fail(cls, "pickles", "an unpickled copy continues differently")


def check_model_forecast_approaching(cls: type[SizeModel], *, params: Params,
                                     noiseless_params: Params) -> None:
    """The size forecast of an approaching obstacle is finite and increasing before contact."""
    m = cls(CAMERA, **noiseless_params)
    sizes, ttc = _truth_sizes()
    _stream(m, sizes, cls, "forecast_approaching")
    path = np.asarray(m.forecast(int(ttc[-1] // 2)), float)
    if not (np.all(np.isfinite(path)) and np.all(np.diff(path) > 0)):
        raise fail(cls, "forecast_approaching", "the size forecast before contact is not "
                   "finite and increasing for an approaching obstacle")


def _contact(model: SizeModel, est: Estimate, horizon: int) -> float:
    """Frames to the contact the runner would record (inf: none within ``horizon``)."""
    if not math.isfinite(est.ttc_frames):
        return math.inf
    c = est.contact_in if est.contact_in is not None else contact_from_path(
        np.asarray(model.forecast(horizon), float), horizon)
    return c if c <= horizon else math.inf


def check_model_intervals(cls: type[SizeModel], *, params: Params,
                          noiseless_params: Params) -> None:
    """Intervals, when given, are informative and cover the truth at about their level.

    On five noisy (1 px) constant-speed approaches with the default parameters, from frame 20
    on: a frame with a finite
    TTC has an interval with a finite lower end; the interval holds the true TTC on at least
    ``level - 0.3`` of the frames (over-confident intervals are the harmful failure) and its
    median relative width is below 1. A model without intervals passes.
    """
    hits = total = 0
    widths, level = [], 0.9
    for seed in range(5):
        rng = np.random.default_rng(seed)
        sizes, ttc = _truth_sizes(200)
        ests = _stream(cls(CAMERA), sizes + rng.normal(0, 1, 200), cls, "intervals")
        for k, est in enumerate(ests[20:], start=20):
            if est.ttc_interval is None:
                continue
            lo, hi = est.ttc_interval
            level = est.level
            if math.isfinite(est.ttc_frames) and not math.isfinite(lo):
                raise fail(cls, "intervals", f"frame {k}: TTC {est.ttc_frames:.1f} with "
                           f"interval ({lo}, {hi})")
            total += 1
            hits += lo <= ttc[k] <= hi
            widths.append((hi - lo) / ttc[k] if math.isfinite(hi) else math.inf)
    if total == 0:
        return
    if hits / total < level - 0.3:
        raise fail(cls, "intervals", f"coverage {hits / total:.2f} of the true TTC at "
                   f"nominal {level:g} (< {level - 0.3:.2f}: over-confident)")
    if not np.median(widths) < 1.0:
        raise fail(cls, "intervals", f"median relative width {np.median(widths):.2f} >= 1: "
                   "the interval says nothing")


#: frames after a stop from which no contact may be forecast (1 s at the kit's 30 fps)
STOP_BOUND = 30


def check_model_not_approaching(cls: type[SizeModel], *, params: Params,
                                noiseless_params: Params) -> None:
    """After the robot stops, the model stops forecasting a contact within 1 s.

    Five noisy (1 px) streams with the default parameters: 90 frames of a constant-speed
    approach, then 90 frames of standing still. From 30 frames after the stop on, at most 10 %
    of the frames may forecast a contact within the runner's default horizon (300 frames: a
    noise-born TTC of several seconds), and none within 2 s.
    """
    sizes, _ = _truth_sizes(90)
    still = np.full(90, sizes[-1])
    for seed in range(5):
        rng = np.random.default_rng(seed)
        stream = np.r_[sizes, still] + rng.normal(0, 1, 180)
        m = cls(CAMERA)
        late = []
        for k, z in enumerate(stream):
            est = _stream(m, [z], cls, "not_approaching")[0]
            if k >= 90 + STOP_BOUND:
                late.append(_contact(m, est, 300))
        soon = [c for c in late if c <= 2 * CAMERA.fps]
        share = float(np.mean(np.isfinite(late)))
        if soon or share > 0.1:
            raise fail(cls, "not_approaching", f"seed {seed}: from {STOP_BOUND} frames after "
                       f"the stop, {share:.0%} of the frames forecast a contact, "
                       f"{len(soon)} within 2 s")


_CHECKS = (check_model_builds_from_params, check_model_interface_types,
           check_model_deterministic, check_model_missing_and_non_finite,
           check_model_random_streams, check_model_noiseless_accuracy, check_model_pickles,
           check_model_forecast_approaching, check_model_intervals, check_model_not_approaching)


def size_model_checks(cls: type[SizeModel], *, params: Params | None = None,
                      noiseless_params: Params | None = None,
                      registered: bool = True) -> list[Check]:
    """The checks of a size model class, each a named callable that raises on failure.

    Parameters
    ----------
    cls : type of SizeModel
        The class under test.
    params : dict, optional
        Documented non-default parameters to build it from as well as ``{}``.
    noiseless_params : dict, optional
        Parameters telling the model its measurements are exact (e.g. a tiny measurement
        noise), used by the noiseless accuracy and forecast checks.
    registered : bool
        Also check that an installed entry point registers the class under its name.
    """
    funcs = ((registered_check("model"),) if registered else ()) + _CHECKS
    return bind(cls, funcs, params=params or {}, noiseless_params=noiseless_params or {})

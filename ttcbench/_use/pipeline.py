"""A segmenter and a size model on frames as they arrive: what a robot runs.

:class:`Pipeline` steps one frame at a time through the same two functions a benchmark run
uses (:func:`~ttcbench._run.pipeline.measure_frame`, :func:`~ttcbench._run.pipeline.model_step`),
so it gives the numbers ``ttcbench run`` records for the same frames, to the last digit. No
process pool, no time limit: the caller owns the loop.

Units: TTC in frames and seconds (seconds = frames / ``camera.fps``, or the time between the
timestamps given to :meth:`Pipeline.step`); the contact frame is absolute (frame index of the
forecast collision, fractional).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ttcbench._api.host import PluginHost, load_plugins
from ttcbench._api.interfaces import Policy, Segmenter, SizeModel
from ttcbench._api.values import Camera, Target
from ttcbench._cell import REGIME
from ttcbench._run.pipeline import interval_scale, measure_frame, model_step
from ttcbench._run.resolve import plugin_spec
from ttcbench.errors import ConfigError

__all__ = ["DEFAULT_HORIZON", "WARN_TTC_S", "Forecast", "Pipeline"]

#: frames searched for a contact (the runner's ``metrics.horizon_frames`` default)
DEFAULT_HORIZON = 300
#: without a policy, warn when the forecast TTC is below this (the baseline rule), s
WARN_TTC_S = 2.0


@dataclass(frozen=True)
class Forecast:
    """One frame's answer.

    Attributes
    ----------
    frame : int
        The frame's index since the last :meth:`Pipeline.reset`.
    t : float
        Its time, s (the caller's timestamp, or frame / fps).
    detected : bool
        The segmenter found the obstacle.
    box : tuple of float or None
        The detected box (x, y, w, h), px.
    size_px : float
        The measured apparent size S', px (nan: none).
    ttc_frames, ttc_s : float
        Time to contact (inf: not approaching; nan: no forecast yet).
    contact_frame : float
        The forecast collision frame (nan: none within the horizon).
    interval_frames, interval_s : tuple of float or None
        The TTC's predictive interval (lo, hi) at ``level``, in frames and in seconds.
    level : float
        The interval's nominal coverage.
    regime : float
        A multiple-model estimator's most probable regime (nan: none).
    warning : bool
        Warn now (the policy's decision, or TTC below :data:`WARN_TTC_S`).
    reason : str
        Why the warning is on or off, in words.
    latency_s : float
        Wall time of the segmenter, model and policy on this frame.
    stages_s : dict of str to float
        That time by stage: ``segmenter``, ``model``, ``policy`` (the warning decision),
        s; ``ttcbench watch`` adds ``decode`` (reading the frame from its stream).
    """

    frame: int
    t: float
    detected: bool
    box: tuple[float, float, float, float] | None
    size_px: float
    ttc_frames: float
    ttc_s: float
    contact_frame: float
    interval_frames: tuple[float, float] | None
    interval_s: tuple[float, float] | None
    level: float
    regime: float
    warning: bool
    reason: str
    latency_s: float
    stages_s: dict[str, float] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """The forecast as one JSON object (inf as "inf", nan as null)."""
        def num(v: float) -> Any:
            return None if math.isnan(v) else ("inf" if math.isinf(v) and v > 0 else
                                                "-inf" if math.isinf(v) else v)
        return {"frame": self.frame, "t": num(self.t), "detected": self.detected,
                "box": None if self.box is None else [num(v) for v in self.box],
                "size_px": num(self.size_px), "ttc_frames": num(self.ttc_frames),
                "ttc_s": num(self.ttc_s), "contact_frame": num(self.contact_frame),
                "interval_frames": None if self.interval_frames is None else
                [num(v) for v in self.interval_frames],
                "interval_s": None if self.interval_s is None else
                [num(v) for v in self.interval_s], "level": num(self.level),
                "regime": num(self.regime), "warning": self.warning, "reason": self.reason,
                "latency_ms": round(self.latency_s * 1e3, 3),
                "stages_ms": {k: round(v * 1e3, 3) for k, v in self.stages_s.items()}}


class Pipeline:
    """A segmenter and a size model (and optionally a warning policy) on a live stream.

    Parameters
    ----------
    segmenter, model : str or plugin instance
        Installed plugins by name (built with ``segmenter_params`` / ``model_params``,
        validated as a config's are) or instances already built.
    camera : Camera
        The camera (focal length in px, fps).
    target : Target, optional
        What to look for (colour, the first frame's ROI, a detections file).
    policy : str or Policy, optional
        A warning policy; default: warn when the TTC is below :data:`WARN_TTC_S`.
    horizon : int
        Frames searched for a contact.

    Examples
    --------
    >>> import numpy as np, ttcbench
    >>> pipe = ttcbench.Pipeline("color", "imm", camera=ttcbench.Camera(focal_px=500, fps=30),
    ...                          target=ttcbench.Target(color="red"))
    >>> frame = np.zeros((120, 160, 3), np.uint8); frame[50:70, 70:90] = (0, 0, 255)
    >>> pipe.step(frame).detected
    True
    """

    def __init__(self, segmenter: str | Segmenter, model: str | SizeModel, *, camera: Camera,
                 target: Target | None = None, policy: str | Policy | None = None,
                 segmenter_params: dict[str, Any] | None = None,
                 model_params: dict[str, Any] | None = None,
                 policy_params: dict[str, Any] | None = None,
                 horizon: int = DEFAULT_HORIZON, host: PluginHost | None = None) -> None:
        self.camera, self.target, self.horizon = camera, target or Target(), int(horizon)
        needs_host = any(isinstance(p, str) for p in (segmenter, model, policy))
        host = host or (load_plugins() if needs_host else None)
        self.segmenter: Segmenter = segmenter if isinstance(segmenter, Segmenter) else \
            _build(host, "segmenter", segmenter, segmenter_params, target=self.target)
        self.model: SizeModel = model if isinstance(model, SizeModel) else \
            _build(host, "model", model, model_params, camera)
        self.policy: Policy | None = policy if isinstance(policy, Policy) or policy is None \
            else _build(host, "policy", policy, policy_params, fps=camera.fps)
        self._scale = interval_scale(self.model)
        self.reset()

    @classmethod
    def from_spec(cls, spec: str, **kwargs: Any) -> Pipeline:
        """A pipeline from ``"SEGMENTER/MODEL"`` (as the board names a pair)."""
        seg, sep, model = spec.partition("/")
        if not sep or not seg or not model:
            raise ConfigError(f"pair '{spec}': expected SEGMENTER/MODEL, e.g. color/imm")
        return cls(seg.strip(), model.strip(), **kwargs)

    @classmethod
    def from_run(cls, folder: str | Path, rank: int = 1, **kwargs: Any) -> Pipeline:
        """The pair at ``rank`` on a finished run's board, with the parameters it ran with."""
        from ttcbench._use.runs import load_run

        seg, model = load_run(folder).pair(rank)
        return cls(seg.plugin or seg.label, model.plugin or model.label,
                   segmenter_params=dict(seg.params), model_params=dict(model.params),
                   **kwargs)

    def reset(self) -> None:
        """Forget the stream: the next frame is frame 0."""
        self.segmenter.reset()
        self.model.reset()
        if self.policy is not None:
            self.policy.reset()
        self._k: int = 0
        self._t0: float | None = None

    def step(self, frame: NDArray[np.uint8], t: float | None = None) -> Forecast:
        """Measure ``frame`` (BGR uint8), update the model, decide the warning."""
        start = time.perf_counter()
        k = self._k
        det, z = measure_frame(self.segmenter, frame, k)
        segmented = time.perf_counter()
        step = model_step(self.model, z, k, self.horizon, self._scale)
        est = step.estimate
        modelled = time.perf_counter()
        warning, reason = self._decide(est)
        done = time.perf_counter()
        self._k += 1
        if t is not None and self._t0 is None:
            self._t0 = float(t)
        when = k / self.camera.fps if t is None or self._t0 is None else float(t) - self._t0
        box = None if det is None else (float(det.bbox[0]), float(det.bbox[1]),
                                        float(det.bbox[2]), float(det.bbox[3]))
        return Forecast(
            frame=k, t=when, detected=det is not None, box=box,
            size_px=math.nan if z is None else z.size, ttc_frames=est.ttc_frames,
            ttc_s=est.ttc_frames / self.camera.fps, contact_frame=step.contact_frame,
            interval_frames=est.ttc_interval,
            interval_s=None if est.ttc_interval is None else
            (est.ttc_interval[0] / self.camera.fps, est.ttc_interval[1] / self.camera.fps),
            level=est.level,
            regime=float(REGIME.value(est)),
            warning=warning, reason=reason, latency_s=done - start,
            stages_s={"segmenter": segmented - start, "model": modelled - segmented,
                      "policy": done - modelled})

    def _decide(self, est: Any) -> tuple[bool, str]:
        if self.policy is not None:
            on = bool(self.policy.decide(est))
            return on, f"policy '{self.policy.name}': {'warn' if on else 'no warning'}"
        ttc_s = est.ttc_frames / self.camera.fps
        if math.isnan(ttc_s):
            return False, "no forecast yet"
        if ttc_s < WARN_TTC_S:
            return True, f"TTC {ttc_s:.2f} s < {WARN_TTC_S:g} s"
        return False, ("not approaching" if math.isinf(ttc_s) else
                       f"TTC {ttc_s:.2f} s >= {WARN_TTC_S:g} s")


def _build(host: PluginHost | None, kind: str, name: str, params: dict[str, Any] | None,
           *args: Any, **kwargs: Any) -> Any:
    assert host is not None
    return plugin_spec(host, kind, name, dict(params or {}), kind).build(*args, **kwargs)

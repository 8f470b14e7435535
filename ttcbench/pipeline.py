"""The per-frame pipeline: segment a sequence once, then run one size model over it.

These functions are the unit of work of the runner (one per sequence x segmenter, then one
per model); they take plain, picklable inputs so that executors can ship them to workers.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ._types import Camera, Detection, Estimate, GroundTruth, Measurement, Target
from .errors import PluginContractError
from .geometry import contact_from_path
from .interfaces import Segmenter, SizeModel, Source

__all__ = ["CellResult", "MeasurementSeries", "run_model", "segment_sequence"]


@dataclass
class MeasurementSeries:
    """A segmenter's output over one sequence (nan size = no detection)."""

    size: NDArray[np.float64]
    touches_border: NDArray[np.bool_]
    seg_us: NDArray[np.float64]
    unreadable: int = 0

    def __len__(self) -> int:
        return len(self.size)

    def measurement(self, k: int) -> Measurement | None:
        """Frame ``k``'s measurement as a size model receives it."""
        size = float(self.size[k])
        if math.isnan(size):
            return None
        return Measurement(size=size, touches_border=bool(self.touches_border[k]))


@dataclass
class CellResult:
    """A size model's per-frame output over one measurement series."""

    size: NDArray[np.float64]
    size_rate: NDArray[np.float64]
    ttc_frames: NDArray[np.float64]
    collision_frame: NDArray[np.float64]
    model_us: NDArray[np.float64]


def _check_detection(det: object, name: str) -> Detection | None:
    if det is None:
        return None
    if not isinstance(det, Detection):
        raise PluginContractError(f"segmenter '{name}' returned {type(det).__name__}, "
                                  "expected ttcbench.Detection or None")
    return det


def segment_sequence(source: Source, segmenter: Segmenter) -> MeasurementSeries:
    """Run ``segmenter`` over every frame of ``source`` (streamed)."""
    n = len(source)
    size = np.full(n, np.nan)
    border = np.zeros(n, bool)
    seg_us = np.full(n, np.nan)
    unreadable = 0
    segmenter.reset()
    for k, frame in enumerate(source.frames()):
        if k >= n:
            break
        if frame is None:
            unreadable += 1
            continue
        t0 = time.perf_counter_ns()
        det = _check_detection(segmenter.segment(frame), segmenter.name)
        seg_us[k] = (time.perf_counter_ns() - t0) / 1e3
        if det is not None and math.isfinite(det.size) and det.size > 0:
            size[k], border[k] = det.size, det.touches_border
    return MeasurementSeries(size, border, seg_us, unreadable)


def _check_estimate(est: object, name: str) -> Estimate:
    if not isinstance(est, Estimate):
        raise PluginContractError(f"model '{name}' returned {type(est).__name__}, "
                                  "expected ttcbench.Estimate")
    if est.ttc_frames < 0:
        raise PluginContractError(f"model '{name}' returned a negative TTC "
                                  f"({est.ttc_frames}); use inf for 'not approaching'")
    return est


def _contact_in(model: SizeModel, est: Estimate, horizon: int) -> float:
    if est.contact_in is not None:
        c = float(est.contact_in)
        if math.isnan(c) or c < 0:
            return math.nan
    else:
        path = np.asarray(model.forecast(horizon), float)
        c = contact_from_path(path, horizon)
    return c if c <= horizon else math.inf


def run_model(series: MeasurementSeries, model: SizeModel, horizon: int) -> CellResult:
    """Feed ``series`` to ``model`` frame by frame; derive the collision frame forecast."""
    n = len(series)
    out = {k: np.full(n, np.nan) for k in ("size", "rate", "ttc", "coll", "us")}
    model.reset()
    for k in range(n):
        t0 = time.perf_counter_ns()
        est = _check_estimate(model.update(series.measurement(k)), model.name)
        contact = _contact_in(model, est, horizon) if math.isfinite(est.ttc_frames) else math.inf
        out["us"][k] = (time.perf_counter_ns() - t0) / 1e3
        out["size"][k], out["rate"][k], out["ttc"][k] = est.size, est.size_rate, est.ttc_frames
        out["coll"][k] = k + contact if math.isfinite(contact) else math.nan
    return CellResult(out["size"], out["rate"], out["ttc"], out["coll"], out["us"])


def build_segmenter(cls: type[Segmenter], target: Target, params: dict[str, object]) -> Segmenter:
    """Instantiate a segmenter for one sequence."""
    return cls(target=target, **params)


def build_model(cls: type[SizeModel], camera: Camera, params: dict[str, object]) -> SizeModel:
    """Instantiate a size model for one sequence's camera."""
    return cls(camera, **params)


def truth_columns(gt: GroundTruth | None, n: int) -> dict[str, NDArray[np.float64]]:
    """Ground-truth columns of the predictions table (nan where unknown)."""
    if gt is None:
        nan = np.full(n, np.nan)
        return {"ttc_frames_true": nan, "collision_frame_true": nan, "distance_m_true": nan,
                "size_px_true": nan}
    return {"ttc_frames_true": gt.ttc_frames, "collision_frame_true": gt.collision_frame,
            "distance_m_true": gt.distance_m, "size_px_true": gt.size_px}

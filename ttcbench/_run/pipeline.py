"""The per-frame pipeline: segment a sequence once, then run each size model over it.

A sequence's frames are read once and given to every segmenter; each segmenter's measurement
series is then reused by every model.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ttcbench._api.interfaces import Segmenter, SizeModel, Source
from ttcbench._api.values import Detection, Estimate, GroundTruth, Measurement
from ttcbench.errors import PluginContractError
from ttcbench.geometry import contact_from_path

__all__ = ["CellResult", "MeasurementSeries", "SegmenterError", "run_model", "segment_sequence",
           "truth_columns"]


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
    """Reject what the segmenter contract forbids, naming the plugin."""
    if det is None:
        return None
    if not isinstance(det, Detection):
        raise PluginContractError(f"segmenter '{name}' returned {type(det).__name__}, "
                                  "expected ttcbench.Detection or None")
    values = (det.size, det.area, *det.bbox)
    if not all(isinstance(v, (int, float, np.number)) and math.isfinite(v) for v in values):
        raise PluginContractError(f"segmenter '{name}' returned a detection with a non-finite "
                                  f"or non-numeric field: {det}")
    if det.size <= 0 or det.area < 0:
        raise PluginContractError(f"segmenter '{name}' returned size {det.size} and area "
                                  f"{det.area}; expected size > 0 and area >= 0, or None")
    return det


class SegmenterError(Exception):
    """A segmenter raised (or broke its contract) on a frame; names it and keeps the cause."""

    def __init__(self, index: int, frame: int, cause: BaseException) -> None:
        super().__init__(f"segmenter #{index} failed on frame {frame}: {cause}")
        self.index, self.frame, self.cause = index, frame, cause


def segment_sequence(source: Source, segmenters: list[Segmenter]) -> list[MeasurementSeries]:
    """Run every segmenter over each frame of ``source``, reading the frames once (streamed)."""
    n = len(source)
    sizes = [np.full(n, np.nan) for _ in segmenters]
    borders = [np.zeros(n, bool) for _ in segmenters]
    costs = [np.full(n, np.nan) for _ in segmenters]
    unreadable = 0
    shape: tuple[int, ...] | None = None
    for seg in segmenters:
        seg.reset()
    for k, frame in enumerate(source.frames()):
        if k >= n:
            break
        shape = shape or (frame.shape if frame is not None else None)
        if frame is None or frame.shape != shape:
            unreadable += 1  # a lost frame or one of another size: a missing measurement
            continue
        for i, seg in enumerate(segmenters):
            t0 = time.perf_counter_ns()
            try:
                det = _check_detection(seg.segment(frame), seg.name)
            except Exception as exc:  # a third-party plugin may raise anything
                raise SegmenterError(i, k, exc) from exc
            costs[i][k] = (time.perf_counter_ns() - t0) / 1e3
            if det is not None:
                sizes[i][k], borders[i][k] = det.size, bool(det.touches_border)
    return [MeasurementSeries(sizes[i], borders[i], costs[i], unreadable)
            for i in range(len(segmenters))]


def _check_estimate(est: object, name: str) -> Estimate:
    """Reject what the size-model contract forbids, naming the plugin."""
    if not isinstance(est, Estimate):
        raise PluginContractError(f"model '{name}' returned {type(est).__name__}, "
                                  "expected ttcbench.Estimate")
    fields = {"size": est.size, "size_rate": est.size_rate, "ttc_frames": est.ttc_frames}
    if est.contact_in is not None:
        fields["contact_in"] = est.contact_in
    for key, value in fields.items():
        if not isinstance(value, (int, float, np.number)) or isinstance(value, bool):
            raise PluginContractError(f"model '{name}' returned {key}={value!r}; "
                                      "expected a number")
    if est.ttc_frames < 0:
        raise PluginContractError(f"model '{name}' returned a negative TTC "
                                  f"({est.ttc_frames}); use inf for 'not approaching'")
    if est.contact_in is not None and est.contact_in < 0:
        raise PluginContractError(f"model '{name}' returned a negative contact_in "
                                  f"({est.contact_in}); use inf for 'no contact'")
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


def truth_columns(gt: GroundTruth | None, n: int) -> dict[str, NDArray[np.float64]]:
    """Ground-truth columns of the predictions table (nan where unknown)."""
    if gt is None:
        nan = np.full(n, np.nan)
        return {"ttc_frames_true": nan, "collision_frame_true": nan, "distance_m_true": nan,
                "size_px_true": nan}
    return {"ttc_frames_true": gt.ttc_frames, "collision_frame_true": gt.collision_frame,
            "distance_m_true": gt.distance_m, "size_px_true": gt.size_px}

"""The per-frame pipeline: segment a sequence once, then run each size model over it.

A sequence's frames are read once and given to every segmenter; each segmenter's measurement
series is then reused by every model. Which per-frame values are kept is declared by the
columns of :mod:`ttcbench._cell` (by their origin); every plugin output passes the contract
checks of :mod:`ttcbench._api.contract` first.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ttcbench._api.contract import check_detection, check_estimate, check_ground_truth
from ttcbench._api.interfaces import Segmenter, SizeModel, Source
from ttcbench._api.values import Detection, Estimate, Measurement
from ttcbench._cell import (
    BOX_H_TRUE,
    BOX_W_TRUE,
    COLLISION_FRAME_HI,
    COLLISION_FRAME_LO,
    COLLISION_FRAME_PRED,
    DETECTED,
    FRAME,
    SIZE_MEAS,
    SIZE_TRUE,
    TOUCHES_BORDER,
    columns_of,
)
from ttcbench._process.deadline import Budget
from ttcbench.calibration import IntervalScales, scaled
from ttcbench.geometry import contact_from_path

__all__ = ["THUMB_WIDTH", "MeasurementSeries", "ModelSeries", "ModelStep", "SegmenterError",
           "interval_scale", "measure_frame", "model_step", "run_model", "segment_sequence",
           "thumbnail_frames", "truth_columns", "truth_for"]

FloatArray = NDArray[np.float64]


@dataclass
class MeasurementSeries:
    """A segmenter's output over one sequence: its ``detection`` columns (nan = none)."""

    columns: dict[str, FloatArray]
    seg_us: FloatArray
    unreadable: int = 0
    #: the obstacle's extent the sizes measure (:meth:`Segmenter.extent`)
    extent: str = "height"

    def __len__(self) -> int:
        return len(self.seg_us)

    def measurement(self, k: int) -> Measurement | None:
        """Frame ``k``'s measurement as a size model receives it."""
        size = float(self.columns[SIZE_MEAS.name][k])
        if math.isnan(size):
            return None
        return Measurement(size=size,
                           touches_border=bool(self.columns[TOUCHES_BORDER.name][k] > 0))

    def frame_columns(self) -> dict[str, FloatArray]:
        """The runner's own columns of this series (frame index, detection flag)."""
        n = len(self)
        return {FRAME.name: np.arange(n, dtype=float),
                DETECTED.name: (~np.isnan(self.columns[SIZE_MEAS.name])).astype(float)}


@dataclass
class ModelSeries:
    """A size model's output over one measurement series: its ``estimate`` columns."""

    columns: dict[str, FloatArray]
    model_us: FloatArray


class SegmenterError(Exception):
    """A segmenter raised (or broke its contract) on a frame; names it and keeps the cause."""

    def __init__(self, index: int, frame: int, cause: BaseException) -> None:
        super().__init__(f"segmenter #{index} failed on frame {frame}: {cause}")
        self.index, self.frame, self.cause = index, frame, cause


#: frames kept for the thumbnails of a sequence are downscaled to this width at most
THUMB_WIDTH = 320


def thumbnail_frames(n: int) -> tuple[int, ...]:
    """The frames shown with their measured box: the first, the middle and the last."""
    return tuple(sorted({0, n // 2, max(n - 1, 0)}))


def _thumbnail(frame: NDArray[np.uint8]) -> tuple[NDArray[np.uint8], float]:
    import cv2

    scale = min(1.0, THUMB_WIDTH / frame.shape[1])
    if scale == 1.0:
        return frame.copy(), 1.0
    size = (max(round(frame.shape[1] * scale), 1), max(round(frame.shape[0] * scale), 1))
    return np.asarray(cv2.resize(frame, size, interpolation=cv2.INTER_AREA), np.uint8), scale


#: what the frame iterator gives when it is exhausted
_END: Any = object()


def segment_sequence(source: Source, segmenters: list[Segmenter],
                     thumbnails: dict[int, tuple[NDArray[np.uint8], float]] | None = None,
                     budgets: list[Budget] | None = None,
                     on_frame: Callable[[int], None] | None = None,
                     source_budget: Budget | None = None) -> list[MeasurementSeries]:
    """Run every segmenter over each frame of ``source``, reading the frames once (streamed).

    ``thumbnails``, when given, receives the frames of :func:`thumbnail_frames` (downscaled,
    with their scale), for the plots of what was measured. ``budgets`` limit each segmenter's
    time on the sequence (:mod:`ttcbench._process.deadline`), ``source_budget`` the source's
    time reading frames; ``on_frame(k)`` is told of each frame read (k frames so far), for
    progress.
    """
    budgets = budgets or [Budget(None, seg.name) for seg in segmenters]
    n = len(source)
    keep = set(thumbnail_frames(n)) if thumbnails is not None else set()
    cols = columns_of("detection")
    # flags are 0 without a detection, measured values nan
    out = [MeasurementSeries({c.name: np.full(n, 0.0 if c.integer else np.nan) for c in cols},
                             np.full(n, np.nan)) for _ in segmenters]
    unreadable = 0
    shape: tuple[int, ...] | None = None
    for seg in segmenters:
        seg.reset()
    reading = source_budget or Budget(None, "source")
    with reading.running():
        frames = iter(source.frames())
    for k in range(n):
        with reading.running():  # the source's own time: a hang in frames() fails the sequence
            frame = next(frames, _END)
        if frame is _END:
            break
        if on_frame is not None:
            on_frame(k + 1)
        shape = shape or (frame.shape if frame is not None else None)
        if frame is None or frame.shape != shape:
            unreadable += 1  # a lost frame or one of another size: a missing measurement
            continue
        if k in keep and thumbnails is not None:
            thumbnails[k] = _thumbnail(frame)
        for i, seg in enumerate(segmenters):
            seg.frame_index = k
            t0 = time.perf_counter_ns()
            try:
                with budgets[i].running():
                    raw = seg.segment(frame)
                det = check_detection(raw, seg.name)
            except BaseException as exc:  # a third-party plugin may raise anything
                if isinstance(exc, KeyboardInterrupt):  # the user's, not the plugin's
                    raise
                raise SegmenterError(i, k, exc) from exc
            out[i].seg_us[k] = (time.perf_counter_ns() - t0) / 1e3
            if det is not None:
                for c in cols:
                    out[i].columns[c.name][k] = c.value(det)
    for series, seg in zip(out, segmenters, strict=True):
        series.unreadable = unreadable
        series.extent = _extent_of(seg)
    return out


def _extent_of(seg: Segmenter) -> str:
    try:
        extent = seg.extent()
    except Exception:  # a plugin's own override that fails: its sizes are heights
        return "height"
    return extent if extent in ("height", "width") else "height"


def _contact_in(model: SizeModel, contact_in: float | None, horizon: int) -> float:
    if contact_in is not None:
        c = float(contact_in)
        if math.isnan(c) or c < 0:
            return math.nan
    else:
        path = np.asarray(model.forecast(horizon), float)
        c = contact_from_path(path, horizon)
    return c if c <= horizon else math.inf


def beyond_horizon(est: Estimate, horizon: int) -> Estimate:
    """``est`` with a TTC (and interval ends) beyond ``horizon`` frames as ``inf``.

    A model whose rate estimate is near zero reports TTCs of 1e14 frames; past the longest
    forecast the run searches, that is "no contact in sight", as the contact already is.
    """
    ttc, iv = est.ttc_frames, est.ttc_interval
    far_iv = iv is not None and any(math.isfinite(v) and v > horizon for v in iv)
    if not (math.isfinite(ttc) and ttc > horizon) and not far_iv:
        return est
    if iv is not None:
        iv = (iv[0] if iv[0] <= horizon else math.inf, iv[1] if iv[1] <= horizon else math.inf)
    return Estimate(size=est.size, size_rate=est.size_rate,
                    ttc_frames=ttc if ttc <= horizon else math.inf, contact_in=est.contact_in,
                    ttc_interval=iv, contact_interval=est.contact_interval, level=est.level,
                    size_accel=est.size_accel, extra=est.extra)


def run_model(series: MeasurementSeries, model: SizeModel, horizon: int) -> ModelSeries:
    """Feed ``series`` to ``model`` frame by frame; derive the collision frame forecast."""
    n = len(series)
    cols = columns_of("estimate")
    out = {c.name: np.full(n, np.nan)
           for c in (*cols, COLLISION_FRAME_PRED, COLLISION_FRAME_LO, COLLISION_FRAME_HI)}
    coll = out[COLLISION_FRAME_PRED.name]
    coll_lo, coll_hi = out[COLLISION_FRAME_LO.name], out[COLLISION_FRAME_HI.name]
    us = np.full(n, np.nan)
    scale = interval_scale(model)
    model.reset()
    for k in range(n):
        t0 = time.perf_counter_ns()
        step = model_step(model, series.measurement(k), k, horizon, scale)
        us[k] = (time.perf_counter_ns() - t0) / 1e3
        for c in cols:
            out[c.name][k] = c.value(step.estimate)
        coll[k], (coll_lo[k], coll_hi[k]) = step.contact_frame, step.contact_interval
    return ModelSeries(out, us)


@dataclass(frozen=True)
class ModelStep:
    """A size model's answer on frame ``k``, as the runner records it.

    ``estimate``: checked, its intervals calibrated (``interval_scale``), TTCs beyond the
    horizon ``inf``; ``contact_frame``: the forecast collision frame (absolute, fractional;
    nan: none within the horizon); ``contact_interval``: its interval (nan, nan: none).
    """

    estimate: Estimate
    contact_frame: float
    contact_interval: tuple[float, float]


def interval_scale(model: SizeModel) -> IntervalScales:
    """The model's interval calibration (factors 1 for a model without the options)."""
    return IntervalScales.of_params(model.params.model_dump(), model.camera.fps)


def model_step(model: SizeModel, z: Measurement | None, k: int, horizon: int,
               scales: IntervalScales) -> ModelStep:
    """One frame through ``model``, the calibration and the horizon.

    The one path of a run (:func:`run_model`) and of a robot (:class:`ttcbench.Pipeline`), so
    that both give the same numbers to the last digit. The calibration factor is the one of
    the bin of the model's own point forecast (:class:`~ttcbench.calibration.IntervalScales`).
    """
    raw = check_estimate(model.update(z), model.name)
    est = beyond_horizon(scaled(raw, scales.at(raw.ttc_frames)), horizon)
    contact = (_contact_in(model, est.contact_in, horizon)
               if math.isfinite(est.ttc_frames) else math.inf)
    lo_hi = (math.nan, math.nan)
    if est.contact_interval is not None:
        lo, hi = (float(v) if v <= horizon else math.inf for v in est.contact_interval)
        lo_hi = (k + lo, k + hi)
    return ModelStep(est, k + contact if math.isfinite(contact) else math.nan, lo_hi)


def measure_frame(seg: Segmenter, frame: NDArray[np.uint8], k: int
                  ) -> tuple[Detection | None, Measurement | None]:
    """One frame through ``seg``: its checked detection and the measurement a model gets.

    The measurement is built from the same detection columns a run stores, so a live
    pipeline feeds its model exactly what a run's model is fed.
    """
    seg.frame_index = k
    det = check_detection(seg.segment(frame), seg.name)
    if det is None:
        return None, None
    size = float(SIZE_MEAS.value(det))
    if math.isnan(size):
        return det, None
    return det, Measurement(size=size, touches_border=bool(TOUCHES_BORDER.value(det) > 0))


def truth_columns(source: Source) -> dict[str, FloatArray]:
    """The ground-truth columns of ``source`` (nan where unknown)."""
    n = len(source)
    gt = check_ground_truth(source.ground_truth(), n, source.name)
    return {c.name: (np.full(n, np.nan) if gt is None else c.series(gt))
            for c in columns_of("truth")}


def truth_for(truth: dict[str, FloatArray], extent: str) -> dict[str, FloatArray]:
    """The truth columns of one segmenter's cells: its true size from the true box.

    Where the ground truth has the obstacle's box, the true size is the box's ``extent``
    (``width`` or ``height``, what the segmenter measures); elsewhere the source's own
    ``size_px``.
    """
    if not truth:
        return truth
    side = truth[(BOX_W_TRUE if extent == "width" else BOX_H_TRUE).name]
    known = np.isfinite(side)
    if not known.any():
        return truth
    return {**truth, SIZE_TRUE.name: np.where(known, side, truth[SIZE_TRUE.name])}

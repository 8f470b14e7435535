"""The unit of parallel work: one sequence with every segmenter and model.

A :class:`SequenceJob` holds only picklable things (the source instance, plugin classes and
plain parameters), so executors can run it in another process or on a cluster.
"""

from __future__ import annotations

import time
import traceback
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._types import Target
from .config import RunConfig
from .interfaces import Segmenter, SizeModel, Source
from .pipeline import (
    CellResult,
    MeasurementSeries,
    SegmenterError,
    run_model,
    segment_sequence,
    truth_columns,
)

__all__ = ["Cell", "CellFailure", "CellKey", "JobResult", "SequenceJob", "jobs_of", "run_job"]

Cell = dict[str, NDArray[np.float64]]
CellKey = tuple[str, str, str]


@dataclass(frozen=True)
class SequenceJob:
    """One sequence and the plugins to run on it."""

    sequence: str
    source: Source
    target: Target
    segmenters: tuple[tuple[str, type[Segmenter], dict[str, Any]], ...]
    models: tuple[tuple[str, type[SizeModel], dict[str, Any]], ...]
    horizon: int


@dataclass(frozen=True)
class CellFailure:
    """A cell whose plugin raised: what failed and the traceback."""

    key: CellKey
    plugin: str
    message: str
    traceback: str


@dataclass
class JobResult:
    """The cells of one sequence, in config order, its failures and where the time went."""

    sequence: str
    cells: dict[CellKey, Cell] = field(default_factory=dict)
    failures: list[CellFailure] = field(default_factory=list)
    seconds: dict[str, float] = field(default_factory=dict)


def jobs_of(config: RunConfig) -> list[SequenceJob]:
    """One job per sequence of ``config``."""
    segs = tuple((s.label, s.info.cls, s.params) for s in config.segmenters)
    models = tuple((m.label, m.info.cls, m.params) for m in config.models)
    return [SequenceJob(seq.name, seq.source, seq.target, segs, models,  # type: ignore[arg-type]
                        config.metrics.horizon_frames) for seq in config.sequences]


def _columns(series: MeasurementSeries, res: CellResult, truth: Cell, fps: float) -> Cell:
    n = len(series)
    frames = np.arange(n, dtype=float)
    return {
        "frame": frames, "time_s": frames / fps, "fps": np.full(n, fps),
        "detected": (~np.isnan(series.size)).astype(float),
        "touches_border": series.touches_border.astype(float),
        "size_meas": series.size, "size": res.size, "size_rate": res.size_rate,
        "ttc_frames_pred": res.ttc_frames, "collision_frame_pred": res.collision_frame,
        **truth, "seg_us": series.seg_us, "model_us": res.model_us,
    }


def _failure(key: CellKey, plugin: str, exc: BaseException) -> CellFailure:
    return CellFailure(key, plugin, f"{type(exc).__name__}: {exc}",
                       "".join(traceback.format_exception(exc)))


def _segment(job: SequenceJob, out: JobResult) -> list[tuple[str, MeasurementSeries]]:
    """Measure the sequence with every segmenter that can be built and runs."""
    built: list[tuple[str, Segmenter]] = []
    for label, cls, params in job.segmenters:
        try:
            built.append((label, cls(target=job.target, **params)))
        except Exception as exc:  # a third-party plugin may raise anything
            out.failures += [_failure((job.sequence, label, m), f"segmenter '{label}'", exc)
                             for m, _, _ in job.models]
    while built:
        try:
            series = segment_sequence(job.source, [s for _, s in built])
        except SegmenterError as exc:
            label = built.pop(exc.index)[0]
            out.failures += [_failure((job.sequence, label, m), f"segmenter '{label}'",
                                      exc.cause) for m, _, _ in job.models]
            continue  # measure again with the segmenters that still work
        return [(label, ser) for (label, _), ser in zip(built, series, strict=True)]
    return []


def run_job(job: SequenceJob) -> JobResult:
    """Segment the sequence once per segmenter, then run every model on each series.

    A plugin that raises fails only its own cells: they are recorded in ``failures`` with the
    traceback, and every other cell still runs.
    """
    out = JobResult(job.sequence)
    source = job.source
    camera = source.camera
    truth = truth_columns(source.ground_truth(), len(source))
    t0 = time.perf_counter()
    measured = _segment(job, out)
    out.seconds["segmentation"] = time.perf_counter() - t0
    t1 = time.perf_counter()
    for seg_label, series in measured:
        for model_label, cls, params in job.models:
            key = (job.sequence, seg_label, model_label)
            try:
                res = run_model(series, cls(camera, **params), job.horizon)
            except Exception as exc:  # a third-party plugin may raise anything
                out.failures.append(_failure(key, f"model '{model_label}'", exc))
                continue
            out.cells[key] = _columns(series, res, truth, camera.fps)
    out.seconds["models"] = time.perf_counter() - t1
    return out

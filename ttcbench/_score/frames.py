"""Scores of one cell's frames: relative TTC error, convergence, warnings, collision errors.

The building blocks of :mod:`ttcbench._score.metrics`, which aggregates them over the cells of
a table row. Definitions are in that module's docstring.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from ttcbench._cell import (
    COLLISION_FRAME_PRED,
    COLLISION_FRAME_TRUE,
    DETECTED,
    FRAME,
    TTC_PRED,
    TTC_TRUE,
    Cell,
)

__all__ = [
    "cell_frame_errors",
    "collision_errors",
    "convergence",
    "invalid_counts",
    "median_inf",
    "stat",
    "warning_events",
]

FloatArray = NDArray[np.float64]


def _invalid(ttc: FloatArray) -> NDArray[np.bool_]:
    return ~np.isfinite(ttc) | (ttc < 0)


def _approaching(cell: Cell) -> NDArray[np.bool_]:
    true = cell[TTC_TRUE]
    return np.isfinite(true) & (true > 0)


def cell_frame_errors(cell: Cell) -> FloatArray:
    """Per-frame RTE on approaching frames (nan elsewhere; invalid prediction = 1.0)."""
    pred, true = cell[TTC_PRED], cell[TTC_TRUE]
    with np.errstate(invalid="ignore", divide="ignore"):
        rte = np.abs(pred - true) / true
    rte = np.where(_invalid(pred), 1.0, rte)
    return np.where(_approaching(cell), rte, np.nan)


def _first_detection(cell: Cell) -> int | None:
    det = np.flatnonzero(cell[DETECTED] > 0)
    return int(det[0]) if det.size else None


def convergence(cell: Cell, threshold: float) -> float:
    """Frames from the first detection until RTE < ``threshold`` for good.

    inf if it never settles (or nothing is detected), nan without approaching frames.
    """
    rte = cell_frame_errors(cell)
    first = _first_detection(cell)
    appr = np.flatnonzero(np.isfinite(rte))
    if appr.size == 0:
        return math.nan
    if first is None:
        return math.inf
    bad = appr[rte[appr] >= threshold]
    if bad.size == 0:
        return float(max(int(appr[0]) - first, 0))
    if int(bad[-1]) == int(appr[-1]):
        return math.inf
    return float(int(bad[-1]) + 1 - first)


def invalid_counts(cell: Cell, warmup: int) -> tuple[int, int]:
    first = _first_detection(cell)
    if first is None:
        n = int(_approaching(cell).sum())
        return n, n
    frame = cell[FRAME]
    mask = _approaching(cell) & (frame >= frame[first] + warmup)
    return int((_invalid(cell[TTC_PRED]) & mask).sum()), int(mask.sum())


def collision_errors(cell: Cell, lead_s: float) -> FloatArray:
    true, pred, frame = cell[COLLISION_FRAME_TRUE], cell[COLLISION_FRAME_PRED], cell[FRAME]
    ahead = cell.seconds(true - frame)
    mask = np.isfinite(true) & (ahead >= 0) & (ahead <= lead_s)
    err = np.where(np.isfinite(pred), np.abs(pred - true), true - frame)
    return np.asarray(err[mask], float)


def warning_events(cell: Cell, threshold_s: float, min_lead_s: float,
                   warn_on: str = "ttc") -> dict[str, float]:
    """Warning outcome of one cell: required, missed, time error (s), false alarms, minutes.

    ``warn_on="ttc"`` warns on the predicted TTC (the tau margin); ``"contact"`` on the time
    until the model's forecast contact (collision_frame_pred - frame), which a model of the
    robot's acceleration can keep high while the robot brakes to a stop.
    """
    fps, frames = cell.meta.fps, cell[FRAME]
    pred = cell[COLLISION_FRAME_PRED] - frames if warn_on == "contact" else cell[TTC_PRED]
    warn = np.isfinite(pred) & (pred >= 0) & (pred / fps < threshold_s)
    contact = cell[COLLISION_FRAME_TRUE]
    out = {"required": 0.0, "missed": 0.0, "time_error_s": math.nan, "false_alarms": 0.0,
           "minutes": 0.0}
    if not np.isfinite(contact).any():
        onsets = np.flatnonzero(warn & ~np.concatenate([[False], warn[:-1]]))
        out["false_alarms"] = float(onsets.size)
        out["minutes"] = len(pred) / fps / 60.0
        return out
    c = float(contact[np.isfinite(contact)][0])
    deadline = c - min_lead_s * fps
    warned = np.flatnonzero(warn)
    if deadline <= frames[-1]:
        out["required"] = 1.0
        out["missed"] = float(not (warned.size and frames[warned[0]] <= deadline))
    true = cell[TTC_TRUE]
    true_warn = np.flatnonzero(np.isfinite(true) & (true / fps < threshold_s))
    if true_warn.size and warned.size:
        out["time_error_s"] = abs(float(frames[warned[0]] - frames[true_warn[0]])) / fps
    return out


def stat(values: FloatArray, q: float) -> float:
    values = values[~np.isnan(values)]
    return float(np.percentile(values, q)) if values.size else math.nan


def median_inf(values: Sequence[float]) -> float:
    """Median that treats inf as a value (never converged), ignoring nan."""
    v = sorted(x for x in values if not math.isnan(x))
    if not v:
        return math.nan
    mid = len(v) // 2
    return v[mid] if len(v) % 2 else (v[mid - 1] + v[mid]) / 2

"""The cells of one table row with the per-cell results that several metrics share."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from functools import cached_property
from typing import Any, Literal, Protocol

import numpy as np
from numpy.typing import NDArray

from ttcbench._cell import (
    BBOX_H,
    BBOX_W,
    BBOX_X,
    BBOX_Y,
    BOX_H_TRUE,
    BOX_W_TRUE,
    BOX_X_TRUE,
    BOX_Y_TRUE,
    COLLISION_FRAME_PRED,
    COLLISION_FRAME_TRUE,
    DETECTED,
    SIZE_MEAS,
    SIZE_TRUE,
    TTC_TRUE,
    Cell,
)
from ttcbench._score.coverage import IntervalScores, interval_scores
from ttcbench._score.expansion import expansion_errors
from ttcbench._score.frames import (
    cell_frame_errors,
    collision_errors,
    convergence,
    filter_convergence,
    filter_settling,
    invalid_counts,
    stopped_contact_frames,
    ttc_warnings,
    warning_events,
)

__all__ = ["TTC_BINS_S", "Scores", "ScoringOptions", "box_ious", "scaled_size_errors"]

FloatArray = NDArray[np.float64]

class ScoringOptions(Protocol):
    """What scoring reads of the metric options (:class:`~ttcbench._score.metrics.MetricsOptions`).

    A protocol, so that the scores do not import the metric registry that is built on them.
    """

    @property
    def convergence_rte(self) -> float: ...
    @property
    def warmup_frames(self) -> int: ...
    @property
    def warn_ttc_s(self) -> float: ...
    @property
    def warn_min_lead_s(self) -> float: ...
    @property
    def rte_range_s(self) -> tuple[float, float]: ...


#: true-TTC bins in seconds
TTC_BINS_S: tuple[tuple[float, float], ...] = ((0, 1), (1, 3), (3, 6), (6, 20))


class Scores:
    """The cells of one table row and the options, with shared intermediate results.

    Every property is computed once, on first use, from the cells' columns. ``warn`` holds
    each cell's per-frame warnings by a policy (default: :func:`ttc_warnings`). ``cache``, a
    dict shared by several instances, keeps each cell's own results across them (the
    bootstrap scores the same cells in many combinations).
    """

    def __init__(self, cells: Sequence[Cell], options: ScoringOptions,
                 warn: Sequence[NDArray[np.bool_]] | None = None,
                 cache: dict[tuple[str, int], Any] | None = None) -> None:
        self.cells, self.options = list(cells), options
        self._cache = cache if cache is not None else {}
        self._warn_of = (None if warn is None else
                         {id(c): w for c, w in zip(self.cells, warn, strict=True)})

    def _each(self, name: str, fn: Callable[[Cell], Any]) -> list[Any]:
        """``fn`` of every cell, from the cache where an earlier instance computed it."""
        out = []
        for c in self.cells:
            key = (name, id(c))
            if key not in self._cache:
                self._cache[key] = fn(c)
            out.append(self._cache[key])
        return out

    @cached_property
    def rte(self) -> FloatArray:
        """Per-frame RTE of every cell, concatenated (nan = not scored)."""
        return np.concatenate(self._each("rte", cell_frame_errors))

    @cached_property
    def true_ttc_s(self) -> FloatArray:
        """True TTC in seconds, aligned with :attr:`rte`."""
        return np.concatenate(self._each("true_s", lambda c: c.seconds(c[TTC_TRUE])))

    def rte_in_bin(self, lo: float, hi: float) -> FloatArray:
        """RTE on frames whose true TTC is in [lo, hi) s (the last bin includes hi)."""
        secs = self.true_ttc_s
        sel = (secs >= lo) & ((secs < hi) if hi < TTC_BINS_S[-1][1] else (secs <= hi))
        return np.where(sel, self.rte, np.nan)

    def collision_errors(self, lead_s: float) -> FloatArray:
        """|forecast - true| contact frame on frames at most ``lead_s`` before contact."""
        return np.concatenate(self._each(f"cf{lead_s:g}", lambda c: collision_errors(c, lead_s)))

    @cached_property
    def collision_abs_errors(self) -> FloatArray:
        """|forecast - true| contact frame where both exist."""
        def of(c: Cell) -> FloatArray:
            pred, true = c[COLLISION_FRAME_PRED], c[COLLISION_FRAME_TRUE]
            ok = np.isfinite(pred) & np.isfinite(true)
            return np.asarray(np.abs(pred[ok] - true[ok]), float)

        return np.concatenate(self._each("cf_abs", of))

    @cached_property
    def convergence(self) -> list[float]:
        """Convergence frames of each cell."""
        return self._each("conv", lambda c: convergence(c, self.options.convergence_rte))

    @cached_property
    def filter_convergence(self) -> list[float]:
        """The paper's convergence measure of each cell (see :func:`filter_convergence`)."""
        return self._each("fconv", filter_convergence)

    @cached_property
    def filter_settling(self) -> list[float]:
        """The initial transient of each cell (see :func:`filter_settling`)."""
        return self._each("fsettle", filter_settling)

    @cached_property
    def invalid(self) -> tuple[int, int]:
        """Invalid and scored approaching frames after the warm-up."""
        counts = self._each("invalid", lambda c: invalid_counts(c, self.options.warmup_frames))
        return sum(b for b, _ in counts), sum(t for _, t in counts)

    @cached_property
    def warnings(self) -> list[dict[str, float]]:
        """Warning outcome of each cell."""
        o = self.options
        def events(c: Cell) -> dict[str, float]:
            w = (ttc_warnings(c, o.warn_ttc_s) if self._warn_of is None
                 else self._warn_of[id(c)])
            return warning_events(c, w, o.warn_ttc_s, o.warn_min_lead_s)

        return self._each("warn", events)

    def warning_sum(self, key: str) -> float:
        """A warning outcome summed over the cells."""
        return float(sum(e[key] for e in self.warnings))

    @cached_property
    def intervals(self) -> list[IntervalScores]:
        """Interval scores of each cell."""
        return self._each("intervals", interval_scores)

    def interval_values(self, key: str, lo: float = 0.0, hi: float = math.inf) -> FloatArray:
        """One interval score of every frame whose true TTC is in [lo, hi) s, as floats."""
        parts = [np.asarray(getattr(i, key), float)[(i.true_s >= lo) & (i.true_s < hi)]
                 for i in self.intervals]
        return np.concatenate(parts) if parts else np.empty(0)

    @cached_property
    def standstill(self) -> list[float]:
        """Frames of contact forecasts during the worst standstill of each cell."""
        return self._each("standstill", stopped_contact_frames)

    @cached_property
    def size_errors(self) -> FloatArray:
        """|measured - true| / true apparent size on frames with a detection and a true size."""
        parts = []
        for c in self.cells:
            meas, true = c[SIZE_MEAS], c[SIZE_TRUE]
            ok = np.isfinite(meas) & np.isfinite(true) & (true > 0)
            parts.append(np.abs(meas[ok] - true[ok]) / true[ok])
        return np.concatenate(parts)

    @cached_property
    def size_errors_scaled(self) -> FloatArray:
        """Relative size errors after each cell's best constant factor.

        See :func:`scaled_size_errors`.
        """
        parts = self._each("size_errors_scaled", scaled_size_errors)
        return np.concatenate(parts) if parts else np.empty(0)

    @cached_property
    def expansion_errors(self) -> FloatArray:
        """Relative errors of the measured expansion (:mod:`~ttcbench._score.expansion`)."""
        parts = self._each("expansion_errors", expansion_errors)
        return np.concatenate(parts) if parts else np.empty(0)

    @cached_property
    def ious(self) -> FloatArray:
        """IoU of the detected box with the true box on frames with a true box (0: missed)."""
        parts = self._each("ious", box_ious)
        return np.concatenate(parts) if parts else np.empty(0)

    @cached_property
    def detection(self) -> tuple[int, int]:
        """Frames with a detection, of the frames whose true size is known (the obstacle shows)."""
        hit = shown = 0
        for c in self.cells:
            known = np.isfinite(c[SIZE_TRUE]) & (c[SIZE_TRUE] > 0)
            shown += int(known.sum())
            hit += int((known & (c[DETECTED] > 0)).sum())
        return hit, shown

    def cost(self, part: Literal["seg", "model"]) -> float:
        """Mean microseconds per frame over every timed frame of the cells."""
        pairs = [(c.costs.seg_frames, c.costs.seg_us_mean) if part == "seg"
                 else (c.costs.model_frames, c.costs.model_us_mean)
                 for c in self.cells if c.costs is not None]
        pairs = [(n, m) for n, m in pairs if n > 0 and math.isfinite(m)]
        total = sum(n for n, _ in pairs)
        return sum(n * m for n, m in pairs) / total if total else math.nan


def scaled_size_errors(cell: Cell) -> FloatArray:
    """|c S'_meas - S'_true| / S'_true with c the median of S'_true / S'_meas over the cell.

    A constant factor between measured and true size changes no TTC (tau = S / dS/dt); this
    error is what remains, the only size error of a segmenter whose size is relative
    (feature scale times the first box). Frames with a detection and a true size.
    """
    meas, true = cell[SIZE_MEAS], cell[SIZE_TRUE]
    ok = np.isfinite(meas) & np.isfinite(true) & (true > 0) & (meas > 0)
    if not ok.any():
        return np.empty(0)
    c = float(np.median(true[ok] / meas[ok]))
    return np.asarray(np.abs(c * meas[ok] - true[ok]) / true[ok], float)


def box_ious(cell: Cell) -> FloatArray:
    """Intersection over union of the detected and the true box, on frames with a true box.

    A frame without a detection counts 0 (the obstacle was there and not found).
    """
    tx, ty, tw, th = (cell[c] for c in (BOX_X_TRUE, BOX_Y_TRUE, BOX_W_TRUE, BOX_H_TRUE))
    known = np.isfinite(tx) & np.isfinite(tw) & (tw > 0) & (th > 0)
    dx, dy, dw, dh = (cell[c][known] for c in (BBOX_X, BBOX_Y, BBOX_W, BBOX_H))
    tx, ty, tw, th = tx[known], ty[known], tw[known], th[known]
    with np.errstate(invalid="ignore"):
        iw = np.clip(np.minimum(dx + dw, tx + tw) - np.maximum(dx, tx), 0, None)
        ih = np.clip(np.minimum(dy + dh, ty + th) - np.maximum(dy, ty), 0, None)
        inter = iw * ih
        iou = inter / (dw * dh + tw * th - inter)
    return np.asarray(np.where(np.isfinite(iou), iou, 0.0), float)

r"""Scores of the predictive intervals of one cell: coverage, width, interval score, calibration.

On approaching frames (true TTC finite and > 0) that carry an interval ``[ttc_lo, ttc_hi]``
at nominal level L (the model's declared ``interval_level``), with y the true TTC:

- **coverage**: the share of frames with lo <= y <= hi (a well-calibrated model: about L);
- **relative width**: (hi - lo) / y (inf when 'never' is within the interval);
- **interval score** (Winkler), relative: :math:`[(hi - lo) + \frac{2}{\alpha}(lo - y)^+ +
  \frac{2}{\alpha}(y - hi)^+] / y`, :math:`\alpha = 1 - L`: width plus a penalty for a miss,
  lower is better, minimised in expectation by the true quantiles;
- **calibration**: coverage at other levels, from each frame's interval read as a Gaussian
  belief on the expansion rate 1/TTC (:func:`ttcbench.intervals.rate_belief_arrays`, the
  reading the ``probabilistic`` policy relies on) rescaled to the level: a frame is covered at
  level L' when :math:`1/y \in \hat r \pm z_{L'}\sigma_r`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ttcbench._cell import INTERVAL_LEVEL, TTC_HI, TTC_LO, TTC_PRED, TTC_TRUE, Cell
from ttcbench.intervals import rate_belief_arrays, z_score

__all__ = ["CALIBRATION_LEVELS", "IntervalScores", "interval_scores"]

FloatArray = NDArray[np.float64]

#: the levels of the calibration plot and of ``calibration`` in :class:`IntervalScores`
CALIBRATION_LEVELS: tuple[float, ...] = (0.5, 0.68, 0.8, 0.9, 0.95, 0.99)


@dataclass(frozen=True)
class IntervalScores:
    """Per-frame interval scores of the approaching frames that have an interval."""

    true_s: FloatArray
    covered: NDArray[np.bool_]
    width: FloatArray
    score: FloatArray
    level: FloatArray
    calibration: NDArray[np.bool_]  # (frames, levels): covered at CALIBRATION_LEVELS
    approaching: int  # approaching frames, with or without an interval


def interval_scores(cell: Cell) -> IntervalScores:
    """The interval scores of one cell (see the module docstring)."""
    true = cell[TTC_TRUE]
    lo, hi, level, pred = cell[TTC_LO], cell[TTC_HI], cell[INTERVAL_LEVEL], cell[TTC_PRED]
    appr = np.isfinite(true) & (true > 0)
    sel = appr & ~np.isnan(lo) & ~np.isnan(hi) & np.isfinite(level)
    y, lo, hi, level, pred = true[sel], lo[sel], hi[sel], level[sel], pred[sel]
    alpha = 1.0 - level
    with np.errstate(invalid="ignore"):
        width = np.where(np.isfinite(hi), hi - lo, np.inf)
        miss = (2.0 / alpha) * (np.maximum(lo - y, 0.0) + np.where(
            np.isfinite(hi), np.maximum(y - hi, 0.0), 0.0))
    rate, std = rate_belief_arrays(pred, lo, hi, level)
    zs = np.array([z_score(v) for v in CALIBRATION_LEVELS])
    r_true = 1.0 / y
    with np.errstate(invalid="ignore"):
        calib = np.abs(r_true[:, None] - rate[:, None]) <= zs[None, :] * std[:, None]
    return IntervalScores(true_s=y / cell.meta.fps, covered=(lo <= y) & (y <= hi),
                          width=width / y, score=(width + miss) / y, level=level,
                          calibration=calib, approaching=int(appr.sum()))

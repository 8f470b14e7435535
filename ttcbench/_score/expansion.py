r"""How well a segmenter measures the obstacle's expansion: what a TTC is made of.

A time to contact depends on the measured size only through its change,
:math:`\tau = S' / \dot S'`; a constant bias of the size (a box drawn around the texture, not
the outline) changes nothing. What matters is the measured expansion over a short window of
:math:`w` frames, :math:`\Delta_m = \ln S'_k - \ln S'_{k-w}`, against the true one. Under a
constant closing speed over the window, :math:`S' \propto 1/Z` and :math:`Z_k = Z_{k-w}
(1 - w/\tau_{k-w})`, so the true expansion is

.. math:: \Delta_t = -\ln(1 - w / \tau_{k-w}),

from the ground truth's TTC alone (no true size or box needed: it scores relative segmenters
too). The window is half a second (``round(0.5 fps)`` frames, at least 1): long enough that
the expansion stands above the measurement noise at a few seconds' TTC, short enough that the
speed is nearly constant over it. The error of a frame is
:math:`|\Delta_m - \Delta_t| / \mathrm{median}|\Delta_t|` (relative to the cell's typical
expansion, so that far frames, which expand little, do not divide by almost zero); its median
over a cell is the share by which a TTC from the measurements alone would be off.
"""

from __future__ import annotations

import numpy as np

from ttcbench._cell import DETECTED, SIZE_MEAS, TTC_TRUE, Cell, FloatArray

__all__ = ["EXPANSION_WINDOW_S", "expansion_errors", "measured_share"]

#: the window of the measured expansion, s
EXPANSION_WINDOW_S = 0.5
#: fewer usable frames than this say nothing about a cell
_MIN_FRAMES = 5


def expansion_errors(cell: Cell) -> FloatArray:
    """The relative expansion error of each usable frame of ``cell`` (see the module)."""
    w = max(1, round(EXPANSION_WINDOW_S * cell.meta.fps))
    size, tau = cell[SIZE_MEAS], cell[TTC_TRUE]
    if len(size) <= w:
        return np.empty(0)
    with np.errstate(divide="ignore", invalid="ignore"):
        log_s = np.log(np.where(size > 0, size, np.nan))
        measured = log_s[w:] - log_s[:-w]
        t0 = tau[:-w]
        true = -np.log1p(-w / np.where(t0 > w, t0, np.nan))
    ok = np.isfinite(measured) & np.isfinite(true)
    if ok.sum() < _MIN_FRAMES:
        return np.empty(0)
    typical = float(np.median(np.abs(true[ok])))
    return np.asarray(np.abs(measured[ok] - true[ok]) / typical, float)


def measured_share(cell: Cell) -> float:
    """The share of the approaching frames (a true TTC) that the segmenter measured."""
    tau = cell[TTC_TRUE]
    approaching = np.isfinite(tau) & (tau > 0)
    if not approaching.any():
        return float("nan")
    return float(np.mean(cell[DETECTED][approaching] > 0))

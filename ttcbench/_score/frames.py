"""Scores of one cell's frames: relative TTC error, convergence, warnings, collision errors.

The building blocks of :mod:`ttcbench._score.metrics`, which aggregates them over the cells of
a table row. Definitions are in that module's docstring.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from ttcbench._cell import (
    COLLISION_FRAME_PRED,
    COLLISION_FRAME_TRUE,
    DETECTED,
    FRAME,
    SIZE,
    SIZE_MEAS,
    SIZE_TRUE,
    TTC_PRED,
    TTC_TRUE,
    Cell,
)

__all__ = [
    "cell_frame_errors",
    "collision_errors",
    "convergence",
    "filter_convergence",
    "filter_settling",
    "invalid_counts",
    "measurement_noise",
    "median_inf",
    "stat",
    "stopped_contact_frames",
    "ttc_warnings",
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


def ttc_warnings(cell: Cell, threshold_s: float) -> NDArray[np.bool_]:
    """The baseline warning rule: warn on frames whose predicted TTC is below ``threshold_s``.

    The rule of the ``threshold`` policy with its defaults, used when a run lists no policies.
    """
    pred = cell[TTC_PRED]
    return np.asarray(np.isfinite(pred) & (pred >= 0) & (pred / cell.meta.fps < threshold_s))


def warning_events(cell: Cell, warn: NDArray[np.bool_], threshold_s: float,
                   min_lead_s: float) -> dict[str, float]:
    """Warning outcome of one cell given its per-frame warnings ``warn``.

    Keys: ``required`` (a contact the sequence reaches at least ``min_lead_s`` before its
    end), ``missed`` (no warning by then), ``lead_s`` (true contact - first warning, s, when
    warned in time), ``time_error_s`` (|first warning - first frame whose true TTC is below
    ``threshold_s``|), ``false_alarms`` (warning onsets on a sequence without contact),
    ``onsets`` (warning onsets on any sequence) and ``minutes`` (of sequences without contact).
    """
    fps, frames = cell.meta.fps, cell[FRAME]
    warn = np.asarray(warn, bool)
    onsets = np.flatnonzero(warn & ~np.concatenate([[False], warn[:-1]]))
    contact = cell[COLLISION_FRAME_TRUE]
    out = {"required": 0.0, "missed": 0.0, "lead_s": math.nan, "time_error_s": math.nan,
           "false_alarms": 0.0, "onsets": float(onsets.size), "minutes": 0.0}
    if not np.isfinite(contact).any():
        out["false_alarms"] = float(onsets.size)
        out["minutes"] = len(warn) / fps / 60.0
        return out
    c = float(contact[np.isfinite(contact)][0])
    deadline = c - min_lead_s * fps
    warned = np.flatnonzero(warn)
    in_time = bool(warned.size and frames[warned[0]] <= deadline)
    if deadline <= frames[-1]:
        out["required"] = 1.0
        out["missed"] = float(not in_time)
    if in_time:
        out["lead_s"] = (c - float(frames[warned[0]])) / fps
    true = cell[TTC_TRUE]
    true_warn = np.flatnonzero(np.isfinite(true) & (true / fps < threshold_s))
    if true_warn.size and warned.size:
        out["time_error_s"] = abs(float(frames[warned[0]] - frames[true_warn[0]])) / fps
    return out


def stopped_contact_frames(cell: Cell) -> float:
    """Most frames of one standstill during which the model still forecast a contact.

    A standstill is a run of frames, after an approaching one, whose true TTC is not a
    positive number (the closing speed dropped to zero or reversed) on a sequence without
    contact from then on; a frame counts when the model's forecast contact falls within the
    horizon. nan when the sequence has no standstill.
    """
    true, pred = cell[TTC_TRUE], cell[COLLISION_FRAME_PRED]
    contact = cell[COLLISION_FRAME_TRUE]
    approaching = np.isfinite(true) & (true > 0)
    contact_ahead = np.flip(np.cumsum(np.flip(np.isfinite(contact)))) > 0
    worst, run, seen, inside = math.nan, 0, False, False
    for k in range(len(true)):
        if approaching[k]:
            if inside:
                worst = max(0.0 if math.isnan(worst) else worst, float(run))
            seen, inside, run = True, False, 0
        elif seen and not contact_ahead[k]:
            inside = True
            run += int(np.isfinite(pred[k]))
    if inside:
        worst = max(0.0 if math.isnan(worst) else worst, float(run))
    return worst


#: stands in for an infinite value in a percentile (inf - inf would make it nan)
_HUGE = 1e300


def stat(values: FloatArray, q: float) -> float:
    """The ``q`` percentile of the values that are not nan; inf stays inf (never, no bound)."""
    values = values[~np.isnan(values)]
    if not values.size:
        return math.nan
    if not np.isinf(values).any():
        return float(np.percentile(values, q))
    out = float(np.percentile(np.clip(values, -_HUGE, _HUGE), q))
    return math.copysign(math.inf, out) if abs(out) >= _HUGE else out


def median_inf(values: Sequence[float]) -> float:
    """Median that treats inf as a value (never converged), ignoring nan."""
    v = sorted(x for x in values if not math.isnan(x))
    if not v:
        return math.nan
    mid = len(v) // 2
    return v[mid] if len(v) % 2 else (v[mid - 1] + v[mid]) / 2


def _mad_sigma(x: FloatArray) -> float:
    return float(1.4826 * np.median(np.abs(x - np.median(x))))


def measurement_noise(cell: Cell) -> float:
    """Relative std of the measured size (robust: 1.4826 x MAD).

    Against the true size where it is known; else from the measured series' second
    differences, which remove a smooth approach (var(d2) = 6 var(noise)). nan with fewer than
    five usable frames.
    """
    meas, true = cell[SIZE_MEAS], cell[SIZE_TRUE]
    ok = np.isfinite(meas) & np.isfinite(true) & (true > 0)
    if ok.sum() >= 5:
        return _mad_sigma((meas[ok] - true[ok]) / true[ok])
    m = meas[np.isfinite(meas)]
    if m.size < 7:
        return math.nan
    return _mad_sigma(np.diff(m, 2) / m[1:-1]) / math.sqrt(6.0)


#: frames of the running median the filtered size is compared with
_SMOOTH = 5


def _running_median(x: FloatArray, width: int) -> FloatArray:
    """Centred running median over the finite values (nan where the frame itself is nan).

    The window shrinks symmetrically at the ends, so that a growing series is not biased
    toward its past there.
    """
    out = np.full(x.size, np.nan)
    half = width // 2
    if x.size > 2 * half:  # the interior at once: nan-aware medians of full windows
        windows = np.lib.stride_tricks.sliding_window_view(x, 2 * half + 1)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # an all-nan window: nan
            out[half: x.size - half] = np.nanmedian(windows, axis=1)
    edges = [i for i in (*range(min(half, x.size)), *range(max(x.size - half, half), x.size))]
    for i in edges:  # the shrinking windows at the ends
        h = min(half, i, x.size - 1 - i)
        window = x[i - h: i + h + 1]
        out[i] = np.median(window[np.isfinite(window)]) if np.isfinite(window).any() else np.nan
    out[~np.isfinite(x)] = np.nan
    return out


def _filter_within(cell: Cell, k_sigma: float, truth: bool
                   ) -> tuple[NDArray[np.int64], NDArray[np.bool_], int] | None:
    """Frames with a filtered size, and whether each is within tolerance.

    Within ``k_sigma + 1`` noise stds of the measured size (a centred running median of
    five frames, and the measurement's own noise added: a single noisy frame must not undo
    convergence) and, with ``truth``, within ``k_sigma`` stds of the true size where known.
    From the first detection on (returned too); None when not defined.
    """
    sigma = measurement_noise(cell)
    filt, true, meas = cell[SIZE], cell[SIZE_TRUE], cell[SIZE_MEAS]
    first = _first_detection(cell)
    if first is None or not (math.isfinite(sigma) and sigma > 0) or not np.isfinite(filt).any():
        return None
    frames = np.flatnonzero(np.isfinite(filt) & np.isfinite(meas))
    frames = frames[frames >= first]
    if frames.size == 0:
        return None
    f, t = filt[frames], true[frames]
    m = _running_median(meas, _SMOOTH)[frames]
    ok = np.abs(f - m) <= (k_sigma + 1.0) * sigma * np.abs(m)
    if truth:
        known = np.isfinite(t) & (t > 0)
        ok &= ~known | (np.abs(f - t) <= k_sigma * sigma * np.abs(np.where(known, t, 0.0)))
    return frames, ok, first


def filter_settling(cell: Cell, k_sigma: float = 2.0, hold: int = 10) -> float:
    """The initial transient: frames until the filtered size holds near the truth.

    Frames from the first detection until the filtered size is within ``k_sigma + 1``
    measurement-noise stds of the measured size for ``hold`` frames in a row: the paper's
    "the filtered theta reaches the measurements" of its Figs. 8d and 9d (the first 30
    frames). inf if it never holds.
    """
    found = _filter_within(cell, k_sigma, truth=False)
    if found is None:
        return math.nan
    frames, ok, first = found
    run = 0
    for i, good in enumerate(ok):
        run = run + 1 if good else 0
        if run >= hold:
            return float(int(frames[i - hold + 1]) - first)
    return math.inf


def filter_convergence(cell: Cell, k_sigma: float = 2.0) -> float:
    """The paper's convergence measure: frames until the filtered size stays near the truth.

    Frames from the first detection until the model's filtered size S' stays, for every
    later frame, within ``k_sigma + 1`` measurement-noise stds (:func:`measurement_noise`)
    of the measured size and, where the true size is known, within ``k_sigma`` stds of it:
    close to the measurements and to the truth. Relative
    errors of S' and of the angle theta = 2 atan(S'/2f) agree to first order, so this is the
    paper's "filtered theta reaches the measurements" (Figs. 8d, 9d) without the focal length.
    inf if it never settles, nan for a model without a filtered size or too few frames.
    """
    found = _filter_within(cell, k_sigma, truth=True)
    if found is None:
        return math.nan
    frames, ok, first = found
    bad = frames[~ok]
    if bad.size == 0:
        return float(int(frames[0]) - first)
    if int(bad[-1]) == int(frames[-1]):
        return math.inf
    return float(int(bad[-1]) + 1 - first)

"""Scores of TTC forecasts against ground truth.

Every metric works on the per-frame prediction columns of one cell (a sequence x segmenter x
model), the same columns that ``predictions.csv`` holds, so leaderboards can be rebuilt from
that file alone. Definitions (TTC in frames, "approaching" = the true TTC is finite and > 0):

- RTE (relative TTC error) = |ttc_pred - ttc_true| / ttc_true on approaching frames; a
  missing or invalid prediction (nan, inf, negative) on such a frame counts as 1.0.
- Collision-frame error = |collision_frame_pred - collision_frame_true| in frames, on frames
  where both exist.
- Convergence = frames from the first detection until the RTE stays below the threshold for
  every later approaching frame; a sequence that never settles counts as not converged.
- Invalid rate = share of approaching frames, after ``warmup`` frames from the first detection,
  whose TTC is nan, inf or negative.
- Cost = mean microseconds per frame of segmentation plus model update.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["LEADERBOARD_METRICS", "Metric", "aggregate", "cell_frame_errors", "convergence",
           "rank"]

Columns = Mapping[str, NDArray[np.float64]]


@dataclass(frozen=True)
class Metric:
    """A leaderboard column: its unit, how it aggregates and which way is better."""

    name: str
    unit: str
    aggregation: str
    higher_is_better: bool = False
    description: str = ""


LEADERBOARD_METRICS: tuple[Metric, ...] = (
    Metric("rte_median", "ratio", "median over approaching frames of all sequences",
           description="relative TTC error, missing prediction = 1.0"),
    Metric("rte_p90", "ratio", "90th percentile over approaching frames"),
    Metric("collision_frame_mae", "frames", "mean over frames with a true and a forecast contact",
           description="|collision_frame_pred - collision_frame_true|"),
    Metric("convergence_frames", "frames", "median over sequences (never converged = inf)",
           description="frames from first detection until RTE stays below the threshold"),
    Metric("invalid_rate", "ratio", "share of approaching frames after warm-up"),
    Metric("us_per_frame", "us", "mean over frames", description="segmentation + model"),
)


def _invalid(ttc: NDArray[np.float64]) -> NDArray[np.bool_]:
    return ~np.isfinite(ttc) | (ttc < 0)


def _approaching(cols: Columns) -> NDArray[np.bool_]:
    true = cols["ttc_frames_true"]
    return np.isfinite(true) & (true > 0)


def cell_frame_errors(cols: Columns) -> NDArray[np.float64]:
    """Per-frame RTE on approaching frames (nan elsewhere; invalid prediction = 1.0)."""
    pred, true = cols["ttc_frames_pred"], cols["ttc_frames_true"]
    appr = _approaching(cols)
    with np.errstate(invalid="ignore", divide="ignore"):
        rte = np.abs(pred - true) / true
    rte = np.where(_invalid(pred), 1.0, rte)
    return np.where(appr, rte, np.nan)


def _first_detection(cols: Columns) -> int | None:
    det = np.flatnonzero(cols["detected"] > 0)
    return int(det[0]) if det.size else None


def convergence(cols: Columns, threshold: float) -> float:
    """Frames from the first detection until RTE < ``threshold`` for good; inf if never."""
    rte = cell_frame_errors(cols)
    first = _first_detection(cols)
    appr = np.flatnonzero(np.isfinite(rte))
    if first is None or appr.size == 0:
        return math.inf
    bad = appr[rte[appr] >= threshold]
    if bad.size == 0:
        return float(max(int(appr[0]) - first, 0))
    last_bad = int(bad[-1])
    if last_bad == int(appr[-1]):
        return math.inf
    return float(last_bad + 1 - first)


def _invalid_rate(cols: Columns, warmup: int) -> tuple[int, int]:
    first = _first_detection(cols)
    if first is None:
        n = int(_approaching(cols).sum())
        return n, n
    frames = cols["frame"]
    mask = _approaching(cols) & (frames >= frames[first] + warmup)
    return int((_invalid(cols["ttc_frames_pred"]) & mask).sum()), int(mask.sum())


def _nan_stat(values: NDArray[np.float64], q: float) -> float:
    values = values[~np.isnan(values)]
    return float(np.percentile(values, q)) if values.size else math.nan


def aggregate(cells: Sequence[Columns], *, convergence_rte: float = 0.1,
              warmup_frames: int = 10) -> dict[str, float]:
    """Leaderboard metrics of one segmenter x model over the cells of all its sequences."""
    rte = np.concatenate([cell_frame_errors(c) for c in cells]) if cells else np.empty(0)
    cf_err = []
    for c in cells:
        pred, true = c["collision_frame_pred"], c["collision_frame_true"]
        both = np.isfinite(pred) & np.isfinite(true)
        cf_err.append(np.abs(pred[both] - true[both]))
    cf = np.concatenate(cf_err) if cf_err else np.empty(0)
    conv = [convergence(c, convergence_rte) for c in cells]
    bad, total = map(sum, zip(*(_invalid_rate(c, warmup_frames) for c in cells), strict=True))
    cost = np.concatenate([c["seg_us"] + c["model_us"] for c in cells])
    return {
        "rte_median": _nan_stat(rte, 50),
        "rte_p90": _nan_stat(rte, 90),
        "collision_frame_mae": float(cf.mean()) if cf.size else math.nan,
        "convergence_frames": float(np.median(conv)) if conv else math.nan,
        "unconverged": float(sum(math.isinf(x) for x in conv)),
        "invalid_rate": bad / total if total else math.nan,
        "us_per_frame": float(np.nanmean(cost)) if cost.size else math.nan,
        "seg_us_per_frame": float(np.nanmean(np.concatenate([c["seg_us"] for c in cells]))),
        "model_us_per_frame": float(np.nanmean(np.concatenate([c["model_us"] for c in cells]))),
        "frames_scored": float(np.isfinite(rte).sum()),
    }


def rank(rows: list[dict[str, float | str]], by: str, tie: str = "rte_p90",
         higher_is_better: bool = False) -> list[dict[str, float | str]]:
    """Sort leaderboard rows by ``by`` (nan and inf last), ties broken by ``tie``; set 'rank'."""
    def key(row: dict[str, float | str]) -> tuple[float, float]:
        out = []
        for col, hib in ((by, higher_is_better), (tie, False)):
            v = float(row.get(col, math.nan))
            v = -v if hib else v
            out.append(math.inf if math.isnan(v) else v)
        return out[0], out[1]

    ordered = sorted(rows, key=key)
    for i, row in enumerate(ordered, start=1):
        row["rank"] = float(i)
    return ordered

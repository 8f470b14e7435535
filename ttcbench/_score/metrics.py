"""Scores of TTC forecasts against ground truth, for a robot that must stop in time.

Every metric works on the per-frame prediction columns of one cell (a sequence x segmenter x
model), the columns that ``predictions.csv`` holds, so leaderboards can be rebuilt from that
file. TTC is in frames in the columns and in seconds (frames / fps) where a name says ``_s``.
"Approaching" frames are those whose true TTC is finite and > 0. Definitions:

- **RTE** (relative TTC error) = |ttc_pred - ttc_true| / ttc_true on approaching frames; a
  missing or invalid prediction (nan, inf, negative) on such a frame counts as 1.0. Reported
  as median and p90 over all frames and per true-TTC bin in seconds: [0, 1), [1, 3), [3, 6),
  [6, 20].
- **Collision-frame error** = |collision_frame_pred - collision_frame_true| (frames) on frames
  whose true contact is at most 1, 2 or 4 s ahead; a frame without a forecast contact counts
  as wrong by the whole remaining time.
- **Convergence** = frames from the first detection until the RTE stays below the threshold
  (default 10 %) on every later approaching frame; never settling counts as not converged.
- **Invalid rate** = share of approaching frames, from ``warmup`` frames after the first
  detection, whose TTC is nan, inf or negative.
- **Collision warning**: the robot warns on frames whose predicted TTC is below ``warn_ttc_s``
  (default 2 s). On a sequence with a contact, a warning is required when the sequence reaches
  ``warn_min_lead_s`` (1 s) before the contact, and missed if none came by then; the warning
  time error is |first warning - first frame the true TTC is below the threshold| in seconds.
  On a sequence without contact, every onset of a warning is a false alarm (per minute).
  With ``warn_on: contact`` the warning uses the time to the forecast contact instead of the
  TTC, so that a model that expects the robot to stop short does not warn.
- **Cost** = mean microseconds per frame of segmentation and of the model update.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["LEADERBOARD_METRICS", "METRIC_NAMES", "Metric", "aggregate", "cell_frame_errors",
           "convergence", "rank", "tie_breaker", "warning_events"]

Columns = Mapping[str, NDArray[np.float64]]

#: true-TTC bins in seconds and collision lead times in seconds
TTC_BINS_S: tuple[tuple[float, float], ...] = ((0, 1), (1, 3), (3, 6), (6, 20))
LEADS_S: tuple[float, ...] = (1.0, 2.0, 4.0)


@dataclass(frozen=True)
class Metric:
    """A leaderboard column: its unit, how it aggregates and which way is better."""

    name: str
    unit: str
    aggregation: str
    higher_is_better: bool = False


def _bin_name(lo: float, hi: float) -> str:
    return f"{lo:g}_{hi:g}s"


LEADERBOARD_METRICS: tuple[Metric, ...] = (
    Metric("rte_median", "ratio", "median over approaching frames of all sequences"),
    Metric("rte_p90", "ratio", "90th percentile over approaching frames"),
    *(Metric(f"rte_{q}_{_bin_name(lo, hi)}", "ratio", f"{q} over frames with true TTC in "
             f"[{lo:g}, {hi:g}) s") for lo, hi in TTC_BINS_S for q in ("median", "p90")),
    *(Metric(f"cf_err_{q}_{lead:g}s", "frames", f"{q} over frames at most {lead:g} s before "
             "the true contact") for lead in LEADS_S for q in ("median", "p90")),
    Metric("collision_frame_mae", "frames", "mean over frames with a true and forecast contact"),
    Metric("convergence_frames", "frames", "median over sequences (never = inf)"),
    Metric("unconverged", "sequences", "count"),
    Metric("invalid_rate", "ratio", "share of approaching frames after warm-up"),
    Metric("warn_time_error_s", "s", "median over sequences with a contact and a warning"),
    Metric("missed_warnings", "sequences", "count of required warnings not given in time"),
    Metric("warnings_required", "sequences", "count", higher_is_better=True),
    Metric("false_alarms", "onsets", "warning onsets on sequences without contact"),
    Metric("false_alarms_per_min", "1/min", "warning onsets per minute without contact"),
    Metric("seg_us_per_frame", "us", "mean over frames"),
    Metric("model_us_per_frame", "us", "mean over frames"),
    Metric("us_per_frame", "us", "mean over frames: segmentation + model"),
    Metric("frames_scored", "frames", "approaching frames", higher_is_better=True),
)
METRIC_NAMES: tuple[str, ...] = tuple(m.name for m in LEADERBOARD_METRICS)


def _invalid(ttc: NDArray[np.float64]) -> NDArray[np.bool_]:
    return ~np.isfinite(ttc) | (ttc < 0)


def _approaching(cols: Columns) -> NDArray[np.bool_]:
    true = cols["ttc_frames_true"]
    return np.isfinite(true) & (true > 0)


def _fps(cols: Columns) -> float:
    fps = cols.get("fps")
    return float(fps[0]) if fps is not None and len(fps) else math.nan


def cell_frame_errors(cols: Columns) -> NDArray[np.float64]:
    """Per-frame RTE on approaching frames (nan elsewhere; invalid prediction = 1.0)."""
    pred, true = cols["ttc_frames_pred"], cols["ttc_frames_true"]
    with np.errstate(invalid="ignore", divide="ignore"):
        rte = np.abs(pred - true) / true
    rte = np.where(_invalid(pred), 1.0, rte)
    return np.where(_approaching(cols), rte, np.nan)


def _first_detection(cols: Columns) -> int | None:
    det = np.flatnonzero(cols["detected"] > 0)
    return int(det[0]) if det.size else None


def convergence(cols: Columns, threshold: float) -> float:
    """Frames from the first detection until RTE < ``threshold`` for good.

    inf if it never settles (or nothing is detected), nan without approaching frames.
    """
    rte = cell_frame_errors(cols)
    first = _first_detection(cols)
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


def _invalid_counts(cols: Columns, warmup: int) -> tuple[int, int]:
    first = _first_detection(cols)
    if first is None:
        n = int(_approaching(cols).sum())
        return n, n
    mask = _approaching(cols) & (cols["frame"] >= cols["frame"][first] + warmup)
    return int((_invalid(cols["ttc_frames_pred"]) & mask).sum()), int(mask.sum())


def _collision_errors(cols: Columns, lead_s: float) -> NDArray[np.float64]:
    true, pred, frame = cols["collision_frame_true"], cols["collision_frame_pred"], cols["frame"]
    ahead = (true - frame) / _fps(cols)
    mask = np.isfinite(true) & (ahead >= 0) & (ahead <= lead_s)
    err = np.where(np.isfinite(pred), np.abs(pred - true), true - frame)
    return np.asarray(err[mask], float)


def warning_events(cols: Columns, threshold_s: float, min_lead_s: float,
                   warn_on: str = "ttc") -> dict[str, float]:
    """Warning outcome of one cell: required, missed, time error (s), false alarms, minutes.

    ``warn_on="ttc"`` warns on the predicted TTC (the tau margin); ``"contact"`` on the time
    until the model's forecast contact (collision_frame_pred - frame), which a model of the
    robot's acceleration can keep high while the robot brakes to a stop.
    """
    fps = _fps(cols)
    if warn_on == "contact":
        pred = cols["collision_frame_pred"] - cols["frame"]
    else:
        pred = cols["ttc_frames_pred"]
    warn = np.isfinite(pred) & (pred >= 0) & (pred / fps < threshold_s)
    contact = cols["collision_frame_true"]
    has_contact = bool(np.isfinite(contact).any())
    out = {"required": 0.0, "missed": 0.0, "time_error_s": math.nan, "false_alarms": 0.0,
           "minutes": 0.0}
    if not has_contact:
        onsets = np.flatnonzero(warn & ~np.concatenate([[False], warn[:-1]]))
        out["false_alarms"] = float(onsets.size)
        out["minutes"] = len(pred) / fps / 60.0
        return out
    c = float(contact[np.isfinite(contact)][0])
    deadline = c - min_lead_s * fps
    frames = cols["frame"]
    warned = np.flatnonzero(warn)
    if deadline <= frames[-1]:
        out["required"] = 1.0
        out["missed"] = float(not (warned.size and frames[warned[0]] <= deadline))
    true = cols["ttc_frames_true"]
    true_warn = np.flatnonzero(np.isfinite(true) & (true / fps < threshold_s))
    if true_warn.size and warned.size:
        out["time_error_s"] = abs(float(frames[warned[0]] - frames[true_warn[0]])) / fps
    return out


def _stat(values: NDArray[np.float64], q: float) -> float:
    values = values[~np.isnan(values)]
    return float(np.percentile(values, q)) if values.size else math.nan


def _median_inf(values: Sequence[float]) -> float:
    """Median that treats inf as a value (never converged), ignoring nan."""
    v = sorted(x for x in values if not math.isnan(x))
    if not v:
        return math.nan
    mid = len(v) // 2
    return v[mid] if len(v) % 2 else (v[mid - 1] + v[mid]) / 2


def _mean_cost(cells: Sequence[Columns], key: str) -> float:
    parts = [c[key] for c in cells if key in c]
    vals = np.concatenate(parts) if parts else np.empty(0)
    vals = vals[np.isfinite(vals)]
    return float(vals.mean()) if vals.size else math.nan


def _rte_metrics(cells: Sequence[Columns]) -> dict[str, float]:
    rte = np.concatenate([cell_frame_errors(c) for c in cells])
    secs = np.concatenate([c["ttc_frames_true"] / _fps(c) for c in cells])
    out = {"rte_median": _stat(rte, 50), "rte_p90": _stat(rte, 90),
           "frames_scored": float(np.isfinite(rte).sum())}
    for lo, hi in TTC_BINS_S:
        in_bin = np.where((secs >= lo) & (secs < hi) if hi < 20 else (secs >= lo) & (secs <= hi),
                          rte, np.nan)
        out[f"rte_median_{_bin_name(lo, hi)}"] = _stat(in_bin, 50)
        out[f"rte_p90_{_bin_name(lo, hi)}"] = _stat(in_bin, 90)
    return out


def _collision_metrics(cells: Sequence[Columns]) -> dict[str, float]:
    out: dict[str, float] = {}
    for lead in LEADS_S:
        err = np.concatenate([_collision_errors(c, lead) for c in cells])
        out[f"cf_err_median_{lead:g}s"] = _stat(err, 50)
        out[f"cf_err_p90_{lead:g}s"] = _stat(err, 90)
    both = []
    for c in cells:
        pred, true = c["collision_frame_pred"], c["collision_frame_true"]
        ok = np.isfinite(pred) & np.isfinite(true)
        both.append(np.abs(pred[ok] - true[ok]))
    mae = np.concatenate(both)
    out["collision_frame_mae"] = float(mae.mean()) if mae.size else math.nan
    return out


def _warning_metrics(cells: Sequence[Columns], threshold_s: float, min_lead_s: float,
                     warn_on: str) -> dict[str, float]:
    events = [warning_events(c, threshold_s, min_lead_s, warn_on) for c in cells]
    errors = np.array([e["time_error_s"] for e in events])
    minutes = sum(e["minutes"] for e in events)
    return {
        "warn_time_error_s": _stat(errors, 50),
        "missed_warnings": sum(e["missed"] for e in events),
        "warnings_required": sum(e["required"] for e in events),
        "false_alarms": sum(e["false_alarms"] for e in events),
        "false_alarms_per_min": (sum(e["false_alarms"] for e in events) / minutes
                                 if minutes > 0 else math.nan),
    }


def aggregate(cells: Sequence[Columns], *, convergence_rte: float = 0.1,
              warmup_frames: int = 10, warn_ttc_s: float = 2.0,
              warn_min_lead_s: float = 1.0, warn_on: str = "ttc") -> dict[str, float]:
    """Every leaderboard metric of one segmenter x model over its cells (one per sequence)."""
    if not cells:
        return {name: math.nan for name in METRIC_NAMES}
    conv = [convergence(c, convergence_rte) for c in cells]
    bad, total = (sum(x) for x in zip(*(_invalid_counts(c, warmup_frames) for c in cells),
                                      strict=True))
    seg, model = _mean_cost(cells, "seg_us"), _mean_cost(cells, "model_us")
    return {
        **_rte_metrics(cells), **_collision_metrics(cells),
        **_warning_metrics(cells, warn_ttc_s, warn_min_lead_s, warn_on),
        "convergence_frames": _median_inf(conv),
        "unconverged": float(sum(math.isinf(x) for x in conv)),
        "invalid_rate": bad / total if total else math.nan,
        "seg_us_per_frame": seg, "model_us_per_frame": model,
        "us_per_frame": seg + model,
    }


def tie_breaker(metric: str) -> str:
    """The p90 counterpart of a median metric, else the overall RTE p90."""
    if "_median" in metric and metric.replace("_median", "_p90") in METRIC_NAMES:
        return metric.replace("_median", "_p90")
    return "rte_p90"


def rank(rows: list[dict[str, float | str]], by: str, tie: str | None = None,
         higher_is_better: bool = False) -> list[dict[str, float | str]]:
    """Sort rows by ``by`` (nan last), ties broken by ``tie`` (lower first); set 'rank'."""
    tie = tie or tie_breaker(by)

    def key(row: dict[str, float | str]) -> tuple[float, float]:
        v = float(row.get(by, math.nan))
        v = -v if higher_is_better else v
        t = float(row.get(tie, math.nan))
        return (math.inf if math.isnan(v) else v, math.inf if math.isnan(t) else t)

    ordered = sorted(rows, key=key)
    for i, row in enumerate(ordered, start=1):
        row["rank"] = float(i)
    return ordered

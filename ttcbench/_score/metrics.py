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
- **Collision warning**: a warning policy (:class:`~ttcbench.Policy`) decides per frame; the
  leaderboard's warning columns are those of the run's first policy, and without policies
  the baseline rule: warn on frames whose predicted TTC is below ``warn_ttc_s`` (2 s). On a
  sequence with a contact, a warning is required when the sequence reaches
  ``warn_min_lead_s`` (1 s) before the contact, and missed if none came by then; the lead
  time is true contact - first warning (s); the warning time error is |first warning - first
  frame the true TTC is below ``warn_ttc_s``| in seconds. On a sequence without contact,
  every onset of a warning is a false alarm (per minute).
- **Intervals** (:mod:`ttcbench._score.coverage`): coverage of the true TTC by the
  predictive interval (overall and per true-TTC bin) against the declared level, median
  relative width, median relative interval (Winkler) score.
- **Standstill**: the most frames of one standstill (true closing speed zero or reversed,
  no contact after) during which the model still forecast a contact within the horizon.
- **Cost** = mean microseconds per frame of segmentation and of the model update.

Each :class:`Metric` declares its computation, unit, direction and whether it is a count; the
computation reads a :class:`Scores` (the cells of one table row, with the intermediate arrays
that several metrics share computed once). A new metric is one entry of :data:`METRICS`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, field_validator

from ttcbench._api.params import Params
from ttcbench._api.suggest import did_you_mean
from ttcbench._cell import (
    DETECTED,
    TTC_PRED,
    Cell,
)
from ttcbench._score.frames import (
    cell_frame_errors,
    convergence,
    median_inf,
    stat,
    ttc_warnings,
    warning_events,
)
from ttcbench._score.scores import TTC_BINS_S, Scores

__all__ = ["DEFAULT_RANK", "FALLBACK_CHAIN", "FALLBACK_RANK", "LEADS_S", "METRICS",
           "METRIC_NAMES", "TTC_BINS_S", "Metric", "MetricsOptions", "Place", "Scores",
           "aggregate", "cell_frame_errors",
           "convergence", "inf_text", "metric", "metric_names", "shown_in", "ttc_warnings",
           "warning_events"]

FloatArray = NDArray[np.float64]

#: collision lead times in seconds
LEADS_S: tuple[float, ...] = (1.0, 2.0, 4.0)


#: where a metric can be shown (see :class:`Metric`)
Place = Literal["board", "intervals", "warnings", "segmenters", "terminal", "unscored"]
#: the metric a leaderboard is ranked by unless ``metrics.rank_by`` says otherwise
DEFAULT_RANK = "rte_median_1_3s"
#: what ranks when the configured ranking metric says nothing (empty or equal for every row):
#: the first of these, after it, that says something
FALLBACK_CHAIN: tuple[str, ...] = ("rte_median_1_3s", "rte_median_range", "rte_median")
#: the last resort: the median over all frames (when it says nothing, nothing was scored)
FALLBACK_RANK = FALLBACK_CHAIN[-1]


class MetricsOptions(Params):
    """How forecasts are scored and ranked."""

    horizon_frames: int = Field(300, ge=1, le=100_000,
                                description="longest forecast searched for a contact")
    convergence_rte: float = Field(0.10, gt=0, lt=1, description="RTE that counts as converged")
    warmup_frames: int = Field(10, ge=0, description="frames ignored by the invalid-output rate")
    warn_ttc_s: float = Field(2.0, gt=0, description="warn when the predicted TTC is below")
    warn_min_lead_s: float = Field(1.0, ge=0, description="a warning must come this early")
    rank_by: str = Field(DEFAULT_RANK, description="leaderboard metric to rank by")
    rte_range_s: tuple[float, float] = Field(
        (2.0, 14.0), description="true-TTC range of rte_median_range, s: the horizon a "
        "vehicle plans over, without the frames where a near stop drives the TTC to infinity")
    bootstrap_resamples: int = Field(1000, ge=0, le=100_000, description="bootstrap resamples "
                                     "of the sequences for confidence intervals (0: none)")
    bootstrap_seed: int = Field(0, ge=0, description="seed of the bootstrap (tables are "
                                "reproducible)")
    ci_level: float = Field(0.95, gt=0.5, lt=1, description="confidence of the intervals and "
                            "of 'significantly better' in the rank ranges")

    @field_validator("rank_by")
    @classmethod
    def _known_metric(cls, name: str) -> str:
        names = metric_names()
        if name not in names:
            raise ValueError(f"unknown metric '{name}'{did_you_mean(name, names)}; "
                             f"expected one of: {', '.join(names)}")
        return name

    @field_validator("rte_range_s")
    @classmethod
    def _ordered(cls, lim: tuple[float, float]) -> tuple[float, float]:
        if not 0 <= lim[0] < lim[1]:
            raise ValueError(f"'rte_range_s' must be [low, high] with 0 <= low < high "
                             f"(got {list(lim)})")
        return lim


def _bin_name(lo: float, hi: float) -> str:
    return f"{lo:g}_{hi:g}s"


@dataclass(frozen=True)
class Metric:
    """A score of a table row: its computation, unit, meaning and direction.

    Parameters
    ----------
    name : str
        Column name in the leaderboard and per-sequence tables.
    unit : str
        ``ratio``, ``frames``, ``s``, ``us``, ``1/min``, or what a count counts.
    description : str
        How it aggregates, for the README and the table legends.
    compute : callable
        The value from a :class:`Scores`; nan when not applicable.
    higher_is_better : bool
        Direction for ranking.
    count : bool
        A count (summed over sequences, shown as an integer).
    shown : mapping of place to int
        Where the metric is shown, and its position there (lower first): ``board`` (the
        columns of ``leaderboard.md`` and of ``report.html``'s full board beside the ranking
        metric), ``terminal`` (the few beside it in the terminal summary and the compact
        board of ``report.html``), ``intervals`` (a bootstrap interval in ``leaderboard.csv``
        and ``compare``), ``warnings`` (the warning tables of each policy), ``segmenters``
        (``segmenters.csv``, a segmenter's measurement on its own). Every metric is a column of
        ``leaderboard.csv`` and ``per_sequence.csv`` in any case.
    inf_text : str
        How an infinite value reads in the Markdown tables (``never`` for a convergence).
    label : str
        A short header for people (``RTE 1-3 s``) where space is scarce (the terminal,
        ``report.html``); the name otherwise.
    """

    name: str
    unit: str
    description: str
    compute: Callable[[Scores], float]
    higher_is_better: bool = False
    count: bool = False
    shown: Mapping[Place, int] = field(default_factory=dict)
    inf_text: str = "inf"
    label: str = ""


def _rte_bin_metrics() -> list[Metric]:
    def of(lo: float, hi: float, pct: float) -> Callable[[Scores], float]:
        return lambda s: stat(s.rte_in_bin(lo, hi), pct)

    # the 1-3 s median: the time a robot has to brake, the default ranking
    return [Metric(f"rte_{q}_{_bin_name(lo, hi)}", "ratio",
                   f"{q} over frames with true TTC in [{lo:g}, {hi:g}) s", of(lo, hi, pct),
                   shown={"board": 1, "intervals": 3} if (lo, hi, q) == (1, 3, "median") else {},
                   label=f"RTE {'' if q == 'median' else q + ' '}{lo:g}-{hi:g} s")
            for lo, hi in TTC_BINS_S for q, pct in (("median", 50), ("p90", 90))]


def _coverage_metrics() -> list[Metric]:
    def of(lo: float, hi: float) -> Callable[[Scores], float]:
        return lambda s: _mean(s.interval_values("covered", lo, hi))

    return [Metric(f"coverage_{_bin_name(lo, hi)}", "ratio", f"interval coverage on frames "
                   f"with true TTC in [{lo:g}, {hi:g}) s", of(lo, hi)) for lo, hi in TTC_BINS_S]


def _interval_rate(s: Scores) -> float:
    have = sum(i.covered.size for i in s.intervals)
    total = sum(i.approaching for i in s.intervals)
    return have / total if total else math.nan


def _collision_metrics() -> list[Metric]:
    def of(lead: float, pct: float) -> Callable[[Scores], float]:
        return lambda s: stat(s.collision_errors(lead), pct)

    return [Metric(f"cf_err_{q}_{lead:g}s", "frames",
                   f"{q} over frames at most {lead:g} s before the true contact", of(lead, pct),
                   shown={"board": 4, "intervals": 4, "terminal": 2} if (lead, q) == (2, "median")
                   else {}, label=f"contact err{'' if q == 'median' else ' ' + q} {lead:g} s")
            for lead in LEADS_S for q, pct in (("median", 50), ("p90", 90))]


def _mean(values: FloatArray) -> float:
    return float(values.mean()) if values.size else math.nan


def _per_minute(s: Scores) -> float:
    minutes = s.warning_sum("minutes")
    return s.warning_sum("false_alarms") / minutes if minutes > 0 else math.nan


def _us_per_frame(s: Scores) -> float:
    return s.cost("seg") + s.cost("model")


def _detection_rate(s: Scores) -> float:
    hit, shown = s.detection
    return hit / shown if shown else math.nan


def _share_of_frames(s: Scores, has: Callable[[Cell], NDArray[np.bool_]]) -> float:
    """The share of all frames of the cells where ``has`` holds (no ground truth needed)."""
    total = sum(len(c) for c in s.cells)
    return sum(int(has(c).sum()) for c in s.cells) / total if total else math.nan


def _invalid_rate(s: Scores) -> float:
    bad, total = s.invalid
    return bad / total if total else math.nan


#: every metric, in table order
METRICS: tuple[Metric, ...] = (
    Metric("rte_median", "ratio", "median over approaching frames of all sequences",
           lambda s: stat(s.rte, 50), shown={"board": 2, "intervals": 1, "terminal": 1},
           label="RTE"),
    Metric("rte_p90", "ratio", "90th percentile over approaching frames",
           lambda s: stat(s.rte, 90), shown={"board": 3, "intervals": 2}, label="RTE p90"),
    *_rte_bin_metrics(),
    Metric("rte_median_range", "ratio", "median over frames with true TTC within the "
           "options' rte_range_s (default 2-14 s)",
           lambda s: stat(s.rte_in_bin(*s.options.rte_range_s), 50)),
    *_collision_metrics(),
    Metric("collision_frame_mae", "frames", "mean over frames with a true and forecast contact",
           lambda s: _mean(s.collision_abs_errors)),
    Metric("convergence_frames", "frames", "median over sequences (never = inf)",
           lambda s: median_inf(s.convergence), shown={"board": 5}, inf_text="never"),
    Metric("filter_convergence_frames", "frames", "median over sequences of the frames until "
           "the filtered size stays within 3 measurement-noise stds of the measured size and "
           "2 of the true one (never = inf)", lambda s: median_inf(s.filter_convergence),
           shown={"board": 7}, inf_text="never"),
    Metric("filter_settle_frames", "frames", "median over sequences of the frames until the "
           "filtered size is within 3 stds of the measured size for 10 frames in a row (the "
           "paper's initial convergence; never = inf)", lambda s: median_inf(s.filter_settling),
           shown={"board": 6}),
    Metric("unconverged", "sequences", "count",
           lambda s: float(sum(math.isinf(x) for x in s.convergence)), count=True),
    Metric("invalid_rate", "ratio", "share of approaching frames after warm-up", _invalid_rate,
           shown={"board": 8, "intervals": 5}),
    Metric("warn_time_error_s", "s", "median over sequences with a contact and a warning",
           lambda s: stat(np.array([e["time_error_s"] for e in s.warnings]), 50),
           shown={"warnings": 4}),
    Metric("missed_warnings", "sequences", "count of required warnings not given in time",
           lambda s: s.warning_sum("missed"), count=True,
           shown={"board": 12, "intervals": 7, "warnings": 1, "terminal": 3},
           label="missed warnings"),
    Metric("warnings_required", "sequences", "count", lambda s: s.warning_sum("required"),
           higher_is_better=True, count=True, shown={"warnings": 2}),
    Metric("false_alarms", "onsets", "warning onsets on sequences without contact",
           lambda s: s.warning_sum("false_alarms"), count=True, shown={"warnings": 5}),
    Metric("false_alarms_per_min", "1/min", "warning onsets per minute without contact",
           _per_minute, shown={"board": 13, "intervals": 8, "warnings": 6}),
    Metric("warn_lead_median_s", "s", "median over sequences with a contact warned in time "
           "of the true contact - first warning", lambda s: stat(np.array(
               [e["lead_s"] for e in s.warnings]), 50), higher_is_better=True,
           shown={"warnings": 3}),
    Metric("alarm_onsets", "onsets", "warning onsets on all sequences",
           lambda s: s.warning_sum("onsets"), count=True, shown={"warnings": 7}),
    Metric("interval_level", "ratio", "nominal coverage the model declares (median)",
           lambda s: stat(s.interval_values("level"), 50)),
    Metric("interval_coverage", "ratio", "share of approaching frames with an interval whose "
           "interval holds the true TTC", lambda s: _mean(s.interval_values("covered")),
           shown={"board": 9, "intervals": 6}),
    *_coverage_metrics(),
    Metric("interval_width_median", "ratio", "median (hi - lo) / true TTC (inf: 'never' "
           "within)", lambda s: stat(s.interval_values("width"), 50), shown={"board": 10}),
    Metric("interval_score_median", "ratio", "median relative interval (Winkler) score",
           lambda s: stat(s.interval_values("score"), 50)),
    Metric("interval_rate", "ratio", "share of approaching frames with an interval",
           _interval_rate, higher_is_better=True),
    Metric("stopped_contact_frames", "frames", "most frames of one standstill with a "
           "forecast contact (max over sequences)",
           lambda s: max((x for x in s.standstill if not math.isnan(x)), default=math.nan),
           shown={"board": 11}),
    Metric("size_err_median", "ratio", "median |measured - true| / true apparent size (where "
           "the ground truth has size_px and the segmenter detected)",
           lambda s: stat(s.size_errors, 50), shown={"segmenters": 2}),
    Metric("size_err_p90", "ratio", "90th percentile of the relative size error",
           lambda s: stat(s.size_errors, 90), shown={"segmenters": 3}),
    Metric("size_err_scaled_median", "ratio", "median relative size error after the best "
           "constant factor per sequence (what a TTC sees; the size error of a relative "
           "segmenter)", lambda s: stat(s.size_errors_scaled, 50), shown={"segmenters": 4}),
    Metric("expansion_err_median", "ratio", "median error of the measured expansion over "
           "0.5 s (log size change) against the true TTC's, relative to the typical true "
           "expansion: what a TTC from the measurements alone is off by",
           lambda s: stat(s.expansion_errors, 50), shown={"segmenters": 5}),
    Metric("iou_median", "ratio", "median IoU of the detected box with the true box (frames "
           "with a true box; a miss counts 0)", lambda s: stat(s.ious, 50),
           higher_is_better=True, shown={"segmenters": 6}),
    Metric("iou50_rate", "ratio", "share of frames with a true box whose detection overlaps "
           "it by IoU >= 0.5", lambda s: _mean((s.ious >= 0.5).astype(float)),
           higher_is_better=True, shown={"segmenters": 7}),
    Metric("detection_rate", "ratio", "frames detected, of those whose true size is known",
           _detection_rate, higher_is_better=True, shown={"segmenters": 1}),
    Metric("seg_us_per_frame", "us", "mean over frames", lambda s: s.cost("seg"),
           shown={"segmenters": 8}),
    Metric("model_us_per_frame", "us", "mean over frames", lambda s: s.cost("model")),
    Metric("us_per_frame", "us", "mean over frames: segmentation + model", _us_per_frame,
           shown={"board": 14, "terminal": 4, "unscored": 3}, label="cost"),
    Metric("frames_scored", "frames", "approaching frames",
           lambda s: float(np.isfinite(s.rte).sum()), higher_is_better=True, count=True),
    # what footage without ground truth still says: how often a pair answers at all
    Metric("forecast_rate", "ratio", "share of all frames with a forecast (a TTC or 'nothing "
           "near'); no ground truth needed", lambda s: _share_of_frames(
               s, lambda c: ~np.isnan(c[TTC_PRED])), higher_is_better=True,
           shown={"unscored": 1}, label="forecasts"),
    Metric("detected_rate", "ratio", "share of all frames with a detection; no ground truth "
           "needed", lambda s: _share_of_frames(s, lambda c: c[DETECTED] > 0),
           higher_is_better=True, shown={"unscored": 2}, label="detected"),
)
METRIC_NAMES: tuple[str, ...] = tuple(m.name for m in METRICS)


def metric_names() -> tuple[str, ...]:
    """The names of :data:`METRICS`, in table order."""
    return tuple(m.name for m in METRICS)


def metric(name: str) -> Metric:
    """The metric called ``name``."""
    return next(m for m in METRICS if m.name == name)


def shown_in(place: Place) -> tuple[str, ...]:
    """The metrics shown in ``place``, in their declared order there."""
    return tuple(m.name for m in sorted((m for m in METRICS if place in m.shown),
                                        key=lambda m: m.shown[place]))


def inf_text(name: str) -> str:
    """How an infinite value of column ``name`` reads (``inf`` for a column that is no metric)."""
    return next((m.inf_text for m in METRICS if m.name == name), "inf")


def aggregate(cells: Sequence[Cell], options: MetricsOptions | None = None,
              warn: Sequence[NDArray[np.bool_]] | None = None) -> dict[str, float]:
    """Every metric of one table row over its cells (one per sequence).

    ``warn``: each cell's per-frame warnings by a policy (default: the baseline rule).
    """
    if not cells:
        return {name: math.nan for name in metric_names()}
    scores = Scores(cells, options or MetricsOptions(), warn)
    return {m.name: m.compute(scores) for m in METRICS}

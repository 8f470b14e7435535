"""Leaderboard and per-sequence tables, in CSV and Markdown; ranking and tie-breaking."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ttcbench._cell import Cell, CellKey, Cells
from ttcbench._files import atomic_write_text, fmt, write_csv
from ttcbench._score import metrics as _metrics
from ttcbench._score.metrics import MetricsOptions, aggregate, metric, metric_names

__all__ = [
    "LEADERBOARD_KEYS",
    "MARKDOWN_COLUMNS",
    "PER_SEQUENCE_KEYS",
    "SEGMENTER_COLUMNS",
    "build_leaderboard",
    "build_per_sequence",
    "build_segmenter_table",
    "markdown",
    "rank",
    "tie_breaker",
    "warn_of",
    "write_tables",
]

LEADERBOARD_KEYS = ("rank", "segmenter", "model", "sequences", "status")
PER_SEQUENCE_KEYS = ("sequence", "segmenter", "model")
#: the columns a person reads first
MARKDOWN_COLUMNS = ("rank", "segmenter", "model", "rte_median_1_3s", "rte_median", "rte_p90",
                    "cf_err_median_2s", "convergence_frames", "filter_settle_frames",
                    "filter_convergence_frames",
                    "invalid_rate", "interval_coverage", "interval_width_median",
                    "stopped_contact_frames", "missed_warnings", "false_alarms_per_min",
                    "us_per_frame")


def _units() -> dict[str, str]:
    return {m.name: m.unit for m in _metrics.METRICS}


def _counts() -> set[str]:
    return {"rank", "sequences", *(m.name for m in _metrics.METRICS if m.count)}


def tie_breaker(name: str) -> str:
    """The p90 counterpart of a median metric, else the overall RTE p90."""
    if "_median" in name and name.replace("_median", "_p90") in metric_names():
        return name.replace("_median", "_p90")
    return "rte_p90"


def rank(rows: list[dict[str, Any]], by: str, tie: str | None = None) -> list[dict[str, Any]]:
    """Sort rows by metric ``by`` in its direction (nan last), ties broken by ``tie``.

    The tie-breaker (default :func:`tie_breaker`) sorts lower first; sets ``rank``.
    """
    tie = tie or tie_breaker(by)
    sign = -1.0 if metric(by).higher_is_better else 1.0

    def key(row: dict[str, Any]) -> tuple[float, float]:
        v = sign * float(row.get(by, math.nan))
        t = float(row.get(tie, math.nan))
        return (math.inf if math.isnan(v) else v, math.inf if math.isnan(t) else t)

    ordered = sorted(rows, key=key)
    for i, row in enumerate(ordered, start=1):
        row["rank"] = float(i)
    return ordered


Warnings = Mapping[CellKey, NDArray[np.bool_]]


def warn_of(cells: Sequence[Cell], warn: Warnings | None) -> list[NDArray[np.bool_]] | None:
    return None if warn is None else [warn[c.key] for c in cells]


def build_leaderboard(cells: Cells, options: MetricsOptions, segmenters: Sequence[str],
                      models: Sequence[str],
                      failed: Mapping[tuple[str, str], str] | None = None,
                      warn: Warnings | None = None) -> list[dict[str, Any]]:
    """One ranked row per segmenter x model, aggregated over all its sequences.

    ``warn``: the per-frame warnings of the policy the warning columns describe (default:
    the baseline rule, :func:`~ttcbench._score.frames.ttc_warnings`).
    """
    rows: list[dict[str, Any]] = []
    failed = failed or {}
    for seg in segmenters:
        for model in models:
            mine = [c for k, c in cells.items() if k.segmenter == seg and k.model == model]
            status = failed.get((seg, model), "ok")
            if not mine and status == "ok":
                continue
            rows.append({"segmenter": seg, "model": model, "sequences": len(mine),
                         "status": status, **aggregate(mine, options, warn_of(mine, warn))})
    ok = rank([r for r in rows if r["status"] == "ok"], options.rank_by)
    bad = [r for r in rows if r["status"] != "ok"]  # incomplete rows rank last
    for i, row in enumerate(bad, start=len(ok) + 1):
        row["rank"] = float(i)
    return ok + bad


#: the segmenter table: a measurement method on its own, over the sequences
SEGMENTER_COLUMNS = ("segmenter", "sequences", "detection_rate", "size_err_median",
                     "size_err_p90", "seg_us_per_frame")


def build_segmenter_table(cells: Cells, options: MetricsOptions,
                          segmenters: Sequence[str]) -> list[dict[str, Any]]:
    """One row per segmenter, from the cells of one model (every model sees the same series)."""
    rows = []
    for seg in segmenters:
        mine = [c for k, c in cells.items() if k.segmenter == seg]
        first_model = next((c.key.model for c in mine), None)
        mine = [c for c in mine if c.key.model == first_model]
        if mine:
            stats = aggregate(mine, options)
            rows.append({"segmenter": seg, "sequences": len(mine),
                         **{k: stats[k] for k in SEGMENTER_COLUMNS[2:]}})
    return rows


def build_per_sequence(cells: Cells, options: MetricsOptions,
                       warn: Warnings | None = None) -> list[dict[str, Any]]:
    """One row per cell (sequence x segmenter x model), in run order."""
    return [{"sequence": k.sequence, "segmenter": k.segmenter, "model": k.model,
             **aggregate([c], options, warn_of([c], warn))} for k, c in cells.items()]


def _md_cell(col: str, v: Any) -> str:
    if isinstance(v, float) and math.isinf(v):
        return "never" if col.endswith("convergence_frames") else "inf"
    if isinstance(v, float) and math.isnan(v):
        return "-"
    if isinstance(v, float) and col not in _counts():
        return fmt(round(v, 3 if abs(v) < 100 else 0), 4)
    return fmt(v)


def markdown(rows: Sequence[Mapping[str, Any]], columns: Sequence[str] = MARKDOWN_COLUMNS) -> str:
    """A Markdown table with units in the header.

    '-' means not applicable (no such frames), 'never' no convergence.
    """
    units = _units()
    head = [f"{c} ({units[c]})" if c in units and units[c] not in ("sequences",) else c
            for c in columns]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in columns) + "|"]
    lines += ["| " + " | ".join(_md_cell(c, row.get(c)) for c in columns) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def write_tables(out_dir: Path, board: Sequence[Mapping[str, Any]],
                 per_sequence: Sequence[Mapping[str, Any]],
                 segmenters: Sequence[Mapping[str, Any]] = ()) -> None:
    """Write leaderboard.csv/.md, per_sequence.csv and segmenters.csv/.md."""
    board_cols = (*LEADERBOARD_KEYS, *metric_names())
    seq_cols = (*PER_SEQUENCE_KEYS, *metric_names())
    write_csv(out_dir / "leaderboard.csv", board_cols,
              ([int(r["rank"]) if c == "rank" else r.get(c) for c in board_cols]
               for r in board))
    atomic_write_text(out_dir / "leaderboard.md", markdown(board))
    write_csv(out_dir / "per_sequence.csv", seq_cols,
              ([r.get(c) for c in seq_cols] for r in per_sequence))
    if segmenters:
        write_csv(out_dir / "segmenters.csv", SEGMENTER_COLUMNS,
                  ([r.get(c) for c in SEGMENTER_COLUMNS] for r in segmenters))
        atomic_write_text(out_dir / "segmenters.md", markdown(segmenters, SEGMENTER_COLUMNS))


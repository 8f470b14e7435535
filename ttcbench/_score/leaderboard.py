"""Leaderboard and per-sequence tables, in CSV and Markdown."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ttcbench._files import atomic_write_text, fmt, write_csv
from ttcbench._run.config import MetricsOptions
from ttcbench._score.metrics import LEADERBOARD_METRICS, METRIC_NAMES, aggregate, rank

__all__ = ["LEADERBOARD_COLUMNS", "MARKDOWN_COLUMNS", "PER_SEQUENCE_COLUMNS",
           "build_leaderboard", "build_per_sequence", "markdown", "write_tables"]

Cells = Mapping[tuple[str, str, str], Mapping[str, NDArray[np.float64]]]

LEADERBOARD_COLUMNS = ("rank", "segmenter", "model", "sequences", "status", *METRIC_NAMES)
PER_SEQUENCE_COLUMNS = ("sequence", "segmenter", "model", *METRIC_NAMES)
#: the columns a person reads first
MARKDOWN_COLUMNS = ("rank", "segmenter", "model", "rte_median_1_3s", "rte_median", "rte_p90",
                    "cf_err_median_2s", "convergence_frames", "invalid_rate", "missed_warnings",
                    "false_alarms_per_min", "us_per_frame")
_UNITS = {m.name: m.unit for m in LEADERBOARD_METRICS}
_COUNTS = {"rank", "sequences", "unconverged", "missed_warnings", "warnings_required",
           "false_alarms", "frames_scored"}


def _stats(cells: Sequence[Mapping[str, NDArray[np.float64]]],
           options: MetricsOptions) -> dict[str, float]:
    return aggregate(cells, convergence_rte=options.convergence_rte,
                     warmup_frames=options.warmup_frames, warn_ttc_s=options.warn_ttc_s,
                     warn_min_lead_s=options.warn_min_lead_s, warn_on=options.warn_on)


def build_leaderboard(cells: Cells, options: MetricsOptions, segmenters: Sequence[str],
                      models: Sequence[str],
                      failed: Mapping[tuple[str, str], str] | None = None) -> list[dict[str, Any]]:
    """One ranked row per segmenter x model, aggregated over all its sequences."""
    rows: list[dict[str, Any]] = []
    failed = failed or {}
    for seg in segmenters:
        for model in models:
            mine = [c for (_, g, m), c in cells.items() if g == seg and m == model]
            status = failed.get((seg, model), "ok")
            if not mine and status == "ok":
                continue
            rows.append({"segmenter": seg, "model": model, "sequences": len(mine),
                         "status": status, **_stats(mine, options)})
    metric = next(m for m in LEADERBOARD_METRICS if m.name == options.rank_by)
    ok = rank([r for r in rows if r["status"] == "ok"], options.rank_by,
              higher_is_better=metric.higher_is_better)
    bad = [r for r in rows if r["status"] != "ok"]  # incomplete rows rank last
    for i, row in enumerate(bad, start=len(ok) + 1):
        row["rank"] = float(i)
    return ok + bad


def build_per_sequence(cells: Cells, options: MetricsOptions) -> list[dict[str, Any]]:
    """One row per cell (sequence x segmenter x model), in run order."""
    return [{"sequence": s, "segmenter": g, "model": m, **_stats([c], options)}
            for (s, g, m), c in cells.items()]


def _md_cell(col: str, v: Any) -> str:
    if isinstance(v, float) and math.isinf(v):
        return "never" if col == "convergence_frames" else "inf"
    if isinstance(v, float) and math.isnan(v):
        return "-"
    if isinstance(v, float) and col not in _COUNTS:
        return fmt(round(v, 3 if abs(v) < 100 else 0), 4)
    return fmt(v)


def markdown(rows: Sequence[Mapping[str, Any]], columns: Sequence[str] = MARKDOWN_COLUMNS) -> str:
    """A Markdown table with units in the header.

    '-' means not applicable (no such frames), 'never' no convergence.
    """
    head = [f"{c} ({_UNITS[c]})" if c in _UNITS and _UNITS[c] not in ("sequences",) else c
            for c in columns]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in columns) + "|"]
    lines += ["| " + " | ".join(_md_cell(c, row.get(c)) for c in columns) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def write_tables(out_dir: Path, board: Sequence[Mapping[str, Any]],
                 per_sequence: Sequence[Mapping[str, Any]]) -> None:
    """Write leaderboard.csv, leaderboard.md and per_sequence.csv."""
    write_csv(out_dir / "leaderboard.csv", LEADERBOARD_COLUMNS,
              ([int(r["rank"]) if c == "rank" else r.get(c) for c in LEADERBOARD_COLUMNS]
               for r in board))
    atomic_write_text(out_dir / "leaderboard.md", markdown(board))
    write_csv(out_dir / "per_sequence.csv", PER_SEQUENCE_COLUMNS,
              ([r.get(c) for c in PER_SEQUENCE_COLUMNS] for r in per_sequence))

"""Leaderboard assembly and its CSV and Markdown forms."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .config import MetricsOptions
from .metrics import LEADERBOARD_METRICS, aggregate, rank
from .outputs import atomic_write_text, fmt, write_csv

__all__ = ["LEADERBOARD_COLUMNS", "build_leaderboard", "markdown", "write_leaderboard"]

LEADERBOARD_COLUMNS = (
    "rank", "segmenter", "model", "sequences", "rte_median", "rte_p90", "collision_frame_mae",
    "convergence_frames", "unconverged", "invalid_rate", "us_per_frame", "seg_us_per_frame",
    "model_us_per_frame", "frames_scored",
)
_UNITS = {m.name: m.unit for m in LEADERBOARD_METRICS}


def build_leaderboard(cells: Mapping[tuple[str, str, str], Mapping[str, NDArray[np.float64]]],
                      options: MetricsOptions, segmenters: Sequence[str],
                      models: Sequence[str]) -> list[dict[str, Any]]:
    """One ranked row per segmenter x model, aggregated over all sequences."""
    rows: list[dict[str, Any]] = []
    for seg in segmenters:
        for model in models:
            mine = [c for (s, g, m), c in cells.items() if g == seg and m == model]
            if not mine:
                continue
            stats = aggregate(mine, convergence_rte=options.convergence_rte,
                              warmup_frames=options.warmup_frames)
            rows.append({"segmenter": seg, "model": model, "sequences": len(mine), **stats})
    metric = next((m for m in LEADERBOARD_METRICS if m.name == options.rank_by), None)
    return rank(rows, options.rank_by, higher_is_better=bool(metric and metric.higher_is_better))


def markdown(rows: Sequence[Mapping[str, Any]]) -> str:
    """The leaderboard as a Markdown table with units in the header."""
    cols = [c for c in LEADERBOARD_COLUMNS if c not in ("seg_us_per_frame", "model_us_per_frame")]
    head = [f"{c} ({_UNITS[c]})" if c in _UNITS else c for c in cols]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in cols) + "|"]
    for row in rows:
        cells = []
        for c in cols:
            v = row.get(c)
            if isinstance(v, float) and math.isinf(v):
                cells.append("never" if c == "convergence_frames" else "inf")
            elif isinstance(v, float) and c not in ("rank", "sequences", "unconverged",
                                                    "frames_scored"):
                cells.append(fmt(round(v, 3 if abs(v) < 100 else 1), 4))
            else:
                cells.append(fmt(v))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def write_leaderboard(out_dir: Path, rows: Sequence[Mapping[str, Any]]) -> None:
    """Write ``leaderboard.csv`` and ``leaderboard.md``."""
    write_csv(out_dir / "leaderboard.csv", LEADERBOARD_COLUMNS,
              ([int(r["rank"]) if c == "rank" else r.get(c) for c in LEADERBOARD_COLUMNS]
               for r in rows))
    atomic_write_text(out_dir / "leaderboard.md", markdown(rows))

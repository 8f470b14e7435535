"""Writing a run's tables and plots from its cells.

The leaderboard, per-sequence table and plots are derived from the per-frame cells alone, so
they can be rebuilt from ``predictions.csv`` (:mod:`ttcbench._finished.rebuild`).
"""

from __future__ import annotations

import math
import sys
from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from ttcbench._cell import (
    COLLISION_FRAME_PRED,
    COLLISION_FRAME_TRUE,
    FRAME,
    Cells,
    write_predictions,
    write_timings,
)
from ttcbench._cell.parquet import write_predictions_parquet
from ttcbench._files import atomic_write_text, fmt
from ttcbench._report.display import format_value
from ttcbench._report.tables import write_tables
from ttcbench._report.warning_tables import (
    build_warnings,
    build_warnings_per_sequence,
    write_warnings,
)
from ttcbench._score.board import Board
from ttcbench._score.leaderboard import (
    build_leaderboard,
    build_per_sequence,
    build_segmenter_table,
)
from ttcbench._score.metrics import MetricsOptions
from ttcbench._score.policies import PolicyMaker, first_warnings, policy_warnings
from ttcbench._score.splits import split_cells

__all__ = ["SHORT_SEQUENCE_FRAMES", "forecasts_markdown", "scenarios_markdown",
           "write_results"]


def write_results(out_dir: Path, cells: Cells, options: MetricsOptions,
                  segmenters: Sequence[str], models: Sequence[str], *, plots: str = "all",
                  failed: Mapping[tuple[str, str], str] | None = None,
                  timings: bool = True,
                  thumbnails: Mapping[str, Mapping[int, tuple[Any, float]]] | None = None,
                  sequences_drawn: bool = False,
                  policies: Sequence[tuple[str, PolicyMaker]] = (),
                  provenance: Mapping[tuple[str, str], Mapping[str, Any]] | None = None,
                  ) -> Board:
    """Write predictions, timings, leaderboard, per-sequence, segmenter, warning tables, plots.

    ``policies`` (label, maker) give the warnings table; the first one's warnings are the
    leaderboard's warning columns (without policies: the baseline rule). A policy that fails
    is reported on stderr and in its rows' status. ``provenance`` adds columns to each
    segmenter x model row (a merged board: the run, its date, the plugins' distributions).

    ``timings=False`` (``ttcbench report``) leaves ``predictions.csv`` and ``timings.csv`` as
    they are: they were read, and writing them again could only lose digits. ``thumbnails``
    (frames of each sequence, from a run) give the plots of the measured boxes; ``report``
    keeps the ones already drawn. ``sequences_drawn``: the jobs drew the sequence figures.
    """
    if timings:  # a run's, not report's: the predictions are what report read
        write_predictions_parquet(out_dir / "predictions.parquet", cells.values())
        write_predictions(out_dir / "predictions.csv", cells.values())  # the export
    if timings and any(c.costs is not None for c in cells.values()):
        write_timings(out_dir / "timings.csv", cells.values())
    warn, policy_failed = policy_warnings(cells, policies)
    for message in policy_failed.values():
        print(f"ttcbench: warning: {message}", file=sys.stderr)
    labels = [label for label, _ in policies]
    first = first_warnings(warn, labels)
    board = replace(build_leaderboard(cells, options, segmenters, models, failed, first,
                                      provenance), failed_policies=policy_failed)
    for message in board.notes:
        print(f"ttcbench: warning: {message}", file=sys.stderr)
    per_sequence = build_per_sequence(cells, options, first)
    write_tables(out_dir, board, per_sequence,
                 build_segmenter_table(split_cells(cells).scored, options, segmenters))
    if policies:
        write_warnings(out_dir, build_warnings(cells, options, segmenters, models, warn, labels,
                                               policy_failed),
                       build_warnings_per_sequence(cells, options, warn, labels), labels)
    scenarios = scenarios_markdown(cells, per_sequence, board.ranked_by,
                                   [(r.segmenter, r.model) for r in board])
    if scenarios:
        atomic_write_text(out_dir / "scenarios.md", scenarios)
    short = forecasts_markdown(cells)
    if short:
        atomic_write_text(out_dir / "forecasts.md", short)
    if plots != "none":
        from ttcbench._report.plots import plot_run

        plot_run(out_dir, cells, board,
                 per_sequence=plots == "all" and not sequences_drawn,
                 thumbnails=thumbnails or {})
    return board


#: sequences up to this length get a frame-by-frame table of collision forecasts
SHORT_SEQUENCE_FRAMES = 60


def forecasts_markdown(cells: Cells) -> str:
    """Frame-by-frame collision-frame forecasts of every model on the short sequences."""
    parts = []
    for seq, seg in dict.fromkeys((k.sequence, k.segmenter) for k in cells):
        mine = {k.model: c for k, c in cells.items() if (k.sequence, k.segmenter) == (seq, seg)}
        first = next(iter(mine.values()))
        if len(first) > SHORT_SEQUENCE_FRAMES:
            continue
        truth = first[COLLISION_FRAME_TRUE]
        known = truth[np.isfinite(truth)]
        head = f"### {seq} / {seg}: forecast collision frame"
        if known.size:
            head += f" (true: {fmt(float(known[0]))})"
        lines = [head, "", "| frame | " + " | ".join(mine) + " |",
                 "|---|" + "---|" * len(mine)]
        for k, frame in enumerate(first[FRAME]):
            vals = [fmt(round(float(c[COLLISION_FRAME_PRED][k]), 2)) or "-"
                    for c in mine.values()]
            lines.append(f"| {int(frame)} | " + " | ".join(vals) + " |")
        parts.append("\n".join(lines) + "\n")
    return "\n".join(parts)


def scenarios_markdown(cells: Cells, per_sequence: Sequence[Mapping[str, Any]],
                       metric: str = "rte_median",
                       order: Sequence[tuple[str, str]] = ()) -> str:
    """A row per segmenter x model, a column per scenario (the seeds of one configured sequence).

    Each entry: the median of ``metric`` (the ranking metric) over the scenario's seeds, and
    the false alarms and missed warnings summed over them. Rows in ``order`` (the board's)
    first. Empty when the run has a single scenario and no seeds (the board says it all).
    """
    scenario = {k.sequence: c.meta.scenario for k, c in cells.items()}
    seeded = any(c.meta.seed is not None for c in cells.values())
    if not seeded and len(set(scenario.values())) < 2:
        return ""
    found = list(dict.fromkeys((str(r["segmenter"]), str(r["model"])) for r in per_sequence))
    pairs = [p for p in order if p in found] + [p for p in found if p not in order]
    groups: dict[str, dict[tuple[str, str], list[Mapping[str, Any]]]] = {}
    for r in per_sequence:
        scen = scenario[str(r["sequence"])]
        groups.setdefault(scen, {}).setdefault((str(r["segmenter"]), str(r["model"])),
                                               []).append(r)
    seeds = {scen: max(len(v) for v in by_pair.values()) for scen, by_pair in groups.items()}
    head = "| segmenter | model | " + " | ".join(
        f"{scen} ({n} seeds)" if seeded else scen for scen, n in seeds.items()) + " |"
    what = "median over the seeds" if seeded else "per sequence"
    lines = [f"`{metric}`, {what}; [false alarms, missed warnings] when not zero.", "",
             head, "|---|---|" + "---|" * len(groups)]
    for pair in pairs:
        texts = [_scenario_entry(by_pair.get(pair, []), metric) for by_pair in groups.values()]
        lines.append(f"| {pair[0]} | {pair[1]} | " + " | ".join(texts) + " |")
    return "\n".join(lines) + "\n"


def _scenario_entry(rows: Sequence[Mapping[str, Any]], metric: str) -> str:
    """One pair on one scenario: the median of ``metric``, and its warnings' faults."""
    rte = np.array([_number(r.get(metric)) for r in rows], float)
    text = format_value(metric, float(np.nanmedian(rte))) if np.isfinite(rte).any() else "-"
    fa = sum(int(r["false_alarms"]) for r in rows)
    missed = sum(int(r["missed_warnings"]) for r in rows)
    return text + (f" [{fa}, {missed}]" if fa or missed else "")


def _number(value: Any) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan

"""The leaderboard and the per-sequence and segmenter rows: scoring, ranking, tie-breaking.

How they are written (CSV, Markdown, metrics.json) is :mod:`ttcbench._report.tables`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ttcbench._cell import Cell, Cells
from ttcbench._score import grid
from ttcbench._score.board import Board, BoardRow
from ttcbench._score.metrics import (
    FALLBACK_CHAIN,
    FALLBACK_RANK,
    MetricsOptions,
    aggregate,
    metric,
    metric_names,
    shown_in,
)
from ttcbench._score.policies import Warnings

__all__ = [
    "Board",
    "BoardRow",
    "build_leaderboard",
    "build_per_sequence",
    "build_segmenter_table",
    "rank",
    "ranking_metric",
    "segmenter_columns",
    "tie_breaker",
    "warn_of",
]



def segmenter_columns() -> tuple[str, ...]:
    """The segmenter table's columns: a measurement method on its own, over the sequences."""
    return ("segmenter", "sequences", *shown_in("segmenters"))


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




def warn_of(cells: Sequence[Cell], warn: Warnings | None) -> list[NDArray[np.bool_]] | None:
    return None if warn is None else [warn[c.key] for c in cells]


def ranking_metric(rows: Sequence[Mapping[str, Any]], by: str) -> tuple[str | None, str | None]:
    """The metric to rank ``rows`` by, and why it is not ``by`` (None when it is).

    ``by`` says nothing when it is empty for every ok row (a bin no frame falls in: a drive
    whose true TTC is 5-14 s has no frame in 1-3 s) or has the same value in every one of
    two or more rows; then the next of :data:`FALLBACK_CHAIN` that says something ranks
    (``rte_median_1_3s -> rte_median_range -> rte_median``). The metric is None when even
    the last is empty: nothing was scored, nothing ranks.
    """
    ok = [r for r in rows if r.get("status", "ok") == "ok"]
    if not ok:
        return by, None
    later = FALLBACK_CHAIN[FALLBACK_CHAIN.index(by) + 1:] if by in FALLBACK_CHAIN \
        else FALLBACK_CHAIN[1:]
    why: list[str] = []
    for name in dict.fromkeys((by, *later)):
        values = [float(r.get(name, math.nan)) for r in ok]
        finite = [v for v in values if not math.isnan(v)]
        if not finite:
            why.append(f"'{name}' is empty for every row ({metric(name).description}: no "
                       "such frames)")
        elif name != FALLBACK_RANK and len(values) > 1 and len(finite) == len(values) and \
                len(set(finite)) == 1:
            why.append(f"'{name}' is {finite[0]:g} for every row")
        else:
            if not why:
                return by, None
            return name, f"ranking metric {'; '.join(why)}; ranked by '{name}' instead"
    return None, ("nothing is scored, so nothing is ranked: no frame of any sequence has a "
                  "true TTC (footage without ground truth, or nothing approaches); the board "
                  "lists each pair's forecasts, detections and cost")


def build_leaderboard(cells: Cells, options: MetricsOptions, segmenters: Sequence[str],
                      models: Sequence[str],
                      failed: Mapping[tuple[str, str], str] | None = None,
                      warn: Warnings | None = None,
                      provenance: Mapping[tuple[str, str], Mapping[str, Any]] | None = None,
                      ) -> Board:
    """One ranked row per segmenter x model, aggregated over all its sequences.

    ``warn``: the per-frame warnings of the policy the warning columns describe (default:
    the baseline rule, :func:`~ttcbench._score.frames.ttc_warnings`). The ok rows carry
    bootstrap intervals and rank ranges (:mod:`ttcbench._score.bootstrap`). ``provenance``
    adds columns to each segmenter x model row (a merged board: where it comes from).
    """
    from ttcbench._score.bootstrap import add_confidence
    from ttcbench._score.splits import add_gap, split_cells

    split = split_cells(cells)
    everything, cells = cells, split.scored
    rows: list[dict[str, Any]] = []
    failed = failed or {}
    for seg in segmenters:
        for model in models:
            mine = grid.row(cells, seg, model)
            status = failed.get((seg, model), "ok")
            if not grid.row(everything, seg, model) and status == "ok":
                continue
            rows.append({"segmenter": seg, "model": model, "sequences": len(mine),
                         "status": status, **aggregate(mine, options, warn_of(mine, warn))})
    by, note = ranking_metric(rows, options.rank_by)
    if by is None:
        return _unranked(rows, options.rank_by, tuple(n for n in (split.note, note) if n),
                         split.name, provenance)
    ok = rank([r for r in rows if r["status"] == "ok"], by)
    bad = [r for r in rows if r["status"] != "ok"]  # incomplete rows rank last
    for i, row in enumerate(bad, start=len(ok) + 1):
        row["rank"] = float(i)
        row["rank_range"] = str(i)
    cells_of = {(r["segmenter"], r["model"]): grid.row(cells, r["segmenter"], r["model"])
                for r in ok}
    ci_note = add_confidence(ok, cells_of, by, options, warn)
    add_gap(ok + bad, split, by, options, warn)
    for row in ok + bad:
        row.update((provenance or {}).get((row["segmenter"], row["model"]), {}))
    return Board(tuple(BoardRow.from_columns(r) for r in ok + bad), by,
                 tuple(n for n in (split.note, note, ci_note) if n), split=split.name,
                 has_dev=bool(split.dev))


def _unranked(rows: list[dict[str, Any]], by: str, notes: tuple[str, ...], split: str,
              provenance: Mapping[tuple[str, str], Mapping[str, Any]] | None) -> Board:
    """The board of a run that scored nothing: config order, no rank, no interval."""
    for row in rows:
        row.update((provenance or {}).get((row["segmenter"], row["model"]), {}))
    return Board(tuple(BoardRow.from_columns(r) for r in rows), by, notes, split=split,
                 ranked=False)


def build_segmenter_table(cells: Cells, options: MetricsOptions,
                          segmenters: Sequence[str]) -> list[dict[str, Any]]:
    """One row per segmenter, from the cells of one model (every model sees the same series)."""
    rows = []
    for seg in segmenters:
        mine = grid.select(cells, segmenter=seg)
        first_model = next((c.key.model for c in mine), None)
        mine = [c for c in mine if c.key.model == first_model]
        if mine:
            stats = aggregate(mine, options)
            rows.append({"segmenter": seg, "sequences": len(mine),
                         **{k: stats[k] for k in shown_in("segmenters")}})
    return rows


def build_per_sequence(cells: Cells, options: MetricsOptions,
                       warn: Warnings | None = None) -> list[dict[str, Any]]:
    """One row per cell (sequence x segmenter x model), in run order."""
    return [{"sequence": k.sequence, "split": c.meta.split, "segmenter": k.segmenter,
             "model": k.model, **aggregate([c], options, warn_of([c], warn))}
            for k, c in cells.items()]

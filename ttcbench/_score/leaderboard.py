"""Leaderboard and per-sequence tables, in CSV and Markdown; ranking and tie-breaking."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, overload

import numpy as np
from numpy.typing import NDArray

from ttcbench._cell import Cell, Cells
from ttcbench._files import atomic_write_text, fmt, write_csv
from ttcbench._score import grid
from ttcbench._score import metrics as _metrics
from ttcbench._score.metrics import (
    FALLBACK_RANK,
    MetricsOptions,
    aggregate,
    inf_text,
    metric,
    metric_names,
    shown_in,
)
from ttcbench._score.policies import Warnings

__all__ = [
    "LEADERBOARD_KEYS",
    "PER_SEQUENCE_KEYS",
    "PROVENANCE_COLUMNS",
    "Board",
    "board_columns",
    "board_markdown",
    "build_leaderboard",
    "build_per_sequence",
    "build_segmenter_table",
    "ci_columns",
    "markdown",
    "rank",
    "ranking_metric",
    "segmenter_columns",
    "tie_breaker",
    "warn_of",
    "write_tables",
]

LEADERBOARD_KEYS = ("rank", "rank_range", "segmenter", "model", "sequences", "status",
                    "p_worse_than_best")
#: where a row of a merged board comes from (``ttcbench leaderboard``)
PROVENANCE_COLUMNS = ("run", "created", "segmenter_distribution", "model_distribution")
PER_SEQUENCE_KEYS = ("sequence", "split", "segmenter", "model")
_ROW_KEYS = ("rank", "segmenter", "model")


def board_columns() -> tuple[str, ...]:
    """The columns a person reads first: the row's keys and the metrics shown on the board."""
    return (*_ROW_KEYS, *shown_in("board"))


def segmenter_columns() -> tuple[str, ...]:
    """The segmenter table's columns: a measurement method on its own, over the sequences."""
    return ("segmenter", "sequences", *shown_in("segmenters"))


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




def warn_of(cells: Sequence[Cell], warn: Warnings | None) -> list[NDArray[np.bool_]] | None:
    return None if warn is None else [warn[c.key] for c in cells]


@dataclass(frozen=True)
class Board(Sequence[Mapping[str, Any]]):
    """The leaderboard: its rows best first, the metric they are ranked by, the notes to report.

    Every output of a board (its tables, plots, ``report.html``, ``run.json``) takes the
    ranking from ``ranked_by``: the configured metric, or the fallback when that one says
    nothing (:func:`ranking_metric`).
    """

    rows: tuple[Mapping[str, Any], ...]
    ranked_by: str
    notes: tuple[str, ...] = ()
    #: the split the rows' metrics are computed on (``test``, or ``dev`` when the run has no
    #: test sequences); ``has_dev``: the rows also carry the dev score and the gap
    split: str = "test"
    has_dev: bool = False
    #: label -> why, of each policy that failed (its rows of warnings.csv say so too)
    failed_policies: Mapping[str, str] = field(default_factory=dict)

    @overload
    def __getitem__(self, i: int) -> Mapping[str, Any]: ...

    @overload
    def __getitem__(self, i: slice) -> Sequence[Mapping[str, Any]]: ...

    def __getitem__(self, i: int | slice) -> Mapping[str, Any] | Sequence[Mapping[str, Any]]:
        return self.rows[i]

    def __len__(self) -> int:
        return len(self.rows)


def ranking_metric(rows: Sequence[Mapping[str, Any]], by: str) -> tuple[str, str | None]:
    """The metric to rank ``rows`` by, and why it is not ``by`` (None when it is).

    ``by`` says nothing when it is empty for every ok row (a bin no frame falls in: a drive
    whose true TTC is 5-14 s has no frame in 1-3 s) or has the same value in every one of
    two or more rows; then :data:`FALLBACK_RANK` ranks (the median over all frames).
    """
    values = [float(r.get(by, math.nan)) for r in rows if r.get("status", "ok") == "ok"]
    finite = [v for v in values if not math.isnan(v)]
    if not values or by == FALLBACK_RANK:
        return by, None
    if not finite:
        why = f"is empty for every row ({metric(by).description}: no such frames)"
    elif len(values) > 1 and len(finite) == len(values) and len(set(finite)) == 1:
        why = f"is {finite[0]:g} for every row"
    else:
        return by, None
    return FALLBACK_RANK, f"ranking metric '{by}' {why}; ranked by '{FALLBACK_RANK}' instead"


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
    return Board(tuple(ok + bad), by, tuple(n for n in (split.note, note, ci_note) if n),
                 split=split.name, has_dev=bool(split.dev))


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


def _md_cell(col: str, v: Any) -> str:
    if isinstance(v, float) and math.isinf(v):
        return inf_text(col)
    if isinstance(v, float) and math.isnan(v):
        return "-"
    if isinstance(v, str):
        return v
    if isinstance(v, float) and col not in _counts():
        return fmt(round(v, 3 if abs(v) < 100 else 0), 4)
    return fmt(v)


def markdown(rows: Sequence[Mapping[str, Any]], columns: Sequence[str] | None = None) -> str:
    """A Markdown table with units in the header (default columns: :func:`board_columns`).

    '-' means not applicable (no such frames), 'never' no convergence.
    """
    columns = board_columns() if columns is None else columns
    units = _units()
    head = [f"{c} ({units[c]})" if c in units and units[c] not in ("sequences",) else c
            for c in columns]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in columns) + "|"]
    lines += ["| " + " | ".join(_md_cell(c, row.get(c)) for c in columns) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def ci_columns(ranked_by: str) -> tuple[str, ...]:
    """The interval columns of ``leaderboard.csv``: ``<metric>_ci_lo``, ``<metric>_ci_hi``."""
    names = dict.fromkeys((ranked_by, *shown_in("intervals")))
    return tuple(f"{n}_ci_{end}" for n in names for end in ("lo", "hi"))


def board_markdown(board: Sequence[Mapping[str, Any]], ranked_by: str,
                   notes: Sequence[str] = ()) -> str:
    """``leaderboard.md``: rank ranges, the ranking metric with its interval, the main columns."""
    columns = ("rank", "segmenter", "model", ranked_by,
               *(c for c in shown_in("board") if c != ranked_by))
    rows = []
    for r in board:
        row = dict(r)
        row["rank"] = r.get("rank_range") or fmt(r.get("rank"))
        lo, hi = r.get(f"{ranked_by}_ci_lo"), r.get(f"{ranked_by}_ci_hi")
        if isinstance(lo, float) and isinstance(hi, float) and math.isfinite(lo) \
                and math.isfinite(hi):
            row[ranked_by] = (f"{_md_cell(ranked_by, r.get(ranked_by))} "
                              f"[{_md_cell(ranked_by, lo)}, {_md_cell(ranked_by, hi)}]")
        rows.append(row)
    foot = [f"Ranked by `{ranked_by}`; [lo, hi]: its bootstrap confidence interval over the "
            "scenarios; a rank range (`1-3`) spans the places no significant difference "
            "separates (see `leaderboard.csv` for every interval).", *notes]
    return markdown(rows, columns) + "\n" + "\n".join(foot) + "\n"


def write_tables(out_dir: Path, board: Board, per_sequence: Sequence[Mapping[str, Any]],
                 segmenters: Sequence[Mapping[str, Any]] = ()) -> None:
    """Write leaderboard.csv/.md, metrics.json, summary.txt, per_sequence.csv, segmenters.*."""
    from ttcbench._score.splits import GAP_COLUMNS
    from ttcbench._score.typed import write_typed

    ranked_by = board.ranked_by
    provenance = tuple(c for c in PROVENANCE_COLUMNS if any(c in r for r in board))
    gap = (f"dev_{ranked_by}", *GAP_COLUMNS) if board.has_dev else ()
    board_cols = (*LEADERBOARD_KEYS, *provenance, *metric_names(), *ci_columns(ranked_by),
                  *gap)
    seq_cols = (*PER_SEQUENCE_KEYS, *metric_names())
    write_csv(out_dir / "leaderboard.csv", board_cols,
              ([int(r["rank"]) if c == "rank" else r.get(c) for c in board_cols]
               for r in board))
    atomic_write_text(out_dir / "leaderboard.md",
                      board_markdown(board, ranked_by, board.notes))
    write_typed(out_dir, board, ranked_by, board.notes)
    write_csv(out_dir / "per_sequence.csv", seq_cols,
              ([r.get(c) for c in seq_cols] for r in per_sequence))
    if segmenters:
        columns = segmenter_columns()
        write_csv(out_dir / "segmenters.csv", columns,
                  ([r.get(c) for c in columns] for r in segmenters))
        atomic_write_text(out_dir / "segmenters.md", markdown(segmenters, columns))


"""A board's tables as files: leaderboard.csv/.md, metrics.json, summary.txt and the rest.

Every table shows numbers as :func:`~ttcbench._report.display.format_value` does (the
terminal's units); the CSVs keep full precision; ``metrics.json`` is the typed board
(:mod:`ttcbench._score.board`), the one every later reader reads.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from ttcbench._files import atomic_write_text, write_csv
from ttcbench._report.display import composed, format_value, header
from ttcbench._report.terminal import summary_table
from ttcbench._score.board import Board, write_board
from ttcbench._score.leaderboard import segmenter_columns
from ttcbench._score.metrics import metric_names, shown_in

__all__ = ["PER_SEQUENCE_KEYS", "board_markdown", "markdown", "write_tables"]

PER_SEQUENCE_KEYS = ("sequence", "split", "segmenter", "model")


def markdown(rows: Sequence[Mapping[str, Any]], columns: Sequence[str]) -> str:
    """A Markdown table of ``rows``, numbers in their units as the terminal shows them.

    '-' means not applicable (no such frames), 'never' no convergence.
    """
    lines = ["| " + " | ".join(header(c) for c in columns) + " |",
             "|" + "|".join("---" for _ in columns) + "|"]
    lines += ["| " + " | ".join(format_value(c, row.get(c)) if not isinstance(row.get(c), str)
                                else str(row.get(c)) for c in columns) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def board_markdown(board: Board) -> str:
    """``leaderboard.md``: the board as the terminal shows it, then its metrics in full.

    First the compact table: rank ranges, the ranking metric with its interval, the
    terminal's metrics; then a section with every metric declared for the ``board``. Numbers
    in their units (:func:`~ttcbench._report.display.format_value`); every column and
    interval is in ``leaderboard.csv``.
    """
    if not board.ranked:
        cols = ("segmenter", "model", *shown_in("unscored"))
        return ("Not ranked: no frame of any sequence has a true TTC (no ground truth), so no "
                "error is measured and no pair is best; each pair's forecasts, detections and "
                "cost. The forecasts are in `predictions.csv`.\n\n" + markdown(list(board), cols)
                + "\n" + "\n".join(board.notes) + "\n")
    by = board.ranked_by
    columns = [c for c in shown_in("terminal") if c != by]
    dev = board.has_dev
    head = ["rank", "segmenter", "model", header(by) + " [CI]",
            *(["dev split"] if dev else []), *(header(c) for c in columns)]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in board:
        mark = " !" if r.status != "ok" else ""
        dev_cell = ([format_value(by, r.dev.get(f"dev_{by}"), unit=False)
                     + (" *" if r.dev.get("gap_flag") else "")] if dev else [])
        cells = [(r.rank_range or str(r.rank)) + mark, r.segmenter, r.model,
                 " ".join(t for t in composed(r, by, unit=False) if t), *dev_cell,
                 *(format_value(c, r.get(c), unit=False) for c in columns)]
        lines.append("| " + " | ".join(cells) + " |")
    foot = [f"Ranked by `{by}`; [lo, hi]: its bootstrap confidence interval over the "
            "scenarios; a rank range (`1-3`) spans the places no significant difference "
            "separates. Every metric and interval is in `leaderboard.csv`."]
    if dev:
        foot.append("Scored on the test split; dev split: the ranking metric on the dev "
                    "sequences; *: the test score is much worse than the dev score.")
    if any(r.status != "ok" for r in board):
        foot.append("!: the row lost sequences (its status is in `leaderboard.csv`).")
    full = markdown([{**r, "rank": r.rank_range or str(r.rank)} for r in board],
                    ("rank", "segmenter", "model", *shown_in("board")))
    return ("\n".join(lines) + "\n\n" + "\n".join([*foot, *board.notes]) + "\n\n"
            "## The board's metrics\n\n" + full)


def write_tables(out_dir: Path, board: Board, per_sequence: Sequence[Mapping[str, Any]],
                 segmenters: Sequence[Mapping[str, Any]] = ()) -> None:
    """Write leaderboard.csv/.md, metrics.json, summary.txt, per_sequence.csv, segmenters.*."""
    board_cols = board.columns(shown_in("intervals"))
    seq_cols = (*PER_SEQUENCE_KEYS, *metric_names())
    write_csv(out_dir / "leaderboard.csv", board_cols,
              ([r.get(c) for c in board_cols] for r in board))
    atomic_write_text(out_dir / "leaderboard.md",
                      board_markdown(board))
    write_board(out_dir, board)
    atomic_write_text(out_dir / "summary.txt", summary_table(board, board.ranked_by))
    write_csv(out_dir / "per_sequence.csv", seq_cols,
              ([r.get(c) for c in seq_cols] for r in per_sequence))
    if segmenters:
        columns = segmenter_columns()
        write_csv(out_dir / "segmenters.csv", columns,
                  ([r.get(c) for c in columns] for r in segmenters))
        atomic_write_text(out_dir / "segmenters.md", markdown(segmenters, columns))

"""The leaderboard as the terminal shows it: a compact ``rich`` table that fits 100 columns.

Columns: the rank range, segmenter, model, the ranking metric with its bootstrap interval,
then the metrics declared for the ``terminal`` (:func:`~ttcbench._score.metrics.shown_in`)
or those ``--columns`` names. Numbers as :mod:`ttcbench._report.display` formats them. A
column whose value is missing or the same in every row says nothing to compare by: it is left
out, and a note under the table names it with its common value.
"""

from __future__ import annotations

import io
import textwrap
from collections.abc import Mapping, Sequence
from typing import Any

from ttcbench._report.display import composed, format_value, header, legend
from ttcbench._score.board import BoardRow
from ttcbench._score.metrics import metric_names, shown_in

__all__ = ["WIDTH", "check_columns", "summary_table", "terminal_width"]

#: the widest a summary is by default (a terminal narrower than this gets its own width)
WIDTH = 100
#: the longest line of a header
_HEAD = 11


def check_columns(names: Sequence[str]) -> list[str]:
    """The unknown names among ``names`` (``--columns``)."""
    known = set(metric_names()) | {"status", "sequences", "p_worse_than_best"}
    return [n for n in names if n not in known]


def _ranked_text(row: BoardRow, by: str) -> str:
    return " ".join(t for t in composed(row, by, unit=False) if t)


def _two_lines(text: str, extra: str = "") -> str:
    """A header in two short lines: ``contact err`` over ``2 s (frames)``.

    Narrow columns leave the pair's labels room; words are never cut.
    """
    label, sep, unit = text.rpartition(" (")
    label, unit = (label, "(" + unit) if sep else (text, "")
    second = " ".join(x for x in (unit, extra) if x)
    words = label.split(" ")
    if len(label) > _HEAD or not second:
        for i in range(len(words) - 1, 0, -1):  # the longest first line that fits
            if len(" ".join(words[:i])) <= _HEAD or i == 1:
                return " ".join(words[:i]) + "\n" + " ".join([*words[i:], second]).strip()
    return f"{label}\n{second}"


def _constant(rows: Sequence[Mapping[str, Any]], col: str) -> str | None:
    """The one text every row shows in ``col``, or None when they differ."""
    texts = {format_value(col, r.get(col)) for r in rows}
    return texts.pop() if len(texts) == 1 and len(rows) > 1 else None


def summary_table(board: Sequence[BoardRow], ranked_by: str, *,
                  columns: Sequence[str] | None = None, width: int = WIDTH,
                  limit: int | None = None, color: bool = False) -> str:
    """The board as text: a table of at most ``width`` columns and the notes under it.

    ``limit`` shows the best ``limit`` rows only (and says how many are left out).
    """
    from rich import box
    from rich.console import Console
    from rich.table import Table

    if not getattr(board, "ranked", True):
        return _unranked_table(board, columns, width, color)
    extra = [c for c in (columns if columns is not None else shown_in("terminal"))
             if c != ranked_by]
    rows = list(board)[:limit] if limit else list(board)
    notes: list[str] = []
    kept: list[str] = []
    for col in extra:
        common = _constant(rows, col) if columns is None else None
        if common is None:
            kept.append(col)
        else:
            notes.append(f"{col}: {common} in every row")
    failed = [r for r in rows if r.status != "ok"]
    table = Table(box=box.SIMPLE_HEAD, pad_edge=False, show_edge=False, padding=(0, 1))
    table.add_column("rank", no_wrap=True)
    table.add_column("segmenter", overflow="fold")
    table.add_column("model", overflow="fold")
    table.add_column(_two_lines(header(ranked_by, short=True), "[CI]"), justify="right",
                     overflow="fold")
    dev = f"dev_{ranked_by}" if any(f"dev_{ranked_by}" in r.dev for r in rows) else None
    if dev:
        table.add_column("dev\nsplit", justify="right", overflow="fold")
    for col in kept:
        table.add_column(_two_lines(header(col, short=True)), justify="right",
                         overflow="fold")
    for r in rows:
        rank = r.rank_range or str(r.rank)
        mark = " !" if r in failed else ""
        dev_cell = ([format_value(ranked_by, r.get(dev), unit=False)
                     + (" *" if r.get("gap_flag") else "")] if dev else [])
        table.add_row(rank + mark, r.segmenter, r.model,
                      _ranked_text(r, ranked_by), *dev_cell,
                      *(format_value(c, r.get(c), unit=False) for c in kept))
    buf = io.StringIO()
    console = Console(file=buf, width=width, color_system="standard" if color else None,
                      force_terminal=color, highlight=False)
    console.print(table)
    foot = [f"Ranked by {ranked_by}; [lo, hi]: its bootstrap interval; a rank range spans "
            "the places no significant difference separates. RTE: relative TTC error; "
            "contact err: error of the forecast collision frame.",
            legend([ranked_by, *kept]) + "."]
    if dev:
        foot.append(f"Scored on the test split; dev split: {ranked_by} on the dev sequences "
                    "(what estimators may be tuned on); *: the test score is much worse than "
                    "the dev score (gap, gap_ci_lo, gap_ci_hi in leaderboard.csv).")
    if limit and len(board) > limit:
        foot.append(f"The best {limit} of {len(board)} rows; all in leaderboard.csv.")
    if failed:
        foot.append(f"!: {len(failed)} row(s) lost sequences (status in leaderboard.csv).")
    if notes:
        foot.append("Left out (the same in every row): " + "; ".join(notes) + ".")
    return buf.getvalue() + "".join(textwrap.fill(line, width) + "\n" for line in foot)


def _unranked_table(board: Sequence[BoardRow], columns: Sequence[str] | None, width: int,
                    color: bool) -> str:
    """A board that scored nothing: each pair's forecasts, detections and cost, no rank."""
    from rich import box
    from rich.console import Console
    from rich.table import Table

    cols = list(columns if columns is not None else shown_in("unscored"))
    table = Table(box=box.SIMPLE_HEAD, pad_edge=False, show_edge=False, padding=(0, 1))
    table.add_column("segmenter", overflow="fold")
    table.add_column("model", overflow="fold")
    for col in cols:
        table.add_column(_two_lines(header(col, short=True)), justify="right",
                         overflow="fold")
    for r in board:
        table.add_row(r.segmenter + (" !" if r.status != "ok" else ""), r.model,
                      *(format_value(c, r.get(c), unit=False) for c in cols))
    buf = io.StringIO()
    Console(file=buf, width=width, color_system="standard" if color else None,
            force_terminal=color, highlight=False).print(table)
    foot = ["Not ranked: no frame of any sequence has a true TTC (no ground truth), so no "
            "error is measured and no pair is best. The forecasts are in predictions.csv.",
            legend(cols) + "."]
    return buf.getvalue() + "".join(textwrap.fill(line, width) + "\n" for line in foot)


def terminal_width() -> int:
    """:data:`WIDTH`, or the terminal's width when stdout is a narrower terminal."""
    import shutil
    import sys

    if not sys.stdout.isatty():
        return WIDTH
    return min(WIDTH, shutil.get_terminal_size((WIDTH, 24)).columns)

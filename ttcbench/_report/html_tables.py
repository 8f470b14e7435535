"""The tables of ``report.html``: CSV rows as sortable HTML, numbers as people read them.

Every number cell carries its exact value in ``data-v`` (what the page sorts by) and shows
it as :func:`~ttcbench._report.display.format_value` formats it (3 significant figures, units,
percent). Every text is escaped.
"""

from __future__ import annotations

import csv
import html
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from ttcbench._files import read_number
from ttcbench._report.display import format_value, header
from ttcbench._score.metrics import METRICS

__all__ = ["TEXT_COLUMNS", "html_table", "read_csv"]

#: columns that hold text, not numbers
TEXT_COLUMNS = frozenset({"rank", "rank_range", "segmenter", "model", "policy", "status", "run",
                          "created", "segmenter_distribution", "model_distribution"})
_DESCRIPTION = {m.name: f"{m.name}: {m.description}" for m in METRICS}


def read_csv(path: Path) -> tuple[list[str], list[dict[str, str]]]:
    """A CSV's columns and rows (none when the file is absent)."""
    if not path.is_file():
        return [], []
    with path.open(newline="", encoding="utf-8") as fh:
        reader = csv.DictReader(fh)
        return list(reader.fieldnames or []), list(reader)


def _sort_key(v: float) -> str:
    return "" if math.isnan(v) else ("Infinity" if v > 0 else "-Infinity") if math.isinf(v) \
        else repr(v)


def _td(col: str, row: Mapping[str, Any], shown: Mapping[str, tuple[str, float]]) -> str:
    if col in shown:
        text, v = shown[col]
        return f'<td class="num" data-v="{_sort_key(v)}">{text}</td>'
    raw = row.get(col)
    not_a_number = isinstance(raw, str) and raw != "" and math.isnan(read_number(raw))
    if col in TEXT_COLUMNS or not_a_number:
        return f'<td class="text">{html.escape("" if raw is None else str(raw))}</td>'
    v = float(raw) if isinstance(raw, (int, float)) else read_number(raw)
    return f'<td class="num" data-v="{_sort_key(v)}">{html.escape(format_value(col, v))}</td>'


def html_table(rows: Sequence[Mapping[str, Any]], columns: Sequence[str], table_id: str, *,
               heads: Mapping[str, str] | None = None, short: bool = True,
               shown: Sequence[Mapping[str, tuple[str, float]]] | None = None) -> str:
    """A sortable table of CSV rows.

    ``heads`` renames columns; ``short`` uses the metrics' short labels and units (else the
    columns' names, as in the CSV), the definitions in the headers' tooltips; ``shown``
    holds per row the cells that are composed (a value with its interval, a rank range):
    their HTML, already escaped, and the number they sort by.
    """
    heads = heads or {}
    cells = []
    for c in columns:
        kind = "text" if c in TEXT_COLUMNS else "num"
        title = _DESCRIPTION.get(c, c)
        text = heads.get(c) or (header(c, short=True) if short else c)
        cells.append(f'<th class="{kind}" title="{html.escape(title)}">{html.escape(text)}</th>')
    body = ["<tr>" + "".join(_td(c, row, shown[i] if shown else {}) for c in columns) + "</tr>"
            for i, row in enumerate(rows)]
    return (f'<table class="sortable" id="{html.escape(table_id)}"><thead><tr>'
            + "".join(cells) + "</tr></thead><tbody>\n" + "\n".join(body) + "</tbody></table>")

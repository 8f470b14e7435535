"""Numbers as a person reads them: 3 significant figures, units, ratios as percent.

One place for the terminal summary and ``report.html`` (the CSVs keep full precision). A
ratio reads as percent (``3.06 %``); an error ratio above 10 (a forecast ten times off) reads
``>10x``, because its digits mean nothing more than "useless"; microseconds above 1,000 read
as milliseconds; an infinite value reads as its metric says (``never``); a missing one as ``-``.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from ttcbench._score import metrics as _metrics

if TYPE_CHECKING:
    from ttcbench._score.board import BoardRow

__all__ = ["UNIT_TEXT", "composed", "format_number", "format_value", "header", "legend"]

#: the unit as a column header shows it (counts show none)
UNIT_TEXT = {"ratio": "%", "frames": "frames", "s": "s", "us": "ms", "1/min": "/min"}
#: an error ratio above this reads ">10x"
_USELESS = 10.0


def format_number(v: float, digits: int = 3) -> str:
    """``v`` to ``digits`` significant figures, without an exponent (``12300``, ``0.0306``)."""
    if v == 0 or not math.isfinite(v):
        return "0" if v == 0 else str(v)
    exponent = math.floor(math.log10(abs(v)))
    decimals = digits - 1 - exponent
    if decimals > 0 and abs(round(v, decimals)) >= 10 ** (exponent + 1):
        decimals -= 1  # 9.996 rounds up to 10.0, not 10.00
    if decimals <= 0:
        return f"{round(v, decimals):.0f}"
    return f"{v:.{decimals}f}"


def format_value(name: str, value: Any, *, unit: bool = True) -> str:
    """The text of metric ``name``'s ``value`` (with its unit unless ``unit`` is False)."""
    if value is None or isinstance(value, str):
        return value or "-"
    v = float(value)
    if math.isnan(v):
        return "-"
    if math.isinf(v):
        return _metrics.inf_text(name)
    m = _find(name)
    if m is None:  # a column that is no metric: a count such as ``sequences``, or a number
        return f"{v:.0f}" if v.is_integer() else format_number(v)
    if m.count:
        return f"{v:.0f}"
    if m.unit == "ratio":
        if not m.higher_is_better and v > _USELESS:
            return ">10x"
        return format_number(100 * v) + (" %" if unit else "")
    if m.unit == "us":
        return format_number(v / 1000) + (" ms" if unit else "")
    suffix = {"frames": " fr", "s": " s", "1/min": "/min"}.get(m.unit, "")
    return format_number(v) + (suffix if unit else "")


def composed(row: BoardRow, name: str, *, unit: bool = True) -> tuple[str, str]:
    """Metric ``name`` of a board row as every output shows it: the value, and its interval.

    The interval reads ``[lo, hi]`` without units ("" when the row has none): the one place
    where "value [lo, hi]" is composed.
    """
    iv = row.interval(name)
    text = format_value(name, row.value(name), unit=unit)
    if iv is None:
        return text, ""
    lo, hi = (format_value(name, v, unit=False) for v in iv)
    return text, f"[{lo}, {hi}]"


def header(name: str, *, short: bool = False) -> str:
    """A column header: the metric's name (``short``: its label) and the unit it reads in."""
    m = _find(name)
    if m is None:
        return name
    text = (m.label or m.name) if short else m.name
    return text if m.count else f"{text} ({UNIT_TEXT.get(m.unit, m.unit)})"


def _find(name: str) -> _metrics.Metric | None:
    return next((m for m in _metrics.METRICS if m.name == name), None)


def legend(names: list[str]) -> str:
    """``RTE 1-3 s = rte_median_1_3s, ...``: the columns a short header stands for."""
    parts = []
    for name in names:
        m = _find(name)
        if m is not None and m.label:
            scaled = " in ms" if m.unit == "us" else ""
            parts.append(f"{m.label} = {m.name}{scaled}")
    return "; ".join(parts)

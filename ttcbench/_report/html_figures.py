"""The headline of ``report.html``: a forest plot of the best pairs and a heat map.

Both are drawn here as plain SVG and HTML (vector, crisp at any zoom, no plotting library,
no network): the forest plot shows the ranking metric of the best rows with its bootstrap
interval on one linear axis; the heat map shows the metric for every segmenter x model, each
cell coloured by its place in the order of the values (green the best, red the worst).
"""

from __future__ import annotations

import html
import math
from collections.abc import Mapping, Sequence

from ttcbench._files import read_number
from ttcbench._report.display import format_number, format_value
from ttcbench._score.metrics import METRICS

__all__ = ["forest_svg", "heat_map", "higher_is_better"]

_ROW_PX, _LABEL_PX, _PLOT_PX, _VALUE_PX = 22, 340, 400, 150


def higher_is_better(name: str) -> bool:
    """Whether a larger value of metric ``name`` is better (a rate of success)."""
    return next((m.higher_is_better for m in METRICS if m.name == name), False)


def _scale(name: str) -> tuple[float, str]:
    """How the axis reads a metric: ratios in percent."""
    unit = next((m.unit for m in METRICS if m.name == name), "")
    return (100.0, "%") if unit == "ratio" else (1.0, unit)


def _ticks(hi: float) -> list[float]:
    """About five round ticks from 0 to ``hi``."""
    if hi <= 0:
        return [0.0]
    step = 10 ** math.floor(math.log10(hi / 5))
    for mult in (1, 2, 5, 10):
        if hi / (step * mult) <= 6:
            step *= mult
            break
    return [i * step for i in range(int(hi / step) + 1)]


def forest_svg(rows: Sequence[Mapping[str, str]], ranked_by: str, top: int = 12) -> str:
    """The best ``top`` rows' ``ranked_by`` with its interval, as an inline SVG ('' if none)."""
    shown = [r for r in rows if math.isfinite(read_number(r.get(ranked_by)))][:top]
    if not shown:
        return ""
    factor, unit = _scale(ranked_by)
    values = [(read_number(r.get(ranked_by)), read_number(r.get(f"{ranked_by}_ci_lo")),
               read_number(r.get(f"{ranked_by}_ci_hi"))) for r in shown]
    finite = [x for v in values for x in v if math.isfinite(x)]
    top_value = max(finite) * factor * 1.05 or 1.0
    ticks = _ticks(top_value)
    span = max(ticks[-1], top_value)
    height = _ROW_PX * (len(shown) + 2)
    width = _LABEL_PX + _PLOT_PX + _VALUE_PX

    def x(v: float) -> float:
        return _LABEL_PX + _PLOT_PX * min(max(v * factor / span, 0.0), 1.0)

    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" class="forest" width="{width}" '
             f'height="{height}" viewBox="0 0 {width} {height}" role="img" aria-label="'
             f'{html.escape(ranked_by)} of the best pairs with their intervals">']
    for t in ticks:
        xt = _LABEL_PX + _PLOT_PX * t / span
        parts.append(f'<line x1="{xt:.1f}" y1="4" x2="{xt:.1f}" y2="{height - 18}" '
                     'stroke="#ddd"/>')
        parts.append(f'<text x="{xt:.1f}" y="{height - 4}" text-anchor="middle" '
                     f'class="tick">{format_number(t, 2) if t else "0"}</text>')
    parts.append(f'<text x="{_LABEL_PX + _PLOT_PX}" y="{height - 4}" text-anchor="end" '
                 f'class="tick">{html.escape(unit)}</text>')
    for i, (row, (v, lo, hi)) in enumerate(zip(shown, values, strict=True)):
        y = _ROW_PX * (i + 1)
        label = f"{row.get('rank_range') or row.get('rank', '')}  {row.get('segmenter', '')} / " \
                f"{row.get('model', '')}"
        parts.append(f'<text x="{_LABEL_PX - 8}" y="{y + 4}" text-anchor="end">'
                     f'{html.escape(label[:56])}</text>')
        if math.isfinite(lo) and math.isfinite(hi):
            parts.append(f'<line x1="{x(lo):.1f}" y1="{y}" x2="{x(hi):.1f}" y2="{y}" '
                         'stroke="#446" stroke-width="2"/>')
        parts.append(f'<circle cx="{x(v):.1f}" cy="{y}" r="4.5" fill="#c33"/>')
        ci = (f" [{format_value(ranked_by, lo, unit=False)}, "
              f"{format_value(ranked_by, hi, unit=False)}]") if math.isfinite(lo) else ""
        parts.append(f'<text x="{_LABEL_PX + _PLOT_PX + 8}" y="{y + 4}">'
                     f'{html.escape(format_value(ranked_by, v) + ci)}</text>')
    parts.append("</svg>")
    return "".join(parts)


def _colour(share: float) -> str:
    """Green (0, the best) through yellow to red (1, the worst)."""
    share = min(max(share, 0.0), 1.0)
    hue = 120 * (1 - share)
    return f"hsl({hue:.0f}, 65%, 78%)"


def _breakable(label: str) -> str:
    """A label that wraps at its word boundaries only: after '-', before '(' and after ','.

    (Headers broke mid-word, ``inverse-kal / man``.)
    """
    text = html.escape(label)
    return text.replace("(", "<wbr>(").replace(",", ",<wbr>").replace("=", "=<wbr>")


def heat_map(rows: Sequence[Mapping[str, str]], ranked_by: str) -> str:
    """A sortable table: segmenters down, models across, ``ranked_by`` in each cell."""
    best: dict[tuple[str, str], float] = {}
    for r in rows:  # a merged board may hold a pair twice: its best row (rows are ranked)
        best.setdefault((r.get("segmenter", ""), r.get("model", "")), read_number(r.get(ranked_by)))
    segs = list(dict.fromkeys(k[0] for k in best))
    models = list(dict.fromkeys(k[1] for k in best))
    if len(segs) * len(models) < 2:
        return ""
    order = sorted(v for v in best.values() if math.isfinite(v))
    flip = higher_is_better(ranked_by)

    def cell(v: float) -> str:
        if not math.isfinite(v):
            return f'<td class="num" data-v="">{html.escape(format_value(ranked_by, v))}</td>'
        # the colour is the value's place among the pairs: one failure off the scale would
        # otherwise paint every other cell the same green
        share = order.index(v) / (len(order) - 1) if len(order) > 1 else 0.0
        colour = _colour(1 - share if flip else share)
        return (f'<td class="num heat" data-v="{v!r}" style="background:{colour}">'
                f"{html.escape(format_value(ranked_by, v))}</td>")

    head = '<th class="text">segmenter \\ model</th>' + "".join(
        f'<th class="num">{_breakable(m)}</th>' for m in models)
    body = "\n".join(f'<tr><td class="text">{html.escape(s)}</td>'
                     + "".join(cell(best.get((s, m), math.nan)) for m in models) + "</tr>"
                     for s in segs)
    return (f'<table class="sortable heatmap" id="heatmap"><thead><tr>{head}</tr></thead>'
            f"<tbody>\n{body}</tbody></table>")

"""``report.html``: the run in one self-contained page (Jinja2; plots embedded, no network).

The sortable leaderboard with rank ranges and the ranking metric's interval, the warnings and
segmenter tables, the summary plots, a section per sequence with its figures and measured-box
thumbnails, and the run's provenance. Written with every run, by ``ttcbench report`` and by
``ttcbench leaderboard``.
"""

from __future__ import annotations

import base64
import csv
import html
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ttcbench._files import atomic_write_text, fmt
from ttcbench._record import RunRecord

__all__ = ["write_report_html"]

_SUMMARY = (("rte_vs_lead.png", "median relative TTC error against the true TTC"),
            ("calibration.png", "interval calibration: covered share against nominal level"),
            ("leaderboard.png", "the ranking metric per row"))
_TEXT = {"rank", "rank_range", "segmenter", "model", "policy", "status", "run", "created",
         "segmenter_distribution", "model_distribution"}


def _uri(path: Path) -> str:
    kind = "jpeg" if path.suffix.lower() in (".jpg", ".jpeg") else "png"
    return f"data:image/{kind};base64," + base64.b64encode(path.read_bytes()).decode("ascii")


def _read(path: Path) -> tuple[list[str], list[dict[str, str]]]:
    if not path.is_file():
        return [], []
    with path.open(newline="", encoding="utf-8") as fh:
        reader = csv.DictReader(fh)
        return list(reader.fieldnames or []), list(reader)


def _cell(text: str | None) -> str:
    """A CSV value as shown: numbers to 4 significant digits, blank as '-'."""
    if text in (None, ""):
        return "-"
    try:
        value = float(str(text))
    except ValueError:
        return html.escape(str(text))
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return fmt(float(f"{value:.4g}"), 4)


def _table(rows: Sequence[dict[str, str]], columns: Sequence[str], table_id: str,
           heads: dict[str, str] | None = None) -> str:
    """An HTML table of CSV rows (escaped); ``heads`` renames columns."""
    heads = heads or {}
    head = "".join(f'<th class="{"text" if c in _TEXT else "num"}">'
                   f"{html.escape(heads.get(c, c))}</th>" for c in columns)
    body = ["<tr>" + "".join(f'<td class="{"text" if c in _TEXT else "num"}">'
                             f"{row[c] if c.startswith('_') else _cell(row.get(c))}</td>"
                             for c in columns) + "</tr>" for row in rows]
    return (f'<table class="sortable" id="{table_id}"><thead><tr>{head}</tr></thead><tbody>'
            + "\n".join(body) + "</tbody></table>")


def _leaderboard(out_dir: Path, ranked_by: str) -> str:
    fields, rows = _read(out_dir / "leaderboard.csv")
    for r in rows:
        shown = _cell(r.get(ranked_by))
        lo, hi = r.get(f"{ranked_by}_ci_lo"), r.get(f"{ranked_by}_ci_hi")
        if lo and hi:
            shown += f" [{_cell(lo)}, {_cell(hi)}]"
        r["_ranked"] = shown
        r["_rank"] = html.escape(r.get("rank_range") or r.get("rank") or "")
    skip = {"rank", "rank_range", "segmenter", "model", ranked_by}
    columns = ["_rank", "segmenter", "model", "_ranked",
               *(c for c in fields if c not in skip and "_ci_" not in c)]
    return _table(rows, columns, "leaderboard", {"_rank": "rank", "_ranked": ranked_by})


def _sequences(out_dir: Path, record: RunRecord) -> list[dict[str, Any]]:
    plots = out_dir / "plots"
    out = []
    for info in record.sequences:
        seq = info.name
        images = sorted(p for p in plots.glob(f"{seq}__*") if p.suffix in (".png", ".jpg"))
        fps = "?" if info.fps is None else info.fps
        out.append({"name": seq, "info": f"source {info.plugin or '?'}, scenario "
                    f"{info.scenario}, {fps} fps",
                    "images": [(p.stem.replace("__", " / "), _uri(p)) for p in images]})
    return out


def _provenance(record: RunRecord) -> list[tuple[str, str]]:
    machine = record.machine
    rows = [("created", record.created),
            ("git revision", record.git_revision or ""),
            ("machine", f"{machine.platform} ({machine.cores} cores)" if machine else ""),
            ("merged from", ", ".join(record.merged_from or [])),
            *((f"version of {k}", str(v)) for k, v in sorted(record.versions.items()))]
    return [(k, v) for k, v in rows if v]


def write_report_html(out_dir: Path, record: RunRecord) -> Path:
    """Write ``out_dir/report.html`` from the run's tables, plots and ``record`` (run.json)."""
    import jinja2

    env = jinja2.Environment(loader=jinja2.PackageLoader("ttcbench._score", "templates"),
                             autoescape=jinja2.select_autoescape(["html", "j2"]))
    ranked_by = record.ranked_by
    plots = out_dir / "plots"
    warn_fields, warn_rows = _read(out_dir / "warnings.csv")
    seg_fields, seg_rows = _read(out_dir / "segmenters.csv")
    level = float(record.metrics.get("ci_level", 0.95))
    page = env.get_template("report.html.j2").render(
        name=record.name or out_dir.name, description=record.description,
        ranked_by=ranked_by, ci_percent=f"{level * 100:g}", notes=list(record.notes),
        tables={"leaderboard": _leaderboard(out_dir, ranked_by),
                "warnings": _table(warn_rows, warn_fields, "warnings") if warn_rows else "",
                "segmenters": _table(seg_rows, seg_fields, "segmenters") if seg_rows else ""},
        summary=[(title, _uri(plots / name)) for name, title in _SUMMARY
                 if (plots / name).is_file()],
        sequences=_sequences(out_dir, record), provenance=_provenance(record))
    path = out_dir / "report.html"
    atomic_write_text(path, page)
    return path

"""``report.html``: the run in one self-contained page (Jinja2; figures embedded, no network).

First the answer (the best pairs as a forest plot of the ranking metric with its intervals,
and a segmenter x model heat map of it), then the compact leaderboard (filterable; every
column behind a toggle), the warning and segmenter tables, the summary plots, a section per
sequence with its figures and measured-box thumbnails, and the run's provenance, under a
table of contents. Every table sorts by a click on a header. Written with every run, by
``ttcbench report`` and by ``ttcbench leaderboard``.
"""

from __future__ import annotations

import base64
import html
import math
from pathlib import Path
from typing import Any

from ttcbench._files import atomic_write_text
from ttcbench._record import RunRecord
from ttcbench._report.display import composed, format_value, legend
from ttcbench._report.html_figures import forest_svg, heat_map, higher_is_better
from ttcbench._report.html_tables import html_table, read_csv
from ttcbench._score.board import Board, BoardRow, read_board
from ttcbench._score.metrics import shown_in

__all__ = ["write_report_html"]

_SUMMARY = (("rte_vs_lead.png", "median relative TTC error against the true TTC, best pairs"),
            ("calibration.png", "interval calibration: covered share against nominal level"),
            ("leaderboard.png", "the ranking metric per row"))


def _uri(path: Path) -> str:
    kind = "jpeg" if path.suffix.lower() in (".jpg", ".jpeg") else "png"
    return f"data:image/{kind};base64," + base64.b64encode(path.read_bytes()).decode("ascii")


def _composed(row: BoardRow, ranked_by: str) -> dict[str, tuple[str, float]]:
    """The rank range and the ranking metric with its interval, as the tables show them."""
    value, interval = composed(row, ranked_by)
    text = html.escape(value)
    if interval:
        text += f' <span class="ci">{html.escape(interval)}</span>'
    return {"rank": (html.escape(row.rank_range or str(row.rank)), float(row.rank)),
            ranked_by: (text, row.value(ranked_by))}


def _boards(board: Board) -> tuple[str, str, list[str]]:
    """The compact board, the full board and the compact board's metrics."""
    ranked_by = board.ranked_by
    fields, rows = board.columns(shown_in("intervals")), list(board)
    if not board.ranked:  # nothing scored: the truth-free columns, no rank
        metrics = list(shown_in("unscored"))
        rest = [c for c in fields if c not in ("rank", "rank_range", "segmenter", "model")
                and "_ci_" not in c]
        return (html_table(rows, ["segmenter", "model", *metrics], "leaderboard"),
                html_table(rows, ["segmenter", "model", *rest], "leaderboard-all",
                           short=False), metrics)
    shown = [_composed(r, ranked_by) for r in rows]
    key = [c for c in ("rank", "segmenter", "model") if c in fields]
    metrics = [c for c in shown_in("terminal") if c != ranked_by and c in fields]
    status = ["status"] if any(r.get("status") not in ("", "ok", None) for r in rows) else []
    compact = html_table(rows, [*key, ranked_by, *metrics, *status], "leaderboard",
                         shown=shown)
    rest = [c for c in fields if c not in (*key, ranked_by, "rank_range") and "_ci_" not in c]
    full = html_table(rows, [*key, ranked_by, *rest], "leaderboard-all", shown=shown,
                      short=False)
    return compact, full, [ranked_by, *metrics]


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


def _table_of(out_dir: Path, name: str, table_id: str) -> str:
    fields, rows = read_csv(out_dir / name)
    return html_table(rows, fields, table_id) if rows else ""


def _best(board: Board, split: str = "") -> str:
    """One sentence: the best pair, on which split, how many share its place, the cheapest."""
    if not board:
        return ""
    if not board.ranked:
        return ("Not ranked: no frame of any sequence has a true TTC (no ground truth), so no "
                "error is measured and no pair is best; the board shows each pair's "
                "forecasts, detections and cost.")
    ranked_by, first = board.ranked_by, board[0]
    tied = [r for r in board if r.status == "ok" and r.rank_range.split("-")[0] == "1"]
    value = format_value(ranked_by, first.value(ranked_by))
    more = ""
    if len(tied) > 1:
        costs = [r for r in tied if math.isfinite(r.value("us_per_frame"))]
        cheap = min(costs, key=lambda r: r.value("us_per_frame")) if costs else None
        more = (f"; {len(tied) - 1} more pair(s) share rank 1 within the intervals"
                + (f": the cheapest of the {len(tied)} is {cheap.segmenter} / {cheap.model} "
                   f"({format_value('us_per_frame', cheap.value('us_per_frame'))} a frame)"
                   if cheap is not None else ""))
    dev = first.dev.get(f"dev_{ranked_by}", math.nan)
    beside = (f" (dev split: {format_value(ranked_by, dev)})" if not math.isnan(dev) else "")
    return (f"Best{split}: {first.segmenter} / {first.model}, {ranked_by} "
            f"{value}{beside}{more}.")


#: fewer scenarios than this make every interval wide: the page says so
FEW_SCENARIOS = 5


def _few_scenarios(record: RunRecord, board: Board) -> str:
    """A note when the ranking rests on fewer than :data:`FEW_SCENARIOS` scenarios."""
    # the scenarios the board is scored on: its split's
    scenarios = {s.scenario for s in record.sequences if s.split == board.split} or \
        {s.scenario for s in record.sequences}
    if not board.ranked or len(scenarios) >= FEW_SCENARIOS:
        return ""
    return (f"A small sample: {len(scenarios)} scenario(s) on the {board.split} split. The "
            "intervals resample scenarios, "
            "so they are wide (or absent with one) and ranks overlap; more scenarios (seeds "
            "or footage) give a sharper verdict.")


def _no_warning_needed(board: Board) -> bool:
    """No scene of the run requires a warning: its warning table can only count alarms."""
    required = [r.value("warnings_required") for r in board]
    return bool(required) and all(not v > 0 for v in required)


def _split_of(record: RunRecord) -> str:
    """' on the test split', ' on the dev split' (no test data), or '' (no split declared)."""
    splits = {s.split for s in record.sequences}
    if splits == {"dev"}:
        return " on the dev split"
    return " on the test split" if "dev" in splits else ""


def write_report_html(out_dir: Path, record: RunRecord, board: Board | None = None) -> Path:
    """Write ``out_dir/report.html`` from the run's board, plots and ``record`` (run.json).

    ``board``: the run's board (default: read back from its ``metrics.json``).
    """
    import jinja2

    env = jinja2.Environment(loader=jinja2.PackageLoader("ttcbench._report", "templates"),
                             autoescape=jinja2.select_autoescape(["html", "j2"]))
    board = read_board(out_dir) if board is None else board
    ranked_by = board.ranked_by
    plots = out_dir / "plots"
    compact, full, columns = _boards(board)
    level = float(record.metrics.get("ci_level", 0.95))
    tables = {"leaderboard": compact, "leaderboard_all": full,
              "warnings": _table_of(out_dir, "warnings.csv", "warnings"),
              "segmenters": _table_of(out_dir, "segmenters.csv", "segmenters")}
    page = env.get_template("report.html.j2").render(
        name=record.name or out_dir.name, description=record.description,
        ranked_by=ranked_by, better="higher" if higher_is_better(ranked_by) else "lower",
        ci_percent=f"{level * 100:g}", notes=list(record.notes),
        best=_best(board, _split_of(record)), few=_few_scenarios(record, board),
        ranked=board.ranked, forest=forest_svg(board, ranked_by) if board.ranked else "",
        heat=heat_map(board, ranked_by) if board.ranked else "", legend=legend(columns),
        tables=tables, quiet_warnings=_no_warning_needed(board),
        summary=[(title, _uri(plots / name)) for name, title in _SUMMARY
                 if (plots / name).is_file()],
        sequences=_sequences(out_dir, record), provenance=_provenance(record))
    path = out_dir / "report.html"
    atomic_write_text(path, page)
    return path

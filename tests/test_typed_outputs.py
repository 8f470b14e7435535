"""metrics.json, summary.txt and the CSVs' two kinds of empty: never (inf) and n/a (blank)."""

import csv
import json
import math
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ttcbench._files import fmt
from ttcbench._score.board import Board, BoardRow, read_board, write_board
from ttcbench._score.metrics import METRICS, metric_names

from .conftest import run_cli, short_scene, write_config


def test_fmt_writes_inf_as_inf_and_nan_as_blank():
    assert fmt(math.inf) == "inf" and fmt(-math.inf) == "-inf"
    assert fmt(math.nan) == "" and fmt(None) == "" and fmt(0.1234567) == "0.123457"


def test_metrics_json_types_every_value_and_declares_every_metric():
    row = {"rank": 1.0, "rank_range": "1-2", "segmenter": "color", "model": "imm",
           "status": "ok", "rte_median": 0.03, "convergence_frames": math.inf,
           "rte_median_1_3s": math.nan, "rte_median_ci_lo": 0.01, "rte_median_ci_hi": 0.05}
    doc = Board((BoardRow.from_columns(row),), "rte_median").document()
    json.dumps(doc, allow_nan=False)  # strict JSON: no NaN or Infinity tokens
    (out,) = doc["rows"]
    assert out["rank"] == 1 and out["rank_range"] == "1-2"
    assert out["metrics"]["rte_median"] == 0.03
    assert out["metrics"]["convergence_frames"] == "inf"  # never
    assert out["metrics"]["rte_median_1_3s"] is None  # not applicable
    assert out["intervals"] == {"rte_median": [0.01, 0.05]}
    assert set(doc["metrics"]) == {m.name for m in METRICS}
    assert doc["metrics"]["iou_median"]["higher_is_better"] is True


_VALUES = st.one_of(st.floats(allow_nan=True, allow_infinity=True, width=64),
                    st.integers(-10**6, 10**6).map(float))


@settings(max_examples=40, deadline=None)
@given(rows=st.lists(st.tuples(st.text(min_size=1, max_size=12), st.text(min_size=1, max_size=12),
                               st.dictionaries(st.sampled_from(metric_names()), _VALUES),
                               st.booleans(), st.floats(allow_nan=True)), max_size=4),
       has_dev=st.booleans())
def test_a_board_comes_back_from_metrics_json_as_it_was_written(tmp_path_factory, rows,
                                                                   has_dev):
    def same(a: float, b: float) -> bool:
        return (math.isnan(a) and math.isnan(b)) or a == b

    board = Board(tuple(
        BoardRow(seg, model, "ok" if ok else "failed on 1 of 2 sequences (x: boom)", i,
                 f"{i}-{i + 1}", 3, metrics=values,
                 intervals={n: (v, v) for n, v in values.items()},
                 dev={"dev_rte_median": gap, "gap": gap} if has_dev else {},
                 provenance={"run": seg})
        for i, (seg, model, values, ok, gap) in enumerate(rows, 1)),
        "rte_median", ("a note",), split="dev" if has_dev else "test", has_dev=has_dev)
    folder = tmp_path_factory.mktemp("board")
    write_board(folder, board)
    back = read_board(folder)
    assert (back.ranked_by, back.notes, back.split, back.has_dev) == \
        (board.ranked_by, board.notes, board.split, board.has_dev)
    for a, b in zip(board, back, strict=True):
        assert (a.segmenter, a.model, a.status, a.rank, a.rank_range, a.sequences,
                dict(a.provenance)) == (b.segmenter, b.model, b.status, b.rank,
                                        b.rank_range, b.sequences, dict(b.provenance))
        assert set(a.metrics) == set(b.metrics) and set(a.dev) == set(b.dev)
        assert all(same(a.metrics[n], b.metrics[n]) for n in a.metrics)
        assert all(same(x, y) for n in a.intervals
                   for x, y in zip(a.intervals[n], b.intervals[n], strict=True))
        assert all(same(a.dev[k], b.dev[k]) for k in a.dev)


def test_a_foreign_metrics_json_is_one_line(tmp_path: Path):
    from ttcbench.errors import DataError

    (tmp_path / "metrics.json").write_text('{"format": 9, "rows": []}')
    with pytest.raises(DataError, match="format 9"):
        read_board(tmp_path)
    with pytest.raises(DataError, match="not a finished run"):
        read_board(tmp_path / "nothing")


def test_a_run_writes_metrics_json_and_summary_txt_that_agree_with_the_csv(tmp_path: Path):
    cfg = write_config(tmp_path / "c.yaml", {
        "name": "typed", "segmenters": ["saturated"], "models": ["inverse-line", "twopoint"],
        "sequences": [{"name": f"s{i}", "synthetic": short_scene(seed=i, frames=30)}
                      for i in range(2)]})
    out = tmp_path / "out"
    res = run_cli("run", str(cfg), "--out", str(out), "--no-plots")
    assert res.returncode == 0, res.stderr
    doc = json.loads((out / "metrics.json").read_text())
    with (out / "leaderboard.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert [(r["segmenter"], r["model"]) for r in rows] == \
        [(r["segmenter"], r["model"]) for r in doc["rows"]]
    for csv_row, row in zip(rows, doc["rows"], strict=True):
        for name, value in row["metrics"].items():
            text = csv_row[name]
            if value is None:
                assert text == "", name
            elif value == "inf":
                assert text == "inf", name
            else:
                assert float(text) == pytest.approx(value, rel=1e-5), name
    board = read_board(out)  # the one reader: the same rows, values as numbers
    assert [(r.segmenter, r.model) for r in board] == [(r["segmenter"], r["model"]) for r in rows]
    summary = (out / "summary.txt").read_text()
    assert summary.splitlines()[0] in res.stdout  # the same table as the terminal's
    assert max(map(len, summary.splitlines())) <= 100


def test_the_headline_names_the_cheapest_of_the_pairs_sharing_rank_1():
    from ttcbench._report.html import _best, _no_warning_needed
    from ttcbench._score.board import Board, BoardRow

    def row(seg, rank, rng, cost, required=0.0):
        return BoardRow(seg, "imm", rank=rank, rank_range=rng, metrics={
            "rte_median_1_3s": 0.1 * rank, "us_per_frame": cost,
            "warnings_required": required})

    board = Board((row("a", 1, "1-3", 900.0), row("b", 2, "1-3", 300.0),
                   row("c", 3, "1-3", 600.0), row("d", 4, "4", 100.0)), "rte_median_1_3s")
    line = _best(board)
    assert line.startswith("Best: a / imm")
    assert "2 more pair(s) share rank 1" in line and "the cheapest of the 3 is b / imm" in line
    assert _no_warning_needed(board)
    assert not _no_warning_needed(Board((row("a", 1, "1", 1.0, required=2.0),), "rte_median"))


def test_a_pair_that_does_not_forecast_is_never_the_best_warner(host, tmp_path, monkeypatch):
    """A broken measurement (100 % TTC error) 'warned' from frame 0 and topped the table."""
    from ttcbench._report import warning_tables
    from ttcbench._run.options import ExecOptions
    from ttcbench._run.resolve import parse_config
    from ttcbench._run.runner import run
    from ttcbench._score.frames import ttc_warnings

    from .conftest import short_scene

    cfg = parse_config({"name": "w", "segmenters": ["saturated"],
                        "models": ["inverse-line", "twopoint"],
                        "sequences": [{"name": "a", "synthetic": short_scene(frames=40)}]}, host)
    cells = run(cfg, tmp_path, ExecOptions(plots=False)).cells
    warn = {"p": {k: ttc_warnings(c, 2.0) for k, c in cells.items()}}
    real = warning_tables._ttc_error
    monkeypatch.setattr(warning_tables, "_ttc_error", lambda mine, options: 1.0 if mine and
                        mine[0].key.model == "inverse-line" else real(mine, options))
    rows = warning_tables.build_warnings(cells, cfg.metrics, ["saturated"],
                                         ["inverse-line", "twopoint"], warn, ["p"])
    assert [r["model"] for r in rows] == ["twopoint", "inverse-line"]
    assert rows[1]["status"].startswith("median TTC error 100 %: its warnings are not")

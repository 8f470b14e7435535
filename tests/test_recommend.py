"""ttcbench recommend: the pair whose rank holds up over several finished runs."""

import json
from pathlib import Path

import pytest

from ttcbench._cli import main
from ttcbench._finished.recommend import recommend, suite_board
from ttcbench._score.board import Board, BoardRow, write_board


def _write(folder: Path, rows: list[BoardRow]) -> None:
    write_board(folder, Board(tuple(rows), "rte_median"))


def _run(folder: Path, name: str, rows: list[tuple[str, str, float, str]]) -> Path:
    folder.mkdir()
    (folder / "run.json").write_text(json.dumps({"format": 2, "name": name,
                                                      "ranked_by": "rte_median"}))
    _write(folder, [BoardRow(seg, model, status, i, str(i), metrics={"rte_median": v})
                    for i, (seg, model, v, status) in
                    enumerate(sorted(rows, key=lambda r: r[2]), 1)])
    return folder


def test_the_mean_rank_over_the_common_pairs_wins(tmp_path, capsys):
    a = _run(tmp_path / "a", "rendered", [("c", "x", 0.01, "ok"), ("c", "y", 0.02, "ok"),
                                          ("k", "x", 0.03, "ok"), ("only-a", "x", 0.0, "ok")])
    b = _run(tmp_path / "b", "real", [("c", "x", 0.5, "ok"), ("c", "y", 0.1, "ok"),
                                      ("k", "x", 0.2, "ok")])
    c = _run(tmp_path / "c", "drive", [("c", "x", 0.3, "ok"), ("c", "y", 0.2, "ok"),
                                       ("k", "x", 0.1, "failed on 1 of 2 sequences")])
    rows = recommend([suite_board(p) for p in (a, b, c)])
    # only-a is not everywhere, k/x failed somewhere; c/y: ranks 2, 1, 1 beats c/x: 1, 2, 2
    assert [(s.segmenter, s.model, s.ranks) for s in rows] == [("c", "y", (2, 1, 1)),
                                                               ("c", "x", (1, 2, 2))]
    out = tmp_path / "rec.md"
    assert main(["recommend", str(a), str(b), str(c), "--out", str(out)]) == 0
    assert "| 1 | c | y | 1.33 |" in capsys.readouterr().out
    assert "rendered: rank (rte_median)" in out.read_text()


def test_a_folder_that_is_not_a_finished_run_is_one_line_exit_2(tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    assert main(["recommend", str(tmp_path / "empty")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "not a finished run" in err


def test_a_board_ranked_by_no_metric_is_refused_with_the_nearest_name(tmp_path):
    run = _run(tmp_path / "a", "x", [("c", "x", 0.1, "ok")])
    doc = json.loads((run / "metrics.json").read_text())
    (run / "metrics.json").write_text(json.dumps({**doc, "ranked_by": "rte_medain"}))
    with pytest.raises(Exception, match="no metric 'rte_medain'; did you mean rte_median"):
        suite_board(run)


@pytest.mark.parametrize(("record", "says"), [
    ({"name": "x", "ranked_by": "rte_median"}, "no 'format'"),
    ({"format": 1, "name": "x", "ranked_by": "rte_median"}, "format 1, this ttcbench reads"),
    ({"format": 2, "name": "x", "ranked_by": "rte_median", "colour": 1}, "unknown key 'colour'"),
    ({"format": 2, "name": "x"}, "missing key 'ranked_by'"),
    ({"format": 2, "name": "x", "ranked_by": "rte_median", "failed": [{"segmenter": "c"}]},
     "missing key 'failed.0.model'"),
])
def test_an_old_or_foreign_run_json_is_one_line_naming_the_field(tmp_path, capsys, record,
                                                                 says):
    run = _run(tmp_path / "a", "x", [("c", "x", 0.1, "ok")])
    (run / "run.json").write_text(json.dumps(record))
    assert main(["recommend", str(run)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and says in err, err


def _ranged(folder: Path, rows: list[tuple[str, str, str, float]], split: str) -> Path:
    """A finished run whose board has rank ranges and costs, its sequences of ``split``."""
    folder.mkdir()
    (folder / "run.json").write_text(json.dumps({
        "format": 2, "name": folder.name, "ranked_by": "rte_median",
        "sequences": [{"name": "s", "label": "s", "scenario": "s", "split": split}]}))
    _write(folder, [BoardRow(seg, model, "ok", i, ranks,
                             metrics={"rte_median": 0.01 * i, "us_per_frame": cost})
                    for i, (seg, model, ranks, cost) in enumerate(rows, 1)])
    return folder


def test_the_cheapest_of_the_pairs_sharing_rank_1_breaks_the_tie_and_dev_only_is_named(tmp_path):
    from ttcbench._finished.recommend import recommendation_markdown

    a = _ranged(tmp_path / "rendered", [("direct", "imm", "1-2", 40000.0),
                                        ("color", "imm", "1-2", 4000.0),
                                        ("keypoints", "imm", "3", 9000.0)], "test")
    b = _ranged(tmp_path / "drive", [("color", "imm", "1-3", 5000.0),
                                     ("direct", "imm", "1-3", 42000.0),
                                     ("keypoints", "imm", "1-3", 9000.0)], "dev")
    boards = [suite_board(a), suite_board(b)]
    text = recommendation_markdown(boards, recommend(boards))
    assert "drive (dev only): rank" in text and "rendered: rank" in text
    assert "Tie-breaker: 2 pairs share rank 1 on every board" in text
    assert "the cheapest is color / imm (4.50 ms a frame)" in text

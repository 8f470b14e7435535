"""Bootstrap intervals, rank ranges and the ranking fallback of the leaderboard."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from ttcbench._cell import COLUMNS, FRAME, TTC_PRED, TTC_TRUE, Cell, CellKey, CellMeta
from ttcbench._score.bootstrap import rank_ranges, replicate_draws
from ttcbench._score.leaderboard import build_leaderboard, ranking_metric
from ttcbench._score.metrics import FALLBACK_RANK, MetricsOptions


def _cell(seq, scenario, model, err, n=40, fps=10.0):
    true = np.linspace(40, 1, n)
    data = {c.name: np.full(n, math.nan) for c in COLUMNS}
    data.update({FRAME.name: np.arange(n, dtype=float), TTC_TRUE.name: true,
                 TTC_PRED.name: true * (1 + err)})
    return Cell(CellKey(seq, "g", model), CellMeta(fps=fps, scenario=scenario), data)


def _cells(errors):
    """Six scenarios x two seeds; each model's relative error per scenario."""
    out = {}
    for model, errs in errors.items():
        for i, e in enumerate(errs):
            for seed in range(2):
                c = _cell(f"sc{i}-s{seed}", f"sc{i}", model, e + 0.001 * seed)
                out[c.key] = c
    return out


def test_draws_are_reproducible_and_with_replacement():
    a, b = replicate_draws(5, 200, seed=3), replicate_draws(5, 200, seed=3)
    assert a.shape == (200, 5) and (a == b).all()
    assert (replicate_draws(5, 200, seed=4) != a).any()
    assert any(len(set(row)) < 5 for row in a.tolist())  # some scenario drawn twice


def test_rank_ranges_tie_what_the_replicates_do_not_separate():
    rng = np.random.default_rng(0)
    clear = [rng.normal(m, 0.01, 500) for m in (0.1, 0.2, 0.3)]
    assert rank_ranges(clear, 1.0, 0.95) == [(1, 1), (2, 2), (3, 3)]
    base = rng.normal(0.1, 0.05, 500)
    close = [base, base + rng.normal(0, 0.05, 500), base + 0.5]
    assert rank_ranges(close, 1.0, 0.95) == [(1, 2), (1, 2), (3, 3)]
    # higher is better: the signs flip
    assert rank_ranges(clear, -1.0, 0.95) == [(3, 3), (2, 2), (1, 1)]


def test_leaderboard_intervals_and_rank_ranges():
    cells = _cells({"good": [0.01, 0.02, 0.01, 0.03, 0.02, 0.01],
                    "twin": [0.012, 0.018, 0.011, 0.031, 0.019, 0.012],
                    "bad": [0.3, 0.2, 0.4, 0.3, 0.25, 0.35]})
    opts = MetricsOptions(rank_by="rte_median", bootstrap_resamples=300)
    board = build_leaderboard(cells, opts, ["g"], ["good", "twin", "bad"])
    by = {r["model"]: r for r in board}
    assert [r["model"] for r in board][2] == "bad" and by["bad"]["rank_range"] == "3"
    assert {by["good"]["rank_range"], by["twin"]["rank_range"]} == {"1-2"}
    for r in board:
        assert r["rte_median_ci_lo"] <= r["rte_median"] <= r["rte_median_ci_hi"]
    assert by["bad"]["p_worse_than_best"] == 1.0
    again = build_leaderboard(cells, opts, ["g"], ["good", "twin", "bad"])
    assert [r["rte_median_ci_lo"] for r in again] == [r["rte_median_ci_lo"] for r in board]
    assert board.notes == () and board.ranked_by == "rte_median"


def test_one_scenario_gives_no_interval_and_says_so():
    cells = {c.key: c for c in (_cell("a", "only", "m1", 0.01), _cell("a", "only", "m2", 0.2))}
    board = build_leaderboard(cells, MetricsOptions(rank_by="rte_median"), ["g"], ["m1", "m2"])
    assert math.isnan(board[0].get("rte_median_ci_lo", math.nan))
    assert board.notes and "one scenario (only): no confidence intervals" in board.notes[0]


def test_an_empty_or_constant_ranking_metric_falls_back():
    rows = [{"status": "ok", "rte_median_0_1s": math.nan, "rte_median": 0.2},
            {"status": "ok", "rte_median_0_1s": math.nan, "rte_median": 0.1}]
    by, note = ranking_metric(rows, "rte_median_0_1s")
    assert by == FALLBACK_RANK
    assert "'rte_median_0_1s' is empty for every row" in note and "[0, 1) s" in note
    same = [{"status": "ok", "missed_warnings": 0.0, "rte_median": v} for v in (0.2, 0.1)]
    by, note = ranking_metric(same, "missed_warnings")
    assert by == FALLBACK_RANK and "is 0 for every row" in note
    assert ranking_metric(rows, "rte_median") == ("rte_median", None)


def test_a_run_notes_the_fallback(host, tmp_path: Path):
    from ttcbench._run.options import ExecOptions
    from ttcbench._run.resolve import parse_config
    from ttcbench._run.runner import run

    from .conftest import short_scene

    # the short scenes' true TTC never falls below 1 s: the 0-1 s bin is empty
    cfg = parse_config({"name": "t", "segmenters": ["saturated"],
                        "models": ["inverse-line", "twopoint"],
                        "metrics": {"rank_by": "rte_median_0_1s"},
                        "sequences": [{"name": f"s{i}", "synthetic": short_scene(seed=i,
                                                                                 frames=30)}
                                      for i in range(2)]}, host)
    run(cfg, tmp_path, ExecOptions(plots=False))
    record = json.loads((tmp_path / "run.json").read_text())
    assert record["ranked_by"] == "rte_median"
    assert any("'rte_median_0_1s' is empty for every row" in n for n in record["notes"])
    md = (tmp_path / "leaderboard.md").read_text()
    assert "Ranked by `rte_median`" in md and "ranked by 'rte_median' instead" in md
    with (tmp_path / "leaderboard.csv").open() as fh:
        row = next(csv.DictReader(fh))
    assert {"rank_range", "p_worse_than_best", "rte_median_ci_lo", "rte_median_ci_hi"} <= set(row)


def test_the_fallback_follows_the_chain_and_nothing_scored_ranks_nothing():
    """A real drive (true TTC 5-13 s) has no 1-3 s frame: rte_median_range ranks, as the
    KITTI suites rank (it fell straight to rte_median); no frame at all: no ranking."""
    rows = [{"status": "ok", "rte_median_1_3s": math.nan, "rte_median_range": v,
             "rte_median": 0.3} for v in (0.2, 0.1)]
    by, note = ranking_metric(rows, "rte_median_1_3s")
    assert by == "rte_median_range" and "ranked by 'rte_median_range' instead" in note
    empty = [{"status": "ok", "rte_median_1_3s": math.nan, "rte_median_range": math.nan,
              "rte_median": math.nan}] * 2
    by, note = ranking_metric(empty, "rte_median_1_3s")
    assert by is None and "nothing is ranked" in note
    # the last resort ranks even when it is the same everywhere (every pair at 100 %)
    flat = [{"status": "ok", "rte_median": 1.0}] * 2
    assert ranking_metric(flat, "rte_median") == ("rte_median", None)

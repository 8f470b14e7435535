"""Dev and test splits: configs that declare them, boards that rank by test and show dev."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from ttcbench._cell import COLUMNS, FRAME, TTC_PRED, TTC_TRUE, Cell, CellKey, CellMeta
from ttcbench._run.schema import validate_document
from ttcbench._score.leaderboard import build_leaderboard
from ttcbench._score.metrics import MetricsOptions
from ttcbench.errors import ConfigError

from .conftest import run_cli, short_scene, write_config

OPTS = MetricsOptions(rank_by="rte_median", bootstrap_resamples=300)


def _cell(scenario: str, seed: int, model: str, err: float, split: str) -> Cell:
    n = 40
    true = np.linspace(40, 1, n)
    data = {c.name: np.full(n, math.nan) for c in COLUMNS}
    data.update({FRAME.name: np.arange(n, dtype=float), TTC_TRUE.name: true,
                 TTC_PRED.name: true * (1 + err)})
    return Cell(CellKey(f"{scenario}-s{seed}", "g", model),
                CellMeta(fps=10.0, scenario=scenario, seed=seed, split=split), data)


def _suite(errors: dict[str, tuple[float, float]]) -> dict:
    """Four scenarios x (a dev seed, a test seed): each model's (dev, test) error."""
    out = {}
    for model, (dev_err, test_err) in errors.items():
        for i in range(4):
            for seed, split, err in ((1, "dev", dev_err), (2, "test", test_err)):
                c = _cell(f"sc{i}", seed, model, err * (1 + 0.1 * i), split)
                out[c.key] = c
    return out


def test_the_board_ranks_by_test_and_shows_dev_with_the_gap():
    # "fitted" is best on dev and worst on test: the board must not be fooled
    cells = _suite({"fitted": (0.01, 0.30), "honest": (0.05, 0.06)})
    board = build_leaderboard(cells, OPTS, ["g"], ["fitted", "honest"])
    assert board.split == "test" and board.has_dev
    first, second = board.rows
    assert first["model"] == "honest" and second["model"] == "fitted"
    assert first["sequences"] == 4  # the test sequences only
    assert second["rte_median"] == pytest.approx(0.30 * 1.15, rel=0.1)
    assert second["dev_rte_median"] == pytest.approx(0.01 * 1.15, rel=0.1)
    assert second["gap"] == pytest.approx(second["rte_median"] - second["dev_rte_median"])
    assert second["gap_ci_lo"] > 0 and second["gap_flag"] == 1
    assert first["gap_flag"] == 0


def test_a_run_of_dev_sequences_only_is_scored_on_them_and_says_so():
    cells = {k: c for k, c in _suite({"a": (0.01, 0.3)}).items() if c.meta.split == "dev"}
    board = build_leaderboard(cells, OPTS, ["g"], ["a"])
    assert board.split == "dev" and not board.has_dev
    assert any(n.startswith("no test data in this suite") for n in board.notes)
    assert "dev_rte_median" not in board.rows[0]


def test_a_run_of_test_sequences_only_is_the_board_it_always_was():
    cells = {k: c for k, c in _suite({"a": (0.01, 0.3)}).items() if c.meta.split == "test"}
    board = build_leaderboard(cells, OPTS, ["g"], ["a"])
    assert board.split == "test" and not board.has_dev and not board.notes


def _doc(**entry) -> dict:
    return {"sequences": [{"name": "s", "synthetic": {}, **entry}], "segmenters": ["x"],
            "models": ["y"]}


@pytest.mark.parametrize(("entry", "splits"), [
    ({}, {None: "test"}),
    ({"split": "dev"}, {None: "dev"}),
    ({"seeds": [1, 2, 3], "split": {"dev": [1]}}, {1: "dev", 2: "test", 3: "test"}),
    ({"seeds": [1, 2], "split": {"dev": [2], "test": [1]}}, {1: "test", 2: "dev"}),
])
def test_a_sequence_entry_declares_its_split(entry, splits):
    (seq,) = validate_document(_doc(**entry)).sequences
    assert {seed: seq.split_of(seed) for seed in splits} == splits


@pytest.mark.parametrize(("entry", "line"), [
    ({"split": "train"}, "sequences[0].split"),
    ({"split": {"dev": [1]}}, "a split by seed needs 'seeds'"),
    ({"seeds": [1, 2], "split": {"dev": [3]}}, "seeds [3] are not in seeds [1, 2]"),
    ({"seeds": [1, 2], "split": {"dev": [1], "test": [1]}}, "seeds [1] are in both splits"),
])
def test_a_bad_split_is_one_line(entry, line):
    with pytest.raises(ConfigError, match=line.replace("[", r"\[").replace("]", r"\]")):
        validate_document(_doc(**entry))


def test_a_run_records_each_sequence_s_split_and_report_keeps_the_board(tmp_path: Path):
    cfg = write_config(tmp_path / "c.yaml", {
        "name": "split", "segmenters": ["saturated"], "models": ["inverse-line", "twopoint"],
        "sequences": [{"name": "near", "seeds": [1, 2], "split": {"dev": [1]},
                       "synthetic": short_scene(frames=30)},
                      {"name": "far", "seeds": [1, 2], "split": {"dev": [1]},
                       "synthetic": short_scene(frames=30, obstacle={
                           "shape": "cylinder", "color": "red", "distance_m": 1.6})}]})
    out = tmp_path / "out"
    res = run_cli("run", str(cfg), "--out", str(out), "--no-plots")
    assert res.returncode == 0, res.stderr
    assert "Scored on the test split" in res.stdout and "split" in res.stdout
    record = json.loads((out / "run.json").read_text())
    assert {s["name"]: s["split"] for s in record["sequences"]} == {
        "near-s1": "dev", "near-s2": "test", "far-s1": "dev", "far-s2": "test"}
    with (out / "per_sequence.csv").open() as fh:
        assert {(r["sequence"], r["split"]) for r in csv.DictReader(fh)} >= {
            ("near-s1", "dev"), ("far-s2", "test")}
    before = (out / "leaderboard.csv").read_text()
    assert "dev_" in before.splitlines()[0] and ",gap," in before.splitlines()[0]
    assert run_cli("report", str(out)).returncode == 0
    assert (out / "leaderboard.csv").read_text() == before  # the splits came from run.json

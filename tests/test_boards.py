"""``ttcbench leaderboard`` (merging runs of one suite) and ``ttcbench compare``, end to end."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from .conftest import run_cli, short_scene, write_config


def _suite(models, **metrics):
    return {"name": "suite", "segmenters": ["saturated"], "models": models,
            "metrics": {"bootstrap_resamples": 200, **metrics},
            "sequences": [{"name": f"sc{i}", "seeds": [1, 2],
                           "synthetic": short_scene(frames=30, motion={"speed_mps": 0.4 + 0.1 * i})}
                          for i in range(3)]}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("boards")
    out = {}
    for name, models in (("ref", ["inverse-line", "twopoint"]),
                         ("plugin", ["inverse-line", {"twopoint": {"gap": 4}}]),
                         ("same", ["inverse-line", "twopoint"])):
        cfg = write_config(root / f"{name}.yaml", _suite(models))
        res = run_cli("run", str(cfg), "--out", str(root / name), "--quiet", "--no-plots",
                      "--workers", "1")
        assert res.returncode == 0, res.stderr
        out[name] = root / name
    return root, out


def _rows(path: Path):
    with path.open() as fh:
        return list(csv.DictReader(fh))


def test_merge_keeps_provenance_and_tells_labels_apart(runs):
    root, r = runs
    res = run_cli("leaderboard", str(r["ref"]), str(r["plugin"]), "--out", str(root / "m"))
    assert res.returncode == 0, res.stderr
    rows = {row["model"]: row for row in _rows(root / "m" / "leaderboard.csv")}
    # the plugin run's twopoint has other parameters: its label names the run
    assert set(rows) == {"inverse-line", "twopoint", "twopoint[plugin]"}
    assert rows["twopoint[plugin]"]["run"] == str(r["plugin"])
    assert rows["inverse-line"]["run"] == str(r["ref"])  # the first run that has it
    assert rows["twopoint"]["model_distribution"] == "ttcbench-twopoint 0.1.0"
    assert rows["twopoint"]["created"]
    record = json.loads((root / "m" / "run.json").read_text())
    assert record["merged_from"] == [str(r["ref"]), str(r["plugin"])]
    assert "also in" in res.stderr  # inverse-line of the plugin run was left out


def test_merge_refuses_another_suite(runs, tmp_path: Path):
    _, r = runs
    other = _suite(["inverse-line"])
    other["sequences"][1]["synthetic"]["motion"] = {"speed_mps": 0.9}
    cfg = write_config(tmp_path / "other.yaml", other)
    assert run_cli("run", str(cfg), "--out", str(tmp_path / "o"), "--quiet", "--no-plots",
                   "--workers", "1").returncode == 0
    res = run_cli("leaderboard", str(r["ref"]), str(tmp_path / "o"), "--out", str(tmp_path / "m"))
    assert res.returncode == 2
    assert "sequence 'sc1-s1' differs" in res.stderr and "not the same suite" in res.stderr
    scored = write_config(tmp_path / "scored.yaml", _suite(["inverse-line"], warn_ttc_s=3.0))
    assert run_cli("run", str(scored), "--out", str(tmp_path / "s"), "--quiet", "--no-plots",
                   "--workers", "1").returncode == 0
    res = run_cli("leaderboard", str(r["ref"]), str(tmp_path / "s"), "--out", str(tmp_path / "m2"))
    assert res.returncode == 2 and "metrics.warn_ttc_s = 3.0" in res.stderr
    assert not (tmp_path / "m2" / "leaderboard.csv").exists()


def test_compare_finds_the_regression_and_fails_on_it(runs):
    _, r = runs
    same = run_cli("compare", str(r["ref"]), str(r["same"]), "--fail-on-regression",
                   "rte_median")
    assert same.returncode == 0, same.stderr
    assert "Regressed (0)" in same.stdout and "Improved (0)" in same.stdout
    # twopoint with gap 4 (the plugin run) is better than with gap 1 (the reference)
    better = run_cli("compare", str(r["ref"]), str(r["plugin"]))
    assert better.returncode == 0
    improved = better.stdout.split("Improved")[1]
    assert "| saturated / twopoint | rte_median |" in improved
    assert "inverse-line" not in better.stdout.split("Within")[0]  # identical in both runs
    worse = run_cli("compare", str(r["plugin"]), str(r["ref"]), "--fail-on-regression",
                    "rte_median")
    assert worse.returncode == 1
    assert "| saturated / twopoint | rte_median |" in worse.stdout.split("Improved")[0]
    # a regression in a metric not asked about does not fail
    assert run_cli("compare", str(r["plugin"]), str(r["ref"]), "--fail-on-regression",
                   "interval_coverage").returncode == 0
    bad = run_cli("compare", str(r["ref"]), str(r["plugin"]), "--fail-on-regression", "rte_mdian")
    assert bad.returncode == 2 and "did you mean 'rte_median'" in bad.stderr


def _without(run: Path, dest: Path, model: str, sequences: set[str] | None) -> Path:
    """A copy of ``run`` whose ``model`` failed on ``sequences`` (None: on every one)."""
    import shutil

    shutil.copytree(run, dest)
    (dest / "predictions.parquet").unlink()  # read from the CSV (the fallback) it edits
    rows = _rows(run / "predictions.csv")
    keep = [r for r in rows if not (r["model"] == model and (
        sequences is None or r["sequence"] in sequences))]
    with (dest / "predictions.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(keep)
    return dest


@pytest.mark.parametrize("lost", [{"sc1-s1"}, None])
def test_compare_counts_a_pair_that_lost_sequences_as_a_regression(runs, tmp_path, lost):
    _, r = runs
    broken = _without(r["same"], tmp_path / "broken", "twopoint", lost)
    res = run_cli("compare", str(r["ref"]), str(broken), "--fail-on-regression", "rte_median")
    assert res.returncode == 1, res.stdout
    regressed = res.stdout.split("Improved")[0]
    n = 1 if lost else 6
    assert "| saturated / twopoint | rte_median |" in regressed
    assert f"failed on {n} sequence" in regressed
    assert "inverse-line" not in regressed


def test_leaderboard_refuses_to_write_into_a_run_or_a_locked_folder(runs, tmp_path):
    import fcntl
    import shutil

    _, r = runs
    victim = tmp_path / "victim"
    shutil.copytree(r["plugin"], victim)
    before = (victim / "leaderboard.csv").read_bytes()
    res = run_cli("leaderboard", str(r["ref"]), "--out", str(victim))
    assert res.returncode == 2 and "holds a run" in res.stderr
    assert (victim / "leaderboard.csv").read_bytes() == before
    merged = tmp_path / "merged"
    assert run_cli("leaderboard", str(r["ref"]), "--out", str(merged)).returncode == 0
    # an earlier merged board may be replaced; not while a run holds its lock
    with (merged / ".lock").open("a") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        held = run_cli("leaderboard", str(r["ref"]), "--out", str(merged))
    assert held.returncode == 2 and "is in use by another ttcbench run" in held.stderr
    assert run_cli("leaderboard", str(r["ref"]), "--out", str(merged)).returncode == 0


def test_a_fallback_ranking_reaches_the_plot_the_tables_and_the_page(tmp_path, monkeypatch):
    """The configured metric is empty for every row (true TTC > 3 s throughout): the board is
    ranked by the next of the chain (rte_median_range), and so are leaderboard.md, run.json,
    report.html and the chart."""
    from ttcbench._cli import main
    from ttcbench._report import plots

    charted = []
    real = plots._leaderboard
    monkeypatch.setattr(plots, "_leaderboard",
                        lambda plt, board, metric, out: (charted.append(metric),
                                                         real(plt, board, metric, out)))
    scene = short_scene(frames=40, obstacle={"shape": "cylinder", "color": "red",
                                             "distance_m": 3.0}, motion={"speed_mps": 0.2})
    cfg = write_config(tmp_path / "c.yaml", {
        "name": "far", "segmenters": ["saturated"], "models": ["inverse-line", "twopoint"],
        "metrics": {"rank_by": "rte_median_1_3s"},
        "sequences": [{"name": "far", "synthetic": scene}]})
    out = tmp_path / "out"
    assert main(["run", str(cfg), "--out", str(out), "--quiet", "--workers", "1"]) == 0
    assert charted == ["rte_median_range"]
    assert json.loads((out / "run.json").read_text())["ranked_by"] == "rte_median_range"
    assert "Ranked by `rte_median_range`" in (out / "leaderboard.md").read_text()
    head = (out / "leaderboard.md").read_text().splitlines()[0].split(" | ")
    assert head[3] == "rte_median_range (%) [CI]"  # the ranking column, beside the model
    assert "Ranked by <code>rte_median_range</code>;" in (out / "report.html").read_text()


def test_footage_without_ground_truth_is_shown_unranked_everywhere(tmp_path):
    """Own footage with no ground truth got ranks 1-12 in config order and 'Best: color /
    imm, rte_median -.'; now no output ranks or names a best pair."""
    import cv2
    import numpy as np

    from ttcbench._cli import main
    from ttcbench._score.board import read_board

    imgs = tmp_path / "imgs"
    imgs.mkdir()
    for k in range(15):
        img = np.full((60, 80, 3), 200, np.uint8)
        img[25 - k // 2:35 + k // 2, 35 - k // 2:45 + k // 2] = (30, 30, 220)
        cv2.imwrite(str(imgs / f"{k:03d}.png"), img)
    cfg = write_config(tmp_path / "c.yaml", {
        "name": "own", "segmenters": ["saturated"], "models": ["inverse-line", "twopoint"],
        "sequences": [{"name": "a", "folder": {"path": "imgs", "focal_px": 100, "fps": 10}}]})
    out = tmp_path / "out"
    res = run_cli("run", str(cfg), "--out", str(out), "--workers", "1")
    assert res.returncode == 0, res.stderr
    assert "Not ranked" in res.stdout and "nothing is ranked" in res.stderr
    assert "no confidence intervals" not in res.stderr  # none was computed: nothing to say
    board = read_board(out)
    assert not board.ranked and [r.model for r in board] == ["inverse-line", "twopoint"]
    assert all(r.value("forecast_rate") > 0 for r in board), [dict(r) for r in board]
    with (out / "leaderboard.csv").open() as fh:
        assert {r["rank"] for r in csv.DictReader(fh)} == {""}
    page = (out / "report.html").read_text()
    assert "Best" not in page and "Not ranked" in page
    assert (out / "leaderboard.md").read_text().startswith("Not ranked")
    assert main(["recommend", str(out)]) == 2

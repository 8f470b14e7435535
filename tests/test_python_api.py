"""The Python API: ttcbench.run, ttcbench.load_run, ttcbench.Pipeline (online = offline)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import ttcbench
from ttcbench._cell import COLLISION_FRAME_PRED, SIZE, SIZE_MEAS, TTC_HI, TTC_LO, TTC_PRED

from .conftest import short_scene, write_config


@pytest.fixture(scope="module")
def finished(tmp_path_factory) -> ttcbench.Run:
    folder = tmp_path_factory.mktemp("api")
    cfg = write_config(folder / "c.yaml", {
        "name": "api", "segmenters": ["saturated"], "models": ["inverse-line", "twopoint"],
        "sequences": [{"name": "a", "seeds": [1, 2], "synthetic": short_scene(frames=30)}]})
    return ttcbench.run(cfg, out=folder / "out", plots=False)


def test_run_returns_the_board_and_the_tables_as_dataframes(finished: ttcbench.Run):
    assert finished.board.ranked and {r.model for r in finished.board} == {"inverse-line",
                                                                            "twopoint"}
    assert finished.best.rank == 1
    preds = finished.predictions()
    assert len(preds) == 2 * 2 * 30 and {"sequence", "ttc_frames_pred"} <= set(preds.columns)
    assert set(finished.per_sequence()["sequence"]) == {"a-s1", "a-s2"}
    board = finished.leaderboard()
    assert list(board["model"]) == [r.model for r in finished.board]
    again = ttcbench.load_run(finished.path)
    assert again.record.name == "api" and len(again.board) == len(finished.board)


def test_a_pipeline_gives_what_the_run_recorded_to_the_last_digit(finished: ttcbench.Run):
    """Online equals offline: the same pair stepped over the same frames."""
    from ttcbench._sources import SyntheticSource

    cell = next(c for k, c in _cells(finished).items()
                if (k.sequence, k.model) == ("a-s1", "inverse-line"))
    source = SyntheticSource(**short_scene(frames=30, seed=1))
    seg_entry, model_entry = finished.pair(
        1 + [r.model for r in finished.board if r.status == "ok"].index("inverse-line"))
    pipe = ttcbench.Pipeline.from_run(finished.path, rank=1 + [
        r.model for r in finished.board].index("inverse-line"), camera=source.camera,
        target=source.target)
    assert model_entry.label == "inverse-line" and seg_entry.label == "saturated"
    got = [pipe.step(frame) for frame in source.frames()]
    for k, f in enumerate(got):
        for mine, col in ((f.size_px, SIZE_MEAS), (f.ttc_frames, TTC_PRED),
                          (f.contact_frame, COLLISION_FRAME_PRED)):
            theirs = float(cell[col][k])
            assert mine == theirs or (math.isnan(mine) and math.isnan(theirs)), (k, col.name)
        if f.interval_frames is not None:
            assert f.interval_frames == (cell[TTC_LO][k], cell[TTC_HI][k])
    assert np.isfinite(cell[SIZE]).any()
    pipe.reset()
    assert pipe.step(next(iter(source.frames()))).frame == 0


def test_a_pipeline_warns_by_the_baseline_rule_and_says_why(host):
    from ttcbench._sources import SyntheticSource

    source = SyntheticSource(**short_scene(frames=40))
    pipe = ttcbench.Pipeline.from_spec("saturated/inverse-line", camera=source.camera,
                                       target=source.target)
    out = [pipe.step(frame) for frame in source.frames()]
    assert out[0].reason == "no forecast yet" and not out[0].warning
    warned = [f for f in out if f.warning]
    assert all(f.ttc_s < 2.0 and f.reason.startswith("TTC ") for f in warned)
    assert out[-1].to_json()["frame"] == 39 and out[-1].latency_s > 0


@pytest.mark.parametrize(("spec", "says"), [("saturated", "expected SEGMENTER/MODEL"),
                                            ("saturated/nope", "unknown model 'nope'")])
def test_a_bad_pair_is_one_clear_error(spec: str, says: str):
    with pytest.raises(ttcbench.TTCBenchError, match=says):
        ttcbench.Pipeline.from_spec(spec, camera=ttcbench.Camera(focal_px=500, fps=30))


def test_import_ttcbench_does_not_load_the_runner():
    """Plugins import ttcbench: the API is loaded on first use only."""
    import subprocess
    import sys

    code = ("import sys, ttcbench; print('ttcbench._run.runner' in sys.modules); "
            "ttcbench.Pipeline; print('ttcbench._use' in sys.modules)")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert res.stdout.split() == ["False", "True"]


def _cells(run: ttcbench.Run):
    from ttcbench._finished.load import load_run

    return load_run(Path(run.path)).cells


def test_the_bench_measures_the_live_latency_of_every_pair_at_both_sizes(host, monkeypatch):
    """Item 8 of ttcbench bench: the live path's p50/p99 and real-time factor, per pair."""
    from ttcbench import _speed
    from ttcbench._run.resolve import parse_config

    monkeypatch.setattr(_speed, "LATENCY_FRAMES", 6)
    grid = parse_config({"name": "b", "segmenters": ["saturated"],
                         "models": ["inverse-line", "twopoint"],
                         "sequences": [{"name": "a", "synthetic": short_scene()}]}, host)
    rows = _speed._latency(grid, grid.sequences[0].source)
    cases = {r.case for r in rows}
    assert cases == {f"saturated x {m} @ {w}x{h}" for m in ("inverse-line", "twopoint")
                     for w, h in _speed.LATENCY_SIZES}
    p99 = [r for r in rows if r.item == "8 live latency p99"]
    assert all(r.value > 0 and r.ok is not None for r in p99)
    table = _speed.latency_markdown(rows)
    assert table.count("\n| saturated / ") == 4 and "1242x375" in table
    seg_p50 = [r for r in rows if r.item == "8 live segmenter p50"]
    total = {r.case: r.value for r in rows if r.item == "8 live latency p50"}
    assert len(seg_p50) == 4 and all(0 < r.value <= total[r.case] * 1.5 for r in seg_p50)


def test_a_helper_that_exits_within_the_grace_is_not_left_behind():
    """Bench item 7 counted multiprocessing's resource tracker, gone within 2 s, as a leak."""
    import subprocess
    import sys

    from ttcbench._speed import left_behind

    code = "import subprocess, sys; subprocess.Popen([sys.executable, '-c', 'import time; " \
           "time.sleep({})'])"
    quick = subprocess.Popen([sys.executable, "-c", code.format(0.5)], start_new_session=True)
    quick.wait()
    assert left_behind(quick.pid, grace_s=5.0) == 0
    stuck = subprocess.Popen([sys.executable, "-c", code.format(30)], start_new_session=True)
    stuck.wait()
    assert left_behind(stuck.pid, grace_s=0.5) == 1
    subprocess.run(["pkill", "-s", str(stuck.pid)], check=False)

"""The shipped product: the committed configs with the built-in plugins.

These tests need the four built-in distributions; the core's own tests (``tests/`` outside
this folder) do not.
"""

import csv
from pathlib import Path

import pytest

from ttcbench._cell import COLLISION_FRAME_PRED, CellKey
from ttcbench._paths import data_dir
from ttcbench._run.options import ExecOptions
from ttcbench._run.resolve import load_config
from ttcbench._run.runner import run

pytest.importorskip("ttcbench_segmenters", reason="needs the built-in plugin distributions")
ROOT = Path(__file__).parents[2]
CAN = data_dir() / "real" / "byu_can"


@pytest.mark.skipif(not (CAN / "gt.csv").is_file(),
                    reason=f"real spray-can sequence not found under {CAN} (set TTCBENCH_DATA)")
def test_best_model_forecasts_contact_within_1_5_frames_from_frame_8(host, tmp_path: Path):
    config = load_config(ROOT / "configs" / "real.yaml", host)
    result = run(config, tmp_path, ExecOptions(plots=False, workers=1))
    best = result.leaderboard[0]
    cell = result.cells[CellKey("byu-can", best["segmenter"], best["model"])]
    forecasts = cell[COLLISION_FRAME_PRED][8:]
    assert all(abs(f - 43.4) <= 1.5 for f in forecasts), (best["model"], forecasts)
    with (tmp_path / "forecasts.md").open() as fh:
        assert "(true: 43.4)" in fh.read()
    with (tmp_path / "leaderboard.csv").open() as fh:
        assert len(list(csv.DictReader(fh))) == len(config.models) * len(config.segmenters)
    record = (tmp_path / "run.json").read_text()
    assert str(data_dir()) not in record and "${TTCBENCH_DATA}/real/byu_can" in record


KITTI = data_dir() / "real" / "kitti_sfnd" / "2011_09_26"


@pytest.mark.skipif(not KITTI.is_dir(),
                    reason=f"the KITTI sample drive not found under {KITTI} (set TTCBENCH_DATA)")
def test_segmenters_measure_the_lead_car_of_the_real_drive(host, tmp_path: Path):
    """With defaults and target.color alone: on the car (IoU), and growing as it does."""
    config = load_config(ROOT / "configs" / "kitti-sample.yaml", host)
    config.models = [m for m in config.models if m.name == "imm"]
    config.policies = []
    result = run(config, tmp_path, ExecOptions(plots=False, workers=1))
    with (tmp_path / "segmenters.csv").open() as fh:
        rows = {r["segmenter"]: r for r in csv.DictReader(fh)}
    for name in ("color", "keypoints", "expansion"):
        assert float(rows[name]["iou50_rate"]) >= 0.9, rows[name]
    for name in ("color", "expansion"):  # the growth, after the constant factor
        assert float(rows[name]["size_err_scaled_median"]) <= 0.06, rows[name]
    best = min(float(r["rte_median_range"]) for r in result.leaderboard)
    assert best <= 0.2

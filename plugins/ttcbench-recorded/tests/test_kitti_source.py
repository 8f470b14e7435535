"""kitti: a generated drive with known distance, a timestamp gap and a truncated last scan."""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

import numpy as np
import pytest
from recorded_fixtures import FOCAL, FPS, make_drive

from ttcbench.errors import DataError
from ttcbench.testing import source_conformance
from ttcbench_recorded import KittiSource
from ttcbench_recorded.kitti_files import read_timestamps


@pytest.fixture(scope="module")
def drive(tmp_path_factory):
    return make_drive(tmp_path_factory.mktemp("kitti"))


@pytest.fixture(scope="module")
def source(drive):
    return KittiSource(drive=str(drive.path))


def test_camera_from_the_projection_and_the_timestamps(source):
    cam = source.camera
    assert cam.focal_px == FOCAL and cam.fps == pytest.approx(FPS, rel=0.01)
    assert (cam.width, cam.height) == (640, 240)


def test_the_timestamp_gap_is_a_missing_frame(drive, source):
    frames = list(source.frames())
    assert len(frames) == len(source) == len(drive.grid_slot) + 1
    assert frames[drive.gap_frame] is None
    assert all(f is not None for k, f in enumerate(frames) if k != drive.gap_frame)
    assert any("1 of 41 frames missing" in n for n in source.notes())


def test_lidar_truth_within_two_percent_of_the_known_ttc(drive, source):
    gt = source.ground_truth()
    checked = 0
    for k in range(len(source)):
        if math.isfinite(gt.ttc_frames[k]):
            assert gt.ttc_frames[k] == pytest.approx(drive.true_ttc_frames(k), rel=0.02), k
            checked += 1
    assert checked >= len(source) - 3  # all but the gap, the truncated scan (and an edge)
    assert np.isnan(gt.collision_frame).all()  # the car is never reached


def test_the_truncated_scan_is_a_missing_value_not_a_jump(drive, source):
    gt = source.ground_truth()
    last = drive.grid_slot[drive.truncated_image]
    assert math.isnan(gt.distance_m[last]) and math.isnan(gt.ttc_frames[last])
    assert any("truncated" in n and f"{drive.truncated_image:010d}" in n
               for n in source.notes())
    d = gt.distance_m[np.isfinite(gt.distance_m)]
    assert np.abs(np.diff(d)).max() < 0.5  # 0.2 m per frame, never a jump


def test_the_target_roi_is_the_lead_obstacle(source):
    x, _, w, h = source.target.roi
    # the plate at 16 m: 1.8 m wide -> 79 px, centred on cx = 320 (+ the camera's baseline)
    assert 70 <= w <= 90 and abs(x + w / 2 - 320 - 45 / 16) < 6 and 50 <= h <= 70


def test_calibration_in_the_drive_folder_wins_and_absence_is_named(tmp_path, drive):
    with pytest.raises(DataError, match=r"calib_cam_to_cam\.txt' not found"):
        src = tmp_path / "x_sync"
        (src / "image_02" / "data").mkdir(parents=True)
        (src / "image_02" / "data" / "0000000000.png").write_bytes(b"")
        KittiSource(drive=str(src))


def test_bad_timestamps_are_named(tmp_path):
    f = tmp_path / "timestamps.txt"
    f.write_text("2011-09-26 13:02:25.964389445\nnot a time\n")
    with pytest.raises(DataError, match=r"timestamps.txt:2: not a timestamp"):
        read_timestamps(f)


def test_lane_box_bounds_are_checked():
    with pytest.raises(ValueError, match="'forward_m' must be \\[low, high\\]"):
        KittiSource.Params(drive="x", forward_m=(20.0, 2.0))


# the conformance kit, on a short generated drive made at collection
_SHORT = make_drive(Path(tempfile.mkdtemp(prefix="ttcbench-kitti-")), n=12, gap_after=5)
test_conformance = source_conformance(KittiSource, params={"drive": str(_SHORT.path)})

"""rosbag: bags written here (ROS 1, ROS 2 sqlite3 and MCAP; Image and CompressedImage)."""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

import numpy as np
import pytest
from recorded_fixtures import FOCAL, FPS, SPEED, Z0, render, write_bag

from ttcbench.errors import DataError
from ttcbench.testing import source_conformance
from ttcbench_recorded import RosbagSource

CASES = {"ros1-raw": dict(ros1=True), "ros2-raw": dict(ros1=False),
         "ros1-compressed": dict(ros1=True, compressed=True),
         "ros2-mcap-compressed": dict(ros1=False, compressed=True, storage="mcap")}


def _bag(root: Path, name: str, **kw) -> tuple[Path, dict]:
    path = root / (name + (".bag" if kw.get("ros1") else ""))
    write_bag(path, **kw)
    topic = "/cam/image_raw/compressed" if kw.get("compressed") else "/cam/image_raw"
    return path, {"path": str(path), "topic": topic, "range_topic": "/range"}


@pytest.fixture(scope="module", params=list(CASES))
def bag(request, tmp_path_factory):
    return _bag(tmp_path_factory.mktemp("bags"), request.param, **CASES[request.param])


def test_frames_times_and_truth_read_back(bag):
    _, params = bag
    src = RosbagSource(**params)
    cam = src.camera
    assert cam.focal_px == FOCAL and cam.fps == pytest.approx(FPS) and cam.width == 640
    frames = list(src.frames())
    assert len(frames) == len(src) == 31  # 30 images, one gap; the duplicate dropped
    assert frames[13] is None and all(f is not None for k, f in enumerate(frames) if k != 13)
    expected = render(Z0 - SPEED * 5 / FPS, np.random.default_rng(99))
    # frame 5 shows the plate at the size it had then (noise differs: compare the mean)
    assert abs(float(frames[5].mean()) - float(expected.mean())) < 3
    notes = src.notes()
    assert any("1 of 31 frames missing" in n for n in notes)
    assert any("1 duplicate" in n for n in notes)
    gt = src.ground_truth()
    for k in range(2, 29):
        true = (Z0 - SPEED * k / FPS) / (SPEED / FPS)
        assert gt.ttc_frames[k] == pytest.approx(true, rel=0.01), k
    assert np.isnan(gt.collision_frame).all()


def test_a_malformed_image_message_is_a_missing_frame_with_a_note(tmp_path):
    _, params = _bag(tmp_path, "b", ros1=False, n=6, gap_after=None, duplicate=None,
                     malformed=(2, 4))
    src = RosbagSource(**params)
    frames = list(src.frames())
    assert [f is None for f in frames] == [False, False, True, False, True, False]
    assert any("2 of 6 image messages" in n and "malformed" in n for n in src.notes())


def test_a_range_topic_without_one_reading_in_range_says_so(tmp_path):
    _, params = _bag(tmp_path, "b", ros1=False, n=4, gap_after=None, duplicate=None,
                     range_lost=True)
    src = RosbagSource(**params)
    assert np.isnan(src.ground_truth().distance_m).all()
    assert any("none of the" in n and "'/range'" in n for n in src.notes())


@pytest.mark.parametrize("encoding", ["rgb8", "mono8", "mono16", "bayer_rggb8"])
def test_raw_encodings_decode_to_the_same_picture(tmp_path, encoding):
    _, params = _bag(tmp_path, "b", ros1=False, encoding=encoding, n=3, gap_after=None,
                     duplicate=None)
    frame = next(RosbagSource(**params).frames())
    ref = render(Z0, np.random.default_rng(1))  # the bag's first frame: same generator
    if encoding.startswith("mono"):
        ref = np.repeat(ref.mean(axis=2, keepdims=True), 3, axis=2)
    err = np.abs(frame.astype(float) - ref.astype(float))
    assert np.median(err) < 6, encoding  # Bayer: demosaicing blurs edges only
    # the red plate stays red (channels not swapped)
    if not encoding.startswith("mono"):
        plate = frame[110 + 40, 320]
        assert plate[2] > plate[0] + 60


def test_a_missing_topic_names_the_topics_that_exist(tmp_path):
    _, params = _bag(tmp_path, "b", ros1=True, n=3, gap_after=None, duplicate=None)
    with pytest.raises(DataError, match=r"'/camera' is not in .*/cam/camera_info "
                                        r"\(sensor_msgs/msg/CameraInfo\), /cam/image_raw"):
        RosbagSource(**{**params, "topic": "/camera"})
    with pytest.raises(DataError, match="is sensor_msgs/msg/Range, expected"):
        RosbagSource(**{**params, "topic": "/range"})


@pytest.mark.parametrize("damage", ["garbage", "truncated"])
def test_a_corrupt_bag_is_one_data_error(tmp_path, damage):
    path, params = _bag(tmp_path, "b", ros1=True, n=3, gap_after=None, duplicate=None)
    raw = path.read_bytes()
    path.write_bytes(b"not a bag at all" * 10 if damage == "garbage" else raw[: len(raw) // 3])
    with pytest.raises(DataError, match=r"rosbag source: .*(cannot read|corrupt|no messages)"):
        RosbagSource(**params)


def test_distance_csv_on_the_first_frame_clock(tmp_path):
    _, params = _bag(tmp_path, "b", ros1=False, n=10, gap_after=None, duplicate=None)
    csv = tmp_path / "d.csv"
    csv.write_text("time_s,distance_m\n" + "".join(
        f"{t / 4},{Z0 - SPEED * t / 4 - 0.5}\n" for t in range(60)))
    src = RosbagSource(**{**params, "range_topic": None, "distance_csv": str(csv),
                          "csv_clock": "first_frame", "range_offset_m": 0.5})
    gt = src.ground_truth()
    assert gt.distance_m[4] == pytest.approx(Z0 - SPEED * 0.4, abs=1e-6)
    assert not math.isnan(gt.ttc_frames[5])


@pytest.mark.parametrize(("rows", "message"), [
    ("0.0,5\n0.1\n", ":3: the row lacks"), ("0.0,5\n0.1,far\n", ":3: not a number")])
def test_a_bad_distance_csv_row_is_one_data_error_naming_the_line(tmp_path, rows, message):
    _, params = _bag(tmp_path, "b", ros1=False, n=3, gap_after=None, duplicate=None)
    csv = tmp_path / "d.csv"
    csv.write_text("time_s,distance_m\n" + rows)
    with pytest.raises(DataError, match=message):
        RosbagSource(**{**params, "range_topic": None, "distance_csv": str(csv)})


_SHORT = Path(tempfile.mkdtemp(prefix="ttcbench-bag-"))
_, _PARAMS = _bag(_SHORT, "short", ros1=False, n=8, gap_after=3, duplicate=None)
test_conformance = source_conformance(RosbagSource, params=_PARAMS)

import csv
from pathlib import Path

import cv2
import numpy as np
import pytest

from ttcbench._sources import FolderSource, SyntheticSource, VideoSource
from ttcbench._sources.imageio import natural_key, to_bgr8
from ttcbench._synth import write_sequence
from ttcbench.errors import DataError

from .conftest import short_scene


def test_folder_reads_synth_output_back_identically(tmp_path: Path):
    src = SyntheticSource(**short_scene(frames=12, noise={"sensor_std": 3.0}))
    write_sequence(src, tmp_path)
    back = FolderSource(base_dir=tmp_path, path=".", pattern="frame_*.png",
                        camera_file="camera.yaml", ground_truth="gt.csv")
    assert len(back) == 12
    assert back.camera == src.camera and back.target == src.target
    for a, b in zip(src.frames(), back.frames(), strict=True):
        assert np.array_equal(a, b)
    ga, gb = src.ground_truth(), back.ground_truth()
    for col in ("ttc_frames", "collision_frame", "distance_m", "size_px"):
        assert np.array_equal(getattr(ga, col), getattr(gb, col), equal_nan=True)


def test_a_recording_with_gaps_round_trips_through_the_folder_format(tmp_path: Path):
    from ttcbench._sources.export import write_folder

    class Gappy(SyntheticSource):
        def frames(self):
            for k, f in enumerate(super().frames()):
                yield None if k in (3, 4) else f

    src = Gappy(**short_scene(frames=8))
    write_folder(src, tmp_path / "out")
    back = FolderSource(base_dir=tmp_path / "out", path=".", pattern="frame_*.png",
                        camera_file="camera.yaml", ground_truth="gt.csv")
    frames = list(back.frames())
    assert [f is None for f in frames] == [k in (3, 4) for k in range(8)]
    assert back.target.roi == src.target.roi and back.target.color == "red"
    with pytest.raises(DataError, match="exists and is not an empty folder"):
        write_folder(src, tmp_path / "out")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # nothing half-written


@pytest.mark.parametrize("text, message", [
    ("- 1\n- 2\n", "must be a mapping"), ("fx: -3\nfps: 30\n", "'focal_px' must be a number > 0"),
    ("fx: 500\nfps: abc\n", "'fps' must be a number > 0 \\(got 'abc'\\)"),
    ("fx: 500\nfps: 30\ntarget: [1]\n", "'target' must be a mapping")])
def test_bad_camera_files_are_named(tmp_path: Path, text, message):
    _images(tmp_path / "img", 2)
    (tmp_path / "cam.yaml").write_text(text)
    with pytest.raises(DataError, match=message):
        FolderSource(base_dir=tmp_path, path="img", camera_file="cam.yaml")


def test_video_timestamps_with_a_gap_give_a_missing_frame():
    from ttcbench._sources.video import _grid

    grid = _grid([0.0, 0.04, 0.08, 0.2, 0.24], 25.0)
    assert grid.slots == (0, 1, 2, None, None, 3, 4)
    flat = _grid([0.0, 0.0, 0.0], 25.0)  # a container without times: frame by frame
    assert flat.slots == (0, 1, 2) and flat.notes() == []


def test_natural_order():
    names = ["T10.jpg", "T2.jpg", "T1.jpg"]
    assert sorted(names, key=natural_key) == ["T1.jpg", "T2.jpg", "T10.jpg"]


def _images(folder: Path, n: int) -> None:
    folder.mkdir(exist_ok=True)
    for k in range(n):
        cv2.imwrite(str(folder / f"T{k + 1}.png"), np.full((10, 12, 3), k, np.uint8))


def _gt(path: Path, frames: list[int]) -> Path:
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["frame", "ttc_frames"])
        for k in frames:
            w.writerow([k, 10 - k])
    return path


def test_folder_ground_truth_must_cover_every_frame(tmp_path: Path):
    _images(tmp_path / "i", 3)
    common = {"base_dir": tmp_path, "path": "i", "fps": 30, "focal_px": 100}
    ok = FolderSource(**common, ground_truth=str(_gt(tmp_path / "ok.csv", [0, 1, 2])))
    assert list(ok.ground_truth().ttc_frames) == [10, 9, 8]
    with pytest.raises(DataError, match="lacks 1 of 3 frames"):
        FolderSource(**common, ground_truth=str(_gt(tmp_path / "short.csv", [0, 1])))
    with pytest.raises(DataError, match="frame '3' is not one of"):
        FolderSource(**common, ground_truth=str(_gt(tmp_path / "long.csv", [0, 1, 2, 3])))
    with pytest.raises(DataError, match="no images match"):
        FolderSource(**{**common, "pattern": "*.jpg"})
    with pytest.raises(DataError, match="'focal_px' is required"):
        FolderSource(base_dir=tmp_path, path="i", fps=30)


def test_unreadable_image_yields_none(tmp_path: Path):
    _images(tmp_path / "i", 2)
    (tmp_path / "i" / "T3.png").write_bytes(b"\x89PNG truncated")
    src = FolderSource(base_dir=tmp_path, path="i", fps=30, focal_px=100)
    frames = list(src.frames())
    assert frames[2] is None and frames[0].shape == (10, 12, 3)


def test_to_bgr8_handles_grey_16bit_and_alpha():
    assert to_bgr8(np.zeros((4, 5), np.uint8)).shape == (4, 5, 3)
    assert to_bgr8(np.full((4, 5), 65535, np.uint16)).max() == 255
    assert to_bgr8(np.zeros((4, 5, 4), np.uint8)).shape == (4, 5, 3)


def test_video_round_trip(tmp_path: Path):
    path = tmp_path / "v.avi"
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"MJPG"), 15, (32, 24))
    if not writer.isOpened():
        pytest.skip("this OpenCV build cannot write MJPG video")
    for k in range(5):
        writer.write(np.full((24, 32, 3), 40 * k, np.uint8))
    writer.release()
    src = VideoSource(base_dir=tmp_path, path="v.avi", focal_px=100)
    assert len(src) == 5 and src.camera.fps == pytest.approx(15)
    frames = list(src.frames())
    assert len(frames) == 5 and frames[4].shape == (24, 32, 3)
    with pytest.raises(DataError, match="no such file"):
        VideoSource(base_dir=tmp_path, path="missing.avi", focal_px=100)
    (tmp_path / "junk.avi").write_bytes(b"not a video" * 20)
    with pytest.raises(DataError, match=r"cannot open|no decodable frames"):
        VideoSource(base_dir=tmp_path, path="junk.avi", focal_px=100)


def test_a_ground_truth_csv_with_a_utf8_bom_is_read(tmp_path):
    from ttcbench._sources.gtcsv import read_ground_truth

    path = tmp_path / "gt.csv"
    path.write_bytes("\ufeffframe,ttc_frames\n0,10\n1,9\n".encode())
    gt = read_ground_truth(path, 2)
    assert list(gt.ttc_frames) == [10.0, 9.0]


def test_a_damaged_video_is_one_line_without_ffmpegs_own(tmp_path: Path):
    """FFmpeg printed '[mov,mp4,...] moov atom not found' on stderr before the error line."""
    from .conftest import run_cli, write_config

    (tmp_path / "bad.mp4").write_bytes(np.random.default_rng(0).bytes(20_000))
    path = write_config(tmp_path / "c.yaml", {
        "name": "v", "sequences": [{"name": "v", "video": {"path": "bad.mp4", "focal_px": 500}}],
        "segmenters": ["saturated"], "models": ["inverse-line"]})
    res = run_cli("run", str(path), "--out", str(tmp_path / "out"))
    lines = res.stderr.strip().splitlines()
    assert res.returncode == 2 and len(lines) == 1, res.stderr
    assert "cannot open" in lines[0] and "bad.mp4" in lines[0]
    assert not (tmp_path / "out").exists()

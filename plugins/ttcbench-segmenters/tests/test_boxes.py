"""The boxes segmenter: MOT Challenge and plain CSV files, track choice, bad files."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from ttcbench import ParamError, Target
from ttcbench._cli import main
from ttcbench_segmenters import BoxesSegmenter
from ttcbench_segmenters.boxes import read_boxes

FRAME = np.zeros((100, 200, 3), np.uint8)


def _mot(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "dets.txt"
    path.write_text(text)
    return path


def test_mot_frames_are_one_based_and_ids_select(tmp_path: Path):
    path = _mot(tmp_path, "1,7,10,20,30,40,0.9,-1,-1,-1\n1,8,100,20,20,20,0.8\n"
                          "2,7,11,20,32,42,0.9\n")
    boxes = read_boxes(path)
    assert sorted(boxes) == [0, 1] and len(boxes[0]) == 2
    seg = BoxesSegmenter(Target(detections=str(path)), track_id=8)
    assert seg.segment(FRAME).size == 20
    seg = BoxesSegmenter(Target(detections=str(path)), track_id=7, dimension="width")
    assert [seg.segment(FRAME).size, seg.segment(FRAME).size] == [30, 32]


def test_plain_csv_is_zero_based_and_roi_picks_the_obstacle(tmp_path: Path):
    path = tmp_path / "dets.csv"
    path.write_text("frame,x,y,w,h,conf\n0,10,20,30,40,0.9\n0,120,10,60,60,0.9\n"
                    "1,10,20,31,41,0.9\n1,118,8,64,64,0.9\n3,10,20,33,44,0.2\n")
    seg = BoxesSegmenter(Target(detections=str(path), roi=(0, 0, 60, 80)), min_conf=0.5)
    seg.frame_index = 0
    assert seg.segment(FRAME).bbox == (10, 20, 30, 40)  # the ROI's box, not the larger one
    seg.frame_index = 1
    assert seg.segment(FRAME).size == 41  # the track continues with the overlapping box
    seg.frame_index = 3
    assert seg.segment(FRAME) is None  # below min_conf


def test_border_boxes_are_flagged(tmp_path: Path):
    path = _mot(tmp_path, "1,1,0,20,30,40,1\n")
    assert BoxesSegmenter(Target(detections=str(path))).segment(FRAME).touches_border


@pytest.mark.parametrize(("text", "message"), [
    ("frame,x,y,w\n0,1,2,3\n", ":1: missing columns h"),
    ("frame,x,y,w,h\n0,1,two,3,4\n", ":2: column 'y' must be a number (got 'two')"),
    ("1,1,1,1,5,5,1\n0,1,1,1,5,5,1\n", ":2: column 'frame' must be a whole number >= 1"),
    ("frame,x,y,w,h\n-1,1,1,5,5\n", ":2: column 'frame' must be a whole number >= 0"),
    ("frame,x,y,w,h\n0,1,1,-5,5\n", ":2: columns 'w' and 'h' must be > 0"),
    ("1,1,1,1\n", ":1: a MOT line needs at least 6 columns"),
    ("frame,x,y,w,h\n0,1,1,5\n", ":2: column 'h' is missing"),
    ("\ufeffframe,x,y,w,h\n0,1,1,5\n", ":2: column 'h' is missing"),  # a BOM is read
    ("", "no boxes in the file"),
])
def test_bad_files_exit_2_naming_file_and_line(tmp_path: Path, capsys, text, message):
    pytest.importorskip("ttcbench_kalman")
    dets = _mot(tmp_path, text)
    cfg = tmp_path / "c.yaml"
    scene = {"frames": 5, "width": 64, "height": 48, "focal_px": 50}
    cfg.write_text(yaml.safe_dump({
        "name": "t", "sequences": [{"name": "a", "synthetic": scene,
                                    "target": {"detections": "dets.txt"}}],
        "segmenters": ["boxes"], "models": ["scalar-kalman"]}))
    out = tmp_path / "out"
    assert main(["run", str(cfg), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert message in err and str(dets) in err and err.count("\n") == 1, err
    assert not out.exists()


def test_no_detections_file_is_a_parameter_error():
    with pytest.raises(ParamError, match=r"target\.detections"):
        BoxesSegmenter(Target())


def test_detections_that_are_a_device_are_refused_before_any_work(tmp_path):
    """``target.detections: /dev/zero`` read until 24 GB of memory were gone."""
    import subprocess
    import sys

    import yaml

    cfg = tmp_path / "c.yaml"
    cfg.write_text(yaml.safe_dump({
        "name": "dz", "segmenters": ["boxes"], "models": ["imm"],
        "sequences": [{"name": "a", "synthetic": {"frames": 5},
                       "target": {"detections": "/dev/zero"}}]}))
    res = subprocess.run([sys.executable, "-m", "ttcbench", "run", str(cfg), "--out",
                          str(tmp_path / "out")], capture_output=True, text=True, timeout=120,
                         check=False)
    assert res.returncode == 2
    assert "detections '/dev/zero' is not a regular file" in res.stderr
    assert not (tmp_path / "out").exists()

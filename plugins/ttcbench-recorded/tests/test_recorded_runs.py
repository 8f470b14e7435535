"""End to end: a generated KITTI drive and a generated bag through ``ttcbench`` itself."""

from __future__ import annotations

import csv
import subprocess
import sys

import numpy as np
import pytest
import yaml
from recorded_fixtures import make_drive, write_bag

from ttcbench._sources import FolderSource


def _cli(*args: str, cwd=None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "ttcbench", *args], capture_output=True,
                          text=True, timeout=600, cwd=cwd, check=False)


@pytest.fixture(scope="module")
def recordings(tmp_path_factory):
    root = tmp_path_factory.mktemp("recorded")
    drive = make_drive(root / "kitti")
    write_bag(root / "robot.bag", ros1=True)
    return root, drive


def test_prepare_kitti_writes_the_folder_format(recordings, tmp_path):
    _, drive = recordings
    res = _cli("data", "prepare", "kitti", str(drive.path), "--out", str(tmp_path / "out"))
    assert res.returncode == 0, res.stderr
    assert "1 of 41 frames missing" in res.stdout and "truncated" in res.stdout
    back = FolderSource(base_dir=tmp_path / "out", path=".", pattern="frame_*.png",
                        camera_file="camera.yaml", ground_truth="gt.csv")
    frames = list(back.frames())
    assert len(frames) == 41 and frames[drive.gap_frame] is None
    assert back.target.roi is not None and back.camera.focal_px == 700.0
    gt = back.ground_truth()
    assert np.isnan(gt.ttc_frames[drive.gap_frame]) and np.isfinite(gt.ttc_frames[5])


def test_a_benchmark_runs_on_a_drive_and_a_bag(recordings, tmp_path):
    root, drive = recordings
    config = {
        "name": "recorded",
        "sequences": [
            {"name": "kitti-generated", "kitti": {"drive": str(drive.path)}},
            {"name": "bag-generated", "rosbag": {"path": str(root / "robot.bag"),
                                                 "topic": "/cam/image_raw",
                                                 "range_topic": "/range"},
             "target": {"roi": [270, 120, 100, 60]}}],
        "segmenters": [{"keypoints": {}}, {"expansion": {}}],
        "models": [{"inverse-kalman": {}}, {"imm": {}}],
        "metrics": {"rank_by": "rte_median"},
    }
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(config))
    res = _cli("run", str(tmp_path / "c.yaml"), "--out", str(tmp_path / "out"), "--workers",
               "1", "--no-plots")
    assert res.returncode == 0, res.stderr
    print(res.stdout)  # the leaderboard, for the record
    assert "note: sequence 'kitti-generated': 1 of 41 frames missing" in res.stderr
    assert "unreadable" not in res.stderr  # the gap is told once, by the source
    rows = list(csv.DictReader((tmp_path / "out" / "per_sequence.csv").open()))
    assert {r["sequence"] for r in rows} == {"kitti-generated", "bag-generated"}
    best = {s: min(float(r["rte_median"]) for r in rows if r["sequence"] == s)
            for s in ("kitti-generated", "bag-generated")}
    assert all(v < 0.15 for v in best.values()), best


def test_configs_kitti_resolves_on_drives_where_the_registry_puts_them(tmp_path,
                                                                       monkeypatch):
    """configs/kitti.yaml against generated drives at the registry's paths in a cache."""
    from pathlib import Path

    from ttcbench._api.host import load_plugins
    from ttcbench._data.fetch import MARKER
    from ttcbench._data.registry import load_registry
    from ttcbench._run.resolve import load_config

    config = Path(__file__).parents[3] / "configs" / "kitti.yaml"
    monkeypatch.setenv("TTCBENCH_DATA_CACHE", str(tmp_path))
    reg = load_registry()
    names = [n for n in reg if f"/{n}/" in config.read_text()]
    assert names, "configs/kitti.yaml names no registered drive"
    for name in names:
        number = int(reg[name].path.rsplit("_drive_", 1)[1].split("_")[0])
        make_drive(tmp_path / name, n=12, gap_after=5, number=number)
        (tmp_path / name / MARKER).write_text("{}")
    res = _cli("data", "path", *names)
    assert res.returncode == 0, res.stderr
    loaded = load_config(config, load_plugins())
    assert len(loaded.sequences) == len(names) and len(loaded.models) == 8


@pytest.mark.parametrize("change, message", [
    ({"topic": "/nope"}, "topic '/nope' is not in .*its topics: /cam/camera_info"),
    ({"path": "missing.bag"}, "does not exist")])
def test_a_bad_bag_sequence_is_exit_2_with_one_line(recordings, tmp_path, change, message):
    import re

    root, _ = recordings
    bag = {"path": str(root / "robot.bag"), "topic": "/cam/image_raw", **change}
    config = {"name": "bad", "sequences": [{"name": "b", "rosbag": bag}],
              "segmenters": [{"expansion": {}}], "models": [{"imm": {}}]}
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(config))
    res = _cli("run", str(tmp_path / "c.yaml"), "--out", str(tmp_path / "out"))
    lines = res.stderr.strip().splitlines()
    assert res.returncode == 2 and len(lines) == 1 and re.search(message, lines[0]), res.stderr
    assert not (tmp_path / "out").exists()


def test_images_that_change_size_mid_bag_are_missing_frames_in_a_pool(tmp_path):
    """A camera switched to another resolution in mid-recording: those frames are missing
    measurements (said in a note), with worker processes as in one."""
    write_bag(tmp_path / "w", ros1=False, n=16, gap_after=None, duplicate=None,
              resized=(5, 6, 7))
    config = {"name": "w", "sequences": [
        {"name": "bag", "rosbag": {"path": "w", "topic": "/cam/image_raw",
                                   "range_topic": "/range"},
         "target": {"roi": [270, 120, 100, 60]}}],
        "segmenters": [{"expansion": {}}], "models": [{"imm": {}}],
        "metrics": {"rank_by": "rte_median"}}
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(config))
    res = _cli("run", "c.yaml", "--out", "out", "--workers", "2", "--no-plots", "--quiet",
               cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert "Traceback" not in res.stderr
    assert "3 of 16 frames unreadable or of another size" in res.stderr
    rows = list(csv.DictReader((tmp_path / "out" / "leaderboard.csv").open()))
    assert [r["status"] for r in rows] == ["ok"]


def test_watch_streams_a_drive_and_a_bag_through_a_pair(recordings):
    """``ttcbench watch --source-plugin``: a KITTI drive and a ROS bag, frame by frame."""
    import json

    root, drive = recordings
    for source, extra in ((str(drive.path), ["--source-plugin", "kitti"]),
                          (str(root / "robot.bag"),
                           ["--source-plugin", "rosbag", "--param", "topic=/cam/image_raw",
                            "--roi", "270,120,100,60"])):
        res = _cli("watch", source, *extra, "--pair", "expansion/imm", "--jsonl", "-")
        assert res.returncode == 0, res.stderr
        lines = [json.loads(line) for line in res.stdout.splitlines()]
        # every frame the source delivers, in order; the drive's missing frame is skipped
        assert [x["frame"] for x in lines] == list(range(len(lines))) and len(lines) >= 30
        assert sum(x["detected"] for x in lines) >= 0.9 * len(lines), source
        assert any(isinstance(x["ttc_s"], float) for x in lines)
        assert "by stage: decode" in res.stderr

"""``ttcbench watch``: a folder and a recorded video streamed through a pair, with --jsonl and
--record; bad streams are one line."""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import cv2
import numpy as np
import pytest

from ttcbench._sources import SyntheticSource
from ttcbench._synth import write_sequence

from .conftest import run_cli, short_scene

FRAMES = 40


@pytest.fixture(scope="module")
def folder(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("watch") / "seq"
    write_sequence(SyntheticSource(**short_scene(frames=FRAMES)), out)
    return out


@pytest.fixture(scope="module")
def video(folder: Path) -> Path:
    path = folder.parent / "seq.avi"
    frames = sorted(folder.glob("*.png"))
    first = cv2.imread(str(frames[0]))
    out = cv2.VideoWriter(str(path), cv2.VideoWriter.fourcc(*"MJPG"), 30.0,
                          (first.shape[1], first.shape[0]))
    for f in frames:
        out.write(cv2.imread(str(f)))
    out.release()
    return path


def test_a_folder_streams_with_jsonl_and_an_annotated_video(folder: Path, tmp_path: Path):
    jsonl, mp4 = tmp_path / "w.jsonl", tmp_path / "w.mp4"
    res = run_cli("watch", str(folder), "--pair", "saturated/inverse-line", "--jsonl",
                  str(jsonl), "--record", str(mp4))
    assert res.returncode == 0, res.stderr
    lines = [json.loads(line) for line in jsonl.read_text().splitlines()]
    assert [x["frame"] for x in lines] == list(range(FRAMES))
    assert {"ttc_s", "interval_s", "warning", "reason", "box", "latency_ms"} <= set(lines[0])
    # where the time goes: reading the frame, then the pipeline's three stages, which add up
    # to the latency the line reports
    for x in lines:
        stages = x["stages_ms"]
        assert set(stages) == {"decode", "segmenter", "model", "policy"}
        assert all(v >= 0 for v in stages.values()) and stages["decode"] > 0
        pipeline = stages["segmenter"] + stages["model"] + stages["policy"]
        assert pipeline == pytest.approx(x["latency_ms"], abs=0.01)
    changes = [line for line in res.stdout.splitlines() if line.startswith("frame ")]
    flips = sum(a["warning"] != b["warning"] for a, b in itertools.pairwise(lines))
    assert len(changes) == flips + (1 if lines[0]["warning"] else 0)
    assert "latency p50" in res.stderr and "real-time factor" in res.stderr
    assert "by stage: decode" in res.stderr and "segmenter" in res.stderr
    cap, n = cv2.VideoCapture(str(mp4)), 0
    while cap.read()[0]:
        n += 1
    assert n == FRAMES


def test_a_recorded_video_streams_to_stdout_as_json_lines(video: Path):
    res = run_cli("watch", str(video), "--pair", "saturated/inverse-line", "--focal-px", "500",
                  "--jsonl", "-")
    assert res.returncode == 0, res.stderr
    lines = [json.loads(line) for line in res.stdout.splitlines()]
    assert len(lines) == FRAMES and all(x["detected"] for x in lines)


def test_show_without_a_window_is_one_line_exit_2_before_any_frame(folder: Path,
                                                                     tmp_path: Path):
    # the installed OpenCV is the headless wheel, and the test has no display either way
    jsonl = tmp_path / "w.jsonl"
    res = run_cli("watch", str(folder), "--pair", "saturated/inverse-line", "--show",
                  "--jsonl", str(jsonl))
    assert res.returncode == 2, res.stderr
    assert "--show" in res.stderr and "--record" in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1 and not jsonl.exists()


@pytest.mark.parametrize(("source", "says"), [
    ("9", "no camera at index 9"), ("nowhere.mp4", "neither a camera index")])
def test_a_stream_that_cannot_open_is_one_line_exit_2(source: str, says: str):
    res = run_cli("watch", source, "--pair", "saturated/inverse-line", "--focal-px", "500")
    assert res.returncode == 2 and says in res.stderr, res.stderr
    assert len(res.stderr.strip().splitlines()) == 1


def test_frames_that_change_size_stop_cleanly_keeping_what_was_written(folder: Path,
                                                                       tmp_path: Path):
    import shutil

    broken = tmp_path / "broken"
    shutil.copytree(folder, broken)
    frames = sorted(broken.glob("*.png"))
    cv2.imwrite(str(frames[10]), np.zeros((50, 50, 3), np.uint8))
    jsonl = tmp_path / "w.jsonl"
    res = run_cli("watch", str(broken), "--pair", "saturated/inverse-line", "--jsonl",
                  str(jsonl))
    assert res.returncode == 1 and "frame 10 is 50x50" in res.stderr, res.stderr
    assert len(jsonl.read_text().splitlines()) == 10


def test_synth_writes_a_video_and_its_watch_flags_run_it(tmp_path: Path):
    import shlex

    from .conftest import write_config

    config = write_config(tmp_path / "c.yaml", {
        "name": "v", "segmenters": ["saturated"], "models": ["inverse-line"],
        "sequences": [{"name": "a", "synthetic": short_scene(frames=FRAMES)},
                      {"name": "b", "synthetic": short_scene(frames=5)}]})
    video = tmp_path / "media" / "a.mp4"
    two = run_cli("synth", str(config), "--video", str(video))
    assert two.returncode == 2 and "--sequence (a, b)" in two.stderr and not video.exists()
    res = run_cli("synth", str(config), "--sequence", "a", "--video", str(video))
    assert res.returncode == 0, res.stderr
    assert not list(video.parent.glob(".*partial*"))  # written under a temporary name
    # the printed line is what to type: the video's camera and target as flags
    line = res.stdout.split("watch it with: ", 1)[1].strip().replace("SEG/MODEL",
                                                                      "saturated/inverse-line")
    words = shlex.split(line)
    assert words[:3] == ["ttcbench", "watch", str(video)] and "--focal-px" in words
    watched = run_cli(*words[1:], "--jsonl", "-")
    assert watched.returncode == 0, watched.stderr
    lines = [json.loads(x) for x in watched.stdout.splitlines()]
    assert len(lines) == FRAMES and sum(x["detected"] for x in lines) >= FRAMES - 1

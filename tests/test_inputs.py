"""Input files a sequence names are read with a bound (ttcbench.inputs.read_text)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from ttcbench.errors import DataError
from ttcbench.inputs import read_text

from .conftest import run_cli, write_config


def test_a_device_a_pipe_a_folder_a_large_or_binary_file_is_one_line(tmp_path: Path):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    big = tmp_path / "big.csv"
    big.write_bytes(b"x" * 2000)
    binary = tmp_path / "bin.csv"
    binary.write_bytes(b"\xff\xfe\x00")
    for path, line in ((Path("/dev/zero"), "is not a regular file"),
                       (fifo, "is not a regular file"), (tmp_path, "is not a regular file"),
                       (big, "is 2000 bytes; at most 1000"), (binary, "is not UTF-8 text"),
                       (tmp_path / "none.csv", "cannot read boxes")):
        with pytest.raises(DataError, match=line):
            read_text(path, "boxes", max_bytes=1000)
    ok = tmp_path / "ok.csv"
    ok.write_bytes("\ufeffframe,x\n".encode())
    assert read_text(ok, "boxes") == "frame,x\n"  # the BOM is not text


def test_a_camera_file_that_is_a_device_is_refused_at_once(tmp_path: Path):
    """``camera_file: /dev/zero`` read for 42 s before."""
    (tmp_path / "imgs").mkdir()
    import cv2
    import numpy as np

    for k in range(3):
        cv2.imwrite(str(tmp_path / "imgs" / f"{k}.png"), np.zeros((8, 8, 3), np.uint8))
    cfg = write_config(tmp_path / "c.yaml", {
        "name": "cam", "segmenters": ["saturated"], "models": ["inverse-line"],
        "sequences": [{"name": "a", "folder": {"path": "imgs", "camera_file": "/dev/zero"}}]})
    res = run_cli("run", str(cfg), "--out", str(tmp_path / "out"))
    assert res.returncode == 2, res.stderr
    assert "camera file '/dev/zero' is not a regular file" in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1

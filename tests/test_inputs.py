"""Input files a sequence names are read with a bound (ttcbench.inputs): text and images."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ttcbench.errors import DataError
from ttcbench.inputs import check_image_size, image_size, read_text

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


@settings(max_examples=40, deadline=None)
@given(w=st.integers(1, 300), h=st.integers(1, 300),
       ext=st.sampled_from([".png", ".jpg", ".bmp"]))
def test_the_header_gives_the_size_opencv_encodes(w: int, h: int, ext: str):
    import cv2
    import numpy as np

    ok, buf = cv2.imencode(ext, np.zeros((h, w, 3), np.uint8))
    assert ok
    assert image_size(buf.tobytes()) == (w, h)


def _png_header(w: int, h: int) -> bytes:
    """A PNG's signature and IHDR for ``w`` x ``h`` (no pixels: what a hostile file holds)."""
    import struct
    import zlib

    ihdr = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)
    chunk = b"IHDR" + ihdr
    return (b"\x89PNG\r\n\x1a\n" + struct.pack(">I", len(ihdr)) + chunk
            + struct.pack(">I", zlib.crc32(chunk)))


def test_an_image_whose_header_is_huge_is_refused_undecoded(tmp_path: Path):
    """A 20000x20000 PNG header decoded to 1.2 GB; the source now refuses it at once."""
    import cv2
    import numpy as np

    with pytest.raises(DataError, match="is 20000x20000 pixels: more than"):
        check_image_size(_png_header(20000, 20000), "image 'x.png'")
    check_image_size(_png_header(4000, 3000), "image 'x.png'")  # a 12 Mpx camera: fine
    imgs = tmp_path / "imgs"
    imgs.mkdir()
    for k in range(3):
        cv2.imwrite(str(imgs / f"{k}.png"), np.zeros((8, 8, 3), np.uint8))
    (imgs / "0.png").write_bytes(_png_header(20000, 20000))
    cfg = write_config(tmp_path / "c.yaml", {
        "name": "big", "segmenters": ["saturated"], "models": ["inverse-line"],
        "sequences": [{"name": "a", "folder": {"path": "imgs", "focal_px": 100, "fps": 10}}]})
    res = run_cli("run", str(cfg), "--out", str(tmp_path / "out"))
    assert res.returncode == 2, res.stderr
    assert "0.png' is 20000x20000 pixels" in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1


def test_a_damaged_png_and_a_huge_true_ttc_print_nothing_but_the_note(tmp_path: Path):
    """libpng printed 'libpng error: bad adaptive filter value' on the terminal (no newline)."""
    import cv2
    import numpy as np

    imgs = tmp_path / "imgs"
    imgs.mkdir()
    for k in range(12):
        img = np.full((60, 80, 3), 200, np.uint8)
        img[20:40, 30:50] = (30, 30, 220)
        cv2.imwrite(str(imgs / f"{k:03d}.png"), img)
    _ok, buf = cv2.imencode(".png", np.random.default_rng(0).integers(0, 255, (60, 80, 3),
                                                                    dtype=np.uint8))
    damaged = bytearray(buf.tobytes())
    for i in range(60, len(damaged), 7):
        damaged[i] ^= 0x55
    (imgs / "007.png").write_bytes(bytes(damaged))
    (tmp_path / "gt.csv").write_text("frame,ttc_frames\n" + "".join(f"{k},1e308\n"
                                                                   for k in range(12)))
    cfg = write_config(tmp_path / "c.yaml", {
        "name": "dmg", "segmenters": ["saturated"], "models": ["inverse-line"],
        "sequences": [{"name": "a", "folder": {"path": "imgs", "focal_px": 100, "fps": 10,
                                               "ground_truth": "gt.csv"}}]})
    for workers in ("0", "1"):
        res = run_cli("run", str(cfg), "--out", str(tmp_path / f"out{workers}"), "--quiet",
                      "--no-plots", "--workers", workers)
        assert res.returncode == 0, res.stderr
        assert "1 of 12 frames unreadable" in res.stderr
        assert "libpng" not in res.stderr and "Warning" not in res.stderr, res.stderr

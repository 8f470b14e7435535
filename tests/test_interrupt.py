"""A run killed at any moment leaves only complete files, and --resume finishes it exactly."""

import csv
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ttcbench._run.store import load_arrays

from .conftest import default_sigint, short_scene, write_config

CONFIG = {
    "name": "kill",
    "sequences": [{"name": "a", "seeds": list(range(6)),
                   "synthetic": short_scene(frames=40, noise={"sensor_std": 3.0})}],
    "segmenters": ["saturated"],
    "models": ["inverse-line", "twopoint", "slow-line"],
}


def _start(cfg: Path, out: Path, *extra: str) -> subprocess.Popen[str]:
    return subprocess.Popen([sys.executable, "-m", "ttcbench", "run", str(cfg), "--out",
                             str(out), "--workers", "1", "--no-plots", "--quiet", *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=default_sigint)


def _wait_for_cells(proc: subprocess.Popen[str], out: Path, n: int) -> None:
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if len(list((out / "cells").glob("cell-*.npz"))) >= n:
            return
        time.sleep(0.02)


def _assert_complete(out: Path) -> None:
    for path in out.rglob("*"):
        if path.is_dir() or path.name.startswith("."):
            continue  # hidden temporary files are removed by the next run
        if path.suffix == ".npz":
            assert load_arrays(path) is not None, path
        elif path.suffix == ".csv":
            with path.open(newline="") as fh:
                rows = list(csv.reader(fh))
            assert rows and len({len(r) for r in rows}) == 1, path


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> tuple[Path, bytes, str]:
    root = tmp_path_factory.mktemp("ref")
    cfg = write_config(root / "c.yaml", CONFIG)
    proc = _start(cfg, root / "out")
    assert proc.wait(timeout=300) == 0, proc.stderr.read() if proc.stderr else ""
    return cfg, (root / "out" / "predictions.csv").read_bytes(), \
        (root / "out" / "leaderboard.csv").read_text()


@pytest.mark.parametrize("cells_before_kill", [0, 2, 7, 13])
def test_sigkill_then_resume_gives_the_uninterrupted_results(reference, tmp_path: Path,
                                                            cells_before_kill):
    cfg, predictions, _ = reference
    out = tmp_path / "out"
    proc = _start(cfg, out)
    _wait_for_cells(proc, out, cells_before_kill)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    _assert_complete(out)
    resumed = _start(cfg, out, "--resume")
    assert resumed.wait(timeout=300) == 0
    assert (out / "predictions.csv").read_bytes() == predictions
    # no temporary file is left: only the folder's lock and its config fingerprint
    assert sorted(p.name for p in out.rglob(".*") if p.is_file()) == [
        ".lock", ".ttcbench-config.json"]


def test_ctrl_c_exits_130_and_says_how_to_resume(reference, tmp_path: Path):
    cfg, predictions, board = reference
    out = tmp_path / "out"
    proc = _start(cfg, out)
    _wait_for_cells(proc, out, 2)
    proc.send_signal(signal.SIGINT)
    assert proc.wait(timeout=60) == 130
    err = proc.stderr.read() if proc.stderr else ""
    assert "Traceback" not in err
    # the printed command repeats the flags that were used
    assert f"run {cfg} --out {out} --workers 1 --no-plots --quiet --resume" in err, err
    resumed = _start(cfg, out, "--resume")
    assert resumed.wait(timeout=300) == 0
    assert (out / "predictions.csv").read_bytes() == predictions
    assert (out / "leaderboard.csv").read_text().splitlines()[1].split(",")[:3] == \
        board.splitlines()[1].split(",")[:3]

import csv
import math
from pathlib import Path

import pytest

from ttcbench._cell import prediction_header

from .conftest import run_cli, short_scene, write_config

REQUIRED = ("sequence", "segmenter", "model", "frame", "size", "ttc_frames_pred",
            "collision_frame_pred", "ttc_frames_true", "collision_frame_true")
BOARD = ("rank", "segmenter", "model", "sequences", "rte_median", "rte_p90",
         "collision_frame_mae", "convergence_frames", "invalid_rate", "us_per_frame")


def _read(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as fh:
        return list(csv.DictReader(fh))


def test_plugins_lists_every_installed_plugin():
    out = run_cli("plugins")
    assert out.returncode == 0, out.stderr
    for name, dist in [("saturated", "ttcbench-reference"), ("inverse-line", "ttcbench-reference"),
                       ("twopoint", "ttcbench-twopoint"),
                       ("synthetic", "robot-ttcbench"), ("folder", "robot-ttcbench"),
                       ("video", "robot-ttcbench")]:
        assert any(line.split()[:2] == [name, dist] for line in out.stdout.splitlines()), name


def test_end_to_end_run_on_a_noiseless_constant_speed_scene(tmp_path: Path):
    cfg = write_config(tmp_path / "c.yaml", {
        "name": "e2e",
        "sequences": [{"name": "cyl", "synthetic": short_scene()},
                      {"name": "box", "synthetic": short_scene(
                          obstacle={"shape": "box", "color": "blue", "distance_m": 1.4})}],
        "segmenters": ["saturated"], "models": ["inverse-line"]})
    out = tmp_path / "out"
    res = run_cli("run", str(cfg), "--out", str(out), "--quiet")
    assert res.returncode == 0, res.stderr
    preds = _read(out / "predictions.csv")
    assert tuple(preds[0].keys()) == prediction_header()
    assert set(REQUIRED) <= set(preds[0])
    assert len(preds) == 2 * 40
    assert not any(r["touches_border"] == "1" for r in preds)
    late = [r for r in preds if int(r["frame"]) >= 15]
    errors = [abs(float(r["ttc_frames_pred"]) - float(r["ttc_frames_true"]))
              / float(r["ttc_frames_true"]) for r in late]
    assert all(math.isfinite(e) for e in errors)
    assert max(errors) < 0.15
    board = _read(out / "leaderboard.csv")
    assert len(board) == 1 and set(BOARD) <= set(board[0])
    assert float(board[0]["rte_median"]) < 0.1
    assert (out / "run.json").is_file() and (out / "leaderboard.md").is_file()


def test_bad_config_exits_2_and_writes_nothing(tmp_path: Path):
    cfg = write_config(tmp_path / "c.yaml", {
        "name": "bad", "sequences": [{"name": "a", "synthetic": short_scene()}],
        "segmenters": ["saturated"], "models": ["no-such-model"]})
    out = tmp_path / "out"
    res = run_cli("run", str(cfg), "--out", str(out))
    assert res.returncode == 2
    assert "unknown model 'no-such-model'" in res.stderr
    assert "Traceback" not in res.stderr
    assert not out.exists()


def test_synth_writes_a_folder_sequence(tmp_path: Path):
    scene = write_config(tmp_path / "scene.yaml", short_scene(frames=5))
    res = run_cli("synth", str(scene), "--out", str(tmp_path / "seq"))
    assert res.returncode == 0, res.stderr
    assert len(list((tmp_path / "seq").glob("frame_*.png"))) == 5
    assert len(_read(tmp_path / "seq" / "gt.csv")) == 5


def test_version_and_debug_after_the_command(tmp_path: Path):
    out = run_cli("--version")
    assert out.returncode == 0 and out.stdout.startswith("ttcbench ")
    res = run_cli("run", str(tmp_path / "missing.yaml"), "--debug")
    assert res.returncode == 2 and "Traceback" in res.stderr


def test_a_closed_output_pipe_ends_quietly():
    import subprocess
    import sys

    proc = subprocess.Popen([sys.executable, "-m", "ttcbench", "plugins"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.close()  # the reader is gone before anything was written
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=60) == 0
    assert "Traceback" not in err and "internal error" not in err and "Broken" not in err


def test_paths_resolve_from_the_config_wherever_it_runs(tmp_path: Path):
    import json
    import subprocess

    conf = tmp_path / "project" / "configs"
    conf.mkdir(parents=True)
    write_config(conf / "c.yaml", {
        "name": "where", "sequences": [{"name": "a", "synthetic": short_scene(frames=10)}],
        "segmenters": ["saturated"], "models": ["inverse-line"],
        "output": {"dir": "../results/where", "plots": "none"}})
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    res = run_cli("run", str(conf / "c.yaml"), "--quiet", cwd=elsewhere)
    assert res.returncode == 0, res.stderr
    out = tmp_path / "project" / "results" / "where"
    assert (out / "leaderboard.csv").is_file() and not any(elsewhere.iterdir())
    repo = Path(__file__).resolve().parents[1]
    head = subprocess.run(["git", "-C", str(repo), "rev-parse", "HEAD"], capture_output=True,
                          text=True, check=False).stdout.strip()
    record = json.loads((out / "run.json").read_text())
    # the revision of ttcbench's checkout, not of the folder it was run from
    assert record["git_revision"] == (head or None)


def test_filter_figures_are_drawn_for_the_configured_pairs(tmp_path: Path):
    cfg = {"name": "fig", "sequences": [{"name": "a", "synthetic": short_scene(frames=40)}],
           "segmenters": ["saturated"], "models": ["inverse-line", "twopoint"],
           "output": {"filter_figures": [{"segmenter": "saturated", "model": "inverse-line"}]}}
    res = run_cli("run", str(write_config(tmp_path / "c.yaml", cfg)), "--out",
                  str(tmp_path / "out"), "--quiet")
    assert res.returncode == 0, res.stderr
    figures = sorted(p.name for p in (tmp_path / "out" / "plots").glob("*__filter.png"))
    assert figures == ["a__saturated__inverse-line__filter.png"]
    cfg["output"]["filter_figures"][0]["model"] = "nope"
    bad = run_cli("run", str(write_config(tmp_path / "d.yaml", cfg)), "--out",
                  str(tmp_path / "o2"), "--quiet")
    assert bad.returncode == 2
    assert "output.filter_figures[0].model: 'nope' is not a configured model label" in bad.stderr


@pytest.mark.parametrize("value", ["1e308", "86401", "0", "-1", "inf", "soon"])
def test_a_cell_timeout_out_of_range_is_one_line_exit_2(tmp_path: Path, value):
    cfg = write_config(tmp_path / "c.yaml", {
        "name": "t", "sequences": [{"name": "s", "synthetic": short_scene(frames=10)}],
        "segmenters": ["saturated"], "models": ["inverse-line"]})
    res = run_cli("run", str(cfg), "--out", str(tmp_path / "out"), "--cell-timeout", value)
    assert res.returncode == 2 and "--cell-timeout" in res.stderr
    assert "internal error" not in res.stderr and not (tmp_path / "out").exists()
    doc = {"name": "t", "sequences": [{"name": "s", "synthetic": short_scene(frames=10)}],
           "segmenters": ["saturated"], "models": ["inverse-line"],
           "run": {"cell_timeout_s": 1e308}}
    res = run_cli("run", str(write_config(tmp_path / "d.yaml", doc)), "--out",
                  str(tmp_path / "out2"))
    assert res.returncode == 2 and "cell_timeout_s" in res.stderr


def test_a_full_disk_is_one_line_exit_2_and_the_cells_resume(tmp_path: Path, monkeypatch,
                                                             capsys):
    import errno

    import ttcbench._report.publish as publish_module
    from ttcbench._cli import main

    cfg = write_config(tmp_path / "c.yaml", {
        "name": "t", "sequences": [{"name": "s", "synthetic": short_scene(frames=10)}],
        "segmenters": ["saturated"], "models": ["inverse-line"]})
    out = tmp_path / "out"

    def full(path, *_args, **_kw):
        raise OSError(errno.ENOSPC, "No space left on device", str(path))

    monkeypatch.setattr(publish_module, "write_json", full)
    assert main(["run", str(cfg), "--out", str(out), "--quiet", "--workers", "1"]) == 2
    err = [ln for ln in capsys.readouterr().err.splitlines() if "error" in ln]
    assert len(err) == 1 and "No space left on device" in err[0] and "--resume" in err[0]
    err = err[0]
    assert "internal error" not in err and list((out / "cells").glob("cell-*.npz"))
    monkeypatch.undo()
    assert main(["run", str(cfg), "--out", str(out), "--quiet", "--workers", "1",
                 "--resume"]) == 0
    assert (out / "run.json").is_file()


def test_a_closed_stdout_is_a_note_not_an_internal_error(tmp_path):
    import subprocess
    import sys

    res = subprocess.run([sys.executable, "-m", "ttcbench", "plugins"], stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True, check=False,
                         preexec_fn=lambda: __import__("os").close(1))
    assert res.returncode == 0, res.stderr
    assert res.stderr.strip() == ("ttcbench: note: standard output is closed; what it would "
                                  "show is lost (the files a command writes are not)")

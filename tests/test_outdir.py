"""The output folder: locked while in use, fingerprinted for --resume, never stale."""

from __future__ import annotations

import fcntl
import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from ttcbench._run.outdir import OutputFolder, first_difference
from ttcbench.errors import ConfigError

from .conftest import run_cli, short_scene, write_config


def _cfg(path: Path, models=("inverse-line",), names=("a",), frames=12) -> Path:
    return write_config(path, {
        "name": "o", "sequences": [{"name": n, "synthetic": short_scene(frames=frames)}
                                   for n in names],
        "segmenters": ["saturated"], "models": list(models)})


def test_first_difference_names_the_setting():
    a = {"models": [{"name": "x", "params": {"jerk": 1}}], "name": "r"}
    b = {"models": [{"name": "x", "params": {"jerk": 2}}], "name": "r"}
    assert first_difference(a, b) == "models[0].params.jerk"
    assert first_difference({"s": [1, 2]}, {"s": [1]}) == "s[1]"
    assert first_difference(a, a) is None


def test_a_second_run_into_a_busy_folder_fails_at_once(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    # a run in progress holds the lock (here: another process holding it)
    holder = subprocess.Popen([sys.executable, "-c", (
        "import fcntl, sys, time\n"
        f"f = open({str(out / '.lock')!r}, 'a+'); fcntl.flock(f, fcntl.LOCK_EX)\n"
        "f.write('pid 4242 on test'); f.flush(); print('held', flush=True); time.sleep(60)")],
        stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout is not None and holder.stdout.readline().strip() == "held"
        res = run_cli("run", str(_cfg(tmp_path / "c.yaml")), "--out", str(out), "--quiet")
        assert res.returncode == 2
        assert "is in use by another ttcbench run (pid 4242 on test)" in res.stderr
        assert not (out / "predictions.csv").exists()
    finally:
        holder.kill()
        holder.wait()
    assert run_cli("run", str(_cfg(tmp_path / "c.yaml")), "--out", str(out),
                   "--quiet").returncode == 0


def test_resume_on_a_different_config_is_refused(tmp_path):
    out = tmp_path / "out"
    assert run_cli("run", str(_cfg(tmp_path / "c.yaml")), "--out", str(out), "--quiet",
                   "--no-plots").returncode == 0
    other = _cfg(tmp_path / "d.yaml", models=("twopoint",))
    res = run_cli("run", str(other), "--out", str(out), "--resume", "--quiet")
    assert res.returncode == 2
    assert "holds a run of a different config (first difference: models[0])" in res.stderr
    same = run_cli("run", str(_cfg(tmp_path / "c.yaml")), "--out", str(out), "--resume",
                   "--quiet", "--no-plots")
    assert same.returncode == 0, same.stderr


def test_a_new_run_leaves_nothing_of_the_old_one(tmp_path):
    out = tmp_path / "out"
    seeded = write_config(tmp_path / "s.yaml", {
        "name": "o", "sequences": [{"name": "old", "seeds": [1, 2],
                                    "synthetic": short_scene(frames=12)}],
        "segmenters": ["saturated"], "models": ["inverse-line"]})
    assert run_cli("run", str(seeded), "--out", str(out), "--quiet").returncode == 0
    assert (out / "scenarios.md").exists() and any((out / "plots").iterdir())
    (out / "my-notes.txt").write_text("mine")
    assert run_cli("run", str(_cfg(tmp_path / "c.yaml", names=("new",))), "--out", str(out),
                   "--quiet").returncode == 0
    assert not (out / "scenarios.md").exists()  # the new config has no seeds
    assert not [p for p in (out / "plots").iterdir() if "old" in p.name]
    assert "old" not in (out / "predictions.csv").read_text()
    assert (out / "my-notes.txt").read_text() == "mine"  # not ttcbench's: kept


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes to read-only folders")
def test_a_read_only_out_is_refused_before_any_work(tmp_path):
    out = tmp_path / "ro"
    out.mkdir()
    out.chmod(stat.S_IRUSR | stat.S_IXUSR)
    try:
        res = run_cli("run", str(_cfg(tmp_path / "c.yaml")), "--out", str(out), "--quiet")
        assert res.returncode == 2 and "cannot write to output folder" in res.stderr
    finally:
        out.chmod(stat.S_IRWXU)


def test_a_read_only_out_is_refused_even_for_root(tmp_path, monkeypatch):
    def refuse(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    out = tmp_path / "out"
    monkeypatch.setattr("tempfile.TemporaryFile", refuse)
    with pytest.raises(ConfigError, match=r"cannot write to output folder .*Permission denied"):
        OutputFolder(out).__enter__()


def test_a_cache_dir_that_is_a_file_is_refused(tmp_path):
    (tmp_path / "f").write_text("x")
    res = run_cli("run", str(_cfg(tmp_path / "c.yaml")), "--out", str(tmp_path / "out"),
                  "--cache-dir", str(tmp_path / "f"), "--quiet")
    assert res.returncode == 2 and "--cache-dir" in res.stderr and "not a directory" in res.stderr


def test_the_lock_is_released_when_the_holder_exits(tmp_path):
    out = tmp_path / "out"
    with OutputFolder(out), pytest.raises(ConfigError, match="in use"):
        OutputFolder(out).__enter__()
    with OutputFolder(out):  # free again
        fh = (out / ".lock").open()
        with pytest.raises(OSError):
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        fh.close()


def test_bad_input_after_the_folder_was_made_leaves_nothing_and_loses_nothing(tmp_path):
    from ttcbench.errors import DataError

    fresh = tmp_path / "fresh"
    with pytest.raises(DataError), OutputFolder(fresh) as folder:
        folder.begin({"name": "a"}, resume=False)
        raise DataError("the scheduler is unreachable")
    assert not fresh.exists()  # it made the folder: it removes it
    used = tmp_path / "used"
    with OutputFolder(used) as folder:
        folder.begin({"name": "old"}, resume=False)
    (used / "leaderboard.csv").write_text("the old results")
    before = (used / ".ttcbench-config.json").read_text()
    with pytest.raises(DataError), OutputFolder(used) as folder:
        folder.begin({"name": "new"}, resume=False)
        raise DataError("bad input found late")
    assert (used / "leaderboard.csv").read_text() == "the old results"
    assert (used / ".ttcbench-config.json").read_text() == before
    with OutputFolder(used) as folder:  # and --resume of the old config still works
        folder.begin({"name": "old"}, resume=True)


def test_a_run_without_plots_leaves_no_summary_plot_of_an_earlier_run(tmp_path: Path):
    cfg = write_config(tmp_path / "c.yaml", {
        "name": "p", "sequences": [{"name": "s", "synthetic": short_scene(frames=20)}],
        "segmenters": ["saturated"], "models": ["inverse-line"],
        "output": {"plots": "summary"}})
    out = tmp_path / "out"
    assert run_cli("run", str(cfg), "--out", str(out), "--quiet").returncode == 0
    assert (out / "plots" / "leaderboard.png").is_file()
    assert run_cli("run", str(cfg), "--out", str(out), "--quiet", "--no-plots").returncode == 0
    assert not list((out / "plots").glob("*.png"))
    assert "data:image/png;base64," not in (out / "report.html").read_text()

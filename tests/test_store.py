"""Segment-once cache, stored cells and --resume."""

from pathlib import Path

import numpy as np

from ttcbench._run.options import ExecOptions
from ttcbench._run.resolve import parse_config
from ttcbench._run.runner import run
from ttcbench._run.store import load_arrays, save_arrays
from ttcbench._sources.render import Renderer

from .conftest import short_scene


def _config(host, models=("inverse-line", "twopoint"), **scene):
    return parse_config({
        "name": "t", "segmenters": ["saturated"], "models": list(models),
        "sequences": [{"name": f"s{i}", "synthetic": short_scene(seed=i, frames=25, **scene)}
                      for i in range(2)]}, host)


def _no_rendering(monkeypatch):
    def fail(self, k):
        raise AssertionError("a cached rerun rendered a frame")

    monkeypatch.setattr(Renderer, "render", fail)


def test_rerun_reads_measurements_from_the_cache(host, tmp_path: Path, monkeypatch):
    run(_config(host), tmp_path / "a", ExecOptions(plots=False))
    first = (tmp_path / "a" / "predictions.csv").read_bytes()
    _no_rendering(monkeypatch)
    run(_config(host), tmp_path / "a", ExecOptions(plots=False))
    assert (tmp_path / "a" / "predictions.csv").read_bytes() == first
    # another output folder sharing the cache also does no image work
    run(_config(host), tmp_path / "b", ExecOptions(plots=False, cache_dir=tmp_path / "a" / "cache"))
    assert (tmp_path / "b" / "predictions.csv").read_bytes() == first


def test_changed_inputs_miss_the_cache(host, tmp_path: Path, monkeypatch):
    run(_config(host), tmp_path, ExecOptions(plots=False))
    _no_rendering(monkeypatch)
    # the source raises when it renders: a source fault fails the sequence's cells
    res = run(_config(host, noise={"sensor_std": 1.0}), tmp_path, ExecOptions(plots=False))
    assert res.failures and all("rendered a frame" in f.message for f in res.failures)


def test_resume_reuses_finished_cells(host, tmp_path: Path, monkeypatch):
    run(_config(host), tmp_path, ExecOptions(plots=False))
    board = (tmp_path / "leaderboard.csv").read_text()
    preds = (tmp_path / "predictions.csv").read_bytes()
    import ttcbench_twopoint

    def fail(self, z):
        raise AssertionError("a resumed run recomputed a finished cell")

    monkeypatch.setattr(ttcbench_twopoint.TwoPoint, "update", fail)
    run(_config(host), tmp_path, ExecOptions(plots=False, resume=True))
    assert (tmp_path / "leaderboard.csv").read_text() == board
    assert (tmp_path / "predictions.csv").read_bytes() == preds


def test_arrays_round_trip_and_damaged_files_read_as_missing(tmp_path: Path):
    save_arrays(tmp_path / "x.npz", {"a": np.arange(3.0)})
    assert load_arrays(tmp_path / "x.npz")["a"].tolist() == [0.0, 1.0, 2.0]
    (tmp_path / "y.npz").write_bytes(b"PK\x03\x04 truncated")
    assert load_arrays(tmp_path / "y.npz") is None
    assert not list(tmp_path.glob(".*"))  # no temporary file left behind


def test_written_files_respect_the_umask(tmp_path: Path):
    import os
    import stat

    from ttcbench._files import atomic_write_text

    for mask, mode in ((0o027, 0o640), (0o022, 0o644)):
        old = os.umask(mask)
        try:
            atomic_write_text(tmp_path / f"{mask:o}.txt", "x")
        finally:
            os.umask(old)
        assert stat.S_IMODE((tmp_path / f"{mask:o}.txt").stat().st_mode) == mode


def test_the_code_digest_follows_the_package_source(tmp_path, monkeypatch):
    import importlib
    import os

    from ttcbench._run.store import code_digest

    pkg = tmp_path / "digestpkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("X = 1\n")
    (pkg / "model.py").write_text("Y = 2\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    importlib.import_module("digestpkg.model")
    before = code_digest("digestpkg.model")
    assert before and code_digest("digestpkg") == before  # the top-level package's files
    code_digest.cache_clear()
    (pkg / "model.py").write_text("Y = 3  # changed\n")
    os.utime(pkg / "model.py", ns=(1, 1))
    assert code_digest("digestpkg.model") != before
    assert code_digest("not_a_module_anywhere") == ""

"""``every: N``: a sequence at 1/N of its source's frame rate, ground truth restated."""

from __future__ import annotations

import json
import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ttcbench._run.every import EveryNth
from ttcbench._run.wrapper import innermost
from ttcbench._sources.synthetic import SyntheticSource

from .conftest import run_cli, short_scene, write_config


def _scene(frames: int, fps: float) -> SyntheticSource:
    return SyntheticSource(**short_scene(frames=frames, fps=fps))


def test_every_2nd_frame_of_30_fps_is_the_15_fps_scene():
    """The motion is in seconds: the kept frames are the slower camera's frames."""
    fast, slow = _scene(40, 30.0), _scene(20, 15.0)
    kept = EveryNth(fast, 2)
    assert len(kept) == 20 and kept.camera.fps == 15.0
    a, b = kept.ground_truth(), slow.ground_truth()
    assert a is not None
    for key in ("ttc_frames", "collision_frame", "distance_m", "size_px", "box"):
        np.testing.assert_allclose(getattr(a, key), getattr(b, key), rtol=1e-9, atol=1e-9,
                                   err_msg=key)
    for f_kept, f_slow in zip(kept.frames(), slow.frames(), strict=True):
        assert f_kept is not None and f_slow is not None
        np.testing.assert_array_equal(f_kept, f_slow)


@settings(max_examples=40, deadline=None)
@given(n=st.integers(1, 60), every=st.integers(1, 7))
def test_kept_frames_and_length_agree(n, every):
    class Counted:
        name = "counted"

        def __len__(self):
            return n

        def frames(self):
            for k in range(n):
                yield np.full((1, 1, 3), k % 256, np.uint8)

    kept = EveryNth(Counted(), every)  # type: ignore[arg-type]
    got = [int(f[0, 0, 0]) for f in kept.frames()]
    assert got == [k % 256 for k in range(0, n, every)]
    assert len(kept) == len(got)


def test_a_wrapped_source_keeps_its_identity_but_not_its_key():
    src = _scene(12, 30.0)
    kept = EveryNth(src, 3)
    assert kept.fingerprint() != src.fingerprint()
    assert kept.fingerprint()["every"] == 3
    assert kept.name == "synthetic" and kept.target == src.target  # delegated
    assert innermost(kept) is src
    again = pickle.loads(pickle.dumps(kept))  # the pool sends sources to its workers
    assert len(again) == 4 and again.camera.fps == 10.0
    with pytest.raises(ValueError, match="'every' must be >= 1"):
        EveryNth(src, 0)


def test_missing_frames_counts_only_gaps_on_kept_frames():
    class Gappy:
        name = "gappy"

        def __len__(self):
            return 6

        def frames(self):  # frames 1 and 2 are the source's gaps
            yield from (None if k in (1, 2) else np.zeros((1, 1, 3), np.uint8)
                        for k in range(6))

        def missing_frames(self):
            return 2

    kept = EveryNth(Gappy(), 2)  # type: ignore[arg-type]
    assert sum(f is None for f in kept.frames()) == 1
    assert kept.missing_frames() == 1


def test_config_every_runs_at_the_lower_rate(tmp_path):
    cfg = write_config(tmp_path / "c.yaml", {
        "name": "rates",
        "sequences": [{"name": "full", "synthetic": short_scene(frames=30)},
                      {"name": "third", "every": 3, "synthetic": short_scene(frames=30)}],
        "segmenters": ["saturated"], "models": ["inverse-line"]})
    out = tmp_path / "out"
    res = run_cli("run", str(cfg), "--out", str(out), "--quiet", "--no-plots")
    assert res.returncode == 0, res.stderr
    assert "sequence 'third': 1 frame in 3 kept (10 of 30, 10 fps)" in res.stderr
    record = json.loads((out / "run.json").read_text())
    fps = {s["name"]: s["fps"] for s in record["sequences"]}
    assert fps == {"full": 30.0, "third": 10.0}
    table = (out / "scenarios.md").read_text()  # one column per sequence
    assert "| segmenter | model | full | third |" in table
    bad = write_config(tmp_path / "b.yaml", {
        "name": "rates", "sequences": [{"name": "x", "every": 0,
                                        "synthetic": short_scene(frames=30)}],
        "segmenters": ["saturated"], "models": ["inverse-line"]})
    res = run_cli("run", str(bad), "--out", str(tmp_path / "bad"), "--quiet")
    assert res.returncode == 2 and "every" in res.stderr
    assert not (tmp_path / "bad").exists()

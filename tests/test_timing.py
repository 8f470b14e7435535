"""ttcbench.timing: recorded times onto the nominal frame grid."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ttcbench.errors import DataError
from ttcbench.timing import frame_grid


def test_a_regular_recording_with_jitter_fills_every_frame():
    t = 100.0 + np.arange(50) / 10.0 + np.random.default_rng(0).normal(0, 0.01, 50)
    grid = frame_grid(t)
    assert grid.fps == pytest.approx(10.0, rel=0.02)
    assert grid.slots == tuple(range(50)) and grid.gaps == 0 and grid.duplicates == 0
    assert grid.notes() == []
    assert grid.times_s[0] == pytest.approx(100.0, abs=0.01)
    assert grid.times_s[-1] == pytest.approx(104.9, abs=0.01)


def test_gaps_become_missing_frames_and_duplicates_are_dropped():
    t = [0.0, 0.1, 0.2, 0.5, 0.5, 0.52, 0.6, 0.55]  # 0.3, 0.4 lost; 0.5 thrice; one late
    grid = frame_grid(t, fps=10.0)
    assert grid.slots == (0, 1, 2, None, None, 3, 6)
    assert grid.gaps == 2 and grid.duplicates == 3
    assert grid.notes() == ["2 of 7 frames missing in the recording at 10 fps (gaps: missing "
                            "measurements)", "3 duplicate or out-of-order images dropped"]


@pytest.mark.parametrize("times, fps, message", [
    ([], None, "no images"), ([0.0, float("nan")], None, "finite"),
    ([1.0, 1.0, 1.0], None, "do not increase"), ([0.0, 1.0], -3.0, "'fps' must be > 0"),
    ([0.0, 1e9], 30.0, "not one recording"),
    ([0.0, 1e-9, 2e-9], None, "give 1e\\+09 fps, not a camera's rate"),  # ns read as s
    ([0.0, 1e5, 2e5], None, "give 1e-05 fps")])
def test_bad_timings_are_named(times, fps, message):
    with pytest.raises(DataError, match=message):
        frame_grid(times, fps)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(0, 100, allow_nan=False), min_size=1, max_size=60),
       st.floats(0.5, 60))
def test_every_image_is_shown_once_or_dropped(times, fps):
    grid = frame_grid(times, fps)
    shown = [s for s in grid.slots if s is not None]
    assert shown == sorted(set(shown)) and shown[0] == 0  # in order, each once, the first
    assert len(shown) + grid.duplicates == len(times)
    assert grid.slots[-1] is not None and grid.gaps == len(grid) - len(shown)
    for k, i in enumerate(grid.slots):  # each image sits within half a frame of its time
        if i is not None:
            assert abs(times[i] - grid.times_s[k]) <= 0.5 / fps + 1e-9


def test_place_streams_recorded_items_onto_the_grid():
    grid = frame_grid([0.0, 0.1, 0.2, 0.5, 0.5, 0.6], fps=10.0)
    placed = list(grid.place(["a", "b", "c", "d", "d-again", "e"]))
    assert placed == ["a", "b", "c", None, None, "d", "e"]
    assert len(placed) == len(grid)
    assert list(grid.place(["a", "b"])) == ["a", "b"]  # a shorter stream ends early


@settings(max_examples=300, deadline=None)
@given(st.integers(20, 400), st.sampled_from([5.0, 10.0, 15.0, 30.0]),
       st.floats(0.0, 0.2), st.floats(0.0, 0.05), st.integers(0, 2**32 - 1))
def test_jittery_timestamps_land_in_their_own_frames(n, fps, jitter, gap_rate, seed):
    """A real camera's stamps: +-jitter of a period around the nominal grid, some frames lost.

    Every image must land in its own frame whether the rate is given or inferred, for jitter
    up to +-20 % of a period (+-20 ms at 10 Hz misplaced images in 137 of 200 recordings of
    200 frames before the grid counted frames step by step). From +-25 % two neighbours can
    be half a period apart, where no grid can tell one step from none.
    """
    rng = np.random.default_rng(seed)
    frames = np.flatnonzero(rng.random(n) >= gap_rate)
    frames = frames[frames >= frames[0]] - frames[0]
    if frames.size < 3:
        return
    times = 1000.0 + (frames + rng.uniform(-jitter, jitter, frames.size)) / fps
    for given_fps in (fps, None):
        grid = frame_grid(times, given_fps)
        placed = [k for k, slot in enumerate(grid.slots) if slot is not None]
        assert placed == frames.tolist() and grid.duplicates == 0

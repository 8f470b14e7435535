"""The shared tracker: prediction, gating, coasting, re-acquisition, search windows."""

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ttcbench_segmenters.tracker import Box, Tracker, TrackingParams


def _params(**kw):
    return TrackingParams(**kw)


def test_prediction_follows_constant_motion_and_growth():
    t = Tracker(_params(), None)
    for k in range(6):  # moving 4 px right and growing 5 % a frame
        s = 20 * 1.05 ** k
        t.update(Box(100 + 4 * k - s / 2, 50 - s / 2, s, s))
    p = t.predicted()
    cx, cy = p.centre
    assert cx == pytest.approx(100 + 4 * 6, abs=0.5) and cy == pytest.approx(50, abs=0.1)
    assert p.w == pytest.approx(20 * 1.05 ** 6, rel=0.01)


def test_gates_reject_far_and_fast_growing_candidates():
    t = Tracker(_params(), None)
    for _ in range(3):
        t.update(Box(100, 100, 20, 20))
    region = t.search_region((480, 640))
    near = Box(101, 100, 20, 21)
    far = Box(300, 100, 20, 20)
    huge = Box(90, 90, 45, 45)  # overlaps, but 5x the area in one frame
    assert t.choose([far, huge, near], [400, 2025, 420], region) == 2
    assert t.choose([far, huge], [400, 2025], region) is None


def test_acquisition_prefers_whole_regions_near_the_centre():
    t = Tracker(_params(), Box(290, 210, 60, 60))
    region = t.search_region((480, 640))
    assert region.w > 60  # the start box is searched around
    centre, side, cut = Box(300, 220, 30, 30), Box(285, 205, 60, 60), Box(295, 240, 60, 25)
    # a border-cut region only when no whole one is there
    assert t.choose([centre, cut], [900, 1500], region, [False, True]) == 0
    assert t.choose([cut], [1500], region, [True]) == 0  # only when nothing else
    assert t.choose([side], [3600], region) == 0
    # mostly outside the start box (a larger region beside the obstacle): never a start
    outside = Box(200, 150, 100, 100)  # 10 x 40 of its 100 x 100 inside
    assert t.choose([outside], [10000], region) is None
    assert t.choose([outside, centre], [10000, 900], region) == 1
    # inside, but far smaller than the start box: a detail of the scene, not the obstacle
    assert t.choose([Box(300, 220, 10, 10)], [100], region) is None


def test_coasting_then_reacquisition():
    t = Tracker(_params(max_coast=2), Box(0, 0, 50, 50))
    t.update(Box(10, 10, 20, 20))
    t.update(None)
    t.update(None)
    assert t.tracking and t.misses == 2
    t.update(None)
    assert not t.tracking  # dropped: the start region is searched again
    assert t.search_region((100, 100)).w > 50


def test_window_is_clipped_to_the_image():
    assert Box(-10, -5, 50, 40).window((30, 20)) == (0, 0, 20, 30)
    assert Box(5, 5, 0.5, 0.5).window((30, 20)) == (5, 5, 6, 6)


@settings(max_examples=100, deadline=None, database=None)
@given(st.lists(st.one_of(st.none(), st.tuples(
    st.floats(-1e4, 1e4), st.floats(-1e4, 1e4), st.floats(0.1, 1e4), st.floats(0.1, 1e4))),
    max_size=30))
def test_any_sequence_of_boxes_keeps_a_finite_state(boxes):
    t = Tracker(_params(), None)
    for b in boxes:
        t.update(None if b is None else Box(*b))
        p = t.predicted()
        if p is not None:
            assert all(math.isfinite(v) for v in (p.x, p.y, p.w, p.h)) and p.w > 0
        x0, y0, x1, y1 = t.search_region((480, 640)).window((480, 640))
        assert 0 <= x0 <= x1 <= 640 and 0 <= y0 <= y1 <= 480

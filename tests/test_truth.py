"""ttcbench.truth: speed by Savitzky-Golay with gaps, TTC, contact."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ttcbench.truth import savgol_derivative, truth_from_distance


def test_matches_scipy_without_gaps():
    signal = pytest.importorskip("scipy.signal")
    y = np.sin(np.linspace(0, 3, 40)) + np.random.default_rng(0).normal(0, 0.01, 40)
    for window, order in ((5, 2), (9, 3), (11, 2)):
        ref = signal.savgol_filter(y, window, order, deriv=1, mode="interp")
        assert np.allclose(savgol_derivative(y, window, order), ref, atol=1e-10)


@settings(max_examples=100, deadline=None)
@given(st.floats(-5, 5), st.floats(-2, 2), st.floats(-0.05, 0.05),
       st.lists(st.integers(0, 29), max_size=8))
def test_a_quadratic_with_holes_is_differentiated_exactly(c0, c1, c2, holes):
    k = np.arange(30, dtype=float)
    y = c0 + c1 * k + c2 * k * k
    y[holes] = np.nan
    d = savgol_derivative(y, 9, 2)
    ok = np.isfinite(d)
    assert np.allclose(d[ok], (c1 + 2 * c2 * k)[ok], atol=1e-7)
    assert not ok[holes].any()  # no value where the distance is missing


def test_constant_speed_gives_the_exact_ttc_and_no_contact_before_the_end():
    fps, v = 10.0, 2.0
    d = 20.0 - v * np.arange(50) / fps
    gt = truth_from_distance(d, fps)
    assert np.allclose(gt.ttc_frames, d / (v / fps))
    assert np.isnan(gt.collision_frame).all()


def test_contact_only_where_the_distance_reaches_zero():
    d = 1.0 - 0.3 * np.arange(8) / 10  # crosses zero between frames 33 and 34: not here
    assert np.isnan(truth_from_distance(d, 10.0).collision_frame).all()
    d = 1.0 - 0.3 * np.arange(40) / 10  # 0 at frame 33.33
    gt = truth_from_distance(d, 10.0)
    assert gt.collision_frame[0] == pytest.approx(100 / 3) and np.isnan(gt.collision_frame[35])


def test_standing_and_receding_obstacles_have_no_ttc():
    d = np.r_[np.full(20, 8.0), 8.0 + 0.05 * np.arange(20)]
    assert np.isnan(truth_from_distance(d, 10.0).ttc_frames).all()


def test_a_missing_distance_is_no_jump():
    d = 20.0 - 0.2 * np.arange(40)
    d[[10, 25, 26]] = np.nan
    gt = truth_from_distance(d, 10.0)
    assert np.isnan(gt.ttc_frames[[10, 25, 26]]).all()
    ok = np.isfinite(gt.ttc_frames)
    assert np.allclose(gt.ttc_frames[ok], (d / 0.2)[ok])

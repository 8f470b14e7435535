"""The expansion error of a segmenter, and the sound cells a model's default is calibrated on."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ttcbench._cell import (
    COLUMNS,
    DETECTED,
    FRAME,
    INTERVAL_LEVEL,
    SIZE_MEAS,
    TTC_HI,
    TTC_LO,
    TTC_PRED,
    TTC_TRUE,
    Cell,
    CellKey,
    CellMeta,
)
from ttcbench._finished.calibrate import SOUND_EXPANSION_ERR, _one, sound
from ttcbench._score.expansion import expansion_errors, measured_share
from ttcbench.calibration import IntervalScales, conformal_scale, nonconformity
from ttcbench.intervals import rate_interval, z_score


def _approach(n=60, fps=10.0, tau0=80.0, factor=1.0, noise=0.0, seed=0, seg="g",
              rate_std=None, rate_bias=1.0):
    """A constant-speed approach: S' = 100 tau0 / (tau0 - k), true TTC tau0 - k frames."""
    k = np.arange(n, dtype=float)
    tau = tau0 - k
    rng = np.random.default_rng(seed)
    size = factor * 100.0 * tau0 / tau * (1.0 + noise * rng.standard_normal(n))
    data = {c.name: np.full(n, math.nan) for c in COLUMNS}
    data.update({FRAME.name: k, TTC_TRUE.name: tau, SIZE_MEAS.name: size,
                 DETECTED.name: np.ones(n)})
    if rate_std is not None:  # a model's forecast: the true rate, off by N(0, rate_std)
        r = rate_bias / tau + rate_std * rng.standard_normal(n)
        iv = [rate_interval(float(x), rate_std, 0.9) or (math.nan, math.nan) for x in r]
        data.update({TTC_PRED.name: 1.0 / r, TTC_LO.name: np.array([a for a, _ in iv]),
                     TTC_HI.name: np.array([b for _, b in iv]),
                     INTERVAL_LEVEL.name: np.full(n, 0.9)})
    return Cell(CellKey("s", seg, "m"), CellMeta(fps=fps, scenario="s", split="dev"), data)


def test_exact_sizes_have_no_expansion_error_whatever_their_scale():
    for factor in (1.0, 0.37, 3.0):  # a box around the texture, not the outline: no TTC error
        err = expansion_errors(_approach(factor=factor))
        assert err.size > 20 and np.max(err) < 1e-9


def test_the_window_is_half_a_second_at_any_frame_rate():
    # 60 frames at 30 fps: a 15-frame window leaves 45 frames; at 4 fps a 2-frame one 58
    assert expansion_errors(_approach(fps=30.0)).size == 45
    assert expansion_errors(_approach(fps=4.0)).size == 58


@settings(max_examples=30, deadline=None)
@given(noise=st.floats(0.002, 0.2), seed=st.integers(0, 100))
def test_the_error_grows_with_the_noise_and_a_scale_factor_does_not_change_it(noise, seed):
    a = expansion_errors(_approach(noise=noise, seed=seed))
    b = expansion_errors(_approach(noise=noise, seed=seed, factor=2.5))
    np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-12)
    assert np.median(a) > 0
    less = expansion_errors(_approach(noise=noise / 4, seed=seed))
    assert np.median(less) < np.median(a)


def test_too_few_frames_or_no_approach_say_nothing():
    assert expansion_errors(_approach(n=5)).size == 0
    cell = _approach()
    cell.data[TTC_TRUE.name][:] = math.nan  # receding: no true TTC
    assert expansion_errors(cell).size == 0 and math.isnan(measured_share(cell))


def test_a_cell_is_sound_when_its_segmenter_measured_the_expansion():
    assert sound(_approach(noise=0.002))
    noisy = _approach(noise=0.3)
    assert np.median(expansion_errors(noisy)) > SOUND_EXPANSION_ERR and not sound(noisy)
    lost = _approach(noise=0.002)
    lost.data[DETECTED.name][::2] = 0  # measured on half the approaching frames
    lost.data[SIZE_MEAS.name][::2] = math.nan
    assert measured_share(lost) == pytest.approx(0.5) and not sound(lost)


def test_the_scale_of_sound_cells_leaves_out_a_segmenter_that_lost_the_obstacle():
    """A calibrated default must not widen every pair to cover one segmenter's failure."""
    good = [_approach(noise=0.002, seed=s, rate_std=0.002) for s in range(4)]
    # its forecasts are far off: the measurements were of something else
    broken = [_approach(noise=0.5, seed=s, seg="bad", rate_std=0.002, rate_bias=1 / 3)
              for s in range(4)]
    assert all(sound(c) for c in good) and not any(sound(c) for c in broken)
    both = _one("m", [(c, IntervalScales()) for c in good + broken], 0.9)
    only_good = _one("m", [(c, IntervalScales()) for c in good], 0.9)
    assert only_good.scale < both.scale / 3
    scores = np.concatenate([nonconformity(c[TTC_TRUE], c[TTC_PRED], c[TTC_LO], c[TTC_HI],
                                           c[INTERVAL_LEVEL]) for c in good])
    assert only_good.scale == pytest.approx(conformal_scale(scores, 0.9))
    covered = np.mean(scores <= only_good.scale * z_score(0.9))
    assert 0.88 <= covered <= 0.95  # the rate errors are N(0, rate_std): a scale near 1

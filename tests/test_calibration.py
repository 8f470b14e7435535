"""Split-conformal calibration of TTC intervals (ttcbench.calibration)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ttcbench import Camera, Estimate, Measurement, SizeModel
from ttcbench._run.pipeline import interval_scale, model_step
from ttcbench.calibration import (
    N_BINS,
    IntervalScales,
    binned_scores,
    conformal_scale,
    forecast_bins,
    min_bin_scores,
    mondrian_scales,
    nonconformity,
    scaled,
)
from ttcbench.intervals import rate_interval, z_score


def _frames(rng, n, true_std, model_std, level=0.9):
    """Frames whose model believes r ~ N(r_hat, model_std) while the truth scatters more."""
    r_true = rng.uniform(0.01, 0.1, n)
    r_hat = r_true + rng.normal(0, true_std, n)
    ivs = [rate_interval(r, model_std, level) for r in r_hat]
    lo = np.array([iv[0] for iv in ivs])
    hi = np.array([iv[1] for iv in ivs])
    ttc = np.where(r_hat > 0, 1 / np.maximum(r_hat, 1e-12), np.inf)
    return 1 / r_true, ttc, lo, hi, np.full(n, level)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10_000), ratio=st.floats(0.3, 5.0))
def test_a_calibrated_scale_covers_the_level_on_new_frames_like_the_old(seed, ratio):
    rng = np.random.default_rng(seed)
    model_std = 0.002
    dev = _frames(rng, 2000, model_std * ratio, model_std)
    c = conformal_scale(nonconformity(*dev), 0.9)
    assert c == pytest.approx(ratio, rel=0.15)  # the model's spread was off by that much
    ttc_true, ttc, lo, hi, _ = _frames(rng, 2000, model_std * ratio, model_std)
    covered = []
    for k in range(len(ttc)):
        est = scaled(Estimate(size=100.0, size_rate=1.0, ttc_frames=float(ttc[k]),
                              ttc_interval=(float(lo[k]), float(hi[k])), level=0.9), c)
        a, b = est.ttc_interval
        covered.append(a <= ttc_true[k] <= b)
    assert 0.87 <= np.mean(covered) <= 0.93


def test_too_few_frames_give_no_scale_and_uncoverable_frames_do_not_make_it_infinite():
    assert math.isnan(conformal_scale([1.0] * 5, 0.9))  # n + 1 = 6 < 1 / 0.1
    scores = [0.5] * 80 + [math.inf] * 20  # a fifth no spread can cover
    assert conformal_scale(scores, 0.9) == pytest.approx(0.5 / z_score(0.9))


def test_a_scale_of_one_is_the_estimate_itself_and_no_contact_stays_within():
    est = Estimate(size=50.0, size_rate=1.0, ttc_frames=50.0, ttc_interval=(30.0, math.inf),
                   contact_in=50.0, contact_interval=(30.0, math.inf))
    assert scaled(est, 1.0) is est
    wide = scaled(est, 2.0)
    assert wide.ttc_interval[0] < 30.0 and wide.ttc_interval[1] == math.inf
    narrow = scaled(est, 0.5)
    assert 30.0 < narrow.ttc_interval[0] <= 50.0 and narrow.ttc_interval[1] == math.inf


def _binned(rng, n, fps, ratios, model_std=0.002):
    """Frames at ``fps`` whose spread is off by ``ratios[b]`` in forecast bin b."""
    ttc_true, ttc, lo, hi, level = _frames(rng, n, model_std, model_std)
    bins = forecast_bins(ttc, fps)
    # widen the truth's scatter bin by bin: r_true = r_hat + ratio * (r_true - r_hat)
    r_hat = np.where(np.isfinite(ttc), 1 / ttc, 0.0)
    r_true = r_hat + np.asarray(ratios)[bins] * (1 / ttc_true - r_hat)
    return 1 / r_true, ttc, lo, hi, level, bins


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 10_000), near=st.floats(2.0, 6.0), far=st.floats(0.4, 1.2))
def test_factors_by_forecast_time_cover_each_bin_where_one_factor_misses_near_contact(
        seed, near, far):
    rng = np.random.default_rng(seed)
    fps = 10.0  # true TTCs of 10-100 frames: 1-10 s, the forecasts in bins 1, 2 and 3
    ratios = (near, near, far, far)
    dev = _binned(rng, 20000, fps, ratios)
    scores, dev_bins = binned_scores(*dev[:5], fps)
    assert len(scores) == len(dev_bins) and len(scores) >= 0.99 * len(dev[5])
    pooled, rel = mondrian_scales(scores, dev_bins, 0.9)
    new = _binned(rng, 20000, fps, ratios)
    one = IntervalScales(pooled, (1.0,) * N_BINS, fps)
    by_bin = IntervalScales(pooled, rel, fps)
    s, bins = binned_scores(*new[:5], fps)
    z = z_score(0.9)
    for b in range(N_BINS):
        mine = bins == b
        if mine.sum() < 1000:  # a coverage within 1 point (its binomial std)
            continue
        covered = s[mine] <= z * by_bin.scale * by_bin.by_ttc[b]
        assert 0.85 <= covered.mean() <= 0.95, (b, covered.mean())
    # one factor for all frames covers the bins far from the level: the most frames are in
    # bin 1 (1-3 s), so the factor fits them and over-covers the bins whose spread is off less
    far_cover = (s[bins >= 2] <= z * one.scale).mean()
    assert far_cover > 0.95


def test_a_bin_with_few_scores_shares_the_factor_of_the_next_and_none_gives_ones():
    rng = np.random.default_rng(1)
    need = min_bin_scores(0.9)
    assert need == 9
    scores = np.concatenate([rng.uniform(0, 4, need - 1), rng.uniform(0, 1, 400),
                             rng.uniform(0, 2, 400), rng.uniform(0, 2, 400)])
    bins = np.repeat([0, 1, 2, 3], [need - 1, 400, 400, 400])
    pooled, rel = mondrian_scales(scores, bins, 0.9)
    merged = conformal_scale(scores[bins <= 1], 0.9)
    assert rel[0] == rel[1] == pytest.approx(merged / pooled)
    assert rel[2] == pytest.approx(conformal_scale(scores[bins == 2], 0.9) / pooled)
    # the far bins short of scores join the group before them
    pooled, rel = mondrian_scales(scores[:need + 10], bins[:need + 10], 0.9)
    assert rel[0] == rel[1] == rel[2] == rel[3] == pytest.approx(1.0)
    assert math.isnan(mondrian_scales(np.ones(5), np.zeros(5, np.intp), 0.9)[0])
    # as many as the quantile needs: the bin keeps a factor of its own
    own = np.concatenate([np.full(need, 3.0), rng.uniform(0, 1, 400)])
    pooled, rel = mondrian_scales(own, np.repeat([0, 1], [need, 400]), 0.9)
    assert rel[0] == pytest.approx(conformal_scale(np.full(need, 3.0), 0.9) / pooled)
    assert rel[0] > 2 * rel[1]


def test_the_factor_of_a_frame_is_the_one_of_its_forecast_in_seconds():
    scales = IntervalScales(2.0, (4.0, 3.0, 2.0, 1.0), fps=5.0)
    assert scales.at(4.0) == 8.0  # 0.8 s
    assert scales.at(5.0) == 6.0  # 1 s: the bins are [0, 1), [1, 3), ...
    assert scales.at(29.0) == 4.0  # 5.8 s
    assert scales.at(30.0) == scales.at(math.inf) == scales.at(math.nan) == 2.0
    assert IntervalScales(1.0, (4.0, 3.0, 2.0, 1.0), fps=30.0).at(4.0) == 4.0  # 0.13 s
    got = forecast_bins(np.array([4.0, 5.0, 29.0, 30.0, math.inf, math.nan, -1.0]), 5.0)
    assert got.tolist() == [0, 1, 2, 3, 3, 3, 3]
    params = {"interval_scale": 1.5, "interval_scale_by_ttc": [2, 1, 1, 0.5]}
    assert IntervalScales.of_params(params, 10.0) == IntervalScales(1.5, (2, 1, 1, 0.5), 10.0)
    assert IntervalScales.of_params({}) == IntervalScales()


class _Countdown(SizeModel):
    """A model that forecasts 20, 19, ... frames, with a +-20 % interval."""

    name = "countdown"

    def reset(self):
        self.k = 0

    def update(self, z):
        ttc = 20.0 - self.k
        self.k += 1
        return Estimate(size=100.0, size_rate=100.0 / ttc, ttc_frames=ttc, contact_in=ttc,
                        ttc_interval=(0.8 * ttc, 1.25 * ttc), level=0.9)

    def forecast(self, steps):
        return np.full(steps, 100.0)


def test_the_runner_widens_only_the_frames_whose_forecast_is_in_a_widened_bin():
    camera = Camera(focal_px=500.0, fps=10.0)
    plain = _Countdown(camera)
    near = _Countdown(camera, interval_scale_by_ttc=(3.0, 1.0, 1.0, 1.0))
    assert interval_scale(near) == IntervalScales(1.0, (3.0, 1.0, 1.0, 1.0), 10.0)
    for k in range(18):
        z = Measurement(size=100.0)
        a = model_step(plain, z, k, 1000, interval_scale(plain)).estimate
        b = model_step(near, z, k, 1000, interval_scale(near)).estimate
        assert a.ttc_frames == b.ttc_frames == 20 - k
        if a.ttc_frames >= 10:  # 1 s and more at 10 fps: the factor 1
            assert b.ttc_interval == a.ttc_interval
        else:
            assert b.ttc_interval[0] < a.ttc_interval[0] and b.ttc_interval[1] > a.ttc_interval[1]

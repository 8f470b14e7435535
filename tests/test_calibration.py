"""Split-conformal calibration of TTC intervals (ttcbench.calibration)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ttcbench import Estimate
from ttcbench.calibration import conformal_scale, nonconformity, scaled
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

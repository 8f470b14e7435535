"""noise: the measurement noise learnt from the measurements' scatter."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ttcbench import Camera, Measurement
from ttcbench_kalman import ImmKalman
from ttcbench_kalman.noise import NoiseEstimate

F = 500.0


def _sizes(n, sigma, accel=0.0, seed=0):
    """S' of a 0.3 m obstacle from 3 m at 0.15 m/s (30 fps), accelerating, plus noise."""
    t = np.arange(n) / 30.0
    z = 3.0 - 0.15 * t - 0.5 * accel * t * t
    rng = np.random.default_rng(seed)
    return F * 0.3 / z + sigma * rng.standard_normal(n)


def _learn(sizes, sigma0=1.0):
    est = NoiseEstimate(sigma0, window=15, memory=90.0, prior_weight=30.0)
    for s in sizes:
        est.push(float(s), F)
    return est.sigma


@settings(deadline=None, max_examples=25)
@given(sigma=st.floats(0.3, 4.0), accel=st.floats(-0.02, 0.01), seed=st.integers(0, 10**6))
def test_the_learnt_noise_is_the_true_noise_whatever_the_motion(sigma, accel, seed):
    # the quadratic of y absorbs a constant acceleration: only the noise is left (after 10 s
    # the prior of 1 px still weighs 1 %, which reads a std below 0.3 px 10-15 % high)
    assert _learn(_sizes(300, sigma, accel, seed)) == pytest.approx(sigma, rel=0.3)


def test_the_prior_holds_until_a_window_is_full_and_gaps_restart_it():
    est = NoiseEstimate(2.0, window=15, memory=90.0, prior_weight=30.0)
    sizes = _sizes(40, 0.3)
    for s in sizes[:14]:
        est.push(float(s), F)
    assert est.sigma == 2.0
    for k, s in enumerate(sizes[14:]):
        est.push(None if k % 10 == 0 else float(s), F)  # never 15 in a row
    assert est.sigma == 2.0


def test_a_jump_of_the_segmentation_moves_the_estimate_a_bounded_step():
    sizes = _sizes(300, 0.4)
    calm = _learn(sizes)
    jumped = sizes.copy()
    jumped[250:] += 25.0  # a 25 px jump: a key-frame switch, not noise
    assert calm == pytest.approx(0.4, rel=0.3)
    assert _learn(jumped) < 3 * calm


def test_the_estimate_stays_within_its_bounds():
    quiet = NoiseEstimate(1.0, window=15, memory=90.0, prior_weight=30.0, least=0.3)
    for s in _sizes(300, 0.0):  # no noise: only the prior's remnant
        quiet.push(float(s), F)
    assert quiet.sigma == 0.3
    est = NoiseEstimate(1.0, window=5, memory=2.0, prior_weight=1.0, most=3.0)
    for s in 100 + 50 * np.random.default_rng(1).standard_normal(60):
        est.push(float(abs(s) + 1), F)
    assert est.sigma == 3.0


@pytest.mark.parametrize(("noise", "true_std", "expected"), [
    ("fixed", 0.4, 1.0), ("fixed", 3.0, 1.0),
    ("learnt", 0.4, 0.4), ("learnt", 3.0, 3.0),
    ("at-least", 0.4, 1.0), ("at-least", 3.0, 3.0),
])
def test_imm_takes_the_noise_as_told(noise, true_std, expected):
    sizes = _sizes(300, true_std)
    model = ImmKalman(Camera(focal_px=F, fps=30.0), noise=noise, sigma_px=1.0)
    for s in sizes:
        model.update(Measurement(size=float(s)))
    assert model.noise_std() == pytest.approx(expected, rel=0.3)


def test_imm_default_least_noise_is_the_quantisation_of_two_edges():
    model = ImmKalman(Camera(focal_px=F, fps=30.0))
    for s in _sizes(300, 0.1):
        model.update(Measurement(size=float(s)))
    assert model.noise_std() == pytest.approx((2 / 12) ** 0.5, abs=0.01)

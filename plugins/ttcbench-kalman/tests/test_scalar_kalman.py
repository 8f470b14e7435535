import math

import numpy as np
import pytest

from ttcbench import Camera, Measurement
from ttcbench.errors import ParamError
from ttcbench_kalman import ScalarKalman

CAM = Camera(focal_px=500.0, fps=30.0)


def test_reproduces_eqs_6_to_12_on_three_samples():
    # S' = 50, 52, 51 px, f = 500 px, sigma_px = 1, process_std = 0.02, mu_p = 0:
    # theta_i = 2 atan(S'/2f); s2_i = (1 / (f (1 + (S'/2f)^2)))^2
    # k=1: theta = 0.0999167914, s^2 = 3.98007e-6 (the first measurement)
    # k=2: s1^2 = 3.98007e-6 + (0.02 * 0.0999168)^2 = 7.97341e-6, K = 0.667127,
    #      theta = 0.0999168 + K (0.1039064 - 0.0999168) = 0.1025784, s^2 = 2.65414e-6
    # k=3: K = 0.632988, theta = 0.1021564, s^2 = 2.51883e-6
    m = ScalarKalman(CAM)
    expected = [(0.0999167914, 3.980075e-6), (0.1025783763, 2.654136e-6),
                (0.1021563809, 2.518830e-6)]
    for size, (theta, var) in zip([50, 52, 51], expected, strict=True):
        m.update(Measurement(size=size))
        assert m.x == pytest.approx(theta, rel=1e-8)
        assert pytest.approx(var, rel=1e-5) == m.P


def test_missing_measurement_predicts_only():
    m = ScalarKalman(CAM)
    m.update(Measurement(size=50))
    x, p = m.x, m.P
    est = m.update(None)
    assert m.x == x
    assert pytest.approx(p + (0.02 * x) ** 2) == m.P
    assert math.isfinite(est.size)


@pytest.mark.parametrize("bad", [0.0, -3.0, math.nan, math.inf])
def test_invalid_sizes_are_skipped(bad):
    m = ScalarKalman(CAM)
    est = m.update(Measurement(size=bad))
    assert math.isnan(est.ttc_frames)
    assert math.isnan(m.x)


def test_constant_speed_ttc_converges():
    # a plane at Z = 100 - k (metres per frame units) seen with f = 500 and height 1
    m = ScalarKalman(CAM, sigma_px=0.01)
    for k in range(60):
        est = m.update(Measurement(size=500.0 / (100.0 - k)))
    true = 100.0 - 59
    # the rate is a window slope of a convex curve: a small lag, well under 5 %
    assert est.ttc_frames == pytest.approx(true, rel=0.05)
    assert est.contact_in == est.ttc_frames


def test_receding_gives_inf_not_negative():
    m = ScalarKalman(CAM)
    for k in range(20):
        est = m.update(Measurement(size=100.0 - k))
    assert est.ttc_frames == math.inf


def test_forecast_reaches_contact_at_tau():
    m = ScalarKalman(CAM, sigma_px=0.01)
    for k in range(40):
        m.update(Measurement(size=500.0 / (100.0 - k)))
    tau = m.update(Measurement(size=500.0 / 60.0)).ttc_frames
    path = m.forecast(200)
    before = path[: math.floor(tau) - 1]
    assert np.all(np.isfinite(before)) and np.all(np.diff(before) > 0)
    assert np.all((path[math.ceil(tau):] < 0) | np.isinf(path[math.ceil(tau):]))


def test_bad_params_name_the_key():
    with pytest.raises(ParamError, match=r"'sigma_px' must be > 0 \(got -1\)"):
        ScalarKalman(CAM, sigma_px=-1)
    with pytest.raises(ParamError, match="did you mean 'sigma_px'"):
        ScalarKalman(CAM, sigma_pix=1)


def test_get_params_round_trips():
    m = ScalarKalman(CAM, process_std=0.05)
    assert ScalarKalman(CAM, **m.get_params()).get_params() == m.get_params()


def _braking(fps, seconds=5.0, **params):
    """S' of a 0.5 m obstacle seen from 8 m at 1.5 m/s, braking at 0.15 m/s^2 (f = 500 px)."""
    m = ScalarKalman(Camera(focal_px=500.0, fps=fps), sigma_px=0.05, **params)
    n = int(seconds * fps)
    t = np.arange(n) / fps
    z = 8.0 - 1.5 * t + 0.075 * t * t
    for zk in z:
        est = m.update(Measurement(size=500.0 * 0.5 / zk))
    speed = 1.5 - 0.15 * t[-1]
    return est.ttc_frames / fps, z[-1] / speed  # forecast and true TTC, s


def test_the_rate_window_is_a_time_so_a_slow_camera_does_not_lag_a_braking_robot():
    assert ScalarKalman(Camera(focal_px=500.0, fps=30.0))._sizes.values.maxlen == 10
    assert ScalarKalman(Camera(focal_px=500.0, fps=5.0))._sizes.values.maxlen == 3
    fast, true = _braking(30.0)
    slow, _ = _braking(5.0)
    assert fast == pytest.approx(true, rel=0.05) and slow == pytest.approx(true, rel=0.08)
    # ten frames at 5 fps (the former default) span 2 s: the TTC comes out well short
    lagged, _ = _braking(5.0, rate_window_s=2.0)
    assert abs(lagged - true) > 2 * abs(slow - true)


@pytest.mark.parametrize("fps", [5.0, 30.0])
def test_intervals_from_the_third_frame_cover_at_a_slow_and_a_fast_rate(fps):
    """At 5 fps a fit has one residual degree of freedom; pooled over a second it holds."""
    hits = []
    for seed in range(30):
        rng = np.random.default_rng(seed)
        m = ScalarKalman(Camera(focal_px=500.0, fps=fps), interval_scale=1.0)
        n = int(5 * fps)
        for k in range(n):
            z = 10.0 - k / fps  # 1 m/s; S' noise of 1 px, the model's sigma_px
            est = m.update(Measurement(size=250.0 / z + rng.standard_normal()))
            assert (est.ttc_interval is None) == (k < 2)
            if k >= n // 2:
                lo, hi = est.ttc_interval
                hits.append(lo <= (10.0 - k / fps) * fps <= hi)
    assert np.mean(hits) >= 0.85

import math

import numpy as np
import pytest

from ttcbench import Camera, Measurement
from ttcbench.geometry import contact_from_path
from ttcbench_sysid import SysIdModel
from ttcbench_sysid.era import identify

CAM = Camera(focal_px=500.0, fps=30.0)


def _feed(model, k, noise, rng):
    size = 150.0 / (2.8 - 0.35 * k / 30)  # contact at frame 240
    return model.update(Measurement(size=round(size + noise * rng.standard_normal())))


def test_noisy_constant_speed_collision_forecast_within_10_percent():
    rng = np.random.default_rng(7)
    m = SysIdModel(CAM)
    errors = []
    for k in range(210):
        _feed(m, k, 1.0, rng)
        if k >= 60:
            contact = k + contact_from_path(m.forecast(400))
            errors.append(abs(contact - 240.0) / (240.0 - k))
    assert np.median(errors) < 0.10
    assert np.percentile(errors, 90) < 0.25


def test_plain_era_degenerates_and_stabilised_does_not():
    import control

    rng = np.random.default_rng(3)
    k = np.arange(30)
    y = 10.0 - 0.04 * k + rng.normal(0, 0.05, 30)
    raw, _ = control.eigensys_realization(y, r=2, m=14, n=15)
    assert not np.allclose(np.linalg.eigvals(raw.A), 1.0, atol=1e-3)  # noise moves the poles
    model = identify(y, max_order=3, sv_factor=5.0, snap=0.1)
    assert np.allclose(np.linalg.eigvals(model.A)[:2], 1.0)
    y_now = model.C @ model.x_last
    rate = model.C @ model.A @ model.x_last - y_now
    assert -y_now / rate == pytest.approx((10.0 - 0.04 * 29) / 0.04, rel=0.1)


def test_receding_obstacle_gives_no_collision():
    m = SysIdModel(CAM)
    for k in range(40):
        est = m.update(Measurement(size=100.0 - k))
    assert est.ttc_frames == math.inf
    assert contact_from_path(m.forecast(300)) == math.inf


def test_missing_frames_are_bridged():
    m = SysIdModel(CAM)
    rng = np.random.default_rng(0)
    for k in range(40):
        _feed(m, k, 0.0, rng)
    est = m.update(None)
    assert est.ttc_frames == pytest.approx(240 - 40, rel=0.02)


def test_closed_form_contact_matches_the_simulated_statespace():
    rng = np.random.default_rng(5)
    m = SysIdModel(CAM)
    for k in range(120):
        est = _feed(m, k, 1.0, rng)
    assert est.contact_in == pytest.approx(contact_from_path(m.forecast(400)), rel=1e-6)


@pytest.mark.parametrize("fps", [5.0, 30.0])
def test_it_forecasts_from_the_third_usable_measurement_with_an_interval(fps):
    """A 20-frame approach at 5 fps was silent until the first fit (half of it, or all)."""
    cam = Camera(focal_px=537.0, fps=fps)
    m = SysIdModel(cam)
    rng = np.random.default_rng(0)
    for k in range(20):
        z = 5.0 - (1.0 / fps) * k  # 1 m/s toward a wall from 5 m
        size = 537.0 * 0.9 / z + rng.normal(0, 0.5)
        est = m.update(None if k == 1 else Measurement(size=size))
        usable = k + 1 - (k >= 1)
        if usable < 3:
            continue
        assert math.isfinite(est.ttc_frames), k
        lo, hi = est.ttc_interval
        assert lo <= est.ttc_frames <= hi, k
        assert est.ttc_frames == pytest.approx(z * fps, rel=0.5), k


def test_three_measurements_far_apart_still_give_a_forecast():
    # seen on frames 0, 33 and 39 only (a segmenter that rarely measures): the first is more
    # than a window (30 frames) old when the third comes, and the startup line still has it
    m = SysIdModel(Camera(focal_px=500.0, fps=10.0))
    est = None
    for k in range(40):
        z = 6.0 - 0.1 * k
        est = m.update(Measurement(size=500.0 * 0.5 / z) if k in (0, 33, 39) else None)
    assert est is not None and math.isfinite(est.ttc_frames)
    assert est.ttc_frames == pytest.approx((6.0 - 3.9) / 0.1, rel=0.1)

import math
import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ttcbench import Camera, Measurement
from ttcbench.geometry import contact_from_path
from ttcbench_kalman import CVKalman, InverseKalman

CAM = Camera(focal_px=500.0, fps=30.0)


def _approach(model, frames=120, z0=4.0, speed=0.01, accel=0.0, noise=0.0, seed=0):
    """Feed S' = f H / Z with H = 0.3 m, Z(k) = z0 - speed k - accel k^2 / 2."""
    rng = np.random.default_rng(seed)
    est = None
    for k in range(frames):
        z = z0 - speed * k - 0.5 * accel * k * k
        size = 500 * 0.3 / z + noise * rng.standard_normal()
        est = model.update(Measurement(size=size))
    return est, z0 - speed * (frames - 1) - 0.5 * accel * (frames - 1) ** 2


def test_inverse_is_exact_at_constant_speed():
    est, z = _approach(InverseKalman(CAM))
    assert est.ttc_frames == pytest.approx(z / 0.01, rel=1e-6)
    assert est.contact_in == pytest.approx(z / 0.01, rel=1e-6)


def test_inverse_with_noise_is_within_5_percent():
    est, z = _approach(InverseKalman(CAM), noise=0.5)
    assert est.ttc_frames == pytest.approx(z / 0.01, rel=0.05)


def test_inverse_ca_forecasts_contact_of_a_braking_robot():
    # Z = 4 - 0.02 k + 0.00005 k^2: the robot stops at k = 200 at Z = 2 (no contact)
    m = InverseKalman(CAM, motion="ca", sigma_px=0.05)
    est, _ = _approach(m, frames=100, speed=0.02, accel=-1e-4)
    assert est.contact_in == math.inf
    assert m.kf.x[2, 0] == pytest.approx(1e-4 / 0.3, rel=0.05)  # y = Z / H, H = 0.3 m
    cv = InverseKalman(CAM, sigma_px=0.05)
    est_cv, _ = _approach(cv, frames=100, speed=0.02, accel=-1e-4)
    assert math.isfinite(est_cv.contact_in)  # the constant-speed model expects a crash


def test_cv_kalman_tracks_theta_rate():
    est, z = _approach(CVKalman(CAM, sigma_px=0.01))
    assert est.ttc_frames == pytest.approx(z / 0.01, rel=0.05)


@pytest.mark.parametrize("cls", [CVKalman, InverseKalman])
def test_receding_and_missing(cls):
    m = cls(CAM)
    for k in range(30):
        est = m.update(Measurement(size=100.0 - k))
    assert est.ttc_frames == math.inf
    assert m.update(None).ttc_frames >= 0
    assert math.isnan(cls(CAM).update(None).ttc_frames)


@pytest.mark.parametrize("cls", [CVKalman, InverseKalman])
def test_pickles_mid_stream(cls):
    m = cls(CAM)
    _approach(m, frames=20)
    clone = pickle.loads(pickle.dumps(m))
    a, b = m.update(Measurement(size=60.0)), clone.update(Measurement(size=60.0))
    assert a == b


def test_inverse_forecast_crosses_at_contact_in():
    m = InverseKalman(CAM)
    est, _ = _approach(m)
    assert contact_from_path(m.forecast(400)) == pytest.approx(est.contact_in, rel=1e-6)


sizes = st.one_of(st.none(), st.floats(allow_nan=True, allow_infinity=True, width=64),
                  st.floats(0.5, 2000.0))


@settings(max_examples=60, deadline=None)
@given(st.lists(sizes, min_size=1, max_size=60),
       st.sampled_from([CVKalman, InverseKalman]), st.sampled_from(["cv", "ca"]))
def test_random_streams_never_raise_or_go_negative(stream, cls, motion):
    m = cls(CAM, motion=motion) if cls is InverseKalman else cls(CAM)
    for s in stream:
        est = m.update(None if s is None else Measurement(size=s))
        assert not est.ttc_frames < 0
        if est.contact_in is not None:
            assert not est.contact_in < 0


@pytest.mark.parametrize("motion", ["cv", "ca"])
def test_inverse_process_noise_is_the_same_per_second_at_any_frame_rate(motion):
    """A slower camera's filter must not believe the speed changes less per second."""
    y, v_s, a_s = 10.0, -2.0, 0.3  # y = Z/H; its rate and acceleration per second
    per_second = []
    for fps in (5.0, 10.0, 30.0):
        m = InverseKalman(Camera(focal_px=500.0, fps=fps), motion=motion)
        x = np.array([y, v_s / fps, a_s / fps**2][: 2 if motion == "cv" else 3])
        q = m.process_noise(x)
        # the variance of the highest derivative accumulated over one second, in seconds
        k = 1 if motion == "cv" else 2
        per_second.append(fps * q[k, k] * fps ** (2 * k))
    np.testing.assert_allclose(per_second, per_second[0], rtol=1e-9)


def test_inverse_intervals_cover_as_well_at_5_fps_as_at_30():
    """One physical approach with a speed that wanders, seen at two frame rates."""
    covered = {}
    for fps in (5.0, 30.0):
        hits = []
        for seed in range(40):
            rng = np.random.default_rng(seed)
            n = int(6 * fps)
            dt = 1.0 / fps
            # a closing speed of 1 m/s that wanders by 15 % per square-root second
            speed = 1.0 * np.exp(np.cumsum(0.15 * np.sqrt(dt) * rng.standard_normal(n)))
            z = 9.0 - np.concatenate([[0.0], np.cumsum(speed[:-1] * dt)])
            m = InverseKalman(Camera(focal_px=500.0, fps=fps), interval_scale=1.0)
            for k in range(n):
                est = m.update(Measurement(size=500 * 0.5 / z[k] + 0.3 * rng.standard_normal()))
            true = z[-1] / speed[-1] * fps  # frames, at the last speed
            lo, hi = est.ttc_interval
            hits.append(lo <= true <= hi)
        covered[fps] = np.mean(hits)
    assert abs(covered[5.0] - covered[30.0]) <= 0.2, covered

"""imm: transitions, regimes that follow the motion, accuracy under speed changes."""

import numpy as np
import pytest

from ttcbench import Camera, Measurement
from ttcbench_kalman import ImmKalman, InverseKalman
from ttcbench_kalman.imm import transition_matrix
from ttcbench_kalman.mixing import ImmBank

CAM = Camera(focal_px=500.0, fps=30.0)


def _stream(speeds, z0=4.0, noise=0.5, seed=0):
    """S' = f H / Z for H = 0.3 m, Z falling by ``speeds[k]`` metres in frame k."""
    rng = np.random.default_rng(seed)
    z = z0 - np.concatenate([[0.0], np.cumsum(speeds[:-1])])
    sizes = 500 * 0.3 / z + noise * rng.standard_normal(len(z))
    return z, sizes


def test_transition_matrix_rows_are_distributions():
    m = transition_matrix(0.95)
    assert m.shape == (4, 4) and np.allclose(m.sum(axis=1), 1.0)
    assert np.allclose(np.diag(m), 0.95) and m[0, 1] == pytest.approx(0.05 / 3)
    assert transition_matrix(0.9, 3)[2, 0] == pytest.approx(0.05)
    per = transition_matrix([0.99, 0.9, 0.99, 0.9])
    assert np.allclose(per.sum(axis=1), 1.0) and np.allclose(np.diag(per), [0.99, 0.9, 0.99, 0.9])
    assert per[1, 0] == pytest.approx(0.1 / 3) and per[0, 1] == pytest.approx(0.01 / 3)


def test_the_held_regimes_last_longer_than_the_changes():
    model = ImmKalman(CAM, hold_s=5.0, regime_s=2.0)
    model.update(Measurement(size=50.0))
    stays = np.diag(model.bank.M)
    assert stays == pytest.approx([1 - 1 / 150, 1 - 1 / 60, 1 - 1 / 150, 1 - 1 / 60])


def _mode_probabilities(speeds, noise=0.2):
    model = ImmKalman(CAM)
    _, sizes = _stream(speeds, noise=noise)
    out = []
    for s in sizes:
        est = model.update(Measurement(size=s))
        out.append(model.bank.mu.copy())
    return np.array(out), est


def test_regimes_follow_the_motion():
    const, est = _mode_probabilities(np.full(120, 0.01))
    # every regime fits a constant speed; the steady one best
    assert est.extra["regime"] == 0.0 and est.extra["regime_p"] == pytest.approx(const[-1, 0])
    assert const[30:, 0].mean() > const[30:, 1:].max(axis=1).mean()
    braking, _ = _mode_probabilities(np.concatenate(
        [np.full(40, 0.02), np.linspace(0.02, 0.002, 40), np.full(40, 0.002)]))
    # more belief in the constant-acceleration regimes
    assert braking[40:80, 2:].sum(axis=1).mean() > const[40:80, 2:].sum(axis=1).mean()


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_imm_beats_the_fixed_filter_when_the_speed_keeps_changing(seed):
    """0.4 m/s swinging +-30 % with a 3 s period, from 2.5 m (the hard suite's swing)."""
    swing = (0.4 / 30) * (1 + 0.3 * np.sin(np.arange(150) * 2 * np.pi / 90))
    z, sizes = _stream(swing, z0=2.5, noise=0.5, seed=seed)
    true = z / swing  # instantaneous tau in frames
    near = (true >= 30) & (true <= 90)  # the 1-3 s a robot must act in
    errors = {}
    for label, model in (("imm", ImmKalman(CAM)), ("cv", InverseKalman(CAM))):
        ttc = np.array([model.update(Measurement(size=s)).ttc_frames for s in sizes])
        errors[label] = np.median(np.abs(ttc[near] - true[near]) / true[near])
    assert errors["imm"] < 0.6 * errors["cv"], errors


def test_adaptive_noise_grows_with_surprise_and_stays_bounded():
    model = InverseKalman(CAM, adaptive=True, adapt_max=5.0)
    _, sizes = _stream(np.full(60, 0.01), noise=0.5)
    for s in sizes:
        model.update(Measurement(size=s))
    calm = model.noise_factor()
    for s in sizes[-1] * np.linspace(1.0, 1.6, 10):  # a sudden speed-up
        model.update(Measurement(size=float(s)))
    assert calm < 2.0 and model.noise_factor() > calm and model.noise_factor() <= 5.0


def test_mixing_matches_a_hand_computed_two_model_step():
    """1-D state, two regimes (quiet Q = 0, agile Q = 1), one step with z = 1, r = 1."""
    bank = ImmBank(x=np.array([[0.0], [2.0]]), P=np.array([[[1.0]], [[2.0]]]),
                   F=np.ones((2, 1, 1)), M=np.array([[0.9, 0.1], [0.2, 0.8]]),
                   mu=np.array([0.5, 0.5]))
    bank.step(np.array([[[0.0]], [[1.0]]]), 1.0, 1.0)
    # by hand: cbar = (0.55, 0.45); omega = [[9/11, 1/9], [2/11, 8/9]]
    x0, p0 = np.array([4 / 11, 16 / 9]), np.array([215 / 121, 185 / 81])
    p_pred = p0 + np.array([0.0, 1.0])
    s = p_pred + 1.0
    k, nu = p_pred / s, 1.0 - x0
    like = np.exp(-0.5 * nu * nu / s) / np.sqrt(2 * np.pi * s)
    mu = np.array([0.55, 0.45]) * like
    mu /= mu.sum()
    assert np.allclose(bank.xs[:, 0], x0 + k * nu, rtol=1e-12)
    assert np.allclose(bank.Ps[:, 0, 0], (1 - k) * p_pred, rtol=1e-12)
    assert np.allclose(bank.mu, mu, rtol=1e-12)
    x = mu @ (x0 + k * nu)
    assert bank.x[0] == pytest.approx(x, rel=1e-12)
    spread = mu @ ((1 - k) * p_pred + (x0 + k * nu - x) ** 2)
    assert bank.P[0, 0] == pytest.approx(spread, rel=1e-12)


def test_mixing_follows_filterpy_imm_estimator_step_by_step():
    from filterpy.kalman import IMMEstimator, KalmanFilter

    rng = np.random.default_rng(3)
    F = np.stack([np.array([[1, 1, 0], [0, 1, 0], [0, 0, 0]]),
                  np.array([[1, 1, 0], [0, 1, 0], [0, 0, 0]]),
                  np.array([[1, 1, 0.5], [0, 1, 1], [0, 0, 1]])]).astype(float)
    Q = np.stack([np.diag(q) for q in ([1e-4, 1e-4, 1e-12], [1e-2, 1e-2, 1e-12],
                                        [1e-4, 1e-4, 1e-3])])
    M, mu0, r = transition_matrix(0.9, 3), np.array([0.5, 0.3, 0.2]), 0.04
    x0, P0 = np.array([10.0, -0.1, 0.0]), np.diag([0.04, 0.01, 1e-4])
    filters = []
    for f, q in zip(F, Q, strict=True):
        kf = KalmanFilter(dim_x=3, dim_z=1)
        kf.F, kf.Q, kf.H, kf.R = f.copy(), q.copy(), np.eye(1, 3), np.array([[r]])
        kf.x, kf.P = x0[:, None].copy(), P0.copy()
        filters.append(kf)
    ref = IMMEstimator(filters, mu0.copy(), M)
    bank = ImmBank(x=np.tile(x0, (3, 1)), P=np.tile(P0, (3, 1, 1)), F=F, M=M, mu=mu0)
    truth = 10.0 - 0.1 * np.arange(1, 60) - 0.002 * np.arange(1, 60) ** 2
    for z in truth + 0.2 * rng.standard_normal(truth.size):
        ref.predict()
        ref.update(np.array([[z]]))
        bank.step(Q, float(z), r)
        assert np.allclose(bank.mu, ref.mu, rtol=1e-9, atol=1e-12)
        assert np.allclose(bank.x, ref.x[:, 0], rtol=1e-9)
        assert np.allclose(bank.P, ref.P, rtol=1e-8, atol=1e-14)


def test_a_frame_without_measurement_keeps_the_predicted_regime_probabilities():
    bank = ImmBank(x=np.zeros((3, 1)), P=np.ones((3, 1, 1)), F=np.ones((3, 1, 1)),
                   M=transition_matrix(0.8, 3), mu=np.array([1.0, 0.0, 0.0]))
    bank.step(np.zeros((3, 1, 1)), None, 1.0)
    assert np.allclose(bank.mu, [0.8, 0.1, 0.1]) and np.isclose(bank.mu.sum(), 1.0)


def test_accel_lets_a_slow_approach_change_speed():
    """10 Hz, 8 m behind a car closing at 0.6 m/s that speeds up to 0.9 m/s over 2 s."""
    cam = Camera(focal_px=720.0, fps=10.0)
    v = np.concatenate([np.full(20, 0.6), np.linspace(0.6, 0.9, 20), np.full(20, 0.9)]) / 10
    z = 8.0 - np.concatenate([[0.0], np.cumsum(v[:-1])])
    sizes = 720 * 1.7 / z
    true = z / v
    late = np.arange(len(z)) >= 40  # after the change
    errors = {}
    for accel in (0.0, 0.1):
        model = ImmKalman(cam, accel=accel)
        ttc = np.array([model.update(Measurement(size=s)).ttc_frames for s in sizes])
        errors[accel] = np.median(np.abs(ttc[late] - true[late]) / true[late])
    assert errors[0.1] < 0.7 * errors[0.0], errors

"""imm: transitions, regimes that follow the motion, accuracy under speed changes."""

import numpy as np
import pytest

from ttcbench import Camera, Measurement
from ttcbench_kalman import ImmKalman, InverseKalman
from ttcbench_kalman.imm import transition_matrix

CAM = Camera(focal_px=500.0, fps=30.0)


def _stream(speeds, z0=4.0, noise=0.5, seed=0):
    """S' = f H / Z for H = 0.3 m, Z falling by ``speeds[k]`` metres in frame k."""
    rng = np.random.default_rng(seed)
    z = z0 - np.concatenate([[0.0], np.cumsum(speeds[:-1])])
    sizes = 500 * 0.3 / z + noise * rng.standard_normal(len(z))
    return z, sizes


def test_transition_matrix_rows_are_distributions():
    m = transition_matrix(0.95)
    assert m.shape == (3, 3) and np.allclose(m.sum(axis=1), 1.0)
    assert np.allclose(np.diag(m), 0.95) and m[0, 1] == pytest.approx(0.025)


def _mode_probabilities(speeds, noise=0.2):
    model = ImmKalman(CAM)
    _, sizes = _stream(speeds, noise=noise)
    out = []
    for s in sizes:
        est = model.update(Measurement(size=s))
        out.append(np.array(model.imm.mu))
    return np.array(out), est


def test_regimes_follow_the_motion():
    const, est = _mode_probabilities(np.full(120, 0.01))
    # every regime fits a constant speed; the steady one best
    assert est.extra["regime"] == 0.0 and est.extra["regime_p"] == pytest.approx(const[-1, 0])
    assert const[30:, 0].mean() > const[30:, 2].mean()
    braking, _ = _mode_probabilities(np.concatenate(
        [np.full(40, 0.02), np.linspace(0.02, 0.002, 40), np.full(40, 0.002)]))
    assert braking[40:80, 2].mean() > const[40:80, 2].mean()  # more belief in accelerating


def test_imm_beats_the_fixed_filter_when_the_speed_keeps_changing():
    swing = 0.012 * (1 + 0.3 * np.sin(np.arange(150) * 2 * np.pi / 90))
    z, sizes = _stream(swing, z0=4.0, noise=0.3)
    errors = {}
    for label, model in (("imm", ImmKalman(CAM)), ("cv", InverseKalman(CAM))):
        ttc = np.array([model.update(Measurement(size=s)).ttc_frames for s in sizes])
        true = z / swing  # instantaneous tau in frames
        errors[label] = np.median(np.abs(ttc[40:] - true[40:]) / true[40:])
    assert errors["imm"] < 0.8 * errors["cv"], errors


def test_adaptive_noise_grows_with_surprise_and_stays_bounded():
    model = InverseKalman(CAM, adaptive=True, adapt_max=5.0)
    _, sizes = _stream(np.full(60, 0.01), noise=0.5)
    for s in sizes:
        model.update(Measurement(size=s))
    calm = model.noise_factor()
    for s in sizes[-1] * np.linspace(1.0, 1.6, 10):  # a sudden speed-up
        model.update(Measurement(size=float(s)))
    assert calm < 2.0 and model.noise_factor() > calm and model.noise_factor() <= 5.0

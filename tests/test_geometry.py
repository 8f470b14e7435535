import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ttcbench.geometry import angle_to_size, contact_from_path, size_to_angle, tau


def test_theta_formula():
    assert size_to_angle(100.0, 50.0) == pytest.approx(2 * math.atan(1.0))
    assert size_to_angle(0.0, 500.0) == 0.0


@given(st.floats(0.01, 1e5), st.floats(1.0, 5000.0))
def test_angle_and_size_are_inverse(size, f):
    assert angle_to_size(size_to_angle(size, f), f) == pytest.approx(size, rel=1e-9)


def test_tau_signs():
    assert tau(100.0, 2.0) == 50.0
    assert tau(100.0, 0.0) == math.inf
    assert tau(100.0, -1.0) == math.inf
    assert math.isnan(tau(math.nan, 1.0))
    assert math.isnan(tau(0.0, 1.0))


@given(st.floats(1.5, 250.0), st.floats(1.0, 500.0))
def test_contact_from_constant_speed_path_is_exact(t_contact, size):
    # constant closing speed: 1/S' falls linearly and crosses 0 at t_contact
    j = np.arange(1, 301, dtype=float)
    with np.errstate(divide="ignore"):
        path = size / (1.0 - j / t_contact)
    assert contact_from_path(path) == pytest.approx(t_contact, rel=1e-9)


def test_contact_none_within_horizon():
    path = np.linspace(10, 20, 100)
    assert contact_from_path(path) == math.inf
    with np.errstate(divide="ignore"):
        path = 10 / (1 - np.arange(1, 101) / 80.0)
    assert contact_from_path(path, horizon=50) == math.inf
    assert contact_from_path(np.full(10, np.nan)) == math.inf


def test_contact_on_first_step():
    assert contact_from_path(np.array([-5.0, -4.0])) == 1.0
    assert contact_from_path(np.array([np.inf])) == 1.0

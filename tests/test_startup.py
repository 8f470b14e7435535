"""The start-up line (ttcbench.startup): a forecast from the third usable measurement."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ttcbench import Estimate
from ttcbench._run.pipeline import beyond_horizon
from ttcbench.startup import MIN_STARTUP_POINTS, startup_estimate, startup_forecast, t_quantile

F = 500.0


def _sizes(distance_m: float, speed: float, n: int, height_m: float = 0.5) -> np.ndarray:
    """S' of an obstacle ``height_m`` tall closing at ``speed`` m/frame from ``distance_m``."""
    z = distance_m - speed * np.arange(n)
    return F * height_m / z


@settings(max_examples=200, deadline=None)
@given(distance=st.floats(2.0, 50.0), speed=st.floats(0.005, 0.2), n=st.integers(3, 40))
def test_an_exact_approach_gives_its_ttc_and_an_interval_that_holds_it(distance, speed, n):
    if distance - speed * (n - 1) < 0.5:
        return  # not a scene: the camera would be through the obstacle
    est = startup_estimate(_sizes(distance, speed, n), F)
    true_ttc = (distance - speed * (n - 1)) / speed
    assert est.ttc_frames == pytest.approx(true_ttc, rel=1e-6)
    assert est.contact_in == pytest.approx(true_ttc, rel=1e-6)
    lo, hi = est.ttc_interval
    assert lo <= est.ttc_frames <= hi and est.contact_interval == est.ttc_interval


def test_fewer_than_three_usable_sizes_give_no_forecast_and_three_give_one():
    sizes = [100.0, math.nan, 0.0, 104.0]
    assert MIN_STARTUP_POINTS == 3
    assert math.isnan(startup_estimate(sizes, F).ttc_frames)
    est = startup_estimate([*sizes, 108.0], F)
    assert math.isfinite(est.ttc_frames) and est.ttc_interval is not None


def test_a_gap_keeps_its_time():
    """A frame without a size still counts: the rate is per frame, not per measurement."""
    full = _sizes(10.0, 0.1, 6)
    gapped = full.copy()
    gapped[2] = math.nan
    assert startup_estimate(gapped, F).ttc_frames == \
        pytest.approx(startup_estimate(full, F).ttc_frames, rel=1e-9)


def test_noise_widens_the_interval_and_few_points_are_wider_than_many():
    rng = np.random.default_rng(1)
    clean = _sizes(8.0, 0.08, 30)
    noisy = clean + rng.normal(0, 3.0, clean.size)
    width = {}
    for name, s in (("clean3", clean[:3]), ("clean30", clean), ("noisy30", noisy)):
        lo, hi = startup_estimate(s, F).ttc_interval
        width[name] = (hi - lo) / startup_estimate(s, F).ttc_frames
    assert width["clean30"] < width["clean3"] and width["clean30"] < width["noisy30"]


def test_a_receding_obstacle_is_never_reached():
    est = startup_estimate(_sizes(5.0, -0.05, 10), F)
    assert est.ttc_frames == math.inf and est.ttc_interval[1] == math.inf


def test_the_forecast_path_reaches_contact_at_the_ttc():
    est = startup_estimate(_sizes(6.0, 0.2, 5), F)  # 5.2 m left: contact in 26 frames
    path = startup_forecast(est, 40, F)
    inverse = F / path
    assert inverse[24] > 0 > inverse[26]
    assert np.isnan(startup_forecast(Estimate.unknown(), 3, F)).all()


def test_a_ttc_beyond_the_horizon_is_never_a_fifteen_digit_number():
    est = Estimate(size=100.0, size_rate=1e-12, ttc_frames=1e14, ttc_interval=(500.0, 1e15))
    out = beyond_horizon(est, 300)
    assert out.ttc_frames == math.inf and out.ttc_interval == (math.inf, math.inf)
    near = Estimate(size=100.0, size_rate=1.0, ttc_frames=100.0, ttc_interval=(50.0, 1e9))
    assert beyond_horizon(near, 300).ttc_interval == (50.0, math.inf)
    assert beyond_horizon(near, 300).ttc_frames == 100.0


@pytest.mark.parametrize(("q", "dof", "table"), [
    (0.95, 1, 6.3138), (0.95, 2, 2.9200), (0.95, 3, 2.3534), (0.95, 4, 2.1318),
    (0.95, 10, 1.8125), (0.975, 5, 2.5706), (0.975, 30, 2.0423), (0.995, 3, 5.8409)])
def test_the_t_quantile_matches_the_tables(q, dof, table):
    tol = 0.001 if q < 0.99 else 0.01  # the expansion is coarsest far in the tail at 3 dof
    assert t_quantile(q, dof) == pytest.approx(table, rel=tol)


def test_a_wandering_speed_is_covered_when_the_frame_rate_is_given():
    """A line over seconds of a speed that wanders: its statistical std alone is too small."""
    fps, n = 5.0, 14  # 2.6 s of a 5 fps approach, as the short suite's
    covered = {"with fps": [], "without": []}
    for seed in range(200):
        rng = np.random.default_rng(seed)
        dt = 1.0 / fps
        speed = np.exp(np.cumsum(0.11 * np.sqrt(dt) * rng.standard_normal(n)))  # m/s
        z = 12.0 - np.concatenate([[0.0], np.cumsum(speed[:-1] * dt)])
        sizes = F * 0.5 / z * (1 + 0.002 * rng.standard_normal(n))
        true = z[-1] / speed[-1] * fps  # frames, at the speed now
        for key, kw in (("with fps", {"fps": fps}), ("without", {})):
            lo, hi = startup_estimate(sizes, F, 0.9, **kw).ttc_interval
            covered[key].append(lo <= true <= hi)
    assert 0.85 <= np.mean(covered["with fps"]) <= 0.99
    assert np.mean(covered["without"]) <= np.mean(covered["with fps"]) - 0.1


def test_the_speed_term_vanishes_for_a_steady_speed_and_scales_with_the_span():
    sizes = _sizes(8.0, 0.08, 20)
    base = startup_estimate(sizes, F, 0.9)
    steady = startup_estimate(sizes, F, 0.9, fps=10.0, speed_change=0.0)
    assert steady.ttc_interval == pytest.approx(base.ttc_interval)
    lo, hi = startup_estimate(sizes, F, 0.9, fps=10.0).ttc_interval
    lo30, hi30 = startup_estimate(sizes, F, 0.9, fps=30.0).ttc_interval  # a shorter span
    assert hi - lo > hi30 - lo30 > base.ttc_interval[1] - base.ttc_interval[0]

"""The built-in warning policies, rule by rule."""

from __future__ import annotations

import math

import pytest

from ttcbench import Estimate, ParamError
from ttcbench.intervals import rate_interval
from ttcbench_policies import Hysteresis, Probabilistic, StopAware, Threshold
from ttcbench_policies.uncertain import tau_rate

FPS = 10.0
nan, inf = math.nan, math.inf


def _est(ttc: float, contact: float | None = None, std: float | None = None,
         accel: float = nan, size: float = 100.0) -> Estimate:
    iv = None
    if std is not None:
        iv = rate_interval(1.0 / ttc if ttc > 0 else -1e-3, std, 0.9)
    rate = size / ttc if 0 < ttc < inf else 0.0
    return Estimate(size=size, size_rate=rate, ttc_frames=ttc, contact_in=contact,
                    ttc_interval=iv, contact_interval=iv, size_accel=accel)


def _decide(policy, stream):
    policy.reset()
    return [policy.decide(e) for e in stream]


def test_threshold_on_the_ttc_or_on_the_forecast_contact():
    # a braking robot: the TTC falls below 2 s, the forecast contact stays away (inf)
    stream = [_est(t, contact=inf) for t in (50, 30, 15, 12, 25)]
    assert _decide(Threshold(FPS), stream) == [False, False, True, True, False]
    assert _decide(Threshold(FPS, on="contact"), stream) == [False] * 5
    # unknown or negative times never warn
    assert _decide(Threshold(FPS), [_est(nan), _est(inf)]) == [False, False]


def test_hysteresis_holds_a_warning_through_a_hovering_ttc():
    ttc = [25, 19, 21, 19, 22, 24, 26, 30, 19]  # on below 2 s, off above 2.5 s
    assert _decide(Threshold(FPS), [_est(t) for t in ttc]) == [
        False, True, False, True, False, False, False, False, True]
    got = _decide(Hysteresis(FPS, min_on_s=0.0), [_est(t) for t in ttc])
    assert got == [False, True, True, True, True, True, False, False, True]
    # the minimum on-time keeps it on past off_s
    held = _decide(Hysteresis(FPS, min_on_s=0.6), [_est(t) for t in (19, 30, 30, 30, 30, 30, 30)])
    assert held == [True, True, True, True, True, True, False]
    with pytest.raises(ParamError, match="'off_s' must be >= 'on_s'"):
        Hysteresis(FPS, on_s=3.0, off_s=2.0)


def test_probabilistic_reads_the_interval():
    p = Probabilistic(FPS)
    # TTC 15 frames (1.5 s) with a tight interval: surely within 2 s
    assert p.probability(_est(15, contact=15, std=1e-4)) > 0.99
    # the same TTC with a wide interval: not 90 % sure, and above always_s (1.2 s): quiet
    wide = _est(15, contact=15, std=0.05)
    assert 0.5 < p.probability(wide) < 0.9
    assert _decide(p, [wide]) == [False]
    # below always_s it warns whatever the interval
    assert _decide(p, [_est(11, contact=11, std=0.5)]) == [True]
    # no interval: the threshold rule
    assert _decide(p, [_est(15), _est(25)]) == [True, False]
    # on at p = 0.9, held while above p_off = 0.5
    sure, unsure = _est(15, contact=15, std=1e-4), _est(19, contact=19, std=0.02)
    assert 0.5 < p.probability(unsure) < 0.9
    assert _decide(p, [unsure, sure, unsure]) == [False, True, True]


def test_tau_rate_of_a_constant_speed_and_of_a_braking_approach():
    # S = k / d: at constant speed S S'' / S'^2 = 2, so d tau / dt = -1
    d, v, k = 2.0, 0.1, 100.0
    s, ds, dds = k / d, k * v / d ** 2, 2 * k * v * v / d ** 3
    est = Estimate(size=s, size_rate=ds, ttc_frames=s / ds, size_accel=dds)
    assert tau_rate(est) == pytest.approx(-1.0)
    # braking at a = v^2 / (2 d): stops exactly at contact, d tau / dt = -1/2 (Lee, 1976)
    a = v * v / (2 * d)
    dds = k * (2 * v * v / d ** 3 - a / d ** 2)
    assert tau_rate(Estimate(size=s, size_rate=ds, ttc_frames=s / ds, size_accel=dds)) == \
        pytest.approx(-0.5)
    assert math.isnan(tau_rate(_est(15)))


@pytest.mark.parametrize(("size", "rate", "accel"), [
    (0.0, 1.3e-212, 0.0),  # the rate's square underflows to 0 (found by the kit's fuzzing)
    (1e300, 1e-100, 1e300),  # the quotient overflows
])
def test_tau_rate_is_nan_not_an_error_where_it_cannot_be_computed(size, rate, accel):
    est = Estimate(size=size, size_rate=rate, ttc_frames=30.0, size_accel=accel)
    assert math.isnan(tau_rate(est))


def test_stop_aware_keeps_quiet_for_a_robot_that_will_stop_short():
    d, v, k = 2.0, 0.12, 100.0
    s, ds = k / d, k * v / d ** 2

    def with_accel(a):
        dds = k * (2 * v * v / d ** 3 - a / d ** 2)
        return Estimate(size=s, size_rate=ds, ttc_frames=s / ds, size_accel=dds)

    # TTC 16.7 frames = 1.67 s: below 2 s, above always_s (1.2 s)
    assert _decide(StopAware(FPS), [with_accel(0.0)]) == [True]
    assert _decide(StopAware(FPS), [with_accel(0.8 * v * v / d)]) == [False]  # brakes hard
    # without an acceleration: the slope of its own TTC history (falling 1 frame per frame)
    falling = [_est(t) for t in (30, 29, 28, 27, 26, 25, 24, 23, 22, 21, 20, 19, 18, 17)]
    assert _decide(StopAware(FPS), falling)[-1] is True
    flat = [_est(t) for t in (17.0,) * 12]  # a TTC that does not fall: stopping
    assert _decide(StopAware(FPS), flat)[-1] is False
    # below always_s it warns anyway
    assert _decide(StopAware(FPS), [_est(10.0)] * 5)[-1] is True

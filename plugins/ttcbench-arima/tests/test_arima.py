import math

import numpy as np
import pytest

from ttcbench import Camera, Measurement
from ttcbench.geometry import contact_from_path
from ttcbench_arima import ArimaModel

CAM = Camera(focal_px=500.0, fps=30.0)


def _run(model, frames=150, noise=1.0, seed=0, missing=()):
    rng = np.random.default_rng(seed)
    est = None
    for k in range(frames):
        size = 150.0 / (2.8 - 0.35 * k / 30)  # contact at frame 240
        z = None if k in missing else Measurement(size=round(size + noise * rng.standard_normal()))
        est = model.update(z)
    return est


def test_noisy_constant_speed_ttc_and_contact():
    m = ArimaModel(CAM)
    est = _run(m)
    assert est.ttc_frames == pytest.approx(240 - 149, rel=0.08)
    assert 149 + contact_from_path(m.forecast(300)) == pytest.approx(240, rel=0.05)


def test_before_min_frames_the_start_up_line_answers_and_gaps_are_tolerated():
    m = ArimaModel(CAM, min_frames=15)
    early = _run(m, frames=10)
    assert m._filter is None  # not fitted yet: the start-up line's estimate
    lo, hi = early.ttc_interval
    assert lo <= 240 - 9 <= hi  # wide, not absent
    gappy = _run(ArimaModel(CAM), frames=150, missing=set(range(120, 135)))
    assert gappy.ttc_frames == pytest.approx(240 - 149, rel=0.1)


def test_incremental_matches_refitting_closely():
    inc = _run(ArimaModel(CAM), frames=90)
    naive = _run(ArimaModel(CAM, refit_every=1, warm_start=False), frames=90)
    assert inc.ttc_frames == pytest.approx(naive.ttc_frames, rel=0.05)


def test_drift_free_first_difference_never_forecasts_contact():
    m = ArimaModel(CAM, order=(0, 1, 1))
    est = _run(m, frames=60)
    assert contact_from_path(m.forecast(300)) == math.inf
    assert est.ttc_frames == math.inf


def test_order_is_validated():
    from ttcbench.errors import ParamError

    with pytest.raises(ParamError, match=r"must each be in 0\.\.5"):
        ArimaModel(CAM, order=(9, 2, 1))


def test_own_kalman_step_matches_statsmodels_extend():
    import warnings

    from statsmodels.tsa.arima.model import ARIMA

    from ttcbench_arima.statespace import StateSpaceFilter

    rng = np.random.default_rng(1)
    y = np.linspace(10, 5, 60) + rng.normal(0, 0.02, 60)
    y[45] = np.nan
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = ARIMA(y[:40], order=(0, 2, 1)).fit()
        filt = StateSpaceFilter.from_results(res)
        for value in y[40:]:
            res = res.extend(np.array([value]))
            filt.step(value)
        assert filt.forecast(20) == pytest.approx(res.forecast(20), rel=1e-9)


def test_the_trend_memory_bounds_the_ma_coefficient():
    """On a steady approach maximum likelihood finds theta near -1; it is held at the bound."""
    held = ArimaModel(CAM)
    _run(held, frames=60)
    free = ArimaModel(CAM, trend_memory_s=1e6)
    _run(free, frames=60)
    theta = {m: m._params[0] for m in (held, free)}  # (ma.L1, sigma2)
    assert theta[held] == pytest.approx(-(1 - 1 / (30 * 0.33)))
    assert theta[free] < theta[held]


@pytest.mark.parametrize("fps", [5.0, 30.0])
def test_it_forecasts_from_the_third_usable_measurement_with_an_interval(fps):
    """A 20-frame approach at 5 fps was silent until the first fit (half of it, or all)."""
    cam = Camera(focal_px=537.0, fps=fps)
    m = ArimaModel(cam)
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

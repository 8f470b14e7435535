"""The interval helpers of :mod:`ttcbench.intervals` and the interval scores of a cell."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ttcbench import Estimate
from ttcbench._api.contract import check_estimate
from ttcbench._cell import (
    COLUMNS,
    FRAME,
    INTERVAL_LEVEL,
    TTC_HI,
    TTC_LO,
    TTC_PRED,
    TTC_TRUE,
    Cell,
    CellKey,
    CellMeta,
)
from ttcbench._score.coverage import CALIBRATION_LEVELS, interval_scores
from ttcbench.errors import PluginContractError
from ttcbench.intervals import (
    inverse_size_rate,
    prob_within,
    rate_belief,
    rate_belief_arrays,
    rate_interval,
    relative_rate,
    z_score,
)

rates = st.floats(-0.2, 0.5, allow_nan=False)
stds = st.floats(1e-4, 0.2, allow_nan=False)
levels = st.sampled_from([0.5, 0.8, 0.9, 0.95])


def test_z_score_and_bad_level():
    assert z_score(0.9) == pytest.approx(1.6449, abs=1e-4)
    with pytest.raises(ValueError, match="'level' must be in"):
        z_score(1.0)


@given(rates, stds, levels)
def test_belief_of_an_interval_gives_it_back(rate, std, level):
    iv = rate_interval(rate, std, level)
    assert iv is not None and 0 <= iv[0] <= iv[1]
    point = 1.0 / rate if rate > 0 else math.inf
    assert iv[0] <= point <= iv[1] or math.isclose(point, iv[0]) or math.isclose(point, iv[1])
    r, s = rate_belief(point, iv, level)
    if math.isfinite(iv[1]) or (rate > 0 and math.isfinite(iv[0])):
        # symmetric in r: the reading is exact where the interval or the point tells it
        assert r == pytest.approx(rate, rel=1e-6, abs=1e-9)
        assert s == pytest.approx(std, rel=1e-6, abs=1e-9)
    back = rate_interval(r, s, level) if math.isfinite(r) else None
    if back is not None and math.isfinite(iv[0]):
        assert back[0] == pytest.approx(iv[0], rel=1e-6)


@given(st.lists(st.tuples(rates, stds, levels), min_size=1, max_size=20))
def test_column_reading_agrees_with_the_scalar_one(items):
    ivs = [rate_interval(r, s, lv) for r, s, lv in items]
    ttc = np.array([1.0 / r if r > 0 else math.inf for r, _, _ in items])
    lo = np.array([iv[0] for iv in ivs])
    hi = np.array([iv[1] for iv in ivs])
    level = np.array([lv for _, _, lv in items])
    rate, std = rate_belief_arrays(ttc, lo, hi, level)
    for k, (iv, (_, _, lv)) in enumerate(zip(ivs, items, strict=True)):
        r, s = rate_belief(float(ttc[k]), iv, lv)
        assert rate[k] == pytest.approx(r, rel=1e-9, abs=1e-12)
        assert std[k] == pytest.approx(s, rel=1e-9, abs=1e-12)


def test_probability_of_contact_within():
    # r ~ N(1/50, (1/500)^2): contact within 50 frames is a coin toss, within 40 unlikely
    assert prob_within(50, 0.02, 0.002) == pytest.approx(0.5)
    assert prob_within(40, 0.02, 0.002) < 0.01
    assert prob_within(70, 0.02, 0.002) > 0.99
    assert prob_within(60, -math.inf, 0.0) == 0.0
    assert math.isnan(prob_within(60, math.nan, math.nan))


def test_delta_method_matches_sampling():
    rng = np.random.default_rng(3)
    mean, cov = np.array([10.0, -0.2]), np.array([[0.04, 0.001], [0.001, 0.0004]])
    x = rng.multivariate_normal(mean, cov, 200_000)
    r, s = inverse_size_rate(mean[0], mean[1], cov[0, 0], cov[0, 1], cov[1, 1])
    samples = -x[:, 1] / x[:, 0]
    assert r == pytest.approx(0.02)
    assert s == pytest.approx(samples.std(), rel=0.02)
    r2, s2 = relative_rate(mean[0], -mean[1], cov[0, 0], -cov[0, 1], cov[1, 1])
    assert (r2, s2) == pytest.approx((r, s))


def test_contract_refuses_intervals_that_do_not_hold_the_estimate():
    ok = Estimate(size=10, size_rate=1, ttc_frames=10, ttc_interval=(8, 12), level=0.9)
    assert check_estimate(ok, "m") is ok
    never = Estimate(size=10, size_rate=0, ttc_frames=math.inf, ttc_interval=(30, math.inf))
    assert check_estimate(never, "m") is never
    for bad, msg in ((Estimate(size=10, size_rate=1, ttc_frames=10, ttc_interval=(11, 12)),
                      "does not contain its estimate 10"),
                     (Estimate(size=10, size_rate=1, ttc_frames=10, ttc_interval=(12, 8)),
                      "expected 0 <= lo <= hi"),
                     (Estimate(size=10, size_rate=1, ttc_frames=10,
                               ttc_interval=(math.nan, 8)), "expected 0 <= lo <= hi"),
                     (Estimate(size=10, size_rate=1, ttc_frames=10, ttc_interval=(8, 12),
                               level=1.5), "level=1.5"),
                     (Estimate(size=10, size_rate=1, ttc_frames=10,
                               contact_interval=[8, 12]), "expected a tuple")):  # type: ignore[arg-type]
        with pytest.raises(PluginContractError, match=msg):
            check_estimate(bad, "m")


def _cell(true, lo, hi, pred=None, level=0.9):
    n = len(true)
    data = {c.name: np.full(n, math.nan) for c in COLUMNS}
    data.update({FRAME.name: np.arange(n, dtype=float), TTC_TRUE.name: np.asarray(true, float),
                 TTC_LO.name: np.asarray(lo, float), TTC_HI.name: np.asarray(hi, float),
                 TTC_PRED.name: np.asarray(true if pred is None else pred, float),
                 INTERVAL_LEVEL.name: np.full(n, level)})
    return Cell(CellKey("s", "g", "m"), CellMeta(fps=10.0, scenario="s"), data)


def test_interval_scores_coverage_width_and_winkler():
    # true 20: covered [18, 22]; true 10: missed below [11, 13]; true 5: 'never' within
    cell = _cell([20, 10, 5, math.nan], [18, 11, 4, 1], [22, 13, math.inf, 2],
                 pred=[20, 12, 6, 1.5])
    sc = interval_scores(cell)
    assert sc.covered.tolist() == [True, False, True] and sc.approaching == 3
    assert sc.width.tolist() == pytest.approx([0.2, 0.2, math.inf])
    # Winkler at 90 %: width + 2/0.1 x miss; relative to the true TTC
    assert sc.score[:2].tolist() == pytest.approx([4 / 20, (2 + 20 * 1) / 10])
    assert sc.true_s.tolist() == pytest.approx([2.0, 1.0, 0.5])
    assert sc.calibration.shape == (3, len(CALIBRATION_LEVELS))
    # at the declared level the calibration reading agrees with the interval itself
    at = CALIBRATION_LEVELS.index(0.9)
    assert sc.calibration[:, at].tolist() == sc.covered.tolist()


def test_calibrated_gaussian_rate_beliefs_cover_at_every_level():
    rng = np.random.default_rng(0)
    n = 4000
    r_true = rng.uniform(0.01, 0.05, n)
    std = 0.003
    r_hat = r_true + rng.normal(0, std, n)  # a calibrated belief N(r_hat, std^2)
    ivs = [rate_interval(float(r), std, 0.9) for r in r_hat]
    cell = _cell(1.0 / r_true, [iv[0] for iv in ivs], [iv[1] for iv in ivs],
                 pred=np.where(r_hat > 0, 1.0 / r_hat, math.inf))
    sc = interval_scores(cell)
    assert sc.covered.mean() == pytest.approx(0.9, abs=0.02)
    for j, level in enumerate(CALIBRATION_LEVELS):
        assert sc.calibration[:, j].mean() == pytest.approx(level, abs=0.03)

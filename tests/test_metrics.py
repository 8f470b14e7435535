"""Every metric recomputed on tiny hand-made prediction tables with known answers."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ttcbench._cell import (
    COLLISION_FRAME_PRED,
    COLLISION_FRAME_TRUE,
    COLUMNS,
    DETECTED,
    FRAME,
    TTC_PRED,
    TTC_TRUE,
    Cell,
    CellKey,
    CellMeta,
    Costs,
)
from ttcbench._score.leaderboard import rank, tie_breaker
from ttcbench._score.metrics import (
    METRIC_NAMES,
    METRICS,
    MetricsOptions,
    aggregate,
    cell_frame_errors,
    convergence,
    ttc_warnings,
    warning_events,
)

nan, inf = math.nan, math.inf


def _cell(pred, true, fps=1.0, cf_pred=None, cf_true=None, detected=None):
    n = len(pred)
    data = {c.name: np.full(n, nan) for c in COLUMNS}
    data.update({
        FRAME.name: np.arange(n, dtype=float),
        DETECTED.name: np.ones(n) if detected is None else np.asarray(detected, float),
        TTC_PRED.name: np.asarray(pred, float), TTC_TRUE.name: np.asarray(true, float),
        COLLISION_FRAME_PRED.name: (np.full(n, nan) if cf_pred is None
                                    else np.asarray(cf_pred, float)),
        COLLISION_FRAME_TRUE.name: np.full(n, nan) if cf_true is None else np.full(n, cf_true),
    })
    return Cell(CellKey("s", "g", "m"), CellMeta(fps=fps, scenario="s"), data,
                Costs(n, 10.0, n, 5.0))


def _opts(**kw):
    return MetricsOptions(**kw)


# A: contact at frame 6 (fps 1, so seconds = frames); RTE per frame 1.0 (missing), 0.1, 0,
# 0.1, 0, 0.5; collision forecasts miss frame 0 and 3
CELL_A = _cell(pred=[nan, 5.5, 4, 3.3, 2, 0.5], true=[6, 5, 4, 3, 2, 1],
               cf_pred=[nan, 7, 6, nan, 6.5, 6], cf_true=6.0)
# B: no contact, 120 frames at 2 fps = 1 minute, two warning onsets (TTC 5 frames = 2.5 s)
_b = np.full(120, inf)
_b[10:13] = 5.0
_b[50] = 5.0
CELL_B = _cell(pred=_b, true=np.full(120, nan), fps=2.0)
# C: contact at frame 4, the model never warns: a required warning missed
CELL_C = _cell(pred=[100, 100, 100, 100], true=[4, 3, 2, 1], cf_true=4.0)


def test_rte_per_frame():
    rte = cell_frame_errors(CELL_A)
    assert rte == pytest.approx([1.0, 0.1, 0.0, 0.1, 0.0, 0.5])
    assert np.isnan(cell_frame_errors(CELL_B)).all()


def test_rte_bins_and_collision_errors():
    m = aggregate([CELL_A], _opts(warn_ttc_s=5.2))
    assert m["rte_median"] == pytest.approx(0.1)
    assert m["rte_median_1_3s"] == pytest.approx(0.25)  # frames 4, 5: 0, 0.5
    assert m["rte_median_3_6s"] == pytest.approx(0.1)  # frames 1-3: 0.1, 0, 0.1
    assert m["rte_median_6_20s"] == pytest.approx(1.0)  # frame 0: missing
    assert math.isnan(m["rte_median_0_1s"])
    assert m["cf_err_median_1s"] == pytest.approx(0.0)  # frame 5
    assert m["cf_err_median_2s"] == pytest.approx(0.25)  # frames 4, 5: 0.5, 0
    # frames 2-5: 0, 3 (no forecast: the remaining 3 frames), 0.5, 0
    assert m["cf_err_median_4s"] == pytest.approx(0.25)
    assert m["cf_err_p90_4s"] == pytest.approx(np.percentile([0, 3, 0.5, 0], 90))
    assert m["collision_frame_mae"] == pytest.approx(0.375)  # 1, 0, 0.5, 0


def _events(cell, threshold_s=5.2, min_lead_s=1.0):
    return warning_events(cell, ttc_warnings(cell, threshold_s), threshold_s, min_lead_s)


def test_warning_events():
    a = _events(CELL_A)
    # predicted TTC < 5.2 first at frame 2, true TTC < 5.2 first at frame 1; contact at
    # frame 6 (fps 1): the lead is 4 s
    assert a == {"required": 1.0, "missed": 0.0, "lead_s": 4.0, "time_error_s": 1.0,
                 "false_alarms": 0.0, "onsets": 1.0, "minutes": 0.0}
    b = _events(CELL_B)
    assert b["false_alarms"] == 2.0 and b["onsets"] == 2.0
    assert b["minutes"] == pytest.approx(1.0)
    c = _events(CELL_C)
    assert c["required"] == 1.0 and c["missed"] == 1.0 and math.isnan(c["time_error_s"])
    assert math.isnan(c["lead_s"])


def test_aggregate_over_sequences():
    m = aggregate([CELL_A, CELL_B, CELL_C], _opts(warn_ttc_s=5.2, warmup_frames=1))
    assert set(METRIC_NAMES) == set(m)
    # pooled RTE: A's six and C's four (24, 32.3, 49, 99)
    assert m["rte_median"] == pytest.approx(0.75)
    assert m["missed_warnings"] == 1 and m["warnings_required"] == 2
    assert m["false_alarms_per_min"] == pytest.approx(2.0)
    assert m["warn_time_error_s"] == pytest.approx(1.0)
    # after one warm-up frame: A has 5 approaching frames (all valid), C has 3 (valid)
    assert m["invalid_rate"] == 0.0
    assert m["us_per_frame"] == pytest.approx(15.0)
    assert m["seg_us_per_frame"] == pytest.approx(10.0)
    assert m["unconverged"] == 2.0  # A ends on RTE 0.5, C never below 10 %


def test_invalid_rate_counts_nan_inf_negative_after_warmup():
    cell = _cell(pred=[nan, nan, inf, -1, 5, 4], true=[6, 5, 4, 3, 2, 1])
    assert aggregate([cell], _opts(warmup_frames=2))["invalid_rate"] == pytest.approx(2 / 4)


def test_convergence():
    true = [20, 19, 18, 17, 16, 15]
    # RTE: 0.5, 0.05, 0.5, 0.05, 0.0, 0.0 -> last bad at frame 2 -> settled from frame 3
    cell = _cell(pred=[30, 19.95, 27, 17.85, 16, 15], true=true, detected=[0, 1, 1, 1, 1, 1])
    assert convergence(cell, 0.1) == 2.0  # from the first detection (frame 1) to frame 3
    assert convergence(_cell(pred=[20, 19, 18, 17, 16, 30], true=true), 0.1) == inf


def test_rank_puts_nan_last_and_breaks_ties_by_p90():
    rows = [{"m": "a", "rte_median": 0.2, "rte_p90": 0.5},
            {"m": "b", "rte_median": nan, "rte_p90": 0.1},
            {"m": "c", "rte_median": 0.2, "rte_p90": 0.3},
            {"m": "d", "rte_median": 0.1, "rte_p90": 0.9}]
    ranked = rank(rows, "rte_median")
    assert [r["m"] for r in ranked] == ["d", "c", "a", "b"]
    assert [r["rank"] for r in ranked] == [1, 2, 3, 4]
    assert tie_breaker("rte_median_1_3s") == "rte_p90_1_3s"
    assert tie_breaker("cf_err_median_2s") == "cf_err_p90_2s"
    assert tie_breaker("invalid_rate") == "rte_p90"


def test_warnings_given_by_a_policy_replace_the_baseline():
    # a braking robot: TTC falls below 2 s; a policy that keeps quiet gives no false alarm
    cell = _cell(pred=[5, 3, 1.5, 1.2, 2.5], true=[nan] * 5, fps=1.0)
    assert aggregate([cell], _opts(warn_ttc_s=2.0))["false_alarms"] == 1.0
    quiet = [np.zeros(5, bool)]
    assert aggregate([cell], _opts(warn_ttc_s=2.0), quiet)["false_alarms"] == 0.0
    # contact at frame 3: a warning at frame 2 is just in time for the 1 s deadline
    near = _cell(pred=[5, 5, 5], true=[3, 2, 1], fps=1.0, cf_true=3.0)
    ev = warning_events(near, np.array([False, False, True]), 2.0, 1.0)
    assert ev["required"] == 1.0 and ev["missed"] == 0.0 and ev["time_error_s"] == 0.0
    assert ev["lead_s"] == 1.0
    assert warning_events(near, ttc_warnings(near, 2.0), 2.0, 1.0)["missed"] == 1.0


def test_every_metric_declares_unit_and_direction():
    assert len(set(METRIC_NAMES)) == len(METRICS)
    for m in METRICS:
        assert m.unit and m.description and callable(m.compute)
    assert {m.name for m in METRICS if m.count} >= {"missed_warnings", "false_alarms"}


def test_costs_are_weighted_by_timed_frames():
    a, b = _cell([1.0], [2.0]), _cell([1.0] * 3, [2.0] * 3)
    a.costs, b.costs = Costs(1, 10.0, 1, 1.0), Costs(3, 30.0, 3, 1.0)
    assert aggregate([a, b])["seg_us_per_frame"] == pytest.approx(25.0)


def test_size_error_and_detection_rate():
    cell = _cell(pred=[5.0] * 4, true=[4, 3, 2, 1], detected=[1, 0, 1, 1])
    cell.data["size_meas"] = np.array([11.0, nan, 18.0, 20.0])
    cell.data["size_px_true"] = np.array([10.0, 12.0, 20.0, nan])  # frame 3: not known
    m = aggregate([cell])
    assert m["detection_rate"] == pytest.approx(2 / 3)  # frames 0 and 2 of 0-2
    assert m["size_err_median"] == pytest.approx(0.1)  # 0.1 and 0.1
    assert math.isnan(aggregate([_cell([1.0], [1.0])])["size_err_median"])


def _size_cell(true, measured, filtered, detected=None):
    cell = _cell(pred=np.full(len(true), 5.0), true=np.full(len(true), 5.0), detected=detected)
    from ttcbench._cell import SIZE, SIZE_MEAS, SIZE_TRUE

    cell.data[SIZE_TRUE.name] = np.asarray(true, float)
    cell.data[SIZE_MEAS.name] = np.asarray(measured, float)
    cell.data[SIZE.name] = np.asarray(filtered, float)
    return cell


def test_filter_convergence_on_a_stream_with_known_convergence():
    from ttcbench._score.frames import filter_convergence, measurement_noise

    rng = np.random.default_rng(4)
    k = np.arange(200, dtype=float)
    true = 50.0 + 0.5 * k
    noise = rng.normal(0, 0.01, k.size)
    measured = true * (1 + noise)
    filtered = true * (1 + 0.2 * np.exp(-k / 3.0))  # a filter settling with 3 frames' time
    sigma = 1.4826 * np.median(np.abs(noise - np.median(noise)))
    assert measurement_noise(_size_cell(true, measured, filtered)) == pytest.approx(sigma)
    # |filtered / true - 1| = 0.2 exp(-k/3) <= 2 sigma from frame ceil(3 ln(0.1 / sigma)) on
    expected = math.ceil(3 * math.log(0.2 / (2 * sigma)))
    assert filter_convergence(_size_cell(true, measured, filtered)) == expected
    # a late excursion restarts the count; one at the end means never
    late = filtered.copy()
    late[150] *= 1.2
    assert filter_convergence(_size_cell(true, measured, late)) == 151
    late[-1] *= 1.2
    assert filter_convergence(_size_cell(true, measured, late)) == math.inf
    # counted from the first detection
    det = (k >= 4).astype(float)
    assert filter_convergence(_size_cell(true, measured, filtered, det)) == expected - 4
    # no filtered size (a model that forecasts TTC only): not defined
    assert math.isnan(filter_convergence(_size_cell(true, measured, np.full(k.size, nan))))


def test_filter_convergence_without_truth_uses_the_measurements():
    from ttcbench._score.frames import filter_convergence, measurement_noise

    rng = np.random.default_rng(5)
    k = np.arange(300, dtype=float)
    size = 60.0 + 0.2 * k
    measured = size * (1 + rng.normal(0, 0.02, k.size))
    filtered = size * (1 + 0.5 * np.exp(-k / 4.0))
    unknown = np.full(k.size, nan)
    sigma = measurement_noise(_size_cell(unknown, measured, filtered))
    assert sigma == pytest.approx(0.02, rel=0.15)  # from second differences
    got = filter_convergence(_size_cell(unknown, measured, filtered))
    assert 8 <= got <= 40


def test_filter_settling_is_the_initial_transient():
    from ttcbench._score.frames import filter_convergence, filter_settling

    k = np.arange(100, dtype=float)
    true = 50.0 + 0.5 * k
    measured = true * (1 + np.where(k % 2 == 0, 0.01, -0.01))  # sigma 1.48 %
    filtered = true * (1 + 0.5 * np.exp(-k / 3.0))
    filtered[80:] = true[80:] * 1.2  # far off late: it settled early, but not for good
    cell = _size_cell(true, measured, filtered)
    # within 3 sigma of the (+-1 %) measurements: 0.5 exp(-k/3) <= 3 sigma -+ 1 %
    tol = 3 * 1.4826 * 0.01
    lo, hi = 3 * math.log(0.5 / (tol + 0.0101)), 3 * math.log(0.5 / (tol - 0.0101))
    assert math.floor(lo) <= filter_settling(cell) <= math.ceil(hi)
    assert filter_convergence(cell) == math.inf
    assert filter_settling(_size_cell(true, measured, true * 1.2)) == math.inf


@given(st.lists(st.one_of(st.floats(-1e3, 1e3), st.just(math.nan)), max_size=40))
def test_running_median_is_the_centred_shrinking_window_median(values):
    from ttcbench._score.frames import _running_median

    x = np.asarray(values, float)
    expected = np.full(x.size, nan)
    for i in np.flatnonzero(np.isfinite(x)):
        half = min(2, int(i), x.size - 1 - int(i))
        window = x[i - half: i + half + 1]
        expected[i] = np.median(window[np.isfinite(window)])
    assert np.allclose(_running_median(x, 5), expected, equal_nan=True)


def test_stat_keeps_infinite_values_infinite():
    from ttcbench._score.frames import stat

    assert stat(np.array([1.0, inf, inf]), 50) == inf
    assert stat(np.array([1.0, 2.0, inf, nan]), 50) == 2.0
    assert math.isnan(stat(np.array([nan]), 50))


def _box_cell(det_boxes, true_boxes):
    from ttcbench._cell import (
        BBOX_H,
        BBOX_W,
        BBOX_X,
        BBOX_Y,
        BOX_H_TRUE,
        BOX_W_TRUE,
        BOX_X_TRUE,
        BOX_Y_TRUE,
    )

    n = len(true_boxes)
    cell = _cell(pred=np.full(n, 5.0), true=np.full(n, 5.0))
    for cols, boxes in (((BBOX_X, BBOX_Y, BBOX_W, BBOX_H), det_boxes),
                        ((BOX_X_TRUE, BOX_Y_TRUE, BOX_W_TRUE, BOX_H_TRUE), true_boxes)):
        arr = np.array([(nan,) * 4 if b is None else b for b in boxes], float)
        for i, c in enumerate(cols):
            cell.data[c.name] = arr[:, i]
    return cell


def test_iou_of_detected_and_true_boxes_a_miss_counts_zero():
    from ttcbench._score.scores import box_ious

    cell = _box_cell([(0, 0, 10, 10), (5, 0, 10, 10), None, (0, 0, 10, 10)],
                     [(0, 0, 10, 10), (0, 0, 10, 10), (0, 0, 10, 10), None])
    assert box_ious(cell) == pytest.approx([1.0, 50 / 150, 0.0])  # the 4th has no truth
    stats = aggregate([cell], _opts())
    assert stats["iou_median"] == pytest.approx(1 / 3)
    assert stats["iou50_rate"] == pytest.approx(1 / 3)


@given(st.floats(0.05, 20.0), st.floats(-0.2, 0.2))
def test_scaled_size_error_ignores_a_constant_factor(factor, bias):
    from ttcbench._score.scores import scaled_size_errors

    true = np.linspace(100.0, 200.0, 20)
    cell = _size_cell(true, factor * true, true)
    assert np.allclose(scaled_size_errors(cell), 0.0, atol=1e-9)
    # a growth wrong by ``bias`` over the sequence is seen whatever the factor: the factor
    # fits the middle, the ends are off by about half the bias
    wrong = factor * true * (1 + bias * np.linspace(0, 1, 20))
    errs = scaled_size_errors(_size_cell(true, wrong, true))
    assert 0.4 * abs(bias) - 1e-9 <= errs.max() <= 0.6 * abs(bias) + 1e-9


def test_rte_median_range_uses_the_configured_true_ttc_range():
    true = np.array([1.0, 3.0, 5.0, 10.0, 16.0])  # seconds at fps 1
    pred = true * np.array([2.0, 1.1, 1.2, 1.3, 3.0])
    cell = _cell(pred, true)
    assert aggregate([cell], _opts())["rte_median_range"] == pytest.approx(0.2)
    assert aggregate([cell], _opts(rte_range_s=(0, 4)))["rte_median_range"] == pytest.approx(
        0.55)
    with pytest.raises(ValueError, match="rte_range_s"):
        _opts(rte_range_s=(5, 2))


def test_the_true_size_follows_the_extent_the_segmenter_measures():
    from ttcbench._cell import BOX_H_TRUE, BOX_W_TRUE, SIZE_TRUE
    from ttcbench._run.pipeline import truth_for

    truth = {SIZE_TRUE.name: np.array([7.0, 7.0, 7.0]),
             BOX_W_TRUE.name: np.array([100.0, nan, 120.0]),
             BOX_H_TRUE.name: np.array([50.0, nan, 60.0])}
    assert truth_for(truth, "width")[SIZE_TRUE.name] == pytest.approx([100.0, 7.0, 120.0])
    assert truth_for(truth, "height")[SIZE_TRUE.name] == pytest.approx([50.0, 7.0, 60.0])

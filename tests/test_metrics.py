import math

import numpy as np
import pytest

from ttcbench.metrics import aggregate, cell_frame_errors, convergence, rank

nan, inf = math.nan, math.inf


def _cell(pred, true, detected=None, cf_pred=None, cf_true=None):
    n = len(pred)
    return {
        "frame": np.arange(n, dtype=float),
        "detected": np.ones(n) if detected is None else np.asarray(detected, float),
        "ttc_frames_pred": np.asarray(pred, float),
        "ttc_frames_true": np.asarray(true, float),
        "collision_frame_pred": np.full(n, nan) if cf_pred is None else np.asarray(cf_pred, float),
        "collision_frame_true": np.full(n, nan) if cf_true is None else np.asarray(cf_true, float),
        "seg_us": np.full(n, 10.0), "model_us": np.full(n, 5.0),
    }


def test_rte_counts_missing_and_invalid_as_one_and_ignores_non_approaching():
    cell = _cell(pred=[11, nan, -1, inf, 5, 5], true=[10, 10, 10, 10, 10, nan])
    rte = cell_frame_errors(cell)
    assert rte[:5].tolist() == [pytest.approx(0.1), 1.0, 1.0, 1.0, 0.5]
    assert math.isnan(rte[5])


def test_convergence():
    true = [20, 19, 18, 17, 16, 15]
    # RTE: 0.5, 0.05, 0.5, 0.05, 0.0, 0.0 -> last bad at frame 2 -> converged at frame 3
    cell = _cell(pred=[30, 19.95, 27, 17.85, 16, 15], true=true, detected=[0, 1, 1, 1, 1, 1])
    assert convergence(cell, 0.1) == 2.0  # from the first detection (frame 1) to frame 3
    never = _cell(pred=[20, 19, 18, 17, 16, 30], true=true)
    assert convergence(never, 0.1) == inf


def test_aggregate_on_a_hand_made_table():
    a = _cell(pred=[11, 9, 10, nan], true=[10, 10, 10, 10],
              cf_pred=[12, 14, nan, nan], cf_true=[13, 13, 13, 13])
    b = _cell(pred=[20, 30], true=[20, 20])
    stats = aggregate([a, b], warmup_frames=1)
    # RTE values: 0.1, 0.1, 0, 1.0 (missing), 0, 0.5 -> median 0.1
    assert stats["rte_median"] == pytest.approx(0.1)
    assert stats["rte_p90"] == pytest.approx(np.percentile([0.1, 0.1, 0, 1.0, 0, 0.5], 90))
    assert stats["collision_frame_mae"] == pytest.approx(1.0)
    # after warm-up of one frame: a has 3 approaching frames (1 invalid), b has 1 (valid)
    assert stats["invalid_rate"] == pytest.approx(1 / 4)
    assert stats["us_per_frame"] == pytest.approx(15.0)
    assert stats["unconverged"] == 2.0  # both end on a bad frame (missing; RTE 0.5)


def test_rank_puts_nan_last_and_breaks_ties_by_p90():
    rows = [{"m": "a", "rte_median": 0.2, "rte_p90": 0.5},
            {"m": "b", "rte_median": nan, "rte_p90": 0.1},
            {"m": "c", "rte_median": 0.2, "rte_p90": 0.3},
            {"m": "d", "rte_median": 0.1, "rte_p90": 0.9}]
    assert [r["m"] for r in rank(rows, "rte_median")] == ["d", "c", "a", "b"]
    assert [r["rank"] for r in rank(rows, "rte_median")] == [1, 2, 3, 4]

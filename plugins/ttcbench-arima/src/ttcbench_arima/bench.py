"""``ttcbench bench`` items of ``arima``: the incremental update against refitting."""

from __future__ import annotations

import time

import numpy as np

from ttcbench import Measurement
from ttcbench.bench import BenchContext, BenchRow

from .model import ArimaModel

__all__ = ["refit_vs_incremental"]

#: frames before the comparison starts (the first fit happens at ``min_frames``)
_SETTLE = 30


def _median_rte(ttc: np.ndarray, true: np.ndarray) -> float:
    ok = np.isfinite(true[_SETTLE:]) & (true[_SETTLE:] > 0)
    pred, t = ttc[_SETTLE:][ok], true[_SETTLE:][ok]
    err = np.where(np.isfinite(pred) & (pred >= 0), np.abs(pred - t) / t, 1.0)
    return float(np.median(err)) if err.size else float("nan")


def refit_vs_incremental(ctx: BenchContext) -> list[BenchRow]:
    """Per-frame cost and accuracy of the incremental model vs refitting every frame.

    The true sizes of the bench sequence plus 1 px of noise feed both variants; the cost
    of the incremental one includes its periodic refits.
    """
    rng = np.random.default_rng(0)
    sizes = np.round(ctx.truth.size_px + rng.normal(0, 1.0, len(ctx.truth)))
    out = {}
    for label, params in (("incremental", {}), ("refit", {"refit_every": 1,
                                                          "warm_start": False})):
        model = ArimaModel(ctx.camera, **params)
        ttc, cost = [], []
        for s in sizes:
            t0 = time.perf_counter()
            ttc.append(model.update(Measurement(size=float(s))).ttc_frames)
            cost.append(time.perf_counter() - t0)
        out[label] = (float(np.mean(cost[_SETTLE:])),
                      _median_rte(np.array(ttc), ctx.truth.ttc_frames))
    speed = out["refit"][0] / out["incremental"][0]
    diff = abs(out["incremental"][1] - out["refit"][1]) / out["refit"][1]
    return [BenchRow("4 ARIMA refit / incremental cost", "per frame", speed, "x", ">= 20",
                     speed >= 20),
            BenchRow("4 ARIMA incremental cost", "per frame", out["incremental"][0] * 1e3,
                     "ms", "< 10", out["incremental"][0] < 0.010),
            BenchRow("4 ARIMA RTE difference", "incremental vs refit", diff, "relative",
                     "< 0.05", diff < 0.05)]
